// The solid element kernel of the fused elemental update: kinematics at t^{n+1/2}, objective stress update, q,
// stable time step, then the eq. (11) stress force and eq. (14)-(15) hourglass force at t^{n+1} (or the stiffness or
// assumed-strain forms of lagrange/hourglass.hpp), scattered to the element's nodes (callers run it per colour, so
// the scatter needs no atomics).
//
// One source for one element and for a vector of elements: solid_element() is a template on its element access
// (`Lanes`): OneElement here (T = double), or lagrange/simd_pack.hpp's PackElements (T = a SIMD vector of elements of
// one colour, lagrange/kernels_simd.cpp). Each lane does exactly the scalar arithmetic, so both give the same
// bits.
#pragma once
#include <cmath>
#include <cstddef>

#include "solver/core/lane_math.hpp"
#include "solver/core/parallel.hpp"
#include "solver/element/hex8.hpp"
#include "solver/lagrange/fields.hpp"
#include "solver/lagrange/gather.hpp"
#include "solver/lagrange/hourglass.hpp"
#include "solver/lagrange/internal_force.hpp"
#include "solver/lagrange/shock_viscosity.hpp"
#include "solver/lagrange/solid_block.hpp"
#include "solver/lagrange/stress_update.hpp"

namespace tamale {

/// Raw views of everything one element kernel reads and writes (no ownership, no virtual calls).
struct SolidKernelData {
  const Index* conn;
  const double *xo, *yo, *zo;  // positions at t^n
  const double *x1, *y1, *z1;  // positions at t^{n+1}
  const double *vx, *vy, *vz;  // velocities at t^{n+1/2}
  double *fx, *fy, *fz, *hx, *hy, *hz;
  ElementArrays<const double*> in;
  ElementArrays<double*> out;  // may be `in` (forces of the stored state)
  const double* mass;
  double* dt_limit;
};

/// A block's numbers the kernel needs, as plain values.
struct SolidKernelParams {
  LinearElastic material;
  double p_wave_modulus = 0, hourglass_q = 0, q_linear = 0, q_quadratic = 0;
  AssumedStrainModuli assumed_strain;
  static SolidKernelParams of(const SolidBlock& b) noexcept {
    return {b.material, b.material.p_wave_modulus(), b.hourglass_q, b.q_linear, b.q_quadratic,
            AssumedStrainModuli::from(b.material)};
  }
};

template <HourglassKind H, bool Orthogonal, bool UpdateState, class Lanes>
[[gnu::always_inline]] inline void solid_element(const SolidKernelData& d, const SolidKernelParams& b, double dt,
                                                 const Lanes& el) noexcept {
  using T = typename Lanes::Real;
  hex8::NodalT<T> x, y, z, vx, vy, vz;
  gather_nodal(el, d.x1, d.y1, d.z1, x, y, z);
  gather_nodal(el, d.vx, d.vy, d.vz, vx, vy, vz);
  StressT<T> s{el.elem(d.in.sxx), el.elem(d.in.syy), el.elem(d.in.szz),
               el.elem(d.in.sxy), el.elem(d.in.syz), el.elem(d.in.szx)};
  T div_u = 0.0;
  if constexpr (UpdateState) {
    // Kinematics at the half-step configuration x^{n+1/2} = ½(x^n + x^{n+1}), velocity u^{n+1/2}.
    hex8::NodalT<T> xh, yh, zh;
    for (int i = 0; i < 8; ++i) {
      xh[i] = 0.5 * (x[i] + el.node(d.xo, i));
      yh[i] = 0.5 * (y[i] + el.node(d.yo, i));
      zh[i] = 0.5 * (z[i] + el.node(d.zo, i));
    }
    hex8::GeometryT<T> gh;
    hex8::compute_geometry<false>(xh, yh, zh, gh);
    T l[3][3];
    compute_velocity_gradient(gh, vx, vy, vz, l);
    div_u = l[0][0] + l[1][1] + l[2][2];
    s = advance_stress_linear_elastic(s, l, dt, b.material);
  }
  hex8::GeometryT<T> g;
  hex8::compute_geometry(x, y, z, g);
  const T volume = g.volume;
  const T density = el.elem(d.mass) / volume;
  const T c = vsqrt(b.p_wave_modulus / density);
  const T ell = vcbrt(volume);
  T q;
  if constexpr (UpdateState)
    q = compute_shock_viscosity(density, c, ell, div_u, b.q_linear, b.q_quadratic);
  else
    q = el.elem(d.in.q);
  const T dt_e = estimate_stable_dt(hex8::characteristic_length(g), c, ell, div_u, b.q_linear, b.q_quadratic);
  const auto ok = (volume > 0.0) & vfinite(dt_e) & vfinite(s.xx + s.yy + s.zz + s.xy + s.yz + s.zx);
  el.set_elem(d.dt_limit, vselect(ok, dt_e, T(-1.0)));
  el.set_elem(d.out.sxx, s.xx);
  el.set_elem(d.out.syy, s.yy);
  el.set_elem(d.out.szz, s.zz);
  el.set_elem(d.out.sxy, s.xy);
  el.set_elem(d.out.syz, s.yz);
  el.set_elem(d.out.szx, s.zx);
  el.set_elem(d.out.q, q);
  el.set_elem(d.out.volume, volume);

  hex8::NodalT<T> f0, f1, f2;
  compute_stress_force(g, s, q, f0, f1, f2);  // eq. (11)
  for (int i = 0; i < 8; ++i) {
    el.add_node(d.fx, i, f0[i]);
    el.add_node(d.fy, i, f1[i]);
    el.add_node(d.fz, i, f2[i]);
  }
  if constexpr (H != HourglassKind::None) {
    T gamma[4][8];
    hex8::compute_hourglass_shapes<Orthogonal>(x, y, z, g, gamma);
    T h[3][4];
    compute_hourglass_rates(gamma, vx, vy, vz, h);  // eq. (14)
    if constexpr (H == HourglassKind::Viscous) {
      compute_hourglass_viscous_force(gamma, h, density, ell * ell, c, b.hourglass_q, f0, f1, f2);  // eq. (15)
    } else {  // the stiffness and assumed-strain forms carry 12 hourglass amplitudes per element
      T g_in[12], g_out[12];
      for (int j = 0; j < 12; ++j) g_in[j] = el.elem12(d.in.hourglass, j);
      if constexpr (H == HourglassKind::AssumedStrain) {
        CorotationalFrameT<T> fr;
        compute_corotational_frame(x, y, z, volume, fr);
        compute_assumed_strain_force(fr, gamma, h, UpdateState ? dt : 0.0, volume, b.assumed_strain, g_in, g_out, f0,
                                     f1, f2);
      } else {
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 4; ++k) {
            if constexpr (UpdateState)
              g_out[4 * i + k] = g_in[4 * i + k] + dt * h[i][k];
            else
              g_out[4 * i + k] = g_in[4 * i + k] + 0.0;
          }
        compute_hourglass_stiffness_force(gamma, g_out, hourglass_stiffness(g, b.p_wave_modulus, b.hourglass_q), f0,
                                          f1, f2);
      }
      for (int j = 0; j < 12; ++j) el.set_elem12(d.out.hourglass, j, g_out[j]);
    }
    for (int i = 0; i < 8; ++i) {
      el.add_node(d.hx, i, f0[i]);
      el.add_node(d.hy, i, f1[i]);
      el.add_node(d.hz, i, f2[i]);
    }
  }
}

template <HourglassKind H, bool Orthogonal, bool UpdateState>
void run_solid_block_scalar(const SolidKernelData& d, const SolidBlock& b, double dt) {
  const SolidKernelParams p = SolidKernelParams::of(b);
  for_each_colored_element(b.coloring, [&](Index e) noexcept {
    solid_element<H, Orthogonal, UpdateState>(d, p, dt, OneElement{e, d.conn + 8 * static_cast<std::size_t>(e)});
  });
}

/// Calls f.template operator()<H, Orthogonal>() with the kernel instance of a block's hourglass form, chosen once per
/// block outside the element loop: the one place that says which shape basis each form takes (the stiffness and
/// assumed-strain forms need the orthogonal one). Both the scalar and the vectorised dispatch go through it.
template <class F>
void with_hourglass_instance(HourglassKind h, bool orthogonal, F&& f) {
  switch (h) {
    case HourglassKind::Viscous:
      orthogonal ? f.template operator()<HourglassKind::Viscous, true>()
                 : f.template operator()<HourglassKind::Viscous, false>();
      break;
    case HourglassKind::Stiffness:
      f.template operator()<HourglassKind::Stiffness, true>();
      break;
    case HourglassKind::None:
      f.template operator()<HourglassKind::None, false>();
      break;
    case HourglassKind::AssumedStrain:
      f.template operator()<HourglassKind::AssumedStrain, true>();
      break;
  }
}

/// The solid elements of one block over one step: the vectorised kernel of the active instruction set
/// (lagrange/simd_dispatch.hpp), or the scalar one.
template <bool UpdateState>
void dispatch_solid_block(const SolidKernelData& d, const SolidBlock& b, double dt);

template <bool UpdateState>
void dispatch_solid_block_scalar(const SolidKernelData& d, const SolidBlock& b, double dt) {
  with_hourglass_instance(b.hourglass, b.hourglass_orthogonal, [&]<HourglassKind H, bool Orthogonal>() {
    run_solid_block_scalar<H, Orthogonal, UpdateState>(d, b, dt);
  });
}

}  // namespace tamale
