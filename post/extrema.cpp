// Peaks and troughs of a filtered modal response and the natural frequency from their spacing (paper p. 8, Table 2).
// One extremum per half-cycle (between zero crossings) rather than every local maximum, so residual noise on a band
// signal cannot add spurious extrema; the 3-point parabola places each one to a small fraction of dt, which matters
// because the frequency comes from differences of these times.
#include "post/extrema.hpp"

#include <cmath>

#include "post/error.hpp"
#include "post/spectrum.hpp"

namespace tamale::post {

std::vector<Extremum> find_extrema(const std::vector<double>& x, double t0, double dt, double t_begin, double t_end,
                                   double min_gap_s) {
  const std::size_t n = x.size();
  // Zero crossings as (index of the sample before, interpolated time); a back-and-forth pair closer than min_gap_s
  // is chatter and is dropped as a pair, which leaves the half-cycle around it whole.
  struct Crossing {
    std::size_t index;
    double t;
  };
  std::vector<Crossing> crossings;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if ((x[i] >= 0) == (x[i + 1] >= 0)) continue;
    const double frac = x[i] / (x[i] - x[i + 1]);
    const double tc = t0 + (static_cast<double>(i) + frac) * dt;
    if (!crossings.empty() && tc - crossings.back().t < min_gap_s) {
      crossings.pop_back();
      continue;
    }
    crossings.push_back({i, tc});
  }
  std::vector<Extremum> out;
  for (std::size_t c = 0; c + 1 < crossings.size(); ++c) {
    const std::size_t first = crossings[c].index + 1, last = crossings[c + 1].index;
    if (first > last) continue;
    std::size_t best = first;
    for (std::size_t i = first; i <= last; ++i)
      if (std::abs(x[i]) > std::abs(x[best])) best = i;
    double offset = 0, value = x[best];
    if (best > 0 && best + 1 < n) {
      const double sign = x[best] >= 0 ? 1.0 : -1.0;
      offset = parabolic_offset(sign * x[best - 1], sign * x[best], sign * x[best + 1]);
      value = x[best] - 0.25 * (x[best - 1] - x[best + 1]) * offset;
    }
    const double te = t0 + (static_cast<double>(best) + offset) * dt;
    if (te >= t_begin && te <= t_end) out.push_back({te, value});
  }
  return out;
}

FrequencyEstimate frequency_from_extrema(const std::vector<Extremum>& extrema) {
  const std::size_t n = extrema.size();
  if (n < 3)
    throw AnalysisError("too few extrema for a frequency (" + std::to_string(n) + " in the window, need at least 3)");
  FrequencyEstimate e;
  e.extrema = n;
  const double mean_spacing = (extrema.back().t - extrema.front().t) / static_cast<double>(n - 1);
  e.frequency_hz = 1 / (2 * mean_spacing);
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double f = 1 / (2 * (extrema[i + 1].t - extrema[i].t));
    sum += f;
    sum2 += f * f;
  }
  const auto m = static_cast<double>(n - 1);
  e.std_hz = std::sqrt(std::max(0.0, (sum2 - sum * sum / m) / (m - 1)));
  return e;
}

}  // namespace tamale::post
