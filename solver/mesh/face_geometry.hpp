// The faces of a mesh's hexahedra as boundary code sees them: the four corner nodes of a FaceRef (hex8::kFaces order,
// outward) and the face's area vector at given nodal positions.
#pragma once
#include <array>
#include <initializer_list>
#include <string>
#include <vector>

#include "solver/element/hex8.hpp"
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

inline void face_nodes(const HexMesh& m, const FaceRef& f, Index (&q)[4]) noexcept {
  const Index* nd = m.element_nodes(f.element);
  for (int j = 0; j < 4; ++j) q[j] = nd[hex8::kFaces[f.face][j]];
}

/// Area vector ½ (x₂ − x₀) × (x₃ − x₁) of the face with corners q [m²]: outward, exact for a planar face and the
/// mean area vector of a warped one.
inline void face_area_vector(const double* x, const double* y, const double* z, const Index (&q)[4],
                             double (&a)[3]) noexcept {
  const double d1[3] = {x[q[2]] - x[q[0]], y[q[2]] - y[q[0]], z[q[2]] - z[q[0]]};
  const double d2[3] = {x[q[3]] - x[q[1]], y[q[3]] - y[q[1]], z[q[3]] - z[q[1]]};
  a[0] = 0.5 * (d1[1] * d2[2] - d1[2] * d2[1]);
  a[1] = 0.5 * (d1[2] * d2[0] - d1[0] * d2[2]);
  a[2] = 0.5 * (d1[0] * d2[1] - d1[1] * d2[0]);
}

/// The corner nodes of every face of the named face sets, in order (the slide surface's master quads).
inline std::vector<std::array<Index, 4>> face_quads(const HexMesh& m, std::initializer_list<const char*> sets) {
  std::vector<std::array<Index, 4>> out;
  for (const char* name : sets)
    for (const FaceRef& fr : m.face_sets.at(name)) {
      Index q[4];
      face_nodes(m, fr, q);
      out.push_back({q[0], q[1], q[2], q[3]});
    }
  return out;
}

}  // namespace tamale
