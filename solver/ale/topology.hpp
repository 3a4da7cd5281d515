// Face and node adjacency of the gas elements for advection: each interior face once (left/right element and the
// periodic map between their frames), each boundary face with the ghost state it draws material from, and the
// elements around every node (for gathers that need no colouring).
#pragma once
#include <vector>

#include "solver/boundary/periodic.hpp"
#include "solver/core/types.hpp"
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

/// What lies beyond a boundary face: a wall (no flux), the inflow state, or the element's own state (outflow).
enum class FaceGhost : std::int8_t { Wall = 0, Inflow = 1, Outflow = 2 };

struct FaceTopology {
  struct Face {
    Index left = -1, right = -1;  ///< elements (right −1 on the boundary)
    int left_face = 0, right_face = 0;
    int map = -1;                 ///< index into maps: right's frame → left's frame; −1 same frame
    FaceGhost ghost = FaceGhost::Wall;
  };
  struct Map {  ///< x_left = R x_right + t
    double c = 1, s = 0;
    Vec3 t{};
  };
  std::vector<Face> faces;
  std::vector<Map> maps;
  std::vector<Index> elem_face;   ///< 6 per element: unique face id of local face f
  std::vector<Index> node_offsets, node_elements;  ///< CSR: elements around each node
  std::vector<char> in_set;       ///< per element: part of the advected set

  /// Builds the topology of `elements` (the gas elements), gluing faces through the periodic links.
  FaceTopology(const HexMesh& mesh, const std::vector<Index>& elements, const PeriodicLinks& periodic);
  FaceTopology() = default;
  /// Marks the boundary faces listed in `faces` (a mesh face set) with `ghost`; returns how many were boundary faces.
  std::size_t mark(const std::vector<FaceRef>& faces, FaceGhost ghost);
};

}  // namespace tamale
