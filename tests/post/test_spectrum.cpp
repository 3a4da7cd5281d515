// PSD peak detection: both modes found with no expected frequencies given, refined below the grid spacing,
// and nothing found in noise alone.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "post/spectrum.hpp"
#include "tests/post/synthetic.hpp"

using namespace tamale::post;

TEST(Spectrum, FindsBothModesBelowTheBinWidth) {
  auto sig = synthetic::two_mode_signal();
  const auto s = sig.series();
  SpectrumOptions options;
  options.pad_factor = 1;  // grid spacing = resolution = 50 Hz: the refinement must do the work
  const auto psd = compute_psd(s.columns[0], s.dt, options);
  const auto peaks = find_peaks(psd);
  ASSERT_EQ(peaks.size(), 2U);
  EXPECT_NEAR(peaks[0].frequency_hz, 1310, 0.2 * psd.df);
  EXPECT_NEAR(peaks[1].frequency_hz, 2670, 0.2 * psd.df);
  EXPECT_GT(std::abs(peaks[0].frequency_hz - static_cast<double>(peaks[0].bin) * psd.df), 1.0);  // really off-grid
}

TEST(Spectrum, PaddedPeaksWithinAFractionOfAPercent) {
  const auto s = synthetic::two_mode_signal().series();
  const auto peaks = find_peaks(compute_psd(s.columns[0], s.dt));
  ASSERT_EQ(peaks.size(), 2U);
  EXPECT_NEAR(peaks[0].frequency_hz / 1310, 1, 2e-3);
  EXPECT_NEAR(peaks[1].frequency_hz / 2670, 1, 2e-3);
}

TEST(Spectrum, NoPeakInWhiteNoise) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 1e-6);
  std::vector<double> x(10000);
  for (auto& v : x) v = 5e-5 + g(rng);
  EXPECT_TRUE(find_peaks(compute_psd(x, 2e-6)).empty());
}

TEST(Spectrum, PsdIntegratesToVariance) {
  std::vector<double> x(4096);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(2 * std::numbers::pi * 1000 * static_cast<double>(i) * 1e-5);
  const auto psd = compute_psd(x, 1e-5, {SpectrumWindow::none, 4});
  double power = 0;
  for (const double p : psd.psd) power += p * psd.df;
  EXPECT_NEAR(power, 0.5, 0.01);  // Parseval: mean square of a unit sine
}
