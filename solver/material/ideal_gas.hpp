// Ideal gas (the air of the blade passage): p = (γ − 1) ρ e, c² = γ p / ρ; stress −(p + q) I (eqs. 3, 11).
#pragma once
#include <cmath>

#include "solver/core/lane_math.hpp"

namespace tamale {

struct IdealGas {
  double gamma = 1.4;        ///< ratio of specific heats [-]
  double gas_constant = 287; ///< R [J/(kg K)] (temperatures in diagnostics only)

  /// (T: double, or a vector of elements, as the element kernels take it: core/lane_math.hpp.)
  template <class T>
  T pressure(T density, T energy) const noexcept {
    return (gamma - 1.0) * density * energy;
  }
  double energy(double density, double pressure) const noexcept { return pressure / ((gamma - 1.0) * density); }
  template <class T>
  T sound_speed(T density, T pressure) const noexcept {
    return vsqrt(gamma * vselect(pressure > 0.0, pressure, T(0.0)) / density);
  }
};

}  // namespace tamale
