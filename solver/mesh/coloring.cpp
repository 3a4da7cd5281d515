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
  // A mask per node of the colours already touching it, `words` 64-bit words each. Structured hexahedral meshes need
  // 8 colours and general ones rarely more than 27, so one word almost always suffices; a node shared by more
  // elements (a pole of collapsed hexahedra in a user's mesh) widens every mask by a word when the colour count
  // passes a multiple of 64 (one 64-bit mask shifted 1 << 64: undefined, and on x86 a repeated colour).
  std::size_t words = 1;
  std::vector<std::uint64_t> used(mesh.num_nodes(), 0);
  int ncolors = 0;
  for (Index e : todo) {
    const Index* n = mesh.element_nodes(e);
    int c = 0;
    for (std::size_t w = 0;; ++w) {
      if (w == words) {  // every colour so far touches this element: widen the masks by one word
        std::vector<std::uint64_t> wider(static_cast<std::size_t>(mesh.num_nodes()) * (words + 1), 0);
        for (std::size_t i = 0; i < static_cast<std::size_t>(mesh.num_nodes()); ++i)
          std::copy_n(used.begin() + static_cast<std::ptrdiff_t>(i * words), words,
                      wider.begin() + static_cast<std::ptrdiff_t>(i * (words + 1)));
        used.swap(wider);
        ++words;
      }
      std::uint64_t mask = 0;
      for (int i = 0; i < 8; ++i) mask |= used[static_cast<std::size_t>(n[i]) * words + w];
      if (mask != ~std::uint64_t{0}) {
        int b = 0;
        while (mask >> b & 1u) ++b;  // b < 64: the mask has a clear bit
        c = static_cast<int>(64 * w) + b;
        break;
      }
    }
    color_of_[e] = c;
    for (int i = 0; i < 8; ++i) used[static_cast<std::size_t>(n[i]) * words + static_cast<std::size_t>(c / 64)] |= std::uint64_t{1} << (c % 64);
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
