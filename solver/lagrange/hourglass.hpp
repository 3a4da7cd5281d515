// Hourglass control (paper p. 4): the rate of deformation in each hourglass mode, eq. (14), resisted by the viscous
// force of eq. (15), or (choices beyond the paper) by a Flanagan–Belytschko-type stiffness with little damping, or by
// the assumed-strain stabilisation below (physical, no coefficient, no damping).
#pragma once
#include <cmath>

#include "solver/element/hex8.hpp"
#include "solver/material/linear_elastic.hpp"

namespace tamale {

/// Eq. (14): h_ik = Σ_I u_iI Γ_Ik for i = x, y, z and the four modes k.
template <class T>
inline void compute_hourglass_rates(const T (&gamma)[4][8], const hex8::NodalT<T>& vx, const hex8::NodalT<T>& vy,
                                    const hex8::NodalT<T>& vz, T (&h)[3][4]) noexcept {
  for (int k = 0; k < 4; ++k) {
    T hx = 0.0, hy = 0.0, hz = 0.0;
    for (int i = 0; i < 8; ++i) {
      hx += vx[i] * gamma[k][i];
      hy += vy[i] * gamma[k][i];
      hz += vz[i] * gamma[k][i];
    }
    h[0][k] = hx;
    h[1][k] = hy;
    h[2][k] = hz;
  }
}

/// Eq. (15): F_iI = −ρ V^{2/3} [0.25 Q_hg A + 25 Q_hg² |h_ik|] h_ik Γ_Ik (no sum over i), A the sound speed.
/// The caller passes V^{2/3} (it already has V^{1/3} for the shock viscosity: one cube root per element).
template <class T>
inline void compute_hourglass_viscous_force(const T (&gamma)[4][8], const T (&h)[3][4], T density,
                                            T volume_two_thirds, T sound_speed, double q_hg, hex8::NodalT<T>& fx,
                                            hex8::NodalT<T>& fy, hex8::NodalT<T>& fz) noexcept {
  const T scale = density * volume_two_thirds;
  T c[3][4];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k)
      c[i][k] = -scale * (0.25 * q_hg * sound_speed + 25.0 * q_hg * q_hg * vabs(h[i][k])) * h[i][k];
  for (int n = 0; n < 8; ++n) {
    fx[n] = c[0][0] * gamma[0][n] + c[0][1] * gamma[1][n] + c[0][2] * gamma[2][n] + c[0][3] * gamma[3][n];
    fy[n] = c[1][0] * gamma[0][n] + c[1][1] * gamma[1][n] + c[1][2] * gamma[2][n] + c[1][3] * gamma[3][n];
    fz[n] = c[2][0] * gamma[0][n] + c[2][1] * gamma[1][n] + c[2][2] * gamma[2][n] + c[2][3] * gamma[3][n];
  }
}

/// Stiffness form: F_iI = −k g_ik γ_Ik with g_ik the accumulated hourglass displacement (∫ h_ik dt) and
/// k = (3/16) Q (λ+2μ) V / A_max. Why this scale: the hourglass modes of a one-point hexahedron include its bending
/// modes, and the exact bending energy of a block with smallest dimension t gives k = E t / 48 (a cube of side a:
/// E a / 48; a thin element t ≪ a: E t / 48 for both the in-plane and the through-thickness bending modes). V/A_max is
/// that smallest dimension, so with Q = 0.1 the form restores about the bending stiffness single-point integration
/// misses (0.025 E t) on cubes and thin elements alike. (Flanagan–Belytschko's Σ B²/V scale equals this on a cube but
/// grows as a²/t on thin elements: 40× too stiff at a/t = 10, measured as torsion 5849 Hz instead of ≈ 2680 Hz on the
/// reference blade.)
template <class T>
inline T hourglass_stiffness(const hex8::GeometryT<T>& g, double p_wave_modulus, double q_hg) noexcept {
  return 0.1875 * q_hg * p_wave_modulus * g.volume / g.max_face_area;
}

template <class T>
inline void compute_hourglass_stiffness_force(const T (&gamma)[4][8], const T* g_ik, T k, hex8::NodalT<T>& fx,
                                              hex8::NodalT<T>& fy, hex8::NodalT<T>& fz) noexcept {
  for (int n = 0; n < 8; ++n) {
    fx[n] = -k * (g_ik[0] * gamma[0][n] + g_ik[1] * gamma[1][n] + g_ik[2] * gamma[2][n] + g_ik[3] * gamma[3][n]);
    fy[n] = -k * (g_ik[4] * gamma[0][n] + g_ik[5] * gamma[1][n] + g_ik[6] * gamma[2][n] + g_ik[7] * gamma[3][n]);
    fz[n] = -k * (g_ik[8] * gamma[0][n] + g_ik[9] * gamma[1][n] + g_ik[10] * gamma[2][n] + g_ik[11] * gamma[3][n]);
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Assumed-strain stabilisation (structure.hourglass = "assumed_strain").
//
// Which: the assumed-strain hourglass stiffness of Belytschko & Bindeman (1993, "Assumed strain stabilization of the
// eight node hexahedral element", CMAME 105), in its "quintessential bending / incompressible" (ASQBI) form with
// ν̄ = ν, in a co-rotational element frame. Why this one and not Puso's (2000) EAS variant: it is a closed-form 12×12
// stiffness of the element's 12 hourglass amplitudes, so it fits the single-point kernel (no element-level solve,
// no extra state beyond ElementState::hourglass), it is exact in bending for a rectangular element and free of
// volumetric locking (λ does not appear), and it has no tuning coefficient. Puso's form improves distorted
// elements further at the cost of a 3×3-block condensation per element; the blade's elements are near-rectangular.
//
// Derivation (rectangular element of half-lengths a, b, c along the co-rotational axes x̂, ŷ, ẑ; V = 8abc). The
// trilinear displacement is the linear field plus Σ_k e_ik φ_k with φ = (ηζ, ξζ, ξη, ξηζ) for the paper's Table 1
// modes Γ_0..Γ_3 = (−ηζ, −ξζ, ξη, −ξηζ) at the nodes, so e_ik = s_k g_ik / 8, s = (−1, −1, +1, −1), g_ik = Σ_I u_iI γ_Ik
// (γ the Flanagan–Belytschko vectors, orthogonal to every linear field: the patch test holds on any shape). The
// hourglass strains have zero mean, so their energy adds to the single-point energy. The assumed strain keeps:
//  * normal strains linear in one coordinate, e.g. ε_x̂x̂ = (e_x1/a) ζ and ε_ŷŷ = (e_y0/b) ζ, with the third normal
//    strain of that linear variation (here ε_ẑẑ ∝ ζ, which a trilinear field cannot represent) left free, i.e.
//    σ_ẑẑ = 0 for it: plane-stress modulus Ē = E/(1−ν²) and the Poisson coupling ν between the pair. Pure bending
//    u = κxz of one element then stores exactly ½EIκ²L (beam, ε_ŷŷ free) or ½Dκ²L (plate, ε_ŷŷ held);
//  * the shear strains of the "twist" amplitudes e_x0, e_y1, e_z2 (the displacement direction not among the mode's
//    coordinates: u_ŷ = xz etc.), in full: γ_x̂ŷ ∝ (e_x0/b + e_y1/a) ζ, γ_ŷẑ ∝ (e_y1/c + e_z2/b) ξ,
//    γ_ẑx̂ ∝ (e_x0/c + e_z2/a) η. These make torsion and plate twist exact (w t³/3 for a thin strip);
//  * and drops the shear strains of the bending amplitudes (u_x̂ = xz gives γ_ẑx̂ = x, which in a real bent beam is
//    cancelled by the −x²/2 deflection a trilinear field lacks: the parasitic shear behind shear locking);
//  * the ξηζ amplitudes keep their normal strain (ε_x̂x̂ = (e_x3/a) ηζ) with E (all lateral strains free).
// U = (V/6) { Ē Σ_pairs (α² + 2ναβ + β²) + μ (S1² + S2² + S3²) } + (V/18) E Σ_i (e_i3/ℓ_i)²; the generalised
// hourglass stresses are Q̂_ik = ∂U/∂ĝ_ik and the nodal forces f_iI = −Σ_k (R Q̂)_ik γ_Ik.
//
// Objectivity: ĝ, the accumulated hourglass amplitudes in the co-rotational frame R (Gram–Schmidt of the centre
// Jacobian's columns, x_ξ first), is the 12-per-element state; ĝ += Δt Rᵀ h with h of eq. (14) at the current
// shapes. A rigid rotation has h = 0 (γ is blind to linear fields), so ĝ stays and the forces turn with R.
// Rate form: no damping is added; the energy stored is ½ ĝᵀ K ĝ.

/// Moduli of the assumed-strain stiffness, computed once per block.
struct AssumedStrainModuli {
  double youngs = 0, plane_stress = 0, nu = 0, mu = 0;
  static AssumedStrainModuli from(const LinearElastic& m) noexcept {
    AssumedStrainModuli r;
    r.mu = m.mu;
    r.nu = m.lambda / (2.0 * (m.lambda + m.mu));
    r.youngs = m.mu * (3.0 * m.lambda + 2.0 * m.mu) / (m.lambda + m.mu);
    r.plane_stress = 2.0 * m.mu / (1.0 - r.nu);  // E / (1 − ν²)
    return r;
  }
};

/// The co-rotational frame of an element: rows are the unit axes x̂, ŷ, ẑ (global components), and the element's
/// half-lengths a, b, c along them (c from the volume, V = 8abc, so it stays positive while V does).
template <class T>
struct CorotationalFrameT {
  T r[3][3];
  T a, b, c;
};
using CorotationalFrame = CorotationalFrameT<double>;

template <class T>
inline void compute_corotational_frame(const hex8::NodalT<T>& x, const hex8::NodalT<T>& y, const hex8::NodalT<T>& z,
                                       T volume, CorotationalFrameT<T>& f) noexcept {
  constexpr double sx[8] = {-1, 1, 1, -1, -1, 1, 1, -1}, sy[8] = {-1, -1, 1, 1, -1, -1, 1, 1};
  T j0[3] = {0.0, 0.0, 0.0}, j1[3] = {0.0, 0.0, 0.0};  // ∂x/∂ξ, ∂x/∂η at the centre
  for (int i = 0; i < 8; ++i) {
    j0[0] += sx[i] * x[i];
    j0[1] += sx[i] * y[i];
    j0[2] += sx[i] * z[i];
    j1[0] += sy[i] * x[i];
    j1[1] += sy[i] * y[i];
    j1[2] += sy[i] * z[i];
  }
  for (int i = 0; i < 3; ++i) {
    j0[i] *= 0.125;
    j1[i] *= 0.125;
  }
  const T a = vsqrt(j0[0] * j0[0] + j0[1] * j0[1] + j0[2] * j0[2]);
  const T ia = 1.0 / a;
  const T e1[3] = {j0[0] * ia, j0[1] * ia, j0[2] * ia};
  const T p = j1[0] * e1[0] + j1[1] * e1[1] + j1[2] * e1[2];
  const T t[3] = {j1[0] - p * e1[0], j1[1] - p * e1[1], j1[2] - p * e1[2]};
  const T b = vsqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  const T ib = 1.0 / b;
  const T e2[3] = {t[0] * ib, t[1] * ib, t[2] * ib};
  f.r[0][0] = e1[0];
  f.r[0][1] = e1[1];
  f.r[0][2] = e1[2];
  f.r[1][0] = e2[0];
  f.r[1][1] = e2[1];
  f.r[1][2] = e2[2];
  f.r[2][0] = e1[1] * e2[2] - e1[2] * e2[1];
  f.r[2][1] = e1[2] * e2[0] - e1[0] * e2[2];
  f.r[2][2] = e1[0] * e2[1] - e1[1] * e2[0];
  f.a = a;
  f.b = b;
  f.c = volume * 0.125 * ia * ib;
}

/// Q̂ = ∂U/∂ĝ of the assumed-strain energy (derivation above); ĝ and Q̂ in row order 4·i + k (i = x̂, ŷ, ẑ).
template <class T>
inline void assumed_strain_stresses(const T* gh, T volume, T a, T b, T c, const AssumedStrainModuli& m,
                                    T (&q)[12]) noexcept {
  constexpr double s[4] = {-1, -1, 1, -1};
  T e[12];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) e[4 * i + k] = 0.125 * s[k] * gh[4 * i + k];
  const T ia = 1.0 / a, ib = 1.0 / b, ic = 1.0 / c;
  const T w = volume / 3.0, ebar = w * m.plane_stress, wmu = w * m.mu, w3 = volume / 9.0 * m.youngs;
  const double nu = m.nu;
  enum { X0 = 0, X1, X2, X3, Y0, Y1, Y2, Y3, Z0, Z1, Z2, Z3 };
  T d[12];  // ∂U/∂e
  {  // ζ-linear ε_x̂x̂ (e_x1) with ε_ŷŷ (e_y0)
    const T al = e[X1] * ia, be = e[Y0] * ib;
    d[X1] = ebar * (al + nu * be) * ia;
    d[Y0] = ebar * (be + nu * al) * ib;
  }
  {  // η-linear ε_x̂x̂ (e_x2) with ε_ẑẑ (e_z0)
    const T al = e[X2] * ia, be = e[Z0] * ic;
    d[X2] = ebar * (al + nu * be) * ia;
    d[Z0] = ebar * (be + nu * al) * ic;
  }
  {  // ξ-linear ε_ŷŷ (e_y2) with ε_ẑẑ (e_z1)
    const T al = e[Y2] * ib, be = e[Z1] * ic;
    d[Y2] = ebar * (al + nu * be) * ib;
    d[Z1] = ebar * (be + nu * al) * ic;
  }
  {  // twist shears of e_x0, e_y1, e_z2
    const T s1 = e[X0] * ib + e[Y1] * ia, s2 = e[Y1] * ic + e[Z2] * ib, s3 = e[X0] * ic + e[Z2] * ia;
    d[X0] = wmu * (s1 * ib + s3 * ic);
    d[Y1] = wmu * (s1 * ia + s2 * ic);
    d[Z2] = wmu * (s2 * ib + s3 * ia);
  }
  d[X3] = w3 * e[X3] * ia * ia;
  d[Y3] = w3 * e[Y3] * ib * ib;
  d[Z3] = w3 * e[Z3] * ic * ic;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) q[4 * i + k] = 0.125 * s[k] * d[4 * i + k];
}

/// The assumed-strain hourglass force: co-rotational rates ĥ = R h, state ĝ_out = ĝ_in + Δt ĥ (Δt = 0: forces of
/// the stored state), forces f_iI = −Σ_k (Rᵀ Q̂)_ik γ_Ik. `g_out` may alias `g_in`.
template <class T>
inline void compute_assumed_strain_force(const CorotationalFrameT<T>& fr, const T (&gamma)[4][8], const T (&h)[3][4],
                                         double dt, T volume, const AssumedStrainModuli& m, const T* g_in, T* g_out,
                                         hex8::NodalT<T>& fx, hex8::NodalT<T>& fy, hex8::NodalT<T>& fz) noexcept {
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 4; ++k)
      g_out[4 * j + k] = g_in[4 * j + k] + dt * (fr.r[j][0] * h[0][k] + fr.r[j][1] * h[1][k] + fr.r[j][2] * h[2][k]);
  T qh[12];
  assumed_strain_stresses(g_out, volume, fr.a, fr.b, fr.c, m, qh);
  T qg[3][4];  // global components
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k) qg[i][k] = fr.r[0][i] * qh[k] + fr.r[1][i] * qh[4 + k] + fr.r[2][i] * qh[8 + k];
  for (int n = 0; n < 8; ++n) {
    fx[n] = -(qg[0][0] * gamma[0][n] + qg[0][1] * gamma[1][n] + qg[0][2] * gamma[2][n] + qg[0][3] * gamma[3][n]);
    fy[n] = -(qg[1][0] * gamma[0][n] + qg[1][1] * gamma[1][n] + qg[1][2] * gamma[2][n] + qg[1][3] * gamma[3][n]);
    fz[n] = -(qg[2][0] * gamma[0][n] + qg[2][1] * gamma[1][n] + qg[2][2] * gamma[2][n] + qg[2][3] * gamma[3][n]);
  }
}

}  // namespace tamale
