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
//
// Like the solid kernel (solid_kernel.hpp), both are templates on their element access: one element (OneElement,
// T = double) or a SIMD vector of elements (lagrange/simd_pack.hpp), the same arithmetic per lane.
#pragma once
#include <cmath>
#include <limits>

#include "solver/core/lane_math.hpp"
#include "solver/element/hex8.hpp"
#include "solver/lagrange/fields.hpp"
#include "solver/lagrange/gas_block.hpp"
#include "solver/lagrange/hourglass.hpp"
#include "solver/lagrange/internal_force.hpp"
#include "solver/lagrange/shock_viscosity.hpp"
#include "solver/core/parallel.hpp"
#include "solver/lagrange/gather.hpp"

namespace tamale {

/// Raw views of everything the gas kernels read and write.
struct GasKernelData {
  const Index* conn;
  const double *xo, *yo, *zo;     // positions at t^n (the relaxed mesh of the previous step)
  const double *x1, *y1, *z1;     // positions at t^{n+1} (Lagrangian, or relaxed for the force kernel)
  const double *v0x, *v0y, *v0z;  // velocities u^{n−1/2}
  const double *v1x, *v1y, *v1z;  // velocities u^{n+1/2}
  double *fx, *fy, *fz, *hx, *hy, *hz;
  ElementArrays<const double*> in;
  ElementArrays<double*> out;  // the force kernel reads and writes `out` (the level on its final mesh)
  const double* mass;
  double* dt_limit;
};

/// A gas block's numbers the kernels need, as plain values.
struct GasKernelParams {
  IdealGas material;
  double q_linear = 0, q_quadratic = 0, hourglass_q = 0;
  static GasKernelParams of(const GasBlock& b) noexcept { return {b.material, b.q_linear, b.q_quadratic, b.hourglass_q}; }
};

/// Lagrange part of one gas element: eq. (7) compatible energy update, V^{n+1}, q^{n+1/2}.
template <class Lanes>
[[gnu::always_inline]] inline void gas_lagrange_element(const GasKernelData& d, const GasKernelParams& b,
                                                        double dt_half, double dt, const Lanes& el) noexcept {
  using T = typename Lanes::Real;
  hex8::NodalT<T> x, y, z, ux, uy, uz;
  for (int i = 0; i < 8; ++i) {
    x[i] = el.node(d.xo, i);
    y[i] = el.node(d.yo, i);
    z[i] = el.node(d.zo, i);
    ux[i] = 0.5 * (el.node(d.v0x, i) + el.node(d.v1x, i));
    uy[i] = 0.5 * (el.node(d.v0y, i) + el.node(d.v1y, i));
    uz[i] = 0.5 * (el.node(d.v0z, i) + el.node(d.v1z, i));
  }
  const T m = el.elem(d.mass);
  // Work of the level-n forces on ū: pressure part (p + q) Σ B_I(x^n)·ū_I, hourglass part Σ c_ik h̄_ik.
  hex8::GeometryT<T> g;
  hex8::compute_geometry<false>(x, y, z, g);  // volumes and B only: the face area is for the Δt limit
  const T p_n = -el.elem(d.in.sxx);
  T dvdt = 0.0;
  for (int i = 0; i < 8; ++i) dvdt += g.bx[i] * ux[i] + g.by[i] * uy[i] + g.bz[i] * uz[i];
  T w_hg = 0.0;
  for (int k = 0; k < 4; ++k) {
    T hx = 0.0, hy = 0.0, hz = 0.0;
    for (int i = 0; i < 8; ++i) {
      hx += ux[i] * hex8::kGamma[k][i];
      hy += uy[i] * hex8::kGamma[k][i];
      hz += uz[i] * hex8::kGamma[k][i];
    }
    w_hg += el.elem12(d.in.hourglass, k) * hx + el.elem12(d.in.hourglass, 4 + k) * hy +
            el.elem12(d.in.hourglass, 8 + k) * hz;
  }
  const T energy = el.elem(d.in.energy) - dt_half * ((p_n + el.elem(d.in.q)) * dvdt + w_hg) / m;
  // V^{n+1} and the rate of compression over [t^n, t^{n+1}] for q^{n+1/2}.
  gather_nodal(el, d.x1, d.y1, d.z1, x, y, z);
  hex8::GeometryT<T> g1;
  hex8::compute_geometry<false>(x, y, z, g1);
  const T v0 = g.volume, v1 = g1.volume, vmid = 0.5 * (v0 + v1);
  T div_u = 0.0;
  if (dt > 0.0) div_u = (v1 - v0) / (dt * vmid);
  const T rho_mid = m / vmid;
  const T cs = b.material.sound_speed(rho_mid, p_n);
  const T q = compute_shock_viscosity(rho_mid, cs, vcbrt(vmid), div_u, b.q_linear, b.q_quadratic);
  el.set_elem(d.out.energy, energy);
  el.set_elem(d.out.energy_lag, -(p_n + q) * (v1 - v0) / (2.0 * m));
  el.set_elem(d.out.q, q);
  el.set_elem(d.out.volume, v1);
  const auto ok = (v1 > 0.0) & (v0 > 0.0) & vfinite(energy) & (energy > 0.0) & vfinite(q);
  el.set_elem(d.dt_limit, vselect(ok, T(std::numeric_limits<double>::infinity()), T(-1.0)));
}

/// Forces of the next level from the gas state on the final mesh of this level (x1, u^{n+1/2} in v1):
/// eq. (11) with σ = −p I and eq. (15); the element's stable Δt (Lagrangian and advection limits, p. 5).
/// `OrthogonalHourglass`: the hourglass shape vectors of hex8::compute_hourglass_shapes (GasBlock::hourglass_orthogonal).
template <bool OrthogonalHourglass, class Lanes>
[[gnu::always_inline]] inline void gas_force_element(const GasKernelData& d, const GasKernelParams& b,
                                                     const Lanes& el) noexcept {
  using T = typename Lanes::Real;
  hex8::NodalT<T> x, y, z, vx, vy, vz;
  gather_nodal(el, d.x1, d.y1, d.z1, x, y, z);
  gather_nodal(el, d.v1x, d.v1y, d.v1z, vx, vy, vz);
  hex8::GeometryT<T> g;
  hex8::compute_geometry(x, y, z, g);
  const T volume = g.volume, m = el.elem(d.mass);
  const T density = m / volume;
  const T p = b.material.pressure(density, el.elem(d.out.energy) + el.elem(d.out.energy_lag));
  const T q = el.elem(d.out.q);
  const T cs = b.material.sound_speed(density, p);
  el.set_elem(d.out.sxx, -p);
  el.set_elem(d.out.syy, -p);
  el.set_elem(d.out.szz, -p);
  el.set_elem(d.out.sxy, T(0.0));
  el.set_elem(d.out.syz, T(0.0));
  el.set_elem(d.out.szx, T(0.0));
  el.set_elem(d.out.volume, volume);
  const T pq = p + q;  // eq. (11): f_I = −(σ − q I)·B_I = (p + q) B_I
  for (int i = 0; i < 8; ++i) {
    el.add_node(d.fx, i, pq * g.bx[i]);
    el.add_node(d.fy, i, pq * g.by[i]);
    el.add_node(d.fz, i, pq * g.bz[i]);
  }
  T c[12];
  if (b.hourglass_q > 0.0) {
    T h[3][4];
    T gamma[4][8];
    hex8::compute_hourglass_shapes<OrthogonalHourglass>(x, y, z, g, gamma);
    compute_hourglass_rates(gamma, vx, vy, vz, h);  // eq. (14)
    const T scale = density * vcbrt(volume * volume);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 4; ++k)  // eq. (15) coefficients: F_iI = c_ik Γ_Ik
        c[4 * i + k] =
            -scale * (0.25 * b.hourglass_q * cs + 25.0 * b.hourglass_q * b.hourglass_q * vabs(h[i][k])) * h[i][k];
    for (int n = 0; n < 8; ++n) {
      T f[3];
      for (int i = 0; i < 3; ++i)
        f[i] = c[4 * i] * gamma[0][n] + c[4 * i + 1] * gamma[1][n] + c[4 * i + 2] * gamma[2][n] +
               c[4 * i + 3] * gamma[3][n];
      el.add_node(d.hx, n, f[0]);
      el.add_node(d.hy, n, f[1]);
      el.add_node(d.hz, n, f[2]);
    }
  } else {
    for (T& ck : c) ck = 0.0;
  }
  for (int k = 0; k < 12; ++k) el.set_elem12(d.out.hourglass, k, c[k]);
  // Lagrangian limit (sound and q) and the advection limit ℓ/|u|₁ with the element's mean velocity (p. 5).
  T ux = 0.0, uy = 0.0, uz = 0.0;
  for (int i = 0; i < 8; ++i) {
    ux += vx[i];
    uy += vy[i];
    uz += vz[i];
  }
  // |u_x| + |u_y| + |u_z| rather than |u|: the unsplit face-by-face remap has no corner transport, so it needs the sum
  // of the directional Courant numbers below one (a diagonal flow at CFL 0.9 on |u| blew up).
  const T speed = 0.125 * (vabs(ux) + vabs(uy) + vabs(uz));
  const T len = hex8::characteristic_length(g);
  const T div_u = 0.0;  // q is already in the state; its rate enters through the next Lagrange kernel
  T dt_e = estimate_stable_dt(len, cs, vcbrt(volume), div_u, b.q_linear, b.q_quadratic);
  // The q pressure stiffens the element like an extra sound speed (where q > 0; elsewhere the lane's value is not
  // taken, so its square root of a non-positive number does not matter).
  const T cq = vsqrt(2.0 * q / density);
  dt_e = vselect((q > 0.0) & (density > 0.0), vmin(dt_e, len / (cs + cq)), dt_e);
  dt_e = vselect(speed > 0.0, vmin(dt_e, len / speed), dt_e);
  const auto ok = (volume > 0.0) & vfinite(p) & (p > 0.0) & vfinite(dt_e);
  el.set_elem(d.dt_limit, vselect(ok, dt_e, T(-1.0)));
}

template <bool OrthogonalHourglass>
void run_gas_force_block_scalar(const GasKernelData& d, const GasBlock& b) {
  const GasKernelParams p = GasKernelParams::of(b);
  for_each_colored_element(b.coloring, [&](Index e) noexcept {
    gas_force_element<OrthogonalHourglass>(d, p, OneElement{e, d.conn + 8 * static_cast<std::size_t>(e)});
  });
}

inline void run_gas_lagrange_block_scalar(const GasKernelData& d, const GasBlock& b, double dt_half, double dt) {
  const GasKernelParams p = GasKernelParams::of(b);
  parallel_for(static_cast<Index>(b.elements.size()), [&](Index k) noexcept {
    const Index e = b.elements[k];
    gas_lagrange_element(d, p, dt_half, dt, OneElement{e, d.conn + 8 * static_cast<std::size_t>(e)});
  });
}

/// The gas kernels of one block over one step, vectorised where the active instruction set allows
/// (lagrange/simd_dispatch.hpp), scalar otherwise.
void dispatch_gas_lagrange_block(const GasKernelData& d, const GasBlock& b, double dt_half, double dt);
void dispatch_gas_force_block(const GasKernelData& d, const GasBlock& b);

}  // namespace tamale
