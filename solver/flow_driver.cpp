// FlowStudy: a gas run on a box (verification cases) or an annular sector of one blade passage, run-directory output
// (docs/run-directory.md).
#include "solver/flow_driver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "solver/core/error.hpp"
#include "solver/core/log.hpp"
#include "solver/element/hex8.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/line_probe.hpp"
#include "solver/io/vtu_io.hpp"
#include "solver/mesh/fluid_generators.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/mesh/passage_generator.hpp"  // passage (issue 6)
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

// Mass flow [kg/s] and mass-averaged absolute total pressure [Pa] through a face set (outward normal), from the
// adjacent element's state and the face nodes' velocity; ω × x turns relative into absolute velocity.
void face_flow(const LagrangeSolver& s, const std::vector<FaceRef>& faces, double omega, double& mdot, double& pt) {
  const HexMesh& m = s.mesh();
  const auto& c = s.nodes().cur;
  double w = 0, wpt = 0;
  mdot = 0;
  for (const FaceRef& f : faces) {
    const Index* nd = m.element_nodes(f.element);
    Index q[4];
    for (int j = 0; j < 4; ++j) q[j] = nd[hex8::kFaces[f.face][j]];
    const double d1[3] = {c.x[q[2]] - c.x[q[0]], c.y[q[2]] - c.y[q[0]], c.z[q[2]] - c.z[q[0]]};
    const double d2[3] = {c.x[q[3]] - c.x[q[1]], c.y[q[3]] - c.y[q[1]], c.z[q[3]] - c.z[q[1]]};
    const double a[3] = {0.5 * (d1[1] * d2[2] - d1[2] * d2[1]), 0.5 * (d1[2] * d2[0] - d1[0] * d2[2]),
                         0.5 * (d1[0] * d2[1] - d1[1] * d2[0])};
    double u[3] = {0, 0, 0}, x = 0, y = 0;
    for (int j = 0; j < 4; ++j) {
      u[0] += 0.25 * c.vx[q[j]];
      u[1] += 0.25 * c.vy[q[j]];
      u[2] += 0.25 * c.vz[q[j]];
      x += 0.25 * c.x[q[j]];
      y += 0.25 * c.y[q[j]];
    }
    const Index e = f.element;
    const double rho = s.elements().mass[e] / s.elements().cur.volume[e], p = s.pressure(e);
    const double flux = rho * (u[0] * a[0] + u[1] * a[1] + u[2] * a[2]);
    mdot += flux;
    const double ua[3] = {u[0] - omega * y, u[1] + omega * x, u[2]};
    const IdealGas& g = s.gas_blocks()[s.gas_block_of()[e]].material;
    const double mach2 = (ua[0] * ua[0] + ua[1] * ua[1] + ua[2] * ua[2]) / (g.gamma * p / rho);
    const double ptot = p * std::pow(1.0 + 0.5 * (g.gamma - 1.0) * mach2, g.gamma / (g.gamma - 1.0));
    w += std::fabs(flux);
    wpt += std::fabs(flux) * ptot;
  }
  pt = w > 0 ? wpt / w : 0.0;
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
    const Index* nd = m.element_nodes(f.element);
    Index q[4];
    for (int j = 0; j < 4; ++j) q[j] = nd[hex8::kFaces[f.face][j]];
    const double d1[3] = {m.x[q[2]] - m.x[q[0]], m.y[q[2]] - m.y[q[0]], m.z[q[2]] - m.z[q[0]]};
    const double d2[3] = {m.x[q[3]] - m.x[q[1]], m.y[q[3]] - m.y[q[1]], m.z[q[3]] - m.z[q[1]]};
    const double a[3] = {d1[1] * d2[2] - d1[2] * d2[1], d1[2] * d2[0] - d1[0] * d2[2], d1[0] * d2[1] - d1[1] * d2[0]};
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
  if (passage) {  // passage (issue 6): the air around the rigid blade
    sector.blades = f.blades;
    mesh_ = extract_block(build_passage_mesh(study_, flow_), "air");
    sector_count_ = f.blades;
  } else if (annulus) {
    sector.hub_radius = f.hub_radius;
    sector.tip_radius = f.tip_radius;
    sector.blades = f.blades;
    sector.length = f.axial_length;
    sector.radial = f.radial;
    sector.pitchwise = f.pitchwise;
    sector.axial = f.axial;
    mesh_ = generate_annular_sector(sector);
    sector_count_ = f.blades;
  } else {
    mesh_ = generate_box(f.nx, f.ny, f.nz, f.lx, f.ly, f.lz);
  }
  mesh_.block_names = {"air"};
  FlowSetup setup;
  GasBlock b;
  b.name = "air";
  b.material = {f.gamma, f.gas_constant};
  b.q_linear = f.q_linear;
  b.q_quadratic = f.q_quadratic;
  b.hourglass_q = f.hourglass_q;
  for (Index e = 0; e < mesh_.num_elements(); ++e) b.elements.push_back(e);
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
  if (passage) {  // passage (issue 6): the rigid blade is a slip wall, one plane per node (normal averaged over its faces)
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
  }
  solver_ = std::make_unique<LagrangeSolver>(mesh_, std::vector<SolidBlock>{}, study_.rotor.omega(), std::move(setup));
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
  solver_->initialize_gas(rho, e, vx, vy, vz);
}

RunSummary FlowStudy::run(const fs::path& out) {
  fs::create_directories(out / "fields");
  Progress progress(quiet_, study_.output.progress_interval_s);
  RunSummary summary;
  summary.dt_min = INFINITY;
  LagrangeSolver& s = *solver_;
  const TimeStepController tc{study_.time.cfl, study_.time.dt_max_s, study_.time.growth};
  const double omega = study_.rotor.omega();
  const FlowBoundaries& bc = s.boundaries();
  const double sector = sector_count_;  // whole annulus = N sectors (1 for a box)
  nlohmann::json run_json = run_record_header(provenance_, mesh_);
  run_json["kind"] = "flow";
  auto write_fields = [&](const std::string& name) {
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
    write_vtu(out / "fields" / (name + ".vtu"), mesh_, c.x, c.y, c.z,
              {{"velocity", 3, &vel, true}, {"density", 1, &rho, false}, {"pressure", 1, &p, false}});
  };
  auto write_run_json = [&](const std::string& status, const std::string& error) {
    write_run_record(out, run_json, {status, error, progress.elapsed(), summary.dt_min, summary.dt_max, summary.steps});
  };
  write_vtu(out / "mesh.vtu", mesh_, mesh_.x, mesh_.y, mesh_.z, {});
  const fs::path history_path = out / "history.csv";
  const std::string history_tmp = temp_path(history_path).string();
  std::ofstream hist(history_tmp);
  hist << "# tamale history v1 (flow)\n# case: " << provenance_.case_file << "\n# case_sha256: " << provenance_.case_sha256
       << "\n# energy_total = internal + kinetic at t^{n+1/2} (compatible update)\n";
  hist << "t,step,dt,mass,energy_internal,energy_kinetic,energy_total,ke_loss_remap,mdot_in,mdot_out,pt_in,pt_out,pt_ratio,p_exit\n";
  double ke_loss = 0;
  auto sample = [&](double t, long step, double dt) {
    double mdot_in = 0, mdot_out = 0, pt_in = 0, pt_out = 0;
    if (bc.inflow.active()) face_flow(s, bc.inflow.faces, omega, mdot_in, pt_in);
    if (bc.outflow.active()) face_flow(s, bc.outflow.faces, omega, mdot_out, pt_out);
    mdot_in = -mdot_in * sector;  // outward normal: inflow is negative
    mdot_out *= sector;
    const double ie = s.gas_internal_energy(), ke = s.kinetic_energy();
    hist << num(t) << ',' << step << ',' << num(dt) << ',' << num(s.gas_mass() * sector) << ',' << num(ie) << ','
         << num(ke) << ',' << num(ie + ke) << ',' << num(ke_loss) << ',' << num(mdot_in) << ',' << num(mdot_out) << ','
         << num(pt_in) << ',' << num(pt_out) << ',' << num(pt_in > 0 ? pt_out / pt_in : 0.0) << ','
         << num(bc.outflow.pressure) << '\n';
  };
  // Line probes: every requested time (the end time when none) lands on a step boundary via the step controller.
  std::vector<std::pair<double, int>> probe_times;
  for (std::size_t i = 0; i < flow_.lines.size(); ++i) {
    if (flow_.lines[i].times.empty()) probe_times.emplace_back(study_.time.end_s, static_cast<int>(i));
    for (double t : flow_.lines[i].times) probe_times.emplace_back(t, static_cast<int>(i));
  }
  std::sort(probe_times.begin(), probe_times.end());
  std::ostringstream lines;
  lines << line_csv_header() << '\n';
  std::size_t next_probe = 0;
  auto probe = [&](double t) {
    while (next_probe < probe_times.size() && probe_times[next_probe].first <= t * (1 + 1e-12)) {
      for (const LineSample& q : sample_line(s, flow_.lines[probe_times[next_probe].second]))
        lines << probe_times[next_probe].second << ',' << num(t) << ',' << num(q.x) << ',' << num(q.y) << ',' << num(q.z)
              << ',' << num(q.s) << ',' << num(q.rho) << ',' << num(q.p) << ',' << num(q.e) << ',' << num(q.ux) << ','
              << num(q.uy) << ',' << num(q.uz) << '\n';
      ++next_probe;
    }
  };
  const double t_end = study_.time.end_s, dt_hist = study_.output.history_interval_s;
  double t = 0, dt_prev = 0;
  long step = 0, next_sample = 1;
  sample(0.0, 0, 0.0);
  probe(0.0);
  write_fields("step_000000");
  progress.start_phase(0.0);
  while (t < t_end) {
    double dt = tc.next(s.stable_dt(), dt_prev, t, t_end);
    if (next_probe < probe_times.size() && t + dt > probe_times[next_probe].first && probe_times[next_probe].first > t)
      dt = probe_times[next_probe].first - t;  // land on the probe time
    if (flow_.inflow_perturbation > 0.0) apply_inflow_perturbation(t + 0.5 * dt);
    if (!s.advance(TimeStepController::half_step(dt, dt_prev), dt, 0.0)) {
      hist.close();
      write_fields("last_good");
      if (fs::exists(history_tmp)) fs::rename(history_tmp, out / "history.failed.csv");
      std::ostringstream msg;
      msg << "flow step " << step << ", t = " << t << " s: element " << s.failed_element()
          << " inverted, emptied or non-finite (last good state in " << (out / "fields/last_good.vtu").string() << ")";
      write_run_json("failed", msg.str());
      throw SimulationError(msg.str());
    }
    ke_loss += s.last_remap().kinetic_loss;
    if (flow_.consistency) advance_consistency(dt);
    t += dt;
    dt_prev = dt;
    ++step;
    summary.dt_min = std::min(summary.dt_min, dt);
    summary.dt_max = std::max(summary.dt_max, dt);
    while (next_sample * dt_hist <= t * (1 + 1e-12)) {
      sample(t, step, dt);
      ++next_sample;
    }
    probe(t);
    progress.report("flow", t, t_end, step, dt);
  }
  hist.close();
  commit_file(history_path);
  write_text_file(out / "line.csv", lines.str());
  write_fields("final");
  summary.steps = step;
  summary.wall_s = progress.elapsed();
  run_json["ke_loss_remap_J"] = ke_loss;
  if (flow_.consistency) {
    const ConsistencyState c = inflow_state();
    run_json["consistency"] = {{"exit_pressure_Pa", bc.outflow.pressure},
                               {"exit_pressure_initial_Pa", flow_.outflow_pressure},
                               {"inflow_pressure_specified_Pa", bc.inflow.pressure},
                               {"inflow_density_specified", bc.inflow.density},
                               {"inflow_energy_specified", bc.inflow.energy},
                               {"inflow_elements_density_mean", c.density},
                               {"inflow_elements_energy_mean", c.energy},
                               {"inflow_elements_pressure_mean_Pa", c.pressure},
                               {"time_constant_s", flow_.consistency_time_s}};
  }
  run_json["ns_per_element_step"] = step > 0 ? 1e9 * summary.wall_s / (static_cast<double>(step) * mesh_.num_elements()) : 0.0;
  write_run_json("ok", "");
  return summary;
}

// passage (issue 6)
HexMesh build_passage_mesh(const StudyConfig& study, const FlowConfig& flow) {
  PassageSpec spec = flow.passage;
  spec.blades = study.rotor.blades;
  return generate_passage(study.blade, study.mesh, spec);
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
