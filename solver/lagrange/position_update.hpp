// Eq. (18) for one node, x^{n+1} = x^n + Δt^n u^{n+1/2}, with the work of each nodal force over the step and the
// kinetic energy at t^{n+1/2} added to acc[0..4] (kinetic, stress, hourglass, external, centripetal); the node's
// force arrays are cleared for the next level. Shared by the common step (advance_positions) and the air's step of
// the subcycled one (advance_gas_positions), so that both sum the same terms in the same order.
#pragma once
#include "solver/boundary/rotating_frame.hpp"
#include "solver/lagrange/fields.hpp"

namespace tamale {

inline void advance_node_position_eq18(NodeFields& n, Index i, double omega, double dt_half, double dt, double load,
                                       double* acc) noexcept {
  const double ux = n.next.vx[i], uy = n.next.vy[i], uz = n.next.vz[i];
  const double mx = 0.5 * (n.cur.vx[i] + ux), my = 0.5 * (n.cur.vy[i] + uy), mz = 0.5 * (n.cur.vz[i] + uz);
  double bx, by;
  centripetal_acceleration(omega, n.cur.x[i], n.cur.y[i], bx, by);
  acc[0] += 0.5 * n.mass[i] * (ux * ux + uy * uy + uz * uz);
  acc[1] += dt_half * (n.fx[i] * mx + n.fy[i] * my + n.fz[i] * mz);
  acc[2] += dt_half * (n.hx[i] * mx + n.hy[i] * my + n.hz[i] * mz);
  acc[3] += dt_half * load * (n.ex[i] * mx + n.ey[i] * my + n.ez[i] * mz);
  acc[4] += dt_half * n.mass[i] * (bx * mx + by * my);
  n.next.x[i] = n.cur.x[i] + dt * ux;
  n.next.y[i] = n.cur.y[i] + dt * uy;
  n.next.z[i] = n.cur.z[i] + dt * uz;
  n.fx[i] = n.fy[i] = n.fz[i] = 0.0;
  n.hx[i] = n.hy[i] = n.hz[i] = 0.0;
}

}  // namespace tamale
