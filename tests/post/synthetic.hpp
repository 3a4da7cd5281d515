// Synthetic tip histories for the post tests: damped modes sampled like a solver history (2 us, 10-20 ms), with a
// steady offset and Gaussian noise from a fixed seed. Each mode is exactly A exp(-zeta w_n t) sin(w_d t + phase),
// w_d = w_n sqrt(1 - zeta^2), so the generated frequency and zeta are the known answers.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "post/series.hpp"

namespace tamale::post::synthetic {

struct SyntheticMode {
  double frequency_hz;  ///< natural (undamped) frequency f_n
  double zeta;
  double amplitude;     ///< [m] at t = 0
  double phase = 0;     ///< [rad]; 0 starts from rest at the offset like an impulse response
};

struct SyntheticSignal {
  std::vector<SyntheticMode> modes;
  double offset = 5.9e-5;       ///< steady displacement [m] (the paper's Table 3 vacuum value)
  double noise = 1e-6;          ///< noise standard deviation [m]
  double dt = 2e-6;             ///< [s]
  double duration = 0.02;       ///< [s]
  std::uint32_t seed = 1;

  [[nodiscard]] double mode_value(const SyntheticMode& m, double t) const {
    const double wn = 2 * std::numbers::pi * m.frequency_hz;
    const double wd = wn * std::sqrt(1 - m.zeta * m.zeta);
    return m.amplitude * std::exp(-m.zeta * wn * t) * std::sin(wd * t + m.phase);
  }
  [[nodiscard]] std::vector<double> times() const {
    const auto n = static_cast<std::size_t>(std::llround(duration / dt)) + 1;
    std::vector<double> t(n);
    for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * dt;
    return t;
  }
  [[nodiscard]] std::vector<double> values(const std::vector<double>& t) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::vector<double> x(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      x[i] = offset + noise * gauss(rng);
      for (const auto& m : modes) x[i] += mode_value(m, t[i]);
    }
    return x;
  }
  /// The history as a Series on its uniform grid (column tip_le_normal).
  [[nodiscard]] Series series() const {
    Series s;
    s.source = "synthetic";
    s.t = times();
    s.dt = dt;
    s.names = {"tip_le_normal"};
    s.columns = {values(s.t)};
    return s;
  }
  /// history.csv text (docs/run-directory.md layout) with tip_le_normal and a second column.
  [[nodiscard]] std::string csv(const std::vector<double>& t) const {
    const auto x = values(t);
    std::ostringstream out;
    out.precision(10);
    out << "# tamale history v1\n# case: synthetic\n# rpm: 20000\n# sample_interval_s: " << dt << "\n";
    out << "t,step,tip_le_normal,tip_te_normal\n";
    for (std::size_t i = 0; i < t.size(); ++i) out << t[i] << ',' << i << ',' << x[i] << ',' << -0.5 * x[i] << '\n';
    return out.str();
  }
};

/// The reference pair of modes: first bending 1310 Hz zeta 0.002, first torsion 2670 Hz zeta 0.02.
inline SyntheticSignal two_mode_signal(double zeta_bending = 0.002, double zeta_torsion = 0.02,
                                       std::uint32_t seed = 1) {
  SyntheticSignal s;
  s.modes = {{1310, zeta_bending, 3.0e-4}, {2670, zeta_torsion, 1.5e-4}};
  s.seed = seed;
  return s;
}

}  // namespace tamale::post::synthetic
