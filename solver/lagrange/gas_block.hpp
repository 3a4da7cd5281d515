// An element block of ideal gas: its material, shock-viscosity and hourglass coefficients, coloured on its own so
// that the gas kernels are chosen once per block, outside the element loop.
#pragma once
#include <string>
#include <vector>

#include "solver/material/ideal_gas.hpp"
#include "solver/mesh/coloring.hpp"

namespace tamale {

struct GasBlock {
  std::string name;
  IdealGas material;
  double q_linear = 0.1, q_quadratic = 1.0;  ///< shock viscosity (shock_viscosity.hpp)
  double hourglass_q = 0.05;                 ///< Q_hg of eq. (15); its work is returned to the gas's internal energy
  /// Hourglass shape vectors: false the paper's Table 1 Γ, true Γ made orthogonal to linear velocity fields
  /// (hex8::compute_hourglass_shapes). On a distorted element Table 1 Γ sees part of a linear shear flow as
  /// hourglassing, so eq. (15) then damps it like a viscosity of order Q_hg c ℓ; the orthogonal basis does not.
  bool hourglass_orthogonal = false;
  std::vector<Index> elements;
  Coloring coloring;
};

}  // namespace tamale
