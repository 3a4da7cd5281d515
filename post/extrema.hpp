// Peaks and troughs of a filtered modal response (paper p. 8, "Natural Frequencies"): one extremum per
// half-cycle, refined between samples, and the natural frequency from their mean spacing (Table 2).
#pragma once

#include <cstddef>
#include <vector>

namespace tamale::post {

struct Extremum {
  double t = 0;      ///< time [s], parabola-refined
  double value = 0;  ///< signed value, parabola-refined (peaks > 0, troughs < 0)
};

/// Extrema of x (x[i] at t0 + i dt) whose time lies in [t_begin, t_end]: the largest |x| between consecutive zero
/// crossings, only for half-cycles closed by a crossing on both sides. Crossing pairs closer than min_gap_s
/// (noise chatter near zero) are ignored.
std::vector<Extremum> find_extrema(const std::vector<double>& x, double t0, double dt, double t_begin, double t_end,
                                   double min_gap_s = 0);

struct FrequencyEstimate {
  double frequency_hz = 0;  ///< 1 / (2 * mean spacing of consecutive extrema)
  double std_hz = 0;        ///< sample standard deviation of 1 / (2 * each spacing)
  std::size_t extrema = 0;
};

/// Natural frequency from extrema (paper p. 8: "the inverse of the average time between them"). Throws
/// AnalysisError with fewer than 3 extrema.
FrequencyEstimate frequency_from_extrema(const std::vector<Extremum>& extrema);

}  // namespace tamale::post
