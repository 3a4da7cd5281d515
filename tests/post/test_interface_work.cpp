// The third zeta_a estimator (post/interface_work.hpp) on synthetic coupled histories with a known answer: the tip
// signal of damped modes (total damping zeta_tot = zeta_v + zeta_a), the blade energy sum_k beta_k a_k(t)^2 with an
// imperfect kinetic/strain exchange at 2 omega_k and a static level, and the interface work the air does,
// -sum_k int 2 zeta_a,k omega_k E_k dt, plus the steady load's work on the oscillating blade (linear in the
// amplitude, 40-100 times the damping work). Run `tamale_post_verification --gtest_filter='InterfaceWork*'`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "post/compare.hpp"
#include "post/damping.hpp"
#include "post/error.hpp"
#include "post/interface_work.hpp"
#include "tests/post/coupled.hpp"
#include "tests/post/synthetic.hpp"

using namespace tamale::post;
using synthetic::Coupled;

namespace {

Coupled two_modes() {
  Coupled c;
  c.modes = {{1310, 0.002, 0.0013, 3.0e-4, 1.2e4}, {2670, 0.021, 0.0043, 1.5e-4, 3.0e4}};
  return c;
}

double percent(double value, double exact) { return 100 * (value / exact - 1); }

InterfaceWorkEstimate run(const Series& s, const std::vector<std::string>& names,
                          VibrationEnergy energy = VibrationEnergy::twice_kinetic) {
  AnalysisOptions options;
  options.names = names;
  const auto modes = analyse_modes(s, options);
  InterfaceWorkOptions iw;
  iw.energy = energy;
  return estimate_interface_work(s, modes, iw);
}

}  // namespace

TEST(InterfaceWork, TwoModesRecoverZetaABetaWithinOnePercent) {
  const Coupled c = two_modes();
  for (const auto energy : {VibrationEnergy::twice_kinetic, VibrationEnergy::kinetic_plus_strain}) {
  const auto est = run(c.series(), {"bending", "torsion"}, energy);
  ASSERT_TRUE(est.available) << est.note;
  EXPECT_EQ(est.energy_columns, energy == VibrationEnergy::twice_kinetic ? "2 x energy_solid_kinetic"
                                                                         : "energy_solid_kinetic + energy_solid_strain");
  std::printf("%s\n", est.energy_columns.c_str());
  ASSERT_EQ(est.modes.size(), 2U);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& m = est.modes[k];
    std::printf("%-8s zeta_a %.6f (%+.3f %%) +- %.2g (lsq %.2g, spread %.2g)  beta %.5g (%+.3f %%)\n", m.name.c_str(),
                m.zeta, percent(m.zeta, c.modes[k].zeta_a), m.zeta_std, m.zeta_lsq_std, m.zeta_spread, m.beta,
                percent(m.beta, c.modes[k].beta));
    EXPECT_NEAR(m.zeta, c.modes[k].zeta_a, 0.01 * c.modes[k].zeta_a) << m.name;
    EXPECT_NEAR(m.beta, c.modes[k].beta, 0.01 * c.modes[k].beta) << m.name;
    EXPECT_GT(m.zeta_std, 0) << m.name;
    EXPECT_LT(m.zeta_std, 0.05 * c.modes[k].zeta_a) << m.name;
  }
  // The union of the default fit windows (torsion from 0.5 ms, bending to 10 ms), its start clipped to leave the
  // smoother's half-width (T_bending / 2 + T_torsion / 2 + T_bending / 2 = 0.95 ms) after t = 0, with a warning.
  EXPECT_NEAR(est.window_begin, 1.0 / 1310 + 0.5 / 2670, 1e-5);
  EXPECT_NEAR(est.window_end, 0.010, 1e-5);
  ASSERT_EQ(est.warnings.size(), 1U);
  EXPECT_NE(est.warnings[0].find("clipped"), std::string::npos);
  EXPECT_LT(est.energy_fit_rms, 0.01);
  EXPECT_LT(est.work_change, 0);  // energy lost to the air
  }
}

TEST(InterfaceWork, UnrelaxedStartNeedsTheKineticEnergy) {
  // The blade released at t = 0 under its static load: the strain energy's static level appears after the first
  // sample, so kinetic + strain less the first sample carries it; twice the kinetic energy does not.
  Coupled c;
  c.modes = {{1310, 0.002, 0.0013, 3.0e-4, 1.2e4}};
  Series s = c.series();
  auto& strain = s.columns[3];
  ASSERT_EQ(s.names[3], "energy_solid_strain");
  strain[0] = 0;
  const auto good = run(s, {"bending"}, VibrationEnergy::twice_kinetic);
  const auto bad = run(s, {"bending"}, VibrationEnergy::kinetic_plus_strain);
  std::printf("unrelaxed start: 2 KE zeta_a %.6f (%+.3f %%), KE + strain %.6f (%+.3f %%, energy fit rms %.3g)\n",
              good.modes[0].zeta, percent(good.modes[0].zeta, 0.0013), bad.modes[0].zeta,
              percent(bad.modes[0].zeta, 0.0013), bad.energy_fit_rms);
  EXPECT_NEAR(good.modes[0].zeta, 0.0013, 0.01 * 0.0013);
  EXPECT_GT(std::abs(bad.modes[0].zeta - 0.0013), 0.1 * 0.0013);
  EXPECT_GT(bad.energy_fit_rms, 0.1);  // and its energy fit says so (warned)
  EXPECT_FALSE(bad.warnings.empty());
}

TEST(InterfaceWork, SingleModeIsWorkOverEnergyIntegral) {
  Coupled c;
  c.modes = {{1310, 0.002, 0.0013, 3.0e-4, 1.2e4}};
  const auto s = c.series();
  const auto est = run(s, {"bending"});
  ASSERT_TRUE(est.available) << est.note;
  ASSERT_EQ(est.modes.size(), 1U);
  const auto& m = est.modes[0];
  // zeta_a = -Delta W / (2 omega int E dt) over the window: the fit's constant barely moves it.
  const double direct = -est.work_change / m.energy_integral;
  std::printf("zeta_a fit %.6f (%+.3f %%), -dW/(2 w int E) %.6f (%+.3f %%) +- %.2g\n", m.zeta,
              percent(m.zeta, 0.0013), direct, percent(direct, 0.0013), m.zeta_std);
  EXPECT_NEAR(m.zeta, 0.0013, 0.01 * 0.0013);
  EXPECT_NEAR(direct, m.zeta, 0.005 * m.zeta);
  EXPECT_NEAR(m.energy_lost, -est.work_change, 0.005 * std::abs(est.work_change));
}

TEST(InterfaceWork, TorsionWindowGivenByHand) {
  const Coupled c = two_modes();
  const auto s = c.series();
  AnalysisOptions options;
  options.names = {"bending", "torsion"};
  const auto modes = analyse_modes(s, options);
  const auto est = estimate_interface_work(s, modes, {}, 0.001, 0.004);
  ASSERT_TRUE(est.available);
  EXPECT_NEAR(est.window_begin, 0.001, 1e-5);
  EXPECT_NEAR(est.window_end, 0.004, 1e-5);
  for (std::size_t k = 0; k < 2; ++k) EXPECT_NEAR(est.modes[k].zeta, c.modes[k].zeta_a, 0.02 * c.modes[k].zeta_a);
}

TEST(InterfaceWork, VacuumHistoryHasNoEstimateAndNoError) {
  const auto sig = synthetic::two_mode_signal(0.002, 0.021, 3);
  Series s = sig.series();
  s.metadata["medium"] = "vacuum";
  const std::size_t n = s.t.size();
  s.names.push_back("energy_kinetic");
  s.columns.emplace_back(n, 1e-3);
  s.names.push_back("energy_strain");
  s.columns.emplace_back(n, 2e-3);
  EXPECT_FALSE(is_flow_history(s));
  const auto cols = blade_energy_columns(s);
  ASSERT_TRUE(cols.has_value());
  EXPECT_EQ(cols->kinetic, "energy_kinetic");  // a vacuum run's energy_kinetic is the blade's
  const auto est = run(s, {"bending", "torsion"});
  EXPECT_FALSE(est.available);
  EXPECT_NE(est.note.find("vacuum"), std::string::npos) << est.note;
  // The pair still gives the two fits; the third estimate is n/a, not an error.
  const auto flow_sig = synthetic::two_mode_signal(0.0033, 0.0253, 4);
  const auto rep = analyse_damping(s, flow_sig.series());
  ASSERT_EQ(rep.modes.size(), 2U);
  EXPECT_FALSE(rep.interface_work.available);
  EXPECT_TRUE(std::isnan(rep.modes[0].zeta_aero_iw));
  EXPECT_TRUE(std::isnan(rep.modes[0].zeta_aero_iw_scaled));
  EXPECT_FALSE(rep.notes.empty());  // the scaled zeta_a is n/a: no impulse force
}

TEST(InterfaceWork, FlowEnergyKineticIsTheAirs) {
  Series s = two_modes().series();
  EXPECT_TRUE(is_flow_history(s));
  EXPECT_EQ(blade_energy_columns(s)->kinetic, "energy_solid_kinetic");
  // Without the solid columns a flow history has no blade energy, even though it has energy_kinetic.
  Series air;
  air.metadata["medium"] = "flow";
  air.names = {"energy_kinetic", "energy_strain"};
  EXPECT_FALSE(blade_energy_columns(air).has_value());
  Series unlabelled;  // no metadata, but a flow column
  unlabelled.names = {"energy_kinetic", "energy_strain", "mdot_in"};
  EXPECT_FALSE(blade_energy_columns(unlabelled).has_value());
}

TEST(InterfaceWork, NoiseWidensTheUncertaintyWhichCoversTheError) {
  Coupled clean = two_modes();
  Coupled noisy = two_modes();
  noisy.tip_noise = 2e-6;      // ~1 % of the bending amplitude
  noisy.energy_noise = 2e-5;   // ~2 % of the vibration energy, per sample
  noisy.work_noise = 2e-5;     // ~5 % of the work lost in the window, per sample
  const auto a = run(clean.series(), {"bending", "torsion"});
  for (const std::uint32_t seed : {7U, 8U, 9U}) {
    noisy.seed = seed;
    const auto b = run(noisy.series(), {"bending", "torsion"});
    ASSERT_TRUE(b.available);
    for (std::size_t k = 0; k < 2; ++k) {
      const double exact = noisy.modes[k].zeta_a, err = b.modes[k].zeta - exact;
      std::printf("seed %u %-8s zeta_a %.6f (%+.3f %%) +- %.2g (clean +- %.2g)\n", seed, b.modes[k].name.c_str(),
                  b.modes[k].zeta, percent(b.modes[k].zeta, exact), b.modes[k].zeta_std, a.modes[k].zeta_std);
      EXPECT_LT(std::abs(err), (k == 0 ? 0.03 : 0.06) * exact) << b.modes[k].name;  // torsion: 6x less energy-time
      EXPECT_LT(std::abs(err), 3 * b.modes[k].zeta_std + 0.01 * exact) << b.modes[k].name;
      EXPECT_GT(b.modes[k].zeta_std, a.modes[k].zeta_std) << b.modes[k].name;
    }
  }
}

TEST(InterfaceWork, DampingPairReportsThirdEstimateScaledAndDisagreement) {
  // A pair whose envelope zeta_a is the air's (consistent) and one whose interface work says twice that.
  Coupled vac_c = two_modes();
  for (auto& m : vac_c.modes) m.zeta_a = 0;
  Series vac = vac_c.series();
  vac.metadata["medium"] = "vacuum";
  vac.metadata["impulse_force_n"] = "2.5";
  Coupled flow_c = two_modes();
  flow_c.impulse_force_n = 2.5;
  AnalysisOptions options;
  options.names = {"bending", "torsion"};
  const auto rep = analyse_damping(vac, flow_c.series(), options);
  ASSERT_TRUE(rep.interface_work.available);
  ASSERT_EQ(rep.modes.size(), 2U);
  EXPECT_DOUBLE_EQ(rep.flow_impulse.bending, 2.5);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto& d = rep.modes[k];
    std::printf("%-8s envelope %.6f +- %.2g  pencil %.6f +- %.2g  interface work %.6f +- %.2g  scaled x%.4g: %.6f\n",
                d.name.c_str(), d.zeta_aero, d.zeta_aero_std, d.zeta_aero_alt, d.zeta_aero_alt_std, d.zeta_aero_iw,
                d.zeta_aero_iw_std, d.mass_scale, d.zeta_aero_iw_scaled);
    EXPECT_NEAR(d.zeta_aero_iw, flow_c.modes[k].zeta_a, 0.01 * flow_c.modes[k].zeta_a);
    // A_ours at 5 N = twice the flow run's A at 2.5 N; the paper's A by mode name.
    EXPECT_DOUBLE_EQ(d.amplitude_at_paper_impulse, 2 * d.flow.fit.amplitude);
    EXPECT_DOUBLE_EQ(d.paper_amplitude, k == 0 ? kPaperAmplitudeBendingM : kPaperAmplitudeTorsionM);
    EXPECT_DOUBLE_EQ(d.zeta_aero_iw_scaled, d.zeta_aero_iw * d.paper_amplitude / d.amplitude_at_paper_impulse);
  }
  const auto mentions = [](const DampingReport& r, const std::string& what) {
    for (const auto& w : r.warnings)
      if (w.find(what) != std::string::npos) return true;
    return false;
  };
  EXPECT_FALSE(mentions(rep, "zeta_a from the interface work")) << "consistent estimates flagged";
  Coupled twice = flow_c;
  for (auto& m : twice.modes) {
    m.zeta_a *= 2;
    m.zeta_v -= m.zeta_a / 2;  // same total decay, so the envelope still says zeta_a
  }
  const auto bad = analyse_damping(vac, twice.series(), options);
  EXPECT_TRUE(mentions(bad, "bending: zeta_a from the interface work"));
  EXPECT_TRUE(mentions(bad, "torsion: zeta_a from the interface work"));
}

TEST(InterfaceWork, EachModeIsScaledByTheForceOfTheImpulseTermThatLoadsIt) {
  // Eqs. (20)-(21): the bending term's force loads the bending mode, the torsion term's the torsion mode. A combined
  // impulse of 2.5 N bending and 0.5 N torsion: A at 5 N is 2 A (bending) and 10 A (torsion). A torsion-only pair whose
  // (idle) bending force differs between the runs is no impulse mismatch; a differing torsion force is.
  const auto mentions = [](const DampingReport& r, const std::string& what) {
    for (const auto& w : r.warnings)
      if (w.find(what) != std::string::npos) return true;
    return false;
  };
  Coupled vac_c = two_modes();
  for (auto& m : vac_c.modes) m.zeta_a = 0;
  Coupled flow_c = two_modes();
  flow_c.impulse_force_n = 2.5;
  AnalysisOptions options;
  options.names = {"bending", "torsion"};
  Series vac = vac_c.series();
  vac.metadata["medium"] = "vacuum";
  Series flow = flow_c.series();
  for (Series* s : {&vac, &flow}) {
    s->metadata["impulse_mode"] = "both";
    s->metadata["impulse_force_n"] = "2.5";
    s->metadata["impulse_torsion_force_n"] = "0.5";
  }
  const auto both = analyse_damping(vac, flow, options);
  ASSERT_EQ(both.modes.size(), 2U);
  EXPECT_DOUBLE_EQ(both.modes[0].scaling_force_n, 2.5);
  EXPECT_DOUBLE_EQ(both.modes[1].scaling_force_n, 0.5);
  EXPECT_DOUBLE_EQ(both.modes[0].amplitude_at_paper_impulse, 2 * both.modes[0].flow.fit.amplitude);
  EXPECT_DOUBLE_EQ(both.modes[1].amplitude_at_paper_impulse, 10 * both.modes[1].flow.fit.amplitude);
  EXPECT_FALSE(mentions(both, "impulse differs"));
  for (Series* s : {&vac, &flow}) s->metadata["impulse_mode"] = "torsion";
  vac.metadata["impulse_force_n"] = "5";  // not acting: torsion only
  const auto torsion = analyse_damping(vac, flow, options);
  EXPECT_DOUBLE_EQ(torsion.modes[0].scaling_force_n, 0.5);  // a torsion impulse loads every mode it excites
  EXPECT_FALSE(mentions(torsion, "impulse differs"));
  vac.metadata["impulse_torsion_force_n"] = "1";
  EXPECT_TRUE(mentions(analyse_damping(vac, flow, options), "torsion force: vacuum 1 N, flow 0.5 N"));
  // A history without the torsion key (older runs): the torsion force is the bending force, the key's default.
  flow.metadata.erase("impulse_torsion_force_n");
  EXPECT_DOUBLE_EQ(impulse_forces_of(flow).torsion, 2.5);
}

TEST(InterfaceWork, CompareMapsTheBladeEnergiesBetweenVacuumAndFlow) {
  // A vacuum history and a flow history of the same blade motion: the blade's kinetic energy is energy_kinetic in
  // the first and energy_solid_kinetic in the second, where energy_kinetic is the air's (1e3 J).
  const Series flow = two_modes().series();
  Series vac;
  vac.source = "synthetic-vacuum";
  vac.metadata["medium"] = "vacuum";
  vac.t = flow.t;
  vac.dt = flow.dt;
  vac.names = {"tip_le_normal", "energy_kinetic", "energy_strain"};
  vac.columns = {flow.column("tip_le_normal"), flow.column("energy_solid_kinetic"), flow.column("energy_solid_strain")};
  CompareOptions o;
  o.modes = false;
  const auto r = compare_runs(vac, flow, o);
  EXPECT_TRUE(r.ok()) << (r.problems.empty() ? "" : r.problems.front());
  bool mapped = false;
  for (const auto& d : r.checked) mapped = mapped || d.quantity.find("energy_kinetic / B's energy_solid_kinetic") == 8;
  EXPECT_TRUE(mapped);
  // The other way round the air's energy_kinetic is left out, not held against the blade's.
  const auto back = compare_runs(flow, vac, o);
  EXPECT_TRUE(back.ok()) << (back.problems.empty() ? "" : back.problems.front());
  bool air_noted = false;
  for (const auto& n : back.notes) air_noted = air_noted || n.find("'energy_kinetic' of A is the air's") != std::string::npos;
  EXPECT_TRUE(air_noted);
}
