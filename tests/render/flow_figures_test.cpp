// The flow figure sets of tamale-post figures (post/flow_figures.hpp) from synthetic flow runs with known answers:
// the Sod L1 error of a known offset, the acoustic decay of a known wave, the passage contours, surface pressure
// and histories; that the PNGs are non-trivial pictures, deterministic, that a flow run draws no blade figures and
// that bad flow input is a clear error. TAMALE_RENDER_DUMP=DIR keeps the full-size figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "flow_runs.hpp"
#include "post/error.hpp"
#include "post/figures.hpp"
#include "render/png.hpp"
#include "tests/render/scratch.hpp"

namespace fs = std::filesystem;
using tamale::post::FigureRecord;

namespace {
const auto* const kCleanup = tamale::test::remove_scratch_at_exit("tamale_flow_figures_test_");

fs::path scratch(const std::string& name) {
  fs::path d = tamale::test::scratch_root("tamale_flow_figures_test_") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path out_dir(const std::string& name) {
  if (const char* d = std::getenv("TAMALE_RENDER_DUMP")) return fs::path(d) / name;
  return scratch("out_" + name);
}

tamale::post::FigureOptions small() {
  tamale::post::FigureOptions o;
  if (!std::getenv("TAMALE_RENDER_DUMP")) {
    o.width = 800;
    o.height = 500;
  }
  return o;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const FigureRecord* find(const std::vector<FigureRecord>& recs, const std::string& file) {
  for (const auto& r : recs)
    if (r.file == file) return &r;
  return nullptr;
}

// A picture, not a blank page: enough non-white pixels and enough distinct colours.
void expect_nontrivial(const fs::path& png, double min_ink, std::size_t min_colours) {
  const tamale::render::Image img = tamale::render::read_png(png);
  std::size_t ink = 0;
  std::set<std::uint32_t> colours;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const auto c = img.at(x, y);
      if (c.r < 235 || c.g < 235 || c.b < 235) ++ink;
      colours.insert(static_cast<std::uint32_t>(c.r) << 16 | static_cast<std::uint32_t>(c.g) << 8 | c.b);
    }
  EXPECT_GT(static_cast<double>(ink) / (img.width() * img.height()), min_ink) << png;
  EXPECT_GE(colours.size(), min_colours) << png;
}

double number_after(const std::string& text, const std::string& prefix) {
  std::smatch m;
  const std::regex re(std::regex_replace(prefix, std::regex(R"([()+.])"), R"(\$&)") + R"(\s*(-?[0-9.]+(e-?[0-9]+)?))");
  if (!std::regex_search(text, m, re)) {
    ADD_FAILURE() << "'" << prefix << "' not in: " << text;
    return 0;
  }
  return std::stod(m[1]);
}

}  // namespace

TEST(FlowFigures, SodProfilesAgainstTheExactSolutionWithTheirL1Error) {
  const fs::path runs = scratch("sod");
  tamale::test::write_sod_run(runs / "sod", 200, 0.01);
  const fs::path out = out_dir("sod");
  const auto recs = tamale::post::write_figures({runs / "sod"}, out, small());
  std::vector<std::string> files;
  for (const auto& r : recs) files.push_back(r.file);
  // No blade figures from the box of air.
  EXPECT_EQ(files, (std::vector<std::string>{"fig_sod_density.png", "fig_sod_velocity.png", "fig_sod_pressure.png"}));
  // The offset of 0.01 over the unit tube is an L1 error of 0.01 in density; velocity and pressure are exact.
  EXPECT_NEAR(number_after(recs[0].caption, "L1 error"), 0.01, 1e-6) << recs[0].caption;
  EXPECT_LT(number_after(recs[1].caption, "L1 error"), 1e-8) << recs[1].caption;
  EXPECT_NE(recs[0].caption.find("200 elements"), std::string::npos);
  for (const auto& r : recs) expect_nontrivial(out / r.file, 0.01, 20);
  EXPECT_NE(read_text(out / "index.md").find("Sod shock tube"), std::string::npos);
}

TEST(FlowFigures, AcousticDecayOfAKnownWaveIsMeasured) {
  const fs::path runs = scratch("acoustic");
  tamale::test::write_acoustic_run(runs / "cfl", 0.02, 0.9);
  tamale::test::write_acoustic_run(runs / "small", 0.015, 0.02903);
  const fs::path out = out_dir("acoustic");
  const auto recs = tamale::post::write_figures({runs / "cfl", runs / "small"}, out, small());
  ASSERT_NE(find(recs, "fig_acoustic_pressure.png"), nullptr);
  const FigureRecord* decay = find(recs, "fig_acoustic_decay.png");
  ASSERT_NE(decay, nullptr);
  // 2 % and 1.5 % over 5 cm, exponential in x: the envelope fit over two wavelengths finds them (caption: 2 decimals).
  EXPECT_NEAR(number_after(decay->caption, "cfl (CFL 0.9)"), 2.0, 0.006) << decay->caption;
  EXPECT_NEAR(number_after(decay->caption, "small (CFL 0.02903)"), 1.5, 0.006) << decay->caption;
  for (const auto& r : recs) expect_nontrivial(out / r.file, 0.01, 20);
}

TEST(FlowFigures, PassageGetsMachContoursSurfacePressureAndHistories) {
  const fs::path runs = scratch("passage");
  tamale::test::write_passage_run(runs / "passage", true);
  const fs::path out = out_dir("passage");
  const auto recs = tamale::post::write_figures({runs / "passage"}, out, small());
  for (const char* want : {"fig03_tip_section.png", "fig_passage_mach_mid.png", "fig_passage_mach_tip.png",
                           "fig_passage_surface_pressure.png", "fig_passage_mass_flow.png", "fig_passage_pt_ratio.png"})
    EXPECT_NE(find(recs, want), nullptr) << want << " missing; index:\n" << read_text(out / "index.md");
  EXPECT_EQ(find(recs, "fig02_blade_mesh.png"), nullptr);  // the air alone has no blade
  const FigureRecord* mid = find(recs, "fig_passage_mach_mid.png");
  ASSERT_NE(mid, nullptr);
  // Relative Mach |u|/c, u = (200 + 50 z/25 mm axial, −Ω r swirl), c = sqrt(1.4 · 9e4 / 1.1) = 338.3 m/s: lowest in the
  // first axial cell (axial 154.2 m/s) of the layer at span 0.5-0.75 (mean r 135.75 mm, Ω r = 284.3 m/s).
  EXPECT_NE(mid->caption.find("span 0.500-0.750"), std::string::npos) << mid->caption;
  EXPECT_NEAR(number_after(mid->caption, "; range"), std::sqrt(154.17 * 154.17 + 284.32 * 284.32) / 338.3, 0.005)
      << mid->caption;
  // The contour: banded colours over much of the picture, and the blade hole filled black.
  expect_nontrivial(out / "fig_passage_mach_mid.png", 0.2, 20);
  const tamale::render::Image img = tamale::render::read_png(out / "fig_passage_mach_mid.png");
  std::size_t black = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      if (const auto c = img.at(x, y); c.r < 20 && c.g < 20 && c.b < 20) ++black;
  EXPECT_GT(black, 500u);
  for (const char* f : {"fig_passage_surface_pressure.png", "fig_passage_mass_flow.png", "fig_passage_pt_ratio.png"})
    expect_nontrivial(out / f, 0.01, 20);
}

TEST(FlowFigures, MissingSurfacePressureIsNotedNotFatal) {
  const fs::path runs = scratch("passage_nosp");
  tamale::test::write_passage_run(runs / "p", false);
  const fs::path out = scratch("out_passage_nosp");
  const auto recs = tamale::post::write_figures({runs / "p"}, out, small());
  EXPECT_EQ(find(recs, "fig_passage_surface_pressure.png"), nullptr);
  EXPECT_NE(find(recs, "fig_passage_mach_tip.png"), nullptr);
  EXPECT_NE(read_text(out / "index.md").find("surface_pressure.csv not written by this run"), std::string::npos);
}

TEST(FlowFigures, SameRunsGiveSameBytes) {
  const fs::path runs = scratch("det");
  tamale::test::write_sod_run(runs / "sod", 100, 0.0);
  tamale::test::write_passage_run(runs / "passage", true);
  auto o = small();
  o.width = 640;
  o.height = 400;
  const fs::path a = scratch("det_a"), b = scratch("det_b");
  tamale::post::write_figures({runs / "sod", runs / "passage"}, a, o);
  tamale::post::write_figures({runs / "sod", runs / "passage"}, b, o);
  for (const char* f : {"fig_sod_density.png", "fig_passage_mach_mid.png", "fig_passage_surface_pressure.png"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f;
    EXPECT_EQ(read_text(a / f), read_text(b / f)) << f;
  }
}

TEST(FlowFigures, BadFlowInputIsAClearError) {
  const fs::path runs = scratch("bad");
  tamale::test::write_sod_run(runs / "sod", 50, 0.0);
  std::ofstream(runs / "sod" / "line.csv") << "probe,t,x,y,z,s,rho,p,e,ux,uy,uz\n0,0.2,0,0,0,0,1,oops,1,0,0,0\n";
  try {
    tamale::post::write_figures({runs / "sod"}, scratch("bad_out"), small());
    ADD_FAILURE() << "accepted a bad line.csv";
  } catch (const tamale::post::InputError& e) {
    EXPECT_NE(std::string(e.what()).find((runs / "sod" / "line.csv").string()), std::string::npos) << e.what();
  }
  tamale::test::write_passage_run(runs / "passage", true);
  std::ofstream(runs / "passage" / "surface_pressure.csv") << "section,side,chord\nhub,pressure,0.5\n";
  try {
    tamale::post::write_figures({runs / "passage"}, scratch("bad_out2"), small());
    ADD_FAILURE() << "accepted a surface_pressure.csv without p";
  } catch (const tamale::post::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("surface_pressure.csv"), std::string::npos) << e.what();
  }
  // A flow run of no known set is not a crash: nothing to draw is an analysis error naming the run.
  tamale::test::write_acoustic_run(runs / "other", 0.02, 0.9);
  fs::remove(runs / "other" / "line.csv");
  EXPECT_THROW(tamale::post::write_figures({runs / "other"}, scratch("bad_out3"), small()), tamale::post::AnalysisError);
}
