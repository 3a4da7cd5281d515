// The paper's exit-pressure consistency loop (p. 6) through the CLI: a straight duct whose exit pressure starts 6 %
// low settles on the inflow's static pressure (loss-free Euler flow: the independent answer is p_exit = p_in), and
// run.json reports it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>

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
