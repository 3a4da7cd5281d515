// Linear elastic isotropic solid (the blade steel): Lamé constants and the p-wave speed of the time-step limit.
#pragma once
#include <cmath>

namespace tamale {

struct LinearElastic {
  double lambda = 0, mu = 0, density = 0;  ///< [Pa], [Pa], reference density [kg/m³]

  static LinearElastic from_engineering(double youngs, double poisson, double density) {
    LinearElastic m;
    m.lambda = youngs * poisson / ((1 + poisson) * (1 - 2 * poisson));
    m.mu = youngs / (2 * (1 + poisson));
    m.density = density;
    return m;
  }
  double p_wave_modulus() const { return lambda + 2 * mu; }
  /// Strain energy density of a stress state, ½ σ:C⁻¹:σ [J/m³].
  double strain_energy_density(double sxx, double syy, double szz, double sxy, double syz, double szx) const {
    const double e = mu * (3 * lambda + 2 * mu) / (lambda + mu);
    const double nu = lambda / (2 * (lambda + mu));
    const double tr = sxx + syy + szz;
    const double s2 = sxx * sxx + syy * syy + szz * szz + 2 * (sxy * sxy + syz * syz + szx * szx);
    return 0.5 * ((1 + nu) * s2 - nu * tr * tr) / e;
  }
};

}  // namespace tamale
