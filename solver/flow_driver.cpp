// FlowStudy: a gas run on a box (verification cases) or an annular sector of one blade passage, run-directory output
// (docs/run-directory.md).
#include "solver/flow_driver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string_view>

#include <Eigen/Dense>

#include "solver/boundary/rotating_frame.hpp"
#include "solver/core/error.hpp"
#include "solver/core/log.hpp"
#include "solver/mesh/face_geometry.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/flow_outputs.hpp"
#include "solver/io/line_probe.hpp"
#include "solver/io/restart.hpp"
#include "solver/time/every.hpp"
#include "solver/io/vtu_io.hpp"
#include "solver/mesh/fluid_generators.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/mesh/passage_generator.hpp"  // passage (issue 6)
#include "solver/mesh/column_generator.hpp"   // column (issue 11)
#include "solver/fsi/slide_surface.hpp"
#include "solver/time/dynamic_relaxation.hpp"
#include "solver/time/impulse.hpp"
#include "solver/time/time_step.hpp"
#include "tamale_version.hpp"

namespace tamale {

namespace fs = std::filesystem;

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

// Piecewise-linear interpolation of (xs, ys) at x, constant beyond the ends.
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  const double w = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return (1 - w) * ys[i - 1] + w * ys[i];
}

// Outward unit normal per node of a face set: the normalised sum of the areas of its faces around the node.
void face_set_normals(const HexMesh& m, const std::vector<FaceRef>& faces, std::vector<double>& nx, std::vector<double>& ny,
                      std::vector<double>& nz) {
  nx.assign(m.num_nodes(), 0.0);
  ny.assign(m.num_nodes(), 0.0);
  nz.assign(m.num_nodes(), 0.0);
  for (const FaceRef& f : faces) {
    Index q[4];
    face_nodes(m, f, q);
    double a[3];
    face_area_vector(m.x.data(), m.y.data(), m.z.data(), q, a);
    for (int j = 0; j < 4; ++j) {
      nx[q[j]] += a[0];
      ny[q[j]] += a[1];
      nz[q[j]] += a[2];
    }
  }
  for (Index i = 0; i < m.num_nodes(); ++i) {
    const double len = std::sqrt(nx[i] * nx[i] + ny[i] * ny[i] + nz[i] * nz[i]);
    if (len > 0) {
      nx[i] /= len;
      ny[i] /= len;
      nz[i] /= len;
    }
  }
}

}  // namespace

FlowStudy::FlowStudy(StudyConfig study, FlowConfig flow, RunProvenance provenance, bool quiet)
    : study_(std::move(study)), flow_(std::move(flow)), provenance_(std::move(provenance)), quiet_(quiet) {
  const FlowConfig& f = flow_;
  const bool passage = f.mesh_kind == "passage";  // passage (issue 6): radii and blade count of [blade] and [rotor]
  if (passage) {
    flow_.hub_radius = study_.blade.hub_radius;
    flow_.tip_radius = study_.blade.tip_radius;
    flow_.blades = study_.rotor.blades;
  }
  const bool annulus = f.mesh_kind == "annulus" || passage;
  AnnularSectorSpec sector;
  sector.blades = f.blades;
  const bool column = f.mesh_kind == "column";
  coupled_ = f.fsi;
  // passage (issue 6): the air around the blade, rigid (air only) or elastic (issue 11: blade and air); the column
  // (issue 11): the elastic column radiating into a duct.
  mesh_ = build_flow_mesh(study_, flow_);
  if (passage && !coupled_) mesh_ = extract_block(mesh_, "air");
  if (annulus) sector_count_ = f.blades;
  if (!coupled_) mesh_.block_names = {"air"};
  FlowSetup setup;
  GasBlock b;
  b.name = "air";
  b.material = {f.gamma, f.gas_constant};
  b.q_linear = f.q_linear;
  b.q_quadratic = f.q_quadratic;
  b.hourglass_q = f.hourglass_q;
  b.hourglass_orthogonal = f.hourglass_orthogonal;
  const int air_block = static_cast<int>(std::find(mesh_.block_names.begin(), mesh_.block_names.end(), "air") -
                                         mesh_.block_names.begin());
  for (Index e = 0; e < mesh_.num_elements(); ++e)
    if (mesh_.block[e] == air_block) b.elements.push_back(e);
  setup.blocks.push_back(std::move(b));
  setup.ale = {f.ale, f.relax, f.ke_to_internal, f.second_order};
  FlowBoundaries& bc = setup.boundaries;
  for (const auto& side : f.slip) {
    const int axis = side[0] - 'x';
    for (Index n : mesh_.node_set(side)) bc.slip.add_plane(n, axis == 0, axis == 1, axis == 2);
  }
  if (annulus) {  // slip hub and tip (paper p. 5), nodes kept on their cylinders
    if (f.slip_hub)
      for (Index n : mesh_.node_set("hub")) bc.slip.add_cylinder(n, f.hub_radius);
    if (f.slip_tip)
      for (Index n : mesh_.node_set("tip")) bc.slip.add_cylinder(n, f.tip_radius);
    if (f.slip_inflow_plane)
      for (Index n : mesh_.node_set("inflow")) bc.slip.add_plane(n, 0, 0, 1);
    if (f.slip_outflow_plane)
      for (Index n : mesh_.node_set("outflow")) bc.slip.add_plane(n, 0, 0, 1);
  }
  if (column) {  // slip side walls; the far end a slip wall, or open (non-reflecting outflow at the initial pressure)
    for (const char* side : {"air_ymin", "air_ymax", "air_zmin", "air_zmax"}) {
      const int axis = side[4] - 'x';
      for (Index n : mesh_.node_set(side)) bc.slip.add_plane(n, axis == 0, axis == 1, axis == 2);
    }
    if (f.column.far_end == "wall")
      for (Index n : mesh_.node_set("far_end")) bc.slip.add_plane(n, 1, 0, 0);
  }
  if (passage && coupled_) {  // the air on the blade's tip edge follows the blade, not the casing (p. 6)
    for (Index n : mesh_.node_set("air_blade_tip")) bc.slip.remove(n);
  }
  if (passage && !coupled_) {  // passage (issue 6): the rigid blade is a slip wall, one plane per node (normal averaged over its faces)
    std::vector<double> wx, wy, wz;
    face_set_normals(mesh_, mesh_.face_sets.at("air_blade"), wx, wy, wz);
    for (Index n : mesh_.node_set("air_blade")) bc.slip.add_plane(n, wx[n], wy[n], wz[n]);
  }
  std::vector<PeriodicSpec> specs;
  if (annulus) specs.push_back({"periodic_low", "periodic_high", {sector_pitch(sector), {0, 0, 0}}});
  const double len[3] = {f.lx, f.ly, f.lz};
  for (char ch : f.periodic) {
    const int axis = ch - 'x';
    Vec3 shift{};
    shift[axis] = len[axis];
    specs.push_back({std::string(1, ch) + "min", std::string(1, ch) + "max", {0.0, shift}});
  }
  if (!specs.empty()) bc.periodic = pair_periodic_nodes(mesh_, specs);
  const IdealGas gas{f.gamma, f.gas_constant};
  const Index nn = mesh_.num_nodes();
  if (!f.inflow_faces.empty()) {
    Inflow& in = bc.inflow;
    in.faces = mesh_.face_sets.at(f.inflow_faces);
    in.nodes = mesh_.node_set(f.inflow_faces);
    in.density = f.inflow_density;
    in.pressure = f.inflow_pressure;
    in.energy = gas.energy(f.inflow_density, f.inflow_pressure);
    in.reflective = f.inflow_reflective;
    in.ux.assign(nn, f.inflow_velocity[0]);
    in.uy.assign(nn, f.inflow_velocity[1]);
    in.uz.assign(nn, f.inflow_velocity[2]);
    if (!f.profile_r.empty())  // radial profile (relative frame): u = u_z e_z + u_θ e_θ + u_r e_r at the node's radius
      for (Index n : in.nodes) {
        const double r = std::hypot(mesh_.x[n], mesh_.y[n]), cr = mesh_.x[n] / r, sr = mesh_.y[n] / r;
        const double uz = interpolate(f.profile_r, f.profile_axial, r);
        const double ut = interpolate(f.profile_r, f.profile_tangential, r);
        const double ur = interpolate(f.profile_r, f.profile_radial, r);
        in.ux[n] = ur * cr - ut * sr;
        in.uy[n] = ur * sr + ut * cr;
        in.uz[n] = uz;
      }
    face_set_normals(mesh_, in.faces, in.nx, in.ny, in.nz);
    inflow_base_ = {in.ux, in.uy, in.uz};
    for (const FaceRef& fr : in.faces) inflow_elements_.push_back(fr.element);
  }
  if (!f.outflow_faces.empty()) {
    bc.outflow.faces = mesh_.face_sets.at(f.outflow_faces);
    bc.outflow.pressure = f.outflow_pressure;
    bc.outflow.reflective = f.outflow_reflective;
    if (f.outflow_backflow == "total_pressure") bc.outflow.backflow = OutflowBackflow::TotalPressure;
    bc.outflow.backflow_energy = f.outflow_backflow_energy;
  }
  if (column && f.column.far_end == "open") {  // a plane wave leaves without reflection (inflow_outflow.hpp)
    bc.outflow.faces = mesh_.face_sets.at("far_end");
    bc.outflow.pressure = f.p;
    bc.outflow.reflective = false;
  }
  std::vector<SolidBlock> solids;
  if (coupled_) {  // the solid's block with the [structure] material and controls (make_solid_blocks), the air's dropped
    solids = make_solid_blocks(mesh_, study_.structure);
    std::erase_if(solids, [](const SolidBlock& sb) { return sb.name == "air"; });
  }
  solver_ = std::make_unique<LagrangeSolver>(mesh_, std::move(solids), study_.rotor.omega(), std::move(setup));
  if (coupled_) attach_slide_surface();
  std::vector<double> rho(mesh_.num_elements()), e(mesh_.num_elements());
  for (Index k = 0; k < mesh_.num_elements(); ++k) {
    double xc = 0;
    for (int i = 0; i < 8; ++i) xc += 0.125 * mesh_.x[mesh_.element_nodes(k)[i]];
    const bool right = f.initial == "riemann" && xc > f.split_x;
    rho[k] = right ? f.rho_right : f.rho;
    e[k] = gas.energy(rho[k], right ? f.p_right : f.p);
  }
  std::vector<double> vx(nn, f.velocity[0]), vy(nn, f.velocity[1]), vz(nn, f.velocity[2]);
  if (f.velocity_absolute) {  // u_rel = u_abs − Ω × x (Ω along +z)
    const double omega = study_.rotor.omega();
    for (Index i = 0; i < nn; ++i) {
      vx[i] += omega * mesh_.y[i];
      vy[i] -= omega * mesh_.x[i];
    }
  }
  if (coupled_) {  // the structure starts at rest in the rotating frame; a column in its first mode (issue 11)
    const auto& medium = solver_->node_medium();
    for (Index i = 0; i < nn; ++i)
      if (medium[i] == static_cast<std::uint8_t>(Medium::Solid)) {
        vx[i] = vy[i] = vz[i] = 0.0;
        if (column && f.column.excitation == "mode1")  // clamped-free first mode: sin(π x / 2L)
          vx[i] = f.column.amplitude * std::sin(0.5 * std::numbers::pi * mesh_.x[i] / f.column.solid_length);
      }
  }
  solver_->initialize_gas(rho, e, vx, vy, vz);
  if (column) {  // the column carries the gas's pressure on its end: uniaxial σ_xx = −p, so that it starts in equilibrium
    std::vector<Index> solid_elements;
    for (Index k = 0; k < mesh_.num_elements(); ++k)
      if (mesh_.block[k] == 0) solid_elements.push_back(k);
    solver_->prestress(solid_elements, {-f.p, 0, 0, 0, 0, 0});
  }
  if (coupled_) {
    // Slaves start with the normal velocity of their master surface (a momentum-conserving projection), so that the
    // first step does not close a gap velocity against the static pressure load.
    solver_->set_subcycling(flow_.subcycle && !flow_.lock_blade, study_.time.cfl);  // issue 14: time.subcycle
    solver_->apply_constraints_to_initial_velocities();
    energy_.initial = coupled_total_energy();
  }
  // The residual's flow-through rate (|u|₀ + c₀)/L of the initial state: mass-averaged nodal speed and element sound
  // speed, L the axial extent of an annulus or passage, the longest side of a box. From the case, not the restart,
  // so a continued run normalises as the uninterrupted one did.
  {
    const LagrangeSolver& s = *solver_;
    double m = 0, mu = 0, me = 0, mc = 0;
    for (Index i = 0; i < nn; ++i) {
      const double u = std::sqrt(vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
      m += s.nodes().mass[i];
      mu += s.nodes().mass[i] * u;
    }
    for (Index k = 0; k < mesh_.num_elements(); ++k) {
      me += s.elements().mass[k];
      mc += s.elements().mass[k] * gas.sound_speed(rho[k], s.pressure(k));
    }
    const auto [zlo, zhi] = std::minmax_element(mesh_.z.begin(), mesh_.z.end());
    const double length = annulus ? *zhi - *zlo : std::max({f.lx, f.ly, f.lz});
    const double speed = (m > 0 ? mu / m : 0.0) + (me > 0 ? mc / me : 0.0);
    if (speed > 0 && length > 0) residual_rate_ = speed / length;
  }
  rho_before_.assign(mesh_.num_elements(), 0.0);
  if (!study_.restart_file.empty()) {
    fs::path file = study_.restart_file;
    if (file.is_relative()) file = fs::path(provenance_.case_file).parent_path() / file;
    load_restart(file);
  }
}

RunSummary FlowStudy::run(const fs::path& out) {
  Progress progress(quiet_, study_.output.progress_interval_s);
  if (coupled_ && pre_.done == 0 && (flow_.steady_time_s > 0 || flow_.relax_blade)) run_pre_phases(out, progress);
  RunOutputs o = open_outputs(out);
  if (pre_.done != 0) o.run.record().update(pre_phases_json());
  const auto [converged, converged_at] = march(o, progress, "flow", study_.time.end_s, study_.output.restart_interval_s);
  return finish_outputs(o, progress, converged, converged_at);
}

std::pair<bool, double> FlowStudy::march(RunOutputs& o, Progress& progress, const char* label, double t_end,
                                         double checkpoint_interval_s) {
  LagrangeSolver& s = *solver_;
  LoopState& L = loop_;
  TimeStepController tc{study_.time.cfl, study_.time.dt_max_s, study_.time.growth};
  // History samples, checkpoints and periodic field dumps (output.fields_interval_s; 0: the start and the end only);
  // the probes follow the same time rule.
  Every samples(study_.output.history_interval_s, L.t), checkpoints(checkpoint_interval_s, L.t),
      dumps(study_.output.fields_interval_s, L.t);
  if (!restart_from_.empty() && L.t > 0) {
    while (o.next_probe < o.probe_times.size() && o.probe_times[o.next_probe].first <= L.t * (1 + 1e-12))
      ++o.next_probe;
  } else {
    sample_history(o, 0.0, 0, 0.0, 0.0);
    probe_lines(o, 0.0);
  }
  write_step_fields(o);
  progress.start_phase(L.t);
  bool converged = false;
  double converged_at = 0;
  while (L.t < t_end) {
    // The step lands on the end time and on every checkpoint time alike (the two-equal-steps rule of the
    // controller), so an uninterrupted run passes through the checkpoint as the run that stopped there did.
    const double target = checkpoints.interval > 0 ? std::min(t_end, checkpoints.time()) : t_end;
    tc.cfl = cfl_at(L.t);
    // A locked blade does not move: only the air's elements limit the step (the rigid run's step).
    const double stable = flow_.lock_blade ? s.stable_dt(Medium::Gas) : s.stable_dt();
    double dt = tc.next(stable, L.dt_prev, L.t, target);
    if (o.next_probe < o.probe_times.size()) {
      const double t_probe = o.probe_times[o.next_probe].first;
      if (L.t + dt > t_probe && t_probe > L.t) dt = t_probe - L.t;  // land on the probe time
    }
    const bool sampling = samples.due(L.t + dt);
    if (sampling) element_densities(s, rho_before_);
    if (flow_.inflow_perturbation > 0.0) apply_inflow_perturbation(L.t + 0.5 * dt);
    if (L.dt_first <= 0.0) L.dt_first = stable;
    if (flow_.dt_min_ratio > 0.0 && stable < flow_.dt_min_ratio * L.dt_first) {
      std::ostringstream why;
      why << "the stable time step " << stable << " s fell below time.dt_min_ratio = " << flow_.dt_min_ratio
          << " of the first step's " << L.dt_first << " s; element " << s.dt_limiting_element() << " limits it";
      fail_step(o, progress, why.str());
    }
    // The impulse of eqs. (20)-(21) on a coupled blade, over [0, impulse.duration_s] (time/impulse.hpp).
    const double load = coupled_ ? impulse_weight(L.t, L.dt_prev, dt, study_.impulse.duration_s) : 0.0;
    // Subcycled (issue 14): each of the blade's substeps weighs the impulse over its own kick interval.
    const LagrangeSolver::SubstepLoad substep_load = [&](double offset, double h_prev, double h) {
      return impulse_weight(L.t + offset, h_prev, h, study_.impulse.duration_s);
    };
    if (!s.advance(TimeStepController::half_step(dt, L.dt_prev), dt, load, coupled_ ? &substep_load : nullptr))
      fail_step(o, progress);
    account_step(dt);
    L.t += dt;
    L.dt_prev = dt;
    ++L.step;
    o.summary.dt_min = std::min(o.summary.dt_min, dt);
    o.summary.dt_max = std::max(o.summary.dt_max, dt);
    if (sampling) {
      // Relative density change per unit time, in units of the flow-through rate.
      const double residual = density_residual(s, rho_before_, dt) / residual_rate_;
      for (; samples.due(L.t); ++samples.next) {
        const SteadySample now = sample_history(o, L.t, L.step, dt, residual);
        if (flow_.steady_tolerance > 0 && !converged && is_steady(now)) {
          converged = true;
          converged_at = L.t;
        }
      }
    }
    probe_lines(o, L.t);
    if (dumps.due(L.t)) {
      write_step_fields(o);
      dumps.skip_to(L.t);
    }
    progress.report(label, L.t, t_end, L.step, dt);
    if (checkpoints.due(L.t)) {
      checkpoints.skip_to(L.t);
      if (L.t < t_end && !converged) save_restart(o.run.dir() / "restart.bin", o.run.history_file().rows_since_mark());
    }
    if (converged) break;
  }
  return {converged, converged_at};
}

void FlowStudy::account_step(double dt) {
  const LagrangeSolver& s = *solver_;
  loop_.ke_loss += s.last_remap().kinetic_loss;
  if (coupled_) {  // the solid's energy and the interface work of this step (issue 11)
    const StepWork& ws = s.last_work(Medium::Solid);
    const StepWork& wg = s.last_work(Medium::Gas);
    energy_.solid_internal -= ws.stress;
    energy_.solid_hourglass -= ws.hourglass;
    energy_.body += ws.body + wg.body;
    energy_.interface += ws.constraint;
    energy_.external += ws.external;
    energy_.open += wg.open;
    energy_.advected += s.last_remap().energy_in - s.last_remap().energy_out;
    energy_.slide_loss -= ws.constraint + wg.constraint;
    energy_.power = ws.constraint / dt;
  }
  if (flow_.consistency) advance_consistency(dt);
}

// How a kinetic-energy stop leaves the blade (time/dynamic_relaxation.hpp). Without eq. (15)'s damping
// (assumed_strain, stiffness) the as-built stop (u^{n+1/2} = 0 at x^{n+1}) amplified the blade's element-scale modes
// (ωΔt ≈ 0.75-1.45) by about 10 % per stop once they set the stop rhythm (coarse passage: stops every 2-3 steps, the
// force residual growing from 0.013 to 65 of the centripetal load); PeakAtRest contracts every mode. The viscous form
// keeps the stop as built (its bits unchanged). Not yet enough in flow: the coarse passage then stalls at a residual of
// 0.025-0.05 with stops every 4-7 steps at 1e-7 of the first peak (issue 13).
static KineticStop kinetic_stop_for(HourglassKind h) {
  return h == HourglassKind::Viscous ? KineticStop::ZeroVelocity : KineticStop::PeakAtRest;
}

// The in-flow study before its impulse (issue 12, paper p. 6-7): "the steady flow solution was first obtained with
// the blade held rigid", then the blade "released and numerically stopped at several instants" until it rests in
// its steady position under the air pressure and the centripetal load, the air flowing on. The steps continue
// across the phases (Δt^{n-1/2} of eq. 17 from the step before), and t = 0 is the impulse.
void FlowStudy::run_pre_phases(const fs::path& out, Progress& progress) {
  LagrangeSolver& s = *solver_;
  const double wall0 = progress.elapsed();
  auto mean_of = [](const AveragedRows& rows, std::size_t k, double window) {  // of kAveraged[k] over the last window
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = rows.size(); i-- > 0 && rows[i][0] >= rows.back()[0] - window * (1 + 1e-12);) {
      sum += rows[i][k + 1];
      ++n;
    }
    return n > 0 ? sum / static_cast<double>(n) : 0.0;
  };
  // Both phases take one step for blade and air, whatever time.subcycle says; the impulse phase takes the configured
  // scheme (below, after relaxed.bin). The held blade: the gap the remap leaves at the slaves is closed right after the
  // remap, where the slip walls close theirs (LagrangeSolver::close_tied_gaps_on_held_solid; the locked passage on the
  // air's step is verified against a smaller step); subcycled with its solid fixed, the closure came at the start of
  // the next step instead (coarse passage, 1 ms held: 5.777 against 5.780 kg/s, 1.2374 against 1.2371). The
  // relaxation: subcycled, the stops fire at the substeps' kinetic-energy noise (569 stops in 5 ms on the coarse
  // passage against 11 in 1.1 ms) and the force test does not close (0.21 of the centripetal load after 5 ms, one
  // trailing-edge node carrying it, against 6e-3). relaxed.bin is thus a common-step state that either scheme continues.
  solver_->set_subcycling(false, study_.time.cfl);
  if (flow_.steady_time_s > 0) {  // the blade held: the air's steps (fsi.lock_blade's), steady.csv and steady.pvd
    hold_blade(true);
    RunOutputs o = open_outputs(out, "steady.csv", "steady.pvd");
    o.probe_times.clear();
    o.dump_prefix = "steady";
    progress.start_phase(0.0);
    march(o, progress, "steady", flow_.steady_time_s, 0.0);
    o.run.history_file().commit();
    write_fields(o, "steady_final");
    o.run.write_field_index();
    pre_.steady_time_s = loop_.t;
    pre_.steady_mdot = mean_of(o.averaged, 0, flow_.average_window_s);
    pre_.steady_pt_ratio = mean_of(o.averaged, 4, flow_.average_window_s);
    hold_blade(false);
  }
  if (flow_.relax_blade) {
    // relax.csv: the blade's kinetic energy and tip displacement with the flow's mass flow and pressure ratio.
    AveragedRows relax_rows;  // kAveraged's mass flows and pressure ratio (the relaxed design point)
    RunRecordFile relax_csv(out / "relax.csv");
    std::ostream& rcsv = relax_csv.rows();
    rcsv << "t,step,energy_kinetic,tip_le_normal,tip_mid_normal,tip_te_normal,mdot_in,mdot_out,pt_ratio\n";
    const TimeStepController tc{study_.time.cfl, study_.time.dt_max_s, study_.time.growth};
    Every rows(study_.output.history_interval_s, 0.0);
    double t_prev = 0;
    bool ok = true;
    progress.start_phase(0.0);
    const RelaxConfig relax = resolved_relax(study_.relax, s);
    relax_frequency_hz_ = relax.damped ? relax.damping_frequency_hz : 0.0;
    const RelaxationResult res = relax_dynamically(
        s, tc, relax, ok,
        [&](double t, long step) {
          const double dt = t - t_prev;
          account_step(dt);
          t_prev = t;
          ++loop_.step;
          if (!rows.due(t)) return;
          rows.skip_to(t);
          const FaceFlow in = face_flow(s, s.boundaries().inflow.faces, study_.rotor.omega());
          const FaceFlow ex = face_flow(s, s.boundaries().outflow.faces, study_.rotor.omega());
          const double mdot_in = -in.mdot * sector_count_, mdot_out = ex.mdot * sector_count_;
          const double pt_ratio = in.pt > 0 ? ex.pt / in.pt : 0.0;
          const NodeFields& n = s.nodes();
          rcsv << num(t) << ',' << step << ',' << num(s.last_work(Medium::Solid).kinetic) << ','
               << num(probes_.normal_displacement(n, probes_.le)) << ',' << num(probes_.normal_displacement(n, probes_.mid))
               << ',' << num(probes_.normal_displacement(n, probes_.te)) << ',' << num(mdot_in) << ',' << num(mdot_out)
               << ',' << num(pt_ratio) << '\n';
          std::array<double, 1 + kAveraged.size()> row{};
          row[0] = t;
          row[1] = mdot_in;
          row[2] = mdot_out;
          row[5] = pt_ratio;
          relax_rows.push_back(row);
          progress.report("relax", t, study_.relax.max_time_s, step, dt);
        },
        Medium::Solid, loop_.dt_prev, [this] { return blade_out_of_balance(); },
        kinetic_stop_for(study_.structure.hourglass));
    if (!ok) {
      relax_csv.keep_as_failed();
      RunOutputs f = open_outputs(out, "history.csv");
      fail_step(f, progress, "the relaxation in flow failed at its step " + std::to_string(res.steps) + ", element " +
                                 std::to_string(s.failed_element()));
    }
    relax_csv.commit();
    loop_.dt_prev = res.dt_prev;
    pre_.relax_converged = res.converged;
    pre_.relax_stops = res.stops;
    pre_.relax_steps = static_cast<double>(res.steps);
    pre_.relax_time_s = res.time_s;
    pre_.relax_peak_ratio = res.final_peak_ratio;
    pre_.relax_residual = res.residual;
    pre_.relaxed_mdot = mean_of(relax_rows, 0, flow_.average_window_s);
    pre_.relaxed_pt_ratio = mean_of(relax_rows, 4, flow_.average_window_s);
    std::ostringstream m;
    m << "relaxation in flow: " << (res.converged ? "converged" : "NOT converged") << " after " << res.stops
      << " stops, " << res.steps << " steps, " << res.time_s * 1e3 << " ms; peak ratio " << res.final_peak_ratio
      << ", residual " << res.residual;
    progress.message(m.str());
    if (!res.converged) {
      RunOutputs f = open_outputs(out, "history.csv");
      f.run.record()["pre_impulse"] = pre_phases_json()["pre_impulse"];
      fail_step(f, progress, m.str() + " (raise relax.max_time_s or relax.tolerance)");
    }
  }
  const NodeFields& n = s.nodes();
  pre_.tip_normal_m[0] = probes_.normal_displacement(n, probes_.le);
  pre_.tip_normal_m[1] = probes_.normal_displacement(n, probes_.mid);
  pre_.tip_normal_m[2] = probes_.normal_displacement(n, probes_.te);
  pre_.wall_s = progress.elapsed() - wall0;
  pre_.done = 1;
  // t = 0: the impulse. The energy account starts again (the stops took the blade's kinetic energy away).
  loop_.t = 0;
  loop_.step = 0;
  loop_.ke_loss = 0;
  loop_.dt_first = 0;
  window_.clear();
  energy_ = CoupledEnergy{};
  energy_.initial = coupled_total_energy();
  save_restart(out / "relaxed.bin", {});  // t = 0: the impulse's record starts with the run that continues it
  // The impulse phase as configured; subcycled, as a common-step state continued from relaxed.bin
  // (LagrangeSolver::start_subcycling_from_common_step), so the run and its continuation give the same rows.
  solver_->set_subcycling(flow_.subcycle && !flow_.lock_blade, study_.time.cfl);
  if (solver_->subcycling()) solver_->start_subcycling_from_common_step();
}

double FlowStudy::blade_out_of_balance() const {
  const LagrangeSolver& s = *solver_;
  const NodeFields& n = s.nodes();
  const Index nn = mesh_.num_nodes();
  const double omega = study_.rotor.omega();
  std::vector<double> r(3 * static_cast<std::size_t>(nn), 0.0);
  double p2 = 0;
  auto force = [&](Index i, double (&f)[3]) {
    double bx, by;
    centripetal_acceleration(omega, n.cur.x[i], n.cur.y[i], bx, by);
    f[0] = n.fx[i] + n.hx[i] + n.mass[i] * bx;
    f[1] = n.fy[i] + n.hy[i] + n.mass[i] * by;
    f[2] = n.fz[i] + n.hz[i];
    return n.mass[i] * n.mass[i] * (bx * bx + by * by);
  };
  for (Index i = 0; i < nn; ++i)
    if (s.node_medium()[i] == static_cast<std::uint8_t>(Medium::Solid)) {
      double f[3];
      p2 += force(i, f);
      for (int d = 0; d < 3; ++d) r[3 * i + d] += f[d];
    }
  // Each slave's rows (one, or two on the blade-tip edge): its force's part in the span of the row normals, c_k n_k
  // with G c = (F · n_k), G the normals' Gram matrix, carried to the rows' master nodes.
  const SlideSurface& slide = *slide_;
  const auto& points = slide.points();
  std::vector<std::vector<std::size_t>> rows_of(static_cast<std::size_t>(nn));
  for (std::size_t row = 0; row < slide.rows(); ++row) rows_of[slide.row_slave(row)].push_back(row);
  for (Index sl : slide.slave_nodes()) {
    const auto& rows = rows_of[sl];
    const int k = static_cast<int>(std::min<std::size_t>(rows.size(), 3));
    if (k == 0) continue;
    double f[3];
    force(sl, f);
    Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int a = 0; a < k; ++a) {
      const auto na = slide.last_normal(rows[a]);
      b[a] = f[0] * na[0] + f[1] * na[1] + f[2] * na[2];
      for (int c = 0; c < k; ++c) {
        const auto nc = slide.last_normal(rows[c]);
        g(a, c) = na[0] * nc[0] + na[1] * nc[1] + na[2] * nc[2];
      }
    }
    const Eigen::VectorXd c = g.topLeftCorner(k, k).ldlt().solve(b.head(k));
    for (int a = 0; a < k; ++a) {
      const SlidePoint& p = points[rows[a]];
      const auto na = slide.last_normal(rows[a]);
      const auto& q = slide_faces_[p.side][p.face];
      double phi[4];
      face_weights(p.xi, p.eta, phi);
      for (int j = 0; j < 4; ++j)
        for (int d = 0; d < 3; ++d) r[3 * q[j] + d] += phi[j] * c[a] * na[d];
    }
  }
  double r2 = 0;
  for (Index i = 0; i < nn; ++i)
    if (s.node_medium()[i] == static_cast<std::uint8_t>(Medium::Solid))
      for (int d = 0; d < 3; ++d)
        if (!(n.fixed[i] >> d & 1u)) r2 += r[3 * i + d] * r[3 * i + d];
  return p2 > 0 ? std::sqrt(r2 / p2) : 0.0;
}

void FlowStudy::hold_blade(bool held) {
  NodeFields& nodes = solver_->nodes();
  const auto& medium = solver_->node_medium();
  for (Index n = 0; n < mesh_.num_nodes(); ++n)
    if (medium[n] == static_cast<std::uint8_t>(Medium::Solid)) nodes.fixed[n] = held ? 7 : 0;
  for (Index n : mesh_.node_set("blade_hub")) nodes.fixed[n] = 7;
  solver_->fixed_changed();
  flow_.lock_blade = held;  // the held blade takes the air's steps
  follow_structure(!held);
}

// The air's reference mesh follows the structure (fsi/reference_motion.hpp), or stays where it is (a held blade).
void FlowStudy::follow_structure(bool on) {
  if (!on) {
    solver_->set_reference_motion({});
    return;
  }
  const ReferenceMotion* follower = follower_.get();
  solver_->set_reference_motion([follower](const double* x, const double* y, const double* z, double* xr, double* yr,
                                           double* zr) { follower->update(x, y, z, xr, yr, zr); });
}

nlohmann::json FlowStudy::pre_phases_json() const {
  const PrePhases& p = pre_;
  auto change = [](double a, double b) { return b != 0 ? a / b - 1.0 : 0.0; };
  nlohmann::json j;
  j["steady_tip_normal_displacement_m"] = {
      {"leading_edge", p.tip_normal_m[0]}, {"midchord", p.tip_normal_m[1]}, {"trailing_edge", p.tip_normal_m[2]}};
  j["pre_impulse"] = {
      {"steady_phase", {{"time_s", p.steady_time_s}, {"mdot_mean", p.steady_mdot}, {"pt_ratio_mean", p.steady_pt_ratio}}},
      {"relax",
       {{"converged", p.relax_converged != 0}, {"stops", p.relax_stops}, {"steps", p.relax_steps},
        {"time_s", p.relax_time_s}, {"final_peak_ratio", p.relax_peak_ratio}, {"residual", p.relax_residual},
        {"tolerance", study_.relax.tolerance}, {"residual_tolerance", study_.relax.residual_tolerance},
        {"mdot_mean", p.relaxed_mdot}, {"pt_ratio_mean", p.relaxed_pt_ratio}}},
      {"design_point_change", {{"mdot", change(p.relaxed_mdot, p.steady_mdot)},
                               {"pt_ratio", change(p.relaxed_pt_ratio, p.steady_pt_ratio)}}},
      {"wall_s", p.wall_s}};
  if (relax_frequency_hz_ > 0) {  // relax.method = damped, relaxed by this run (a continued run: see the first one's)
    j["pre_impulse"]["relax"]["damping_frequency_hz"] = relax_frequency_hz_;
    j["pre_impulse"]["relax"]["damping_frequency_from"] =
        study_.relax.damping_frequency_hz > 0 ? "relax.damping_frequency_hz" : "modal analysis at release";
  }
  return j;
}

FlowStudy::RunOutputs FlowStudy::open_outputs(const fs::path& out, const std::string& history_name,
                                              const std::string& pvd_name) const {
  nlohmann::json record = run_record_header(provenance_, mesh_);
  record["kind"] = "flow";
  const bool restarted = !restart_from_.empty();
  if (restarted)
    record["restart"] = {{"from_file", restart_from_.string()}, {"from_t_s", loop_.t}, {"from_step", loop_.step},
                         {"from_case_sha256", restart_from_sha_}};
  RunOutputs o(RunWriter(out, std::move(record), pvd_name));
  o.summary.dt_min = INFINITY;
  o.first_step = loop_.step;
  o.run.write_mesh(mesh_, mesh_.x, mesh_.y, mesh_.z);
  std::ostream& hist = o.run.open_history(history_name);
  hist << "# tamale history v1 (flow)\n# case: " << provenance_.case_file << "\n# case_sha256: " << provenance_.case_sha256
       << "\n# energy_total = internal + kinetic at t^{n+1/2} (compatible update)\n";
  if (restarted)
    hist << "# restart: " << restart_from_.string() << " at t = " << num(loop_.t) << " s, step " << loop_.step
         << (history_rows_.empty() ? " (rows continue after it)\n" : " (the rows up to it are that run's record)\n");
  hist << "# residual: RMS over air elements of (rho^{n+1} - rho^n)/(rho^{n+1} dt) per flow-through rate "
       << num(residual_rate_) << " 1/s\n";
  if (coupled_ && flow_.mesh_kind == "passage") {  // the blade's metadata, as a vacuum history has it (tamale-post)
    hist << "# medium: flow\n# phase: " << (history_name == "history.csv" ? "impulse" : "steady (blade held)") << "\n";
    write_blade_history_metadata(hist, study_);
  }
  // Columns are appended at the end only, so older readers keep working.
  if (coupled_)
    hist << "# coupled (issue 11): energy_internal, energy_kinetic, energy_total are the air's; energy_balance = solid "
            "kinetic + internal + hourglass heat + air total + slide loss - body, impulse and open-boundary work - energy "
            "advected in - initial (round-off); slide_momentum_residual = |sum of the slide surface's impulses| / sum of |impulses on the solid| "
            "of the last step\n";
  hist << "t,step,dt,mass,energy_internal,energy_kinetic,energy_total,ke_loss_remap,mdot_in,mdot_out,pt_in,pt_out,pt_ratio,"
          "p_exit,residual,mdot_mismatch,tt_in,tt_out,efficiency";
  if (coupled_) {
    hist << (flow_.mesh_kind == "column" ? ",interface_x" : ",tip_le_normal,tip_mid_normal,tip_te_normal")
         << ",energy_solid_kinetic,energy_solid_strain,energy_solid_internal,work_solid_hourglass,work_body,"
            "interface_power,interface_work,work_slide_loss,work_external,energy_balance,slide_momentum_residual,"
            "work_open_boundaries,energy_advected_in";
  }
  hist << "\n";
  // The rows of a continued run: the record before its restart time (from restart.bin), then its own; every
  // restart.bin carries the rows so far.
  o.run.history_file().mark_rows();
  if (history_name == "history.csv") hist << std::string_view(history_rows_.data(), history_rows_.size());
  // Line probes: every requested time (the end time when none) lands on a step boundary via the step controller.
  for (std::size_t i = 0; i < flow_.lines.size(); ++i) {
    if (flow_.lines[i].times.empty()) o.probe_times.emplace_back(study_.time.end_s, static_cast<int>(i));
    for (double t : flow_.lines[i].times) o.probe_times.emplace_back(t, static_cast<int>(i));
  }
  std::sort(o.probe_times.begin(), o.probe_times.end());
  o.lines << line_csv_header() << '\n';
  return o;
}

// Start-up ramp of the CFL factor (time.cfl_start → time.cfl over time.cfl_ramp_s): a function of t alone, so a
// continued run takes the same steps.
double FlowStudy::cfl_at(double t) const {
  const double ramp = flow_.cfl_ramp_s, cfl = study_.time.cfl;
  return ramp > 0 && t < ramp ? flow_.cfl_start + (cfl - flow_.cfl_start) * (t / ramp) : cfl;
}

void FlowStudy::write_fields(RunOutputs& o, const std::string& name) const {
  const LagrangeSolver& s = *solver_;
  const auto& c = s.nodes().cur;
  std::vector<double> vel(3 * mesh_.num_nodes()), rho(mesh_.num_elements()), p(mesh_.num_elements());
  for (Index i = 0; i < mesh_.num_nodes(); ++i) {
    vel[3 * i] = c.vx[i];
    vel[3 * i + 1] = c.vy[i];
    vel[3 * i + 2] = c.vz[i];
  }
  for (Index e = 0; e < mesh_.num_elements(); ++e) {
    rho[e] = s.elements().mass[e] / s.elements().cur.volume[e];
    p[e] = s.pressure(e);
  }
  FlowFields& derived = o.derived;
  compute_flow_fields(s, study_.rotor.omega(), derived);
  o.run.write_fields(name, loop_.t, mesh_, c.x, c.y, c.z,
                     {{"velocity", 3, &vel, true}, {"density", 1, &rho, false}, {"pressure", 1, &p, false},
                      {"velocity_absolute", 3, &derived.velocity_absolute, true},
                      {"mach_relative", 1, &derived.mach_relative, false},
                      {"mach_absolute", 1, &derived.mach_absolute, false},
                      {"temperature", 1, &derived.temperature, false}});
}

void FlowStudy::write_step_fields(RunOutputs& o) const {
  char number[32];
  std::snprintf(number, sizeof number, "_%06lld", static_cast<long long>(loop_.step));
  write_fields(o, o.dump_prefix + number);
}

RunOutcome FlowStudy::outcome(const RunOutputs& o, const Progress& progress, const std::string& status,
                              const std::string& error) const {
  const RunSummary& sum = o.summary;
  return {status, error, progress.elapsed(), sum.dt_min, sum.dt_max, sum.steps};
}

FlowStudy::SteadySample FlowStudy::sample_history(RunOutputs& o, double t, std::int64_t step, double dt,
                                                  double residual) const {
  const LagrangeSolver& s = *solver_;
  std::ostream& hist = o.run.history();
  const FlowBoundaries& bc = s.boundaries();
  const double omega = study_.rotor.omega();
  const double sector = sector_count_;  // whole annulus = N sectors (1 for a box)
  const double gamma = flow_.gamma;
  FaceFlow in, outf;
  if (bc.inflow.active()) in = face_flow(s, bc.inflow.faces, omega);
  if (bc.outflow.active()) outf = face_flow(s, bc.outflow.faces, omega);
  const double mdot_in = -in.mdot * sector;  // outward normal: inflow is negative
  const double mdot_out = outf.mdot * sector;
  const double ie = s.gas_internal_energy(), ke = coupled_ ? s.kinetic_energy(Medium::Gas) : s.kinetic_energy();
  const double pt_ratio = in.pt > 0 ? outf.pt / in.pt : 0.0;
  const double mismatch = mdot_in != 0.0 ? std::fabs(mdot_in - mdot_out) / std::fabs(mdot_in) : 0.0;
  // Isentropic efficiency (pt_ratio^((γ−1)/γ) − 1)/(tt_ratio − 1); 0 where no work is done (|tt_ratio − 1| < 1e-6).
  const double tt_ratio = in.tt > 0 ? outf.tt / in.tt : 1.0;
  const double efficiency = std::fabs(tt_ratio - 1.0) > 1e-6 && pt_ratio > 0
                                ? (std::pow(pt_ratio, (gamma - 1.0) / gamma) - 1.0) / (tt_ratio - 1.0)
                                : 0.0;
  hist << num(t) << ',' << step << ',' << num(dt) << ',' << num(s.gas_mass() * sector) << ',' << num(ie) << ','
            << num(ke) << ',' << num(ie + ke) << ',' << num(loop_.ke_loss) << ',' << num(mdot_in) << ','
            << num(mdot_out) << ',' << num(in.pt) << ',' << num(outf.pt) << ',' << num(pt_ratio) << ','
            << num(bc.outflow.pressure) << ',' << num(residual) << ',' << num(mismatch) << ',' << num(in.tt) << ','
            << num(outf.tt) << ',' << num(efficiency);
  if (coupled_) {
    const NodeFields& n = s.nodes();
    if (interface_probe_ >= 0)
      hist << ',' << num(n.cur.x[interface_probe_] - n.x0[interface_probe_]);
    else
      hist << ',' << num(probes_.normal_displacement(n, probes_.le)) << ','
                << num(probes_.normal_displacement(n, probes_.mid)) << ','
                << num(probes_.normal_displacement(n, probes_.te));
    const double ks = s.kinetic_energy(Medium::Solid);
    const double balance = coupled_total_energy() - energy_.body - energy_.external - energy_.open - energy_.advected -
                           energy_.initial;
    const auto sum = slide_->last_impulse_sum();
    const double scale = slide_->last_master_impulse_norm();
    const double momentum = scale > 0 ? std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) / scale : 0.0;
    hist << ',' << num(ks) << ',' << num(s.strain_energy()) << ',' << num(energy_.solid_internal) << ','
              << num(energy_.solid_hourglass) << ',' << num(energy_.body) << ',' << num(energy_.power) << ','
              << num(energy_.interface) << ',' << num(energy_.slide_loss) << ',' << num(energy_.external) << ','
              << num(balance) << ',' << num(momentum) << ',' << num(energy_.open) << ',' << num(energy_.advected);
  }
  hist << '\n';
  o.last_residual = residual;
  o.averaged.push_back({t, mdot_in, mdot_out, in.pt, outf.pt, pt_ratio, bc.outflow.pressure, efficiency});
  return SteadySample{t, residual, mismatch, pt_ratio};
}

// Steady when, over the last window, every sample had residual and relative pt_ratio spread below the tolerance
// and mass flows matching within 0.5 %; the window must be covered (its oldest sample at or before t − window).
bool FlowStudy::is_steady(const SteadySample& now) {
  const double tol = flow_.steady_tolerance, window = flow_.steady_window_s;
  window_.push_back(now);
  while (window_.size() > 1 && window_[1].t <= now.t - window * (1 - 1e-12)) window_.erase(window_.begin());
  if (!(window_.front().t <= now.t - window * (1 - 1e-12))) return false;
  double lo = INFINITY, hi = -INFINITY;
  for (const SteadySample& w : window_) {
    if (!(w.residual < tol) || !(w.mdot_mismatch < 0.005)) return false;
    lo = std::min(lo, w.pt_ratio);
    hi = std::max(hi, w.pt_ratio);
  }
  return hi - lo < tol * std::fabs(now.pt_ratio);
}

void FlowStudy::probe_lines(RunOutputs& o, double t) const {
  while (o.next_probe < o.probe_times.size() && o.probe_times[o.next_probe].first <= t * (1 + 1e-12)) {
    write_line_snapshot(o, o.probe_times[o.next_probe].second, t);
    ++o.next_probe;
  }
}

void FlowStudy::write_line_snapshot(RunOutputs& o, int line, double t) const {
  for (const LineSample& q : sample_line(*solver_, flow_.lines[line]))
    o.lines << line << ',' << num(t) << ',' << num(q.x) << ',' << num(q.y) << ',' << num(q.z) << ',' << num(q.s) << ','
            << num(q.rho) << ',' << num(q.p) << ',' << num(q.e) << ',' << num(q.ux) << ',' << num(q.uy) << ','
            << num(q.uz) << '\n';
}

void FlowStudy::fail_step(RunOutputs& o, const Progress& progress, const std::string& why) const {
  write_fields(o, "last_good");
  o.run.write_field_index();
  std::ostringstream msg;
  msg << "flow step " << loop_.step << ", t = " << loop_.t << " s: ";
  if (why.empty())
    msg << "element " << solver_->failed_element() << " inverted, emptied or non-finite";
  else
    msg << why;
  msg << " (last good state in " << (o.run.dir() / RunWriter::field_file("last_good")).string() << ")";
  o.summary.steps = loop_.step - o.first_step;
  // history.csv → history.failed.csv (steady.csv → steady.failed.csv): a failed record never looks whole.
  o.run.fail(msg.str(), outcome(o, progress, "failed", msg.str()));
}

RunSummary FlowStudy::finish_outputs(RunOutputs& o, const Progress& progress, bool converged,
                                     double converged_at) const {
  const LoopState& L = loop_;
  const std::vector<char> rows = o.run.history_file().rows_since_mark();
  o.run.history_file().commit();
  // A run stopped early by the steadiness criterion never reaches time.end_s: the lines without `times` (scheduled at
  // the end) take their snapshot of the final, converged state instead; explicit later times are not sampled.
  if (converged)
    for (; o.next_probe < o.probe_times.size(); ++o.next_probe) {
      const int line = o.probe_times[o.next_probe].second;
      if (flow_.lines[line].times.empty()) write_line_snapshot(o, line, L.t);
    }
  const fs::path& dir = o.run.dir();
  write_text_file(dir / "line.csv", o.lines.str());
  write_fields(o, "final");
  o.run.write_field_index();
  save_restart(dir / "restart.bin", rows);
  if (flow_.mesh_kind == "passage")
    write_text_file(dir / "surface_pressure.csv", surface_pressure_csv(blade_surface_pressure(*solver_), L.t));
  RunSummary& summary = o.summary;
  summary.steps = L.step - o.first_step;
  summary.wall_s = progress.elapsed();
  nlohmann::json& run_json = o.run.record();
  run_json["t_end_s"] = L.t;
  run_json["ke_loss_remap_J"] = L.ke_loss;
  run_json["converged"] = converged;
  if (converged) run_json["converged_at_s"] = converged_at;
  run_json["residual_final"] = o.last_residual;
  run_json["steady"] = {{"tolerance", flow_.steady_tolerance},
                        {"window_s", flow_.steady_window_s},
                        {"residual_rate_per_s", residual_rate_}};
  run_json["time_average"] = time_average_json(o);
  if (flow_.consistency) run_json["consistency"] = consistency_json();
  if (coupled_) {  // issue 11: the coupled model and its energy account at the end
    const LagrangeSolver& sv = *solver_;
    run_json["coupled"] = {
        {"slide_surface", {{"rows", slide_->rows()}, {"slaves", slide_->slave_nodes().size()},
                           {"masters", slide_->master_nodes().size()}, {"tolerance_m", flow_.fsi_tolerance},
                           {"direct_solves", slide_->direct_solves()}}},  // the steps the iterative solve left to the LU
        {"blade_locked", flow_.lock_blade},
        {"subcycle", sv.subcycling()},
        {"substeps", sv.last_substeps()},
        {"stable_dt_solid_s", sv.stable_dt(Medium::Solid)},
        {"stable_dt_gas_s", sv.stable_dt(Medium::Gas)},
        {"energy_J", {{"solid_kinetic", sv.kinetic_energy(Medium::Solid)}, {"solid_strain", sv.strain_energy()},
                      {"solid_internal", energy_.solid_internal}, {"solid_hourglass_heat", energy_.solid_hourglass},
                      {"body_work", energy_.body}, {"impulse_work", energy_.external},
                      {"interface_work", energy_.interface}, {"slide_loss", energy_.slide_loss},
                      {"open_boundary_work", energy_.open}, {"advected_in", energy_.advected},
                      {"balance", coupled_total_energy() - energy_.body - energy_.external - energy_.open -
                                      energy_.advected - energy_.initial}}}};
  }
  run_json["ns_per_element_step"] =
      summary.steps > 0 ? 1e9 * summary.wall_s / (static_cast<double>(summary.steps) * mesh_.num_elements()) : 0.0;
  o.run.write_record(outcome(o, progress, "ok", ""));
  return summary;
}

// Mean, min and max over the last output.average_window_s of this run's samples (serial, fixed order).
nlohmann::json FlowStudy::time_average_json(const RunOutputs& o) const {
  const auto& averaged = o.averaged;
  const double t = loop_.t;
  std::size_t first = averaged.size();
  while (first > 0 && averaged[first - 1][0] >= t - flow_.average_window_s * (1 + 1e-12)) --first;
  nlohmann::json avg = {{"from_s", first < averaged.size() ? averaged[first][0] : t},
                        {"to_s", t},
                        {"samples", averaged.size() - first}};
  for (std::size_t k = 0; k < kAveraged.size() && first < averaged.size(); ++k) {
    double sum = 0, lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = first; i < averaged.size(); ++i) {
      sum += averaged[i][k + 1];
      lo = std::min(lo, averaged[i][k + 1]);
      hi = std::max(hi, averaged[i][k + 1]);
    }
    avg[kAveraged[k]] = {{"mean", sum / static_cast<double>(averaged.size() - first)}, {"min", lo}, {"max", hi}};
  }
  return avg;
}

nlohmann::json FlowStudy::consistency_json() const {
  const FlowBoundaries& bc = solver_->boundaries();
  const ConsistencyState c = inflow_state();
  return {{"exit_pressure_Pa", bc.outflow.pressure},
          {"exit_pressure_initial_Pa", flow_.outflow_pressure},
          {"inflow_pressure_specified_Pa", bc.inflow.pressure},
          {"inflow_density_specified", bc.inflow.density},
          {"inflow_energy_specified", bc.inflow.energy},
          {"inflow_elements_density_mean", c.density},
          {"inflow_elements_energy_mean", c.energy},
          {"inflow_elements_pressure_mean_Pa", c.pressure},
          {"time_constant_s", flow_.consistency_time_s}};
}

// restart.bin: the loop state and the steadiness window, then the solver's state (docs/run-directory.md).
void FlowStudy::save_restart(const fs::path& file, const std::vector<char>& history_rows) const {
  std::ostringstream payload(std::ios::binary);
  state_io::put(payload, "flow.t", loop_.t);
  state_io::put(payload, "flow.dt_prev", loop_.dt_prev);
  state_io::put(payload, "flow.dt_first", loop_.dt_first);
  state_io::put(payload, "flow.ke_loss", loop_.ke_loss);
  state_io::put(payload, "flow.step", loop_.step);
  state_io::put(payload, "flow.steady_window", window_);
  if (coupled_) {
    state_io::put(payload, "coupled.energy", energy_);
    state_io::put(payload, "coupled.pre_impulse", pre_);
  }
  solver_->save_state(payload);
  // history.csv's rows so far (issue 15): a continued run's record is whole. Last, so that a file written before
  // it was carried (same format version) still loads: its continued run then holds the rows after its time only.
  state_io::put(payload, "flow.history", history_rows);
  write_restart_file(file, {mesh_.num_nodes(), mesh_.num_elements(), provenance_.case_sha256, loop_.t, loop_.step},
                     payload.str());
}

void FlowStudy::load_restart(const fs::path& file) {
  std::string payload;
  const RestartHeader h = read_restart_file(file, mesh_.num_nodes(), mesh_.num_elements(), payload);
  std::istringstream in(payload, std::ios::binary);
  try {
    state_io::get(in, "flow.t", loop_.t);
    state_io::get(in, "flow.dt_prev", loop_.dt_prev);
    state_io::get(in, "flow.dt_first", loop_.dt_first);
    state_io::get(in, "flow.ke_loss", loop_.ke_loss);
    state_io::get(in, "flow.step", loop_.step);
    state_io::get(in, "flow.steady_window", window_, true);
    if (coupled_) {
      state_io::get(in, "coupled.energy", energy_);
      state_io::get(in, "coupled.pre_impulse", pre_);
    }
    solver_->load_state(in);
    if (in.peek() != std::char_traits<char>::eof()) state_io::get(in, "flow.history", history_rows_, true);
  } catch (const InputError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
  // The impulse's load shape is the case's, not the state's: a torsion study continued from a bending run's
  // relaxed.bin takes eqs. (20)-(21) of its own impulse.* keys (the file holds the writer's).
  if (coupled_ && flow_.mesh_kind == "passage") set_impulse_shape(mesh_, study_.impulse, probes_, solver_->nodes());
  if (!(study_.time.end_s > loop_.t))
    throw InputError(file.string() + ": the restart state is at t = " + num(loop_.t) + " s; time.end_s = " +
                     num(study_.time.end_s) + " s must be later");
  restart_from_ = file;
  restart_from_sha_ = h.case_sha256;
}

// The slide surface of a coupled model (issue 11): masters the solid's wetted faces, slaves the air nodes on them;
// the clamp on the solid's root; the air's reference mesh following the solid.
void FlowStudy::attach_slide_surface() {
  const bool column = flow_.mesh_kind == "column";
  SlideSurfaceSpec spec;
  spec.tolerance = flow_.fsi_tolerance;
  if (column) {
    spec.sides.push_back({"solid_end", face_quads(mesh_, {"solid_end"}), mesh_.node_set("air_interface")});
  } else {
    spec.sides.push_back({"blade", face_quads(mesh_, {"pressure_side", "suction_side", "leading_edge", "trailing_edge"}),
                          mesh_.node_set("air_blade")});
    if (flow_.fsi_trailing_edge == "leave") {  // the trailing-edge faces come last in face_quads' order
      auto& side = spec.sides.back();
      side.trailing.assign(side.faces.size(), 0);
      const std::size_t te = mesh_.face_sets.at("trailing_edge").size();
      std::fill(side.trailing.end() - static_cast<std::ptrdiff_t>(te), side.trailing.end(), 1);
    }
    spec.sides.push_back({"blade_tip", face_quads(mesh_, {"blade_tip"}), mesh_.node_set("air_blade_tip")});
  }
  for (const SlideSurfaceSide& side : spec.sides) slide_faces_.push_back(side.faces);
  auto slide = std::make_unique<SlideSurface>(std::move(spec), mesh_.x.data(), mesh_.y.data(), mesh_.z.data());
  const SlideSurface& ref = *slide;
  slide_ = slide.get();
  solver_->add_constraint(std::move(slide));
  // The clamp acts on the solid's root (the blade's hub nodes, not the air's hub set: p. 6), or on every blade node.
  NodeFields& nodes = solver_->nodes();
  if (column) {
    // A 1-D column: the solid's nodes move along x only (one element across, its bending would be the zero-energy
    // hourglass modes of single-point elements: measured, a 3 x 3 gas section's round-off tilted the free end and grew),
    // and the root is clamped.
    for (Index n = 0; n < mesh_.num_nodes(); ++n)
      if (solver_->node_medium()[n] == static_cast<std::uint8_t>(Medium::Solid)) nodes.fixed[n] = 6;
    for (Index n : mesh_.node_set("clamp")) nodes.fixed[n] = 7;
    interface_probe_ = mesh_.node_set("interface_probe").front();
  } else {
    for (Index n : mesh_.node_set("blade_hub")) nodes.fixed[n] = 7;
    if (flow_.lock_blade)
      for (Index n = 0; n < mesh_.num_nodes(); ++n)
        if (solver_->node_medium()[n] == static_cast<std::uint8_t>(Medium::Solid)) nodes.fixed[n] = 7;
    probes_ = TipProbes::from_mesh(mesh_);
    set_impulse_shape(mesh_, study_.impulse, probes_, nodes);  // eqs. (20)-(21) on the blade's mid-thickness nodes
  }
  // The air's reference follows the solid; held at the far boundaries, kept on the hub and tip cylinders.
  std::vector<Index> moving, fixed;
  std::vector<double> radius(mesh_.num_nodes(), 0.0);
  for (Index n = 0; n < mesh_.num_nodes(); ++n)
    if (solver_->node_medium()[n] == static_cast<std::uint8_t>(Medium::Gas)) moving.push_back(n);
  if (column) {
    fixed = mesh_.node_set("far_end");
  } else {
    for (const char* set : {"periodic_low", "periodic_high", "inflow", "outflow"})
      for (Index n : mesh_.node_set(set)) fixed.push_back(n);
    if (flow_.slip_hub)
      for (Index n : mesh_.node_set("hub")) radius[n] = flow_.hub_radius;
    if (flow_.slip_tip)
      for (Index n : mesh_.node_set("tip")) radius[n] = flow_.tip_radius;
    for (Index n : mesh_.node_set("air_blade_tip")) radius[n] = 0.0;
  }
  follower_ = std::make_unique<ReferenceMotion>(mesh_, ref, moving, fixed, std::move(radius));
  follow_structure(!flow_.lock_blade);
}

// Kinetic and strain energy of the solid, its internal-energy and hourglass accumulators, and the air's total energy.
double FlowStudy::coupled_total_energy() const {
  const LagrangeSolver& s = *solver_;
  return s.kinetic_energy(Medium::Solid) + energy_.solid_internal + energy_.solid_hourglass + s.gas_internal_energy() +
         s.kinetic_energy(Medium::Gas) + energy_.slide_loss;
}

// passage (issue 6)
HexMesh build_passage_mesh(const StudyConfig& study, const FlowConfig& flow) {
  PassageSpec spec = flow.passage;
  spec.blades = study.rotor.blades;
  return generate_passage(study.blade, study.mesh, spec);
}

HexMesh build_flow_mesh(const StudyConfig& study, const FlowConfig& f) {
  if (f.mesh_kind == "passage") return build_passage_mesh(study, f);
  if (f.mesh_kind == "column") return generate_column(f.column.mesh_spec());
  HexMesh m;
  if (f.mesh_kind == "annulus") {
    AnnularSectorSpec sector;
    sector.hub_radius = f.hub_radius;
    sector.tip_radius = f.tip_radius;
    sector.blades = f.blades;
    sector.length = f.axial_length;
    sector.radial = f.radial;
    sector.pitchwise = f.pitchwise;
    sector.axial = f.axial;
    m = generate_annular_sector(sector);
  } else {
    m = generate_box(f.nx, f.ny, f.nz, f.lx, f.ly, f.lz);
  }
  m.block_names = {"air"};
  return m;
}

}  // namespace tamale

namespace tamale {

// u_in(t) = u_base + u' sin(2π f t) (−n): the disturbance moves the inflow face along its inward normal.
void FlowStudy::apply_inflow_perturbation(double t) {
  Inflow& in = solver_->boundaries().inflow;
  const double du = flow_.inflow_perturbation * std::sin(2.0 * std::numbers::pi * flow_.inflow_perturbation_hz * t);
  for (Index n : in.nodes) {
    in.ux[n] = inflow_base_[0][n] - du * in.nx[n];
    in.uy[n] = inflow_base_[1][n] - du * in.ny[n];
    in.uz[n] = inflow_base_[2][n] - du * in.nz[n];
  }
}

// Mean state of the elements along the inflow: density Σm/ΣV, energy Σ m e / Σ m (serial, fixed order).
FlowStudy::ConsistencyState FlowStudy::inflow_state() const {
  const LagrangeSolver& s = *solver_;
  double m = 0, v = 0, me = 0;
  for (Index e : inflow_elements_) {
    m += s.elements().mass[e];
    v += s.elements().cur.volume[e];
    me += s.elements().mass[e] * s.elements().cur.energy[e];
  }
  ConsistencyState c;
  c.density = m / v;
  c.energy = me / m;
  c.pressure = s.gas_blocks()[0].material.pressure(c.density, c.energy);
  return c;
}

// Paper p. 6: "consistency is obtained by varying the static pressure at the exit until the average density and
// internal energy of the elements along the inflow boundary match the specified density and energy". Two conditions,
// one control: the loop matches their product, the pressure (γ−1) ρ̄ ē, to the specified (γ−1) ρ_in e_in, by the
// integral control dp_exit/dt = (p_spec − p_inflow) / τ. A subsonic exit pressure change reaches the inflow after the
// upstream transit L/(c − u); τ several times that keeps the loop from overshooting (τ = boundary.outflow.consistency_time_s).
void FlowStudy::advance_consistency(double dt) {
  Outflow& out = solver_->boundaries().outflow;
  const double p_spec = solver_->boundaries().inflow.pressure;
  out.pressure = std::max(1e-6 * p_spec, out.pressure + dt * (p_spec - inflow_state().pressure) / flow_.consistency_time_s);
}

}  // namespace tamale
