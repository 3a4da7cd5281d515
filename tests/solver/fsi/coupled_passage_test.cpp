// The coupled passage (issue 11) on the coarse passage of tests/solver/passage: with the blade locked the coupled
// model reproduces the rigid-blade design point (the slide surface with held masters is the slip wall it replaces);
// with the blade elastic the run carries the blade and interface columns, is bit-identical for 1 and 2 threads and
// continues bit-identically from a checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include "post/series.hpp"

namespace {

const std::string kCase = std::string(TAMALE_SOURCE_DIR) + "/cases/transonic-rotor/steady.toml";
const std::string kCoarse =
    " --set mesh.span_elements=4 --set mesh.chord_elements=8 --set fluid.mesh.upstream_elements=3"
    " --set fluid.mesh.downstream_elements=3 --set fluid.mesh.suction_elements=3 --set fluid.mesh.pressure_elements=3";

std::string run(const std::string& name, const std::string& extra) {
  const std::string out = "/tmp/tamale_coupled_" + name + "_" + std::to_string(::getpid());
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale run " + kCase + " -o " + out + " -q" + kCoarse + " " +
                          extra + " > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out;
}

double mean_after(const tamale::post::Series& s, const std::string& col, double t0) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.t[i] >= t0) {
      sum += s.column(col)[i];
      ++n;
    }
  return sum / n;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(CoupledPassage, LockedBladeReproducesTheRigidBladeDesignPoint) {
  const std::string common = " --threads 1 --set time.end_s=5e-3 --set output.history_interval_s=1e-4";
  const auto rigid = tamale::post::read_series(run("rigid", common), 20);
  const auto locked = tamale::post::read_series(run("locked", common + " --set fsi.enabled=true --set fsi.lock_blade=true"), 20);
  for (const char* col : {"mdot_in", "mdot_out", "pt_ratio"}) {
    const double a = mean_after(rigid, col, 4e-3), b = mean_after(locked, col, 4e-3);
    std::printf("coarse passage, last ms: %s rigid %.4f, locked coupled %.4f (%.2f %%)\n", col, a, b, 100 * (b - a) / a);
    // The two differ by round-off that the start-up transient amplifies; the limit cycle's swing is about 1 %.
    EXPECT_NEAR(b, a, 0.01 * std::fabs(a)) << col;
  }
}

// The locked blade at the air's own step against the same run at an 8 times smaller step: the remap leaves the air
// nodes on the blade a normal velocity that grows with the step; closed before the next level's forces (eq. 15's
// hourglass viscosity of the air reads it), the pressure ratio moves 0.11 % between the two steps (measured; the
// rigid blade's slip wall 0.12 % over 2-4 ms), where it moved 0.82 % when the slide surface closed it a step later.
TEST(CoupledPassage, LockedBladeAtTheAirsStepMatchesASmallerStep) {
  const std::string common = " --threads 1 --set time.end_s=1.5e-3 --set output.history_interval_s=5e-6"
                             " --set fsi.enabled=true --set fsi.lock_blade=true";
  const auto big = tamale::post::read_series(run("locked_big_step", common), 20);
  const auto small = tamale::post::read_series(run("locked_small_step", common + " --set time.dt_max_s=1.5e-7"), 20);
  const double a = mean_after(big, "pt_ratio", 1e-3), b = mean_after(small, "pt_ratio", 1e-3);
  std::printf("locked coarse passage, 1-1.5 ms: pressure ratio %.5f at the air's step, %.5f at 1.5e-7 s (%.2f %%)\n", a,
              b, 100 * (a - b) / b);
  EXPECT_NEAR(a, b, 4e-3 * b);
}

TEST(CoupledPassage, ElasticBladeRunsDeterministicallyAndRestartsBitIdentically) {
  const std::string common = " --set fsi.enabled=true --set output.history_interval_s=1e-5 --set output.restart_interval_s=2.5e-5";
  const std::string whole = run("whole", common + " --threads 1 --set time.end_s=5e-5");
  const auto h = tamale::post::read_series(whole, 5);
  for (const char* col : {"tip_le_normal", "interface_power", "interface_work", "energy_solid_kinetic", "energy_balance"})
    EXPECT_TRUE(h.has_column(col)) << col;
  EXPECT_GT(std::fabs(h.column("tip_le_normal").back()), 1e-6);  // the blade moves under the air and rotation
  EXPECT_GT(std::fabs(h.column("interface_work").back()), 0.0);
  const std::string two = run("two", common + " --threads 2 --set time.end_s=5e-5");
  EXPECT_EQ(slurp(whole + "/history.csv"), slurp(two + "/history.csv"));
  const std::string first = run("first", common + " --threads 1 --set time.end_s=2.5e-5");
  const std::string rest = run("rest", common + " --threads 1 --set time.end_s=5e-5 --restart " + first + "/restart.bin");
  EXPECT_EQ(slurp(whole + "/fields/final.vtu"), slurp(rest + "/fields/final.vtu"));
  EXPECT_EQ(slurp(whole + "/restart.bin"), slurp(rest + "/restart.bin"));
}

TEST(CoupledPassage, ClosedPassageConservesEnergyAndExchangesNormalMomentumExactly) {
  // The closed box: the elastic blade in still air, the passage closed by slip walls at its inflow and outflow
  // planes (periodic sides, slip hub and tip), no rotation, a bending impulse (eq. 20). Closed, so the solid's kinetic
  // and internal energy, the hourglass heat, the air's total energy (its q and hourglass heat are in its internal
  // energy) and the slide loss add up to the impulse's work at every sample.
  const std::string closed =
      " --threads 1 --set fsi.enabled=true --set rotor.rpm=0 --set boundary.inflow.faces= --set boundary.outflow.faces="
      " --set boundary.outflow.consistency=false --set boundary.slip.inflow=true --set boundary.slip.outflow=true"
      " --set initial.velocity=[0,0,0] --set initial.density=1.2 --set initial.pressure=101325 --set impulse.mode=bending"
      " --set impulse.force_n=1 --set impulse.duration_s=5e-5 --set time.end_s=1.5e-4 --set output.history_interval_s=1e-5";
  const auto h = tamale::post::read_series(run("closed", closed), 10);
  double worst = 0, worst_p = 0;
  for (double b : h.column("energy_balance")) worst = std::max(worst, std::fabs(b));
  for (double r : h.column("slide_momentum_residual")) worst_p = std::max(worst_p, r);
  const double air = h.column("energy_total").front(), impulse = h.column("work_external").back();
  std::printf("closed passage: |energy balance| <= %.3e J (air %.3f J, impulse work %.4e J, hourglass heat %.3e J, slide "
              "loss %.3e J); |sum of slide impulses| / sum |impulses on the blade| <= %.2e\n",
              worst, air, impulse, h.column("work_solid_hourglass").back(), h.column("work_slide_loss").back(), worst_p);
  EXPECT_GT(impulse, 1e-4);
  EXPECT_LT(worst, 1e-12 * air);  // round-off of sums of ~20 J over ~5000 steps
  EXPECT_LT(worst_p, 1e-13);      // equal and opposite impulses, every step
}

TEST(CoupledPassage, OpenPassageClosesItsEnergyBalanceToRoundOff) {
  // Through-flow at the design point: the air's total energy changes by what enters and leaves through the inflow
  // and outflow planes, the internal energy of the mass that crosses them (element fluxes) and the kinetic energy it
  // carries to the boundary nodes (the dual-mesh momentum fluxes), plus the work of the open boundaries' loads and the
  // centripetal work; the blade exchanges its share through the slide surface. The kinetic part was once left out
  // of energy_advected_in, and the balance drifted by about 6 J per ms (the relative kinetic energy falls through the
  // rotor: about 2e4 J/kg of 0.29 kg/s).
  const auto h = tamale::post::read_series(
      run("open", " --threads 1 --set fsi.enabled=true --set time.end_s=5e-4 --set output.history_interval_s=1e-5"), 10);
  double worst = 0, advected = 0;
  for (double b : h.column("energy_balance")) worst = std::max(worst, std::fabs(b));
  for (double a : h.column("energy_advected_in")) advected = std::max(advected, std::fabs(a));
  const double air = h.column("energy_total").front();
  std::printf("open passage, 0.5 ms: |energy balance| <= %.3e J (air %.3f J, net energy advected in up to %.3f J, "
              "open-boundary work %.3f J)\n", worst, air, advected, h.column("work_open_boundaries").back());
  EXPECT_GT(advected, 0.5);       // the flow does carry energy through (the balance is not trivially closed)
  EXPECT_LT(worst, 1e-12 * air);  // round-off of sums of ~25 J, as the closed passage
}

TEST(CoupledCli, MeshOfTheColumnCaseIsTheColumn) {
  const std::string out = "/tmp/tamale_column_mesh_" + std::to_string(::getpid()) + ".vtu";
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale mesh " + std::string(TAMALE_SOURCE_DIR) +
                          "/cases/verification/column/case.toml -o " + out + " --set column.cross_elements=2 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  EXPECT_EQ(::pclose(p), 0) << text;
  // 40 solid + 60 x 2 x 2 gas hexahedra; the slide surface's sets are there
  EXPECT_NE(text.find("280 hexahedra"), std::string::npos) << text;
  EXPECT_NE(text.find("air_interface"), std::string::npos) << text;
  EXPECT_NE(text.find("solid_end"), std::string::npos) << text;
}

}  // namespace
