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
  std::vector<Index> elements;
  Coloring coloring;
};

}  // namespace tamale
