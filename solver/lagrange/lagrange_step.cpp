// The Lagrange step: nodal update (eqs. 16-18 with eq. 13 body forces) and the fused elemental update
// (kinematics at t^{n+1/2}, objective stress update, q, stable Δt, then eq. 11 and eq. 15 forces at t^{n+1}).
#include "solver/lagrange/lagrange_step.hpp"
#include "solver/lagrange/position_update.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "solver/boundary/rotating_frame.hpp"
#include "solver/core/error.hpp"
#include "solver/core/parallel.hpp"
#include "solver/element/hex8.hpp"
#include "solver/mesh/face_geometry.hpp"
#include "solver/ale/relax.hpp"
#include "solver/lagrange/gas_kernel.hpp"
#include "solver/lagrange/solid_kernel.hpp"

namespace tamale {

LagrangeSolver::LagrangeSolver(const HexMesh& mesh, std::vector<SolidBlock> blocks, double omega, FlowSetup flow)
    : mesh_(mesh), blocks_(std::move(blocks)), omega_(omega), flow_(std::move(flow)) {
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
  nodes_.inv_mass.assign(nn, 0.0);
  for (Index i = 0; i < nn; ++i) nodes_.inv_mass[i] = nodes_.mass[i] > 0.0 ? 1.0 / nodes_.mass[i] : 0.0;
  // Media: solid blocks first; the gas blocks' elements and nodes below. The media share no node (the slide surface
  // joins them).
  node_medium_.assign(nn, static_cast<std::uint8_t>(Medium::Solid));
  element_medium_.assign(ne, static_cast<std::uint8_t>(Medium::Solid));
  for (const auto& b : blocks_) has_medium_[0] = has_medium_[0] || !b.elements.empty();
  // The impulse response of a node under its own constraints (slide_surface.hpp): B = (I + ωΔt P J)⁻¹ P / M', P the
  // clamp's or the slip walls' free directions, J the Coriolis operator of rotating_frame.hpp.
  mobility_ = [this](Index k, double (&b)[9]) {
    std::fill(b, b + 9, 0.0);
    const double inv_m = nodes_.inv_mass[k];
    const std::uint8_t fixed = nodes_.fixed[k];
    if (inv_m == 0.0 || fixed == 7) return;
    const double c = omega_ * dt_half_;
    double r[9];
    if (remapper_ && flow_.boundaries.slip.impulse_response(k, c, nodes_.cur.x.data(), nodes_.cur.y.data(), r)) {
      for (int i = 0; i < 9; ++i) b[i] = r[i] * inv_m;
      return;
    }
    // Free node: (I + cJ)⁻¹ = [[1, c, 0], [−c, 1, 0], [0, 0, 1 + c²]] / (1 + c²); clamped components removed.
    const double d = 1.0 / (1.0 + c * c);
    const double full[9] = {d, c * d, 0, -c * d, d, 0, 0, 0, 1};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        b[3 * i + j] = ((fixed >> i) & 1u) || ((fixed >> j) & 1u) ? 0.0 : full[3 * i + j] * inv_m;
  };
  gas_block_of_.assign(ne, -1);
  if (!flow_.blocks.empty()) {
    std::vector<Index> gas_elements;
    for (std::size_t b = 0; b < flow_.blocks.size(); ++b) {
      GasBlock& g = flow_.blocks[b];
      if (g.coloring.num_colors() == 0) g.coloring = Coloring(mesh, g.elements);
      for (Index e : g.elements) {
        gas_block_of_[e] = static_cast<int>(b);
        elems_.cur.volume[e] = vol[e];
        gas_elements.push_back(e);
        element_medium_[e] = static_cast<std::uint8_t>(Medium::Gas);
        const Index* en = mesh.element_nodes(e);
        for (int i = 0; i < 8; ++i) node_medium_[en[i]] = static_cast<std::uint8_t>(Medium::Gas);
      }
      has_medium_[1] = has_medium_[1] || !g.elements.empty();
    }
    FaceTopology topo(mesh, gas_elements, flow_.boundaries.periodic);
    if (flow_.boundaries.inflow.active()) topo.mark(flow_.boundaries.inflow.faces, FaceGhost::Inflow);
    if (flow_.boundaries.outflow.active()) topo.mark(flow_.boundaries.outflow.faces, FaceGhost::Outflow);
    remapper_ = std::make_unique<Remapper>(mesh, flow_.blocks, std::move(topo), flow_.boundaries.periodic, flow_.ale);
    flow_.boundaries.is_slave.assign(nn, 0);
    for (Index sl : flow_.boundaries.periodic.slave) flow_.boundaries.is_slave[sl] = 1;
    xref_ = mesh.x;
    yref_ = mesh.y;
    zref_ = mesh.z;
    xr_ = mesh.x;
    yr_ = mesh.y;
    zr_ = mesh.z;
    return;  // forces and Δt follow in initialize_gas()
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

// One medium at rest: its velocities zeroed, then the forces of the level recomputed (solid: stress and hourglass of
// the current state, rate-free; gas: pressure and the eq. 15 forces of the stopped velocities).
void LagrangeSolver::stop_motion(Medium m) {
  const std::uint8_t id = static_cast<std::uint8_t>(m);
  for (Index i = 0; i < nodes_.size(); ++i)
    if (node_medium_[i] == id) nodes_.cur.vx[i] = nodes_.cur.vy[i] = nodes_.cur.vz[i] = 0.0;
  recompute_level_forces();
}

// The forces of the current level from the current state, both media (solid kernel without a state update; gas
// pressure, eq. 15 and open-boundary loads), and the stable step.
void LagrangeSolver::recompute_level_forces() {
  for (auto* v : {&nodes_.fx, &nodes_.fy, &nodes_.fz, &nodes_.hx, &nodes_.hy, &nodes_.hz})
    std::fill(v->begin(), v->end(), 0.0);
  update_elements(0.0, false);
  if (remapper_) {
    compute_gas_forces(false);
    reduce_dt_limits();
  }
}

void LagrangeSolver::prestress(const std::vector<Index>& elements, const std::array<double, 6>& sigma) {
  for (ElementState* st : {&elems_.cur, &elems_.next})
    for (Index e : elements) {
      st->sxx[e] = sigma[0];
      st->syy[e] = sigma[1];
      st->szz[e] = sigma[2];
      st->sxy[e] = sigma[3];
      st->syz[e] = sigma[4];
      st->szx[e] = sigma[5];
    }
  recompute_level_forces();
}

bool LagrangeSolver::apply_constraints_to_velocities() {
  if (constraints_.empty()) return true;
  ConstraintStep step{nodes_.cur, nodes_.next, nodes_, omega_, dt_half_, 0.0, &mobility_};
  for (const auto& c : constraints_)
    if (!c->apply_velocity(step)) {
      failed_constraint_ = c.get();
      return false;
    }
  return true;
}

bool LagrangeSolver::apply_constraints_to_initial_velocities() {
  if (constraints_.empty()) return true;
  const double saved = dt_half_;
  dt_half_ = 0.0;  // no Coriolis coupling in a projection
  NodeState before = nodes_.cur;
  ConstraintStep step{before, nodes_.cur, nodes_, omega_, 0.0, 0.0, &mobility_};
  bool ok = true;
  for (const auto& c : constraints_) ok = ok && c->apply_velocity(step);
  dt_half_ = saved;
  nodes_.next.vx = nodes_.cur.vx;
  nodes_.next.vy = nodes_.cur.vy;
  nodes_.next.vz = nodes_.cur.vz;
  return ok;
}

void LagrangeSolver::apply_constraints_to_positions() {
  if (constraints_.empty()) return;
  ConstraintStep step{nodes_.cur, nodes_.next, nodes_, omega_, dt_half_, 0.0, &mobility_};
  for (const auto& c : constraints_) c->apply_position(step);
}

// One time step (paper p. 3, "Marching Forward in Time"): the Lagrange calculation for every element, then, for the
// gas, the relaxation of the mesh and the advection, and the forces of the next level on the final mesh.
bool LagrangeSolver::advance(double dt_half, double dt, double load) { return advance(dt_half, dt, load, nullptr); }

bool LagrangeSolver::advance(double dt_half, double dt, double load, const SubstepLoad* substep_load) {
  if (subcycle_) return advance_subcycled(dt_half, dt, load, substep_load);  // issue 14: lagrange/subcycle.cpp
  dt_half_ = dt_half;
  failed_constraint_ = nullptr;
  advance_velocities(dt_half, load);             // eqs. (16)-(17), Coriolis time-centred (eq. 13)
  apply_velocity_constraints();                  // clamp, slip walls, inflow, periodic copies
  if (!apply_constraints_to_velocities()) return false;  // slide surface (eq. 19)
  advance_positions(dt_half, dt, load);          // eq. (18), the work of each force; walls and periodic positions
  apply_constraints_to_positions();              // slaves back onto the moved blade surface
  if (!update_elements(dt, true)) return false;  // eqs. (1)-(11), (14)-(15): state at t^{n+1}, forces of the next level
  if (remapper_) {
    turn_wall_velocities();
    if (flow_.ale.enabled && !advance_ale()) return false;
    compute_gas_forces(true);
    if (!reduce_dt_limits()) return false;
  }
  std::swap(nodes_.cur, nodes_.next);
  std::swap(elems_.cur, elems_.next);
  return true;
}

// Gas nodes sliding on a cylindrical wall: u^{n+1/2} was made tangent at x^n (eq. 17 with the wall); turned with the
// node to x^{n+1} (the wall's normal reaction, which does no work, turns it). Done after the elemental energy update,
// which used the untouched u^{n+1/2} (its F·ū at the wall is then exactly the tangential work), before the remap.
// Without the turn, the projection at the next level cuts the wall velocity by cos δθ each step.
void LagrangeSolver::turn_wall_velocities() {
  NodeFields& n = nodes_;
  flow_.boundaries.slip.apply_velocity_turn(n.cur.x.data(), n.cur.y.data(), n.next.x.data(), n.next.y.data(),
                                            n.next.vx.data(), n.next.vy.data());
  const PeriodicLinks& p = flow_.boundaries.periodic;
  for (std::size_t k = 0; k < p.slave.size(); ++k) {
    const Index m = p.master[k], s = p.slave[k];
    n.next.vx[s] = p.cos_a[k] * n.next.vx[m] - p.sin_a[k] * n.next.vy[m];
    n.next.vy[s] = p.sin_a[k] * n.next.vx[m] + p.cos_a[k] * n.next.vy[m];
  }
}

// Eqs. (16)-(17): M' a^n = F^n (stress, hourglass, external, centripetal), u^{n+1/2} = u^{n-1/2} + Δt^{n-1/2} a^n,
// with the Coriolis part time-centred (rotating_frame.hpp).
void LagrangeSolver::advance_velocities(double dt_half, double load) {
  NodeFields& n = nodes_;
  const double omega = omega_;
  parallel_for(n.size(), [&](Index i) noexcept {
    const double inv_m = n.inv_mass[i];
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
  // Non-reflecting faces: the plane-wave damper −K (ū·n − u_ref) n, ū = ½(u⁻ + u⁺) (inflow_outflow.hpp).
  if (remapper_) {
    const ImpedanceNodes& imp = flow_.boundaries.impedance;
    const Inflow& in = flow_.boundaries.inflow;
    for (std::size_t k = 0; k < imp.nodes.size(); ++k) {
      const Index i = imp.nodes[k];
      const double a = dt_half * imp.k[k] * n.inv_mass[i];
      const double u_ref = imp.inflow[k] ? in.ux[i] * imp.nx[k] + in.uy[i] * imp.ny[k] + in.uz[i] * imp.nz[k] : imp.u_ref[k];
      const double s_old = n.cur.vx[i] * imp.nx[k] + n.cur.vy[i] * imp.ny[k] + n.cur.vz[i] * imp.nz[k];
      const double s_exp = n.next.vx[i] * imp.nx[k] + n.next.vy[i] * imp.ny[k] + n.next.vz[i] * imp.nz[k];
      const double s_new = (s_exp - a * (0.5 * s_old - u_ref)) / (1.0 + 0.5 * a);
      n.next.vx[i] += (s_new - s_exp) * imp.nx[k];
      n.next.vy[i] += (s_new - s_exp) * imp.ny[k];
      n.next.vz[i] += (s_new - s_exp) * imp.nz[k];
    }
  }
  // Gas nodes on slip walls in a rotating frame: the Coriolis solve with the wall reaction (slip_wall.hpp).
  if (remapper_ && omega != 0.0 && !flow_.boundaries.slip.empty())
    flow_.boundaries.slip.advance_velocity_in_rotating_frame(
        omega, dt_half, n.cur.x.data(), n.cur.y.data(),
        [&](Index i, double (&a)[3]) noexcept {
          double bx, by;
          centripetal_acceleration(omega, n.cur.x[i], n.cur.y[i], bx, by);
          a[0] = (n.fx[i] + n.hx[i] + load * n.ex[i]) * n.inv_mass[i] + bx;
          a[1] = (n.fy[i] + n.hy[i] + load * n.ey[i]) * n.inv_mass[i] + by;
          a[2] = (n.fz[i] + n.hz[i] + load * n.ez[i]) * n.inv_mass[i];
        },
        n.cur.vx.data(), n.cur.vy.data(), n.cur.vz.data(), n.next.vx.data(), n.next.vy.data(), n.next.vz.data());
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
  if (remapper_) apply_gas_velocity_constraints(nodes_.cur);
}

// Gas constraints in the order that keeps each consistent: slip walls, the inflow velocity, then every periodic slave
// copies its (constrained) master, rotated.
void LagrangeSolver::apply_gas_velocity_constraints(const NodeState& at) {
  FlowBoundaries& bc = flow_.boundaries;
  NodeState& v = nodes_.next;
  bc.slip.apply_velocity(at.x.data(), at.y.data(), v.vx.data(), v.vy.data(), v.vz.data());
  const Inflow& in = bc.inflow;
  if (in.active()) {
    for (Index n : in.nodes) {
      if (in.reflective) {
        v.vx[n] = in.ux[n];
        v.vy[n] = in.uy[n];
        v.vz[n] = in.uz[n];
      } else {  // only the normal velocity is free (non-reflecting)
        const double d = (v.vx[n] - in.ux[n]) * in.nx[n] + (v.vy[n] - in.uy[n]) * in.ny[n] + (v.vz[n] - in.uz[n]) * in.nz[n];
        v.vx[n] = in.ux[n] + d * in.nx[n];
        v.vy[n] = in.uy[n] + d * in.ny[n];
        v.vz[n] = in.uz[n] + d * in.nz[n];
      }
    }
  }
  const PeriodicLinks& p = bc.periodic;
  for (std::size_t k = 0; k < p.slave.size(); ++k) {
    const Index m = p.master[k], s = p.slave[k];
    v.vx[s] = p.cos_a[k] * v.vx[m] - p.sin_a[k] * v.vy[m];
    v.vy[s] = p.sin_a[k] * v.vx[m] + p.cos_a[k] * v.vy[m];
    v.vz[s] = v.vz[m];
  }
}

// Eq. (18): x^{n+1} = x^n + Δt^n u^{n+1/2}; the work of each force over the step and the kinetic energy at t^{n+1/2}
// (deterministic sums); the force arrays are cleared for the next level.
void LagrangeSolver::advance_positions(double dt_half, double dt, double load) {
  NodeFields& n = nodes_;
  const double omega = omega_;
  const double open_work = open_nodes_.empty() ? 0.0 : open_boundary_work(dt_half);  // before the forces are cleared
  const std::uint8_t* medium = node_medium_.data();
  const auto w = deterministic_sum<12>(n.size(), reduction_scratch_, [&](Index i, std::array<double, 12>& all) noexcept {
    advance_node_position_eq18(n, i, omega, dt_half, dt, load, all.data() + 6 * medium[i]);
  });
  for (int m = 0; m < 2; ++m) {
    double constraint = 0.0;
    for (const auto& c : constraints_) constraint += c->last_work(static_cast<Medium>(m));
    work_of_[m] = {w[6 * m], w[6 * m + 1], w[6 * m + 2], w[6 * m + 3], w[6 * m + 4], constraint, m == 1 ? open_work : 0.0};
  }
  // Totals: one medium's sums are exactly zero when the model has only the other, so these are its sums bit for bit.
  const StepWork& a = work_of_[0];
  const StepWork& b = work_of_[1];
  work_ = {a.kinetic + b.kinetic, a.stress + b.stress,     a.hourglass + b.hourglass,
           a.external + b.external, a.body + b.body, a.constraint + b.constraint, open_work};
  if (remapper_) {  // nodes stay on curved walls; periodic slaves sit exactly on their master's image
    flow_.boundaries.slip.apply_position(n.next.x.data(), n.next.y.data());
    flow_.boundaries.periodic.place_slaves(n.next.x.data(), n.next.y.data(), n.next.z.data());
  }
}

// The open boundaries' work in the step: ½M'(|u⁺|² − |u⁻|²) of their nodes less the work of the element (stress and q,
// without the open load), hourglass and centripetal forces; what is left is the work of the pressure load, the
// dampers and the prescribed inflow velocity (the Coriolis force and the wall reactions do none).
double LagrangeSolver::open_boundary_work(double dt_half) const {
  const NodeFields& n = nodes_;
  double total = 0.0;
  for (Index i : open_nodes_) {
    const double mx = 0.5 * (n.cur.vx[i] + n.next.vx[i]), my = 0.5 * (n.cur.vy[i] + n.next.vy[i]),
                 mz = 0.5 * (n.cur.vz[i] + n.next.vz[i]);
    double bx, by;
    centripetal_acceleration(omega_, n.cur.x[i], n.cur.y[i], bx, by);
    const double dke = 0.5 * n.mass[i] *
                       (n.next.vx[i] * n.next.vx[i] + n.next.vy[i] * n.next.vy[i] + n.next.vz[i] * n.next.vz[i] -
                        n.cur.vx[i] * n.cur.vx[i] - n.cur.vy[i] * n.cur.vy[i] - n.cur.vz[i] * n.cur.vz[i]);
    const double w_elem = dt_half * ((n.fx[i] - olx_[i] + n.hx[i]) * mx + (n.fy[i] - oly_[i] + n.hy[i]) * my +
                                     (n.fz[i] - olz_[i] + n.hz[i]) * mz);
    const double w_body = dt_half * n.mass[i] * (bx * mx + by * my);
    total += dke - w_elem - w_body;
  }
  return total;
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
                    arrays_of(std::as_const(elems_.cur)), arrays_of(out), elems_.mass.data(), elems_.dt_limit.data()};
  for (const auto& b : blocks_) {
    if (update_state)
      dispatch_solid_block<true>(d, b, dt);
    else
      dispatch_solid_block<false>(d, b, dt);
  }
  if (remapper_) {
    if (update_state) {
      const GasKernelData gd{mesh_.connectivity.data(), at_n.x.data(), at_n.y.data(), at_n.z.data(),
                             at_n1.x.data(), at_n1.y.data(), at_n1.z.data(), at_n.vx.data(), at_n.vy.data(),
                             at_n.vz.data(), at_n1.vx.data(), at_n1.vy.data(), at_n1.vz.data(), n.fx.data(),
                             n.fy.data(), n.fz.data(), n.hx.data(), n.hy.data(), n.hz.data(),
                             arrays_of(std::as_const(elems_.cur)), arrays_of(out), elems_.mass.data(),
                             elems_.dt_limit.data()};
      for (const auto& b : flow_.blocks) dispatch_gas_lagrange_block(gd, b, dt_half_, dt);
    }
    return reduce_dt_limits();  // the gas level is finished by advance_ale() and compute_gas_forces()
  }
  return reduce_dt_limits();
}

Index LagrangeSolver::dt_limiting_element() const {
  const std::vector<double>& lim = elems_.dt_limit;
  Index best = 0;
  for (Index e = 1; e < static_cast<Index>(lim.size()); ++e)
    if (lim[e] >= 0.0 && (lim[best] < 0.0 || lim[e] < lim[best])) best = e;
  return best;
}

bool LagrangeSolver::reduce_dt_limits() {
  // Minimum stable Δt, and the lowest-numbered failed element (both independent of the thread count).
  double dt_solid = std::numeric_limits<double>::infinity(), dt_gas = dt_solid;
  Index bad = std::numeric_limits<Index>::max();
  const Index ne = mesh_.num_elements();
  const double* lim = elems_.dt_limit.data();
  const std::uint8_t* medium = element_medium_.data();
#pragma omp parallel for reduction(min : dt_solid, dt_gas, bad) schedule(static) if (ne >= parallel_min_items())
  for (Index e = 0; e < ne; ++e) {
    if (lim[e] < 0.0) bad = std::min(bad, e);
    if (medium[e])
      dt_gas = std::min(dt_gas, lim[e] < 0.0 ? dt_gas : lim[e]);
    else
      dt_solid = std::min(dt_solid, lim[e] < 0.0 ? dt_solid : lim[e]);
  }
  if (bad != std::numeric_limits<Index>::max()) {
    failed_element_ = bad;
    return false;
  }
  stable_dt_of_[0] = dt_solid;
  stable_dt_of_[1] = dt_gas;
  stable_dt_ = std::min(dt_solid, dt_gas);  // the common step of the paper (p. 5)
  return true;
}

// Mesh relaxation, then advection from the Lagrangian to the relaxed mesh (paper p. 5); the remapped state lands in
// `next`. A failure (an element emptied or inverted by too large a relaxation) leaves `cur` intact.
bool LagrangeSolver::advance_ale() {
  NodeState& nx = nodes_.next;
  const std::vector<Index>& fluid = remapper_->fluid_nodes();
  if (reference_motion_)  // the air's reference mesh follows the structure (fsi/reference_motion.hpp)
    reference_motion_(nx.x.data(), nx.y.data(), nx.z.data(), xref_.data(), yref_.data(), zref_.data());
  relax_positions(fluid, flow_.ale.relax, nx.x.data(), nx.y.data(), nx.z.data(), xref_.data(), yref_.data(),
                  zref_.data(), xr_.data(), yr_.data(), zr_.data(), flow_.boundaries.periodic);
  const Inflow& in = flow_.boundaries.inflow;
  GhostState ghost{in.density, in.energy, in.active() ? in.ux.data() : nullptr, in.active() ? in.uy.data() : nullptr,
                   in.active() ? in.uz.data() : nullptr};
  if (flow_.boundaries.outflow.active() && flow_.boundaries.outflow.backflow == OutflowBackflow::TotalPressure) {
    ghost.backflow_total_pressure = flow_.boundaries.outflow.pressure;  // entering air: p_exit its total (advect.hpp)
    ghost.backflow_energy = flow_.boundaries.outflow.backflow_energy;
    ghost.gamma = flow_.blocks.front().material.gamma;
  }
  if (in.active() && !in.reflective) {
    // Non-reflecting inflow: the entering air has the specified entropy at the boundary element's (Lagrangian)
    // pressure, ρ_g = ρ_in (p/p_in)^{1/γ}, e_g = p/((γ−1)ρ_g) ... (measured at M 0.5: R = −0.060 with ρ_in, e_in and
    // the prescribed velocity; −0.130 with own velocity only; +0.125 with this ghost only; +0.003 with both).
    if (ghost_density_.empty()) {
      ghost_density_.assign(mesh_.num_elements(), 0.0);
      ghost_energy_.assign(mesh_.num_elements(), 0.0);
    }
    for (const FaceRef& f : in.faces) {
      const Index e = f.element;
      const IdealGas& g = flow_.blocks[gas_block_of_[e] >= 0 ? gas_block_of_[e] : 0].material;
      const double p = g.pressure(elems_.mass[e] / elems_.next.volume[e], elems_.next.energy[e] + elems_.next.energy_lag[e]);
      ghost_density_[e] = in.density * std::pow(p / in.pressure, 1.0 / g.gamma);
      ghost_energy_[e] = g.energy(ghost_density_[e], p);
    }
    ghost.density_of = ghost_density_.data();
    ghost.energy_of = ghost_energy_.data();
    // ... and its momentum enters with the node's own velocity (prescribed tangential part, free normal part):
    // with the prescribed velocity as well, the outgoing wave's u' = −p'/(ρc) was replaced at the face.
    ghost.ux = ghost.uy = ghost.uz = nullptr;
  }
  if (!remapper_->remap(nx.x.data(), nx.y.data(), nx.z.data(), xr_.data(), yr_.data(), zr_.data(), elems_.next,
                        elems_.mass, ghost, nx.vx.data(), nx.vy.data(), nx.vz.data())) {
    failed_element_ = remapper_->failed_element();
    return false;
  }
  for (Index n : fluid) {
    nx.x[n] = xr_[n];
    nx.y[n] = yr_[n];
    nx.z[n] = zr_[n];
  }
  apply_constraints_to_positions();  // the slaves' points re-found at their relaxed positions
  if (!subcycle_ && !constraints_.empty() && solid_held() && !close_tied_gaps_on_held_solid()) return false;
  apply_gas_velocity_constraints(nx);
  remap_report_ = remapper_->finish(nx.vx.data(), nx.vy.data(), nx.vz.data(), elems_.next, elems_.mass, nodes_.mass,
                                    nodes_.inv_mass);
  return true;
}

bool LagrangeSolver::solid_held() {
  if (!solid_held_known_) {
    solid_held_ = true;
    for (std::size_t i = 0; i < node_medium_.size() && solid_held_; ++i)
      if (node_medium_[i] == static_cast<std::uint8_t>(Medium::Solid) && (nodes_.fixed[i] & 7u) != 7u) solid_held_ = false;
    solid_held_known_ = true;
  }
  return solid_held_;
}

// The remap moves the air's momentum onto the tied nodes with a component normal to the solid surface (a gap
// velocity). The slide surface closes it in the next step's velocity phase, but the next level's gas forces, computed
// in between, would read it: eq. (15)'s hourglass viscosity of the air cells on the blade then acts on a normal
// velocity the surface does not have. That error grows with the step (the remap's Courant number): on the coarse
// passage with the blade held at the air's step the pressure ratio read 0.9 % above the same run at a 40 times
// smaller step (the rigid blade's slip wall, which closes its nodes' normal velocity here, 0.1 %). With the solid held
// the closure on the tied nodes alone is exact (the solid takes the reaction), and it comes where the slip walls'
// does: before the remap's kinetic-energy accounting, which returns the kinetic energy it removes to the air as heat.
bool LagrangeSolver::close_tied_gaps_on_held_solid() {
  const std::size_t nn = nodes_.next.x.size();
  held_rx_.assign(nn, 0.0);  // allocated once (assign keeps the capacity)
  held_ry_.assign(nn, 0.0);
  held_rz_.assign(nn, 0.0);
  double work = 0.0;
  return close_tied_gaps(nodes_.next, held_rx_.data(), held_ry_.data(), held_rz_.data(), work);
}

bool LagrangeSolver::close_tied_gaps(NodeState& at, double* rx, double* ry, double* rz, double& work) {
  const double keep = dt_half_;
  dt_half_ = 0.0;  // an impulse: no Coriolis coupling in the mobility
  ConstraintStep step{at, at, nodes_, omega_, 0.0, 0.0, &mobility_};
  bool ok = true;
  for (const auto& c : constraints_) {
    double w = 0.0;
    if (!c->close_tied_gaps(step, rx, ry, rz, w)) {
      failed_constraint_ = c.get();
      ok = false;
      break;
    }
    work += w;
  }
  dt_half_ = keep;
  return ok;
}

void LagrangeSolver::refresh_gas_forces() {
  NodeFields& n = nodes_;
  for (std::size_t i = 0; i < node_medium_.size(); ++i)
    if (node_medium_[i] == static_cast<std::uint8_t>(Medium::Gas)) n.fx[i] = n.fy[i] = n.fz[i] = n.hx[i] = n.hy[i] = n.hz[i] = 0.0;
  compute_gas_forces(false);
}

// Forces of the next level from the gas on its final mesh (eq. 11 with σ = −pI, eq. 15), the inflow/outflow
// pressure on open faces, and the periodic fold: a slave's force joins its master's (rotated back) and the slave
// carries none, so the pair accelerates as one node of mass M'_master + M'_slave.
void LagrangeSolver::compute_gas_forces(bool update_state) {
  NodeFields& n = nodes_;
  NodeState& at = update_state ? n.next : n.cur;
  ElementState& st = update_state ? elems_.next : elems_.cur;
  const GasKernelData gd{mesh_.connectivity.data(), at.x.data(), at.y.data(), at.z.data(), at.x.data(), at.y.data(),
                         at.z.data(), at.vx.data(), at.vy.data(), at.vz.data(), at.vx.data(), at.vy.data(),
                         at.vz.data(), n.fx.data(), n.fy.data(), n.fz.data(), n.hx.data(), n.hy.data(), n.hz.data(),
                         arrays_of(std::as_const(st)), arrays_of(st), elems_.mass.data(), elems_.dt_limit.data()};
  for (const auto& b : flow_.blocks) dispatch_gas_force_block(gd, b);
  // Open boundaries: p_b on the face, ¼ of −p_b A per node (inflow only when non-reflecting: else its velocity is set).
  FlowBoundaries& bc = flow_.boundaries;
  ImpedanceNodes& imp = bc.impedance;
  std::fill(imp.k.begin(), imp.k.end(), 0.0);
  // backflow (outflow, boundary.outflow.backflow = "total_pressure"; inflow_outflow.hpp): on a face with u·n < 0 the
  // load is the entering air's isentropic static pressure p_b = p_exit (T_b/T_0)^(γ/(γ−1)), p_exit its total pressure.
  auto load_faces = [&](const std::vector<FaceRef>& faces, double p_open, bool impedance, bool backflow) {
    for (const FaceRef& f : faces) {
      Index q[4];
      face_nodes(mesh_, f, q);
      double a[3];
      face_area_vector(at.x.data(), at.y.data(), at.z.data(), q, a);
      const Index e = f.element;
      const double area = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      double un = 0.0;  // the face's mean outward normal velocity
      for (int j = 0; j < 4; ++j) un += 0.25 * (at.vx[q[j]] * a[0] + at.vy[q[j]] * a[1] + at.vz[q[j]] * a[2]) / area;
      const double rho = elems_.mass[e] / st.volume[e];
      const int g = gas_block_of_[e] >= 0 ? gas_block_of_[e] : 0;
      const double cs = flow_.blocks[g].material.sound_speed(rho, -st.sxx[e]);
      double p_ref = p_open;
      if (backflow) {
        const double gamma = flow_.blocks[g].material.gamma;
        p_ref *= std::pow(backflow_temperature_ratio(gamma, bc.outflow.backflow_energy, un), gamma / (gamma - 1.0));
      }
      for (int j = 0; j < 4; ++j) {
        n.fx[q[j]] -= 0.25 * p_ref * a[0];
        n.fy[q[j]] -= 0.25 * p_ref * a[1];
        n.fz[q[j]] -= 0.25 * p_ref * a[2];
        olx_[q[j]] -= 0.25 * p_ref * a[0];
        oly_[q[j]] -= 0.25 * p_ref * a[1];
        olz_[q[j]] -= 0.25 * p_ref * a[2];
      }
      // Elements on an open face: the acoustic limit with c + |u·n| (measured: a pressure outlet at M 0.5 was
      // unstable at CFL 0.9 on len/c, stable at 0.5; with this limit stable at CFL 0.9 up to M 0.9).
      if (elems_.dt_limit[e] > 0.0 && cs > 0.0) elems_.dt_limit[e] *= cs / (cs + std::fabs(un));
      if (impedance) {  // the ρc(u − u_ref)·n part: a damper per node, integrated in advance_velocities
        const double zc = rho * cs;
        for (int j = 0; j < 4; ++j) {
          const Index m = bc.periodic.master_of.empty() ? q[j] : bc.periodic.master_of[q[j]];
          if (imp.entry_of[m] >= 0) imp.k[imp.entry_of[m]] += 0.25 * zc * area;
        }
      }
    }
  };
  if (olx_.empty() && (bc.inflow.active() || bc.outflow.active())) {  // the open nodes, once
    olx_.assign(mesh_.num_nodes(), 0.0);
    oly_.assign(mesh_.num_nodes(), 0.0);
    olz_.assign(mesh_.num_nodes(), 0.0);
    std::vector<char> open(mesh_.num_nodes(), 0);
    for (const auto* faces : {&bc.inflow.faces, &bc.outflow.faces})
      for (const FaceRef& f : *faces) {
        Index q[4];
        face_nodes(mesh_, f, q);
        for (Index k : q) open[bc.periodic.master_of.empty() ? k : bc.periodic.master_of[k]] = 1;
      }
    for (Index k = 0; k < mesh_.num_nodes(); ++k)
      if (open[k]) open_nodes_.push_back(k);
  }
  std::fill(olx_.begin(), olx_.end(), 0.0);
  std::fill(oly_.begin(), oly_.end(), 0.0);
  std::fill(olz_.begin(), olz_.end(), 0.0);
  if (bc.inflow.active() && !bc.inflow.reflective) load_faces(bc.inflow.faces, bc.inflow.pressure, true, false);
  if (bc.outflow.active())
    load_faces(bc.outflow.faces, bc.outflow.pressure, !bc.outflow.reflective,
               bc.outflow.backflow == OutflowBackflow::TotalPressure);
  const PeriodicLinks& p = bc.periodic;
  for (std::size_t k = 0; k < p.slave.size(); ++k) {
    const Index m = p.master[k], sl = p.slave[k];
    const double c = p.cos_a[k], sn = p.sin_a[k];
    if (!olx_.empty()) {  // the slave's open load, folded as its force is
      olx_[m] += c * olx_[sl] + sn * oly_[sl];
      oly_[m] += -sn * olx_[sl] + c * oly_[sl];
      olz_[m] += olz_[sl];
      olx_[sl] = oly_[sl] = olz_[sl] = 0.0;
    }
    for (auto [fx, fy, fz] : {std::tuple{&n.fx, &n.fy, &n.fz}, std::tuple{&n.hx, &n.hy, &n.hz}}) {
      (*fx)[m] += c * (*fx)[sl] + sn * (*fy)[sl];
      (*fy)[m] += -sn * (*fx)[sl] + c * (*fy)[sl];
      (*fz)[m] += (*fz)[sl];
      (*fx)[sl] = (*fy)[sl] = (*fz)[sl] = 0.0;
    }
  }
}

void LagrangeSolver::initialize_gas(const std::vector<double>& density, const std::vector<double>& energy,
                                    const std::vector<double>& vx, const std::vector<double>& vy,
                                    const std::vector<double>& vz) {
  if (!remapper_) throw InputError("initialize_gas: the model has no gas blocks");
  const Index nn = mesh_.num_nodes();
  if (density.size() != elems_.mass.size() || energy.size() != elems_.mass.size() || vx.size() != static_cast<std::size_t>(nn) ||
      vy.size() != vx.size() || vz.size() != vx.size())
    throw InputError("initialize_gas: field sizes do not match the mesh");
  for (const auto& b : flow_.blocks)
    for (Index e : b.elements) {
      if (!(density[e] > 0.0) || !(energy[e] > 0.0))
        throw InputError("initial gas state: element " + std::to_string(e) + " has density " +
                         std::to_string(density[e]) + " kg/m^3 and energy " + std::to_string(energy[e]) +
                         " J/kg (both must be positive)");
      elems_.mass[e] = density[e] * elems_.cur.volume[e];
      elems_.cur.energy[e] = elems_.next.energy[e] = energy[e];
      elems_.cur.energy_lag[e] = 0.0;
      elems_.cur.q[e] = 0.0;
      for (int k = 0; k < 12; ++k) elems_.cur.hourglass[12 * static_cast<std::size_t>(e) + k] = 0.0;
    }
  nodes_.cur.vx = vx;
  nodes_.cur.vy = vy;
  nodes_.cur.vz = vz;
  nodes_.next.vx = vx;
  nodes_.next.vy = vy;
  nodes_.next.vz = vz;
  // Initial velocities obey the constraints too (slip walls, inflow, periodic copies).
  apply_gas_velocity_constraints(nodes_.cur);
  nodes_.cur.vx = nodes_.next.vx;
  nodes_.cur.vy = nodes_.next.vy;
  nodes_.cur.vz = nodes_.next.vz;
  std::vector<double> dual(nn, 0.0);
  remapper_->compute_dual_mass(elems_.mass, dual);
  for (Index n : remapper_->fluid_nodes()) {
    const bool slave = flow_.boundaries.is_slave[n] != 0;
    nodes_.mass[n] = slave ? 0.0 : dual[n];
    nodes_.inv_mass[n] = slave ? 0.0 : 1.0 / dual[n];
  }
  for (auto* v : {&nodes_.fx, &nodes_.fy, &nodes_.fz, &nodes_.hx, &nodes_.hy, &nodes_.hz}) std::fill(v->begin(), v->end(), 0.0);
  if (!update_elements(0.0, false))
    throw SimulationError("element " + std::to_string(failed_element_) + " is inverted or degenerate at t = 0");
  // Dampers of the non-reflecting faces: nodes (masters), area-weighted outward normals, reference normal velocity
  // (outflow: the initial one; inflow: the prescribed one).
  ImpedanceNodes& imp = flow_.boundaries.impedance;
  imp = ImpedanceNodes{};
  imp.entry_of.assign(nn, -1);
  const NodeState& c = nodes_.cur;
  const PeriodicLinks& pl = flow_.boundaries.periodic;
  auto add_faces = [&](const std::vector<FaceRef>& faces, const Inflow* inflow) {
    for (const FaceRef& f : faces) {
      Index q[4];
      face_nodes(mesh_, f, q);
      double a[3];  // summed per node and normalised below
      face_area_vector(c.x.data(), c.y.data(), c.z.data(), q, a);
      for (int j = 0; j < 4; ++j) {
        const Index m = pl.master_of.empty() ? q[j] : pl.master_of[q[j]];
        if (m != q[j]) continue;  // a slave's faces load its master through K only (same axial normal)
        if (imp.entry_of[m] < 0) {
          imp.entry_of[m] = static_cast<Index>(imp.nodes.size());
          imp.nodes.push_back(m);
          imp.nx.push_back(0.0);
          imp.ny.push_back(0.0);
          imp.nz.push_back(0.0);
          imp.u_ref.push_back(0.0);
          imp.inflow.push_back(inflow ? 1 : 0);
        }
        const Index k = imp.entry_of[m];
        imp.nx[k] += a[0];
        imp.ny[k] += a[1];
        imp.nz[k] += a[2];
      }
    }
  };
  if (flow_.boundaries.inflow.active() && !flow_.boundaries.inflow.reflective)
    add_faces(flow_.boundaries.inflow.faces, &flow_.boundaries.inflow);
  Outflow& out = flow_.boundaries.outflow;
  if (out.active() && !out.reflective) add_faces(out.faces, nullptr);
  const Inflow& in = flow_.boundaries.inflow;
  for (std::size_t k = 0; k < imp.nodes.size(); ++k) {
    const Index m = imp.nodes[k];
    const double len = std::sqrt(imp.nx[k] * imp.nx[k] + imp.ny[k] * imp.ny[k] + imp.nz[k] * imp.nz[k]);
    imp.nx[k] /= len;
    imp.ny[k] /= len;
    imp.nz[k] /= len;
    const bool inflow = imp.inflow[k] != 0;
    const double ux = inflow ? in.ux[m] : c.vx[m], uy = inflow ? in.uy[m] : c.vy[m], uz = inflow ? in.uz[m] : c.vz[m];
    imp.u_ref[k] = ux * imp.nx[k] + uy * imp.ny[k] + uz * imp.nz[k];
  }
  imp.k.assign(imp.nodes.size(), 0.0);
  // Level-0 pressure from the initial state, then the level-0 forces.
  for (const auto& b : flow_.blocks)
    for (Index e : b.elements)
      elems_.cur.sxx[e] = -b.material.pressure(density[e], energy[e]);
  compute_gas_forces(false);
  if (!reduce_dt_limits())
    throw SimulationError("gas element " + std::to_string(failed_element_) + " is degenerate or has p <= 0 at t = 0");
}

double LagrangeSolver::gas_mass() const {
  double total = 0.0;
  for (const auto& b : flow_.blocks)
    total += deterministic_sum<1>(static_cast<Index>(b.elements.size()), scalar_scratch_,
                                  [&](Index k, std::array<double, 1>& acc) noexcept { acc[0] += elems_.mass[b.elements[k]]; })[0];
  return total;
}

double LagrangeSolver::gas_internal_energy() const {
  double total = 0.0;
  for (const auto& b : flow_.blocks)
    total += deterministic_sum<1>(static_cast<Index>(b.elements.size()), scalar_scratch_,
                                  [&](Index k, std::array<double, 1>& acc) noexcept {
                                    const Index e = b.elements[k];
                                    acc[0] += elems_.mass[e] * elems_.cur.energy[e];
                                  })[0];
  return total;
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

double LagrangeSolver::kinetic_energy(Medium m) const {
  const NodeFields& n = nodes_;
  const std::uint8_t id = static_cast<std::uint8_t>(m);
  return deterministic_sum<1>(n.size(), scalar_scratch_, [&](Index i, std::array<double, 1>& acc) noexcept {
    if (node_medium_[i] == id)
      acc[0] += 0.5 * n.mass[i] * (n.cur.vx[i] * n.cur.vx[i] + n.cur.vy[i] * n.cur.vy[i] + n.cur.vz[i] * n.cur.vz[i]);
  })[0];
}

double LagrangeSolver::kinetic_energy() const {
  const NodeFields& n = nodes_;
  return deterministic_sum<1>(n.size(), scalar_scratch_, [&](Index i, std::array<double, 1>& acc) noexcept {
    acc[0] += 0.5 * n.mass[i] * (n.cur.vx[i] * n.cur.vx[i] + n.cur.vy[i] * n.cur.vy[i] + n.cur.vz[i] * n.cur.vz[i]);
  })[0];
}

}  // namespace tamale
