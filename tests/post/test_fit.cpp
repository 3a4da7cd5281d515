// Extrema, frequency from their spacing, envelope fits (both passes) and the matrix pencil, each on a signal whose
// answer is exact.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "post/envelope_fit.hpp"
#include "post/error.hpp"
#include "post/extrema.hpp"
#include "post/matrix_pencil.hpp"
#include "tests/post/synthetic.hpp"

using namespace tamale::post;

TEST(Extrema, OnePerHalfCycleAtTheRightTimes) {
  synthetic::SyntheticSignal sig;
  sig.modes = {{1000, 0, 1.0, 0.3}};
  sig.offset = 0;
  sig.noise = 0;
  sig.duration = 0.01;
  const auto s = sig.series();
  const auto e = find_extrema(s.columns[0], 0, s.dt, 0.002, 0.008);
  ASSERT_EQ(e.size(), 12U);
  for (const auto& x : e) {
    const double phase = 2 * std::numbers::pi * 1000 * x.t + 0.3;
    EXPECT_NEAR(std::remainder(phase - std::numbers::pi / 2, std::numbers::pi), 0, 1e-4);
    EXPECT_NEAR(std::abs(x.value), 1, 1e-7);
  }
  const auto f = frequency_from_extrema(e);
  EXPECT_NEAR(f.frequency_hz, 1000, 1e-3);
  EXPECT_LT(f.std_hz, 0.05);
}

TEST(Extrema, NoiseChatterAtZeroIsNotAnExtremum) {
  std::vector<double> x(2000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(2 * std::numbers::pi * static_cast<double>(i) / 400.0);
  x[598] = -1e-9;  // the zero crossing at i = 600 chatters: +, -, +, - around it
  x[599] = 1e-9;
  x[600] = -1e-9;
  // 5 periods: 8 half-cycles closed by crossings on both sides; the chatter would add two spurious ones.
  EXPECT_EQ(find_extrema(x, 0, 1, 0, 2000, 100).size(), 8U);
  EXPECT_EQ(find_extrema(x, 0, 1, 0, 2000, 0).size(), 10U);
}

TEST(EnvelopeFit, RecoversAmplitudeAndZetaExactly) {
  const double omega = 2 * std::numbers::pi * 1310, zeta = 0.002, a = 3e-4;
  std::vector<Extremum> e;
  for (int k = 0; k < 25; ++k) {
    const double t = 0.001 + k * 3.8e-4;
    e.push_back({t, (k % 2 ? -1 : 1) * a * std::exp(-t * omega * zeta)});
  }
  const auto free = fit_envelope(e, omega);
  EXPECT_NEAR(free.zeta / zeta, 1, 1e-9);
  EXPECT_NEAR(free.amplitude / a, 1, 1e-9);
  EXPECT_NEAR(free.tau_s, 1 / (omega * zeta), 1e-6);
  const auto fixed = fit_envelope_fixed_amplitude(e, omega, 1.1 * a);
  EXPECT_TRUE(fixed.amplitude_fixed);
  EXPECT_GT(fixed.zeta, zeta);  // a larger fixed A must be compensated by faster decay
  EXPECT_THROW((void)fit_envelope({e.begin(), e.begin() + 2}, omega), AnalysisError);
}

TEST(EnvelopeFit, UncertaintyCoversTheScatter) {
  const double omega = 2 * std::numbers::pi * 2670, zeta = 0.02, a = 1.5e-4;
  std::vector<Extremum> e;
  for (int k = 0; k < 30; ++k) {
    const double t = 0.0005 + k * 1.87e-4;
    e.push_back({t, a * std::exp(-t * omega * zeta) + 1e-6 * std::sin(7.3 * k)});
  }
  const auto f = fit_envelope(e, omega);
  EXPECT_GT(f.zeta_std, 0);
  EXPECT_LT(std::abs(f.zeta - zeta), 3 * f.zeta_std);
}

TEST(MatrixPencil, ExactPolesOfTwoDampedModes) {
  auto sig = synthetic::two_mode_signal();
  sig.noise = 0;
  sig.offset = 0;
  sig.dt = 4e-5;
  sig.duration = 0.008;
  const auto s = sig.series();
  const auto poles = matrix_pencil(s.columns[0], s.dt, 4);
  ASSERT_EQ(poles.size(), 2U);
  for (std::size_t m = 0; m < 2; ++m) {
    const double fd = sig.modes[m].frequency_hz * std::sqrt(1 - sig.modes[m].zeta * sig.modes[m].zeta);
    EXPECT_NEAR(poles[m].frequency_hz / fd, 1, 1e-8);
    EXPECT_NEAR(poles[m].zeta / sig.modes[m].zeta, 1, 1e-6);
    EXPECT_NEAR(poles[m].amplitude / sig.modes[m].amplitude, 1, 1e-6);
  }
}
