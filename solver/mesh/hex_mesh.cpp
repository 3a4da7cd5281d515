// Mesh consistency checks and quality measures.
#include "solver/mesh/hex_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "solver/core/error.hpp"
#include "solver/element/hex8.hpp"

namespace tamale {

namespace {
void gather(const HexMesh& m, Index e, hex8::Nodal& x, hex8::Nodal& y, hex8::Nodal& z) {
  const Index* n = m.element_nodes(e);
  for (int i = 0; i < 8; ++i) {
    x[i] = m.x[n[i]];
    y[i] = m.y[n[i]];
    z[i] = m.z[n[i]];
  }
}
}  // namespace

std::vector<double> element_volumes(const HexMesh& mesh) {
  std::vector<double> v(mesh.num_elements());
  hex8::Nodal x, y, z;
  hex8::Geometry g;
  for (Index e = 0; e < mesh.num_elements(); ++e) {
    gather(mesh, e, x, y, z);
    hex8::compute_geometry(x, y, z, g);
    v[e] = g.volume;
  }
  return v;
}

void HexMesh::validate() const {
  std::ostringstream err;
  const Index nn = num_nodes();
  if (y.size() != x.size() || z.size() != x.size()) err << "coordinate arrays differ in length; ";
  if (connectivity.size() % 8 != 0) err << "connectivity length is not a multiple of 8; ";
  if (block.size() != static_cast<std::size_t>(num_elements())) err << "block ids do not match the element count; ";
  for (Index e = 0; e < num_elements(); ++e) {
    const Index* n = element_nodes(e);
    for (int i = 0; i < 8; ++i)
      if (n[i] < 0 || n[i] >= nn) {
        err << "element " << e << " refers to node " << n[i] << " (mesh has " << nn << "); ";
        break;
      }
    if (block[e] < 0 || block[e] >= static_cast<int>(block_names.size()))
      err << "element " << e << " has block id " << block[e] << " without a name; ";
  }
  for (const auto& [name, ids] : node_sets)
    for (Index id : ids)
      if (id < 0 || id >= nn) {
        err << "node set '" << name << "' refers to node " << id << "; ";
        break;
      }
  for (const auto& [name, faces] : face_sets)
    for (const FaceRef& f : faces)
      if (f.element < 0 || f.element >= num_elements() || f.face < 0 || f.face > 5) {
        err << "face set '" << name << "' refers to element " << f.element << " face " << f.face << "; ";
        break;
      }
  if (!err.str().empty()) throw InputError("mesh: " + err.str());
  const MeshQuality q = compute_quality(*this);
  if (num_elements() > 0 && (!(q.min_scaled_jacobian > 0.0) || !(q.min_volume > 0.0)))
    throw InputError("mesh: element " + std::to_string(q.worst_element) +
                     " is inverted or degenerate (scaled Jacobian " + std::to_string(q.min_scaled_jacobian) + ")");
}

const std::vector<Index>& HexMesh::node_set(const std::string& name) const {
  auto it = node_sets.find(name);
  if (it == node_sets.end()) {
    std::string have;
    for (const auto& [k, v] : node_sets) have += (have.empty() ? "" : ", ") + k;
    throw InputError("mesh has no node set '" + name + "' (it has: " + (have.empty() ? "none" : have) + ")");
  }
  return it->second;
}

MeshQuality compute_quality(const HexMesh& mesh) {
  MeshQuality q;
  q.min_volume = INFINITY;
  q.max_volume = 0;
  q.min_scaled_jacobian = INFINITY;
  // Corner k's three edges, toward the neighbours along ξ, η, ζ (right-handed for a positive element).
  constexpr int corner_edges[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                      {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  constexpr int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  hex8::Nodal x, y, z;
  hex8::Geometry g;
  for (Index e = 0; e < mesh.num_elements(); ++e) {
    gather(mesh, e, x, y, z);
    hex8::compute_geometry(x, y, z, g);
    q.min_volume = std::min(q.min_volume, g.volume);
    q.max_volume = std::max(q.max_volume, g.volume);
    double sj = INFINITY;
    for (int k = 0; k < 8; ++k) {
      double ev[3][3];
      double len[3];
      for (int d = 0; d < 3; ++d) {
        const int o = corner_edges[k][d];
        ev[d][0] = x[o] - x[k];
        ev[d][1] = y[o] - y[k];
        ev[d][2] = z[o] - z[k];
        len[d] = std::sqrt(ev[d][0] * ev[d][0] + ev[d][1] * ev[d][1] + ev[d][2] * ev[d][2]);
      }
      // Top corners see the ξ, η edges mirrored: the listed order keeps the triple product positive.
      const double det = ev[0][0] * (ev[1][1] * ev[2][2] - ev[1][2] * ev[2][1]) -
                         ev[0][1] * (ev[1][0] * ev[2][2] - ev[1][2] * ev[2][0]) +
                         ev[0][2] * (ev[1][0] * ev[2][1] - ev[1][1] * ev[2][0]);
      const double denom = len[0] * len[1] * len[2];
      sj = std::min(sj, denom > 0 ? det / denom : -1.0);
    }
    if (sj < q.min_scaled_jacobian) {
      q.min_scaled_jacobian = sj;
      q.worst_element = e;
    }
    double lmin = INFINITY, lmax = 0;
    for (const auto& ed : edges) {
      const double dx = x[ed[1]] - x[ed[0]], dy = y[ed[1]] - y[ed[0]], dz = z[ed[1]] - z[ed[0]];
      const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
      lmin = std::min(lmin, l);
      lmax = std::max(lmax, l);
    }
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, lmin > 0 ? lmax / lmin : std::numeric_limits<double>::infinity());
  }
  return q;
}

}  // namespace tamale
