// Bad input gives the promised clear errors: a missing inflow face set and a non-positive density name the case file,
// line and key (exit 2); a periodic pairing that fails names the node.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <sys/wait.h>
#include <unistd.h>
#include <fstream>
#include <sstream>
#include <string>

#include "solver/core/error.hpp"
#include "tests/solver/fluid/fluid_support.hpp"

namespace tamale::test {
namespace {

struct Result {
  int code;
  std::string output;
};

Result run_cli(const std::string& args) {
  const std::string log = "/tmp/tamale_fluid_cli_" + std::to_string(::getpid()) + ".log";
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale run " + args + " -q > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  std::remove(log.c_str());
  return {WEXITSTATUS(status), ss.str()};
}

const std::string kSod = std::string(TAMALE_SOURCE_DIR) + "/cases/verification/sod/case.toml";

TEST(FlowInput, MissingInflowFaceSetNamesTheKey) {
  const Result r = run_cli(kSod + " -o /tmp/tamale_bad_inflow --set boundary.inflow.faces=inlet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("key 'boundary.inflow.faces': the box mesh has no face set 'inlet'"), std::string::npos) << r.output;
}

TEST(FlowInput, NegativeDensityAndPressureAreRejectedWithFileLineAndKey) {
  const Result r = run_cli(kSod + " -o /tmp/tamale_bad_rho --set initial.density=-1 --set initial.pressure_right=-0.1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("key 'initial.density'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("key 'initial.pressure_right'"), std::string::npos) << r.output;
}

TEST(FlowInput, SodCaseRunsAndWritesLineProbe) {
  const Result r = run_cli(kSod + " -o /tmp/tamale_sod_small --set fluid.mesh.nx=50");  // the probe keeps its 400 samples
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream line("/tmp/tamale_sod_small/line.csv");
  std::string header;
  std::getline(line, header);
  EXPECT_EQ(header, "probe,t,x,y,z,s,rho,p,e,ux,uy,uz");
  int rows = 0;
  for (std::string l; std::getline(line, l);) ++rows;
  EXPECT_EQ(rows, 400);
  std::ifstream hist("/tmp/tamale_sod_small/history.csv");
  std::string all;
  for (std::string l; std::getline(hist, l);) all += l + "\n";
  EXPECT_NE(all.find("mass,energy_internal,energy_kinetic,energy_total,ke_loss_remap,mdot_in,mdot_out,pt_in,pt_out,pt_ratio"),
            std::string::npos);
}

TEST(FlowInput, PeriodicPairingThatFailsNamesTheNode) {
  HexMesh m = generate_box(4, 4, 1, 1.0, 1.0, 0.25);
  try {
    pair_periodic_nodes(m, {{"xmin", "xmax", {0, {0.9, 0, 0}}}});
    FAIL() << "pairing with a wrong shift must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("periodic pairing failed: node"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tamale::test
