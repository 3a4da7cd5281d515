// The objective stress update: a spin alone rotates the stress exactly (Hughes–Winget), so rigid rotation of a
// stressed body neither creates nor destroys stress; a pure stretch adds Hooke's increment.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/lagrange/stress_update.hpp"

using namespace tamale;

TEST(StressUpdate, SpinRotatesTheStressExactly) {
  const LinearElastic m = LinearElastic::from_engineering(206e9, 0.28, 7830);
  Stress s{3e8, -1e8, 0.5e8, 2e7, 0, 0};
  const Stress s0 = s;
  const double omega = 2000.0, dt = 1e-5;  // about z; L = W, D = 0
  const double l[3][3] = {{0, -omega, 0}, {omega, 0, 0}, {0, 0, 0}};
  const int n = 500;
  for (int i = 0; i < n; ++i) s = advance_stress_linear_elastic(s, l, dt, m);
  // Each Cayley step rotates by exactly 2 atan(ω Δt / 2).
  const double a = n * 2.0 * std::atan(0.5 * omega * dt), c = std::cos(a), sn = std::sin(a);
  const double xx = c * c * s0.xx - 2 * c * sn * s0.xy + sn * sn * s0.yy;
  const double yy = sn * sn * s0.xx + 2 * c * sn * s0.xy + c * c * s0.yy;
  const double xy = c * sn * (s0.xx - s0.yy) + (c * c - sn * sn) * s0.xy;
  EXPECT_NEAR(s.xx, xx, 1e-6 * 3e8);
  EXPECT_NEAR(s.yy, yy, 1e-6 * 3e8);
  EXPECT_NEAR(s.xy, xy, 1e-6 * 3e8);
  EXPECT_NEAR(s.zz, s0.zz, 1e-6);
  EXPECT_NEAR(s.xx + s.yy + s.zz, s0.xx + s0.yy + s0.zz, 1e-6 * 3e8);  // invariants kept
}

TEST(StressUpdate, UniaxialStretchGivesHookesLaw) {
  const LinearElastic m = LinearElastic::from_engineering(200e9, 0.25, 7800);
  const double rate = 10.0, dt = 1e-6;
  const double l[3][3] = {{rate, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  const Stress s = advance_stress_linear_elastic({0, 0, 0, 0, 0, 0}, l, dt, m);
  EXPECT_NEAR(s.xx, (m.lambda + 2 * m.mu) * rate * dt, 1e-9);
  EXPECT_NEAR(s.yy, m.lambda * rate * dt, 1e-9);
  EXPECT_NEAR(s.xy, 0.0, 1e-12);
}
