// Matrix pencil estimator (Hua & Sarkar 1990). The unfiltered history is low-passed at
// 0.8 x the new Nyquist frequency and decimated to ~10 samples per period of the highest mode: the pencil needs a
// few samples per period, not the solver's hundreds, and the SVD of the Hankel matrix stays small (a few hundred rows).
// All modes are modelled together (2 poles each plus spare ones for noise), so no band filter is involved.
#include "post/matrix_pencil.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>

#include <Eigen/Dense>

#include "post/error.hpp"
#include "post/mode_filter.hpp"

namespace tamale::post {

std::vector<Pole> matrix_pencil(const std::vector<double>& x, double dt, std::size_t order, double pencil_fraction) {
  const auto n = static_cast<Eigen::Index>(x.size());
  const auto l = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(pencil_fraction * static_cast<double>(n)), 1,
                                          n - 2);
  const auto m = std::min<Eigen::Index>(static_cast<Eigen::Index>(order), l);
  if (n < 6 || m < 1) throw AnalysisError("matrix pencil: too few samples (" + std::to_string(n) + ")");
  Eigen::MatrixXd hankel(n - l, l + 1);
  for (Eigen::Index r = 0; r < n - l; ++r)
    for (Eigen::Index c = 0; c <= l; ++c) hankel(r, c) = x[static_cast<std::size_t>(r + c)];
  // Right singular vectors span the shifted Vandermonde rows; their shift invariance gives the poles z.
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(hankel, Eigen::ComputeThinV);
  const Eigen::MatrixXd v = svd.matrixV().leftCols(m);
  const Eigen::MatrixXd v1 = v.topRows(l), v2 = v.bottomRows(l);
  const Eigen::MatrixXd phi = v1.completeOrthogonalDecomposition().solve(v2);
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(phi);
  const Eigen::VectorXcd z = eig.eigenvalues();

  // Complex amplitudes by least squares on the Vandermonde basis.
  Eigen::MatrixXcd vander(n, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    std::complex<double> p(1, 0);
    for (Eigen::Index k = 0; k < n; ++k) {
      vander(k, i) = p;
      p *= z(i);
    }
  }
  const Eigen::VectorXcd xc = Eigen::Map<const Eigen::VectorXd>(x.data(), n).cast<std::complex<double>>();
  const Eigen::VectorXcd c = vander.completeOrthogonalDecomposition().solve(xc);

  std::vector<Pole> poles;
  for (Eigen::Index i = 0; i < m; ++i) {
    if (std::abs(z(i)) == 0) continue;
    const std::complex<double> s = std::log(z(i)) / dt;
    if (s.imag() < 0) continue;  // conjugate partner of a pole already listed
    Pole p;
    p.frequency_hz = s.imag() / (2 * std::numbers::pi);
    p.sigma = -s.real();
    p.zeta = p.sigma / std::abs(s);
    p.amplitude = (s.imag() > 0 ? 2.0 : 1.0) * std::abs(c(i));
    poles.push_back(p);
  }
  std::sort(poles.begin(), poles.end(), [](const auto& a, const auto& b) { return a.frequency_hz < b.frequency_hz; });
  return poles;
}

PencilEstimate estimate_pencil(const std::vector<double>& x, double t0, double dt, double t_begin, double t_end,
                               double target_hz, double band_low_hz, double band_high_hz, std::size_t n_modes,
                               double top_hz, const PencilOptions& options) {
  const std::size_t decimation =
      std::max<std::size_t>(1, static_cast<std::size_t>(1 / (dt * options.samples_per_period * top_hz)));
  const double dt_dec = dt * static_cast<double>(decimation);
  // Anti-alias low-pass far above every mode (the same edge-safe FFT filter, one band from DC).
  const auto low = decimation > 1 ? band_filter(x, dt, Band{0, 0.8 * 0.5 / dt_dec, 0}) : remove_steady(x);
  const std::size_t order = 2 * n_modes + options.extra_order;

  // The pole of this mode from the decimated samples in [a, b]; amplitude extrapolated to t = 0.
  const auto estimate = [&](double a, double b, std::size_t& samples) -> std::optional<Pole> {
    const auto first = static_cast<std::size_t>(std::max(0.0, std::ceil((a - t0) / dt)));
    std::vector<double> y;
    for (std::size_t i = first; i < low.size() && t0 + static_cast<double>(i) * dt <= b; i += decimation)
      y.push_back(low[i]);
    samples = y.size();
    if (y.size() < 3 * order) return std::nullopt;
    const auto poles = matrix_pencil(y, dt_dec, order);
    std::optional<Pole> best;
    for (const auto& p : poles)
      if (p.frequency_hz >= band_low_hz && p.frequency_hz < band_high_hz &&
          (!best || std::abs(p.frequency_hz - target_hz) < std::abs(best->frequency_hz - target_hz)))
        best = p;
    if (best) best->amplitude *= std::exp(best->sigma * (t0 + static_cast<double>(first) * dt));
    return best;
  };

  std::size_t samples = 0;
  const auto full = estimate(t_begin, t_end, samples);
  if (!full)
    throw AnalysisError("matrix pencil: no pole between " + std::to_string(band_low_hz) + " and " +
                        std::to_string(band_high_hz) + " Hz (" + std::to_string(samples) + " samples in the window)");
  PencilEstimate e;
  e.frequency_hz = full->frequency_hz;
  e.zeta = full->zeta;
  e.amplitude = full->amplitude;
  e.samples = samples;
  // Spread over sub-windows of 2/3 the length: conservative for the full window (fewer samples each), and it also
  // reacts to a decay that is not one exponential across the window.
  std::vector<double> zetas;
  const double span = t_end - t_begin, sub = span * 2.0 / 3.0;
  for (std::size_t j = 0; j < options.subwindows; ++j) {
    const double a = t_begin + (options.subwindows > 1 ? static_cast<double>(j) / static_cast<double>(options.subwindows - 1) : 0.0) * (span - sub);
    std::size_t unused = 0;
    if (const auto p = estimate(a, a + sub, unused)) zetas.push_back(p->zeta);
  }
  e.subwindows = zetas.size();
  if (zetas.size() >= 2) {
    double mean = 0;
    for (const double z : zetas) mean += z;
    mean /= static_cast<double>(zetas.size());
    double var = 0;
    for (const double z : zetas) var += (z - mean) * (z - mean);
    e.zeta_std = std::sqrt(var / static_cast<double>(zetas.size() - 1));
  } else {
    e.zeta_std = std::numeric_limits<double>::quiet_NaN();
  }
  return e;
}

}  // namespace tamale::post
