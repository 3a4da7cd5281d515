// The tamale CLI end to end: help, exit codes, the run directory, bit-identical results for 1 and 2 threads, and a
// failed run that keeps its last good state.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace fs = std::filesystem;

namespace {

const std::string kBin = std::string(TAMALE_BIN_DIR) + "/tamale";
const std::string kCase = std::string(TAMALE_SOURCE_DIR) + "/cases/transonic-rotor/vacuum.toml";

int run(const std::string& args, std::string* output = nullptr) {
  // ctest runs each test in its own process, side by side: the log name must be unique per process and call.
  static int calls = 0;
  const fs::path log = fs::temp_directory_path() /
                       ("tamale_cli_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".log");
  const int status = std::system((kBin + " " + args + " > " + log.string() + " 2>&1").c_str());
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
  const std::string ha = slurp(a / "history.csv"), hb = slurp(b / "history.csv");
  EXPECT_GT(ha.size(), 10000u);
  EXPECT_EQ(ha, hb);
  EXPECT_EQ(slurp(a / "relax.csv"), slurp(b / "relax.csv"));
  const auto j = nlohmann::json::parse(slurp(a / "run.json"));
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
