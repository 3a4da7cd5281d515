// Element colouring for the threaded scatter: no two elements of one colour share a node, so an element loop over one
// colour may add into its eight nodes without atomics. Greedy in element order, hence deterministic.
#pragma once
#include <vector>

#include "solver/core/types.hpp"
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

class Coloring {
 public:
  Coloring() = default;
  /// Colours the given elements (all elements when `elements` is empty); each colour lists its elements ascending.
  Coloring(const HexMesh& mesh, const std::vector<Index>& elements);

  int num_colors() const { return static_cast<int>(offsets_.size()) - 1; }
  Index size(int c) const { return offsets_[c + 1] - offsets_[c]; }
  Index element(int c, Index k) const { return elements_[offsets_[c] + k]; }
  /// Colour c's elements are elements()[offsets()[c] .. offsets()[c+1]) (num_colors() + 1 offsets).
  const Index* offsets() const { return offsets_.data(); }
  const Index* elements() const { return elements_.data(); }
  /// Colour of each coloured element, -1 for those not coloured here (indexed by element id).
  const std::vector<int>& color_of() const { return color_of_; }
  /// True when no two elements of one colour share a node (checked in tests).
  bool is_valid(const HexMesh& mesh) const;

 private:
  std::vector<Index> elements_;   ///< grouped by colour
  std::vector<Index> offsets_{0}; ///< colour c is elements_[offsets_[c], offsets_[c+1])
  std::vector<int> color_of_;
};

}  // namespace tamale
