// Eq. (11): nodal force from the element stress through the dual-mesh surface integral. With single-point
// integration Σ_e n'_j σ_ji ΔS' over the dual cell is −Σ_e σ_ij B_jI, B_I = ∫∇N_I dV (hex8::compute_geometry).
#pragma once
#include "solver/element/hex8.hpp"

namespace tamale {

/// Symmetric stress in Voigt-like order (T: see hex8::NodalT).
template <class T>
struct StressT {
  T xx, yy, zz, xy, yz, zx;
};
using Stress = StressT<double>;

/// f_iI = −Σ_j (σ_ij − q δ_ij) B_jI (eq. 11, q enters as in eq. 3: −q n_i).
template <class T>
inline void compute_stress_force(const hex8::GeometryT<T>& g, const StressT<T>& s, T q, hex8::NodalT<T>& fx,
                                 hex8::NodalT<T>& fy, hex8::NodalT<T>& fz) noexcept {
  const T sxx = s.xx - q, syy = s.yy - q, szz = s.zz - q;
  for (int i = 0; i < 8; ++i) {
    fx[i] = -(sxx * g.bx[i] + s.xy * g.by[i] + s.zx * g.bz[i]);
    fy[i] = -(s.xy * g.bx[i] + syy * g.by[i] + s.yz * g.bz[i]);
    fz[i] = -(s.zx * g.bx[i] + s.yz * g.by[i] + szz * g.bz[i]);
  }
}

/// Mean velocity gradient L_ij = (1/V) Σ_I v_iI B_jI (exact for a linear velocity field).
template <class T>
inline void compute_velocity_gradient(const hex8::GeometryT<T>& g, const hex8::NodalT<T>& vx,
                                      const hex8::NodalT<T>& vy, const hex8::NodalT<T>& vz, T (&l)[3][3]) noexcept {
  for (auto& row : l)
    for (T& v : row) v = 0.0;
  for (int i = 0; i < 8; ++i) {
    l[0][0] += vx[i] * g.bx[i];
    l[0][1] += vx[i] * g.by[i];
    l[0][2] += vx[i] * g.bz[i];
    l[1][0] += vy[i] * g.bx[i];
    l[1][1] += vy[i] * g.by[i];
    l[1][2] += vy[i] * g.bz[i];
    l[2][0] += vz[i] * g.bx[i];
    l[2][1] += vz[i] * g.by[i];
    l[2][2] += vz[i] * g.bz[i];
  }
  const T inv_v = 1.0 / g.volume;
  for (auto& row : l)
    for (T& v : row) v *= inv_v;
}

}  // namespace tamale
