// Synthetic coupled (in-flow) histories with a known answer, for the interface-work tests and the figures' mode
// options test: the tip signal of damped modes (total damping zeta_tot = zeta_v + zeta_a), the blade energy
// sum_k beta_k a_k(t)^2 with an imperfect kinetic/strain exchange at 2 omega_k and a static level, and the interface
// work the air does, -sum_k int 2 zeta_a,k omega_k E_k dt, plus the steady load's work on the oscillating blade
// (linear in the amplitude). history_csv writes any Series as a run's history.csv.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "post/series.hpp"
#include "tests/post/synthetic.hpp"

namespace tamale::post::synthetic {

struct CoupledMode {
  double frequency_hz, zeta_v, zeta_a, amplitude, beta;  // beta [J/m^2]: E_k = beta a_k^2
};

struct Coupled {
  std::vector<CoupledMode> modes;
  double static_energy = 0.05;   // [J], prestress and static air load
  double exchange = 0.2;         // relative 2 omega ripple of kinetic + strain (centrifugal potential not counted)
  double load = 100;             // [J/m]: steady load's work per tip displacement of the modes
  double tip_noise = 0, energy_noise = 0, work_noise = 0;  // standard deviations [m], [J], [J]
  double duration = 0.02, dt = 2e-6;
  double impulse_force_n = std::numeric_limits<double>::quiet_NaN();
  std::uint32_t seed = 7;

  [[nodiscard]] Series series() const {
    synthetic::SyntheticSignal tip;
    for (const auto& m : modes) tip.modes.push_back({m.frequency_hz, m.zeta_v + m.zeta_a, m.amplitude});
    tip.noise = tip_noise;
    tip.dt = dt;
    tip.duration = duration;
    tip.seed = seed;
    Series s;
    s.source = "synthetic-coupled";
    s.metadata["medium"] = "flow";
    if (std::isfinite(impulse_force_n)) s.metadata["impulse_force_n"] = std::to_string(impulse_force_n);
    s.t = tip.times();
    s.dt = dt;
    const auto x = tip.values(s.t);
    std::mt19937 rng(seed + 100);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const std::size_t n = s.t.size();
    std::vector<double> ke(n), strain(n), work(n), power(n), air_ke(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double t = s.t[i];
      double e = 0, w = 0;
      for (const auto& m : modes) {
        const double wn = 2 * std::numbers::pi * m.frequency_hz, z = m.zeta_v + m.zeta_a;
        const double a2 = m.amplitude * m.amplitude * std::exp(-2 * z * wn * t);
        e += m.beta * a2 * (1 + exchange * std::cos(2 * wn * t));
        // int_0^t 2 zeta_a wn beta A^2 exp(-2 z wn s) ds
        w -= m.zeta_a / z * m.beta * m.amplitude * m.amplitude * (1 - std::exp(-2 * z * wn * t));
        w += load * tip.mode_value({m.frequency_hz, z, m.amplitude}, t);
      }
      if (i == 0) e = 0;  // the sample before the impulse: the static level alone
      ke[i] = 0.5 * e + energy_noise * gauss(rng);
      strain[i] = static_energy + 0.5 * e;
      work[i] = w + work_noise * gauss(rng);
      air_ke[i] = 1e3 + 10 * std::sin(3e3 * t);  // the AIR's kinetic energy: must not be taken for the blade's
    }
    for (std::size_t i = 1; i < n; ++i) power[i] = (work[i] - work[i - 1]) / dt;
    s.names = {"energy_kinetic", "tip_le_normal", "energy_solid_kinetic", "energy_solid_strain", "interface_power",
               "interface_work"};
    s.columns = {air_ke, x, ke, strain, power, work};
    return s;
  }
};

/// The series as history.csv text (docs/run-directory.md layout): its metadata as `# key: value`, then t and its
/// columns at 10 significant digits.
inline std::string history_csv(const Series& s) {
  std::ostringstream out;
  out.precision(10);
  out << "# tamale history v1\n";
  for (const auto& [key, value] : s.metadata) out << "# " << key << ": " << value << "\n";
  out << "t";
  for (const auto& name : s.names) out << ',' << name;
  out << '\n';
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    out << s.t[i];
    for (const auto& c : s.columns) out << ',' << c[i];
    out << '\n';
  }
  return out.str();
}

}  // namespace tamale::post::synthetic
