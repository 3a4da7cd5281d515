// Variable time step (paper p. 5): Δt^n from the Lagrangian limit with a safety factor, limited in growth, landing
// on the end time without a sliver of a last step; Δt^{n-1/2} = ½(Δt^n + Δt^{n-1}) for the velocity update (eq. 17).
#pragma once
#include <algorithm>

namespace tamale {

struct TimeStepController {
  double cfl = 0.9, dt_max = 1e-5, growth = 1.1;

  /// Next Δt^n given the stable limit at t^n, the previous step (0 before the first) and the time left to `t_end`.
  double next(double stable, double previous, double t, double t_end) const {
    double dt = std::min(cfl * stable, dt_max);
    if (previous > 0) dt = std::min(dt, growth * previous);
    const double left = t_end - t;
    if (left <= dt) return left;
    if (left < 2.0 * dt) return 0.5 * left;  // two equal steps rather than one full and one tiny
    return dt;
  }
  static double half_step(double dt, double previous) { return 0.5 * (dt + previous); }
};

}  // namespace tamale
