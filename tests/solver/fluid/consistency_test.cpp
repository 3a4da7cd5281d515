// The paper's exit-pressure consistency loop (p. 6) through the CLI: a straight duct whose exit pressure starts 6 %
// low settles on the inflow's static pressure (loss-free Euler flow: the independent answer is p_exit = p_in), and
// run.json reports it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

TEST(FlowConsistency, ExitPressureSettlesOnTheInflowPressureAndIsReported) {
  const std::string out = "/tmp/tamale_consistency_" + std::to_string(::getpid());
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale run " + TAMALE_SOURCE_DIR +
                          "/cases/verification/consistency/case.toml -o " + out + " -q --threads 1 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out + "/run.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& c = j.at("consistency");
  const double p = c.at("exit_pressure_Pa").get<double>(), spec = c.at("inflow_pressure_specified_Pa").get<double>();
  std::printf("consistency loop: exit pressure %.1f Pa (started %.1f), inflow specified %.1f Pa, inflow elements %.1f Pa\n", p,
              c.at("exit_pressure_initial_Pa").get<double>(), spec, c.at("inflow_elements_pressure_mean_Pa").get<double>());
  // Measured 2e-5 after 30 ms (15 time constants); the remaining acoustic ringing of the duct is ~1e-4.
  EXPECT_NEAR(p / spec, 1.0, 1e-3);
  EXPECT_NEAR(c.at("inflow_elements_density_mean").get<double>() / c.at("inflow_density_specified").get<double>(), 1.0, 2e-3);
  std::system(("rm -rf " + out).c_str());
}

}  // namespace

namespace {

// Annular passage through-flow (cases/verification/annulus): the history's whole-annulus mass flow and absolute total
// pressure against the inflow specification, ρ U π(r_t² − r_h²) and p (1 + (γ−1)/2 M²)^{γ/(γ−1)} (no absolute swirl).
TEST(FlowAnnulus, HistoryCarriesWholeAnnulusMassFlowAndAbsoluteTotalPressure) {
  const std::string out = "/tmp/tamale_annulus_" + std::to_string(::getpid());
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale run " + TAMALE_SOURCE_DIR +
                          "/cases/verification/annulus/case.toml -o " + out + " -q --threads 1 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out + "/history.csv");
  std::string line, header, last;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty())
      header = line;
    else
      last = line;
  }
  auto column = [&](const std::string& name) {
    std::size_t idx = 0;
    for (std::size_t p = 0; p < header.size() && header.compare(p, name.size() + 1, name + ",") != 0; ++p)
      if (header[p] == ',') ++idx;
    std::size_t start = 0;
    for (std::size_t k = 0; k < idx; ++k) start = last.find(',', start) + 1;
    return std::stod(last.substr(start, last.find(',', start) - start));
  };
  const double pi = 3.14159265358979323846, rho = 1.2, u = 150.0, p = 101325.0, g = 1.4;
  const double mdot = rho * u * pi * (0.150 * 0.150 - 0.117 * 0.117);
  const double m2 = u * u / (g * p / rho), pt = p * std::pow(1 + 0.5 * (g - 1) * m2, g / (g - 1));
  std::printf("annulus: mdot_in %.4f, mdot_out %.4f kg/s (rho U A %.4f); pt_in %.1f Pa (isentropic %.1f); p_exit %.1f\n",
              column("mdot_in"), column("mdot_out"), mdot, column("pt_in"), pt, column("p_exit"));
  // Measured 0.07 % below the circles' ρUA (faceted area, face-averaged velocities); steady uniform flow after 10 ms.
  EXPECT_NEAR(column("mdot_in") / mdot, 1.0, 5e-3);
  EXPECT_NEAR(column("mdot_out") / mdot, 1.0, 5e-3);
  EXPECT_NEAR(column("pt_in") / pt, 1.0, 1e-3);
  std::system(("rm -rf " + out).c_str());
}

}  // namespace

namespace {

// A 20-element duct of uniform 50 m/s air (steady from the start) with a line probe without `times`; returns its
// scratch directory (case.toml inside).
std::string write_uniform_duct(const std::string& tag) {
  const std::string dir = "/tmp/tamale_" + tag + "_" + std::to_string(::getpid());
  std::system(("mkdir -p " + dir).c_str());
  std::ofstream c(dir + "/case.toml");
  c << "title = \"uniform duct\"\n[case]\nkind = \"flow\"\n[rotor]\nrpm = 0\n[impulse]\nmode = \"none\"\n"
       "[fluid.mesh]\nnx = 20\nlx = 0.2\nly = 0.01\nlz = 0.01\n"
       "[initial]\ndensity = 1.2\npressure = 101325\nvelocity = [50.0, 0.0, 0.0]\n"
       "[boundary.slip]\nymin = true\nymax = true\nzmin = true\nzmax = true\n"
       "[boundary.inflow]\nfaces = \"xmin\"\ndensity = 1.2\npressure = 101325\nvelocity = [50.0, 0.0, 0.0]\n"
       "[boundary.outflow]\nfaces = \"xmax\"\npressure = 101325\n"
       "[time]\nend_s = 1e-2\ncfl = 0.9\n"
       "[output]\nhistory_interval_s = 1e-5\n"
       "[[output.line]]\nstart = [0.005, 0.005, 0.005]\nend = [0.195, 0.005, 0.005]\ncount = 20\n";
  return dir;
}

int run_duct(const std::string& dir, const std::string& overrides) {
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale run " + dir + "/case.toml -o " + dir + "/r " +
                          overrides + " -q --threads 1 > " + dir + "/log 2>&1";
  return std::system(cmd.c_str());
}

// A run that stops early on time.steady_tolerance still writes the end-of-run snapshot of a line without `times`
// (it is scheduled at time.end_s, which the run never reaches): uniform flow through a duct is steady from the start,
// so the run stops after one window and line.csv holds that line's snapshot at the converged time.
TEST(FlowSteadyStop, LinesWithoutTimesAreSampledAtTheConvergedState) {
  const std::string dir = write_uniform_duct("steady_line");
  ASSERT_EQ(run_duct(dir, "--set time.steady_tolerance=1e-6 --set time.steady_window_s=1e-4"), 0);
  std::ifstream in(dir + "/r/run.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.at("converged").get<bool>());
  const double t_stop = j.at("t_end_s").get<double>();
  EXPECT_LT(t_stop, 1e-3) << "stopped long before end_s";
  std::ifstream lines(dir + "/r/line.csv");
  std::string row, header;
  std::getline(lines, header);
  int rows = 0;
  while (std::getline(lines, row)) {
    ++rows;
    const std::size_t a = row.find(','), b = row.find(',', a + 1);
    EXPECT_NEAR(std::stod(row.substr(a + 1, b - a - 1)), t_stop, 1e-9 * t_stop) << row;
  }
  EXPECT_EQ(rows, 20) << "one snapshot of the 20-point line at the converged time";
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace

namespace {

// output.fields_interval_s in a flow run: a dump at every interval (besides the start and the end), each listed with
// its time in fields.pvd, in order.
TEST(FlowFieldDumps, IntervalDumpsAreWrittenAndIndexedInFieldsPvd) {
  const std::string dir = write_uniform_duct("flow_dumps");
  ASSERT_EQ(run_duct(dir, "--set time.end_s=1e-4 --set output.fields_interval_s=2.5e-5"), 0);
  std::ifstream pvd(dir + "/r/fields.pvd");
  ASSERT_TRUE(pvd.good());
  std::string line;
  std::vector<double> times;
  std::vector<std::string> files;
  while (std::getline(pvd, line)) {
    const std::size_t t = line.find("timestep=\""), f = line.find("file=\"");
    if (t == std::string::npos) continue;
    times.push_back(std::stod(line.substr(t + 10)));
    files.push_back(line.substr(f + 6, line.find('"', f + 6) - f - 6));
  }
  // The start, 2.5e-5, 5e-5, 7.5e-5 and 1e-4 (the last interval dump lands on the end step), and final.vtu.
  ASSERT_EQ(times.size(), 6u);
  EXPECT_EQ(files.front(), "fields/step_000000.vtu");
  EXPECT_EQ(files.back(), "fields/final.vtu");
  for (std::size_t k = 1; k < times.size(); ++k) EXPECT_GE(times[k], times[k - 1]);
  for (std::size_t k = 1; k + 1 < times.size(); ++k) {
    EXPECT_GE(times[k], 2.5e-5 * static_cast<double>(k) * (1 - 1e-9)) << files[k];
    EXPECT_LT(times[k], 2.5e-5 * static_cast<double>(k) + 1e-5) << files[k] << ": within one step of its interval";
    EXPECT_TRUE(std::ifstream(dir + "/r/" + files[k]).good()) << files[k];
  }
  std::system(("rm -rf " + dir).c_str());
}

}  // namespace

namespace {

// time.dt_min_ratio: Sod's stable step falls to 0.76 of the first one when the discontinuity's shock viscosity
// switches on, and to about a quarter of it later (measured: steps of 0.22-0.34 of the first stable step at CFL 0.9),
// so a ratio of 0.9 stops the run at step 1 as failed, naming the limiting element and leaving the last good state,
// and 0.1 lets it finish.
TEST(FlowTimeStepFloor, CollapsedTimeStepStopsTheRunWithTheLastGoodState) {
  const std::string out = "/tmp/tamale_dt_floor_" + std::to_string(::getpid());
  const std::string sod = std::string(TAMALE_SOURCE_DIR) + "/cases/verification/sod/case.toml";
  const std::string run = std::string(TAMALE_BIN_DIR) + "/tamale run " + sod + " -q --threads 1 ";
  ASSERT_NE(std::system((run + "-o " + out + "/a --set time.dt_min_ratio=0.9 > " + out + ".log 2>&1").c_str()), 0);
  std::ifstream in(out + "/a/run.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("status").get<std::string>(), "failed");
  const std::string error = j.at("error").get<std::string>();
  EXPECT_NE(error.find("time.dt_min_ratio = 0.9"), std::string::npos) << error;
  EXPECT_NE(error.find("limits it"), std::string::npos) << error;
  EXPECT_TRUE(std::ifstream(out + "/a/fields/last_good.vtu").good());
  EXPECT_TRUE(std::ifstream(out + "/a/history.failed.csv").good());
  EXPECT_FALSE(std::ifstream(out + "/a/history.csv").good()) << "no whole-looking history of a failed run";
  EXPECT_EQ(std::system((run + "-o " + out + "/b --set time.dt_min_ratio=0.1 > /dev/null 2>&1").c_str()), 0);
  std::system(("rm -rf " + out + " " + out + ".log").c_str());
}

}  // namespace
