// Shock viscosity q (the "shock smearing factor" of eqs. 3-4 and 11): quadratic plus linear in the rate of
// compression, zero in expansion (von Neumann–Richtmyer with Landshoff's linear term, as in DYNA3D).
#pragma once
#include "solver/core/lane_math.hpp"

namespace tamale {

/// q = ρ (C_q² ℓ² (∇·u)² − C_l c ℓ ∇·u) for ∇·u < 0, else 0; ℓ = V^{1/3}.
/// (T: see hex8::NodalT; both branches are evaluated, the expansion one selected.)
template <class T>
inline T compute_shock_viscosity(T density, T sound_speed, T length, T div_u, double c_linear,
                                 double c_quadratic) noexcept {
  const T q = density * length * (c_quadratic * c_quadratic * length * div_u * div_u - c_linear * sound_speed * div_u);
  return vselect(div_u >= 0.0, T(0.0), q);
}

/// Lagrangian time-step limit of one element with q (DYNA3D form): Δt = L / (Q + sqrt(Q² + c²)),
/// Q = C_l c + C_q² ℓ |∇·u| in compression.
template <class T>
inline T estimate_stable_dt(T char_length, T sound_speed, T length, T div_u, double c_linear,
                            double c_quadratic) noexcept {
  const T qq = vselect(div_u < 0.0, c_linear * sound_speed + c_quadratic * c_quadratic * length * (-div_u), T(0.0));
  return char_length / (qq + vsqrt(qq * qq + sound_speed * sound_speed));
}

}  // namespace tamale
