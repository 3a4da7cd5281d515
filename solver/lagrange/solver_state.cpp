// Restart state of the Lagrange solver (issue 6): the one list of every mutable field advance() reads, saved and
// loaded as named fields (solver/io/restart.hpp), so a continued run is bit-identical to the uninterrupted one.
// Both buffer levels are kept: `next` is fully rewritten by a step as the code stands, but saving it costs a few MB
// and makes the identity independent of that detail. Remapper holds only per-step scratch.
#include <istream>
#include <type_traits>
#include <ostream>

#include "solver/core/state_io.hpp"
#include "solver/lagrange/lagrange_step.hpp"

namespace tamale {

template <class Self, class IO>
void LagrangeSolver::visit_state(Self& s, IO&& io, std::istream* reading) {
  auto& n = s.nodes_;
  auto& e = s.elems_;
  for (auto* level : {&n.cur, &n.next}) {
    const std::string p = level == &n.cur ? "nodes.cur." : "nodes.next.";
    io(p + "x", level->x, false);
    io(p + "y", level->y, false);
    io(p + "z", level->z, false);
    io(p + "vx", level->vx, false);
    io(p + "vy", level->vy, false);
    io(p + "vz", level->vz, false);
  }
  io("nodes.x0", n.x0, false);
  io("nodes.y0", n.y0, false);
  io("nodes.z0", n.z0, false);
  io("nodes.fx", n.fx, false);
  io("nodes.fy", n.fy, false);
  io("nodes.fz", n.fz, false);
  io("nodes.hx", n.hx, false);
  io("nodes.hy", n.hy, false);
  io("nodes.hz", n.hz, false);
  io("nodes.ex", n.ex, false);
  io("nodes.ey", n.ey, false);
  io("nodes.ez", n.ez, false);
  io("nodes.mass", n.mass, false);
  io("nodes.inv_mass", n.inv_mass, false);
  io("nodes.fixed", n.fixed, false);
  for (auto* level : {&e.cur, &e.next}) {
    const std::string p = level == &e.cur ? "elements.cur." : "elements.next.";
    io(p + "sxx", level->sxx, false);
    io(p + "syy", level->syy, false);
    io(p + "szz", level->szz, false);
    io(p + "sxy", level->sxy, false);
    io(p + "syz", level->syz, false);
    io(p + "szx", level->szx, false);
    io(p + "q", level->q, false);
    io(p + "volume", level->volume, false);
    io(p + "hourglass", level->hourglass, false);
    io(p + "energy", level->energy, false);
    io(p + "energy_lag", level->energy_lag, false);
  }
  io("elements.mass", e.mass, false);
  io("elements.dt_limit", e.dt_limit, false);
  io("solver.stable_dt", s.stable_dt_, false);
  io("solver.dt_half", s.dt_half_, false);
  io("solver.work", s.work_, false);
  io("solver.remap_report", s.remap_report_, false);
  io("ale.xref", s.xref_, false);
  io("ale.yref", s.yref_, false);
  io("ale.zref", s.zref_, false);
  io("ale.xr", s.xr_, false);
  io("ale.yr", s.yr_, false);
  io("ale.zr", s.zr_, false);
  io("ale.ghost_density", s.ghost_density_, true);  // allocated at the first step with a non-reflecting inflow
  io("ale.ghost_energy", s.ghost_energy_, true);
  auto& bc = s.flow_.boundaries;
  // The inflow velocity is not state: it is the case's, and a harmonic disturbance sets it from t before each step.
  io("boundary.outflow.pressure", bc.outflow.pressure, false);  // driven by the consistency loop
  io("boundary.impedance.u_ref", bc.impedance.u_ref, false);    // from the initial velocity of the run that started
  io("boundary.impedance.k", bc.impedance.k, false);            // the dampers of the next step
  io("boundary.open_load.x", s.olx_, true);                     // the open faces' load in F^n (work accounting)
  io("boundary.open_load.y", s.oly_, true);
  io("boundary.open_load.z", s.olz_, true);
  // Issue 14: the substep the next step's first kick spans, the stable steps that size it; a subcycled solver writes
  // them. A common-step state may be continued subcycled (a study's relaxed.bin comes from the relaxation, which takes
  // the common step); a subcycled state not with the common step: its solid velocities are staggered on the substep.
  const bool present = reading ? state_io::peek_name(*reading) == "subcycle.dt_sub_prev" : s.subcycle_;
  if (present && reading && !s.subcycle_)
    throw InputError("restart state: written by a subcycled run (time.subcycle = true); its solid velocities lie on "
                     "the substep, which the common step cannot continue: continue it with time.subcycle = true");
  if (present) {
    double dt_sub_prev = s.dt_sub_prev_, dt_solid = s.stable_dt_of_[0], dt_gas = s.stable_dt_of_[1];
    int substeps = s.last_substeps_;
    io("subcycle.dt_sub_prev", dt_sub_prev, false);
    io("subcycle.substeps", substeps, false);
    io("subcycle.stable_dt_solid", dt_solid, false);
    io("subcycle.stable_dt_gas", dt_gas, false);
    if constexpr (!std::is_const_v<Self>) {
      s.dt_sub_prev_ = dt_sub_prev;
      s.last_substeps_ = substeps;
      s.stable_dt_of_[0] = dt_solid;
      s.stable_dt_of_[1] = dt_gas;
    }
    // The remap gap closed after the last air step and its reaction pending (lagrange/subcycle.cpp, step 4). States
    // written before that closure moved there lack it: their next step closes the gap itself.
    const bool gap = reading ? state_io::peek_name(*reading) == "subcycle.gap_closed" : s.gap_closed_;
    if (gap) {
      int closed = s.gap_closed_ ? 1 : 0;
      io("subcycle.gap_closed", closed, false);
      io("subcycle.gap_reaction.x", s.rfx_, false);
      io("subcycle.gap_reaction.y", s.rfy_, false);
      io("subcycle.gap_reaction.z", s.rfz_, false);
      if constexpr (!std::is_const_v<Self>) s.gap_closed_ = closed != 0;
    } else if constexpr (!std::is_const_v<Self>) {
      s.gap_closed_ = false;
    }
  } else if constexpr (!std::is_const_v<Self>) {
    if (reading && s.subcycle_) s.start_subcycling_from_common_step();
  }
  for (std::size_t k = 0; k < s.constraints_.size(); ++k)       // the slide surface's tracked points
    if (std::vector<double>* c = s.constraints_[k]->restart_state())
      io("constraint." + std::to_string(k) + "." + std::string(s.constraints_[k]->name()), *c, true);
}

// A common-step state continued subcycled: the solid's last step was the common one (the first kick spans
// ½(Δt⁻ + h)), the stable step of each medium from the saved per-element limits.
void LagrangeSolver::start_subcycling_from_common_step() {
  dt_sub_prev_ = 0.0;
  last_substeps_ = 1;
  gap_closed_ = false;  // the common step left the remap's gap open: the first subcycled step closes it
  const double saved = stable_dt_;
  reduce_dt_limits();
  stable_dt_ = saved;
}

void LagrangeSolver::save_state(std::ostream& out) const {
  state_io::put(out, "solver.nodes", static_cast<std::int64_t>(nodes_.size()));
  state_io::put(out, "solver.elements", static_cast<std::int64_t>(elems_.mass.size()));
  visit_state(*this, [&](const std::string& name, const auto& field, bool) { state_io::put(out, name, field); });
}

void LagrangeSolver::load_state(std::istream& in) {
  std::int64_t nn = 0, ne = 0;
  state_io::get(in, "solver.nodes", nn);
  state_io::get(in, "solver.elements", ne);
  if (nn != nodes_.size() || ne != static_cast<std::int64_t>(elems_.mass.size()))
    throw InputError("restart state: a solver of " + std::to_string(nn) + " nodes and " + std::to_string(ne) +
                     " elements, this model has " + std::to_string(nodes_.size()) + " and " +
                     std::to_string(elems_.mass.size()));
  visit_state(*this, [&](const std::string& name, auto& field, bool resizable) {
    using T = std::remove_reference_t<decltype(field)>;
    if constexpr (requires { field.data(); })
      state_io::get(in, name, field, resizable);
    else
      state_io::get<T>(in, name, field);
  }, &in);
  for (const auto& c : constraints_) c->restart_loaded();
}

}  // namespace tamale
