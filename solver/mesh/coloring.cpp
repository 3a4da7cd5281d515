// Greedy element colouring over the node-sharing graph.
#include "solver/mesh/coloring.hpp"

#include <algorithm>
#include <cstdint>

namespace tamale {

Coloring::Coloring(const HexMesh& mesh, const std::vector<Index>& elements) {
  std::vector<Index> todo = elements;
  if (todo.empty()) {
    todo.resize(mesh.num_elements());
    for (Index e = 0; e < mesh.num_elements(); ++e) todo[e] = e;
  }
  color_of_.assign(mesh.num_elements(), -1);
  // A 64-bit mask per node of the colours already touching it; meshes of hexahedra need at most 27 colours
  // greedily (a node's elements see at most 26 neighbours that share any node with them... and 8 per node).
  std::vector<std::uint64_t> used(mesh.num_nodes(), 0);
  int ncolors = 0;
  for (Index e : todo) {
    const Index* n = mesh.element_nodes(e);
    std::uint64_t mask = 0;
    for (int i = 0; i < 8; ++i) mask |= used[n[i]];
    int c = 0;
    while (c < 64 && (mask >> c & 1u)) ++c;
    color_of_[e] = c;
    for (int i = 0; i < 8; ++i) used[n[i]] |= std::uint64_t{1} << c;
    ncolors = std::max(ncolors, c + 1);
  }
  std::vector<Index> count(ncolors, 0);
  for (Index e : todo) ++count[color_of_[e]];
  offsets_.assign(ncolors + 1, 0);
  for (int c = 0; c < ncolors; ++c) offsets_[c + 1] = offsets_[c] + count[c];
  elements_.resize(todo.size());
  std::vector<Index> fill(offsets_.begin(), offsets_.end() - 1);
  std::vector<Index> sorted = todo;
  std::sort(sorted.begin(), sorted.end());
  for (Index e : sorted) elements_[fill[color_of_[e]]++] = e;
}

bool Coloring::is_valid(const HexMesh& mesh) const {
  std::vector<int> stamp(mesh.num_nodes(), -1);
  for (int c = 0; c < num_colors(); ++c)
    for (Index k = 0; k < size(c); ++k) {
      const Index* n = mesh.element_nodes(element(c, k));
      for (int i = 0; i < 8; ++i) {
        if (stamp[n[i]] == c) return false;
        stamp[n[i]] = c;
      }
    }
  return true;
}

}  // namespace tamale
