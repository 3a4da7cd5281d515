// Shock viscosity q (the "shock smearing factor" of eqs. 3-4 and 11): quadratic plus linear in the rate of
// compression, zero in expansion (von Neumann–Richtmyer with Landshoff's linear term, as in DYNA3D).
#pragma once
#include <cmath>

namespace tamale {

/// q = ρ (C_q² ℓ² (∇·u)² − C_l c ℓ ∇·u) for ∇·u < 0, else 0; ℓ = V^{1/3}.
inline double compute_shock_viscosity(double density, double sound_speed, double length, double div_u,
                                      double c_linear, double c_quadratic) noexcept {
  if (div_u >= 0.0) return 0.0;
  return density * length * (c_quadratic * c_quadratic * length * div_u * div_u - c_linear * sound_speed * div_u);
}

/// Lagrangian time-step limit of one element with q (DYNA3D form): Δt = L / (Q + sqrt(Q² + c²)),
/// Q = C_l c + C_q² ℓ |∇·u| in compression.
inline double estimate_stable_dt(double char_length, double sound_speed, double length, double div_u, double c_linear,
                                 double c_quadratic) noexcept {
  const double qq = div_u < 0.0 ? c_linear * sound_speed + c_quadratic * c_quadratic * length * (-div_u) : 0.0;
  return char_length / (qq + std::sqrt(qq * qq + sound_speed * sound_speed));
}

}  // namespace tamale
