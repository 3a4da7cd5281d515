// Structural subcycling (issue 14, solver/lagrange/subcycle.cpp): the blade on its own substeps inside the air's step.
// Against the paper's single common step (time.subcycle = false) and the exact answer: the column's decay rate and
// frequency within 1 % at several substep counts; the closed coupled passage's energy balance at round-off and its
// interface impulses equal and opposite; bit-identical for 1 and 2 threads; a restart continues bit-identically.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "post/column_exact.hpp"
#include "post/series.hpp"
#include "tests/solver/fsi/column_fit.hpp"

namespace {

const std::string kColumn = std::string(TAMALE_SOURCE_DIR) + "/cases/verification/column/case.toml";
const std::string kPassage = std::string(TAMALE_SOURCE_DIR) + "/cases/transonic-rotor/steady.toml";
const std::string kCoarse =
    " --set mesh.span_elements=4 --set mesh.chord_elements=8 --set fluid.mesh.upstream_elements=3"
    " --set fluid.mesh.downstream_elements=3 --set fluid.mesh.suction_elements=3 --set fluid.mesh.pressure_elements=3";

int run_status(const std::string& kase, const std::string& name, const std::string& extra, std::string& out) {
  out = "/tmp/tamale_subcycle_" + name + "_" + std::to_string(::getpid());
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale run " + kase + " -o " + out + " -q " + extra +
                          " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string run(const std::string& kase, const std::string& name, const std::string& extra) {
  std::string out;
  EXPECT_EQ(run_status(kase, name, extra, out), 0) << name << ": " << extra;
  return out;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

nlohmann::json coupled_json(const std::string& dir) { return nlohmann::json::parse(slurp(dir + "/run.json"))["coupled"]; }

using Fit = tamale::test::ColumnFit;
// The paper's estimator on the interface displacement (column_fit.hpp).
Fit fit(const std::string& dir) { return tamale::test::fit_interface(dir); }

// The column with r = 0.041 (column_test.cpp's middle ratio): its solid 2, 4 and 8 times finer than the gas's step
// needs (40, 80, 160 solid elements), subcycled against the single step on the same mesh and against the exact
// complex frequency (post/column_exact.hpp).
TEST(Subcycling, ColumnDecayAndFrequencyMatchTheSingleStepAndTheExactAnswerAtSeveralSubstepCounts) {
  tamale::post::ColumnProblem p;
  p.solid_density = 100;
  p.solid_modulus = 1e8;
  p.gas_density = 11.85;
  p.gas_sound_speed = std::sqrt(1.4 * 1.0e6 / 11.85);
  p.open = true;
  const auto exact = tamale::post::column_first_mode(p);
  const std::string solid = " --threads 1 --set structure.density=100 --set structure.youngs_modulus=1e8";
  int last_n = 0;
  for (int elements : {40, 80, 160}) {
    const std::string mesh = solid + " --set column.solid_elements=" + std::to_string(elements);
    const std::string one_dir = run(kColumn, "col1_" + std::to_string(elements), mesh + " --set time.subcycle=false");
    const std::string sub_dir = run(kColumn, "colsub_" + std::to_string(elements), mesh);
    const Fit one = fit(one_dir), sub = fit(sub_dir);
    const nlohmann::json c1 = coupled_json(one_dir), cs = coupled_json(sub_dir);
    const int n = cs["substeps"].get<int>();
    std::printf("column, %d solid elements: %d substeps; f %.4f Hz (single step %.4f, exact %.4f), decay %.5f 1/s "
                "(single step %.5f, exact %.5f)\n",
                elements, n, sub.frequency_hz, one.frequency_hz, exact.frequency_hz, sub.decay_per_s, one.decay_per_s,
                exact.decay_per_s);
    EXPECT_TRUE(cs["subcycle"].get<bool>());
    EXPECT_FALSE(c1["subcycle"].get<bool>());
    EXPECT_EQ(c1["substeps"].get<int>(), 1);
    EXPECT_GT(n, last_n);  // the finer solid takes more substeps
    last_n = n;
    EXPECT_NEAR(sub.frequency_hz, one.frequency_hz, 0.01 * one.frequency_hz);
    EXPECT_NEAR(sub.decay_per_s, one.decay_per_s, 0.01 * one.decay_per_s);
    EXPECT_NEAR(sub.frequency_hz, exact.frequency_hz, 0.01 * exact.frequency_hz);
    EXPECT_NEAR(sub.decay_per_s, exact.decay_per_s, 0.01 * exact.decay_per_s);
  }
  EXPECT_GE(last_n, 6);
}

// The closed passage of coupled_passage_test.cpp (still air, slip walls at inflow and outflow, a bending impulse),
// subcycled: the work the air does on the blade over the substeps is what the air's elements lose over its steps, so
// the coupled balance (energy_balance) stays at round-off; the slide surface's impulses are equal and opposite.
TEST(Subcycling, ClosedPassageConservesEnergyAndExchangesNormalMomentumExactly) {
  const std::string closed =
      kCoarse +
      " --threads 1 --set fsi.enabled=true --set rotor.rpm=0 --set boundary.inflow.faces= --set boundary.outflow.faces="
      " --set boundary.outflow.consistency=false --set boundary.slip.inflow=true --set boundary.slip.outflow=true"
      " --set initial.velocity=[0,0,0] --set initial.density=1.2 --set initial.pressure=101325 --set impulse.mode=bending"
      " --set impulse.force_n=1 --set impulse.duration_s=5e-5 --set time.end_s=4e-4 --set output.history_interval_s=1e-5";
  const std::string dir = run(kPassage, "closed", closed);
  const auto h = tamale::post::read_series(dir, 10);
  double worst = 0, worst_p = 0;
  for (double b : h.column("energy_balance")) worst = std::max(worst, std::fabs(b));
  for (double r : h.column("slide_momentum_residual")) worst_p = std::max(worst_p, r);
  const double air = h.column("energy_total").front(), impulse = h.column("work_external").back();
  const nlohmann::json c = nlohmann::json::parse(slurp(dir + "/run.json"));
  const long steps = c["steps"].get<long>();
  const int n = c["coupled"]["substeps"].get<int>();
  std::printf("closed passage, subcycled: %ld air steps of %d substeps; |energy balance| <= %.3e J (air %.3f J, impulse "
              "work %.4e J, slide loss %.3e J); |sum of slide impulses| / sum |impulses on the blade| <= %.2e\n",
              steps, n, worst, air, impulse, h.column("work_slide_loss").back(), worst_p);
  EXPECT_GT(n, 3);
  EXPECT_GT(steps, 300);
  EXPECT_GT(impulse, 1e-4);
  EXPECT_LT(worst, 1e-12 * air);
  EXPECT_LT(worst_p, 1e-13);
  // The air's light slaves on the steel blade keep K nearly diagonal: the iterative solve never leaves it to the LU.
  EXPECT_EQ(c["coupled"]["slide_surface"]["direct_solves"].get<long>(), 0);
}

// The coarse passage in through-flow at 20,000 rpm (rotation, hub slaves on the slip wall, open boundaries): the
// subcycled run is bit-identical on 1 and 2 threads and continues bit-identically from its checkpoint.
TEST(Subcycling, RotatingPassageIsBitIdenticalForOneAndTwoThreadsAndRestartsBitExactly) {
  const std::string common = kCoarse +
                             " --set fsi.enabled=true --set impulse.mode=bending --set impulse.force_n=0.5"
                             " --set output.history_interval_s=1e-5 --set output.restart_interval_s=2.5e-5";
  const std::string whole = run(kPassage, "whole", common + " --threads 1 --set time.end_s=5e-5");
  const std::string two = run(kPassage, "two", common + " --threads 2 --set time.end_s=5e-5");
  EXPECT_GT(coupled_json(whole)["substeps"].get<int>(), 3);
  EXPECT_EQ(slurp(whole + "/history.csv"), slurp(two + "/history.csv"));
  EXPECT_EQ(slurp(whole + "/restart.bin"), slurp(two + "/restart.bin"));
  const std::string first = run(kPassage, "first", common + " --threads 1 --set time.end_s=2.5e-5");
  const std::string rest =
      run(kPassage, "rest", common + " --threads 1 --set time.end_s=5e-5 --restart " + first + "/restart.bin");
  EXPECT_EQ(slurp(whole + "/fields/final.vtu"), slurp(rest + "/fields/final.vtu"));
  EXPECT_EQ(slurp(whole + "/restart.bin"), slurp(rest + "/restart.bin"));
  // A subcycled state is refused by the common step (its solid velocities lie on the substep), as bad input...
  std::string refused;
  EXPECT_EQ(run_status(kPassage, "refused",
                       common + " --threads 1 --set time.end_s=5e-5 --set time.subcycle=false --restart " + first +
                           "/restart.bin",
                       refused),
            2);
  // ...but a common-step state is continued subcycled (a study's relaxed.bin comes from the common-step relaxation),
  // its energy balance still closed.
  const std::string single =
      run(kPassage, "single", common + " --threads 1 --set time.end_s=2.5e-5 --set time.subcycle=false");
  const std::string switched =
      run(kPassage, "switched", common + " --threads 1 --set time.end_s=5e-5 --restart " + single + "/restart.bin");
  const nlohmann::json c = coupled_json(switched);
  EXPECT_GT(c["substeps"].get<int>(), 3);
  EXPECT_LT(std::fabs(c["energy_J"]["balance"].get<double>()), 1e-12 * c["energy_J"]["advected_in"].get<double>() + 1e-12);
}

TEST(Subcycling, BadValueIsAnInputErrorNamingTheKey) {
  std::string out;
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale run " + kColumn + " -o /tmp/tamale_subcycle_bad_" +
                          std::to_string(::getpid()) + " -q --set time.subcycle=maybe 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int rc = ::pclose(p);
  EXPECT_EQ(WEXITSTATUS(rc), 2) << out;
  EXPECT_NE(out.find("time.subcycle"), std::string::npos) << out;
}

}  // namespace
