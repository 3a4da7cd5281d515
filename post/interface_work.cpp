// zeta_a per mode from the interface work of a coupled run: the third estimator beside the paper's two-pass
// envelope fit and the matrix pencil (see interface_work.hpp).
//
// Derivation. The paper (p. 7-8) writes the response in flow as exp[-t omega_n (zeta_a + zeta_v)] f(t) and gets
// zeta_a = zeta_tot - zeta_v (eq. 22) as the difference of two measured decay rates. A coupled run also records what
// the air does to the blade: interface_work W(t), the cumulative work of the air pressure on the blade surface. For
// a lightly damped linear mode k with amplitude a_k(t) ~ exp(-zeta omega_k t), the vibration energy is
// E_k = (1/2) m_k omega_k^2 a_k^2, so dE_k/dt = -2 zeta omega_k E_k. Split into the part the air takes and the part
// the hourglass viscosity takes, the air's share is
//     (dE_k/dt)_air = -2 zeta_a,k omega_k E_k,
// and, the modes being orthogonal (their cross terms in the air's power average out over a cycle), the air's
// cycle-averaged power on the blade is
//     <dW/dt> = -sum_k 2 zeta_a,k omega_k E_k(t).                                                    (1)
// Integrated from the window start t_a:
//     <W>(t) - <W>(t_a) = -sum_k zeta_a,k X_k(t),   X_k(t) = int_{t_a}^{t} 2 omega_k E_k dt',         (2)
// linear in the unknown zeta_a,k: a linear least-squares fit of the smoothed work change against the X_k over the fit
// window (with a constant, so that the start value carries no special weight). With one mode,
// zeta_a = -Delta W / (2 omega int E dt).
// The mode energies come from the same band filter as the paper's method (post/mode_filter.hpp, p. 7): with x_k the
// filtered tip response, env_k^2 = 2 <x_k^2> (the squared envelope; <.> the smoothing below), and
//     E_k(t) = beta_k env_k^2(t),
// beta_k (a modal stiffness per tip displacement squared, J/m^2) fitted by least squares so that sum_k beta_k env_k^2
// matches the blade's vibration energy. Orthogonality again: the kinetic (and strain) energy of a sum of modes is the
// sum of the modes', so no cross terms enter this fit either. The vibration energy is, by default, twice the smoothed
// kinetic energy: for a linear mode <KE_k> = E_k / 2 over a cycle whatever holds the potential part (strain,
// prestress, the centrifugal field of a rotating blade, which kinetic + strain leaves out), and the kinetic energy has
// no static level. The alternative (VibrationEnergy::kinetic_plus_strain) is the smoothed kinetic + strain energy
// less its level before the impulse (the first sample: prestress and static air load); it is right only when the
// blade was at rest in its equilibrium at t = 0 (a relaxed start), and it misses the centrifugal potential.
// Smoothing <.>: a centred moving average over exactly one period of each mode in turn, then once more over the
// longest period. It removes the 2 omega_k oscillation of x_k^2 and of each mode's kinetic/strain exchange, and the
// term of W linear in the amplitude (the steady pressure load times the oscillating displacement, at omega_k) to
// second order in the decay per cycle. All signals get the same smoother, so the regression is consistent.
// Uncertainty: the least-squares standard error s^2 (A^T A)^-1 with s^2 = RSS/(n - p), the residuals of smoothed
// signals counted once per longest period (they are correlated over the smoothing length), combined in quadrature
// with the standard deviation of zeta_a over shifted sub-windows (each refits beta and zeta; weighted by 1/se^2, so a
// sub-window where a fast mode has decayed away does not dominate), which grows when the
// decay is not the model's (a mode energy missed by the filter, a static load still changing, nonlinearity).
// The estimate shares the band filter with the paper's method but neither the extrema nor the envelope fit, and it
// needs no vacuum run: zeta_v does not enter.
#include "post/interface_work.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include <Eigen/Dense>

#include "post/damping.hpp"
#include "post/error.hpp"

namespace tamale::post {
namespace {

bool has_metadata_flow(const Series& s) {
  const auto it = s.metadata.find("medium");
  return it != s.metadata.end() && it->second.find("flow") != std::string::npos;
}

// Centred moving average of x over a span of `span` seconds: (C(t + span/2) - C(t - span/2)) / span with C the
// trapezoidal running integral, linearly interpolated between samples (so the span need not be a whole number of
// samples: a full period is averaged exactly). Near the ends the span is clipped to the record.
std::vector<double> moving_average(const std::vector<double>& x, double dt, double span) {
  const std::size_t n = x.size();
  std::vector<double> c(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) c[i] = c[i - 1] + 0.5 * dt * (x[i - 1] + x[i]);
  const double t_last = dt * static_cast<double>(n - 1);
  const auto integral_at = [&](double t) {
    t = std::clamp(t, 0.0, t_last);
    const double u = t / dt;
    const auto i = std::min(static_cast<std::size_t>(u), n - 2);
    const double f = u - static_cast<double>(i);
    // the exact integral of the linear interpolant of x inside the step
    return c[i] + dt * (f * x[i] + 0.5 * f * f * (x[i + 1] - x[i]));
  };
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = dt * static_cast<double>(i);
    const double a = std::clamp(t - 0.5 * span, 0.0, t_last), b = std::clamp(t + 0.5 * span, 0.0, t_last);
    out[i] = b > a ? (integral_at(b) - integral_at(a)) / (b - a) : x[i];
  }
  return out;
}

struct Smoother {
  std::vector<double> spans;  ///< [s], applied in turn
  [[nodiscard]] double half_width() const {
    double h = 0;
    for (double s : spans) h += 0.5 * s;
    return h;
  }
  [[nodiscard]] std::vector<double> operator()(std::vector<double> x, double dt) const {
    for (double s : spans) x = moving_average(x, dt, s);
    return x;
  }
};

struct CoreFit {
  std::vector<double> beta, zeta, zeta_se, energy_start, energy_integral;
  double energy_rms = 0, work_rms = 0, work_change = 0;
  std::vector<double> energy_model, work, work_model;
};

// beta and zeta on samples [i0, i1] (inclusive) of the smoothed signals.
CoreFit core_fit(const std::vector<double>& vib_energy, const std::vector<std::vector<double>>& env2,
                 const std::vector<double>& work, const std::vector<double>& omega, double dt, std::size_t i0,
                 std::size_t i1, double correlation_samples) {
  const std::size_t n = i1 - i0 + 1, modes = env2.size();
  CoreFit f;
  // beta_k: sum_k beta_k env_k^2 = E_vib
  Eigen::MatrixXd phi(n, modes);
  Eigen::VectorXd e(n);
  for (std::size_t i = 0; i < n; ++i) {
    e(i) = vib_energy[i0 + i];
    for (std::size_t k = 0; k < modes; ++k) phi(i, k) = env2[k][i0 + i];
  }
  const auto qr_e = phi.colPivHouseholderQr();
  if (qr_e.rank() < static_cast<Eigen::Index>(modes))
    throw AnalysisError("interface work: the mode envelopes are linearly dependent in the window (rank " +
                        std::to_string(qr_e.rank()) + " of " + std::to_string(modes) + ")");
  const Eigen::VectorXd beta = qr_e.solve(e);
  const Eigen::VectorXd e_model = phi * beta;
  const double e_rms = std::sqrt(e.squaredNorm() / static_cast<double>(n));
  f.energy_rms = e_rms > 0 ? std::sqrt((e - e_model).squaredNorm() / static_cast<double>(n)) / e_rms
                           : std::numeric_limits<double>::quiet_NaN();
  f.energy_model.assign(e_model.data(), e_model.data() + n);
  f.beta.assign(beta.data(), beta.data() + static_cast<Eigen::Index>(modes));
  // X_k(t) = int_{t_a}^t 2 omega_k beta_k env_k^2 dt' (trapezoid); fit dW = c - sum_k zeta_k X_k.
  Eigen::MatrixXd a(n, modes + 1);
  Eigen::VectorXd y(n);
  a.col(0).setOnes();
  for (std::size_t k = 0; k < modes; ++k) {
    double x = 0;
    a(0, static_cast<Eigen::Index>(k + 1)) = 0;
    for (std::size_t i = 1; i < n; ++i) {
      const double p0 = 2 * omega[k] * beta(static_cast<Eigen::Index>(k)) * env2[k][i0 + i - 1];
      const double p1 = 2 * omega[k] * beta(static_cast<Eigen::Index>(k)) * env2[k][i0 + i];
      x += 0.5 * dt * (p0 + p1);
      a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k + 1)) = -x;
    }
    f.energy_start.push_back(beta(static_cast<Eigen::Index>(k)) * env2[k][i0]);
    f.energy_integral.push_back(x);
  }
  for (std::size_t i = 0; i < n; ++i) y(i) = work[i0 + i] - work[i0];
  f.work_change = y(static_cast<Eigen::Index>(n - 1));
  const auto qr = a.colPivHouseholderQr();
  if (qr.rank() < static_cast<Eigen::Index>(modes + 1))
    throw AnalysisError("interface work: the energy integrals are linearly dependent in the window");
  const Eigen::VectorXd sol = qr.solve(y);
  const Eigen::VectorXd y_model = a * sol;
  const double rss = (y - y_model).squaredNorm();
  const double n_eff = std::max(static_cast<double>(modes + 2), static_cast<double>(n) / correlation_samples);
  const double p = static_cast<double>(modes + 1);
  // s^2 per sample, unbiased for n_eff independent residuals; each carries 1/c of a sample's information
  // (c = n / n_eff samples per correlation length): cov = s^2 c (A^T A)^-1, columns scaled to unit norm first.
  const double s2 = rss / static_cast<double>(n) * n_eff / std::max(1.0, n_eff - p);
  const Eigen::VectorXd norms = a.colwise().norm().transpose().cwiseMax(std::numeric_limits<double>::min());
  const Eigen::MatrixXd as = a * norms.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd cov_scaled = (as.transpose() * as).inverse() * (s2 * static_cast<double>(n) / n_eff);
  const Eigen::MatrixXd cov = norms.cwiseInverse().asDiagonal() * cov_scaled * norms.cwiseInverse().asDiagonal();
  for (std::size_t k = 0; k < modes; ++k) {
    f.zeta.push_back(sol(static_cast<Eigen::Index>(k + 1)));
    f.zeta_se.push_back(std::sqrt(std::max(0.0, cov(static_cast<Eigen::Index>(k + 1), static_cast<Eigen::Index>(k + 1)))));
  }
  f.work_rms = std::abs(f.work_change) > 0 ? std::sqrt(rss / static_cast<double>(n)) / std::abs(f.work_change)
                                           : std::numeric_limits<double>::quiet_NaN();
  f.work.assign(y.data(), y.data() + n);
  f.work_model.assign(y_model.data(), y_model.data() + n);
  return f;
}

}  // namespace

bool is_flow_history(const Series& s) {
  if (const auto it = s.metadata.find("medium"); it != s.metadata.end()) return has_metadata_flow(s);
  return s.has_column("energy_solid_kinetic") || s.has_column("interface_work") || s.has_column("mdot_in");
}

std::optional<BladeEnergyColumns> blade_energy_columns(const Series& s) {
  if (s.has_column("energy_solid_kinetic") && s.has_column("energy_solid_strain"))
    return BladeEnergyColumns{"energy_solid_kinetic", "energy_solid_strain"};
  if (is_flow_history(s)) return std::nullopt;  // energy_kinetic there is the air's
  if (s.has_column("energy_kinetic") && s.has_column("energy_strain"))
    return BladeEnergyColumns{"energy_kinetic", "energy_strain"};
  return std::nullopt;
}

InterfaceWorkEstimate estimate_interface_work(const std::vector<double>& t, double dt,
                                              const std::vector<double>& kinetic, const std::vector<double>& strain,
                                              const std::vector<double>& interface_work,
                                              const std::vector<InterfaceWorkModeInput>& modes, double window_begin,
                                              double window_end, const InterfaceWorkOptions& options) {
  InterfaceWorkEstimate est;
  const std::size_t n = t.size();
  if (modes.empty()) throw AnalysisError("interface work: no modes");
  const bool twice_kinetic = options.energy == VibrationEnergy::twice_kinetic;
  std::vector<double> blade_energy(n);
  if (kinetic.size() != n || (!twice_kinetic && strain.size() != n) || interface_work.size() != n || n < 16)
    throw AnalysisError("interface work: signals of different lengths or too short");
  for (std::size_t i = 0; i < n; ++i) blade_energy[i] = twice_kinetic ? 2 * kinetic[i] : kinetic[i] + strain[i];
  for (const auto& m : modes)
    if (m.response.size() != n || !(m.omega > 0))
      throw AnalysisError("interface work: mode " + m.name + " has no response on the grid or no frequency");
  // The smoother: one period of each mode, then the longest again.
  Smoother smooth;
  double longest = 0;
  for (const auto& m : modes) {
    const double period = 2 * std::numbers::pi / m.omega;
    smooth.spans.push_back(period);
    longest = std::max(longest, period);
  }
  smooth.spans.push_back(longest);
  // The window, kept a smoothing half-width from the record's ends (the clipped average is biased there).
  const double margin = smooth.half_width();
  const double lo = t.front() + margin, hi = t.back() - margin;
  double a = window_begin, b = window_end;
  if (a < lo || b > hi) {
    est.warnings.push_back("interface-work window " + format_number(a) + ":" + format_number(b) + " s clipped to " +
                           format_number(std::max(a, lo)) + ":" + format_number(std::min(b, hi)) +
                           " s (the smoothing needs " + format_number(margin) + " s at the record's ends)");
    a = std::max(a, lo);
    b = std::min(b, hi);
  }
  if (!(b - a >= 2 * longest))
    throw AnalysisError("interface work: window " + format_number(a) + ":" + format_number(b) + " s shorter than two periods (" +
                        format_number(2 * longest) + " s)");
  const auto index_of = [&](double time) {
    return static_cast<std::size_t>(std::clamp(std::llround((time - t.front()) / dt), 0LL, static_cast<long long>(n - 1)));
  };
  const std::size_t i0 = index_of(a), i1 = index_of(b);
  est.window_begin = t[i0];
  est.window_end = t[i1];

  est.static_energy = twice_kinetic ? 0.0 : blade_energy.front();
  std::vector<double> vib = smooth(blade_energy, dt);
  for (double& v : vib) v -= est.static_energy;
  const std::vector<double> work = smooth(interface_work, dt);
  std::vector<std::vector<double>> env2;
  std::vector<double> omega;
  for (const auto& m : modes) {
    std::vector<double> sq(n);
    for (std::size_t i = 0; i < n; ++i) sq[i] = 2 * m.response[i] * m.response[i];
    env2.push_back(smooth(sq, dt));
    omega.push_back(m.omega);
  }
  const double correlation = longest / dt;
  const CoreFit full = core_fit(vib, env2, work, omega, dt, i0, i1, correlation);
  // Sub-windows: shifted evenly, each refits beta and zeta.
  std::vector<std::vector<double>> sub(modes.size()), sub_weight(modes.size());
  const std::size_t len = static_cast<std::size_t>(options.sub_window_fraction * static_cast<double>(i1 - i0));
  if (options.sub_windows >= 2 && static_cast<double>(len) * dt >= 2 * longest) {
    for (std::size_t j = 0; j < options.sub_windows; ++j) {
      const std::size_t s0 = i0 + (i1 - i0 - len) * j / (options.sub_windows - 1);
      try {
        const CoreFit f = core_fit(vib, env2, work, omega, dt, s0, s0 + len, correlation);
        for (std::size_t k = 0; k < modes.size(); ++k) {
          sub[k].push_back(f.zeta[k]);
          sub_weight[k].push_back(f.zeta_se[k] > 0 ? 1 / (f.zeta_se[k] * f.zeta_se[k]) : 0.0);
        }
      } catch (const AnalysisError&) {
        // a singular sub-window is left out; the spread uses the others
      }
    }
  }
  for (std::size_t k = 0; k < modes.size(); ++k) {
    InterfaceWorkMode m;
    m.name = modes[k].name;
    m.omega = omega[k];
    m.beta = full.beta[k];
    m.zeta = full.zeta[k];
    m.zeta_lsq_std = full.zeta_se[k];
    m.zeta_spread = std::numeric_limits<double>::quiet_NaN();
    // Weighted by each sub-window's 1/se^2: a late sub-window where a fast-decaying mode has no energy left says
    // little about its zeta and must not dominate the spread.
    double w_sum = 0, w2_sum = 0, mean = 0;
    for (std::size_t j = 0; j < sub[k].size(); ++j) {
      w_sum += sub_weight[k][j];
      w2_sum += sub_weight[k][j] * sub_weight[k][j];
      mean += sub_weight[k][j] * sub[k][j];
    }
    if (sub[k].size() >= 2 && w_sum > 0 && w_sum * w_sum > w2_sum) {
      mean /= w_sum;
      double var = 0;
      for (std::size_t j = 0; j < sub[k].size(); ++j) var += sub_weight[k][j] * (sub[k][j] - mean) * (sub[k][j] - mean);
      m.zeta_spread = std::sqrt(var / (w_sum - w2_sum / w_sum));  // unbiased weighted variance (reliability weights)
    }
    m.zeta_std = std::hypot(m.zeta_lsq_std, std::isfinite(m.zeta_spread) ? m.zeta_spread : 0.0);
    m.energy_start = full.energy_start[k];
    m.energy_integral = full.energy_integral[k];
    m.energy_lost = m.zeta * m.energy_integral;
    if (!(m.beta > 0))
      est.warnings.push_back(m.name + ": fitted modal energy factor beta = " + format_number(m.beta) +
                             " J/m^2 <= 0: the blade energy does not follow this mode's envelope");
    if (!(m.zeta > 0))
      est.warnings.push_back(m.name + ": interface-work zeta_a = " + format_number(m.zeta) +
                             " <= 0: the air feeds this mode (or the work is dominated by something else)");
    est.modes.push_back(m);
  }
  est.work_change = full.work_change;
  est.energy_fit_rms = full.energy_rms;
  est.work_fit_rms = full.work_rms;
  if (full.energy_rms > 0.1)
    est.warnings.push_back("the filtered modes explain the blade's vibration energy only to " +
                           format_number(std::round(1000 * full.energy_rms) / 10) +
                           " % rms (static deflection still changing, or energy in modes not analysed)");
  est.t.assign(t.begin() + static_cast<std::ptrdiff_t>(i0), t.begin() + static_cast<std::ptrdiff_t>(i1 + 1));
  est.energy.assign(vib.begin() + static_cast<std::ptrdiff_t>(i0), vib.begin() + static_cast<std::ptrdiff_t>(i1 + 1));
  est.energy_model = full.energy_model;
  est.work = full.work;
  est.work_model = full.work_model;
  est.available = true;
  return est;
}

InterfaceWorkEstimate estimate_interface_work(const Series& series, const ModesReport& report,
                                              const InterfaceWorkOptions& options, double window_begin,
                                              double window_end) {
  InterfaceWorkEstimate est;
  if (!series.has_column("interface_work")) {
    est.note = "no interface_work column (" + std::string(is_flow_history(series) ? "a flow run without the blade"
                                                                                 : "a vacuum run") +
               "): interface-work estimate not applicable";
    return est;
  }
  const auto columns = blade_energy_columns(series);
  if (!columns) {
    est.note = "no blade energy columns (energy_solid_kinetic, energy_solid_strain): interface-work estimate not "
               "applicable (a flow history's energy_kinetic is the air's)";
    return est;
  }
  if (report.modes.empty()) {
    est.note = "no modes analysed";
    return est;
  }
  std::vector<InterfaceWorkModeInput> modes;
  double a = std::numeric_limits<double>::infinity(), b = -a;
  std::vector<std::string> frequency_notes;
  for (const auto& m : report.modes) {
    // The extrema frequency (Table 2's) when it lies in the mode's band; else the band's spectral peak (the extrema
    // of a short or beating record can miss half-cycles).
    double f = m.frequency.frequency_hz;
    if (!(f >= m.band.low_hz && f < m.band.high_hz)) {
      frequency_notes.push_back(m.name + ": omega from the spectral peak " + format_number(m.band.peak_hz) +
                                " Hz (the extrema frequency " + format_number(f) + " Hz lies outside the band)");
      f = m.band.peak_hz;
    }
    modes.push_back({m.name, 2 * std::numbers::pi * f, m.response});
    a = std::min(a, m.fit_window.begin);
    b = std::max(b, m.fit_window.end);
  }
  if (window_end > window_begin) {
    a = window_begin;
    b = window_end;
  }
  const bool twice_kinetic = options.energy == VibrationEnergy::twice_kinetic;
  const std::vector<double> none;
  est = estimate_interface_work(series.t, series.dt, series.column(columns->kinetic),
                                twice_kinetic ? none : series.column(columns->strain), series.column("interface_work"),
                                modes, a, b, options);
  est.warnings.insert(est.warnings.begin(), frequency_notes.begin(), frequency_notes.end());
  est.energy_columns = twice_kinetic ? "2 x " + columns->kinetic : columns->kinetic + " + " + columns->strain;
  est.note = "from interface_work and " + est.energy_columns + " over " + format_number(est.window_begin) + ":" +
             format_number(est.window_end) + " s";
  return est;
}

}  // namespace tamale::post
