// Mesh generators: the parametric reference blade and a structured box (tests, benchmarks).
#pragma once
#include <functional>

#include "solver/io/config.hpp"
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

/// The reference blade (see cases/transonic-rotor/README.md): radially stacked circular-arc sections at θ = 0,
/// chord, stagger, camber and thickness linear from hub to tip, parabolic thickness over the chord. Nodes
/// (span i, chord j, thickness k) with k = 0 on the pressure side. Node sets: hub, mid_thickness, tip_le, tip_mid,
/// tip_te, tip. Face sets: pressure_side, suction_side, blade_tip, blade_hub, leading_edge, trailing_edge.
/// Block 0 is "blade".
HexMesh generate_blade(const BladeConfig& blade, const MeshConfig& mesh);

/// An nx × ny × nz box of hexahedra on [0,lx]×[0,ly]×[0,lz], optionally mapped through `map` (x,y,z) -> (x,y,z).
/// Node sets xmin, xmax, ymin, ymax, zmin, zmax; face sets of the same names. One block "box".
HexMesh generate_box(int nx, int ny, int nz, double lx, double ly, double lz,
                     const std::function<void(double&, double&, double&)>& map = {});

}  // namespace tamale
