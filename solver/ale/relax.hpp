// Mesh relaxation (paper p. 5): after the Lagrange step each gas node moves from its Lagrangian position x^{n+1}
// toward its reference position, x_r = x_l + β (x_ref − x_l). The reference is the initial mesh (β = 1: Eulerian),
// or a prescribed motion of it (verification of moving meshes); periodic slaves take their master's position mapped.
#pragma once
#include <vector>

#include "solver/boundary/periodic.hpp"
#include "solver/core/parallel.hpp"

namespace tamale {

inline void relax_positions(const std::vector<Index>& nodes, double beta, const double* xl, const double* yl,
                            const double* zl, const double* xref, const double* yref, const double* zref, double* xr,
                            double* yr, double* zr, const PeriodicLinks& periodic) {
  parallel_for(static_cast<Index>(nodes.size()), [&](Index k) noexcept {
    const Index n = nodes[k];
    xr[n] = xl[n] + beta * (xref[n] - xl[n]);
    yr[n] = yl[n] + beta * (yref[n] - yl[n]);
    zr[n] = zl[n] + beta * (zref[n] - zl[n]);
  });
  periodic.place_slaves(xr, yr, zr);
}

}  // namespace tamale
