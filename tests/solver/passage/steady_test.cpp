// The rigid-blade steady flow of cases/transonic-rotor/steady.toml on a coarse passage (4 span x 8 chord blade, 3
// elements on each side, 420 fluid hexahedra), 5 ms through the CLI: the flow settles (mass flow in = out, steady
// over the last millisecond), the consistency loop brings the inflow's absolute total pressure to the standard
// atmosphere, and the rotor does work (total-pressure ratio above 1). Also: `tamale mesh` writes blade and air, and
// steady.toml's blade is vacuum.toml's.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "solver/io/case_file.hpp"
#include "solver/io/config.hpp"
#include "solver/io/flow_config.hpp"

namespace {

const std::string kCase = std::string(TAMALE_SOURCE_DIR) + "/cases/transonic-rotor/steady.toml";

std::vector<std::map<std::string, double>> read_history(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> names;
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    if (names.empty()) {
      while (std::getline(ss, cell, ',')) names.push_back(cell);
      continue;
    }
    std::map<std::string, double> row;
    for (std::size_t k = 0; std::getline(ss, cell, ','); ++k) row[names.at(k)] = std::stod(cell);
    rows.push_back(row);
  }
  return rows;
}

TEST(PassageSteady, CoarsePassageSettlesWithMassFlowInEqualOut) {
  const std::string out = "/tmp/tamale_passage_steady_" + std::to_string(::getpid());
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale run " + kCase + " -o " + out +
                          " -q --threads 1 --set mesh.span_elements=4 --set mesh.chord_elements=8"
                          " --set fluid.mesh.upstream_elements=3 --set fluid.mesh.downstream_elements=3"
                          " --set fluid.mesh.suction_elements=3 --set fluid.mesh.pressure_elements=3"
                          " --set time.end_s=5e-3 --set output.history_interval_s=1e-4 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto h = read_history(out + "/history.csv");
  ASSERT_GT(h.size(), 20u);
  const auto& last = h.back();
  std::printf("coarse passage at %.1f ms: mdot in %.4f, out %.4f kg/s; pt in %.0f, out %.0f Pa, ratio %.4f; exit p %.0f Pa\n",
              1e3 * last.at("t"), last.at("mdot_in"), last.at("mdot_out"), last.at("pt_in"), last.at("pt_out"),
              last.at("pt_ratio"), last.at("p_exit"));
  // Measured (5 ms, round-2 blade): in 5.2048, out 5.2180 kg/s (0.25 %); pt_in 101,503 Pa; ratio 1.345; exit pressure
  // 104.87 kPa (round-1 blade: ratio 1.210).
  EXPECT_NEAR(last.at("mdot_out") / last.at("mdot_in"), 1.0, 0.01);
  EXPECT_NEAR(last.at("mdot_in"), 5.216, 0.02 * 5.216);
  EXPECT_NEAR(last.at("pt_in") / 101325.0, 1.0, 0.01) << "consistency: the inflow total pressure is the standard one";
  EXPECT_GT(last.at("pt_ratio"), 1.05) << "the rotor adds total pressure";
  // Regression guard: the blade and the gas step as of the round-2 design (ratio 1.3454); 2 % is several times the
  // coarse flow's residual swing, far less than the 11 % the blade redesign moved it.
  EXPECT_NEAR(last.at("pt_ratio"), 1.345, 0.02 * 1.345) << "the coarse passage's design point moved";
  // Steadiness: over the last millisecond the mass flows and the exit pressure vary by less than 1 %.
  for (const char* c : {"mdot_in", "mdot_out", "p_exit", "pt_out"}) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& r : h)
      if (r.at("t") >= last.at("t") - 1e-3) {
        lo = std::min(lo, r.at(c));
        hi = std::max(hi, r.at(c));
      }
    EXPECT_LT((hi - lo) / std::fabs(last.at(c)), 0.01) << c;
  }
  // run.json time_average: the means of the history rows of the last output.average_window_s (steady.toml: 2.4 ms),
  // recomputed here from history.csv (10 significant digits).
  std::ifstream rj(out + "/run.json");
  const nlohmann::json run = nlohmann::json::parse(rj);
  const auto& avg = run.at("time_average");
  for (const char* c : {"mdot_in", "mdot_out", "pt_ratio", "p_exit"}) {
    double sum = 0;
    int n = 0;
    for (const auto& r : h)
      if (r.at("t") >= last.at("t") - 2.4e-3 * (1 + 1e-12)) {
        sum += r.at(c);
        ++n;
      }
    EXPECT_EQ(avg.at("samples").get<int>(), n);
    EXPECT_NEAR(avg.at(c).at("mean").get<double>(), sum / n, 1e-8 * std::fabs(sum / n)) << c;
    EXPECT_LE(avg.at(c).at("min").get<double>(), avg.at(c).at("mean").get<double>());
    EXPECT_GE(avg.at(c).at("max").get<double>(), avg.at(c).at("mean").get<double>());
  }
  std::system(("rm -rf " + out).c_str());
}

TEST(PassageSteady, MeshCommandWritesBladeAndAir) {
  const std::string out = "/tmp/tamale_passage_mesh_" + std::to_string(::getpid());
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale mesh " + kCase + " -o " + out + "/passage.vtu > " + out + ".txt 2>&1";
  std::system(("mkdir -p " + out).c_str());
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out + ".txt");
  std::string text, line;
  while (std::getline(in, line)) text += line + "\n";
  EXPECT_NE(text.find("block blade 532 hexahedra"), std::string::npos) << text;
  EXPECT_NE(text.find("block air   7980 hexahedra"), std::string::npos) << text;
  EXPECT_NE(text.find("max skew"), std::string::npos);
  std::system(("rm -rf " + out + " " + out + ".txt").c_str());
}

TEST(PassageSteady, SteadyCaseBladeIsTheVacuumCasesBlade) {
  auto load = [](const std::string& file) {
    tamale::CaseReader r(file, {});
    const tamale::StudyConfig c = tamale::read_config(r);
    tamale::read_flow_config(r, c);
    r.finish();
    return c;
  };
  const auto s = load(kCase), v = load(std::string(TAMALE_SOURCE_DIR) + "/cases/transonic-rotor/vacuum.toml");
  const auto& a = s.blade;
  const auto& b = v.blade;
  for (const auto& [x, y] : {std::pair{a.hub_radius, b.hub_radius}, {a.tip_radius, b.tip_radius}, {a.chord_hub, b.chord_hub},
                             {a.chord_tip, b.chord_tip}, {a.stagger_hub_deg, b.stagger_hub_deg},
                             {a.stagger_tip_deg, b.stagger_tip_deg}, {a.camber_hub_deg, b.camber_hub_deg},
                             {a.camber_tip_deg, b.camber_tip_deg}, {a.thickness_hub, b.thickness_hub},
                             {a.thickness_tip, b.thickness_tip}, {a.edge_thickness_ratio, b.edge_thickness_ratio},
                             {a.axial_position, b.axial_position}})
    EXPECT_EQ(x, y);
  EXPECT_EQ(s.mesh.span_elements, v.mesh.span_elements);
  EXPECT_EQ(s.mesh.chord_elements, v.mesh.chord_elements);
  EXPECT_EQ(s.mesh.thickness_elements, v.mesh.thickness_elements);
  EXPECT_EQ(s.rotor.blades, v.rotor.blades);
  EXPECT_EQ(s.rotor.rpm, v.rotor.rpm);
}

}  // namespace

namespace {

// The history of a coarse-passage run of 0.3 ms (samples every 10 µs) with extra --set options.
std::vector<std::map<std::string, double>> coarse_history(const std::string& tag, const std::string& sets) {
  const std::string out = "/tmp/tamale_passage_ramp_" + tag + "_" + std::to_string(::getpid());
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale run " + kCase + " -o " + out +
                          " -q --threads 1 --set mesh.span_elements=4 --set mesh.chord_elements=8"
                          " --set fluid.mesh.upstream_elements=3 --set fluid.mesh.downstream_elements=3"
                          " --set fluid.mesh.suction_elements=3 --set fluid.mesh.pressure_elements=3"
                          " --set time.end_s=3e-4 --set output.history_interval_s=1e-5 " + sets + " > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto h = read_history(out + "/history.csv");
  std::system(("rm -rf " + out).c_str());
  return h;
}

double dt_at(const std::vector<std::map<std::string, double>>& h, double t) {
  for (const auto& r : h)
    if (r.at("t") >= t * (1 - 1e-9)) return r.at("dt");
  return NAN;
}

}  // namespace

// time.cfl_start / time.cfl_ramp_s: the step starts at cfl_start/cfl of the plain run's and reaches it after the ramp.
TEST(PassageSteady, CflRampStartsSmallAndEndsAtTheCaseCfl) {
  const auto plain = coarse_history("plain", "");
  const auto ramped = coarse_history("ramped", "--set time.cfl_start=0.3 --set time.cfl_ramp_s=1e-4");
  ASSERT_GT(plain.size(), 25u);
  ASSERT_GT(ramped.size(), 25u);
  const double early = dt_at(ramped, 1e-5) / dt_at(plain, 1e-5);  // CFL 0.36 against 0.9 at 10 µs
  const double late = dt_at(ramped, 2.5e-4) / dt_at(plain, 2.5e-4);
  std::printf("dt ramped / plain: %.3f at 10 us, %.3f at 250 us\n", early, late);
  EXPECT_LT(early, 0.6);
  EXPECT_NEAR(late, 1.0, 0.1);
}
