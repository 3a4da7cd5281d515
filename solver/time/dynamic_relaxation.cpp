// Kinetic-energy damping.
#include "solver/time/dynamic_relaxation.hpp"

#include <algorithm>

namespace tamale {

RelaxationResult relax_dynamically(LagrangeSolver& s, const TimeStepController& tc, const RelaxConfig& c, bool& ok,
                                   const std::function<void(double, long)>& on_step) {
  RelaxationResult r;
  ok = true;
  double t = 0, dt_prev = 0, last_ke = 0, peak_max = 0;
  long step = 0;
  while (t < c.max_time_s) {
    const double dt = tc.next(s.stable_dt(), dt_prev, t, c.max_time_s);
    if (!s.advance(TimeStepController::half_step(dt, dt_prev), dt, 0.0)) {
      ok = false;
      break;
    }
    t += dt;
    dt_prev = dt;
    ++step;
    if (on_step) on_step(t, step);
    const double ke = s.last_work().kinetic;
    if (ke < last_ke) {  // past a kinetic-energy peak: stop the structure there
      peak_max = std::max(peak_max, last_ke);
      ++r.stops;
      r.final_peak_ratio = last_ke / peak_max;
      s.stop_motion();
      last_ke = 0;
      if (r.stops >= c.min_stops && r.final_peak_ratio < c.tolerance) {
        r.converged = true;
        break;
      }
    } else {
      last_ke = ke;
    }
  }
  r.steps = step;
  r.time_s = t;
  if (ok) s.stop_motion();
  return r;
}

}  // namespace tamale
