// The elastic column radiating into a gas duct (cases/verification/column, issue 11) against its exact complex
// frequency (post/column_exact.hpp): the first mode's decay rate and frequency within 3 % for three gas/solid
// impedance ratios r between 0.004 and 0.1 with an open (non-reflecting) far end; with a closed far end no decay and
// the shifted frequency; the non-matching slide surface (2 and 3 gas elements across the solid's one) within 1 % of
// the matching one; and the closed (wall) column's energy balance at round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "post/column_exact.hpp"
#include "post/series.hpp"
#include "tests/solver/fsi/column_fit.hpp"

namespace {

const std::string kCase = std::string(TAMALE_SOURCE_DIR) + "/cases/verification/column/case.toml";

struct Solid {
  double density, modulus;
};
// c_s = 1000 m/s throughout; the gas (10 bar, 11.85 kg/m^3, c_g = 343.7 m/s) fixed: r = 0.0041, 0.041, 0.10.
constexpr Solid kHeavy{1000, 1e9}, kMid{100, 1e8}, kLight{40, 4e7};

std::string run(const std::string& name, const Solid& s, const std::string& extra) {
  const std::string out = "/tmp/tamale_column_" + name + "_" + std::to_string(::getpid());
  const std::string cmd = std::string(TAMALE_BIN_DIR) + "/tamale run " + kCase + " -o " + out +
                          " -q --threads 1 --set structure.density=" + std::to_string(s.density) +
                          " --set structure.youngs_modulus=" + std::to_string(s.modulus) + " " + extra +
                          " > /dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out;
}

tamale::post::ColumnProblem problem(const Solid& s, bool open) {
  tamale::post::ColumnProblem p;
  p.solid_density = s.density;
  p.solid_modulus = s.modulus;
  p.gas_density = 11.85;
  p.gas_sound_speed = std::sqrt(1.4 * 1.0e6 / 11.85);
  p.open = open;
  return p;
}

using Fit = tamale::test::ColumnFit;
// The paper's estimator on the interface displacement (column_fit.hpp).
Fit fit(const std::string& dir) { return tamale::test::fit_interface(dir); }

void expect_open(const std::string& name, const Solid& solid) {
  const auto exact = tamale::post::column_first_mode(problem(solid, true));
  const Fit got = fit(run(name, solid, ""));
  const double sigma = got.decay_per_s;
  std::printf("column open, r = %.4f: f %.3f Hz (exact %.3f), decay %.4f 1/s (exact %.4f), zeta %.3e (exact %.3e)\n",
              problem(solid, true).gas_density * problem(solid, true).gas_sound_speed /
                  (solid.density * std::sqrt(solid.modulus / solid.density)),
              got.frequency_hz, exact.frequency_hz, sigma, exact.decay_per_s, got.zeta, exact.zeta);
  // 3 %: the lumped single-point bar of 40 elements is 0.1 % soft (dispersion (kh)²/24), the open end reflects
  // 3e-4 of a plane wave; the tolerance is the issue's.
  EXPECT_NEAR(got.frequency_hz, exact.frequency_hz, 0.03 * exact.frequency_hz);
  EXPECT_NEAR(sigma, exact.decay_per_s, 0.03 * exact.decay_per_s);
}

TEST(ColumnInDuct, OpenEndDecayAndFrequencyMatchTheExactSolutionAtThreeImpedanceRatios) {
  expect_open("open_heavy", kHeavy);
  expect_open("open_mid", kMid);
  expect_open("open_light", kLight);
}

TEST(ColumnInDuct, ClosedEndDoesNotDampAndShiftsTheFrequency) {
  for (const Solid& s : {kMid, kLight}) {
    const auto exact = tamale::post::column_first_mode(problem(s, false));
    const Fit got = fit(run("wall", s, "--set column.far_end=wall"));
    const auto open = tamale::post::column_first_mode(problem(s, true));
    std::printf("column wall: f %.3f Hz (exact %.3f, uncoupled %.3f), zeta %.2e (open: %.2e)\n", got.frequency_hz,
                exact.frequency_hz, open.frequency_hz, got.zeta, open.zeta);
    EXPECT_NEAR(got.frequency_hz, exact.frequency_hz, 0.03 * (exact.frequency_hz));
    // No decay: the wall returns what the column radiates, so the envelope fit over 5 periods sees only the beat with
    // the gas column's modes, far below the open duct's decay.
    EXPECT_LT(std::fabs(got.zeta), 0.15 * open.zeta);
  }
}

TEST(ColumnInDuct, NonMatchingSlideSurfaceGivesTheMatchingAnswer) {
  const Fit one = fit(run("cross1", kMid, ""));
  for (int cross : {2, 3}) {
    const Fit got = fit(run("cross" + std::to_string(cross), kMid, "--set column.cross_elements=" + std::to_string(cross)));
    std::printf("column, %d gas elements across: f %.4f Hz, zeta %.5e (matching: %.4f Hz, %.5e)\n", cross,
                got.frequency_hz, got.zeta, one.frequency_hz, one.zeta);
    EXPECT_NEAR(got.frequency_hz, one.frequency_hz, 0.01 * one.frequency_hz);
    EXPECT_NEAR(got.zeta, one.zeta, 0.01 * one.zeta);
  }
}

TEST(ColumnInDuct, ClosedColumnConservesEnergyToRoundOff) {
  const std::string dir = run("energy", kMid, "--set column.far_end=wall --set column.cross_elements=2");
  const tamale::post::Series s = tamale::post::read_series(dir);
  const auto& balance = s.column("energy_balance");
  const auto& gas = s.column("energy_total");
  const auto& loss = s.column("work_slide_loss");
  double worst = 0;
  for (double b : balance) worst = std::max(worst, std::fabs(b));
  std::printf("closed column: |energy balance| <= %.3e J of %.4e J (air) and %.3e J (mode); slide loss %.3e J\n", worst,
              gas.front(), s.column("energy_solid_kinetic").front(), loss.back());
  // Round-off of sums of ~1e4 J of air energy over ~1e3 steps: 1e-10 relative.
  EXPECT_LT(worst, 1e-10 * gas.front());
}

}  // namespace
