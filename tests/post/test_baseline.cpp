// tamale-post damping --baseline (post/baseline.hpp): an in-flow record that is the impulse's free decay plus motion
// the passage forces by itself (the reference rotor's torsion band, cases/transonic-rotor/README.md "In flow") gives a
// wrong zeta_a by eq. (22); less an unimpulsed baseline run from the same state it gives the decay's known zeta_a.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "post/baseline.hpp"
#include "post/damping.hpp"
#include "post/error.hpp"
#include "tests/post/synthetic.hpp"

using namespace tamale::post;

namespace {

constexpr double kRecord = 0.006;  // the torsion study's record (fit window 0.5-6 ms, paper p. 9)

// The passage's own forcing near the torsion band: a growing 2400 Hz response (about 4e-5 m by 6 ms, as the
// reference rotor's flowing passage drives its blade) and a weaker 2300 Hz one, on the relaxed offset.
double forced(double t) {
  const double w1 = 2 * std::numbers::pi * 2400, w2 = 2 * std::numbers::pi * 2300;
  return 4e-5 * (t / kRecord) * std::sin(w1 * t + 0.7) + 1e-5 * std::sin(w2 * t + 2.1);
}

Series with_metadata(Series s, const std::string& source, const std::string& medium, const std::string& mode) {
  s.source = source;
  s.metadata = {{"medium", medium}, {"rpm", "20000"}, {"impulse_mode", mode}};
  return s;
}

synthetic::SyntheticSignal torsion(double frequency_hz, double zeta, std::uint32_t seed) {
  synthetic::SyntheticSignal s;
  s.modes = {{frequency_hz, zeta, 1.5e-4}};
  s.duration = kRecord;
  s.seed = seed;
  return s;
}

// The baseline: the forced motion alone. Its noise (seed 21) stands for the deterministic numerical content both
// in-flow runs share (they start from one relaxed.bin and march the same passage), so the flow run has the same.
Series baseline_run(double dt = 2e-6, double shift = 0, double noise = 1e-6) {
  auto sig = torsion(2480, 0.0, 21);
  sig.modes.clear();
  sig.dt = dt;
  sig.noise = noise;
  Series s = sig.series();
  for (std::size_t i = 0; i < s.t.size(); ++i) s.columns[0][i] += forced(s.t[i]) + shift;
  return with_metadata(s, "baseline/history.csv", "flow", "none");
}

// The impulsed in-flow run: the forced motion plus the decay at 2480 Hz, zeta_tot = zeta_v + 0.0043.
Series flow_run(double noise = 1e-6) {
  auto decay = torsion(2480, 0.0253, 21);
  decay.noise = noise;
  Series s = decay.series();
  for (std::size_t i = 0; i < s.t.size(); ++i) s.columns[0][i] += forced(s.t[i]);
  return with_metadata(s, "flow/history.csv", "flow", "torsion");
}

Series vacuum_run() { return with_metadata(torsion(2632, 0.0210, 23).series(), "vacuum/history.csv", "vacuum", "torsion"); }

AnalysisOptions torsion_only() {
  AnalysisOptions o;
  o.names = {"torsion"};
  o.peaks.max_modes = 1;
  return o;
}

}  // namespace

TEST(Baseline, SubtractingTheUnimpulsedRunRecoversTheFreeDecaysAerodynamicDamping) {
  const double exact = 0.0253 - 0.0210;
  const auto raw = analyse_damping(vacuum_run(), flow_run(), torsion_only());
  const auto net = analyse_damping(vacuum_run(), subtract_baseline(flow_run(), baseline_run()), torsion_only());
  ASSERT_EQ(raw.modes.size(), 1U);
  ASSERT_EQ(net.modes.size(), 1U);
  const auto& r = raw.modes[0];
  const auto& n = net.modes[0];
  std::printf("zeta_a exact %.5f | without baseline %.5f +- %.1e (%+.0f %%), pencil %.5f | with baseline %.5f +- %.1e "
              "(%+.1f %%), pencil %.5f (%+.1f %%)\n",
              exact, r.zeta_aero, r.zeta_aero_std, 100 * (r.zeta_aero / exact - 1), r.zeta_aero_alt, n.zeta_aero,
              n.zeta_aero_std, 100 * (n.zeta_aero / exact - 1), n.zeta_aero_alt, 100 * (n.zeta_aero_alt / exact - 1));
  // The forcing spoils eq. (22) without the baseline (else this test shows nothing) ...
  EXPECT_GT(std::abs(r.zeta_aero - exact), 0.25 * exact);
  // ... and the difference of the runs is the decay alone: the same 5 % of zeta_a as the clean pair of test_damping.
  EXPECT_NEAR(n.zeta_aero, exact, 0.05 * exact);
  EXPECT_NEAR(n.zeta_aero_alt, exact, 0.05 * exact);
  EXPECT_FALSE(net.interface_work.available);
  EXPECT_NE(net.interface_work.note.find("quadratic"), std::string::npos) << net.interface_work.note;
  bool noted = false;
  for (const auto& note : net.notes) noted |= note.find("less the unimpulsed baseline baseline/history.csv") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(Baseline, TheDifferenceIsTakenOnTheRunsGridWhateverTheBaselinesSampling) {
  // A baseline sampled every 1.5 us is resampled onto the run's 2 us grid by the natural spline: its error on 2400 Hz
  // sampled 278 times a period is O(p^-4) of the amplitude inside (about 1e-13 m on 5e-5 m of forcing), and the natural
  // ends (zero curvature where the signal has some) leave about 5e-11 m in the first and last samples; a linear
  // interpolation would be off by about 3e-9 m everywhere. So the difference equals the same-grid one to 3e-10 m.
  const auto same = subtract_baseline(flow_run(0), baseline_run(2e-6, 0, 0));
  const auto fine = subtract_baseline(flow_run(0), baseline_run(1.5e-6, 0, 0));
  ASSERT_EQ(same.t.size(), fine.t.size());
  double worst = 0;
  for (std::size_t i = 0; i < same.t.size(); ++i)
    worst = std::max(worst, std::abs(same.columns[0][i] - fine.columns[0][i]));
  std::printf("resampled baseline: largest difference from the same-grid one %.2e m\n", worst);
  EXPECT_LT(worst, 3e-10);
  EXPECT_EQ(same.names, std::vector<std::string>{"tip_le_normal"});
  EXPECT_EQ(same.metadata.at("baseline"), "baseline/history.csv");
}

TEST(Baseline, RefusesABaselineThatIsNotTheRunsUnimpulsedTwin) {
  const auto expect_refused = [](const Series& baseline, const std::string& why) {
    try {
      (void)subtract_baseline(flow_run(), baseline);
      ADD_FAILURE() << "accepted: " << why;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("flow/history.csv less baseline"), std::string::npos) << what;
      EXPECT_NE(what.find(why), std::string::npos) << what;
    }
  };
  auto impulsed = baseline_run();
  impulsed.metadata["impulse_mode"] = "bending";
  expect_refused(impulsed, "without impulse");
  auto vacuum = baseline_run();
  vacuum.metadata["medium"] = "vacuum";
  expect_refused(vacuum, "not a flow run");
  auto slower = baseline_run();
  slower.metadata["rpm"] = "10000";
  expect_refused(slower, "rpm");
  auto short_run = baseline_run();
  short_run.t.resize(short_run.t.size() / 2);
  short_run.columns[0].resize(short_run.t.size());
  expect_refused(short_run, "time.end_s >=");
  auto two_short = baseline_run();  // two samples short: refused
  two_short.t.resize(two_short.t.size() - 2);
  two_short.columns[0].resize(two_short.t.size());
  expect_refused(two_short, "time.end_s >=");
  // A baseline whose grid ends 0.54 of a sample early (as a run continued from restart.bin resumed on its own grid
  // did) is the run's twin: accepted.
  auto offset = baseline_run();
  for (double& t : offset.t) t -= 0.54 * offset.dt;
  offset.t.front() = 0.0;
  EXPECT_NO_THROW((void)subtract_baseline(flow_run(), offset));
  expect_refused(baseline_run(2e-6, 1e-6), "do not start from one state");  // another relaxed state: 1 um apart
}
