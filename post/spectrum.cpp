// PSD and mode-peak detection (see spectrum.hpp). The default half-Hann taper starts at 1 where the impulse response
// is largest and ends at 0 with zero slope, so a record cut mid-oscillation (bending barely decays in 20 ms) gives no
// truncation side lobes that would pass for modes; peaks of a decaying response are then smooth Lorentzian-like
// lobes whose log is close to a parabola at the top, hence Gaussian (log-parabolic) sub-bin interpolation.
#include "post/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "post/error.hpp"
#include "post/fft.hpp"

namespace tamale::post {

double parabolic_offset(double ym, double y0, double yp) {
  const double denom = ym - 2 * y0 + yp;
  if (denom >= 0) return 0;  // not a strict maximum: keep the grid point
  return std::clamp(0.5 * (ym - yp) / denom, -1.0, 1.0);
}

Spectrum compute_psd(const std::vector<double>& x, double dt, const SpectrumOptions& options) {
  const std::size_t n = x.size();
  if (n < 4) throw AnalysisError("spectrum: signal too short (" + std::to_string(n) + " samples)");
  std::vector<double> w(n, 1.0);
  if (options.window == SpectrumWindow::half_hann)
    for (std::size_t i = 0; i < n; ++i)
      w[i] = 0.5 * (1 + std::cos(std::numbers::pi * static_cast<double>(i) / static_cast<double>(n - 1)));
  double sw = 0, swx = 0, sw2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sw += w[i];
    swx += w[i] * x[i];
    sw2 += w[i] * w[i];
  }
  // The weighted mean makes the tapered signal's DC bin exactly zero: the steady part leaves no low-frequency lobe.
  const double mean = swx / sw;
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = (x[i] - mean) * w[i];

  Spectrum s;
  s.n_fft = detail::fft_length(std::max<std::size_t>(1, options.pad_factor) * n);
  s.df = 1.0 / (static_cast<double>(s.n_fft) * dt);
  s.resolution_hz = 1.0 / (static_cast<double>(n) * dt);
  const auto spectrum = detail::forward_fft(y, s.n_fft);
  const std::size_t half = s.n_fft / 2;
  s.frequency.resize(half + 1);
  s.psd.resize(half + 1);
  const double scale = dt / sw2;
  for (std::size_t k = 0; k <= half; ++k) {
    s.frequency[k] = static_cast<double>(k) * s.df;
    s.psd[k] = (k == 0 || k == half ? 1.0 : 2.0) * scale * std::norm(spectrum[k]);
  }
  return s;
}

PeakSearch search_peaks(const Spectrum& s, const PeakOptions& options) {
  PeakSearch result;
  const std::size_t n = s.psd.size();
  if (n < 3) return result;
  const double f_min = std::max(options.min_frequency_hz, 3 * s.resolution_hz);
  const double f_max = options.max_frequency_hz > 0 ? options.max_frequency_hz : s.frequency.back();
  std::vector<double> sorted(s.psd.begin() + 1, s.psd.end());
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double floor = sorted[sorted.size() / 2];
  const double top = *std::max_element(s.psd.begin() + 1, s.psd.end());

  std::vector<SpectralPeak> peaks;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double p = s.psd[i];
    if (!(p > s.psd[i - 1] && p >= s.psd[i + 1])) continue;
    if (s.frequency[i] < f_min || s.frequency[i] > f_max) continue;
    if (p < options.min_above_floor * floor || p < options.min_relative_to_max * top) continue;
    // Prominence as a ratio: each base is the lowest PSD between the peak and the nearest higher point on that side.
    double left = p, right = p;
    for (std::size_t j = i; j-- > 0 && s.psd[j] <= p;) left = std::min(left, s.psd[j]);
    for (std::size_t j = i + 1; j < n && s.psd[j] <= p; ++j) right = std::min(right, s.psd[j]);
    const double base = std::max({left, right, std::numeric_limits<double>::min()});
    const double prominence = p / base;
    if (prominence < options.min_prominence) continue;
    const double offset = parabolic_offset(std::log(std::max(s.psd[i - 1], 1e-300)), std::log(p),
                                           std::log(std::max(s.psd[i + 1], 1e-300)));
    peaks.push_back({i, (static_cast<double>(i) + offset) * s.df, p, prominence, 0});
  }
  if (peaks.empty()) return result;
  // Strongest first: significance relative to the strongest, then the safety cap.
  std::sort(peaks.begin(), peaks.end(), [](const auto& a, const auto& b) { return a.psd > b.psd; });
  const double strongest = peaks.front().psd;
  for (auto& p : peaks) p.relative_psd = p.psd / strongest;
  const auto text = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return std::string(buf);
  };
  for (std::size_t k = 0; k < peaks.size(); ++k) {
    if (peaks[k].relative_psd < options.min_relative_to_strongest)
      result.rejected.push_back({peaks[k], "PSD " + text(peaks[k].relative_psd) + " of the strongest peak, below " +
                                               text(options.min_relative_to_strongest)});
    else if (result.kept.size() >= options.max_peaks)
      result.rejected.push_back({peaks[k], "beyond the " + std::to_string(options.max_peaks) + " strongest peaks"});
    else
      result.kept.push_back(peaks[k]);
  }
  const auto by_frequency = [](const auto& a, const auto& b) { return a.frequency_hz < b.frequency_hz; };
  std::sort(result.kept.begin(), result.kept.end(), by_frequency);
  // The paper's modes are the first ones (first bending, first torsion): a limit keeps the lowest.
  if (options.max_modes > 0 && result.kept.size() > options.max_modes) {
    for (std::size_t k = options.max_modes; k < result.kept.size(); ++k)
      result.rejected.push_back({result.kept[k], "beyond the " + std::to_string(options.max_modes) +
                                                     " lowest modes (max_modes)"});
    result.kept.resize(options.max_modes);
  }
  std::sort(result.rejected.begin(), result.rejected.end(),
            [](const auto& a, const auto& b) { return a.peak.frequency_hz < b.peak.frequency_hz; });
  return result;
}

std::vector<SpectralPeak> find_peaks(const Spectrum& s, const PeakOptions& options) {
  return search_peaks(s, options).kept;
}

}  // namespace tamale::post
