// BladeStudy: dynamic relaxation, impulse phase, run-directory output.
#include "solver/driver.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string_view>

#include "solver/core/error.hpp"
#include "solver/core/log.hpp"
#include "solver/io/restart.hpp"
#include "solver/io/run_writer.hpp"
#include "solver/io/vtu_io.hpp"
#include "solver/modal/modal.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/time/dynamic_relaxation.hpp"
#include "solver/time/every.hpp"
#include "solver/time/impulse.hpp"
#include "solver/time/time_step.hpp"
#include "tamale_version.hpp"

namespace tamale {

namespace fs = std::filesystem;

namespace {

// Mid-surface node count of the default 19 × 14 mesh: the force per node of eqs. (20)-(21) is f on that mesh.
constexpr double kDefaultMidNodes = 20.0 * 15.0;

Index single_node(const HexMesh& mesh, const std::string& name) {
  const auto& s = mesh.node_set(name);
  if (s.size() != 1)
    throw InputError("mesh node set '" + name + "' must hold exactly one node (it has " + std::to_string(s.size()) + ")");
  return s.front();
}

std::string csv_number(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

}  // namespace

HexMesh build_study_mesh(const StudyConfig& c, const fs::path& case_dir) {
  if (!c.mesh.file.empty()) {
    fs::path p = c.mesh.file;
    if (p.is_relative()) p = case_dir / p;
    return read_vtu(p);
  }
  return generate_blade(c.blade, c.mesh);
}

std::vector<SolidBlock> make_solid_blocks(const HexMesh& mesh, const StructureConfig& s) {
  std::vector<SolidBlock> blocks(mesh.block_names.size());
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    blocks[b].name = mesh.block_names[b];
    blocks[b].material = LinearElastic::from_engineering(s.material.youngs_modulus, s.material.poisson_ratio, s.material.density);
    blocks[b].hourglass = s.hourglass;
    blocks[b].hourglass_q = s.hourglass_q;
    blocks[b].hourglass_orthogonal = s.hourglass_orthogonal;
    blocks[b].q_linear = s.shock_q_linear;
    blocks[b].q_quadratic = s.shock_q_quadratic;
  }
  for (Index e = 0; e < mesh.num_elements(); ++e) blocks[mesh.block[e]].elements.push_back(e);
  std::erase_if(blocks, [](const SolidBlock& b) { return b.elements.empty(); });
  return blocks;
}

TipProbes TipProbes::from_mesh(const HexMesh& m) {
  TipProbes p;
  p.le = single_node(m, "tip_le");
  p.mid = single_node(m, "tip_mid");
  p.te = single_node(m, "tip_te");
  const Vec3 c{m.x[p.te] - m.x[p.le], m.y[p.te] - m.y[p.le], m.z[p.te] - m.z[p.le]};
  const double r = std::hypot(m.x[p.mid], m.y[p.mid]);
  const Vec3 er{m.x[p.mid] / r, m.y[p.mid] / r, 0.0};
  Vec3 n{er[1] * c[2] - er[2] * c[1], er[2] * c[0] - er[0] * c[2], er[0] * c[1] - er[1] * c[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0)) throw InputError("tip chord is radial or of zero length: cannot define the normal to the tip chord");
  const Vec3 etheta{-er[1], er[0], 0.0};
  const double sign = (n[0] * etheta[0] + n[1] * etheta[1]) > 0 ? -1.0 : 1.0;
  for (double& v : n) v *= sign / len;
  p.normal = n;
  return p;
}

double TipProbes::normal_displacement(const NodeFields& f, Index n) const {
  return (f.cur.x[n] - f.x0[n]) * normal[0] + (f.cur.y[n] - f.y0[n]) * normal[1] + (f.cur.z[n] - f.z0[n]) * normal[2];
}

void set_impulse_shape(const HexMesh& mesh, const ImpulseConfig& im, const TipProbes& probes, NodeFields& nodes) {
  std::fill(nodes.ex.begin(), nodes.ex.end(), 0.0);
  std::fill(nodes.ey.begin(), nodes.ey.end(), 0.0);
  std::fill(nodes.ez.begin(), nodes.ez.end(), 0.0);
  if (im.mode == ImpulseMode::None) return;
  const auto& mid = mesh.node_set("mid_thickness");
  auto span = mesh.point_fields.find("span_coordinate");
  auto chord = mesh.point_fields.find("chord_coordinate");
  if (span == mesh.point_fields.end() || chord == mesh.point_fields.end())
    throw InputError("the mesh lacks the point data span_coordinate/chord_coordinate that the impulse of eqs. (20)-(21) needs");
  const double scale = im.scale_with_mesh ? kDefaultMidNodes / static_cast<double>(mid.size()) : 1.0;
  const double f = im.force_n * scale, ft = im.torsion_force_n * scale;
  for (Index n : mid) {
    const double y = span->second[n], xi = chord->second[n];
    const double shape = 1.0 - std::cos(y * std::numbers::pi / 2.0);  // eq. (20)
    double a = 0.0;
    if (im.mode == ImpulseMode::Bending || im.mode == ImpulseMode::Both) a += f * shape;
    if (im.mode == ImpulseMode::Torsion || im.mode == ImpulseMode::Both) a += ft * shape * xi;  // eq. (21)
    nodes.ex[n] = a * probes.normal[0];
    nodes.ey[n] = a * probes.normal[1];
    nodes.ez[n] = a * probes.normal[2];
  }
}

BladeStudy::BladeStudy(StudyConfig config, HexMesh mesh, RunProvenance provenance, bool quiet)
    : config_(std::move(config)), mesh_(std::move(mesh)), provenance_(std::move(provenance)), quiet_(quiet) {
  probes_ = TipProbes::from_mesh(mesh_);
  solver_ = std::make_unique<LagrangeSolver>(mesh_, make_solid_blocks(mesh_, config_.structure), config_.rotor.omega());
  for (Index n : mesh_.node_set("hub")) solver_->nodes().fixed[n] = 7;  // clamped hub (p. 6)
  set_impulse_shape(mesh_, config_.impulse, probes_, solver_->nodes());
  if (!config_.restart_file.empty()) {
    fs::path file = config_.restart_file;
    if (file.is_relative()) file = fs::path(provenance_.case_file).parent_path() / file;
    load_restart(file);
  }
}

namespace {

/// The blade's field dumps (displacement, velocity, stress, von Mises, density, element colours) through the run's
/// writer; the buffers are allocated once.
class BladeFields {
 public:
  BladeFields(const HexMesh& mesh, const LagrangeSolver& s) : mesh_(mesh), solver_(s) {
    const Index nn = mesh.num_nodes(), ne = mesh.num_elements();
    disp_.resize(3 * nn);
    vel_.resize(3 * nn);
    stress_.resize(6 * ne);
    vm_.resize(ne);
    rho_.resize(ne);
    color_.assign(ne, -1);
    for (const auto& b : s.blocks())
      for (Index e : b.elements) color_[e] = b.coloring.color_of()[e];
  }
  const std::vector<int>& colors() const { return color_; }
  void write(RunWriter& run, const std::string& name, double t, bool index = true) {
    const NodeFields& n = solver_.nodes();
    for (Index i = 0; i < mesh_.num_nodes(); ++i) {
      disp_[3 * i] = n.cur.x[i] - n.x0[i];
      disp_[3 * i + 1] = n.cur.y[i] - n.y0[i];
      disp_[3 * i + 2] = n.cur.z[i] - n.z0[i];
      vel_[3 * i] = n.cur.vx[i];
      vel_[3 * i + 1] = n.cur.vy[i];
      vel_[3 * i + 2] = n.cur.vz[i];
    }
    const ElementState& s = solver_.elements().cur;
    for (Index e = 0; e < mesh_.num_elements(); ++e) {
      const double v[6] = {s.sxx[e], s.syy[e], s.szz[e], s.sxy[e], s.syz[e], s.szx[e]};
      std::copy(v, v + 6, stress_.begin() + 6 * e);
      vm_[e] = std::sqrt(0.5 * ((v[0] - v[1]) * (v[0] - v[1]) + (v[1] - v[2]) * (v[1] - v[2]) + (v[2] - v[0]) * (v[2] - v[0])) +
                         3.0 * (v[3] * v[3] + v[4] * v[4] + v[5] * v[5]));
      rho_[e] = solver_.elements().mass[e] / s.volume[e];
    }
    run.write_fields(name, t, mesh_, n.cur.x, n.cur.y, n.cur.z,
                     {{"displacement", 3, &disp_, true}, {"velocity", 3, &vel_, true}, {"stress", 6, &stress_, false},
                      {"von_mises", 1, &vm_, false}, {"density", 1, &rho_, false}},
                     color_, index);
  }

 private:
  const HexMesh& mesh_;
  const LagrangeSolver& solver_;
  std::vector<double> disp_, vel_, stress_, vm_, rho_;
  std::vector<int> color_;
};

}  // namespace

namespace {

nlohmann::json relax_record(const RelaxationResult& res, const RelaxConfig& c) {
  nlohmann::json j = {{"converged", res.converged},     {"stops", res.stops},
                      {"steps", res.steps},             {"time_s", res.time_s},
                      {"final_peak_ratio", res.final_peak_ratio}, {"tolerance", c.tolerance},
                      {"residual", res.residual},     {"residual_tolerance", c.residual_tolerance}};
  if (c.damped) {
    j["damping_frequency_hz"] = res.omega1 / (2.0 * std::numbers::pi);
    j["damping_frequency_from"] = c.damping_frequency_hz > 0 ? "relax.damping_frequency_hz" : "modal analysis at release";
  }
  return j;
}

}  // namespace

RelaxConfig resolved_relax(const RelaxConfig& c, const LagrangeSolver& s) {
  RelaxConfig r = c;
  if (r.damped && !(r.damping_frequency_hz > 0)) r.damping_frequency_hz = lowest_frequency_hz(s);
  return r;
}

RunSummary BladeStudy::run(const fs::path& out) {
  fs::create_directories(out);
  Progress progress(quiet_, config_.output.progress_interval_s);
  RunSummary summary;
  LoopState& L = loop_;
  const bool restarted = !restart_from_.empty();
  L.rpm = config_.rotor.rpm;
  if (!restarted) L.dt_min = INFINITY;
  LagrangeSolver& s = *solver_;
  const TimeStepController tc{config_.time.cfl, config_.time.dt_max_s, config_.time.growth};
  RunWriter run(out, run_record_header(provenance_, mesh_));
  BladeFields fields(mesh_, s);
  run.write_mesh(mesh_, s.nodes().x0, s.nodes().y0, s.nodes().z0, fields.colors());
  nlohmann::json relax_json = nlohmann::json::object();
  nlohmann::json& run_json = run.record();
  run_json["mesh"]["colors"] = s.blocks().empty() ? 0 : s.blocks().front().coloring.num_colors();
  run_json["tip_normal"] = probes_.normal;
  if (restarted)
    run_json["restart"] = {{"from_file", restart_from_.string()}, {"from_t_s", L.t}, {"from_step", L.step},
                           {"from_case_sha256", restart_from_sha_}};
  auto outcome = [&](const std::string& status, const std::string& error) {
    run_json["relax"] = relax_json;
    return RunOutcome{status, error, progress.elapsed(), L.dt_min, L.dt_max, L.step};
  };
  auto fail = [&](const std::string& phase, long step, double t) {
    fields.write(run, "last_good", t, false);
    std::ostringstream msg;
    msg << phase << " step " << step << ", t = " << t << " s: element " << s.failed_element()
        << " inverted or non-finite (last good state in " << (out / RunWriter::field_file("last_good")).string() << ")";
    run.fail(msg.str(), outcome("failed", msg.str()));
  };
  auto tip_record = [&](const RelaxReport& r) {
    run_json["steady_tip_normal_displacement_m"] = {
        {"leading_edge", r.tip_normal_m[0]}, {"midchord", r.tip_normal_m[1]}, {"trailing_edge", r.tip_normal_m[2]}};
  };

  // Dynamic relaxation (p. 6): the blade released under centripetal load, "numerically stopped" (velocities zeroed)
  // at every kinetic-energy peak until the peaks die away. A continued run has its state (and its report) already.
  RelaxReport& rr = relax_;
  if (restarted) {
    if (rr.ran) relax_json = relax_record(rr.result, config_.relax);
    tip_record(rr);
  } else if (config_.rotor.rpm > 0 && config_.relax.enabled) {
    rr.ran = true;
    RunRecordFile relax_csv(out / "relax.csv");
    std::ostream& rcsv = relax_csv.rows();
    rcsv << "t,step,energy_kinetic,tip_le_normal\n";
    progress.start_phase(0.0);
    bool ok = true;
    rr.result = relax_dynamically(s, tc, resolved_relax(config_.relax, s), ok, [&](double t, long step) {
      if (step % 20 == 0)
        rcsv << csv_number(t) << ',' << step << ',' << csv_number(s.last_work().kinetic) << ','
             << csv_number(probes_.normal_displacement(s.nodes(), probes_.le)) << '\n';
      progress.report("relax", t, config_.relax.max_time_s, step, s.stable_dt());
    });
    const RelaxationResult& res = rr.result;
    if (!ok) {
      relax_csv.keep_as_failed();
      fail("relaxation", res.steps, res.time_s);
    }
    relax_csv.commit();
    rr.tip_normal_m[0] = probes_.normal_displacement(s.nodes(), probes_.le);
    rr.tip_normal_m[1] = probes_.normal_displacement(s.nodes(), probes_.mid);
    rr.tip_normal_m[2] = probes_.normal_displacement(s.nodes(), probes_.te);
    relax_json = relax_record(res, config_.relax);
    tip_record(rr);
    std::ostringstream m;
    m << "relaxation: " << (res.converged ? "converged" : "NOT converged") << " after " << res.stops << " stops, "
      << res.steps << " steps, " << res.time_s * 1e3 << " ms; peak ratio " << res.final_peak_ratio << ", residual "
      << res.residual << "; tip LE normal "
      << rr.tip_normal_m[0] * 100 << " cm";
    progress.message(m.str());
    if (!res.converged) {
      run.write_record(outcome("failed", m.str()));
      throw SimulationError(m.str() + " (raise relax.max_time_s or relax.tolerance)");
    }
    // The relaxed state at t = 0: another impulse study of this blade starts from it (--restart DIR/relaxed.bin).
    save_restart(out / "relaxed.bin", {});
  } else {
    tip_record(rr);
  }
  summary.relax = rr;

  // Impulse phase.
  std::ostream& hist = run.open_history("history.csv");
  hist << "# tamale history v1\n# case: " << provenance_.case_file << "\n# case_sha256: " << provenance_.case_sha256
       << "\n# medium: vacuum\n";
  if (restarted)
    hist << "# restart: " << restart_from_.string() << " at t = " << csv_number(L.t) << " s, step " << L.step
         << (history_rows_.empty() ? " (rows continue after it)\n" : " (the rows up to it are that run's record)\n");
  write_blade_history_metadata(hist, config_);
  hist << "t,step,dt,tip_le_normal,tip_mid_normal,tip_te_normal,energy_kinetic,energy_internal,energy_strain,"
          "work_hourglass,work_external,work_body,energy_balance\n";
  // The rows of a continued run's history: the record before its restart time (from restart.bin), then its own;
  // every restart.bin carries the rows so far.
  run.history_file().mark_rows();
  hist << std::string_view(history_rows_.data(), history_rows_.size());
  std::ostringstream row;
  auto sample = [&](double ts, double t_now, long step, double dt) {
    // Positions at ts inside the step just taken: x(ts) = x^{n+1} − (t^{n+1} − ts) u^{n+1/2} (exact for eq. 18).
    const NodeFields& n = s.nodes();
    const double back = t_now - ts;
    auto disp = [&](Index i) {
      return (n.cur.x[i] - back * n.cur.vx[i] - n.x0[i]) * probes_.normal[0] +
             (n.cur.y[i] - back * n.cur.vy[i] - n.y0[i]) * probes_.normal[1] +
             (n.cur.z[i] - back * n.cur.vz[i] - n.z0[i]) * probes_.normal[2];
    };
    const double strain = s.strain_energy();
    row.str("");
    row << csv_number(ts) << ',' << step << ',' << csv_number(dt) << ',' << csv_number(disp(probes_.le)) << ','
        << csv_number(disp(probes_.mid)) << ',' << csv_number(disp(probes_.te)) << ',' << csv_number(L.ke) << ','
        << csv_number(L.e_int) << ',' << csv_number(strain) << ',' << csv_number(L.w_hg) << ',' << csv_number(L.w_ext)
        << ',' << csv_number(L.w_body) << ',' << csv_number(L.ke - L.ke0 + L.e_int + L.w_hg - L.w_ext - L.w_body)
        << '\n';
    hist << row.str();
  };
  auto step_name = [](long step) {
    std::ostringstream name;
    name << "step_" << std::setw(6) << std::setfill('0') << step;
    return name.str();
  };
  const double t_end = config_.time.end_s, dt_hist = config_.output.history_interval_s;
  const double dt_fields = config_.output.fields_interval_s;
  // Checkpoints (issue 15): restart.bin every output.restart_interval_s, the step landing on each as on the end time
  // (the controller's two-equal-steps rule), so a run stopped at t1 and continued is the run that passed t1.
  Every checkpoints(config_.output.restart_interval_s, L.t);
  if (L.step == 0) {  // from the start, or from relaxed.bin (t = 0): the first row and the energy reference
    L.ke0 = L.ke = s.kinetic_energy();
    sample(0.0, 0.0, 0, 0.0);
  }
  fields.write(run, step_name(L.step), L.t);
  const long first_step = L.step;
  progress.start_phase(L.t);
  while (L.t < t_end) {
    const double target = checkpoints.interval > 0 ? std::min(t_end, checkpoints.time()) : t_end;
    const double dt = tc.next(s.stable_dt(), L.dt_prev, L.t, target);
    const double load = impulse_weight(L.t, L.dt_prev, dt, config_.impulse.duration_s);
    if (!s.advance(TimeStepController::half_step(dt, L.dt_prev), dt, load)) fail("impulse phase", L.step, L.t);
    const StepWork& w = s.last_work();
    L.ke = w.kinetic;
    L.e_int -= w.stress;
    L.w_hg -= w.hourglass;
    L.w_ext += w.external;
    L.w_body += w.body;
    const double t_new = L.t + dt;
    ++L.step;
    L.dt_min = std::min(L.dt_min, dt);
    L.dt_max = std::max(L.dt_max, dt);
    const double eps = 1e-9 * dt;
    while (L.next_sample * dt_hist <= t_new + eps) {
      sample(std::min(L.next_sample * dt_hist, t_new), t_new, L.step, dt);
      ++L.next_sample;
    }
    if (dt_fields > 0 && L.next_field * dt_fields <= t_new + eps) {
      fields.write(run, step_name(L.step), t_new);
      L.last_field_step = L.step;
      while (L.next_field * dt_fields <= t_new + eps) ++L.next_field;
    }
    L.t = t_new;
    L.dt_prev = dt;
    progress.report("impulse", L.t, t_end, L.step, dt);
    if (checkpoints.due(L.t)) {
      checkpoints.skip_to(L.t);
      if (L.t < t_end) save_restart(out / "restart.bin", run.history_file().rows_since_mark());
    }
  }
  progress.report("impulse", L.t, t_end, L.step, L.dt_prev, true);
  const std::vector<char> rows = run.history_file().rows_since_mark();
  run.history_file().commit();
  if (L.last_field_step != L.step && L.step != first_step) fields.write(run, step_name(L.step), L.t);
  run.write_field_index();
  save_restart(out / "restart.bin", rows);  // the end state: a longer record continues from it
  summary.steps = L.step;
  summary.dt_min = L.dt_min;
  summary.dt_max = L.dt_max;
  summary.wall_s = progress.elapsed();
  const long taken = L.step - first_step;
  run_json["t_end_s"] = L.t;
  run_json["energy"] = {{"kinetic_final", L.ke},     {"internal_final", L.e_int}, {"hourglass_work", L.w_hg},
                        {"external_work", L.w_ext}, {"body_work", L.w_body},
                        {"balance", L.ke - L.ke0 + L.e_int + L.w_hg - L.w_ext - L.w_body}};
  run_json["ns_per_element_step"] =
      taken > 0 ? 1e9 * summary.wall_s / (static_cast<double>(taken) * mesh_.num_elements()) : 0.0;
  run.write_record(outcome("ok", ""));
  return summary;
}

// restart.bin / relaxed.bin: the loop state, the relaxation's report, then the solver's (docs/run-directory.md).
// The report is written field by field (a struct's padding bytes would make two equal states differ on disk).
void BladeStudy::save_restart(const fs::path& file, const std::vector<char>& history_rows) const {
  std::ostringstream payload(std::ios::binary);
  state_io::put(payload, "blade.loop", loop_);
  const RelaxationResult& r = relax_.result;
  const std::vector<double> relax{relax_.ran ? 1.0 : 0.0, r.converged ? 1.0 : 0.0, static_cast<double>(r.stops),
                                  static_cast<double>(r.steps), r.time_s, r.final_peak_ratio, r.residual,
                                  relax_.tip_normal_m[0], relax_.tip_normal_m[1], relax_.tip_normal_m[2], r.omega1};
  state_io::put(payload, "blade.relax", relax);
  state_io::put(payload, "blade.history", history_rows);
  solver_->save_state(payload);
  write_restart_file(file, {mesh_.num_nodes(), mesh_.num_elements(), provenance_.case_sha256, loop_.t, loop_.step},
                     payload.str());
}

void BladeStudy::load_restart(const fs::path& file) {
  std::string payload;
  const RestartHeader h = read_restart_file(file, mesh_.num_nodes(), mesh_.num_elements(), payload);
  std::istringstream in(payload, std::ios::binary);
  std::vector<double> relax(11);
  try {
    state_io::get(in, "blade.loop", loop_);
    state_io::get(in, "blade.relax", relax);
    state_io::get(in, "blade.history", history_rows_, true);
    solver_->load_state(in);
  } catch (const InputError& e) {
    throw InputError(file.string() + ": " + e.what() + " (a restart file of a blade run is needed; flow runs " +
                     "continue only as flow cases)");
  }
  relax_.ran = relax[0] != 0;
  relax_.result.converged = relax[1] != 0;
  relax_.result.stops = static_cast<int>(relax[2]);
  relax_.result.steps = static_cast<long>(relax[3]);
  relax_.result.time_s = relax[4];
  relax_.result.final_peak_ratio = relax[5];
  relax_.result.residual = relax[6];
  std::copy(relax.begin() + 7, relax.begin() + 10, relax_.tip_normal_m);
  relax_.result.omega1 = relax[10];
  // The impulse's load shape is the case's, not the state's: a torsion study continued from a bending run's
  // relaxed.bin takes eqs. (20)-(21) of its own impulse.* keys.
  set_impulse_shape(mesh_, config_.impulse, probes_, solver_->nodes());
  if (loop_.rpm != config_.rotor.rpm)
    throw InputError(file.string() + ": the restart state is of the blade at " + csv_number(loop_.rpm) +
                     " rev/min; this case runs at rotor.rpm = " + csv_number(config_.rotor.rpm) +
                     " (its relaxed deflection and prestress are of that speed: restart from a run at this speed)");
  if (!(config_.time.end_s > loop_.t))
    throw InputError(file.string() + ": the restart state is at t = " + csv_number(loop_.t) + " s; time.end_s = " +
                     csv_number(config_.time.end_s) + " s must be later");
  restart_from_ = file;
  restart_from_sha_ = h.case_sha256;
}

}  // namespace tamale
