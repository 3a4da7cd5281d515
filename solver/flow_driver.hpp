// A gas (flow) run on a box of hexahedra: mesh, boundaries and initial state from the case file, the time loop
// (Lagrange step, relaxation, advection), history.csv with the gas diagnostics, line.csv probes, fields, run.json.
#pragma once
#include <filesystem>

#include "solver/driver.hpp"
#include "solver/io/flow_config.hpp"

namespace tamale {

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
};

}  // namespace tamale
