// Mode separation (paper p. 7): each filtered band of the two-mode signal against that mode generated alone, and
// the edge handling held to numbers: the default (start reflection + end taper) beats plain, padded and
// taper-only FFT filtering inside the paper's windows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "post/mode_filter.hpp"
#include "tests/post/synthetic.hpp"

using namespace tamale::post;

namespace {

// Largest |filtered - exact| over [t0, t1], relative to the exact mode's largest |value| there.
double window_error(const std::vector<double>& filtered, const synthetic::SyntheticSignal& sig,
                    const synthetic::SyntheticMode& mode, double t0, double t1) {
  double worst = 0, scale = 0;
  const auto t = sig.times();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] > t1) continue;
    const double exact = sig.mode_value(mode, t[i]);
    worst = std::max(worst, std::abs(filtered[i] - exact));
    scale = std::max(scale, std::abs(exact));
  }
  return worst / scale;
}

std::vector<Band> bands_of(const Series& s) {
  const auto psd = compute_psd(s.columns[0], s.dt);
  return compute_bands(psd, find_peaks(psd));
}

}  // namespace

TEST(ModeFilter, CutoffAtThePsdMinimumBetweenThePeaks) {
  const auto s = synthetic::two_mode_signal().series();
  const auto bands = bands_of(s);
  ASSERT_EQ(bands.size(), 2U);
  EXPECT_DOUBLE_EQ(bands[0].high_hz, bands[1].low_hz);
  EXPECT_GT(bands[0].high_hz, 1310);
  EXPECT_LT(bands[0].high_hz, 2670);
  const auto psd = compute_psd(s.columns[0], s.dt);
  const auto cut = static_cast<std::size_t>(std::llround(bands[0].high_hz / psd.df));
  for (std::size_t k = static_cast<std::size_t>(1400 / psd.df); k < static_cast<std::size_t>(2600 / psd.df); ++k)
    EXPECT_GE(psd.psd[k], psd.psd[cut]);
}

TEST(ModeFilter, SeparatedModesMatchEachModeGeneratedAlone) {
  auto sig = synthetic::two_mode_signal();
  sig.noise = 0;
  const auto s = sig.series();
  const auto filtered = band_filter(s.columns[0], s.dt, bands_of(s));
  // Inside the paper's fit windows (p. 8-9) the separated responses are within 1.5 % of the true single modes.
  EXPECT_LT(window_error(filtered[0], sig, sig.modes[0], 0.001, 0.010), 0.015);
  EXPECT_LT(window_error(filtered[1], sig, sig.modes[1], 0.0005, 0.006), 0.015);
}

TEST(ModeFilter, DefaultEdgeHandlingBeatsTheAlternatives) {
  // One mode alone, started by an ideal impulse (slope kink at t = 0) and cut mid-oscillation at T.
  synthetic::SyntheticSignal sig;
  sig.modes = {{2670, 0.02, 1.5e-4}};
  sig.noise = 0;
  sig.duration = 0.0123;
  const auto s = sig.series();
  const Band band{1335, 5340, 2670};
  std::map<EdgeHandling, double> error;
  for (const auto edges : {EdgeHandling::circular, EdgeHandling::zero_pad, EdgeHandling::taper, EdgeHandling::reflect})
    error[edges] = window_error(band_filter(s.columns[0], s.dt, band, {edges, 0.1}), sig, sig.modes[0], 0.0005, 0.006);
  for (const auto& [edges, e] : error) std::printf("edge handling %d: largest error %.3g of the amplitude\n", static_cast<int>(edges), e);
  EXPECT_LT(error[EdgeHandling::reflect], 5e-3);
  EXPECT_GT(error[EdgeHandling::circular], 5 * error[EdgeHandling::reflect]);
  EXPECT_GT(error[EdgeHandling::zero_pad], 5 * error[EdgeHandling::reflect]);
  EXPECT_GT(error[EdgeHandling::taper], 5 * error[EdgeHandling::reflect]);
}
