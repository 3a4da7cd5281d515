// Elemental stress update of the Lagrange step (paper p. 5, "Updating Elemental Values"): first rotate the stress
// with the element, then add the constitutive increment. The rotation is Hughes–Winget's
// R = (I − ½Δt W)⁻¹ (I + ½Δt W), exactly orthogonal, so a large rigid rotation creates no stress (objective rate).
#pragma once
#include "solver/lagrange/internal_force.hpp"
#include "solver/material/linear_elastic.hpp"

namespace tamale {

/// σ^{n+1} = R σ^n Rᵀ + Δt (λ tr(D) I + 2μ D), with D, W the symmetric and skew parts of L at t^{n+1/2}.
template <class T>
inline StressT<T> advance_stress_linear_elastic(const StressT<T>& s, const T (&l)[3][3], double dt,
                                                const LinearElastic& m) noexcept {
  const T wxy = 0.5 * (l[0][1] - l[1][0]), wyz = 0.5 * (l[1][2] - l[2][1]), wzx = 0.5 * (l[2][0] - l[0][2]);
  // A = ½Δt W (skew: A_xy = a3, A_yz = a1, A_zx = a2); R = (I − A)⁻¹ (I + A) in closed form.
  const T a1 = 0.5 * dt * wyz, a2 = 0.5 * dt * wzx, a3 = 0.5 * dt * wxy;
  // For skew A with axial vector w (A x = w × x): w = (−a1, −a2, −a3), (I − A)⁻¹(I + A) = I + 2/(1+|w|²) (A + A²).
  const T w1 = -a1, w2 = -a2, w3 = -a3;
  const T ww = w1 * w1 + w2 * w2 + w3 * w3;
  const T c = 2.0 / (1.0 + ww);
  const T zero = 0.0;
  const T A[3][3] = {{zero, -w3, w2}, {w3, zero, -w1}, {-w2, w1, zero}};
  T r[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      T a2ij = 0.0;
      for (int k = 0; k < 3; ++k) a2ij += A[i][k] * A[k][j];
      r[i][j] = (i == j ? 1.0 : 0.0) + c * (A[i][j] + a2ij);
    }
  const T S[3][3] = {{s.xx, s.xy, s.zx}, {s.xy, s.yy, s.yz}, {s.zx, s.yz, s.zz}};
  T rs[3][3], out[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rs[i][j] = r[i][0] * S[0][j] + r[i][1] * S[1][j] + r[i][2] * S[2][j];
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) out[i][j] = rs[i][0] * r[j][0] + rs[i][1] * r[j][1] + rs[i][2] * r[j][2];
  const T dxx = l[0][0], dyy = l[1][1], dzz = l[2][2];
  const T dxy = 0.5 * (l[0][1] + l[1][0]), dyz = 0.5 * (l[1][2] + l[2][1]), dzx = 0.5 * (l[2][0] + l[0][2]);
  const T lam_tr = m.lambda * (dxx + dyy + dzz);
  const double two_mu = 2.0 * m.mu;
  return {out[0][0] + dt * (lam_tr + two_mu * dxx), out[1][1] + dt * (lam_tr + two_mu * dyy),
          out[2][2] + dt * (lam_tr + two_mu * dzz), out[0][1] + dt * two_mu * dxy,
          out[1][2] + dt * two_mu * dyz,        out[0][2] + dt * two_mu * dzx};
}

}  // namespace tamale
