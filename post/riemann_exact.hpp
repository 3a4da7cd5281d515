// The exact solution of the Riemann problem of the 1-D Euler equations for an ideal gas (Toro 2009, ch. 4): the star
// pressure from the Newton iteration on the pressure function (eqs. 4.5-4.9), the star velocity (eq. 4.9) and the
// self-similar profile sampled at x/t (section 4.5). Used by the Sod figure of tamale-post figures.
#pragma once

#include <vector>

namespace tamale::post {

/// A primitive state of the 1-D Euler equations.
struct GasState {
  double rho = 0;  ///< density  [kg/m³]
  double u = 0;    ///< velocity [m/s]
  double p = 0;    ///< pressure [Pa]
};

/// The exact Riemann solution for left state L and right state R of an ideal gas with ratio of specific heats gamma.
class ExactRiemannSolver {
 public:
  /// Solves for the star state. Throws InputError when a state is not positive or the data create a vacuum
  /// (Toro eq. 4.40: u_R − u_L ≥ 2(c_L + c_R)/(γ − 1)).
  ExactRiemannSolver(const GasState& left, const GasState& right, double gamma);

  double p_star() const { return p_star_; }            ///< star-region pressure [Pa]
  double u_star() const { return u_star_; }            ///< star-region (contact) velocity [m/s]
  double rho_star_left() const { return rho_star_l_; }   ///< density left of the contact [kg/m³]
  double rho_star_right() const { return rho_star_r_; }  ///< density right of the contact [kg/m³]
  int iterations() const { return iterations_; }       ///< Newton iterations taken

  /// The state at similarity coordinate s = (x − x0)/t (Toro section 4.5, Fig. 4.14).
  GasState sample(double s) const;

  /// The profile at time t > 0 for a diaphragm at x0, one state per x.
  std::vector<GasState> profile(const std::vector<double>& x, double x0, double t) const;

 private:
  /// Toro eq. (4.6)/(4.7): f_K(p) and its derivative for side K.
  void pressure_function(double p, const GasState& k, double c, double& f, double& df) const;

  GasState left_, right_;
  double gamma_ = 1.4, c_left_ = 0, c_right_ = 0;
  double p_star_ = 0, u_star_ = 0, rho_star_l_ = 0, rho_star_r_ = 0;
  int iterations_ = 0;
};

}  // namespace tamale::post
