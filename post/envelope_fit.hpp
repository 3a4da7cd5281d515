// Least-squares fit of the decay envelope A exp(-t omega_n zeta) to peak/trough magnitudes (paper p. 8,
// "Aerodynamic Damping"), with Eigen's Levenberg-Marquardt; parameter standard errors from the covariance.
#pragma once

#include <cstddef>
#include <vector>

#include "post/extrema.hpp"

namespace tamale::post {

struct EnvelopeFit {
  double amplitude = 0;       ///< A [signal unit], at t = 0
  double amplitude_std = 0;   ///< standard error of A (0 when A was fixed)
  double zeta = 0;            ///< nondimensional decay constant
  double zeta_std = 0;        ///< standard error of zeta: sqrt(s^2 (J^T J)^-1), s^2 = RSS / (n - p)
  double omega_n = 0;         ///< [rad/s] used in the exponent
  double tau_s = 0;           ///< 1 / (omega_n zeta) [s] (paper p. 8)
  double rms_residual = 0;    ///< [signal unit]
  std::size_t points = 0;
  bool amplitude_fixed = false;
};

/// First pass: A and zeta both free. omega_n [rad/s]. Throws AnalysisError with fewer than 3 points.
EnvelopeFit fit_envelope(const std::vector<Extremum>& extrema, double omega_n);

/// Second pass: A fixed (the paper uses the mean of the vacuum and in-flow first-pass A), zeta alone fitted.
EnvelopeFit fit_envelope_fixed_amplitude(const std::vector<Extremum>& extrema, double omega_n, double amplitude);

}  // namespace tamale::post
