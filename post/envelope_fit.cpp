// Envelope fits A exp(-t omega_n zeta) to |peak/trough| values (paper p. 8) by Eigen's Levenberg-Marquardt, started
// from the log-linear regression. The residual is taken on the values, not their logs, as the paper's least squares;
// the covariance s^2 (J^T J)^-1 then carries the scatter of the extrema (beating with a neighbouring mode, noise).
#include "post/envelope_fit.hpp"

#include <cmath>
#include <optional>

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>

#include "post/error.hpp"

namespace tamale::post {
namespace {

// Parameters: (A, zeta) when free, (zeta) when A is fixed.
struct EnvelopeFunctor : Eigen::DenseFunctor<double> {
  EnvelopeFunctor(const std::vector<Extremum>& extrema, double omega_n, std::optional<double> fixed_amplitude)
      : Eigen::DenseFunctor<double>(fixed_amplitude ? 1 : 2, static_cast<int>(extrema.size())),
        e_(extrema), omega_(omega_n), fixed_(fixed_amplitude) {}

  int operator()(const InputType& p, ValueType& r) const {
    const double a = fixed_ ? *fixed_ : p(0), zeta = p(p.size() - 1);
    for (Eigen::Index i = 0; i < r.size(); ++i) {
      const auto& e = e_[static_cast<std::size_t>(i)];
      r(i) = a * std::exp(-e.t * omega_ * zeta) - std::abs(e.value);
    }
    return 0;
  }
  int df(const InputType& p, JacobianType& jac) const {
    const double a = fixed_ ? *fixed_ : p(0), zeta = p(p.size() - 1);
    for (Eigen::Index i = 0; i < jac.rows(); ++i) {
      const double t = e_[static_cast<std::size_t>(i)].t, g = std::exp(-t * omega_ * zeta);
      if (!fixed_) jac(i, 0) = g;
      jac(i, jac.cols() - 1) = -a * t * omega_ * g;
    }
    return 0;
  }

 private:
  const std::vector<Extremum>& e_;
  double omega_;
  std::optional<double> fixed_;
};

EnvelopeFit fit(const std::vector<Extremum>& extrema, double omega_n, std::optional<double> fixed_amplitude) {
  const std::size_t n = extrema.size();
  if (n < 3)
    throw AnalysisError("too few extrema for an envelope fit (" + std::to_string(n) + " in the window, need 3)");
  if (!(omega_n > 0)) throw AnalysisError("envelope fit: natural frequency must be positive");
  // Start: ln|v| = ln A - omega zeta t by linear least squares (or with A fixed, the mean slope).
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (const auto& e : extrema) {
    const double y = std::log(std::max(std::abs(e.value), 1e-300));
    st += e.t;
    sy += y;
    stt += e.t * e.t;
    sty += e.t * y;
  }
  const auto dn = static_cast<double>(n);
  double slope = (dn * sty - st * sy) / (dn * stt - st * st);
  double log_a = (sy - slope * st) / dn;
  if (fixed_amplitude) {
    if (!(*fixed_amplitude > 0)) throw AnalysisError("envelope fit: fixed amplitude must be positive");
    log_a = std::log(*fixed_amplitude);
    slope = (sty - log_a * st) / stt;
  }
  EnvelopeFunctor functor(extrema, omega_n, fixed_amplitude);
  Eigen::VectorXd p(fixed_amplitude ? 1 : 2);
  if (!fixed_amplitude) p(0) = std::exp(log_a);
  p(p.size() - 1) = -slope / omega_n;
  Eigen::LevenbergMarquardt<EnvelopeFunctor> lm(functor);
  lm.setXtol(1e-14);
  lm.setFtol(1e-14);
  lm.minimize(p);

  Eigen::VectorXd r(static_cast<Eigen::Index>(n));
  Eigen::MatrixXd jac(static_cast<Eigen::Index>(n), p.size());
  functor(p, r);
  functor.df(p, jac);
  const double rss = r.squaredNorm();
  const double dof = dn - static_cast<double>(p.size());
  const Eigen::MatrixXd cov = (rss / dof) * (jac.transpose() * jac).inverse();

  EnvelopeFit f;
  f.amplitude = fixed_amplitude ? *fixed_amplitude : p(0);
  f.amplitude_std = fixed_amplitude ? 0.0 : std::sqrt(std::max(0.0, cov(0, 0)));
  f.zeta = p(p.size() - 1);
  f.zeta_std = std::sqrt(std::max(0.0, cov(p.size() - 1, p.size() - 1)));
  f.omega_n = omega_n;
  f.tau_s = 1 / (omega_n * f.zeta);
  f.rms_residual = std::sqrt(rss / dn);
  f.points = n;
  f.amplitude_fixed = fixed_amplitude.has_value();
  if (!std::isfinite(f.zeta) || !std::isfinite(f.amplitude))
    throw AnalysisError("envelope fit did not converge (" + std::to_string(n) + " extrema)");
  return f;
}

}  // namespace

EnvelopeFit fit_envelope(const std::vector<Extremum>& extrema, double omega_n) {
  return fit(extrema, omega_n, std::nullopt);
}

EnvelopeFit fit_envelope_fixed_amplitude(const std::vector<Extremum>& extrema, double omega_n, double amplitude) {
  return fit(extrema, omega_n, amplitude);
}

}  // namespace tamale::post
