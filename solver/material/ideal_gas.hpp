// Ideal gas (the air of the blade passage): p = (γ − 1) ρ e, c² = γ p / ρ; stress −(p + q) I (eqs. 3, 11).
#pragma once
#include <cmath>

namespace tamale {

struct IdealGas {
  double gamma = 1.4;        ///< ratio of specific heats [-]
  double gas_constant = 287; ///< R [J/(kg K)] (temperatures in diagnostics only)

  double pressure(double density, double energy) const noexcept { return (gamma - 1.0) * density * energy; }
  double energy(double density, double pressure) const noexcept { return pressure / ((gamma - 1.0) * density); }
  double sound_speed(double density, double pressure) const noexcept {
    return std::sqrt(gamma * (pressure > 0.0 ? pressure : 0.0) / density);
  }
};

}  // namespace tamale
