// A gas (flow) run on a box or an annular sector of hexahedra: mesh, boundaries and initial state from the case file, the time loop
// (Lagrange step, relaxation, advection), history.csv with the gas diagnostics, line.csv probes, fields, run.json,
// restart.bin (and a continuation from one), the steadiness criterion, and surface_pressure.csv of a passage.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "solver/driver.hpp"
#include "solver/io/flow_config.hpp"

namespace tamale {

/// passage (issue 6): the blade and air mesh of a fluid.mesh.kind = "passage" case (generate_passage with [blade],
/// [mesh], [rotor].blades and the fluid.mesh passage keys).
HexMesh build_passage_mesh(const StudyConfig& study, const FlowConfig& flow);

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
    std::int64_t step = 0;
  };
  /// One history sample of the steadiness measures (the window of time.steady_window_s).
  struct SteadySample {
    double t, residual, mdot_mismatch, pt_ratio;
  };
  LoopState loop_;
  std::vector<SteadySample> window_;
  std::filesystem::path restart_from_;  ///< the file this run continued from (empty: from the initial state)
  std::string restart_from_sha_;        ///< case SHA-256 of the run that wrote it
  double residual_rate_ = 1.0;          ///< flow-through rate (|u|₀ + c₀)/L normalising the residual [1/s]
  std::vector<double> rho_before_;      ///< element densities before a sampled step [kg/m³]
  void save_restart(const std::filesystem::path& file) const;
  void load_restart(const std::filesystem::path& file);
  void apply_inflow_perturbation(double t);
  ConsistencyState inflow_state() const;
  void advance_consistency(double dt);
};

}  // namespace tamale
