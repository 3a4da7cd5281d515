// Face matching by sorted master-node keys.
#include "solver/ale/topology.hpp"

#include <algorithm>
#include <array>

#include "solver/element/hex8.hpp"

namespace tamale {

FaceTopology::FaceTopology(const HexMesh& mesh, const std::vector<Index>& elements, const PeriodicLinks& periodic) {
  const Index ne = mesh.num_elements(), nn = mesh.num_nodes();
  const bool has_periodic = !periodic.master_of.empty();
  auto master = [&](Index n) { return has_periodic ? periodic.master_of[n] : n; };
  in_set.assign(ne, 0);
  for (Index e : elements) in_set[e] = 1;
  struct Key {
    std::array<Index, 4> k;
    Index e;
    int f;
  };
  std::vector<Key> keys;
  keys.reserve(6 * elements.size());
  for (Index e : elements) {
    const Index* nd = mesh.element_nodes(e);
    for (int f = 0; f < 6; ++f) {
      std::array<Index, 4> k{};
      for (int j = 0; j < 4; ++j) k[j] = master(nd[hex8::kFaces[f][j]]);
      std::sort(k.begin(), k.end());
      keys.push_back({k, e, f});
    }
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return a.k != b.k ? a.k < b.k : (a.e != b.e ? a.e < b.e : a.f < b.f);
  });
  elem_face.assign(6 * static_cast<std::size_t>(ne), -1);
  for (std::size_t i = 0; i < keys.size();) {
    Face fc;
    fc.left = keys[i].e;
    fc.left_face = keys[i].f;
    std::size_t j = i + 1;
    if (j < keys.size() && keys[j].k == keys[i].k) {
      fc.right = keys[j].e;
      fc.right_face = keys[j].f;
      ++j;
      // Right's frame → left's frame: for a node a of the left face and the node b of the right face with the same
      // master M, x_a = A_a(x_M), x_b = A_b(x_M), so x_a = A_a(A_b⁻¹(x_b)).
      if (has_periodic) {
        const Index a = mesh.element_nodes(fc.left)[hex8::kFaces[fc.left_face][0]];
        Index b = -1;
        for (int q = 0; q < 4; ++q) {
          const Index c = mesh.element_nodes(fc.right)[hex8::kFaces[fc.right_face][q]];
          if (master(c) == master(a)) b = c;
        }
        const PeriodicMap m = periodic.to_node[a].compose(periodic.to_node[b].inverse());
        if (std::fabs(m.angle) > 0 || m.shift[0] != 0 || m.shift[1] != 0 || m.shift[2] != 0) {
          fc.map = static_cast<int>(maps.size());
          maps.push_back({std::cos(m.angle), std::sin(m.angle), m.shift});
        }
      }
    }
    const Index id = static_cast<Index>(faces.size());
    elem_face[6 * static_cast<std::size_t>(fc.left) + fc.left_face] = id;
    if (fc.right >= 0) elem_face[6 * static_cast<std::size_t>(fc.right) + fc.right_face] = id;
    faces.push_back(fc);
    i = j;
  }
  node_offsets.assign(nn + 1, 0);
  for (Index e : elements)
    for (int k = 0; k < 8; ++k) ++node_offsets[mesh.element_nodes(e)[k] + 1];
  for (Index n = 0; n < nn; ++n) node_offsets[n + 1] += node_offsets[n];
  node_elements.resize(node_offsets[nn]);
  std::vector<Index> fill(node_offsets.begin(), node_offsets.end() - 1);
  for (Index e : elements)
    for (int k = 0; k < 8; ++k) node_elements[fill[mesh.element_nodes(e)[k]]++] = e;
}

std::size_t FaceTopology::mark(const std::vector<FaceRef>& refs, FaceGhost ghost) {
  std::size_t marked = 0;
  for (const FaceRef& r : refs) {
    if (r.element < 0 || static_cast<std::size_t>(6 * r.element + r.face) >= elem_face.size()) continue;
    const Index id = elem_face[6 * static_cast<std::size_t>(r.element) + r.face];
    if (id < 0 || faces[id].right >= 0) continue;
    faces[id].ghost = ghost;
    ++marked;
  }
  return marked;
}

}  // namespace tamale
