// Structural subcycling (issue 14): the steel blade on its own small step inside the air's step.
//
// The steel's stable step (1.4-3e-8 s) is 10-20 times the air's smaller (2-4e-7 s); one common step (the paper's,
// p. 5) marches the air that much too often. Built here: a node partition with the interface on the small step and
// the air's interface load held over the air step (a partitioned explicit-explicit scheme; not the element-split
// mixed-time form of Belytschko, Yen & Mullen, which would recompute the air elements next to the blade, and their
// ALE remap, on every substep).
//
//  - Partition S: every solid node and the nodes the constraints tie to the solid (the slide surface's slaves, the air
//    nodes on the blade). Partition G: every other (air) node.
//  - Step 0: the slaves' normal gap velocity against the blade (what the last ALE remap left) closed on the slaves
//    alone; its reaction R on the blade's nodes is delivered as the force R / Σ_k h_k over the substeps below.
//  - One air step Δt_g = Δt^n, Δt^{n−1/2} given by the caller: G takes eq. (16)-(17) with its level-n forces, its
//    boundary constraints and eq. (18) once, exactly as in the single step.
//  - S takes n = ceil(Δt_g / (CFL_s · Δt_s,stable)) equal substeps h = Δt_g / n. Substep k kicks over
//    h_k = ½(h⁻ + h) (k = 0; h⁻ the previous air step's substep, the common step after a common-step phase or
//    restart state, 0 at a start: a half kick) or h (k > 0):
//      eq. (16)  M' a_k = F_solid(x_k) + H_solid + w_k f_impulse + R / Σh + centripetal (eq. 13) (solid nodes)
//                M' a_k = F_air^n + centripetal                                                (tied nodes)
//      eq. (17)  u_{k+1/2} = u_{k−1/2} + h_k a_k, Coriolis time-centred; clamp; slip walls of the tied nodes
//      eq. (19)  the slide surface's exact normal impulses K λ = −g between slaves and masters, every substep
//      eq. (18)  x_{k+1} = x_k + h u_{k+1/2}; slaves back onto the moved blade; the solid elements updated with h,
//                giving F_solid(x_{k+1}).
//    F_air^n (the air elements' stress, q and hourglass force on a tied node at level n) is held over the air step,
//    on the solid's kick intervals, so that a static load (the gas pressure a prestressed column or a blade carries)
//    stays exactly in balance across the interface. w_k is the impulse weight of the substep's own kick interval
//    (time/impulse.hpp), so the impulse f·T is delivered exactly.
//  - The air's elements are then updated once over [t^n, t^{n+1}] (gas_kernel.hpp) with the tied nodes moved from x^n
//    to their final x^{n+1} and, in the compatible energy update, the velocity ū = Σ_k h_k ū_k / Δt^{n−1/2},
//    ū_k = ½(u_{k−1/2} + u_{k+1/2}) (their mean velocity for constant steps); relaxation, advection and the next
//    level's forces follow as in the single step.
//
// What it conserves (to round-off, whatever n, and n may change from step to step):
//  - energy: the work the air does on the tied nodes over the substeps, Σ_k h_k F_air^n · ū_k, is exactly what
//    the air's elements lose, Δt^{n−1/2} F_air^n · ū (gas_kernel.hpp), and the slide surface's impulses pass it to
//    the blade on every substep (their only loss the gap-closing λ·g/2 of slide_surface.hpp, reported as before): the
//    coupled energy balance stays closed (the history's energy_balance);
//  - momentum: the slide surface's normal impulses are equal and opposite on every substep. The air's internal
//    forces act on the tied nodes over Σ_k h_k = Δt_g − ½(h − h⁻), on the others over Δt^{n−1/2}: equal for constant
//    steps, and over a run both sums telescope to the time marched (to ½Δt_g at the ends), as the staggered
//    velocities' own half-step offset.
// What it does not keep: the held force lags the interface motion by about ½Δt_g (first order in the air's step);
// the error is of relative size ω Δt_g · (added mass / blade mass), far below the air's damping for blade modes
// (ω Δt_g ~ 1e-3); measured against the single step on the column and the passage (tests/solver/fsi/subcycle_test.cpp).
// In through-flow the air's ALE step (relaxation back to the reference, remap) now comes once per air step, and the
// normal velocity it leaves at the slaves (the air's momentum the remap moved onto them) is larger. It is closed at the
// start of the next air step on the slaves alone, and the blade takes the equal and opposite reaction spread evenly
// over that step's kicks (step 0 below): normal momentum is exchanged exactly over the air step without striking the
// blade once per air step. Struck on the first substep (as built first), the blade's high modes rang: on the coarse
// passage, 2 ms without impulse from the relaxed state, its hourglass work was 26 times the common step's and the
// interface work drifted by 3.8e-3 J; spread, 2.0 times and 4.0e-4 J (common step: 1.2e-4 J). Throwing the reaction
// away instead (closing on the air's side alone) was tried and moved the tip response 3-34 % from the single step.
// Left: the slide loss itself (the kinetic energy the closing takes out of the air), 90 % of it at the slaves on the
// blade's trailing-edge corner line, where the averaged normal lies across the flow leaving the blade. It grows with
// the air step (coarse passage: 385 W subcycled, 61 W for the held blade on the air's own step, 1.3 W on the common
// step) and moves the subcycled passage's pressure ratio by +0.8 % and the blade's steady tip deflection by +1.5 %.
#include <algorithm>
#include <utility>
#include <cmath>
#include <limits>
#include <string>

#include "solver/boundary/rotating_frame.hpp"
#include "solver/core/error.hpp"
#include "solver/core/parallel.hpp"
#include "solver/lagrange/gas_kernel.hpp"
#include "solver/lagrange/lagrange_step.hpp"
#include "solver/lagrange/position_update.hpp"
#include "solver/lagrange/solid_kernel.hpp"
#include "solver/mesh/face_geometry.hpp"

namespace tamale {

namespace {

// The solid elements' state fields (the solid kernel reads and writes these; energy fields are the gas's).
void copy_solid_state(const ElementState& from, ElementState& to, const std::vector<Index>& elements) {
  for (Index e : elements) {
    to.sxx[e] = from.sxx[e];
    to.syy[e] = from.syy[e];
    to.szz[e] = from.szz[e];
    to.sxy[e] = from.sxy[e];
    to.syz[e] = from.syz[e];
    to.szx[e] = from.szx[e];
    to.q[e] = from.q[e];
    to.volume[e] = from.volume[e];
    std::copy_n(from.hourglass.begin() + 12 * static_cast<std::ptrdiff_t>(e), 12,
                to.hourglass.begin() + 12 * static_cast<std::ptrdiff_t>(e));
  }
}

}  // namespace

void LagrangeSolver::set_subcycling(bool on, double solid_cfl) {
  subcycle_ = false;
  last_substeps_ = 1;
  dt_sub_prev_ = 0.0;
  gap_closed_ = false;
  if (!on || !has_medium_[0] || !has_medium_[1] || !remapper_) return;  // one medium: nothing to subcycle
  if (!(solid_cfl > 0.0)) throw InputError("subcycling: the solid's CFL factor must be positive");
  const Index nn = nodes_.size();
  std::vector<Index> tied;
  for (const auto& c : constraints_) {
    const std::vector<Index>* t = c->tied_nodes();
    if (!t)
      throw InputError("subcycling: the constraint '" + std::string(c->name()) + "' does not name the nodes it ties");
    tied.insert(tied.end(), t->begin(), t->end());
  }
  std::sort(tied.begin(), tied.end());
  tied.erase(std::unique(tied.begin(), tied.end()), tied.end());
  // A tied node moves on the solid's substeps: it must not also be a periodic image, an inflow node or on an open
  // face (those are set once per air step).
  const FlowBoundaries& bc = flow_.boundaries;
  std::vector<char> air_step_only(nn, 0);
  for (Index k : bc.periodic.master) air_step_only[k] = 1;
  for (Index k : bc.periodic.slave) air_step_only[k] = 1;
  for (Index k : bc.inflow.nodes) air_step_only[k] = 1;
  for (Index k : bc.impedance.nodes) air_step_only[k] = 1;
  for (const auto* faces : {&bc.inflow.faces, &bc.outflow.faces})
    for (const FaceRef& f : *faces) {
      Index q[4];
      face_nodes(mesh_, f, q);
      for (Index k : q) air_step_only[k] = 1;
    }
  for (Index k : tied) {
    if (node_medium_[k] != static_cast<std::uint8_t>(Medium::Gas))
      throw InputError("subcycling: node " + std::to_string(k) + " is tied to the solid but is not a gas node");
    if (air_step_only[k])
      throw InputError("subcycling: node " + std::to_string(k) +
                       " is tied to the solid and also on a periodic, inflow or outflow boundary (time.subcycle = "
                       "false runs this model)");
  }
  tied_ = std::move(tied);
  in_part_.assign(nn, 0);
  tied_slot_.assign(nn, -1);
  for (Index i = 0; i < nn; ++i)
    if (node_medium_[i] == static_cast<std::uint8_t>(Medium::Solid)) in_part_[i] = 1;
  for (std::size_t t = 0; t < tied_.size(); ++t) {
    in_part_[tied_[t]] = 1;
    tied_slot_[tied_[t]] = static_cast<Index>(t);
  }
  part_nodes_.clear();
  for (Index i = 0; i < nn; ++i)
    if (in_part_[i]) part_nodes_.push_back(i);
  solid_elements_.clear();
  for (const auto& b : blocks_) solid_elements_.insert(solid_elements_.end(), b.elements.begin(), b.elements.end());
  tied_slip_ = bc.slip.restricted_to(tied_);
  const std::size_t nt = tied_.size();
  for (auto* v : {&tfx_, &tfy_, &tfz_, &thx_, &thy_, &thz_, &tx0_, &ty0_, &tz0_, &tux_, &tuy_, &tuz_, &tvx_, &tvy_, &tvz_})
    v->assign(nt, 0.0);
  const std::size_t np = part_nodes_.size();
  for (auto* v : {&bkx_, &bky_, &bkz_, &bkvx_, &bkvy_, &bkvz_}) v->assign(np, 0.0);
  bk_elems_.assign(20 * solid_elements_.size(), 0.0);
  for (auto* v : {&rfx_, &rfy_, &rfz_}) v->assign(nn, 0.0);
  solid_cfl_ = solid_cfl;
  subcycle_ = true;
}

bool LagrangeSolver::reduce_solid_dt_limits() {
  double dt_solid = std::numeric_limits<double>::infinity();
  Index bad = std::numeric_limits<Index>::max();
  const Index ns = static_cast<Index>(solid_elements_.size());
  const Index* el = solid_elements_.data();
  const double* lim = elems_.dt_limit.data();
#pragma omp parallel for reduction(min : dt_solid, bad) schedule(static) if (ns >= parallel_min_items())
  for (Index k = 0; k < ns; ++k) {
    const Index e = el[k];
    if (lim[e] < 0.0)
      bad = std::min(bad, e);
    else
      dt_solid = std::min(dt_solid, lim[e]);
  }
  if (bad != std::numeric_limits<Index>::max()) {
    failed_element_ = bad;
    return false;
  }
  stable_dt_of_[0] = dt_solid;
  return true;
}

// Eq. (18) for the air step on partition G (every node not in the solid's partition), with the work of every force
// as in advance_positions(); the solid's works start at zero (the substeps add theirs). G's forces are cleared.
void LagrangeSolver::advance_gas_positions(double dt_half, double dt, double load) {
  NodeFields& n = nodes_;
  const double omega = omega_;
  const double open_work = open_nodes_.empty() ? 0.0 : open_boundary_work(dt_half);  // before the forces are cleared
  const std::uint8_t* part = in_part_.data();
  const auto w = deterministic_sum<12>(n.size(), reduction_scratch_, [&](Index i, std::array<double, 12>& acc) noexcept {
    if (part[i]) return;
    advance_node_position_eq18(n, i, omega, dt_half, dt, load, acc.data());
  });
  work_of_[0] = StepWork{};
  work_of_[1] = {w[0], w[1], w[2], w[3], w[4], 0.0, open_work};
  // Nodes stay on curved walls; periodic slaves sit exactly on their master's image (tied nodes: rewritten by the
  // substeps).
  flow_.boundaries.slip.apply_position(n.next.x.data(), n.next.y.data());
  flow_.boundaries.periodic.place_slaves(n.next.x.data(), n.next.y.data(), n.next.z.data());
}

// One substep of partition S: eqs. (16)-(17) with the kick h_kick, the clamp and the tied nodes' walls, the slide
// surface (eq. 19), eq. (18) with h and the work of every force, the tied nodes back on their walls and the blade,
// the solid elements from `in` to `out` (and F_solid of the new level), the tied wall velocities turned; then the
// new level becomes S's current one. ke: the kinetic energy of S per medium after the substep.
bool LagrangeSolver::solid_substep(double h_kick, double h, double load, const ElementState* in,
                                   ElementState* out, double (&ke)[2]) {
  NodeFields& n = nodes_;
  dt_half_ = h_kick;  // the mobility's Coriolis coupling ωΔt (slide surface)
  const double omega = omega_;
  const Index np = static_cast<Index>(part_nodes_.size());
  const Index* pn = part_nodes_.data();
  const Index* slot = tied_slot_.data();
  // Eq. (16): the solid's forces of this substep's level and the load; the tied nodes' held air force.
  auto force = [&](Index i, double (&f)[3]) noexcept {
    const Index t = slot[i];
    if (t < 0) {
      f[0] = n.fx[i] + n.hx[i] + load * n.ex[i] + reaction_rate_ * rfx_[i];
      f[1] = n.fy[i] + n.hy[i] + load * n.ey[i] + reaction_rate_ * rfy_[i];
      f[2] = n.fz[i] + n.hz[i] + load * n.ez[i] + reaction_rate_ * rfz_[i];
    } else {
      f[0] = tfx_[t] + thx_[t];
      f[1] = tfy_[t] + thy_[t];
      f[2] = tfz_[t] + thz_[t];
    }
  };
  parallel_for(np, [&](Index k) noexcept {
    const Index i = pn[k];
    const double inv_m = n.inv_mass[i];
    double f[3], bx, by;
    force(i, f);
    centripetal_acceleration(omega, n.cur.x[i], n.cur.y[i], bx, by);
    const double ax = f[0] * inv_m + bx, ay = f[1] * inv_m + by, az = f[2] * inv_m;
    double vx = n.cur.vx[i], vy = n.cur.vy[i];
    advance_velocity_with_coriolis(omega, h_kick, ax, ay, vx, vy);  // eq. (17), Coriolis time-centred (eq. 13)
    n.next.vx[i] = vx;
    n.next.vy[i] = vy;
    n.next.vz[i] = n.cur.vz[i] + h_kick * az;
  });
  if (omega != 0.0 && !tied_slip_.empty())  // tied nodes on the hub: the Coriolis solve with the wall (slip_wall.hpp)
    tied_slip_.advance_velocity_in_rotating_frame(
        omega, h_kick, n.cur.x.data(), n.cur.y.data(),
        [&](Index i, double (&a)[3]) noexcept {
          double f[3], bx, by;
          force(i, f);
          centripetal_acceleration(omega, n.cur.x[i], n.cur.y[i], bx, by);
          a[0] = f[0] * n.inv_mass[i] + bx;
          a[1] = f[1] * n.inv_mass[i] + by;
          a[2] = f[2] * n.inv_mass[i];
        },
        n.cur.vx.data(), n.cur.vy.data(), n.cur.vz.data(), n.next.vx.data(), n.next.vy.data(), n.next.vz.data());
  // Velocity constraints: the clamp, the tied nodes' walls, then the slide surface (eq. 19).
  for (Index i : constrained_nodes_) {
    if (i < 0) break;
    if (!in_part_[i]) continue;
    const std::uint8_t f = n.fixed[i];
    if (f & 1u) n.next.vx[i] = 0.0;
    if (f & 2u) n.next.vy[i] = 0.0;
    if (f & 4u) n.next.vz[i] = 0.0;
  }
  tied_slip_.apply_velocity(n.cur.x.data(), n.cur.y.data(), n.next.vx.data(), n.next.vy.data(), n.next.vz.data());
  if (!apply_constraints_to_velocities()) return false;
  // Eq. (18) and the work of each force over the substep (advance_positions' sums, on S); the tied nodes gather
  // Σ h_k ū_k for the air's energy update.
  const std::uint8_t* medium = node_medium_.data();
  const auto w = deterministic_sum<12>(np, sub_scratch_, [&](Index k, std::array<double, 12>& all) noexcept {
    const Index i = pn[k];
    const Index t = slot[i];
    const double ux = n.next.vx[i], uy = n.next.vy[i], uz = n.next.vz[i];
    const double mx = 0.5 * (n.cur.vx[i] + ux), my = 0.5 * (n.cur.vy[i] + uy), mz = 0.5 * (n.cur.vz[i] + uz);
    double bx, by;
    centripetal_acceleration(omega, n.cur.x[i], n.cur.y[i], bx, by);
    double* acc = all.data() + 6 * medium[i];
    acc[0] += 0.5 * n.mass[i] * (ux * ux + uy * uy + uz * uz);
    if (t < 0) {
      acc[1] += h_kick * (n.fx[i] * mx + n.fy[i] * my + n.fz[i] * mz);
      acc[2] += h_kick * (n.hx[i] * mx + n.hy[i] * my + n.hz[i] * mz);
      acc[3] += h_kick * load * (n.ex[i] * mx + n.ey[i] * my + n.ez[i] * mz);
      acc[5] += h_kick * reaction_rate_ * (rfx_[i] * mx + rfy_[i] * my + rfz_[i] * mz);
      n.fx[i] = n.fy[i] = n.fz[i] = 0.0;
      n.hx[i] = n.hy[i] = n.hz[i] = 0.0;
    } else {
      acc[1] += h_kick * (tfx_[t] * mx + tfy_[t] * my + tfz_[t] * mz);
      acc[2] += h_kick * (thx_[t] * mx + thy_[t] * my + thz_[t] * mz);
      tux_[t] += h_kick * mx;
      tuy_[t] += h_kick * my;
      tuz_[t] += h_kick * mz;
    }
    acc[4] += h_kick * n.mass[i] * (bx * mx + by * my);
    n.next.x[i] = n.cur.x[i] + h * ux;
    n.next.y[i] = n.cur.y[i] + h * uy;
    n.next.z[i] = n.cur.z[i] + h * uz;
  });
  for (int m = 0; m < 2; ++m) {
    StepWork& sw = work_of_[m];
    ke[m] = w[6 * m];
    sw.stress += w[6 * m + 1];
    sw.hourglass += w[6 * m + 2];
    sw.external += w[6 * m + 3];
    sw.body += w[6 * m + 4];
    sw.constraint += w[6 * m + 5];  // the remap gap's reaction on the solid (advance_subcycled, step 0)
    for (const auto& c : constraints_) sw.constraint += c->last_work(static_cast<Medium>(m));
  }
  // Position constraints: tied nodes on the hub cylinder, then every slave back onto the moved blade.
  tied_slip_.apply_position(n.next.x.data(), n.next.y.data());
  apply_constraints_to_positions();
  // The solid elements over the substep: state at the new level and its forces (eqs. 1-11, 14-15).
  const SolidKernelData d{mesh_.connectivity.data(),
                          n.cur.x.data(), n.cur.y.data(), n.cur.z.data(),
                          n.next.x.data(), n.next.y.data(), n.next.z.data(),
                          n.next.vx.data(), n.next.vy.data(), n.next.vz.data(),
                          n.fx.data(), n.fy.data(), n.fz.data(), n.hx.data(), n.hy.data(), n.hz.data(),
                          arrays_of(*in), arrays_of(*out), elems_.mass.data(), elems_.dt_limit.data()};
  for (const auto& b : blocks_) dispatch_solid_block<true>(d, b, h);
  if (!reduce_solid_dt_limits()) return false;
  // Tied nodes sliding on the hub: velocities turned with the node (turn_wall_velocities, after the work sums).
  tied_slip_.apply_velocity_turn(n.cur.x.data(), n.cur.y.data(), n.next.x.data(), n.next.y.data(), n.next.vx.data(),
                                 n.next.vy.data());
  parallel_for(np, [&](Index k) noexcept {
    const Index i = pn[k];
    n.cur.x[i] = n.next.x[i];
    n.cur.y[i] = n.next.y[i];
    n.cur.z[i] = n.next.z[i];
    n.cur.vx[i] = n.next.vx[i];
    n.cur.vy[i] = n.next.vy[i];
    n.cur.vz[i] = n.next.vz[i];
  });
  return true;
}

bool LagrangeSolver::advance_subcycled(double dt_half, double dt, double load, const SubstepLoad* substep_load) {
  failed_constraint_ = nullptr;
  NodeFields& n = nodes_;
  // The substep: n equal steps within the air's, each within the solid's stable step at t^n times its CFL factor.
  const double limit = solid_cfl_ * stable_dt_of_[0];
  // A held blade (every solid node clamped, the in-flow study's steady phase) cannot move: one substep.
  bool held = true;
  for (Index i : part_nodes_)
    if (tied_slot_[i] < 0 && nodes_.fixed[i] != 7) {
      held = false;
      break;
    }
  int ns = 1;
  if (!held && std::isfinite(limit) && limit > 0.0 && dt > limit)
    ns = static_cast<int>(std::min(std::ceil(dt / limit), 1e6));
  const double h = dt / ns;
  const double dt_prev = 2.0 * dt_half - dt;  // the caller's previous air step (0: a start, the half kick)
  // The solid's previous step: the last substep, or, with none yet (dt_sub_prev_ 0: after a common-step phase or a
  // common-step restart state), that common step itself; 0 at a start (the half kick).
  const double h_prev = dt_prev > 1e-9 * dt ? (dt_sub_prev_ > 0.0 ? dt_sub_prev_ : dt_prev) : 0.0;
  const double h_first = 0.5 * (h_prev + h);
  const Index np = static_cast<Index>(part_nodes_.size());
  const std::size_t nt = tied_.size();
  // Level n of S kept, so that a failed step leaves the state at t^n in `cur` (as the single step does).
  for (Index k = 0; k < np; ++k) {
    const Index i = part_nodes_[k];
    bkx_[k] = n.cur.x[i];
    bky_[k] = n.cur.y[i];
    bkz_[k] = n.cur.z[i];
    bkvx_[k] = n.cur.vx[i];
    bkvy_[k] = n.cur.vy[i];
    bkvz_[k] = n.cur.vz[i];
  }
  {
    const ElementState& c = elems_.cur;
    for (std::size_t k = 0; k < solid_elements_.size(); ++k) {
      const Index e = solid_elements_[k];
      double* b = &bk_elems_[20 * k];
      b[0] = c.sxx[e], b[1] = c.syy[e], b[2] = c.szz[e], b[3] = c.sxy[e], b[4] = c.syz[e], b[5] = c.szx[e];
      b[6] = c.q[e], b[7] = c.volume[e];
      std::copy_n(c.hourglass.begin() + 12 * static_cast<std::ptrdiff_t>(e), 12, b + 8);
    }
  }
  auto fail = [&] {
    for (Index k = 0; k < np; ++k) {
      const Index i = part_nodes_[k];
      n.cur.x[i] = bkx_[k];
      n.cur.y[i] = bky_[k];
      n.cur.z[i] = bkz_[k];
      n.cur.vx[i] = bkvx_[k];
      n.cur.vy[i] = bkvy_[k];
      n.cur.vz[i] = bkvz_[k];
    }
    ElementState& c = elems_.cur;
    for (std::size_t k = 0; k < solid_elements_.size(); ++k) {
      const Index e = solid_elements_[k];
      const double* b = &bk_elems_[20 * k];
      c.sxx[e] = b[0], c.syy[e] = b[1], c.szz[e] = b[2], c.sxy[e] = b[3], c.syz[e] = b[4], c.szx[e] = b[5];
      c.q[e] = b[6], c.volume[e] = b[7];
      std::copy_n(b + 8, 12, c.hourglass.begin() + 12 * static_cast<std::ptrdiff_t>(e));
    }
    dt_half_ = dt_half;
    gap_closed_ = false;  // the stopped run's state at t^n: its gap (closed or not) is closed again if continued
    return false;
  };

  // 0. The normal gap velocity the last air step's ALE remap left between the tied nodes and the solid, closed on the
  //    tied nodes alone (the solid held): the air's momentum normal to the surface, which the remap moved onto the
  //    tied nodes, is taken off them at once. The solid takes the equal and opposite reaction as a force spread
  //    evenly over this air step's kicks (rate 1/Σ h_kick), so that normal momentum is exchanged exactly over the step
  //    but the solid is not struck once per air step: a blow on the first substep, an impulse every 3-40 solid steps,
  //    rang the blade's high modes (their kinetic energy 100 times the common step's on the coarse passage) and moved
  //    the passage's pressure ratio by 1 %.
  //    The last air step closed it after its remap, before the level-n gas forces (step 4 below), so that eq. (15)'s
  //    hourglass viscosity of the cells on the blade does not read it (lagrange_step.cpp,
  //    close_tied_gaps_on_held_solid, says what the error was); its reaction waits in rf* (its work was that
  //    step's). After a common step (a phase change or a common-step restart state) it is closed here and
  //    the level-n gas forces recomputed from the closed velocities: the same forces, one gas-force pass more.
  double gap_work = 0.0;  // booked in this step (the closure after the last remap booked its own there)
  if (!gap_closed_) {
    for (Index i : part_nodes_) rfx_[i] = rfy_[i] = rfz_[i] = 0.0;
    if (!close_tied_gaps(n.cur, rfx_.data(), rfy_.data(), rfz_.data(), gap_work)) return fail();
    refresh_gas_forces();
  }
  reaction_rate_ = 1.0 / (h_first + (ns - 1) * h);

  // 1. Partition G over the air step: eqs. (16)-(17) (the whole model's kick: S's velocities are rewritten by its
  //    substeps), the clamp and the gas boundaries, eq. (18) on G.
  dt_half_ = dt_half;
  advance_velocities(dt_half, load);
  apply_velocity_constraints();
  for (std::size_t t = 0; t < nt; ++t) {  // the air's level-n force on the tied nodes, held over the substeps
    const Index i = tied_[t];
    tfx_[t] = n.fx[i], tfy_[t] = n.fy[i], tfz_[t] = n.fz[i];
    thx_[t] = n.hx[i], thy_[t] = n.hy[i], thz_[t] = n.hz[i];
    n.fx[i] = n.fy[i] = n.fz[i] = n.hx[i] = n.hy[i] = n.hz[i] = 0.0;
    tx0_[t] = n.cur.x[i], ty0_[t] = n.cur.y[i], tz0_[t] = n.cur.z[i];
    tux_[t] = tuy_[t] = tuz_[t] = 0.0;
  }
  advance_gas_positions(dt_half, dt, load);
  work_of_[1].constraint += gap_work;
  const double ke_gas_g = work_of_[1].kinetic;

  // 2. Partition S: ns substeps. The solid elements alternate between the two levels and end in `next`.
  ElementState* a = &elems_.cur;
  ElementState* b = &elems_.next;
  ElementState* from = a;
  if (ns % 2 == 0) {
    copy_solid_state(*a, *b, solid_elements_);
    from = b;
  }
  double ke[2] = {0.0, 0.0};
  for (int k = 0; k < ns; ++k) {
    const double h_kick = k == 0 ? h_first : h;
    const double w = substep_load && *substep_load ? (*substep_load)(k * h, k == 0 ? h_prev : h, h) : load;
    ElementState* to = from == a ? b : a;
    if (!solid_substep(h_kick, h, w, from, to, ke)) return fail();
    from = to;
  }
  last_substeps_ = ns;
  dt_sub_prev_ = h;
  dt_half_ = dt_half;
  work_of_[0].kinetic = ke[0];
  work_of_[1].kinetic = ke_gas_g + ke[1];
  {
    const StepWork& s = work_of_[0];
    const StepWork& g = work_of_[1];
    work_ = {s.kinetic + g.kinetic, s.stress + g.stress, s.hourglass + g.hourglass, s.external + g.external,
             s.body + g.body, s.constraint + g.constraint, g.open};
  }

  // 3. The air's elements over [t^n, t^{n+1}]: tied nodes from x^n to their end positions with their mean velocity
  //    in the compatible energy update (Σ h_k ū_k / Σ h_k; its work Δt^{n−1/2} F·ū is what the substeps gave them).
  const double inv_sum = 1.0 / dt_half;
  for (std::size_t t = 0; t < nt; ++t) {
    const Index i = tied_[t];
    tvx_[t] = n.next.vx[i], tvy_[t] = n.next.vy[i], tvz_[t] = n.next.vz[i];
    n.cur.x[i] = tx0_[t], n.cur.y[i] = ty0_[t], n.cur.z[i] = tz0_[t];
    n.cur.vx[i] = n.next.vx[i] = tux_[t] * inv_sum;
    n.cur.vy[i] = n.next.vy[i] = tuy_[t] * inv_sum;
    n.cur.vz[i] = n.next.vz[i] = tuz_[t] * inv_sum;
  }
  {
    const NodeState& at_n = n.cur;
    const NodeState& at_n1 = n.next;
    const GasKernelData gd{mesh_.connectivity.data(), at_n.x.data(), at_n.y.data(), at_n.z.data(),
                           at_n1.x.data(), at_n1.y.data(), at_n1.z.data(), at_n.vx.data(), at_n.vy.data(),
                           at_n.vz.data(), at_n1.vx.data(), at_n1.vy.data(), at_n1.vz.data(), n.fx.data(),
                           n.fy.data(), n.fz.data(), n.hx.data(), n.hy.data(), n.hz.data(),
                           arrays_of(std::as_const(elems_.cur)), arrays_of(elems_.next), elems_.mass.data(),
                           elems_.dt_limit.data()};
    for (const auto& gb : flow_.blocks) dispatch_gas_lagrange_block(gd, gb, dt_half, dt);
  }
  if (!reduce_dt_limits()) return fail();  // an air element inverted or emptied (as update_elements reports it)
  turn_wall_velocities();  // the air's wall nodes; the tied ones were turned on every substep:
  for (std::size_t t = 0; t < nt; ++t) {
    const Index i = tied_[t];
    n.next.vx[i] = tvx_[t], n.next.vy[i] = tvy_[t], n.next.vz[i] = tvz_[t];
  }
  if (flow_.ale.enabled && !advance_ale()) return fail();
  // 4. The gap this remap left at the tied nodes, closed before the next level's gas forces (step 0 of the next step
  //    takes its reaction; with a Lagrangian gas there is none beyond round-off, and the closure is as cheap).
  //    Its work (the kinetic energy it takes out) is this step's, as the state written after the step is closed.
  for (Index i : part_nodes_) rfx_[i] = rfy_[i] = rfz_[i] = 0.0;
  double closed_work = 0.0;
  if (!close_tied_gaps(n.next, rfx_.data(), rfy_.data(), rfz_.data(), closed_work)) return fail();
  work_of_[1].constraint += closed_work;
  work_.constraint += closed_work;
  gap_closed_ = true;
  compute_gas_forces(true);
  if (!reduce_dt_limits()) return fail();
  std::swap(nodes_.cur, nodes_.next);
  std::swap(elems_.cur, elems_.next);
  return true;
}

}  // namespace tamale
