// The blade study: build the mesh and the solver from a StudyConfig, relax to the steady rotating state, impulse the
// blade (eqs. 20-21), march to the end time and write the run directory (docs/run-directory.md).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/io/config.hpp"
#include "solver/io/run_record.hpp"
#include "solver/lagrange/lagrange_step.hpp"
#include "solver/mesh/hex_mesh.hpp"
#include "solver/time/dynamic_relaxation.hpp"

namespace tamale {

/// The mesh of a study: generated from [blade]/[mesh], or read from mesh.file.
HexMesh build_study_mesh(const StudyConfig& config, const std::filesystem::path& case_dir);

/// The tip probes and the unit normal to the tip chord (positive toward −θ: the suction side of a rotor turning
/// toward +θ), from the node sets tip_le, tip_mid, tip_te.
struct TipProbes {
  Index le = -1, mid = -1, te = -1;
  Vec3 normal{};
  static TipProbes from_mesh(const HexMesh& mesh);
  /// Displacement of node `n` from the undeformed position, projected on the tip-chord normal [m].
  double normal_displacement(const NodeFields& f, Index n) const;
};

/// Load shape of eqs. (20)-(21) on the mid-thickness nodes, along the tip-chord normal, at unit amplitude.
void set_impulse_shape(const HexMesh& mesh, const ImpulseConfig& impulse, const TipProbes& probes, NodeFields& nodes);

/// Dynamic-relaxation report (the paper's blade "numerically stopped at several instants").
struct RelaxReport {
  bool ran = false;
  RelaxationResult result;
  double tip_normal_m[3] = {0, 0, 0};  ///< steady LE, mid-chord, TE normal displacement (Table 3)
};

struct RunSummary {
  long steps = 0;
  double wall_s = 0, dt_min = 0, dt_max = 0;
  RelaxReport relax;
};

class BladeStudy {
 public:
  BladeStudy(StudyConfig config, HexMesh mesh, RunProvenance provenance, bool quiet);
  /// Runs relaxation and the impulse phase, writing `out_dir`. Throws SimulationError on failure after writing the
  /// last good state (fields/last_good.vtu), the partial history (history.failed.csv) and run.json (status failed).
  RunSummary run(const std::filesystem::path& out_dir);
  const LagrangeSolver& solver() const { return *solver_; }

 private:
  StudyConfig config_;
  HexMesh mesh_;
  RunProvenance provenance_;
  bool quiet_;
  std::unique_ptr<LagrangeSolver> solver_;
  TipProbes probes_;
};

/// The solid blocks of a mesh for the structure settings (every block is the blade steel for now).
std::vector<SolidBlock> make_solid_blocks(const HexMesh& mesh, const StructureConfig& s);

}  // namespace tamale
