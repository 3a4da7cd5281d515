// Time shape of the impulse (paper p. 7: a force held for 100 µs) on the staggered grid.
#pragma once
#include <algorithm>

namespace tamale {

/// Weight of the load at level n: the fraction of its interval [t − ½Δt^{n−1}, t + ½Δt^n] (the span over which the
/// level-n force acts in eq. 17) that lies inside the impulse [0, T]. Summed with Δt^{n−1/2} over the steps it gives T
/// exactly, whatever the (variable) time steps: the impulse f·T is delivered without a staircase error.
inline double impulse_weight(double t, double dt_prev, double dt, double duration) {
  const double a = t - 0.5 * dt_prev, b = t + 0.5 * dt;
  const double overlap = std::max(0.0, std::min(b, duration) - std::max(a, 0.0));
  return b > a ? overlap / (b - a) : 0.0;
}

}  // namespace tamale
