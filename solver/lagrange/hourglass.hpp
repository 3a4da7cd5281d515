// Hourglass control (paper p. 4): the rate of deformation in each hourglass mode, eq. (14), resisted by the viscous
// force of eq. (15), or (a choice beyond the paper) by a Flanagan–Belytschko-type stiffness with little damping.
#pragma once
#include <cmath>

#include "solver/element/hex8.hpp"

namespace tamale {

/// Eq. (14): h_ik = Σ_I u_iI Γ_Ik for i = x, y, z and the four modes k.
inline void compute_hourglass_rates(const double (&gamma)[4][8], const hex8::Nodal& vx, const hex8::Nodal& vy,
                                    const hex8::Nodal& vz, double (&h)[3][4]) noexcept {
  for (int k = 0; k < 4; ++k) {
    double hx = 0, hy = 0, hz = 0;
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
inline void compute_hourglass_viscous_force(const double (&gamma)[4][8], const double (&h)[3][4], double density,
                                            double volume_two_thirds, double sound_speed, double q_hg,
                                            hex8::Nodal& fx, hex8::Nodal& fy, hex8::Nodal& fz) noexcept {
  const double scale = density * volume_two_thirds;
  double c[3][4];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 4; ++k)
      c[i][k] = -scale * (0.25 * q_hg * sound_speed + 25.0 * q_hg * q_hg * std::fabs(h[i][k])) * h[i][k];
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
inline double hourglass_stiffness(const hex8::Geometry& g, double p_wave_modulus, double q_hg) noexcept {
  return 0.1875 * q_hg * p_wave_modulus * g.volume / g.max_face_area;
}

inline void compute_hourglass_stiffness_force(const double (&gamma)[4][8], const double* g_ik, double k,
                                              hex8::Nodal& fx, hex8::Nodal& fy, hex8::Nodal& fz) noexcept {
  for (int n = 0; n < 8; ++n) {
    fx[n] = -k * (g_ik[0] * gamma[0][n] + g_ik[1] * gamma[1][n] + g_ik[2] * gamma[2][n] + g_ik[3] * gamma[3][n]);
    fy[n] = -k * (g_ik[4] * gamma[0][n] + g_ik[5] * gamma[1][n] + g_ik[6] * gamma[2][n] + g_ik[7] * gamma[3][n]);
    fz[n] = -k * (g_ik[8] * gamma[0][n] + g_ik[9] * gamma[1][n] + g_ik[10] * gamma[2][n] + g_ik[11] * gamma[3][n]);
  }
}

}  // namespace tamale
