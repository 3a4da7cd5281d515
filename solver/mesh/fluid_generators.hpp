// Fluid-passage mesh generators (issue 5): the annular sector of one blade passage, hub to tip, one pitch 2π/N wide,
// along the machine axis +z (paper p. 5, "Boundary Conditions": periodic blade-to-blade sides, slip hub and tip,
// inflow and outflow planes).
#pragma once
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

struct AnnularSectorSpec {
  double hub_radius = 0.117, tip_radius = 0.150;  ///< [m]
  int blades = 24;                                ///< N: the sector spans θ ∈ [θ0, θ0 + 2π/N]
  double theta0 = 0.0;                            ///< angle of the periodic_low side [rad]
  double z0 = 0.0, length = 0.05;                 ///< axial extent z ∈ [z0, z0 + length] [m]
  int radial = 4, pitchwise = 8, axial = 20;      ///< element counts
};

/// Structured hexahedra (radial a, pitchwise b, axial c: (e_r, e_θ, e_z) is right-handed, so the VTK node order of
/// generate_box gives positive volumes), nodes exactly on the hub and tip circles. Node and face sets: inflow (z = z0),
/// outflow (z = z0 + length), hub, tip, periodic_low (θ = θ0), periodic_high (θ = θ0 + 2π/N; the image of
/// periodic_low under the rotation by +2π/N about +z). One block "air". Throws InputError on a bad spec.
HexMesh generate_annular_sector(const AnnularSectorSpec& spec);

/// The pitch angle 2π/N [rad].
double sector_pitch(const AnnularSectorSpec& spec);

}  // namespace tamale
