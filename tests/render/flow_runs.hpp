// Synthetic flow run directories (run.json "kind": "flow") for the flow figure tests, with known answers:
// a Sod tube whose line.csv is the exact solution plus a known density offset, an acoustic duct whose wave decays
// by a known fraction over 5 cm, and a small passage (annular sector of air with a blade-shaped hole) with a field
// dump, history.csv and surface_pressure.csv.
#pragma once

#include <filesystem>

namespace tamale::test {

/// Sod (Toro test 1, t = 0.2) on `elements` cells of [0, 1]; line.csv = exact + density_offset; a box mesh.vtu.
void write_sod_run(const std::filesystem::path& dir, int elements, double density_offset);

/// 7200 Hz wave at Mach 0.54 along a 20 cm duct (80 samples), snapshots at 0.8, 1.0, 1.222 ms, amplitude
/// 265 Pa · (1 − decay_5cm)^((x − 1.05 cm) / 5 cm).
void write_acoustic_run(const std::filesystem::path& dir, double decay_5cm, double cfl);

/// A passage of 18 blades: 4 span × 12 axial × 8 pitchwise air hexahedra less an 4 × 2 hole (the blade);
/// relative velocity axial 150 … 250 m/s with the −Ω r swirl of 20,000 rpm, ρ = 1.1, p = 9e4 (Mach 0.9 … 1.3).
/// surface_pressure.csv when with_surface_pressure.
void write_passage_run(const std::filesystem::path& dir, bool with_surface_pressure);

}  // namespace tamale::test
