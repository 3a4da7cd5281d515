// The unstructured hexahedral mesh: struct-of-arrays coordinates, element-major connectivity (8 ids together),
// element blocks (one material each), named node sets and face sets.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "solver/core/types.hpp"

namespace tamale {

/// One element face: element id and local face 0..5 (hex8::kFaces order).
struct FaceRef {
  Index element;
  int face;
};

struct HexMesh {
  std::vector<double> x, y, z;          ///< node coordinates [m]
  std::vector<Index> connectivity;      ///< 8 node ids per element, VTK hexahedron order
  std::vector<int> block;               ///< block id per element (index into block_names)
  std::vector<std::string> block_names; ///< e.g. "blade", "air"
  std::map<std::string, std::vector<Index>> node_sets;    ///< sorted, unique node ids
  std::map<std::string, std::vector<FaceRef>> face_sets;
  /// Named scalar point fields that travel with the mesh, e.g. the blade's "span_coordinate" (0 hub … 1 tip, eq. 20)
  /// and "chord_coordinate" (−1 leading edge … +1 trailing edge, eq. 21).
  std::map<std::string, std::vector<double>> point_fields;

  Index num_nodes() const { return static_cast<Index>(x.size()); }
  Index num_elements() const { return static_cast<Index>(connectivity.size() / 8); }
  const Index* element_nodes(Index e) const { return connectivity.data() + 8 * static_cast<std::size_t>(e); }

  /// Throws InputError if sizes disagree, a node id is out of range, a set names a missing entity, or an element is
  /// inverted or degenerate (non-positive volume; the message names the element).
  void validate() const;
  /// The node set, or an InputError naming it and what exists.
  const std::vector<Index>& node_set(const std::string& name) const;
};

/// Quality figures of a mesh (printed by `tamale mesh`).
struct MeshQuality {
  double min_volume = 0, max_volume = 0;
  double min_scaled_jacobian = 0;  ///< min over corners of det(J_corner)/(|e1||e2||e3|); 1 for a cube
  double max_aspect_ratio = 0;     ///< longest / shortest edge
  Index worst_element = -1;        ///< element with the smallest scaled Jacobian
};
MeshQuality compute_quality(const HexMesh& mesh);

/// Volume of every element [m³] (exact trilinear volume).
std::vector<double> element_volumes(const HexMesh& mesh);

}  // namespace tamale
