// Shared helpers of the gas verification tests: box meshes with slip walls, a time loop, the exact Riemann solver
// of the ideal gas (Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", ch. 4) written for these tests.
#pragma once
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "solver/lagrange/lagrange_step.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/time/time_step.hpp"

namespace tamale::test {

/// Slip walls on the listed box sides ("xmin", "ymax", ...), planar normals along the axes.
inline void add_box_walls(const HexMesh& m, SlipWalls& w, const std::vector<std::string>& sides) {
  for (const auto& s : sides) {
    const int axis = s[0] - 'x';
    for (Index n : m.node_set(s)) w.add_plane(n, axis == 0, axis == 1, axis == 2);
  }
}

inline GasBlock air_block(const HexMesh& m, double gamma = 1.4) {
  GasBlock b;
  b.name = "air";
  b.material.gamma = gamma;
  for (Index e = 0; e < m.num_elements(); ++e) b.elements.push_back(e);
  return b;
}

/// Marches to t_end at the given CFL (optionally calling `each_step` before every step); returns the step count.
inline long march(LagrangeSolver& s, double t_end, double cfl, const std::function<void(double)>& each_step = {}) {
  TimeStepController tc{cfl, 1e30, 1.1};
  double t = 0, prev = 0;
  long steps = 0;
  while (t < t_end * (1 - 1e-12)) {
    const double dt = tc.next(s.stable_dt(), prev, t, t_end);
    if (each_step) each_step(t + dt);
    if (!s.advance(TimeStepController::half_step(dt, prev), dt, 0.0))
      throw std::runtime_error("step failed at element " + std::to_string(s.failed_element()));
    t += dt;
    prev = dt;
    ++steps;
  }
  return steps;
}

struct Primitive {
  double rho, u, p;
};

/// Exact solution of the Riemann problem at ξ = x/t (Toro ch. 4: Newton iteration on the pressure function).
class ExactRiemann {
 public:
  ExactRiemann(Primitive l, Primitive r, double gamma) : l_(l), r_(r), g_(gamma) {
    cl_ = std::sqrt(g_ * l.p / l.rho);
    cr_ = std::sqrt(g_ * r.p / r.rho);
    double p = 0.5 * (l.p + r.p);
    for (int it = 0; it < 100; ++it) {
      double fl, dl, fr, dr;
      f(p, l_, cl_, fl, dl);
      f(p, r_, cr_, fr, dr);
      const double dp = (fl + fr + r.u - l.u) / (dl + dr);
      p = std::max(1e-12, p - dp);
      if (std::fabs(dp) < 1e-14 * p) break;
    }
    ps_ = p;
    double fl, dl, fr, dr;
    f(p, l_, cl_, fl, dl);
    f(p, r_, cr_, fr, dr);
    us_ = 0.5 * (l.u + r.u) + 0.5 * (fr - fl);
  }
  Primitive sample(double xi) const {
    const double g = g_;
    if (xi <= us_) {  // left of the contact
      if (ps_ > l_.p) {  // left shock
        const double s = l_.u - cl_ * std::sqrt((g + 1) / (2 * g) * ps_ / l_.p + (g - 1) / (2 * g));
        if (xi < s) return l_;
        const double rs = l_.rho * (ps_ / l_.p + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * ps_ / l_.p + 1);
        return {rs, us_, ps_};
      }
      const double head = l_.u - cl_, cs = cl_ * std::pow(ps_ / l_.p, (g - 1) / (2 * g)), tail = us_ - cs;
      if (xi < head) return l_;
      if (xi > tail) return {l_.rho * std::pow(ps_ / l_.p, 1 / g), us_, ps_};
      const double c = 2 / (g + 1) * (cl_ + (g - 1) / 2 * (l_.u - xi));
      const double rho = l_.rho * std::pow(c / cl_, 2 / (g - 1));
      return {rho, 2 / (g + 1) * (cl_ + (g - 1) / 2 * l_.u + xi), l_.p * std::pow(c / cl_, 2 * g / (g - 1))};
    }
    if (ps_ > r_.p) {  // right shock
      const double s = r_.u + cr_ * std::sqrt((g + 1) / (2 * g) * ps_ / r_.p + (g - 1) / (2 * g));
      if (xi > s) return r_;
      const double rs = r_.rho * (ps_ / r_.p + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * ps_ / r_.p + 1);
      return {rs, us_, ps_};
    }
    const double head = r_.u + cr_, cs = cr_ * std::pow(ps_ / r_.p, (g - 1) / (2 * g)), tail = us_ + cs;
    if (xi > head) return r_;
    if (xi < tail) return {r_.rho * std::pow(ps_ / r_.p, 1 / g), us_, ps_};
    const double c = 2 / (g + 1) * (cr_ - (g - 1) / 2 * (r_.u - xi));
    const double rho = r_.rho * std::pow(c / cr_, 2 / (g - 1));
    return {rho, 2 / (g + 1) * (-cr_ + (g - 1) / 2 * r_.u + xi), r_.p * std::pow(c / cr_, 2 * g / (g - 1))};
  }
  double star_pressure() const { return ps_; }
  double star_velocity() const { return us_; }

 private:
  void f(double p, const Primitive& k, double c, double& val, double& der) const {
    const double g = g_;
    if (p > k.p) {
      const double a = 2 / ((g + 1) * k.rho), b = (g - 1) / (g + 1) * k.p;
      const double sq = std::sqrt(a / (p + b));
      val = (p - k.p) * sq;
      der = sq * (1 - 0.5 * (p - k.p) / (b + p));
    } else {
      val = 2 * c / (g - 1) * (std::pow(p / k.p, (g - 1) / (2 * g)) - 1);
      der = 1 / (k.rho * c) * std::pow(p / k.p, -(g + 1) / (2 * g));
    }
  }
  Primitive l_, r_;
  double g_, cl_, cr_, ps_ = 0, us_ = 0;
};

}  // namespace tamale::test
