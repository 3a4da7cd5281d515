// A gas (flow) run on a box or an annular sector of hexahedra: mesh, boundaries and initial state from the case file, the time loop
// (Lagrange step, relaxation, advection), history.csv with the gas diagnostics, line.csv probes, fields, run.json.
#pragma once
#include <array>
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
  FlowStudy(StudyConfig study, FlowConfig flow, RunProvenance provenance, bool quiet);
  /// Runs to time.end_s writing `out_dir`; throws SimulationError after writing the last good state on failure.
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
  void apply_inflow_perturbation(double t);
  ConsistencyState inflow_state() const;
  void advance_consistency(double dt);
};

}  // namespace tamale
