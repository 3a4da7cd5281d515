// Struct-of-arrays state of the Lagrange step. Nodal positions/velocities and element stresses are double-buffered:
// a step reads level n from `cur` and writes level n+1 into `next`, then the buffers swap. A step that fails
// (inverted element, non-finite value) therefore leaves the last good state untouched in `cur`.
#pragma once
#include <cstdint>
#include <vector>

#include "solver/core/types.hpp"

namespace tamale {

/// The medium of a node or element: per-medium partitions of the time step, the energy balance and relaxation.
enum class Medium : std::uint8_t { Solid = 0, Gas = 1 };

struct NodeState {
  std::vector<double> x, y, z;     ///< position at t^n                 [m]
  std::vector<double> vx, vy, vz;  ///< velocity at t^{n-1/2}           [m/s]
  void resize(Index n) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz}) v->assign(n, 0.0);
  }
};

struct NodeFields {
  NodeState cur, next;
  std::vector<double> x0, y0, z0;  ///< undeformed position (displacement reference)   [m]
  std::vector<double> fx, fy, fz;  ///< stress + shock-viscosity force at t^n, eq. (11) [N]
  std::vector<double> hx, hy, hz;  ///< hourglass force at t^n, eq. (15)               [N]
  std::vector<double> ex, ey, ez;  ///< external load shape at unit amplitude          [N]
  std::vector<double> mass;        ///< lumped nodal mass M' of eq. (11)              [kg]
  std::vector<double> inv_mass;    ///< 1/M' (0 on periodic slave nodes, which copy their master) [1/kg]
  std::vector<std::uint8_t> fixed; ///< bit 0/1/2: velocity component x/y/z held at zero
  Index size() const { return static_cast<Index>(mass.size()); }
};

struct ElementState {
  std::vector<double> sxx, syy, szz, sxy, syz, szx;  ///< Cauchy stress at t^n (deviatoric + pressure) [Pa]
  std::vector<double> q;                             ///< shock viscosity q^{n-1/2}                   [Pa]
  std::vector<double> volume;                        ///< V^n                                         [m³]
  std::vector<double> hourglass;                     ///< 12 per element: stiffness-form hourglass displacement g_ik [m]
                                                     ///< (gas: the eq. 15 force coefficients c_ik of this level [N])
  std::vector<double> energy;      ///< gas: specific internal energy of the compatible update, at t^{n+1/2} [J/kg]
  std::vector<double> energy_lag;  ///< gas: pdV extrapolation from t^{n+1/2} to t^n for the pressure     [J/kg]
  void resize(Index n) {
    for (auto* v : {&sxx, &syy, &szz, &sxy, &syz, &szx, &q, &volume, &energy, &energy_lag}) v->assign(n, 0.0);
    hourglass.assign(12 * static_cast<std::size_t>(n), 0.0);
  }
};

/// Raw pointers to one level of ElementState (P = const double* or double*): what the element kernels take, so
/// that the kernels compiled for one instruction set touch no std::vector (lagrange/kernels_simd.cpp).
template <class P>
struct ElementArrays {
  P sxx, syy, szz, sxy, syz, szx, q, volume, hourglass, energy, energy_lag;
};
inline ElementArrays<const double*> arrays_of(const ElementState& s) {
  return {s.sxx.data(), s.syy.data(),    s.szz.data(),       s.sxy.data(),    s.syz.data(),       s.szx.data(),
          s.q.data(),   s.volume.data(), s.hourglass.data(), s.energy.data(), s.energy_lag.data()};
}
inline ElementArrays<double*> arrays_of(ElementState& s) {
  return {s.sxx.data(), s.syy.data(),    s.szz.data(),       s.sxy.data(),    s.syz.data(),       s.szx.data(),
          s.q.data(),   s.volume.data(), s.hourglass.data(), s.energy.data(), s.energy_lag.data()};
}

struct ElementFields {
  ElementState cur, next;
  std::vector<double> mass;     ///< element mass (constant in the Lagrange step) [kg]
  std::vector<double> dt_limit; ///< stable time step of each element at t^{n+1}; negative marks a failed element [s]
};

}  // namespace tamale
