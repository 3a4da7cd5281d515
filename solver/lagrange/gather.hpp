// The element kernels' access to their element(s): gathers of nodal and element fields, the scatter of forces.
// OneElement is the scalar form (T = double); lagrange/simd_pack.hpp's PackElements is the same interface for a SIMD
// vector of elements of one colour.
#pragma once
#include <cstddef>

#include "solver/core/types.hpp"
#include "solver/element/hex8.hpp"

namespace tamale {

/// The element access of the scalar kernel: element e, its nodes nd[0..7].
struct OneElement {
  using Real = double;
  Index e;
  const Index* nd;
  double node(const double* a, int i) const noexcept { return a[nd[i]]; }
  double elem(const double* a) const noexcept { return a[e]; }
  void add_node(double* a, int i, double v) const noexcept { a[nd[i]] += v; }
  void set_elem(double* a, double v) const noexcept { a[e] = v; }
  /// Entry j of an array of 12 per element (the hourglass amplitudes).
  double elem12(const double* a, int j) const noexcept { return a[12 * static_cast<std::size_t>(e) + j]; }
  void set_elem12(double* a, int j, double v) const noexcept { a[12 * static_cast<std::size_t>(e) + j] = v; }
};

/// ga[i] = a[node i], gb[i] = b[node i], gc[i] = c[node i] for the element's (or the vector's) eight nodes.
template <class Lanes>
[[gnu::always_inline]] inline void gather_nodal(const Lanes& el, const double* a, const double* b, const double* c,
                                                hex8::NodalT<typename Lanes::Real>& ga,
                                                hex8::NodalT<typename Lanes::Real>& gb,
                                                hex8::NodalT<typename Lanes::Real>& gc) noexcept {
  for (int i = 0; i < 8; ++i) {
    ga[i] = el.node(a, i);
    gb[i] = el.node(b, i);
    gc[i] = el.node(c, i);
  }
}

}  // namespace tamale
