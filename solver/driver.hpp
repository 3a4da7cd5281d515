// The blade study: build the mesh and the solver from a StudyConfig, relax to the steady rotating state, impulse the
// blade (eqs. 20-21), march to the end time and write the run directory (docs/run-directory.md).
#pragma once
#include <cstdint>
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
  /// With restart.file, loads that state (restart.bin or relaxed.bin of a blade run of the same mesh; InputError
  /// naming the file otherwise): the run then skips the relaxation and marches on from the saved time.
  BladeStudy(StudyConfig config, HexMesh mesh, RunProvenance provenance, bool quiet);
  /// Runs relaxation and the impulse phase, writing `out_dir`. Throws SimulationError on failure after writing the
  /// last good state (fields/last_good.vtu), the partial history (history.failed.csv) and run.json (status failed).
  RunSummary run(const std::filesystem::path& out_dir);
  const LagrangeSolver& solver() const { return *solver_; }

  /// The impulse phase's own state; with the solver's and the relaxation's report it is all restart.bin holds.
  struct LoopState {
    double t = 0, dt_prev = 0;
    std::int64_t step = 0;
    double ke0 = 0, ke = 0;                                  ///< kinetic energy at t = 0 and after the last step [J]
    double e_int = 0, w_hg = 0, w_ext = 0, w_body = 0;       ///< energy sums of the history's balance [J]
    double dt_min = 0, dt_max = 0;                           ///< of the steps taken so far [s]
    std::int64_t next_sample = 1, next_field = 1, last_field_step = 0;  ///< history and dump counters
    double rpm = 0;  ///< the speed the state is at (a restart at another speed is refused: its relaxed state is not)
  };

 private:
  /// restart.bin / relaxed.bin of a blade run (docs/run-directory.md): the loop state, the relaxation's report, the
  /// history's rows so far, then the solver's state.
  void save_restart(const std::filesystem::path& file, const std::vector<char>& history_rows) const;
  void load_restart(const std::filesystem::path& file);

  StudyConfig config_;
  HexMesh mesh_;
  RunProvenance provenance_;
  bool quiet_;
  std::unique_ptr<LagrangeSolver> solver_;
  TipProbes probes_;
  LoopState loop_;
  RelaxReport relax_;
  std::vector<char> history_rows_;      ///< the rows of the record this run continues (from restart.bin)
  std::filesystem::path restart_from_;  ///< the file this run continued from (empty: from the initial state)
  std::string restart_from_sha_;        ///< case SHA-256 of the run that wrote it
};

/// The relaxation settings of a run: relax.method = "damped" without relax.damping_frequency_hz takes the solid's
/// lowest natural frequency about the solver's current state (modal/modal.hpp; the blade at release).
RelaxConfig resolved_relax(const RelaxConfig& relax, const LagrangeSolver& solver);

/// The solid blocks of a mesh for the structure settings (every block is the blade steel for now).
std::vector<SolidBlock> make_solid_blocks(const HexMesh& mesh, const StructureConfig& s);

}  // namespace tamale
