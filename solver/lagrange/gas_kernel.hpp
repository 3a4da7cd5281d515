// The gas element kernels. The Lagrange kernel advances one element's internal energy by the work its own nodal
// forces did (eq. 7, written so that total energy is conserved exactly), its volume and q; the force kernel, run
// after mesh relaxation and advection, turns the gas state on the final mesh of the level into the eq. (11) force
// −(p + q) I · B and the eq. (15) hourglass force, scattered per colour (no atomics).
//
// Compatible energy (cf. Caramana et al., JCP 146, 1998): the nodal update of eq. (17) gives exactly
//   KE^{n+1/2} − KE^{n−1/2} = Δt^{n−1/2} Σ_I F_I^n · ū_I,   ū = ½(u^{n−1/2} + u^{n+1/2}),
// so each element takes m Δe = −Δt^{n−1/2} Σ_{I∈e} F_{I,e}^n · ū_I: internal plus kinetic energy is constant to
// round-off. The energy so obtained is the midpoint-rule integral of the work over [t^{n−1/2}, t^{n+1/2}], i.e. it
// belongs to t^{n+1/2}, where KE^{n+1/2} lives. The pressure of level n+1 adds the half-step pdV work
// δ = −(p + q)(V^{n+1} − V^n)/(2m) (second order); δ is not stored into the conserved energy.
#pragma once
#include <cmath>
#include <limits>

#include "solver/lagrange/gather.hpp"
#include "solver/element/hex8.hpp"
#include "solver/lagrange/fields.hpp"
#include "solver/lagrange/gas_block.hpp"
#include "solver/lagrange/hourglass.hpp"
#include "solver/lagrange/internal_force.hpp"
#include "solver/lagrange/shock_viscosity.hpp"

namespace tamale {

/// Raw views of everything the gas kernels read and write.
struct GasKernelData {
  const Index* conn;
  const double *xo, *yo, *zo;     // positions at t^n (the relaxed mesh of the previous step)
  const double *x1, *y1, *z1;     // positions at t^{n+1} (Lagrangian, or relaxed for the force kernel)
  const double *v0x, *v0y, *v0z;  // velocities u^{n−1/2}
  const double *v1x, *v1y, *v1z;  // velocities u^{n+1/2}
  double *fx, *fy, *fz, *hx, *hy, *hz;
  const ElementState* in;
  ElementState* out;
  const double* mass;
  double* dt_limit;
};

/// Lagrange part of one gas element: eq. (7) compatible energy update, V^{n+1}, q^{n+1/2}.
inline void gas_lagrange_element(const GasKernelData& d, const GasBlock& b, double dt_half, double dt,
                                 Index e) noexcept {
  const Index* nd = d.conn + 8 * static_cast<std::size_t>(e);
  hex8::Nodal x, y, z, ux, uy, uz;
  for (int i = 0; i < 8; ++i) {
    x[i] = d.xo[nd[i]];
    y[i] = d.yo[nd[i]];
    z[i] = d.zo[nd[i]];
    ux[i] = 0.5 * (d.v0x[nd[i]] + d.v1x[nd[i]]);
    uy[i] = 0.5 * (d.v0y[nd[i]] + d.v1y[nd[i]]);
    uz[i] = 0.5 * (d.v0z[nd[i]] + d.v1z[nd[i]]);
  }
  const ElementState& in = *d.in;
  ElementState& out = *d.out;
  const double m = d.mass[e];
  // Work of the level-n forces on ū: pressure part (p + q) Σ B_I(x^n)·ū_I, hourglass part Σ c_ik h̄_ik.
  hex8::Geometry g;
  hex8::compute_geometry<false>(x, y, z, g);  // volumes and B only: the face area is for the Δt limit
  const double p_n = -in.sxx[e];
  double dvdt = 0.0;
  for (int i = 0; i < 8; ++i) dvdt += g.bx[i] * ux[i] + g.by[i] * uy[i] + g.bz[i] * uz[i];
  double w_hg = 0.0;
  const double* c = in.hourglass.data() + 12 * static_cast<std::size_t>(e);
  for (int k = 0; k < 4; ++k) {
    double hx = 0, hy = 0, hz = 0;
    for (int i = 0; i < 8; ++i) {
      hx += ux[i] * hex8::kGamma[k][i];
      hy += uy[i] * hex8::kGamma[k][i];
      hz += uz[i] * hex8::kGamma[k][i];
    }
    w_hg += c[k] * hx + c[4 + k] * hy + c[8 + k] * hz;
  }
  const double energy = in.energy[e] - dt_half * ((p_n + in.q[e]) * dvdt + w_hg) / m;
  // V^{n+1} and the rate of compression over [t^n, t^{n+1}] for q^{n+1/2}.
  for (int i = 0; i < 8; ++i) {
    x[i] = d.x1[nd[i]];
    y[i] = d.y1[nd[i]];
    z[i] = d.z1[nd[i]];
  }
  hex8::Geometry g1;
  hex8::compute_geometry<false>(x, y, z, g1);
  const double v0 = g.volume, v1 = g1.volume, vmid = 0.5 * (v0 + v1);
  const double div_u = dt > 0.0 ? (v1 - v0) / (dt * vmid) : 0.0;
  const double rho_mid = m / vmid;
  const double cs = b.material.sound_speed(rho_mid, p_n);
  const double q = compute_shock_viscosity(rho_mid, cs, std::cbrt(vmid), div_u, b.q_linear, b.q_quadratic);
  out.energy[e] = energy;
  out.energy_lag[e] = -(p_n + q) * (v1 - v0) / (2.0 * m);
  out.q[e] = q;
  out.volume[e] = v1;
  const bool ok = v1 > 0.0 && v0 > 0.0 && std::isfinite(energy) && energy > 0.0 && std::isfinite(q);
  d.dt_limit[e] = ok ? std::numeric_limits<double>::infinity() : -1.0;
}

/// Forces of the next level from the gas state on the final mesh of this level (x1, u^{n+1/2} in v1):
/// eq. (11) with σ = −p I and eq. (15); the element's stable Δt (Lagrangian and advection limits, p. 5).
/// `OrthogonalHourglass`: the hourglass shape vectors of hex8::compute_hourglass_shapes (GasBlock::hourglass_orthogonal).
template <bool OrthogonalHourglass>
inline void gas_force_element(const GasKernelData& d, const GasBlock& b, Index e) noexcept {
  const Index* nd = d.conn + 8 * static_cast<std::size_t>(e);
  hex8::Nodal x, y, z, vx, vy, vz;
  gather_nodal(nd, d.x1, d.y1, d.z1, x, y, z);
  gather_nodal(nd, d.v1x, d.v1y, d.v1z, vx, vy, vz);
  ElementState& s = *d.out;
  hex8::Geometry g;
  hex8::compute_geometry(x, y, z, g);
  const double volume = g.volume, m = d.mass[e];
  const double density = m / volume;
  const double p = b.material.pressure(density, s.energy[e] + s.energy_lag[e]);
  const double q = s.q[e];
  const double cs = b.material.sound_speed(density, p);
  s.sxx[e] = s.syy[e] = s.szz[e] = -p;
  s.sxy[e] = s.syz[e] = s.szx[e] = 0.0;
  s.volume[e] = volume;
  const double pq = p + q;  // eq. (11): f_I = −(σ − q I)·B_I = (p + q) B_I
  for (int i = 0; i < 8; ++i) {
    d.fx[nd[i]] += pq * g.bx[i];
    d.fy[nd[i]] += pq * g.by[i];
    d.fz[nd[i]] += pq * g.bz[i];
  }
  double* c = s.hourglass.data() + 12 * static_cast<std::size_t>(e);
  if (b.hourglass_q > 0.0) {
    double h[3][4];
    double gamma[4][8];
    hex8::compute_hourglass_shapes<OrthogonalHourglass>(x, y, z, g, gamma);
    compute_hourglass_rates(gamma, vx, vy, vz, h);  // eq. (14)
    const double scale = density * std::cbrt(volume * volume);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 4; ++k)  // eq. (15) coefficients: F_iI = c_ik Γ_Ik
        c[4 * i + k] = -scale * (0.25 * b.hourglass_q * cs + 25.0 * b.hourglass_q * b.hourglass_q * std::fabs(h[i][k])) * h[i][k];
    for (int n = 0; n < 8; ++n) {
      double f[3];
      for (int i = 0; i < 3; ++i)
        f[i] = c[4 * i] * gamma[0][n] + c[4 * i + 1] * gamma[1][n] + c[4 * i + 2] * gamma[2][n] + c[4 * i + 3] * gamma[3][n];
      d.hx[nd[n]] += f[0];
      d.hy[nd[n]] += f[1];
      d.hz[nd[n]] += f[2];
    }
  } else {
    for (int k = 0; k < 12; ++k) c[k] = 0.0;
  }
  // Lagrangian limit (sound and q) and the advection limit ℓ/|u|₁ with the element's mean velocity (p. 5).
  double ux = 0, uy = 0, uz = 0;
  for (int i = 0; i < 8; ++i) {
    ux += vx[i];
    uy += vy[i];
    uz += vz[i];
  }
  // |u_x| + |u_y| + |u_z| rather than |u|: the unsplit face-by-face remap has no corner transport, so it needs the sum
  // of the directional Courant numbers below one (a diagonal flow at CFL 0.9 on |u| blew up).
  const double speed = 0.125 * (std::fabs(ux) + std::fabs(uy) + std::fabs(uz));
  const double len = hex8::characteristic_length(g);
  const double div_u = 0.0;  // q is already in the state; its rate enters through the next Lagrange kernel
  double dt_e = estimate_stable_dt(len, cs, std::cbrt(volume), div_u, b.q_linear, b.q_quadratic);
  if (q > 0.0 && density > 0.0) {  // the q pressure stiffens the element like an extra sound speed
    const double cq = std::sqrt(2.0 * q / density);
    dt_e = std::min(dt_e, len / (cs + cq));
  }
  if (speed > 0.0) dt_e = std::min(dt_e, len / speed);
  const bool ok = volume > 0.0 && std::isfinite(p) && p > 0.0 && std::isfinite(dt_e);
  d.dt_limit[e] = ok ? dt_e : -1.0;
}

}  // namespace tamale
