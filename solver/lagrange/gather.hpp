// Element-local copies of nodal struct-of-arrays fields: the kernels' gather step.
#pragma once
#include "solver/core/types.hpp"
#include "solver/element/hex8.hpp"

namespace tamale {

/// ga[i] = a[nodes[i]], gb[i] = b[nodes[i]], gc[i] = c[nodes[i]] for the element's eight nodes.
inline void gather_nodal(const Index* nodes, const double* a, const double* b, const double* c, hex8::Nodal& ga,
                         hex8::Nodal& gb, hex8::Nodal& gc) noexcept {
  for (int i = 0; i < 8; ++i) {
    ga[i] = a[nodes[i]];
    gb[i] = b[nodes[i]];
    gc[i] = c[nodes[i]];
  }
}

}  // namespace tamale
