// The Lagrange step: nodal update (eqs. 16-18 with eq. 13 body forces) and the fused elemental update
// (kinematics at t^{n+1/2}, objective stress update, q, stable Δt, then eq. 11 and eq. 15 forces at t^{n+1}).
#include "solver/lagrange/lagrange_step.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/boundary/rotating_frame.hpp"
#include "solver/core/error.hpp"
#include "solver/core/parallel.hpp"
#include "solver/element/hex8.hpp"
#include "solver/lagrange/solid_kernel.hpp"

namespace tamale {

LagrangeSolver::LagrangeSolver(const HexMesh& mesh, std::vector<SolidBlock> blocks, double omega)
    : mesh_(mesh), blocks_(std::move(blocks)), omega_(omega) {
  const Index nn = mesh.num_nodes(), ne = mesh.num_elements();
  nodes_.cur.resize(nn);
  nodes_.next.resize(nn);
  nodes_.cur.x = nodes_.next.x = nodes_.x0 = mesh.x;
  nodes_.cur.y = nodes_.next.y = nodes_.y0 = mesh.y;
  nodes_.cur.z = nodes_.next.z = nodes_.z0 = mesh.z;
  for (auto* v : {&nodes_.fx, &nodes_.fy, &nodes_.fz, &nodes_.hx, &nodes_.hy, &nodes_.hz, &nodes_.ex, &nodes_.ey,
                  &nodes_.ez, &nodes_.mass})
    v->assign(nn, 0.0);
  nodes_.fixed.assign(nn, 0);
  elems_.cur.resize(ne);
  elems_.next.resize(ne);
  elems_.mass.assign(ne, 0.0);
  elems_.dt_limit.assign(ne, 0.0);
  const std::vector<double> vol = element_volumes(mesh);
  // M' of eq. (11): each node carries one eighth of the mass of every element around it.
  for (auto& b : blocks_) {
    if (b.coloring.num_colors() == 0) b.coloring = Coloring(mesh, b.elements);
    for (Index e : b.elements) {
      elems_.mass[e] = b.material.density * vol[e];
      elems_.cur.volume[e] = vol[e];
      const Index* n = mesh.element_nodes(e);
      for (int i = 0; i < 8; ++i) nodes_.mass[n[i]] += 0.125 * elems_.mass[e];
    }
  }
  if (!update_elements(0.0, false))
    throw SimulationError("element " + std::to_string(failed_element_) + " is inverted or degenerate at t = 0");
}

void LagrangeSolver::stop_motion() {
  for (auto* v : {&nodes_.cur.vx, &nodes_.cur.vy, &nodes_.cur.vz}) std::fill(v->begin(), v->end(), 0.0);
  for (auto* v : {&nodes_.fx, &nodes_.fy, &nodes_.fz, &nodes_.hx, &nodes_.hy, &nodes_.hz})
    std::fill(v->begin(), v->end(), 0.0);
  update_elements(0.0, false);
}

bool LagrangeSolver::advance(double dt_half, double dt, double load) {
  advance_velocities(dt_half, load);
  apply_velocity_constraints();
  advance_positions(dt_half, dt, load);
  if (!update_elements(dt, true)) return false;
  std::swap(nodes_.cur, nodes_.next);
  std::swap(elems_.cur, elems_.next);
  return true;
}

// Eqs. (16)-(17): M' a^n = F^n (stress, hourglass, external, centripetal), u^{n+1/2} = u^{n-1/2} + Δt^{n-1/2} a^n,
// with the Coriolis part time-centred (rotating_frame.hpp).
void LagrangeSolver::advance_velocities(double dt_half, double load) {
  NodeFields& n = nodes_;
  const double omega = omega_;
  parallel_for(n.size(), [&](Index i) noexcept {
    const double inv_m = 1.0 / n.mass[i];
    double bx, by;
    centripetal_acceleration(omega, n.cur.x[i], n.cur.y[i], bx, by);
    const double ax = (n.fx[i] + n.hx[i] + load * n.ex[i]) * inv_m + bx;
    const double ay = (n.fy[i] + n.hy[i] + load * n.ey[i]) * inv_m + by;
    const double az = (n.fz[i] + n.hz[i] + load * n.ez[i]) * inv_m;
    double vx = n.cur.vx[i], vy = n.cur.vy[i];
    advance_velocity_with_coriolis(omega, dt_half, ax, ay, vx, vy);
    n.next.vx[i] = vx;
    n.next.vy[i] = vy;
    n.next.vz[i] = n.cur.vz[i] + dt_half * az;
  });
}

// Clamped degrees of freedom (the blade hub: "fixed with zero acceleration", p. 6).
void LagrangeSolver::apply_velocity_constraints() {
  if (constrained_nodes_.empty()) {
    for (Index i = 0; i < nodes_.size(); ++i)
      if (nodes_.fixed[i]) constrained_nodes_.push_back(i);
    if (constrained_nodes_.empty()) constrained_nodes_.push_back(-1);  // marks "looked, none"
  }
  for (Index i : constrained_nodes_) {
    if (i < 0) break;
    const std::uint8_t f = nodes_.fixed[i];
    if (f & 1u) nodes_.next.vx[i] = 0.0;
    if (f & 2u) nodes_.next.vy[i] = 0.0;
    if (f & 4u) nodes_.next.vz[i] = 0.0;
  }
}

// Eq. (18): x^{n+1} = x^n + Δt^n u^{n+1/2}; the work of each force over the step and the kinetic energy at t^{n+1/2}
// (deterministic sums); the force arrays are cleared for the next level.
void LagrangeSolver::advance_positions(double dt_half, double dt, double load) {
  NodeFields& n = nodes_;
  const double omega = omega_;
  const auto w = deterministic_sum<5>(n.size(), reduction_scratch_, [&](Index i, std::array<double, 5>& acc) noexcept {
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
  });
  work_ = {w[0], w[1], w[2], w[3], w[4]};
}

bool LagrangeSolver::update_elements(double dt, bool update_state) {
  NodeFields& n = nodes_;
  const NodeState& at_n = n.cur;
  const NodeState& at_n1 = update_state ? n.next : n.cur;
  ElementState& out = update_state ? elems_.next : elems_.cur;
  SolidKernelData d{mesh_.connectivity.data(),
                    at_n.x.data(), at_n.y.data(), at_n.z.data(),
                    at_n1.x.data(), at_n1.y.data(), at_n1.z.data(),
                    at_n1.vx.data(), at_n1.vy.data(), at_n1.vz.data(),
                    n.fx.data(), n.fy.data(), n.fz.data(), n.hx.data(), n.hy.data(), n.hz.data(),
                    &elems_.cur, &out, elems_.mass.data(), elems_.dt_limit.data()};
  for (const auto& b : blocks_) {
    if (update_state)
      dispatch_solid_block<true>(d, b, dt);
    else
      dispatch_solid_block<false>(d, b, dt);
  }
  // Minimum stable Δt, and the lowest-numbered failed element (both independent of the thread count).
  double dtmin = std::numeric_limits<double>::infinity();
  Index bad = std::numeric_limits<Index>::max();
  const Index ne = mesh_.num_elements();
  const double* lim = elems_.dt_limit.data();
#pragma omp parallel for reduction(min : dtmin, bad) schedule(static)
  for (Index e = 0; e < ne; ++e) {
    if (lim[e] < 0.0) bad = std::min(bad, e);
    dtmin = std::min(dtmin, lim[e] < 0.0 ? dtmin : lim[e]);
  }
  if (bad != std::numeric_limits<Index>::max()) {
    failed_element_ = bad;
    return false;
  }
  stable_dt_ = dtmin;
  return true;
}

double LagrangeSolver::strain_energy() const {
  double total = 0.0;
  for (const auto& b : blocks_)
    total += deterministic_sum<1>(static_cast<Index>(b.elements.size()), scalar_scratch_,
                                  [&](Index k, std::array<double, 1>& acc) noexcept {
                                    const Index e = b.elements[k];
                                    const ElementState& s = elems_.cur;
                                    acc[0] += s.volume[e] * b.material.strain_energy_density(
                                                                s.sxx[e], s.syy[e], s.szz[e], s.sxy[e], s.syz[e], s.szx[e]);
                                  })[0];
  return total;
}

double LagrangeSolver::kinetic_energy() const {
  const NodeFields& n = nodes_;
  return deterministic_sum<1>(n.size(), scalar_scratch_, [&](Index i, std::array<double, 1>& acc) noexcept {
    acc[0] += 0.5 * n.mass[i] * (n.cur.vx[i] * n.cur.vx[i] + n.cur.vy[i] * n.cur.vy[i] + n.cur.vz[i] * n.cur.vz[i]);
  })[0];
}

}  // namespace tamale
