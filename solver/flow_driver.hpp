// A gas (flow) run on a box or an annular sector of hexahedra: mesh, boundaries and initial state from the case file, the time loop
// (Lagrange step, relaxation, advection), history.csv with the gas diagnostics, line.csv probes, fields, run.json,
// restart.bin (and a continuation from one), the steadiness criterion, and surface_pressure.csv of a passage.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/core/log.hpp"
#include "solver/driver.hpp"
#include "solver/fsi/reference_motion.hpp"
#include "solver/io/flow_config.hpp"
#include "solver/io/flow_outputs.hpp"
#include "solver/io/run_writer.hpp"

namespace tamale {

/// passage (issue 6): the blade and air mesh of a fluid.mesh.kind = "passage" case (generate_passage with [blade],
/// [mesh], [rotor].blades and the fluid.mesh passage keys).
HexMesh build_passage_mesh(const StudyConfig& study, const FlowConfig& flow);
/// The mesh of a flow case as `tamale mesh` writes it and FlowStudy starts from: the passage's blade and air, the
/// column's solid and gas, or the air's annular sector or box (block "air").
HexMesh build_flow_mesh(const StudyConfig& study, const FlowConfig& flow);

class FlowStudy {
 public:
  /// Builds mesh, boundaries and the initial state; with restart.file, then loads that state (InputError naming the
  /// file if it is missing, damaged, of another mesh, or not before time.end_s).
  FlowStudy(StudyConfig study, FlowConfig flow, RunProvenance provenance, bool quiet);
  /// Runs to time.end_s (or until steady, time.steady_tolerance) writing `out_dir`; throws SimulationError after
  /// writing the last good state on failure.
  RunSummary run(const std::filesystem::path& out_dir);
  const LagrangeSolver& solver() const { return *solver_; }

 private:
  StudyConfig study_;
  FlowConfig flow_;
  RunProvenance provenance_;
  bool quiet_;
  HexMesh mesh_;
  std::unique_ptr<LagrangeSolver> solver_;
  double sector_count_ = 1.0;                   ///< blade count N of an annular sector (1 for a box)
  std::array<std::vector<double>, 3> inflow_base_;  ///< inflow velocity without the harmonic disturbance [m/s]
  std::vector<Index> inflow_elements_;          ///< elements along the inflow (consistency loop)
  struct ConsistencyState {
    double density = 0, energy = 0, pressure = 0;
  };
  /// The time loop's own state; with the solver's it is all restart.bin holds.
  struct LoopState {
    double t = 0, dt_prev = 0, ke_loss = 0;  ///< [s], [s], remap kinetic-energy loss so far [J]
    double dt_first = 0;  ///< stable time step before the first step of the run (time.dt_min_ratio) [s]
    std::int64_t step = 0;
  };
  /// One history sample of the steadiness measures (the window of time.steady_window_s).
  struct SteadySample {
    double t, residual, mdot_mismatch, pt_ratio;
  };
  /// The history's flow columns of this run, for run.json's time_average (a passage flow can keep a small limit cycle;
  /// its mean over whole periods is the steady state the paper reports).
  static constexpr std::array<const char*, 7> kAveraged{"mdot_in", "mdot_out", "pt_in", "pt_out", "pt_ratio", "p_exit",
                                                        "efficiency"};
  /// What one run() writes as it goes, and the record it ends with.
  /// The flow columns of each history row: t [s] and kAveraged.
  using AveragedRows = std::vector<std::array<double, 1 + kAveraged.size()>>;
  /// What one run() writes as it goes, and the record it ends with.
  struct RunOutputs {
    explicit RunOutputs(RunWriter writer) : run(std::move(writer)) {}
    RunWriter run;  ///< the run directory: history (or steady.csv), field dumps and their index, run.json
    std::vector<std::pair<double, int>> probe_times;  ///< line probes: (time [s], index in flow.lines), by time
    std::size_t next_probe = 0;                       ///< the first of probe_times not yet taken
    std::ostringstream lines;                         ///< line.csv so far
    AveragedRows averaged;                            ///< kAveraged of each history row
    double last_residual = 0;                         ///< residual of the last history row
    FlowFields derived;                               ///< buffers of write_fields
    RunSummary summary;
    std::int64_t first_step = 0;  ///< loop_.step when this run started
    std::string dump_prefix = "step";  ///< fields/PREFIX_NNNNNN.vtu of the periodic dumps
  };
  /// The in-flow study's phases before the impulse (issue 12, paper p. 6-7): what they found, kept in restart.bin so
  /// that a run continued from relaxed.bin reports them too.
  struct PrePhases {
    double done = 0;                        ///< 1 once the blade is released and relaxed (t = 0 is the impulse)
    double steady_time_s = 0;               ///< the held-blade phase simulated [s]
    double steady_mdot = 0, steady_pt_ratio = 0;  ///< its mean over output.average_window_s
    double relaxed_mdot = 0, relaxed_pt_ratio = 0;  ///< the relaxation's mean over its last average_window_s
    double relax_converged = 0, relax_stops = 0, relax_steps = 0, relax_time_s = 0, relax_peak_ratio = 0,
           relax_residual = 0;
    double tip_normal_m[3] = {0, 0, 0};     ///< relaxed LE, mid-chord, TE displacement normal to the tip chord (Table 3)
    double wall_s = 0;                      ///< wall time of the phases [s]
  };
  PrePhases pre_;
  double relax_frequency_hz_ = 0;  ///< relax.method = damped: the frequency its damping was critical for (this run) [Hz]
  /// The held-blade steady phase (steady.csv) and the relaxation of the released blade (relax.csv), then relaxed.bin:
  /// the state at t = 0 of the impulse, from which other studies can start (--restart DIR/relaxed.bin).
  void run_pre_phases(const std::filesystem::path& out, Progress& progress);
  /// Holds every blade node (the blade at rest in the flow) or releases it to the clamp on its hub.
  void hold_blade(bool held);
  void follow_structure(bool on);
  /// The time loop from loop_.t to `t_end`: history rows, probes, dumps, checkpoints every `checkpoint_interval_s`
  /// (0: none), the steadiness stop; returns (converged, converged_at).
  std::pair<bool, double> march(RunOutputs& o, Progress& progress, const char* label, double t_end,
                                double checkpoint_interval_s);
  /// What every step adds besides the solver's: the remap loss, the coupled energy account, the consistency loop.
  void account_step(double dt);
  nlohmann::json pre_phases_json() const;
  /// The blade's out-of-balance force relative to its centripetal load: internal and centripetal forces on the blade
  /// nodes plus the air's force on each slave node, its part normal to the slave's surfaces carried to the master face
  /// nodes by the bilinear weights (what the slide surface transmits at rest); the relaxation's force test.
  double blade_out_of_balance() const;
  std::vector<std::vector<std::array<Index, 4>>> slide_faces_;  ///< master faces of each slide-surface side
  /// The coupled model (issue 11): energy of the solid and the interface work, summed over the steps (restart state).
  struct CoupledEnergy {
    double initial = 0;          ///< total energy at t = 0 [J]
    double solid_internal = 0;   ///< −Σ stress work on the solid nodes: its internal energy [J]
    double solid_hourglass = 0;  ///< −Σ hourglass work on the solid: dissipated by eq. (15) [J]
    double body = 0;             ///< work of the centripetal body force on solid and gas [J]
    double interface = 0;        ///< work of the air on the blade through the slide surface [J]
    double slide_loss = 0;       ///< −(work on masters + work on slaves): the gap-closing loss [J]
    double external = 0;         ///< work of the impulse (eqs. 20-21) on the blade [J]
    double open = 0;             ///< work on the air at the open boundaries (pressure, dampers, inflow velocity) [J]
    double advected = 0;         ///< internal + kinetic energy advected in through them, less out [J]
    double power = 0;            ///< interface power of the last step [W]
  };
  bool coupled_ = false;
  CoupledEnergy energy_;
  std::unique_ptr<ReferenceMotion> follower_;
  TipProbes probes_;            ///< passage: the blade's tip probes
  const SlideSurface* slide_ = nullptr;  ///< the coupled model's slide surface (owned by the solver)
  Index interface_probe_ = -1;  ///< column: the solid's end node
  /// Builds the solid block, the clamp, the slide surface and the air's blade-following reference of a coupled model.
  void build_coupling(FlowSetup& setup, std::vector<SolidBlock>& solids);
  void attach_slide_surface();
  double coupled_total_energy() const;
  LoopState loop_;
  std::vector<SteadySample> window_;
  std::filesystem::path restart_from_;  ///< the file this run continued from (empty: from the initial state)
  std::string restart_from_sha_;        ///< case SHA-256 of the run that wrote it
  std::vector<char> history_rows_;      ///< the rows of the record this run continues (from restart.bin)
  double residual_rate_ = 1.0;          ///< flow-through rate (|u|₀ + c₀)/L normalising the residual [1/s]
  std::vector<double> rho_before_;      ///< element densities before a sampled step [kg/m³]
  /// Creates `out` and writes what is known before the first step: run.json's header, mesh.vtu, the history's header
  /// lines (HISTORY_NAME: the file stays open), the field dumps indexed by PVD_NAME; sorts the line-probe times.
  RunOutputs open_outputs(const std::filesystem::path& out, const std::string& history_name = "history.csv",
                          const std::string& pvd_name = "fields.pvd") const;
  /// The CFL factor at time t [s] (time.cfl_start → time.cfl over time.cfl_ramp_s).
  double cfl_at(double t) const;
  /// DIR/fields/NAME.vtu: velocity, density, pressure and the derived flow fields at the solver's current level
  /// (time loop_.t), listed in DIR/fields.pvd.
  void write_fields(RunOutputs& o, const std::string& name) const;
  /// write_fields as fields/step_NNNNNN.vtu, NNNNNN = loop_.step.
  void write_step_fields(RunOutputs& o) const;
  /// How the run went so far (status "ok" or "failed", error text), for run.json.
  RunOutcome outcome(const RunOutputs& o, const Progress& progress, const std::string& status,
                     const std::string& error) const;
  /// One history.csv row at the solver's current level (also kept for time_average); returns its steadiness measures.
  SteadySample sample_history(RunOutputs& o, double t, std::int64_t step, double dt, double residual) const;
  /// Adds `now` to the steadiness window (window_), drops samples older than time.steady_window_s, and tells whether
  /// the flow is steady over the window.
  bool is_steady(const SteadySample& now);
  /// Takes the line probes due at or before t [s] into line.csv.
  void probe_lines(RunOutputs& o, double t) const;
  /// One line.csv snapshot of output.line[line] at the solver's current state, labelled with time t [s].
  void write_line_snapshot(RunOutputs& o, int line, double t) const;
  /// The failure path of a step the solver refused (or of a collapsed time step: `why` given): fields/last_good.vtu,
  /// history.failed.csv, run.json with status "failed"; throws SimulationError naming the element and step.
  [[noreturn]] void fail_step(RunOutputs& o, const Progress& progress, const std::string& why = "") const;
  /// The end of a run: history.csv, line.csv, fields/final.vtu, restart.bin, surface_pressure.csv of a passage and
  /// run.json with status "ok"; returns the summary.
  RunSummary finish_outputs(RunOutputs& o, const Progress& progress, bool converged, double converged_at) const;
  /// run.json's time_average: mean, min and max of kAveraged over the last output.average_window_s of this run.
  nlohmann::json time_average_json(const RunOutputs& o) const;
  /// run.json's consistency block: the exit pressure the loop reached and the inflow state it matched.
  nlohmann::json consistency_json() const;
  void save_restart(const std::filesystem::path& file, const std::vector<char>& history_rows) const;
  void load_restart(const std::filesystem::path& file);
  void apply_inflow_perturbation(double t);
  ConsistencyState inflow_state() const;
  void advance_consistency(double dt);
};

}  // namespace tamale
