// The tamale CLI end to end: help, exit codes, the run directory, bit-identical results for 1 and 2 threads, a
// failed run that keeps its last good state, and a blade run continued from its checkpoint or its relaxed state.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kBin = std::string(TAMALE_BIN_DIR) + "/tamale";
const std::string kCase = std::string(TAMALE_SOURCE_DIR) + "/cases/transonic-rotor/vacuum.toml";

/// `env`: variable assignments put before the command (e.g. "TAMALE_SIMD=scalar").
int run(const std::string& args, std::string* output = nullptr, const std::string& env = "") {
  // ctest runs each test in its own process, side by side: the log name must be unique per process and call.
  static int calls = 0;
  const fs::path log = fs::temp_directory_path() /
                       ("tamale_cli_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".log");
  const int status = std::system((env + " " + kBin + " " + args + " > " + log.string() + " 2>&1").c_str());
  if (output) {
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    *output = s.str();
  }
  fs::remove(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("tamale_cli_" + name);
  fs::remove_all(p);
  return p;
}

}  // namespace

TEST(Cli, HelpIsCompleteAndExitsZero) {
  std::string out;
  EXPECT_EQ(run("--help", &out), 0);
  EXPECT_NE(out.find("run"), std::string::npos);
  EXPECT_NE(out.find("mesh"), std::string::npos);
  EXPECT_EQ(run("run --help", &out), 0);
  EXPECT_NE(out.find("--set"), std::string::npos);
  EXPECT_NE(out.find("--quiet"), std::string::npos);
  EXPECT_EQ(run("keys", &out), 0);
  EXPECT_NE(out.find("structure.hourglass_q"), std::string::npos);
}

TEST(Cli, UsageAndInputErrorsExitTwo) {
  std::string out;
  EXPECT_EQ(run("", &out), 2);
  EXPECT_EQ(run("run /nonexistent.toml -o /tmp/x", &out), 2);
  EXPECT_EQ(run("run " + kCase + " -o " + scratch("bad").string() + " --set blade.chrod=1", &out), 2);
  EXPECT_NE(out.find("key 'blade.chrod': unknown key"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(scratch("bad") / "run.json"));  // nothing was started
  EXPECT_EQ(run("run " + kCase + " -o " + scratch("bad").string(), &out, "TAMALE_SIMD=avx3"), 2);
  EXPECT_NE(out.find("TAMALE_SIMD"), std::string::npos) << out;
  EXPECT_NE(out.find("'avx3'"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(scratch("bad") / "run.json"));
  EXPECT_EQ(run("run " + kCase + " -o " + scratch("bad").string(), &out, "TAMALE_PARALLEL_MIN_ITEMS=4k"), 2);
  EXPECT_NE(out.find("TAMALE_PARALLEL_MIN_ITEMS=4k"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(scratch("bad") / "run.json"));
}

TEST(Cli, MeshCommandWritesTheBladeAndReportsQuality) {
  const fs::path dir = scratch("mesh");
  std::string out;
  ASSERT_EQ(run("mesh " + kCase + " -o " + (dir / "blade.vtu").string(), &out), 0) << out;
  EXPECT_TRUE(fs::exists(dir / "blade.vtu"));
  EXPECT_NE(out.find("532 hexahedra"), std::string::npos) << out;
  EXPECT_NE(out.find("min scaled Jacobian"), std::string::npos) << out;
}

TEST(Cli, RunDirectoryIsCompleteAndBitIdenticalForOneAndTwoThreads) {
  // Rotating, so the centripetal and Coriolis terms and the dynamic relaxation are in the comparison too.
  const std::string sets =
      " -q --set rotor.rpm=20000 --set time.end_s=2e-4 --set relax.tolerance=1e-2 --set relax.min_stops=2"
      " --set relax.residual_tolerance=0.5"
      " --set impulse.mode=both --set output.history_interval_s=1e-6";
  const fs::path a = scratch("t1"), b = scratch("t2");
  ASSERT_EQ(run("run " + kCase + " -o " + a.string() + " --threads 1" + sets), 0);
  ASSERT_EQ(run("run " + kCase + " -o " + b.string() + " --threads 2" + sets), 0);
  // The scalar element kernel gives the vectorised kernels' bits (issue 14; lagrange/simd_pack.hpp).
  const fs::path c = scratch("t1_scalar");
  ASSERT_EQ(run("run " + kCase + " -o " + c.string() + " --threads 1" + sets, nullptr, "TAMALE_SIMD=scalar"), 0);
  const std::string ha = slurp(a / "history.csv"), hb = slurp(b / "history.csv");
  EXPECT_GT(ha.size(), 10000u);
  EXPECT_EQ(ha, hb);
  EXPECT_EQ(ha, slurp(c / "history.csv"));
  EXPECT_EQ(slurp(a / "relax.csv"), slurp(b / "relax.csv"));
  EXPECT_EQ(nlohmann::json::parse(slurp(c / "run.json"))["simd"], "scalar");
  const auto j = nlohmann::json::parse(slurp(a / "run.json"));
  EXPECT_TRUE(j["simd"].is_string());
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["case_sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(j["mesh"]["elements"], 532);
  EXPECT_EQ(j["threads"], 1);
  EXPECT_EQ(j["parameters"]["rotor"]["rpm"], 20000.0);
  EXPECT_TRUE(j.contains("wall_time_s"));
  EXPECT_TRUE(j["steady_tip_normal_displacement_m"].contains("leading_edge"));
  EXPECT_TRUE(fs::exists(a / "fields.pvd"));
  EXPECT_TRUE(fs::exists(a / "mesh.vtu"));
  for (const auto& e : fs::recursive_directory_iterator(a)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST(Cli, FailedRunStopsWithTheLastGoodStateAndNoWholeLookingHistory) {
  const fs::path d = scratch("fail");
  std::string out;
  // A 10 MN impulse crushes the blade within microseconds.
  EXPECT_EQ(run("run " + kCase + " -o " + d.string() + " -q --set rotor.rpm=0 --set time.end_s=1e-3 --set impulse.force_n=1e7", &out), 1);
  EXPECT_NE(out.find("inverted or non-finite"), std::string::npos) << out;
  EXPECT_NE(out.find("element "), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(d / "fields/last_good.vtu"));
  EXPECT_TRUE(fs::exists(d / "history.failed.csv"));
  EXPECT_FALSE(fs::exists(d / "history.csv"));
  EXPECT_EQ(nlohmann::json::parse(slurp(d / "run.json"))["status"], "failed");
}

namespace {

std::vector<std::string> rows_after(const fs::path& history, double t0) {
  return tamale::test::history_rows_after(slurp(history), t0);
}

// A rotating blade with a short relaxation, so the relaxed state and its report are in the restart state too.
const std::string kRotating = " -q --threads 1 --set rotor.rpm=20000 --set relax.tolerance=1e-2 --set relax.min_stops=2"
                              " --set relax.residual_tolerance=0.5 --set output.history_interval_s=1e-6";

}  // namespace

// Issue 15: a blade run checkpoints (restart.bin every output.restart_interval_s, the step landing on each) and a run
// continued from a checkpoint is bit-identical to the uninterrupted one: the history rows after the checkpoint, the
// final restart.bin and the final field dump; run.json keeps the relaxation's report and says where it continued from.
TEST(BladeRestart, ContinuedRunIsBitIdenticalToTheUninterruptedOne) {
  const fs::path a = scratch("restart_a"), b = scratch("restart_b"), c = scratch("restart_c");
  const std::string run_a = "run " + kCase + kRotating + " --set impulse.mode=both --set output.restart_interval_s=1e-4";
  ASSERT_EQ(run(run_a + " --set time.end_s=2e-4 -o " + a.string()), 0);
  ASSERT_EQ(run(run_a + " --set time.end_s=1e-4 -o " + b.string()), 0);
  ASSERT_TRUE(fs::exists(b / "restart.bin"));
  std::string out;
  ASSERT_EQ(run(run_a + " --set time.end_s=2e-4 --restart " + (b / "restart.bin").string() + " -o " + c.string(), &out), 0)
      << out;
  const auto ra = rows_after(a / "history.csv", 1e-4), rc = rows_after(c / "history.csv", 1e-4);
  EXPECT_EQ(ra.size(), 100u);
  EXPECT_TRUE(ra == rc);
  // The continued run's record is whole: the rows before its restart time come from restart.bin, so its history is
  // the uninterrupted run's but for the metadata line that says where it continued from.
  EXPECT_EQ(rows_after(c / "history.csv", -1).size(), 201u);
  EXPECT_TRUE(rows_after(c / "history.csv", -1) == rows_after(a / "history.csv", -1));
  EXPECT_TRUE(slurp(a / "restart.bin") == slurp(c / "restart.bin"));
  const auto ja = nlohmann::json::parse(slurp(a / "run.json")), jc = nlohmann::json::parse(slurp(c / "run.json"));
  const std::string last = "fields/step_" + [&] {
    std::ostringstream s;
    s << std::setw(6) << std::setfill('0') << ja["steps"].get<long>();
    return s.str();
  }() + ".vtu";
  EXPECT_FALSE(slurp(a / last).empty()) << last;
  EXPECT_TRUE(slurp(a / last) == slurp(c / last)) << last;
  EXPECT_EQ(jc["steps"], ja["steps"]);
  EXPECT_EQ(jc["relax"], ja["relax"]);
  EXPECT_EQ(jc["steady_tip_normal_displacement_m"], ja["steady_tip_normal_displacement_m"]);
  EXPECT_EQ(jc["energy"], ja["energy"]);
  EXPECT_EQ(jc["restart"]["from_t_s"], 1e-4);
  EXPECT_EQ(jc["restart"]["from_file"], (b / "restart.bin").string());
  EXPECT_FALSE(fs::exists(c / "relax.csv"));  // no second relaxation
  EXPECT_NE(slurp(c / "history.csv").find("# restart: "), std::string::npos);
  // The end state of b continues further with the restart: a later end time is needed.
  EXPECT_EQ(run(run_a + " --set time.end_s=1e-4 --restart " + (b / "restart.bin").string() + " -o " + c.string(), &out), 2);
  EXPECT_NE(out.find("must be later"), std::string::npos) << out;
  // Another mesh's state is refused by name, before the run directory is touched.
  EXPECT_EQ(run(run_a + " --set time.end_s=2e-4 --set mesh.span_elements=5 --restart " + (b / "restart.bin").string() +
                    " -o " + c.string(), &out), 2);
  EXPECT_NE(out.find((b / "restart.bin").string()), std::string::npos) << out;
  EXPECT_NE(out.find("nodes"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(c / "history.csv"));
}

// relaxed.bin, the state at t = 0 after the relaxation, starts another impulse study of the same blade and speed
// without relaxing again: a torsion run from a bending run's relaxed.bin is the torsion run that relaxed itself, row
// for row (the impulse's load shape is the case's, eqs. 20-21, not the file's).
TEST(BladeRestart, RelaxedStateStartsAnotherImpulse) {
  const fs::path a = scratch("relaxed_a"), d = scratch("relaxed_d"), e = scratch("relaxed_e");
  const std::string common = "run " + kCase + kRotating + " --set time.end_s=1e-4";
  ASSERT_EQ(run(common + " --set impulse.mode=bending -o " + a.string()), 0);
  ASSERT_TRUE(fs::exists(a / "relaxed.bin"));
  std::string out;
  ASSERT_EQ(run(common + " --set impulse.mode=torsion --restart " + (a / "relaxed.bin").string() + " -o " + d.string(), &out), 0)
      << out;
  ASSERT_EQ(run(common + " --set impulse.mode=torsion -o " + e.string()), 0);
  const auto rd = rows_after(d / "history.csv", -1), re = rows_after(e / "history.csv", -1);
  EXPECT_EQ(re.size(), 101u);  // t = 0 included
  EXPECT_TRUE(rd == re);
  EXPECT_NE(rows_after(a / "history.csv", -1), re);  // the bending impulse moved the blade otherwise
  EXPECT_TRUE(slurp(d / "restart.bin") == slurp(e / "restart.bin"));
  const auto jd = nlohmann::json::parse(slurp(d / "run.json")), je = nlohmann::json::parse(slurp(e / "run.json"));
  EXPECT_EQ(jd["relax"], je["relax"]);
  EXPECT_EQ(jd["restart"]["from_t_s"], 0.0);
  EXPECT_FALSE(fs::exists(d / "relax.csv"));
  EXPECT_FALSE(fs::exists(d / "relaxed.bin"));
  // A state of another speed is refused (its deflection and prestress are of 20,000 rpm), naming file and key.
  EXPECT_EQ(run(common + " --set rotor.rpm=10000 --restart " + (a / "relaxed.bin").string() + " -o " + d.string(), &out), 2);
  EXPECT_NE(out.find((a / "relaxed.bin").string()), std::string::npos) << out;
  EXPECT_NE(out.find("rotor.rpm = 10000"), std::string::npos) << out;
}
