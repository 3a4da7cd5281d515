// The exact Riemann solver of post/riemann_exact.hpp against Toro's Table 4.2 (star states of tests 1-3) and the
// structure of the Sod profile (Toro test 1 at t = 0.2, diaphragm at 0.5): the constant states, the wave positions,
// and the isentropic, characteristic relations inside the rarefaction fan.
#include <gtest/gtest.h>

#include <cmath>

#include "post/error.hpp"
#include "post/riemann_exact.hpp"

using tamale::post::ExactRiemannSolver;
using tamale::post::GasState;

TEST(ExactRiemann, ToroTest1StarStateMatchesTable42) {
  const ExactRiemannSolver r({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  EXPECT_NEAR(r.p_star(), 0.30313, 5e-6);
  EXPECT_NEAR(r.u_star(), 0.92745, 5e-6);
  EXPECT_NEAR(r.rho_star_left(), 0.42632, 5e-6);
  EXPECT_NEAR(r.rho_star_right(), 0.26557, 5e-6);
  EXPECT_LT(r.iterations(), 10);
}

TEST(ExactRiemann, ToroTests2And3StarStatesMatchTable42) {
  const ExactRiemannSolver two({1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, 1.4);  // two strong rarefactions ("123 problem")
  EXPECT_NEAR(two.p_star(), 0.00189, 5e-6);
  EXPECT_NEAR(two.u_star(), 0.0, 1e-12);
  EXPECT_NEAR(two.rho_star_left(), 0.02185, 5e-6);
  const ExactRiemannSolver three({1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, 1.4);  // strong shock
  EXPECT_NEAR(three.p_star(), 460.894, 5e-4);
  EXPECT_NEAR(three.u_star(), 19.5975, 5e-5);
  EXPECT_NEAR(three.rho_star_right(), 5.99924, 5e-5);
}

TEST(ExactRiemann, SodProfileIsPiecewiseWithTheWavesWhereTheyBelong) {
  const double g = 1.4, t = 0.2, x0 = 0.5;
  const ExactRiemannSolver r({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, g);
  const auto at = [&](double x) { return r.sample((x - x0) / t); };
  // Undisturbed left of the fan head (x0 - c_L t = 0.263) and right of the shock (x0 + S t = 0.850).
  EXPECT_EQ(at(0.1).rho, 1.0);
  EXPECT_EQ(at(0.26).p, 1.0);
  EXPECT_EQ(at(0.86).rho, 0.125);
  EXPECT_EQ(at(0.95).u, 0.0);
  // Star region: both sides of the contact at x0 + u* t = 0.6855 share p* and u*; the density jumps.
  for (double x : {0.55, 0.68, 0.69, 0.84}) {
    EXPECT_DOUBLE_EQ(at(x).p, r.p_star()) << x;
    EXPECT_DOUBLE_EQ(at(x).u, r.u_star()) << x;
  }
  EXPECT_DOUBLE_EQ(at(0.68).rho, r.rho_star_left());
  EXPECT_DOUBLE_EQ(at(0.69).rho, r.rho_star_right());
  // The shock speed from the Rankine-Hugoniot mass balance across it, ρ_R S = ρ*_R (S − u*): the jump sits there.
  const double s_shock = r.rho_star_right() * r.u_star() / (r.rho_star_right() - 0.125);
  EXPECT_NEAR(s_shock, 1.75216, 1e-4);
  EXPECT_EQ(at(x0 + s_shock * t - 1e-6).rho, r.rho_star_right());
  EXPECT_EQ(at(x0 + s_shock * t + 1e-6).rho, 0.125);
  // Inside the fan (0.263 < x < 0.486): a left-facing characteristic, u − c = x/t, and isentropic p/ρ^γ = p_L/ρ_L^γ.
  double rho_prev = 1.0;
  for (double x : {0.28, 0.33, 0.4, 0.45, 0.48}) {
    const double s = (x - x0) / t;
    const GasState q = r.sample(s);
    EXPECT_NEAR(q.u - std::sqrt(g * q.p / q.rho), s, 1e-12) << x;
    EXPECT_NEAR(q.p / std::pow(q.rho, g), 1.0, 1e-12) << x;
    EXPECT_LT(q.rho, rho_prev) << x;
    EXPECT_GT(q.rho, r.rho_star_left()) << x;
    rho_prev = q.rho;
  }
  EXPECT_EQ(r.profile({0.1, 0.9}, x0, t).size(), 2u);
}

TEST(ExactRiemann, BadStatesAreInputErrors) {
  EXPECT_THROW(ExactRiemannSolver({1.0, 0.0, -1.0}, {0.125, 0.0, 0.1}, 1.4), tamale::post::InputError);
  EXPECT_THROW(ExactRiemannSolver({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.0), tamale::post::InputError);
  EXPECT_THROW(ExactRiemannSolver({1.0, -20.0, 0.4}, {1.0, 20.0, 0.4}, 1.4), tamale::post::InputError);  // vacuum
  const ExactRiemannSolver r({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  EXPECT_THROW(r.profile({0.5}, 0.5, 0.0), tamale::post::InputError);
}
