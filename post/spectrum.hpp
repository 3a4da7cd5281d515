// Power spectral density of a history and automatic detection of the mode peaks with sub-bin refinement
// (the frequency-domain view of the paper's Fig. 6, p. 7). FFTs are Eigen's (unsupported/Eigen/FFT).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace tamale::post {

/// Taper applied before the FFT.
enum class SpectrumWindow {
  none,       ///< rectangular: the paper's plain Fourier transform
  half_hann,  ///< w = (1 + cos(pi t / T)) / 2: 1 at the impulse, 0 at the end; no truncation side lobes
};

struct SpectrumOptions {
  SpectrumWindow window = SpectrumWindow::half_hann;
  std::size_t pad_factor = 8;  ///< FFT length >= pad_factor * samples (interpolates the spectrum finely)
};

/// One-sided PSD on the grid frequency[k] = k * df, k = 0 .. n_fft/2.
struct Spectrum {
  std::vector<double> frequency;  ///< [Hz]
  std::vector<double> psd;        ///< [unit^2/Hz], one-sided, normalised by the window's energy
  double df = 0;                  ///< grid spacing [Hz]
  double resolution_hz = 0;       ///< 1 / record length [Hz] (the true bin width before padding)
  std::size_t n_fft = 0;
};

struct PeakOptions {
  double min_frequency_hz = 0;         ///< ignore peaks below max(this, 3 / record length)
  double max_frequency_hz = 0;         ///< ignore peaks above (0: Nyquist)
  double min_prominence = 10;          ///< peak PSD / higher of its two bases (scipy-style prominence, ratio)
  double min_above_floor = 100;        ///< peak PSD / median PSD (the noise floor)
  double min_relative_to_max = 1e-9;   ///< peak PSD / largest PSD (rejects round-off ripples)
  /// Significance: peak PSD / PSD of the strongest peak that passed the tests above. 1e-3 (-30 dB, ~3 % in
  /// amplitude at equal damping) keeps the first bending and torsion modes of a single-mode impulse and drops
  /// higher blade modes and hourglass ringing, which a solver history carries 4-6 decades below (post/README.md).
  double min_relative_to_strongest = 1e-2;
  std::size_t max_peaks = 8;           ///< safety cap: keep the strongest significant ones
  std::size_t max_modes = 0;           ///< then keep the lowest max_modes in frequency (0: no limit)
};

struct SpectralPeak {
  std::size_t bin = 0;        ///< grid index of the local maximum
  double frequency_hz = 0;    ///< refined below the grid spacing (Gaussian interpolation of log PSD)
  double psd = 0;             ///< PSD at the grid maximum
  double prominence = 0;      ///< ratio, see PeakOptions
  double relative_psd = 0;    ///< psd / psd of the strongest peak (1 for the strongest)
};

/// A peak that passed the floor and prominence tests but was not kept as a mode, and why.
struct RejectedPeak {
  SpectralPeak peak;
  std::string reason;
};

struct PeakSearch {
  std::vector<SpectralPeak> kept;      ///< the modes, sorted by frequency
  std::vector<RejectedPeak> rejected;  ///< significance, max_peaks or max_modes, sorted by frequency
};

/// Removes the (window-weighted) mean of x, tapers, zero-pads and returns the one-sided PSD; dt [s].
Spectrum compute_psd(const std::vector<double>& x, double dt, const SpectrumOptions& options = {});

/// Local maxima of the PSD that pass the PeakOptions tests, sorted by frequency. Empty if none.
std::vector<SpectralPeak> find_peaks(const Spectrum& spectrum, const PeakOptions& options = {});

/// find_peaks, also returning the candidate peaks dropped by the significance test, max_peaks or max_modes (peaks
/// outside [min, max] frequency or below the floor and prominence tests are not listed).
PeakSearch search_peaks(const Spectrum& spectrum, const PeakOptions& options = {});

/// Vertex of the parabola through (-1, ym), (0, y0), (1, yp): offset in bins, in (-1, 1) for a local maximum.
double parabolic_offset(double ym, double y0, double yp);

}  // namespace tamale::post
