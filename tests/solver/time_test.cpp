// Time discretisation pieces: the impulse weighting and the step controller.
#include <gtest/gtest.h>

#include <random>

#include "solver/time/impulse.hpp"
#include "solver/time/time_step.hpp"

using namespace tamale;

TEST(Impulse, DeliversExactlyTheDurationForAnyStepSequence) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.3e-6, 1.7e-6);
  const double T = 100e-6;
  double t = 0, dt_prev = 0, total = 0;
  while (t < 3 * T) {
    const double dt = u(rng);
    total += impulse_weight(t, dt_prev, dt, T) * TimeStepController::half_step(dt, dt_prev);
    t += dt;
    dt_prev = dt;
  }
  EXPECT_NEAR(total, T, 1e-18);
}

TEST(TimeStep, GrowthClampAndLandingOnTheEndTime) {
  const TimeStepController tc{0.9, 1.0, 1.1};
  EXPECT_DOUBLE_EQ(tc.next(1.0, 0.1, 0.0, 100.0), 0.11);  // growth limited
  EXPECT_DOUBLE_EQ(tc.next(1.0, 0.0, 0.0, 100.0), 0.9);   // CFL factor
  EXPECT_DOUBLE_EQ(tc.next(1.0, 0.9, 99.5, 100.0), 0.5);  // lands on the end time
  EXPECT_NEAR(tc.next(1.0, 0.9, 98.8, 100.0), 0.6, 1e-12);  // two equal steps, never a sliver
}
