// The reference compressor passage (issue 6): the blade of generate_blade and the fluid of one blade passage around it
// in ONE mesh (paper p. 6 and Fig. 3: 532 steel and 7986 fluid hexahedra), blade and air with separate nodes on the
// interface (the master and slave sides of the paper's slide surface, p. 5).
#pragma once
#include <string>
#include <vector>

#include "solver/io/config.hpp"
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

/// The fluid around the blade, an H-type grid in every span section (axial z, pitchwise θ) with the blade as a hole.
/// Counts are per blade mesh; `refine` multiplies every fluid count, the chordwise and spanwise division of the blade
/// interface included (fluid nodes then lie inside the blade's bilinear faces), but not the division across the blunt
/// edges, which `edge_cells` sets.
struct PassageSpec {
  int blades = 18;                                   ///< N: pitch 2π/N
  double upstream = 0.012, downstream = 0.012;       ///< inflow plane below the lowest blade z, outflow above the highest [m]
  int upstream_elements = 7, downstream_elements = 7;  ///< axial elements inflow → leading edge, trailing edge → outflow
  int suction_elements = 7, pressure_elements = 7;     ///< pitchwise: periodic_low → suction side, pressure side → periodic_high
  int refine = 1;                                    ///< fluid refinement factor
  /// Pitchwise spacing up- and downstream of the edges: false, the edge's spacing blends into the plane's with the
  /// cubic Hermite weight; true, with (1 − t)⁴, so the thin cells that carry a thin edge widen within a cell or two.
  bool fan_edges = false;
  /// Fluid cells across each blunt edge (leading and trailing edge face, suction to pressure side). 0 (the default):
  /// the blade's thickness division nt when `refine` is 1 (the unrefined passage, unchanged), one cell when refining.
  /// Refining the old way (nt × refine cells across) made the cells that carry the thin edges up- and downstream the
  /// thinnest of the mesh, and the fluid nodes on the edge faces between the corners, which only those thin cells
  /// hold, slid along the face in a growing odd-even oscillation within three steps at CFL 0.9
  /// (cases/transonic-rotor/passage-refinement.md). n > 0: n cells across.
  int edge_cells = 0;
  /// Throws InputError listing every bad value.
  void validate() const;
};

/// Block 0 "blade": generate_blade(blade, mesh) unchanged, its nodes and elements first (ids 0 … blade count − 1); its
/// node sets hub and tip are renamed blade_hub and blade_tip (the fluid owns hub and tip), the others keep their names
/// (mid_thickness, tip_le, tip_mid, tip_te; faces pressure_side, suction_side, blade_tip, blade_hub, leading_edge,
/// trailing_edge). Block 1 "air". Fluid node and face sets: inflow (z = z_in plane), outflow, hub, tip (cylinders),
/// periodic_low, periodic_high (node for node the image of periodic_low under the rotation by +2π/N about +z), and on
/// the blade: air_pressure_side, air_suction_side, air_leading_edge, air_trailing_edge (faces and nodes), air_blade
/// (all fluid nodes and faces on the blade), air_blade_tip (fluid nodes on the blade at the tip radius: the paper's
/// "fluid nodes on the tip of the blade surface", p. 6). Point field span_coordinate on every node (0 hub … 1 tip),
/// chord_coordinate on blade nodes (−1 … 1; fluid nodes −2). Validates the mesh (an inverted element throws).
HexMesh generate_passage(const BladeConfig& blade, const MeshConfig& mesh, const PassageSpec& passage);

/// The elements of one block and the nodes they use, renumbered in their order; node and face sets and point fields
/// restricted to them (sets left empty are dropped). Throws InputError for an unknown block.
HexMesh extract_block(const HexMesh& mesh, const std::string& block);

/// Quality of one block: compute_quality() plus the largest hexahedral skew (Verdict's: the largest |cos| between the
/// element's normalised principal axes; 0 for a parallelepiped with orthogonal axes).
struct BlockQuality {
  std::string name;
  Index elements = 0;
  MeshQuality quality;
  double max_skew = 0;
};
std::vector<BlockQuality> block_quality(const HexMesh& mesh);

}  // namespace tamale
