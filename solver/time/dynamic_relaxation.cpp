// Kinetic-energy damping.
#include "solver/time/dynamic_relaxation.hpp"

#include <algorithm>
#include <cmath>

#include "solver/boundary/rotating_frame.hpp"

namespace tamale {

double out_of_balance_ratio(const LagrangeSolver& s, Medium medium) {
  const NodeFields& n = s.nodes();
  const auto& of = s.node_medium();
  const std::uint8_t id = static_cast<std::uint8_t>(medium);
  double r2 = 0, p2 = 0;
  for (Index i = 0; i < n.size(); ++i) {
    if (of[i] != id) continue;
    double bx, by;
    centripetal_acceleration(s.omega(), n.cur.x[i], n.cur.y[i], bx, by);
    const double px = n.mass[i] * bx, py = n.mass[i] * by;
    const double f[3] = {n.fx[i] + n.hx[i] + px, n.fy[i] + n.hy[i] + py, n.fz[i] + n.hz[i]};
    for (int d = 0; d < 3; ++d)
      if (!(n.fixed[i] >> d & 1u)) r2 += f[d] * f[d];
    p2 += px * px + py * py;
  }
  return p2 > 0 ? std::sqrt(r2 / p2) : 0.0;
}

RelaxationResult relax_dynamically(LagrangeSolver& s, const TimeStepController& tc, const RelaxConfig& c, bool& ok,
                                   const std::function<void(double, long)>& on_step, Medium medium, double dt_prev,
                                   const std::function<double()>& residual) {
  // A model of this medium alone stops as stop_motion() does (the same operations, so the same bits).
  const bool alone = !s.has(medium == Medium::Solid ? Medium::Gas : Medium::Solid);
  auto stop = [&] {
    if (alone)
      s.stop_motion();
    else
      s.stop_motion(medium);
  };
  RelaxationResult r;
  ok = true;
  double t = 0, last_ke = 0, peak_max = 0;
  long step = 0;
  auto passes = [&] { return r.stops >= c.min_stops && r.final_peak_ratio < c.tolerance && r.residual < c.residual_tolerance; };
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
    const double ke = s.last_work(medium).kinetic;
    if (ke < last_ke) {  // past a kinetic-energy peak: stop the structure there
      peak_max = std::max(peak_max, last_ke);
      ++r.stops;
      r.final_peak_ratio = last_ke / peak_max;
      stop();
      last_ke = 0;
      r.residual = residual ? residual() : out_of_balance_ratio(s, medium);
      if (passes()) {
        r.converged = true;
        break;
      }
    } else {
      last_ke = ke;
    }
  }
  r.steps = step;
  r.time_s = t;
  r.dt_prev = dt_prev;
  if (ok) stop();
  return r;
}

}  // namespace tamale
