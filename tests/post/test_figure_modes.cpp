// tamale-post figures fits its per-mode figures with the options of tamale-post damping (FigureOptions::analysis,
// the CLI's --mode-names, --max-modes, --window, ...). The pair: a bending impulse at 20,000 rpm, in vacuum and in
// flow (with the blade energy and interface_work columns, so the interface-work figure is drawn), whose records also
// carry a weak second mode at 2670 Hz. By default the figures find and fit both modes; with the mode names
// "bending" and max_modes 1, every ζ the figures print (Fig. 7's caption, the interface-work fit label, Fig. 6's
// peak labels) must be the damping analysis' with the same options, and no second mode may appear.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "post/baseline.hpp"
#include "post/damping.hpp"
#include "post/figures.hpp"
#include "post/series.hpp"
#include "tests/post/coupled.hpp"
#include "tests/post/synthetic.hpp"
#include "tests/render/scratch.hpp"

namespace fs = std::filesystem;
using namespace tamale::post;

namespace {

// The process's scratch directory is removed when it ends.
const auto* const kCleanup = tamale::test::remove_scratch_at_exit("tamale_figure_modes_");

struct Pair {
  fs::path vacuum, flow;
};

fs::path scratch(const std::string& name) {
  const fs::path d = tamale::test::scratch_root("tamale_figure_modes_") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_history(const fs::path& dir, Series s, const std::string& medium) {
  s.metadata["medium"] = medium;
  s.metadata["impulse_mode"] = "bending";
  s.metadata["rpm"] = "20000";
  fs::create_directories(dir);
  std::ofstream(dir / "history.csv") << synthetic::history_csv(s);
}

// Bending 1310 Hz (zeta_v 0.002, zeta_a 0.0013) and the weak mode 2670 Hz (zeta_v 0.005, zeta_a 0.002) at 30 % of
// the bending amplitude: its PSD peak is a few % of the bending peak's, above the default significance of 1 %.
Pair write_pair(const fs::path& root) {
  synthetic::Coupled flow;
  flow.modes = {{1310, 0.002, 0.0013, 3.0e-4, 1.2e4}, {2670, 0.005, 0.002, 0.9e-4, 3.0e4}};
  synthetic::SyntheticSignal vacuum;
  for (const auto& m : flow.modes) vacuum.modes.push_back({m.frequency_hz, m.zeta_v, m.amplitude});
  const Pair p{root / "vacuum_bending", root / "flow_bending"};
  write_history(p.vacuum, vacuum.series(), "vacuum");
  write_history(p.flow, flow.series(), "flow");
  return p;
}

std::string g4(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

FigureOptions small() {
  FigureOptions o;
  o.width = 400;
  o.height = 250;
  return o;
}

const FigureRecord& record(const std::vector<FigureRecord>& recs, const std::string& file) {
  const auto it = std::find_if(recs.begin(), recs.end(), [&](const FigureRecord& r) { return r.file == file; });
  if (it == recs.end()) throw std::runtime_error(file + " was not drawn");
  return *it;
}

// The interface-work figure's fit label ("fit Σ ζ_a,k ∫2ω_k E_k dt: bending ζ_a = ...").
std::string fit_label(const FigureRecord& r) {
  for (const auto& l : r.labels)
    if (l.rfind("fit Σ", 0) == 0) return l;
  return "";
}

}  // namespace

TEST(FigureModeOptions, MaxModesOneGivesTheDampingTablesZeta) {
  const Pair p = write_pair(scratch("runs_max1"));
  FigureOptions o = small();
  o.analysis.names = {"bending"};
  o.analysis.peaks.max_modes = 1;
  const auto recs = write_figures({p.vacuum, p.flow}, scratch("out_max1"), o);

  // tamale-post damping --names bending --max-modes 1 on the same pair.
  const DampingReport d = analyse_damping(read_series(p.vacuum), read_series(p.flow), o.analysis);
  ASSERT_EQ(d.modes.size(), 1U);
  ASSERT_TRUE(std::isfinite(d.modes[0].zeta_aero_iw));
  std::printf("damping --max-modes 1: zeta_a %.5f, interface work %.5f\n", d.modes[0].zeta_aero,
              d.modes[0].zeta_aero_iw);

  const FigureRecord& iw = record(recs, "fig_interface_work_bending.png");
  EXPECT_EQ(fit_label(iw), "fit Σ ζ_a,k ∫2ω_k E_k dt: bending ζ_a = " + g4(d.modes[0].zeta_aero_iw));
  const FigureRecord& fig07 = record(recs, "fig07_bending_envelope_fit.png");
  EXPECT_NE(fig07.caption.find("bending mode: ζ_a = " + g4(d.modes[0].zeta_aero) + " "), std::string::npos)
      << fig07.caption;
  const FigureRecord& psd = record(recs, "fig06_psd_bending_20000rpm.png");
  std::vector<std::string> peaks;
  for (const auto& l : psd.labels)
    if (l.find(" Hz (") != std::string::npos) peaks.push_back(l);
  ASSERT_EQ(peaks.size(), 1U);
  EXPECT_NE(peaks[0].find("(bending)"), std::string::npos) << peaks[0];
  for (const auto& r : recs) {
    EXPECT_EQ(r.caption.find("torsion"), std::string::npos) << r.file << ": " << r.caption;
    for (const auto& l : r.labels) EXPECT_EQ(l.find("torsion"), std::string::npos) << r.file << ": " << l;
  }
}

// What the options are for: the defaults fit the weak mode as "torsion", and the bending interface-work zeta_a then
// differs from the one-mode answer (the defaults are damping's with --names bending,torsion).
TEST(FigureModeOptions, DefaultsFitTheWeakSecondMode) {
  const Pair p = write_pair(scratch("runs_default"));
  const auto recs = write_figures({p.vacuum, p.flow}, scratch("out_default"), small());
  AnalysisOptions two;
  two.names = {"bending", "torsion"};
  const DampingReport d2 = analyse_damping(read_series(p.vacuum), read_series(p.flow), two);
  ASSERT_EQ(d2.modes.size(), 2U);
  AnalysisOptions one;
  one.names = {"bending"};
  one.peaks.max_modes = 1;
  const DampingReport d1 = analyse_damping(read_series(p.vacuum), read_series(p.flow), one);
  ASSERT_EQ(d1.modes.size(), 1U);
  std::printf("interface-work zeta_a of bending: two modes %.5f, one mode %.5f\n", d2.modes[0].zeta_aero_iw,
              d1.modes[0].zeta_aero_iw);
  ASSERT_NE(g4(d2.modes[0].zeta_aero_iw), g4(d1.modes[0].zeta_aero_iw));
  EXPECT_EQ(fit_label(record(recs, "fig_interface_work_bending.png")),
            "fit Σ ζ_a,k ∫2ω_k E_k dt: bending ζ_a = " + g4(d2.modes[0].zeta_aero_iw) +
                ", torsion ζ_a = " + g4(d2.modes[1].zeta_aero_iw));
}

// Mode names label the figures, and a damping-fit window reaches the fit as it reaches damping's.
TEST(FigureModeOptions, NamesAndWindowsReachTheFits) {
  const Pair p = write_pair(scratch("runs_named"));
  FigureOptions o = small();
  o.analysis.names = {"first", "second"};
  o.analysis.fit_windows["first"] = {0.002, 0.008};
  const auto recs = write_figures({p.vacuum, p.flow}, scratch("out_named"), o);
  const DampingReport d = analyse_damping(read_series(p.vacuum), read_series(p.flow), o.analysis);
  ASSERT_EQ(d.modes.size(), 2U);
  EXPECT_DOUBLE_EQ(d.modes[0].vacuum.fit_window.begin, 0.002);
  // Neither name is the impulse's, so both modes are drawn, each named.
  const FigureRecord& first = record(recs, "fig07_bending_first_envelope_fit.png");
  EXPECT_NE(first.caption.find("first mode: ζ_a = " + g4(d.modes[0].zeta_aero) + " "), std::string::npos)
      << first.caption;
  const FigureRecord& second = record(recs, "fig07_bending_second_envelope_fit.png");
  EXPECT_NE(second.caption.find("second mode: ζ_a = " + g4(d.modes[1].zeta_aero) + " "), std::string::npos)
      << second.caption;
  EXPECT_EQ(fit_label(record(recs, "fig_interface_work_bending.png")),
            "fit Σ ζ_a,k ∫2ω_k E_k dt: first ζ_a = " + g4(d.modes[0].zeta_aero_iw) +
                ", second ζ_a = " + g4(d.modes[1].zeta_aero_iw));
}

// figures --baseline (FigureOptions::baseline): the impulsed flow run is drawn and fitted less the unimpulsed
// baseline, as tamale-post damping --baseline analyses it. The flow record carries a forced 1250 Hz response growing
// to 1e-4 m (the passage forcing the blade by itself) that the baseline also has.
TEST(FigureModeOptions, BaselineIsTakenOutOfTheFlowRunAsDampingDoes) {
  const fs::path root = scratch("runs_baseline");
  const Pair p = write_pair(root);
  const auto forcing = [](double t) { return 1e-4 * (t / 0.02) * std::sin(2 * 3.141592653589793 * 1250 * t); };
  Series flow = read_series(p.flow), base = flow;
  const auto k = static_cast<std::size_t>(std::find(flow.names.begin(), flow.names.end(), "tip_le_normal") -
                                          flow.names.begin());
  ASSERT_LT(k, flow.names.size());
  const double start = flow.columns[k][0];  // both runs leave the same relaxed state at t = 0
  for (std::size_t i = 0; i < flow.t.size(); ++i) {
    flow.columns[k][i] += forcing(flow.t[i]);
    base.columns[k][i] = start + forcing(flow.t[i]);
  }
  write_history(p.flow, flow, "flow");
  base.metadata = {{"medium", "flow"}, {"impulse_mode", "none"}, {"rpm", "20000"}};  // the baseline: no impulse
  fs::create_directories(root / "flow_none");
  std::ofstream(root / "flow_none" / "history.csv") << synthetic::history_csv(base);
  FigureOptions o = small();
  o.analysis.names = {"bending"};
  o.analysis.peaks.max_modes = 1;
  o.baseline = root / "flow_none";
  const auto recs = write_figures({p.vacuum, p.flow}, scratch("out_baseline"), o);
  const auto net = subtract_baseline(read_series(p.flow), read_series(o.baseline));
  const DampingReport d = analyse_damping(read_series(p.vacuum), net, o.analysis);
  const DampingReport raw = analyse_damping(read_series(p.vacuum), read_series(p.flow), o.analysis);
  ASSERT_EQ(d.modes.size(), 1U);
  std::printf("bending zeta_a less baseline %.5f (exact 0.0013), without %.5f\n", d.modes[0].zeta_aero,
              raw.modes[0].zeta_aero);
  EXPECT_NEAR(d.modes[0].zeta_aero, 0.0013, 0.05 * 0.0013);
  EXPECT_GT(std::abs(raw.modes[0].zeta_aero - 0.0013), 0.2 * 0.0013);  // the forcing matters without it
  const FigureRecord& fig07 = record(recs, "fig07_bending_envelope_fit.png");
  EXPECT_NE(fig07.caption.find("less the unimpulsed baseline"), std::string::npos) << fig07.caption;
  EXPECT_NE(fig07.caption.find("ζ_a = " + g4(d.modes[0].zeta_aero) + " "), std::string::npos) << fig07.caption;
  for (const auto& r : recs) EXPECT_NE(r.file, "fig_interface_work_bending.png");  // n/a less a baseline
}

// A flow run is drawn against the vacuum run of its own hourglass form (run.json structure.hourglass): given a viscous
// and an assumed-strain vacuum run of the same impulse and speed, in either order, the assumed-strain flow run's Fig. 7
// pairs with the assumed-strain one (its ζ_a is that pair's) and its caption names the element, not a Q_hg it ignores.
TEST(FigureModeOptions, FlowRunPairsWithTheVacuumRunOfItsHourglassForm) {
  const fs::path root = scratch("runs_forms");
  synthetic::Coupled flow;
  flow.modes = {{1310, 0.0005, 0.0013, 3.0e-4, 1.2e4}};
  synthetic::SyntheticSignal vac_as, vac_viscous;
  vac_as.modes = {{1310, 0.0005, 3.0e-4}};
  vac_viscous.modes = {{1310, 0.008, 3.0e-4}};
  write_history(root / "vacuum_as", vac_as.series(), "vacuum");
  write_history(root / "vacuum_viscous", vac_viscous.series(), "vacuum");
  write_history(root / "flow_as", flow.series(), "flow");
  const auto form = [](const fs::path& d, const std::string& h) {
    std::ofstream(d / "run.json") << R"({"parameters": {"structure": {"hourglass": ")" << h
                                  << R"(", "hourglass_q": 0.1}}})" << "\n";
  };
  form(root / "vacuum_as", "assumed_strain");
  form(root / "vacuum_viscous", "viscous");
  form(root / "flow_as", "assumed_strain");
  FigureOptions o = small();
  o.analysis.names = {"bending"};
  o.analysis.peaks.max_modes = 1;
  const DampingReport d = analyse_damping(read_series(root / "vacuum_as"), read_series(root / "flow_as"), o.analysis);
  const DampingReport wrong =
      analyse_damping(read_series(root / "vacuum_viscous"), read_series(root / "flow_as"), o.analysis);
  ASSERT_EQ(d.modes.size(), 1U);
  ASSERT_GT(std::abs(d.modes[0].zeta_aero - wrong.modes[0].zeta_aero), 0.001);  // the pairing shows in ζ_a
  for (const auto& order : {std::vector<fs::path>{root / "vacuum_viscous", root / "vacuum_as", root / "flow_as"},
                            std::vector<fs::path>{root / "vacuum_as", root / "vacuum_viscous", root / "flow_as"}}) {
    const auto recs = write_figures(order, scratch("out_forms"), o);
    const FigureRecord& fig07 = record(recs, "fig07_bending_envelope_fit.png");
    EXPECT_NE(fig07.caption.find("assumed-strain element"), std::string::npos) << fig07.caption;
    EXPECT_EQ(fig07.caption.find("Q_hg"), std::string::npos) << fig07.caption;
    EXPECT_NE(fig07.caption.find("ζ_a = " + g4(d.modes[0].zeta_aero) + " "), std::string::npos) << fig07.caption;
  }
}
