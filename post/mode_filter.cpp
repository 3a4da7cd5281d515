// Band filtering of the modal responses (paper p. 7). The paper's sharp cutoffs are kept; what this file adds is the
// edge handling. An FFT sees the record as periodic: the cut at T (mid-oscillation: bending barely decays in 20 ms) is
// a step, and an impulse response starting at t = 0 is a slope kink; a sharp band edge turns either into ringing at the
// cutoff frequency that decays only like 1/t and lands in the paper's windows (torsion from 0.5 ms). Zero padding stops
// the wrap-around but leaves both. At the start, reflecting the record point-symmetrically about its first sample,
// x(-s) = 2 x(0) - x(s), continues value and slope for any signal (an impulse response from rest then has no edge at
// all); at the end the same reflection would carry the level 2 x(T) into the extension, which rings from T in every
// band, so there a half-cosine taper over the last 10 % is used instead, and the default windows stay before it.
// tests/post/test_mode_filter.cpp holds these choices to numbers.
#include "post/mode_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "post/error.hpp"
#include "post/fft.hpp"

namespace tamale::post {
namespace {

std::size_t argmin_psd(const Spectrum& s, std::size_t first, std::size_t last) {
  std::size_t best = first;
  for (std::size_t k = first; k <= last; ++k)
    if (s.psd[k] < s.psd[best]) best = k;
  return best;
}

double hann_down(std::size_t s, std::size_t length) {  // 1 at s = 0, 0 at s = length, zero slope at both
  return 0.5 * (1 + std::cos(std::numbers::pi * static_cast<double>(s) / static_cast<double>(length)));
}

void taper_end(std::vector<double>& y, double fraction) {
  const std::size_t n = y.size();
  const auto taper = static_cast<std::size_t>(std::clamp(fraction, 0.0, 1.0) * static_cast<double>(n));
  for (std::size_t j = 1; j <= taper; ++j) y[n - 1 - taper + j] *= hann_down(j, taper);
}

// [Hann-tapered point reflection of y about y[0] | y]: starts at zero with zero slope, C1 at the join.
std::vector<double> reflect_start(const std::vector<double>& y) {
  const std::size_t n = y.size(), r = n - 1;
  std::vector<double> out(n + r);
  for (std::size_t s = 1; s <= r; ++s) out[r - s] = (2 * y.front() - y[s]) * hann_down(s, r);
  std::copy(y.begin(), y.end(), out.begin() + static_cast<std::ptrdiff_t>(r));
  return out;
}

}  // namespace

std::vector<Band> compute_bands(const Spectrum& s, const std::vector<SpectralPeak>& peaks) {
  std::vector<Band> bands;
  if (peaks.empty()) return bands;
  const std::size_t last_bin = s.psd.size() - 1;
  for (std::size_t m = 0; m < peaks.size(); ++m) {
    Band b;
    b.peak_hz = peaks[m].frequency_hz;
    // No neighbour below: the paper's rule within one octave, which keeps the steady part's residue (DC and a slow
    // drift, from the mean not being exactly the equilibrium) out of the lowest mode.
    const std::size_t lo_first =
        m == 0 ? std::max<std::size_t>(1, static_cast<std::size_t>(0.5 * peaks[m].frequency_hz / s.df))
               : peaks[m - 1].bin + 1;
    const std::size_t lo_last = peaks[m].bin - 1;
    b.low_hz = s.frequency[lo_first <= lo_last ? argmin_psd(s, lo_first, lo_last) : peaks[m].bin];
    std::size_t hi_last = 0;
    if (m + 1 < peaks.size()) {
      hi_last = peaks[m + 1].bin - 1;
    } else {
      // No neighbour above: the paper's rule within one octave, so that broadband noise up to Nyquist stays out.
      hi_last = std::min(last_bin, static_cast<std::size_t>(2 * peaks[m].frequency_hz / s.df));
    }
    const std::size_t hi_first = peaks[m].bin + 1;
    b.high_hz = s.frequency[hi_first <= hi_last ? argmin_psd(s, hi_first, hi_last) : last_bin];
    bands.push_back(b);
  }
  for (std::size_t m = 1; m < bands.size(); ++m) bands[m].low_hz = bands[m - 1].high_hz;  // shared cutoff
  return bands;
}

std::vector<double> remove_steady(const std::vector<double>& x) {
  double mean = 0;
  for (const double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  std::vector<double> y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] - mean;
  return y;
}

std::vector<std::vector<double>> band_filter(const std::vector<double>& x, double dt, const std::vector<Band>& bands,
                                             const FilterOptions& options) {
  const std::size_t n = x.size();
  if (n < 4) throw AnalysisError("band filter: signal too short");
  auto y = remove_steady(x);
  std::size_t offset = 0, n_fft = n;
  std::vector<double> input;
  switch (options.edges) {
    case EdgeHandling::circular:
      input = y;
      break;
    case EdgeHandling::zero_pad:
      input = y;
      n_fft = detail::fft_length(2 * n);
      break;
    case EdgeHandling::taper:
      taper_end(y, options.end_taper_fraction);
      input = y;
      n_fft = detail::fft_length(2 * n);
      break;
    case EdgeHandling::reflect:
      taper_end(y, options.end_taper_fraction);
      input = reflect_start(y);
      offset = n - 1;
      n_fft = detail::fft_length(input.size() + n / 2);
      break;
  }
  const auto spectrum = detail::forward_fft(input, n_fft);
  const double df = 1.0 / (static_cast<double>(n_fft) * dt);
  std::vector<std::vector<double>> out;
  out.reserve(bands.size());
  std::vector<std::complex<double>> masked(n_fft);
  for (const auto& band : bands) {
    for (std::size_t k = 0; k < n_fft; ++k) {
      const double f = static_cast<double>(std::min(k, n_fft - k)) * df;  // negative frequencies mirror positive
      masked[k] = (f >= band.low_hz && f < band.high_hz) ? spectrum[k] : std::complex<double>(0, 0);
    }
    const auto time = detail::inverse_fft(masked);
    out.emplace_back(time.begin() + static_cast<std::ptrdiff_t>(offset),
                     time.begin() + static_cast<std::ptrdiff_t>(offset + n));
  }
  return out;
}

std::vector<double> band_filter(const std::vector<double>& x, double dt, const Band& band,
                                const FilterOptions& options) {
  return band_filter(x, dt, std::vector<Band>{band}, options).front();
}

}  // namespace tamale::post
