// The known-answer tests: a two-mode solver-like history (1310 Hz zeta 0.002 + 2670 Hz zeta 0.02, 2 us,
// 20 ms, offset and noise) through the whole chain, and a vacuum/in-flow pair through the two-pass fit (eq. 22).
// Each test prints its measured errors: `build-post/tests/tamale_post_verification --gtest_filter='Damping*'`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "post/damping.hpp"
#include "post/error.hpp"
#include "tests/post/synthetic.hpp"

using namespace tamale::post;

namespace {
double damped_hz(const synthetic::SyntheticMode& m) { return m.frequency_hz * std::sqrt(1 - m.zeta * m.zeta); }
double percent(double value, double exact) { return 100 * (value / exact - 1); }
}  // namespace

TEST(Damping, TwoModeSignalFrequenciesAndZetaBothEstimators) {
  for (const std::uint32_t seed : {1U, 2U, 3U}) {
    const auto sig = synthetic::two_mode_signal(0.002, 0.02, seed);
    AnalysisOptions options;
    options.names = {"bending", "torsion"};
    const auto r = analyse_modes(sig.series(), options);
    ASSERT_EQ(r.modes.size(), 2U);
    for (std::size_t m = 0; m < 2; ++m) {
      const auto& mode = r.modes[m];
      const auto& truth = sig.modes[m];
      const double f_err = percent(mode.frequency.frequency_hz, damped_hz(truth));
      const double z_err = percent(mode.fit.zeta, truth.zeta), alt_err = percent(mode.alt.zeta, truth.zeta);
      std::printf("seed %u %-8s f %.3f Hz (%+.4f %%)  zeta envelope %.6f (%+.3f %%) +- %.2g  matrix pencil %.6f "
                  "(%+.3f %%) +- %.2g\n",
                  seed, mode.name.c_str(), mode.frequency.frequency_hz, f_err, mode.fit.zeta, z_err,
                  mode.fit.zeta_std, mode.alt.zeta, alt_err, mode.alt.zeta_std);
      EXPECT_LT(std::abs(f_err), 0.1) << mode.name;     // the issue: frequencies to 0.1 %
      EXPECT_LT(std::abs(z_err), 3.0) << mode.name;     // the paper's method: a few %
      EXPECT_LT(std::abs(alt_err), 1.0) << mode.name;   // the matrix pencil: better
      EXPECT_GE(mode.fit_extrema.size(), 15U);
    }
    // Bending, the weakly damped mode, is where the filter's leakage biases the envelope most; the pencil avoids it.
    EXPECT_LT(std::abs(percent(r.modes[0].alt.zeta, 0.002)), std::abs(percent(r.modes[0].fit.zeta, 0.002)));
  }
}

TEST(Damping, TwoPassFitGivesAerodynamicDamping) {
  // zeta_v and zeta_tot near the paper's Table 4; the same impulse, so the same initial amplitudes.
  const auto vacuum = synthetic::two_mode_signal(0.002, 0.021, 11);
  const auto flow = synthetic::two_mode_signal(0.0033, 0.0253, 12);
  const auto r = analyse_damping(vacuum.series(), flow.series());
  ASSERT_EQ(r.modes.size(), 2U);
  const double exact[2] = {0.0013, 0.0043};
  for (std::size_t m = 0; m < 2; ++m) {
    const auto& d = r.modes[m];
    std::printf("%s zeta_v %.6f zeta_tot %.6f zeta_a %.6f (%+.2f %%) +- %.2g | pencil zeta_a %.6f (%+.2f %%) | "
                "A fixed %.4g\n",
                d.name.c_str(), d.vacuum_fixed.zeta, d.flow_fixed.zeta, d.zeta_aero, percent(d.zeta_aero, exact[m]),
                d.zeta_aero_std, d.zeta_aero_alt, percent(d.zeta_aero_alt, exact[m]), d.amplitude_fixed);
    EXPECT_NEAR(d.zeta_aero, exact[m], 0.05 * exact[m]);      // stated tolerance: 5 % of zeta_a
    EXPECT_NEAR(d.zeta_aero_alt, exact[m], 0.05 * exact[m]);
    EXPECT_NEAR(d.amplitude_fixed, vacuum.modes[m].amplitude, 0.01 * vacuum.modes[m].amplitude);
    EXPECT_DOUBLE_EQ(d.zeta_aero, d.flow_fixed.zeta - d.vacuum_fixed.zeta);  // eq. (22)
  }
}

TEST(Damping, FailuresSayWhy) {
  auto sig = synthetic::two_mode_signal();
  Series s = sig.series();
  AnalysisOptions outside;
  outside.fit_windows["2"] = {0.001, 0.5};
  try {
    (void)analyse_modes(s, outside);
    FAIL();
  } catch (const AnalysisError& e) {
    EXPECT_NE(std::string(e.what()).find("mode2 fit window 0.001:0.5 s outside the signal"), std::string::npos);
  }
  AnalysisOptions tiny;
  tiny.fit_windows["mode1"] = {0.001, 0.0012};
  try {
    (void)analyse_modes(s, tiny);
    FAIL();
  } catch (const AnalysisError& e) {
    EXPECT_NE(std::string(e.what()).find("too few extrema"), std::string::npos);
  }
  std::fill(s.columns[0].begin(), s.columns[0].end(), 1e-4);
  EXPECT_THROW((void)analyse_modes(s), AnalysisError);  // no peak in a constant signal
}

TEST(Damping, WarnsBelowFifteenExtrema) {
  AnalysisOptions options;
  options.fit_windows["1"] = {0.001, 0.004};
  const auto r = analyse_modes(synthetic::two_mode_signal().series(), options);
  bool warned = false;
  for (const auto& w : r.modes[0].warnings) warned |= w.find("extrema in the fit window") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Damping, WindowForBendingWithoutNamesGoesToModeOneAndUnusedWindowsAreWarned) {
  const auto sig = synthetic::two_mode_signal(0.002, 0.02, 5);
  AnalysisOptions options;  // no --names: the modes are mode1, mode2
  options.fit_windows["bending"] = {0.002, 0.006};
  options.fit_windows["torsion"] = {0.001, 0.004};
  options.fit_windows["bogus"] = {0.001, 0.002};
  const auto r = analyse_modes(sig.series(), options);
  ASSERT_EQ(r.modes.size(), 2U);
  EXPECT_DOUBLE_EQ(r.modes[0].fit_window.begin, 0.002);
  EXPECT_DOUBLE_EQ(r.modes[0].fit_window.end, 0.006);
  EXPECT_DOUBLE_EQ(r.modes[1].fit_window.begin, 0.001);
  std::size_t unused = 0;
  for (const auto& w : r.warnings) unused += w.find("matches no mode") != std::string::npos;
  EXPECT_EQ(unused, 1U);  // bogus only
}

// A flow response less its baseline can hold the passage's residual forcing beside a weak mode, in that mode's band
// and stronger than it (the full model's torsion study: the difference's peak at 2290-2320 Hz above the torsion
// mode's 2550, cases/transonic-rotor/README.md). Searched as the vacuum run (one mode above --fmin), the flow run's one
// peak is the forcing's, which then passes for the torsion mode. With --flow-extra-modes 1 it keeps two, and the
// vacuum torsion mode takes the one nearest its frequency: the decaying mode, its ζ_tot recovered.
TEST(Damping, FlowExtraModesMatchTheModeBesideAStrongerForcedPeak) {
  synthetic::SyntheticSignal vacuum, flow;
  vacuum.duration = flow.duration = 0.01;
  vacuum.noise = flow.noise = 1e-8;
  vacuum.modes = {{2630.0, 0.017, 5e-5}};
  flow.seed = 2;
  const synthetic::SyntheticMode torsion{2550.0, 0.021, 5e-5};
  flow.modes = {torsion, {2200.0, 0.0, 3e-5, 0.7}};  // undamped: the residual forcing, stronger over the record
  AnalysisOptions options;
  options.names = {"torsion"};
  options.peaks.max_modes = 1;
  options.peaks.min_frequency_hz = 1800;
  const auto plain = analyse_damping(vacuum.series(), flow.series(), options);
  ASSERT_EQ(plain.modes.size(), 1U);
  options.flow_extra_modes = 1;
  const auto r = analyse_damping(vacuum.series(), flow.series(), options);
  ASSERT_EQ(r.modes.size(), 1U);
  const auto& d = r.modes[0];
  std::printf("flow mode matched to the vacuum torsion mode: %.1f Hz plain (the forcing), %.1f Hz with one extra "
              "peak; zeta_tot %.5f (%+.2f %%), zeta_v %.5f (%+.2f %%)\n",
              plain.modes[0].flow.frequency.frequency_hz, d.flow.frequency.frequency_hz, d.flow_fixed.zeta,
              percent(d.flow_fixed.zeta, torsion.zeta), d.vacuum_fixed.zeta, percent(d.vacuum_fixed.zeta, 0.017));
  EXPECT_NEAR(plain.modes[0].flow.band.peak_hz, 2200.0, 20.0);  // the failure this option is for
  EXPECT_EQ(d.name, "torsion");
  EXPECT_EQ(d.flow.name, "torsion");
  EXPECT_NEAR(d.flow.band.peak_hz, damped_hz(torsion), 20.0);
  EXPECT_NEAR(d.flow.frequency.frequency_hz, damped_hz(torsion), 0.01 * damped_hz(torsion));  // measured +0.3 %
  // The forcing's tail in the mode's band biases the envelope; stated bound 10 % of ζ_tot (measured +5.6 %).
  EXPECT_NEAR(d.flow_fixed.zeta, torsion.zeta, 0.10 * torsion.zeta);
  // The vacuum run is analysed as without the option (its first pass; the second fixes A at both runs' mean).
  EXPECT_EQ(d.vacuum.fit.zeta, plain.modes[0].vacuum.fit.zeta);
  EXPECT_EQ(d.vacuum.band.peak_hz, plain.modes[0].vacuum.band.peak_hz);
  // The forcing's peak is kept, matches no vacuum mode and is reported as skipped.
  bool skipped = false;
  for (const auto& w : r.warnings) skipped = skipped || w.find("matches no vacuum mode") != std::string::npos;
  EXPECT_TRUE(skipped);
}
