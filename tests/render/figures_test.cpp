// The figure sets drawn from synthetic run directories: which files appear for vacuum runs, a vacuum/in-flow pair
// and a mesh, that they are PNGs of the requested size, that index.md lists them, determinism and clear errors.
// Set TAMALE_RENDER_DUMP=DIR to keep the full-size figures for looking at.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/render/scratch.hpp"
#include "post/error.hpp"
#include "post/figures.hpp"
#include "render/png.hpp"
#include "synthetic_runs.hpp"

namespace fs = std::filesystem;
using tamale::test::SyntheticRun;

// Each test process removes its scratch directory when it ends.
namespace {
const auto* const kCleanup = tamale::test::remove_scratch_at_exit("tamale_figures_test_");
}  // namespace

namespace {

fs::path scratch(const std::string& name) {
  fs::path d = tamale::test::scratch_root("tamale_figures_test_") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The paper's blade: Table 2 frequencies, damping of pp. 8-9, Table 3 steady offsets.
SyntheticRun vacuum_run(double rpm, const std::string& impulse) {
  SyntheticRun r;
  r.rpm = rpm;
  r.impulse = impulse;
  const double fb = rpm > 0 ? 1310 : 1110, ft = rpm > 0 ? 2670 : 2590;
  r.bending = {fb, 0.00207, impulse == "torsion" ? 1.0e-4 : 3.54e-4};
  r.torsion = {ft, 0.0210, impulse == "bending" ? 0.8e-5 : 1.61e-4};
  r.mean_m = rpm > 0 ? 5.9e-5 : 0;
  return r;
}

SyntheticRun flow_run(const std::string& impulse) {
  SyntheticRun r = vacuum_run(20000, impulse);
  r.medium = "flow";
  r.bending.zeta = 0.00337;
  r.torsion.zeta = 0.0253;
  r.mean_m = 1.04e-4;
  return r;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

tamale::post::FigureOptions options_for_test() {
  tamale::post::FigureOptions o;
  if (!std::getenv("TAMALE_RENDER_DUMP")) {  // smaller in CI: same code paths, a quarter of the pixels
    o.width = 800;
    o.height = 500;
  }
  return o;
}

fs::path out_dir(const std::string& name) {
  if (const char* d = std::getenv("TAMALE_RENDER_DUMP")) return fs::path(d) / name;
  return scratch("out_" + name);
}

}  // namespace

TEST(Figures, VacuumRunsGiveFigs4To6) {
  const fs::path runs = scratch("vacuum");
  write_synthetic_run(runs / "bend0", vacuum_run(0, "bending"));
  write_synthetic_run(runs / "bend20k", vacuum_run(20000, "bending"));
  write_synthetic_run(runs / "tors0", vacuum_run(0, "torsion"));
  write_synthetic_run(runs / "tors20k", vacuum_run(20000, "torsion"));
  const auto o = options_for_test();
  const fs::path out = out_dir("vacuum");
  const auto recs = tamale::post::write_figures({runs / "bend0", runs / "bend20k", runs / "tors0", runs / "tors20k"}, out, o);
  std::vector<std::string> files;
  for (const auto& r : recs) files.push_back(r.file);
  EXPECT_EQ(files, (std::vector<std::string>{"fig04_vacuum_bending.png", "fig05_vacuum_torsion.png",
                                             "fig06_psd_torsion_20000rpm.png"}));
  const std::string index = read_text(out / "index.md");
  for (const auto& r : recs) {
    const tamale::render::Image img = tamale::render::read_png(out / r.file);
    EXPECT_EQ(img.width(), o.width) << r.file;
    EXPECT_EQ(img.height(), o.height) << r.file;
    EXPECT_NE(index.find(r.file), std::string::npos) << index;
    EXPECT_GT(r.seconds, 0.0);
  }
  EXPECT_NE(tamale::render::read_png_text(out / recs[0].file).find("Case hash=0123456789abcdef"), std::string::npos);
}

TEST(Figures, VacuumFlowPairsGiveFigs7To9) {
  const fs::path runs = scratch("pairs");
  write_synthetic_run(runs / "vac_bend", vacuum_run(20000, "bending"));
  write_synthetic_run(runs / "flow_bend", flow_run("bending"));
  write_synthetic_run(runs / "vac_tors", vacuum_run(20000, "torsion"));
  write_synthetic_run(runs / "flow_tors", flow_run("torsion"));
  const fs::path out = out_dir("pairs");
  const auto recs = tamale::post::write_figures({runs / "vac_bend", runs / "flow_bend", runs / "vac_tors", runs / "flow_tors"},
                                                out, options_for_test());
  std::vector<std::string> files;
  for (const auto& r : recs) files.push_back(r.file);
  for (const char* want : {"fig07_bending_envelope_fit.png", "fig08_torsion_before_filtering.png",
                           "fig09_torsion_filtered.png"})
    EXPECT_NE(std::find(files.begin(), files.end(), want), files.end()) << want << " missing; index:\n"
                                                                       << read_text(out / "index.md");
  // The caption carries the aerodynamic damping the fit found (paper: bending 0.00130).
  for (const auto& r : recs) {
    if (r.file == "fig07_bending_envelope_fit.png") {
      EXPECT_NE(r.caption.find("ζ_a = 0.001"), std::string::npos) << r.caption;
    }
  }
}

TEST(Figures, CombinedImpulsePairGivesFigs10And11) {
  const fs::path runs = scratch("both");
  write_synthetic_run(runs / "vac", vacuum_run(20000, "both"));
  write_synthetic_run(runs / "flow", flow_run("both"));
  const fs::path out = out_dir("both");
  const auto recs = tamale::post::write_figures({runs / "vac", runs / "flow"}, out, options_for_test());
  std::vector<std::string> files;
  for (const auto& r : recs) files.push_back(r.file);
  for (const char* want : {"fig10_both_before_filtering.png", "fig11_both_bending_filtered.png",
                           "fig11_both_torsion_filtered.png"})
    EXPECT_NE(std::find(files.begin(), files.end(), want), files.end()) << want;
}

TEST(Figures, MeshRunGivesFigs2And3) {
  const fs::path runs = scratch("mesh");
  SyntheticRun r = vacuum_run(20000, "bending");
  r.mesh = true;
  r.fields = true;
  write_synthetic_run(runs / "blade", r);
  const fs::path out = out_dir("mesh");
  const auto recs = tamale::post::write_figures({runs / "blade"}, out, options_for_test());
  ASSERT_GE(recs.size(), 3u);
  EXPECT_EQ(recs[0].file, "fig02_blade_mesh.png");
  EXPECT_EQ(recs[1].file, "fig03_tip_section.png");
  EXPECT_EQ(recs[2].file, "fig02b_displacement.png");
}

TEST(Figures, SameRunsGiveSameBytes) {
  const fs::path runs = scratch("determinism");
  write_synthetic_run(runs / "tors", vacuum_run(20000, "torsion"));
  auto o = options_for_test();
  o.width = 640;
  o.height = 400;
  const fs::path a = scratch("det_a"), b = scratch("det_b");
  tamale::post::write_figures({runs / "tors"}, a, o);
  tamale::post::write_figures({runs / "tors"}, b, o);
  for (const char* f : {"fig05_vacuum_torsion.png", "fig06_psd_torsion_20000rpm.png"})
    EXPECT_EQ(read_text(a / f), read_text(b / f)) << f;
}

TEST(Figures, BadInputsThrowClearly) {
  const fs::path out = scratch("bad");
  EXPECT_THROW(tamale::post::write_figures({}, out, {}), tamale::post::InputError);
  EXPECT_THROW(tamale::post::write_figures({out / "no-such-run"}, out, {}), tamale::post::InputError);
  const fs::path runs = scratch("bad_runs");
  write_synthetic_run(runs / "r", vacuum_run(0, "bending"));
  tamale::post::FigureOptions o;
  o.column = "no_such_column";
  EXPECT_THROW(tamale::post::write_figures({runs / "r"}, out, o), tamale::post::InputError);
  EXPECT_THROW(tamale::post::write_figures({runs / "r"}, "/proc/no-such/out", options_for_test()), tamale::post::InputError);
}
