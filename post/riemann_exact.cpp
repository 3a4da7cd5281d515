// Exact Riemann solver (see riemann_exact.hpp). Equation numbers are those of Toro, "Riemann Solvers and Numerical
// Methods for Fluid Dynamics", 3rd ed. (2009), chapter 4.
#include "post/riemann_exact.hpp"

#include <cmath>
#include <string>

#include "post/error.hpp"

namespace tamale::post {

ExactRiemannSolver::ExactRiemannSolver(const GasState& left, const GasState& right, double gamma)
    : left_(left), right_(right), gamma_(gamma) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(left.rho) || !positive(left.p) || !positive(right.rho) || !positive(right.p) || !std::isfinite(left.u) ||
      !std::isfinite(right.u))
    throw InputError("riemann: densities and pressures must be positive and finite (left rho " + std::to_string(left.rho) +
                     ", p " + std::to_string(left.p) + "; right rho " + std::to_string(right.rho) + ", p " +
                     std::to_string(right.p) + ")");
  if (!(gamma > 1) || !std::isfinite(gamma)) throw InputError("riemann: gamma must exceed 1, got " + std::to_string(gamma));
  const double g = gamma_;
  c_left_ = std::sqrt(g * left.p / left.rho);
  c_right_ = std::sqrt(g * right.p / right.rho);
  const double du = right.u - left.u;
  // eq. (4.40): the pressure positivity condition; beyond it the solution contains a vacuum, not handled here.
  if (2 * (c_left_ + c_right_) / (g - 1) <= du)
    throw InputError("riemann: the initial states generate a vacuum (u_R - u_L = " + std::to_string(du) + ")");

  // Start from the two-rarefaction approximation (eq. 4.46): exact when both waves are rarefactions, and a
  // guess from which Newton's method converges for shocks as well since f is monotone and concave (section 4.3.1).
  const double z = (g - 1) / (2 * g);
  double p = std::pow((c_left_ + c_right_ - 0.5 * (g - 1) * du) /
                          (c_left_ / std::pow(left.p, z) + c_right_ / std::pow(right.p, z)),
                      1 / z);
  const double p_floor = 1e-12 * std::min(left.p, right.p);
  p = std::max(p, p_floor);
  for (iterations_ = 1; iterations_ <= 100; ++iterations_) {
    double fl = 0, dfl = 0, fr = 0, dfr = 0;
    pressure_function(p, left_, c_left_, fl, dfl);
    pressure_function(p, right_, c_right_, fr, dfr);
    // eq. (4.44): Newton on f(p) = f_L(p) + f_R(p) + Δu = 0.
    const double p_new = std::max(p - (fl + fr + du) / (dfl + dfr), p_floor);
    const double change = 2 * std::abs(p_new - p) / (p_new + p);
    p = p_new;
    if (change < 1e-14) break;
  }
  if (iterations_ > 100) throw AnalysisError("riemann: Newton iteration for the star pressure did not converge");
  p_star_ = p;
  double fl = 0, dfl = 0, fr = 0, dfr = 0;
  pressure_function(p, left_, c_left_, fl, dfl);
  pressure_function(p, right_, c_right_, fr, dfr);
  u_star_ = 0.5 * (left.u + right.u) + 0.5 * (fr - fl);  // eq. (4.9)
  const double gm = (g - 1) / (g + 1);
  const auto star_density = [&](const GasState& k) {
    const double ratio = p_star_ / k.p;
    return ratio > 1 ? k.rho * (ratio + gm) / (gm * ratio + 1)  // shock, eq. (4.50)
                     : k.rho * std::pow(ratio, 1 / g);           // rarefaction, eq. (4.53)
  };
  rho_star_l_ = star_density(left_);
  rho_star_r_ = star_density(right_);
}

void ExactRiemannSolver::pressure_function(double p, const GasState& k, double c, double& f, double& df) const {
  const double g = gamma_;
  if (p > k.p) {  // shock, eq. (4.21) with A_K, B_K of eq. (4.8)
    const double a = 2 / ((g + 1) * k.rho), b = (g - 1) / (g + 1) * k.p;
    const double q = std::sqrt(a / (b + p));
    f = (p - k.p) * q;
    df = q * (1 - 0.5 * (p - k.p) / (b + p));
  } else {  // rarefaction, eq. (4.26)
    const double ratio = p / k.p;
    f = 2 * c / (g - 1) * (std::pow(ratio, (g - 1) / (2 * g)) - 1);
    df = 1 / (k.rho * c) * std::pow(ratio, -(g + 1) / (2 * g));
  }
}

GasState ExactRiemannSolver::sample(double s) const {
  const double g = gamma_;
  const double gp = (g + 1) / (2 * g), gq = (g - 1) / (2 * g);
  if (s <= u_star_) {  // left of the contact
    const GasState& l = left_;
    const double c = c_left_;
    if (p_star_ > l.p) {  // left shock, eq. (4.52)
      const double shock = l.u - c * std::sqrt(gp * p_star_ / l.p + gq);
      return s <= shock ? l : GasState{rho_star_l_, u_star_, p_star_};
    }
    const double head = l.u - c;                                    // eq. (4.55)
    const double tail = u_star_ - c * std::pow(p_star_ / l.p, gq);  // eq. (4.55) with c*_L of eq. (4.54)
    if (s <= head) return l;
    if (s >= tail) return {rho_star_l_, u_star_, p_star_};
    const double w = 2 / (g + 1) + (g - 1) / ((g + 1) * c) * (l.u - s);  // inside the fan, eq. (4.56)
    return {l.rho * std::pow(w, 2 / (g - 1)), 2 / (g + 1) * (c + 0.5 * (g - 1) * l.u + s), l.p * std::pow(w, 2 * g / (g - 1))};
  }
  const GasState& r = right_;
  const double c = c_right_;
  if (p_star_ > r.p) {  // right shock, eq. (4.59)
    const double shock = r.u + c * std::sqrt(gp * p_star_ / r.p + gq);
    return s >= shock ? r : GasState{rho_star_r_, u_star_, p_star_};
  }
  const double head = r.u + c;                                    // eq. (4.62)
  const double tail = u_star_ + c * std::pow(p_star_ / r.p, gq);  // eq. (4.62) with c*_R of eq. (4.61)
  if (s >= head) return r;
  if (s <= tail) return {rho_star_r_, u_star_, p_star_};
  const double w = 2 / (g + 1) - (g - 1) / ((g + 1) * c) * (r.u - s);  // inside the fan, eq. (4.63)
  return {r.rho * std::pow(w, 2 / (g - 1)), 2 / (g + 1) * (-c + 0.5 * (g - 1) * r.u + s), r.p * std::pow(w, 2 * g / (g - 1))};
}

std::vector<GasState> ExactRiemannSolver::profile(const std::vector<double>& x, double x0, double t) const {
  if (!(t > 0)) throw InputError("riemann: the sample time must be positive, got " + std::to_string(t));
  std::vector<GasState> out;
  out.reserve(x.size());
  for (double xi : x) out.push_back(sample((xi - x0) / t));
  return out;
}

}  // namespace tamale::post
