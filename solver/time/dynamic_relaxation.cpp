// Kinetic-energy damping.
#include "solver/time/dynamic_relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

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

namespace {

// Eq. (16)'s acceleration of node i at rest from the level's forces: stress, hourglass, centripetal (eq. 13); the
// Coriolis term vanishes with the velocity.
void rest_acceleration(const LagrangeSolver& s, Index i, double (&a)[3]) {
  const NodeFields& n = s.nodes();
  double bx, by;
  centripetal_acceleration(s.omega(), n.cur.x[i], n.cur.y[i], bx, by);
  a[0] = (n.fx[i] + n.hx[i]) * n.inv_mass[i] + bx;
  a[1] = (n.fy[i] + n.hy[i]) * n.inv_mass[i] + by;
  a[2] = (n.fz[i] + n.hz[i]) * n.inv_mass[i];
}

// The medium at rest at the current time level t^{n+1}: u^{n+1/2} = −½Δt^n a^{n+1} (clamped directions zero), so the
// next step's velocity update, Δt^{n+1/2} = ½(Δt^n + Δt^{n+1}), gives ½Δt^{n+1} a^{n+1}. Per node, no reduction.
void rest_at_level(LagrangeSolver& s, Medium medium, double dt_prev) {
  NodeFields& n = s.nodes();
  const auto& of = s.node_medium();
  const std::uint8_t id = static_cast<std::uint8_t>(medium);
  for (Index i = 0; i < n.size(); ++i) {
    if (of[i] != id) continue;
    double a[3];
    rest_acceleration(s, i, a);
    double* v[3] = {&n.cur.vx[i], &n.cur.vy[i], &n.cur.vz[i]};
    for (int d = 0; d < 3; ++d) *v[d] = (n.fixed[i] >> d & 1u) ? 0.0 : -0.5 * dt_prev * a[d];
  }
}

// Velocities u⁻ of the medium such that the next step, of Δt^{n+1/2} = dt_half, gives u⁺ = delta / dt (eq. 17 with
// its time-centred Coriolis term, boundary/rotating_frame.hpp, inverted), so that eq. (18) moves it by delta.
void set_step_displacement(LagrangeSolver& s, Medium medium, const std::vector<double>& delta, double dt_half,
                           double dt) {
  NodeFields& n = s.nodes();
  const auto& of = s.node_medium();
  const std::uint8_t id = static_cast<std::uint8_t>(medium);
  const double c = dt_half * s.omega(), inv = 1.0 / (1.0 + c * c);
  for (Index i = 0; i < n.size(); ++i) {
    if (of[i] != id) continue;
    double a[3];
    rest_acceleration(s, i, a);
    const double wx = delta[3 * i] / dt, wy = delta[3 * i + 1] / dt, wz = delta[3 * i + 2] / dt;
    const double p = wx - dt_half * a[0] + c * wy, q = wy - dt_half * a[1] - c * wx;
    n.cur.vx[i] = (n.fixed[i] & 1u) ? 0.0 : (p + c * q) * inv;
    n.cur.vy[i] = (n.fixed[i] & 2u) ? 0.0 : (q - c * p) * inv;
    n.cur.vz[i] = (n.fixed[i] & 4u) ? 0.0 : wz - dt_half * a[2];
  }
}

// relax.method = "damped": eq. (17) with mass-proportional damping c = 2ω₁ (critical for the lowest mode, of ω₁; every
// mode then decays as e^{−ω₁t}), applied to the medium's u^{n+1/2} after the step as the factor (1 − ω₁Δt)/(1 + ω₁Δt)
// of the velocity update's implicit damping term. Kinetic-energy stops stall where a flow keeps feeding an undamped
// blade's high modes: a stop every few steps at their peaks, the bending mode never gathering speed (the coarse
// assumed-strain blade in flow: 8,404 stops in 2 ms, the tip creeping 6e-8 m per 0.1 ms, residual 0.024). Damping
// does not wait for a peak. ω₁ must be the lowest mode's: the released blade's first kinetic-energy peak is its
// radial stretch (measured: a quarter period of 6.7 µs, 37 kHz, on the 8 × 6 blade), and damping critical for that
// overdamps bending into a creep (a million steps to 1e-4).
void damp_medium(LagrangeSolver& s, Medium medium, double omega1, double dt) {
  NodeFields& n = s.nodes();
  const auto& of = s.node_medium();
  const std::uint8_t id = static_cast<std::uint8_t>(medium);
  const double f = (1.0 - omega1 * dt) / (1.0 + omega1 * dt);
  for (Index i = 0; i < n.size(); ++i) {
    if (of[i] != id) continue;
    n.cur.vx[i] *= f;
    n.cur.vy[i] *= f;
    n.cur.vz[i] *= f;
  }
}

}  // namespace

RelaxationResult relax_dynamically(LagrangeSolver& s, const TimeStepController& tc, const RelaxConfig& c, bool& ok,
                                   const std::function<void(double, long)>& on_step, Medium medium, double dt_prev,
                                   const std::function<double()>& residual, KineticStop rule) {
  // A model of this medium alone stops as stop_motion() does (the same operations, so the same bits).
  const bool alone = !s.has(medium == Medium::Solid ? Medium::Gas : Medium::Solid);
  const bool at_rest = rule == KineticStop::PeakAtRest;
  auto stop = [&] {
    if (alone)
      s.stop_motion();
    else
      s.stop_motion(medium);
    if (at_rest) rest_at_level(s, medium, dt_prev);
  };
  RelaxationResult r;
  ok = true;
  double t = 0, last_ke = 0, peak_max = 0;
  long step = 0;
  auto passes = [&] { return r.stops >= c.min_stops && r.final_peak_ratio < c.tolerance && r.residual < c.residual_tolerance; };
  // relax.method = "damped" (damp_medium): no stops; damping critical at ω₁ from the release, the test every
  // `check_every` steps (a sixteenth of ω₁'s period at the first step's size), the kinetic energy against its largest.
  const double omega1 = c.damped ? 2.0 * std::numbers::pi * c.damping_frequency_hz : 0.0;
  long check_every = 0, next_check = 0;
  r.omega1 = omega1;
  // PeakAtRest: u^{n-1/2} of the medium (the step before the last) and the step sizes Δt^{n-1}, Δt^n, for the step
  // back at a stop (none when damped: it never stops).
  const bool steps_back = at_rest && omega1 == 0;
  const Index nn = s.nodes().size();
  std::vector<double> u_before, delta;
  double dt_before = 0;
  if (steps_back) {
    u_before.assign(3 * static_cast<std::size_t>(nn), 0.0);
    delta.assign(3 * static_cast<std::size_t>(nn), 0.0);
  }
  if (at_rest) {
    // A medium released from rest after steps of its own (the held blade took the air's): at rest at t = 0, not
    // half a held step before it.
    if (dt_prev > 0) rest_at_level(s, medium, dt_prev);
  }
  const auto& of = s.node_medium();
  const std::uint8_t id = static_cast<std::uint8_t>(medium);
  // One step of the solver and its accounting (the relaxation's ordinary steps and PeakAtRest's step back alike).
  auto take_step = [&](double dt_half, double dt) {
    if (!s.advance(dt_half, dt, 0.0)) return false;
    t += dt;
    dt_before = dt_prev;
    dt_prev = dt;
    ++step;
    if (on_step) on_step(t, step);
    return true;
  };
  while (t < c.max_time_s) {
    const double dt = tc.next(s.stable_dt(), dt_prev, t, c.max_time_s);
    if (steps_back) {  // u^{n+1/2} before the step is u^{n-1/2} after it
      const NodeFields& n = s.nodes();
      for (Index i = 0; i < nn; ++i)
        if (of[i] == id) {
          u_before[3 * i] = n.cur.vx[i];
          u_before[3 * i + 1] = n.cur.vy[i];
          u_before[3 * i + 2] = n.cur.vz[i];
        }
    }
    if (!take_step(TimeStepController::half_step(dt, dt_prev), dt)) {
      ok = false;
      break;
    }
    const double ke = s.last_work(medium).kinetic;
    if (omega1 > 0) {  // damped: no stops
      damp_medium(s, medium, omega1, dt);
      peak_max = std::max(peak_max, ke);
      if (check_every == 0) check_every = next_check = std::max(1L, std::lround(std::numbers::pi / (8.0 * omega1 * dt)));
      if (step >= next_check) {
        next_check = step + check_every;
        r.final_peak_ratio = ke / peak_max;
        r.residual = residual ? residual() : out_of_balance_ratio(s, medium);
        if (r.final_peak_ratio < c.tolerance && r.residual < c.residual_tolerance) {
          r.converged = true;
          break;
        }
      }
      continue;
    }
    if (ke < last_ke) {  // past a kinetic-energy peak: stop the structure there
      peak_max = std::max(peak_max, last_ke);
      ++r.stops;
      r.final_peak_ratio = last_ke / peak_max;
      if (at_rest) {
        // Back to x^{n-1/2} = x^{n+1} − Δt^n u^{n+1/2} − ½Δt^{n-1} u^{n-1/2}, the peak step's midpoint, in one step.
        const NodeFields& n = s.nodes();
        for (Index i = 0; i < nn; ++i)
          if (of[i] == id) {
            delta[3 * i] = -(dt * n.cur.vx[i] + 0.5 * dt_before * u_before[3 * i]);
            delta[3 * i + 1] = -(dt * n.cur.vy[i] + 0.5 * dt_before * u_before[3 * i + 1]);
            delta[3 * i + 2] = -(dt * n.cur.vz[i] + 0.5 * dt_before * u_before[3 * i + 2]);
          }
        const double dt_back = tc.next(s.stable_dt(), dt_prev, 0.0, std::numeric_limits<double>::infinity());
        const double dt_half = TimeStepController::half_step(dt_back, dt_prev);
        set_step_displacement(s, medium, delta, dt_half, dt_back);
        if (!take_step(dt_half, dt_back)) {
          ok = false;
          break;
        }
      }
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
