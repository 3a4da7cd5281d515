// Synthetic run directories for the figure tests (real runs do not exist yet): history.csv with the paper's two
// modes as damped sinusoids (Table 2 frequencies, p. 8-9 damping), run.json, and a 532-element blade-like mesh.vtu
// (14 x 2 x 19 hexahedra, radially stacked, staggered and twisted sections) written with VTK.
#pragma once

#include <filesystem>
#include <string>

namespace tamale::test {

struct ModeSignal {
  double frequency_hz = 0;
  double zeta = 0;
  double amplitude_m = 0;
};

struct SyntheticRun {
  double rpm = 0;
  std::string impulse = "bending";  ///< history metadata impulse_mode
  std::string medium = "vacuum";    ///< history metadata medium
  ModeSignal bending, torsion;
  double mean_m = 0;                ///< steady offset (centrifugal/pressure), Table 3
  double duration_s = 0.01;
  double dt_s = 2e-6;
  bool mesh = false;
  bool fields = false;              ///< also fields/step_000100.vtu with a first-bending displacement shape
};

/// Writes dir/history.csv, dir/run.json and (if run.mesh) dir/mesh.vtu, (if run.fields) a field dump.
void write_synthetic_run(const std::filesystem::path& dir, const SyntheticRun& run);

}  // namespace tamale::test
