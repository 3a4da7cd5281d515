// Second, independent damping estimator: the matrix pencil method (Hua & Sarkar, IEEE Trans. ASSP 38(5), 1990)
// applied to the unfiltered history in the fit window, so its answer shares neither the band filter nor the
// extrema with the paper's method. Uncertainty from the spread over shifted sub-windows.
#pragma once

#include <cstddef>
#include <vector>

namespace tamale::post {

/// A damped complex exponential x ~ Re(c exp(s t)), s = -sigma + i omega_d.
struct Pole {
  double frequency_hz = 0;  ///< omega_d / 2 pi [Hz]
  double sigma = 0;         ///< decay rate [1/s]
  double zeta = 0;          ///< sigma / |s|
  double amplitude = 0;     ///< |c| at the first sample (real-signal amplitude)
};

/// Poles of x (uniform, step dt [s]) with `order` singular values kept; pencil parameter L = pencil_fraction * N.
/// Sorted by frequency; only poles with omega_d >= 0 are returned.
std::vector<Pole> matrix_pencil(const std::vector<double>& x, double dt, std::size_t order,
                                double pencil_fraction = 1.0 / 3.0);

struct PencilEstimate {
  double frequency_hz = 0;
  double zeta = 0;
  double zeta_std = 0;      ///< standard deviation over the sub-windows
  double amplitude = 0;     ///< envelope amplitude extrapolated to t = 0
  std::size_t samples = 0;  ///< decimated samples in the full window
  std::size_t subwindows = 0;
};

struct PencilOptions {
  double samples_per_period = 10;   ///< decimate to this many samples per period of the highest mode
  std::size_t extra_order = 2;      ///< singular values kept beyond 2 per mode (noise and steady residue)
  std::size_t subwindows = 6;       ///< sub-windows of 2/3 the window, evenly shifted, for zeta_std
};

/// Estimates the pole nearest `target_hz` inside [band_low_hz, band_high_hz) from the history x (x[i] at t0 + i dt)
/// in [t_begin, t_end]. n_modes is the number of modes in the signal; top_hz the highest
/// mode frequency (sets the decimation). Throws AnalysisError if no pole lies in the band.
PencilEstimate estimate_pencil(const std::vector<double>& x, double t0, double dt, double t_begin, double t_end,
                               double target_hz, double band_low_hz, double band_high_hz, std::size_t n_modes,
                               double top_hz, const PencilOptions& options = {});

}  // namespace tamale::post
