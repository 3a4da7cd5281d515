// The in-flow study of cases/transonic-rotor/flow.toml (issue 12, paper p. 6-8) on the coarse passage: the flow about
// the held blade, the blade released and relaxed in the flowing air, the impulse at t = 0; relaxed.bin continues it;
// the air damps the blade (ζ_a > 0 by the paper's method and the energy the air takes, eq. 22), also less an unimpulsed
// baseline run from the same relaxed state (tamale-post damping --baseline).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "post/series.hpp"

namespace {

const std::string kSrc = TAMALE_SOURCE_DIR;
const std::string kBin = TAMALE_BIN_DIR;
// The coarse blade (4 x 8 x 2) with the paper's eq. (15) at Q = 0.10: on these flat elements it damps the bending
// mode at ζ_v ≈ 0.2 (measured), so the vibration is gone within the 4 ms record.
const std::string kCoarseBlade = " --set mesh.span_elements=4 --set mesh.chord_elements=8";
const std::string kCoarse = kCoarseBlade +
                            " --set fluid.mesh.upstream_elements=3 --set fluid.mesh.downstream_elements=3"
                            " --set fluid.mesh.suction_elements=3 --set fluid.mesh.pressure_elements=3";
// The held-blade phase long enough for the coarse passage's start-up (steady_test: ~2 ms), a relaxation to 1 % of the
// centripetal load (the coarse blade's first stops), and a bending impulse at the paper's amplitude regime.
const std::string kPhases =
    " --set fsi.steady_time_s=4e-3 --set output.average_window_s=1e-3 --set relax.residual_tolerance=1e-2"
    " --set relax.max_time_s=5e-3";

std::string out_dir(const std::string& name) { return "/tmp/tamale_inflow_" + name + "_" + std::to_string(::getpid()); }

int run(const std::string& args) {
  const std::string cmd = kBin + "/tamale run " + args + " -q > /dev/null 2>&1";
  return std::system(cmd.c_str());
}

nlohmann::json run_json(const std::string& dir) {
  std::ifstream in(dir + "/run.json");
  return nlohmann::json::parse(in);
}

bool exists(const std::string& p) { return std::ifstream(p).good(); }

// A JSON number, NaN when absent or null (tamale-post writes null for a failed estimate).
double number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
}

// One in-flow run shared by the checks below (the phases are the expensive part; ctest runs each TEST in a process
// of its own, so the checks are one TEST).
struct InFlowRun {
  std::string dir = out_dir("flow");
  int rc;
  InFlowRun()
      : rc(run(kSrc + "/cases/transonic-rotor/flow.toml -o " + dir + kCoarse + kPhases +
               " --threads 1 --set time.end_s=3.5e-3 --set output.history_interval_s=5e-6")) {}
};

void held_then_relaxed_then_impulsed(const InFlowRun& r) {
  SCOPED_TRACE("held_then_relaxed_then_impulsed");
  for (const char* f : {"steady.csv", "relax.csv", "relaxed.bin", "history.csv", "run.json", "fields.pvd", "steady.pvd"})
    EXPECT_TRUE(exists(r.dir + "/" + f)) << f;
  const auto j = run_json(r.dir);
  const auto& pre = j.at("pre_impulse");
  EXPECT_TRUE(pre.at("relax").at("converged").get<bool>());
  EXPECT_LT(pre.at("relax").at("residual").get<double>(), 1e-2);
  EXPECT_NEAR(pre.at("steady_phase").at("time_s").get<double>(), 4e-3, 1e-12);
  // Paper p. 6: "no noticeable change in the steady aerodynamics" as the blade relaxes (issue 12: within 0.5 %). The
  // coarse blade bends as far as the full one (tip LE 1.2 mm) on a passage a third as fine: its pressure ratio rises
  // 1.0 % as it relaxes (held 1.3371 on the air's step, relaxed 1.3511 on the common step; measured). The held
  // phase read 0.8 % high before the remap's gap velocity on the blade was closed before the next level's forces
  // (solver/README.md, "What the bias was"), which hid it (+0.16 % then). Bound: the coarse limit cycle's ~1 % swing.
  EXPECT_LT(std::fabs(pre.at("design_point_change").at("mdot").get<double>()), 5e-3);
  EXPECT_LT(std::fabs(pre.at("design_point_change").at("pt_ratio").get<double>()), 1.5e-2);
  // History: the vacuum run's blade columns from t = 0 (the impulse), starting at the relaxed tip displacement.
  const auto h = tamale::post::read_series(r.dir, 20);
  EXPECT_EQ(h.t.front(), 0.0);
  EXPECT_EQ(h.metadata.at("medium"), "flow");
  EXPECT_EQ(h.metadata.at("impulse_mode"), "bending");
  const double le = j.at("steady_tip_normal_displacement_m").at("leading_edge").get<double>();
  EXPECT_NEAR(h.column("tip_le_normal").front(), le, 1e-9 * std::fabs(le));  // history.csv: 10 digits
  std::printf("coarse in flow: relaxed tip LE %.5f cm, mid %.5f cm, TE %.5f cm; %g stops, %.3f ms, residual %.2e\n",
              100 * le, 100 * j["steady_tip_normal_displacement_m"]["midchord"].get<double>(),
              100 * j["steady_tip_normal_displacement_m"]["trailing_edge"].get<double>(),
              pre["relax"]["stops"].get<double>(), 1e3 * pre["relax"]["time_s"].get<double>(),
              pre["relax"]["residual"].get<double>());
}

void the_air_bends_the_blade_further_toward_its_suction_side(const InFlowRun& r) {
  SCOPED_TRACE("the_air_bends_the_blade_further_toward_its_suction_side");
  // Table 3 (paper): positive toward the suction side; in flow beyond vacuum at every probe. The coarse vacuum blade
  // relaxed to the same force residual.
  const std::string vac = out_dir("vacuum");
  ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/vacuum.toml -o " + vac + kCoarseBlade +
                " --set relax.residual_tolerance=1e-2 --set relax.tolerance=1e-4 --set time.end_s=1e-4"),
            0);
  const auto jv = run_json(vac)["steady_tip_normal_displacement_m"];
  const auto jf = run_json(r.dir)["steady_tip_normal_displacement_m"];
  for (const char* k : {"leading_edge", "midchord"}) {
    std::printf("%s: vacuum %.5f cm, flow %.5f cm\n", k, 100 * jv[k].get<double>(), 100 * jf[k].get<double>());
    EXPECT_GT(jf[k].get<double>(), jv[k].get<double>() + 1e-5) << k;  // by more than 0.001 cm
  }
}

void continues_from_the_relaxed_state(const InFlowRun& r) {
  SCOPED_TRACE("continues_from_the_relaxed_state");
  // Same case and impulse from relaxed.bin: the same rows, bit for bit (the pre-impulse phases are skipped).
  const std::string b = out_dir("from_relaxed");
  ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/flow.toml -o " + b + kCoarse + kPhases +
                " --threads 1 --set time.end_s=4e-4 --set output.history_interval_s=5e-6 --restart " + r.dir +
                "/relaxed.bin"),
            0);
  EXPECT_FALSE(exists(b + "/relax.csv"));
  auto rows = [](const std::string& dir) {  // the data lines of history.csv
    std::ifstream in(dir + "/history.csv");
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && line[0] != '#') out.push_back(line);
    return out;
  };
  const auto ra = rows(r.dir), rb = rows(b);
  ASSERT_GT(rb.size(), 50u);
  ASSERT_GE(ra.size(), rb.size());
  // Row 1 is t = 0: its slide_momentum_residual is of the step before (the relaxation's, or none); the last row is
  // where the shorter run lands its final step on its own end time.
  for (std::size_t i = 2; i + 1 < rb.size(); ++i) ASSERT_EQ(rb[i], ra[i]) << "row " << i;
  const auto ha = tamale::post::read_series(r.dir, 20), hb = tamale::post::read_series(b, 20);
  for (const char* col : {"tip_le_normal", "tip_mid_normal", "tip_te_normal", "mdot_out", "energy_solid_strain"})
    EXPECT_EQ(hb.column(col).front(), ha.column(col).front()) << col;
  // It reports the phases it started from.
  EXPECT_TRUE(run_json(b).contains("pre_impulse"));
  // Another impulse from the same relaxed state takes its own load shape (eq. 21), not the file's (eq. 20).
  const std::string c = out_dir("torsion_from_relaxed");
  ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/flow.toml -o " + c + kCoarse + kPhases +
                " --threads 1 --set impulse.mode=torsion --set time.end_s=1.5e-4 --set output.history_interval_s=5e-6"
                " --restart " + r.dir + "/relaxed.bin"),
            0);
  const auto hc = tamale::post::read_series(c, 20);
  EXPECT_EQ(hc.metadata.at("impulse_mode"), "torsion");
  EXPECT_NE(hc.column("work_external").back(), ha.column("work_external")[hc.size() - 1]);
  EXPECT_NE(hc.column("tip_te_normal").back(), ha.column("tip_te_normal")[hc.size() - 1]);
}

// tamale-post damping of the coarse bending pair (`extra`: more options), its one mode's JSON; null (and a test
// failure) when tamale-post fails.
nlohmann::json coarse_bending_damping(const std::string& vac, const std::string& flow, const std::string& extra,
                                      const std::string& name, const std::string& window = "0.3e-3:3.3e-3") {
  const std::string json = out_dir(name) + ".json";
  const std::string cmd = kBin + "/tamale-post damping --vacuum " + vac + " --flow " + flow + extra +
                          " --names bending --max-modes 1 --window bending=" + window + " --freq-window bending=" +
                          window + " --json " + json + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    ADD_FAILURE() << cmd;
    return nullptr;
  }
  std::ifstream in(json);
  return nlohmann::json::parse(in).at("modes").at(0);
}

void the_air_takes_energy_from_the_vibrating_blade(const InFlowRun& r) {
  SCOPED_TRACE("the_air_takes_energy_from_the_vibrating_blade");
  const auto h = tamale::post::read_series(r.dir, 20);
  // Over whole cycles after the impulse (0.1 ms) the air does net negative work on the blade: aerodynamic damping
  // (ζ_a > 0). Whole cycles, from an upward crossing of the relaxed tip position to the last one: over part of a cycle
  // the steady air load works on the vibration's displacement (+-5e-3 J here, twice per period).
  const auto& w = h.column("interface_work");
  const auto& x = h.column("tip_le_normal");
  std::vector<double> cross_t, cross_w;
  for (std::size_t i = 1; i < h.size(); ++i) {
    const double a = x[i - 1] - x.front(), b = x[i] - x.front();
    if (h.t[i - 1] > 0.3e-3 && a < 0 && b >= 0) {
      const double s = a / (a - b);
      cross_t.push_back(h.t[i - 1] + s * (h.t[i] - h.t[i - 1]));
      cross_w.push_back(w[i - 1] + s * (w[i] - w[i - 1]));
    }
  }
  ASSERT_GE(cross_t.size(), 2u);  // at least one whole cycle
  const double lost = cross_w.front() - cross_w.back(), given = h.column("work_external").back();
  std::printf("impulse work %.3e J; the air's work on the blade over %zu cycles (%.3f-%.3f ms): %.3e J\n", given,
              cross_t.size() - 1, 1e3 * cross_t.front(), 1e3 * cross_t.back(), -lost);
  EXPECT_GT(lost, 0.0);
  EXPECT_LT(lost, given);
  // tamale-post damping against a vacuum run of the same impulse: ζ_a = ζ_tot − ζ_v > 0 (eq. 22).
  const std::string vac = out_dir("vacuum_impulse");
  ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/vacuum.toml -o " + vac + kCoarseBlade +
                " --set relax.residual_tolerance=1e-2 --set relax.tolerance=1e-4 --set impulse.force_n=1"
                " --set time.end_s=3.5e-3"),
            0);
  const auto m = coarse_bending_damping(vac, r.dir, "", "damping");
  ASSERT_TRUE(m.is_object());
  std::printf("coarse bending: zeta_v %.5f zeta_tot %.5f; zeta_a: paper's method %.5f, pencil %.5f, interface work %.5f\n",
              m.at("zeta_vacuum").get<double>(), m.at("zeta_flow").get<double>(), m.at("zeta_aero").get<double>(),
              number(m, "zeta_aero_alt"), number(m, "zeta_aero_interface_work"));
  // The paper's method (eq. 22, a small difference of two large ζ on this coarse blade) and the energy the air takes
  // (independent of the vacuum run) agree on the sign: the air damps the bending mode.
  EXPECT_GT(m.at("zeta_aero").get<double>(), 0.0);
  EXPECT_GT(number(m, "zeta_aero_interface_work"), 0.0);
}

void a_baseline_takes_out_the_passages_own_motion(const InFlowRun& r) {
  SCOPED_TRACE("a_baseline_takes_out_the_passages_own_motion");
  // The unimpulsed run from the same relaxed state (impulse.mode = none): the blade moves only as the flowing passage
  // drives it (post/baseline.hpp), and tamale-post damping --baseline analyses the impulsed run less it.
  const std::string b = out_dir("baseline");
  ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/flow.toml -o " + b + kCoarse + kPhases +
                " --threads 1 --set impulse.mode=none --set time.end_s=3.5e-3 --set output.history_interval_s=5e-6"
                " --restart " + r.dir + "/relaxed.bin"),
            0);
  const auto hf = tamale::post::read_series(r.dir, 20), hb = tamale::post::read_series(b, 20);
  EXPECT_EQ(hb.metadata.at("impulse_mode"), "none");
  const auto& xf = hf.column("tip_le_normal");
  const auto& xb = hb.column("tip_le_normal");
  EXPECT_EQ(xb.front(), xf.front());  // one relaxed state, bit for bit
  double moved_f = 0, moved_b = 0;    // over the first 0.5 ms, where the impulse response is largest
  for (std::size_t i = 0; i < std::min(hf.size(), hb.size()) && hf.t[i] <= 0.5e-3; ++i) {
    moved_f = std::max(moved_f, std::fabs(xf[i] - xf.front()));
    moved_b = std::max(moved_b, std::fabs(xb[i] - xb.front()));
  }
  std::printf("tip LE motion over 0.5 ms: impulsed %.3e m, baseline %.3e m\n", moved_f, moved_b);
  EXPECT_GT(moved_b, 0.0);              // the passage does drive the blade
  EXPECT_LT(moved_b, 0.1 * moved_f);    // much less than the 1 N impulse does (measured: 3 %)
  const auto m = coarse_bending_damping(out_dir("vacuum_impulse"), r.dir, " --baseline " + b, "damping_baseline");
  ASSERT_TRUE(m.is_object());
  std::printf("coarse bending less the baseline: zeta_a: paper's method %.5f, pencil %.5f\n",
              m.at("zeta_aero").get<double>(), number(m, "zeta_aero_alt"));
  EXPECT_GT(m.at("zeta_aero").get<double>(), 0.0);
  EXPECT_TRUE(std::isnan(number(m, "zeta_aero_interface_work")));  // n/a less a baseline
}

void subcycled_the_blade_is_not_struck_once_per_air_step(const InFlowRun& r) {
  SCOPED_TRACE("subcycled_the_blade_is_not_struck_once_per_air_step");
  // The baseline above is subcycled (flow.toml's time.subcycle, issue 14), continued from the relaxed.bin of the
  // relaxation's common step; here beside the same baseline on the paper's common step. The gap velocity the air's
  // remap leaves at the slaves once per air step is closed on them and its reaction spread over the step
  // (lagrange/subcycle.cpp): the blade, which should stay put, dissipates in eq. (15) about what it does on the common
  // step (measured 1.7 times over 3.5 ms). Struck on the first substep instead, its high modes rang: 26 times over 2 ms.
  const std::string s = out_dir("baseline"), b = out_dir("baseline_common_step");
  ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/flow.toml -o " + b + kCoarse + kPhases +
                " --threads 1 --set impulse.mode=none --set time.end_s=3.5e-3 --set output.history_interval_s=5e-6"
                " --set time.subcycle=false --restart " + r.dir + "/relaxed.bin"),
            0);
  const auto hb = tamale::post::read_series(b, 20), hs = tamale::post::read_series(s, 20);
  const double heat_b = hb.column("work_solid_hourglass").back(), heat_s = hs.column("work_solid_hourglass").back();
  const double balance = run_json(s)["coupled"]["energy_J"]["balance"].get<double>();
  std::printf("unimpulsed blade, 3.5 ms: hourglass work %.3e J subcycled, %.3e J common step; energy balance %.1e J\n",
              heat_s, heat_b, balance);
  EXPECT_GT(run_json(s)["coupled"]["substeps"].get<int>(), 10);
  EXPECT_FALSE(run_json(b)["coupled"]["subcycle"].get<bool>());
  EXPECT_EQ(run_json(s)["coupled"]["slide_surface"]["direct_solves"].get<long>(), 0);  // K solved iteratively throughout
  EXPECT_LT(heat_s, 3.0 * heat_b);
  EXPECT_LT(std::fabs(balance), 1e-10);
}

TEST(InFlow, CoarsePassageStudy) {
  const InFlowRun r;
  ASSERT_EQ(r.rc, 0);
  held_then_relaxed_then_impulsed(r);
  the_air_bends_the_blade_further_toward_its_suction_side(r);
  continues_from_the_relaxed_state(r);
  the_air_takes_energy_from_the_vibrating_blade(r);
  a_baseline_takes_out_the_passages_own_motion(r);  // after it: uses its vacuum run
  subcycled_the_blade_is_not_struck_once_per_air_step(r);  // after it: compares with its baseline
}

}  // namespace

// Issue 13: the undamped (assumed-strain) blade in flow. Its kinetic-energy stops stall: the flow keeps its high modes
// ringing, a stop fires every ~8 steps at their peaks and the bending mode never gathers speed (measured on this
// passage after a 4 ms held phase: 8,404 stops in 2 ms, residual 0.024, the tip LE creeping 6e-8 m per 0.1 ms).
// relax.method = "damped", critical at the blade's bending frequency (1387 Hz: the coarse assumed-strain blade at
// 20,000 rpm in vacuum, cases/transonic-rotor/README.md), settles it as e^{−ω₁t}: below the case's 5e-3 of the
// centripetal load within 2 ln(1/5e-3)/ω₁ ≈ 1.2 ms, with no stop, the air bending the blade further toward its suction
// side than the same blade relaxed in vacuum.
TEST(InFlow, DampedRelaxationSettlesTheUndampedBlade) {
  const std::string as = " --set structure.hourglass=assumed_strain";
  const std::string f = out_dir("damped"), v = out_dir("damped_vacuum"), m = out_dir("damped_modal");
  // No relax.damping_frequency_hz: the run takes the blade's lowest frequency about its state at release from the
  // modal analysis of the solid alone (the air's nodes left out), which must be the vacuum blade's at that state.
  ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/flow.toml -o " + f + kCoarse + as +
                " --threads 1 --set fsi.steady_time_s=1e-3 --set output.average_window_s=2e-4"
                " --set relax.method=damped --set relax.max_time_s=1.5e-3 --set time.end_s=1e-5"),
            0);
  ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/vacuum.toml -o " + v + kCoarseBlade + as +
                " --set relax.residual_tolerance=1e-2 --set relax.tolerance=1e-4 --set time.end_s=1e-5"),
            0);
  ASSERT_EQ(std::system((kBin + "/tamale modal " + kSrc + "/cases/transonic-rotor/vacuum.toml -o " + m + kCoarseBlade + as +
                         " --rpm 20000 --set relax.enabled=false -q > /dev/null 2>&1").c_str()),
            0);
  std::ifstream modes_in(m + "/modes.json");
  const double f_modal = nlohmann::json::parse(modes_in)["speeds"][0]["modes"][0]["frequency_hz"].get<double>();
  const auto j = run_json(f);
  const auto& relax = j.at("pre_impulse").at("relax");
  const double f_auto = relax.at("damping_frequency_hz").get<double>();
  EXPECT_EQ(relax.at("damping_frequency_from"), "modal analysis at release");
  EXPECT_NEAR(f_auto, f_modal, 1e-9 * f_modal);
  // At release the blade has no centrifugal prestress yet: below the relaxed blade's 1387 Hz (tamale modal), so the
  // damping is about 0.87 of critical for the relaxing mode, and it converges at the rate ω_auto.
  EXPECT_LT(f_auto, 1387.0);
  EXPECT_GT(f_auto, 0.8 * 1387.0);
  const double omega1 = 2 * M_PI * f_auto;
  std::printf("damped in flow (%.1f Hz from the modal analysis): %g stops, %.3f ms, residual %.2e; design point "
              "%+.3f %% mdot, %+.3f %% pt ratio\n",
              f_auto, relax["stops"].get<double>(), 1e3 * relax["time_s"].get<double>(), relax["residual"].get<double>(),
              100 * j["pre_impulse"]["design_point_change"]["mdot"].get<double>(),
              100 * j["pre_impulse"]["design_point_change"]["pt_ratio"].get<double>());
  EXPECT_TRUE(relax.at("converged").get<bool>());
  EXPECT_EQ(relax.at("stops").get<double>(), 0.0);
  EXPECT_LT(relax.at("residual").get<double>(), 5e-3);
  EXPECT_LT(relax.at("time_s").get<double>(), 2 * std::log(1 / 5e-3) / omega1);
  // The 1 ms held phase is the passage's start-up, not yet its design point (mass flow still 10 % off), so the design
  // point is not tested here (after the 4 ms held phase: +0.05 % mass flow, +0.14 % pressure ratio, 0.68 ms).
  const auto jv = run_json(v)["steady_tip_normal_displacement_m"];
  const auto jf = j["steady_tip_normal_displacement_m"];
  for (const char* k : {"leading_edge", "midchord"}) {
    std::printf("%s: vacuum %.5f cm, flow %.5f cm\n", k, 100 * jv[k].get<double>(), 100 * jf[k].get<double>());
    EXPECT_GT(jf[k].get<double>(), jv[k].get<double>() + 1e-5) << k;
  }
}

// Issue 14: the subcycled in-flow run against the paper's common step, on the aerodynamic damping. The coarse blade
// assumed-strain (ζ_v ≈ 0, so ζ_a ≈ ζ_tot is well conditioned; eq. (15) damps the coarse bending mode at ζ_v ≈ 0.2),
// from one relaxed state (the viscous blade relaxed in the flow), 1 N bending impulse, 6 ms, each run less its own
// unimpulsed baseline. Measured: the subcycled ζ_a 1.2 % (paper's method) and 1.0 % (pencil) below the common step's;
// before the remap's gap velocity on the blade was closed before the next level's gas forces, 6.2 % and 7.9 % below
// (solver/README.md, "What the bias was"). Bound 3 % (the issue: 2 % on the full model, where it is 0.2 %).
TEST(InFlow, SubcycledBendingDampingMatchesTheCommonStep) {
  const std::string relax = out_dir("sub_relax");
  ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/flow.toml -o " + relax + kCoarse + kPhases +
                " --threads 1 --set time.end_s=1e-5"),
            0);
  const std::string record = " --set structure.hourglass=assumed_strain --set time.end_s=6e-3"
                             " --set output.history_interval_s=5e-6 --threads 1";
  const std::string as = record + " --restart " + relax + "/relaxed.bin";
  const std::string vac = out_dir("sub_vacuum");
  ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/vacuum.toml -o " + vac + kCoarseBlade + record +
                " --set relax.method=damped --set relax.residual_tolerance=1e-2 --set impulse.force_n=1"),
            0);
  nlohmann::json m[2];
  for (int subcycled = 0; subcycled < 2; ++subcycled) {
    const std::string tag = subcycled ? "sub" : "common";
    const std::string scheme = std::string(" --set time.subcycle=") + (subcycled ? "true" : "false");
    const std::string f = out_dir(tag + "_flow"), b = out_dir(tag + "_baseline");
    ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/flow.toml -o " + f + kCoarse + as + scheme), 0);
    ASSERT_EQ(run(kSrc + "/cases/transonic-rotor/flow.toml -o " + b + kCoarse + as + scheme + " --set impulse.mode=none"),
              0);
    m[subcycled] = coarse_bending_damping(vac, f, " --baseline " + b, tag + "_damping", "0.5e-3:5.4e-3");
    ASSERT_TRUE(m[subcycled].is_object());
  }
  const double c = m[0].at("zeta_aero").get<double>(), s = m[1].at("zeta_aero").get<double>();
  const double cp = number(m[0], "zeta_aero_alt"), sp = number(m[1], "zeta_aero_alt");
  std::printf("coarse assumed-strain bending, zeta_a less baseline: common step %.5f (pencil %.5f), subcycled %.5f "
              "(pencil %.5f): %+.2f %% / %+.2f %%\n", c, cp, s, sp, 100 * (s - c) / c, 100 * (sp - cp) / cp);
  EXPECT_GT(c, 0.0);
  EXPECT_NEAR(s, c, 0.03 * c);
  EXPECT_NEAR(sp, cp, 0.03 * cp);
}
