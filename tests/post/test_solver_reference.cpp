// The analysis on a real solver history: tests/data/solver-reference (0 rpm, bending and torsion impulse, 6 ms,
// frozen case, see its README.md). Before the significance test the chain took a higher blade mode six decades below
// the first bending mode for a mode and failed on it; these hold the robust behaviour.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "post/damping.hpp"
#include "post/series.hpp"

using namespace tamale::post;

namespace {

Series reference() { return read_series(std::string(TAMALE_SOURCE_DIR) + "/tests/data/solver-reference"); }

bool has_warning(const std::vector<std::string>& warnings, const std::string& text) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

}  // namespace

TEST(SolverReference, FindsBendingAndTorsionWithSensibleValues) {
  AnalysisOptions options;
  options.names = {"bending", "torsion"};
  const auto r = analyse_modes(reference(), options);
  ASSERT_EQ(r.modes.size(), 2U) << "only the first bending and torsion modes are significant";
  for (const auto& m : r.modes)
    std::printf("%-8s peak %.1f Hz  f %.2f +- %.1f Hz  zeta envelope %.5f +- %.2g  matrix pencil %.5f +- %.2g\n",
                m.name.c_str(), m.band.peak_hz, m.frequency.frequency_hz, m.frequency.std_hz, m.fit.zeta,
                m.fit.zeta_std, m.alt.zeta, m.alt.zeta_std);
  const auto& bending = r.modes[0];
  const auto& torsion = r.modes[1];
  // The blade of the reference case: bending near 1.13 kHz, torsion near 2.85 kHz (paper, Table 2: 1110 and 2590).
  EXPECT_GT(bending.frequency.frequency_hz, 1000);
  EXPECT_LT(bending.frequency.frequency_hz, 1300);
  EXPECT_GT(torsion.frequency.frequency_hz, 2500);
  EXPECT_LT(torsion.frequency.frequency_hz, 3200);
  for (const auto& m : r.modes) {
    // Extrema frequency and the refined spectral peak agree within a quarter of the resolution 1/T.
    EXPECT_LT(std::abs(m.frequency.frequency_hz - m.band.peak_hz), 0.25 * r.spectrum.resolution_hz) << m.name;
    EXPECT_LT(m.frequency.std_hz, 0.05 * m.frequency.frequency_hz) << m.name;  // paper: 0.8-3 %
    EXPECT_TRUE(std::isfinite(m.alt.zeta)) << m.name;
    EXPECT_GT(m.alt.zeta, 0) << m.name;
    EXPECT_LT(m.alt.zeta, 0.05) << m.name;
    EXPECT_GT(m.fit.amplitude, 0) << m.name;
  }
  // Torsion decays enough in 5 ms for both estimators to agree; bending (ζ ~ 0.002, 6 % decay in the window) does
  // not, and the disagreement is reported rather than hidden.
  EXPECT_NEAR(torsion.fit.zeta, torsion.alt.zeta, 0.1 * torsion.alt.zeta);
  EXPECT_TRUE(has_warning(bending.warnings, "extrema in the fit window"));
  // The weaker peaks (second bending near 5.5 kHz, hourglass/higher modes) are listed, not analysed.
  ASSERT_FALSE(r.rejected_peaks.empty());
  for (const auto& p : r.rejected_peaks) EXPECT_LT(p.peak.relative_psd, options.peaks.min_relative_to_strongest);
}

TEST(SolverReference, EveryPeakKeptStillAnalysesWithoutFailing) {
  // The original failure: every detected peak analysed. Weak modes either give an answer, lose only their second
  // estimate (a warning, zeta_alt NaN) or are dropped with a warning; bending and torsion are unchanged in frequency.
  AnalysisOptions options;
  options.names = {"bending", "torsion"};
  options.peaks.min_relative_to_strongest = 0;
  const auto r = analyse_modes(reference(), options);
  ASSERT_GE(r.modes.size(), 3U);
  EXPECT_EQ(r.modes[0].name, "bending");
  EXPECT_EQ(r.modes[1].name, "torsion");
  EXPECT_GT(r.modes[2].band.peak_hz, 5000) << "the second bending mode near 5.5 kHz";
  for (const auto& m : r.modes) {
    EXPECT_TRUE(std::isfinite(m.alt.zeta) || has_warning(m.warnings, "second estimator failed")) << m.name;
  }
}

TEST(SolverReference, MaxModesKeepsTheLowest) {
  AnalysisOptions options;
  options.peaks.min_relative_to_strongest = 0;
  options.peaks.max_modes = 2;
  const auto r = analyse_modes(reference(), options);
  ASSERT_EQ(r.modes.size(), 2U);
  EXPECT_LT(r.modes[0].band.peak_hz, 1300);
  EXPECT_TRUE(std::any_of(r.rejected_peaks.begin(), r.rejected_peaks.end(),
                          [](const RejectedPeak& p) { return p.reason.find("max_modes") != std::string::npos; }));
}

TEST(SolverReference, FrequencyBandLimitsSelectModes) {
  AnalysisOptions options;
  options.names = {"torsion"};
  options.peaks.min_frequency_hz = 2000;  // --fmin: torsion first (then the second bending mode, 4 % of it)
  const auto r = analyse_modes(reference(), options);
  ASSERT_GE(r.modes.size(), 1U);
  EXPECT_GT(r.modes[0].frequency.frequency_hz, 2500);
  EXPECT_DOUBLE_EQ(r.modes[0].fit_window.begin, 0.0005) << "named torsion: the paper's torsion windows";
  EXPECT_DOUBLE_EQ(r.modes[0].frequency_window.begin, 0.001);
  options.peaks.min_frequency_hz = 0;
  options.peaks.max_frequency_hz = 2000;  // --fmax: bending alone
  options.names = {"bending"};
  const auto b = analyse_modes(reference(), options);
  ASSERT_EQ(b.modes.size(), 1U);
  EXPECT_LT(b.modes[0].frequency.frequency_hz, 1300);
}
