// Mode separation by band filtering (paper p. 7, "Filtering to Extract Individual Modal Responses"): the cutoff
// between two neighbouring peaks is the frequency of lowest PSD between them; each band is transformed back by
// inverse FFT to give one mode's time response.
#pragma once

#include <cstddef>
#include <vector>

#include "post/spectrum.hpp"

namespace tamale::post {

/// Edge handling for the FFT filter. See post/README.md for why the defaults are what they are.
struct FilterOptions {
  bool zero_pad = true;              ///< FFT length >= 2N: linear, not circular, convolution (no wrap-around)
  double end_taper_fraction = 0.1;   ///< half-cosine taper over this last fraction of the record (0: none)
};

/// Frequency band [low_hz, high_hz) assigned to one mode.
struct Band {
  double low_hz = 0;
  double high_hz = 0;
  double peak_hz = 0;  ///< refined spectral peak inside the band
};

/// Bands around sorted peaks: inner cutoffs at the PSD minimum between neighbours (paper p. 7); below the first peak
/// the minimum between DC and it, above the last the minimum between it and min(2 f_last, Nyquist).
std::vector<Band> compute_bands(const Spectrum& spectrum, const std::vector<SpectralPeak>& peaks);

/// Subtracts the steady part of x (its mean), applies the edge handling and returns x restricted to the band,
/// on the original N samples. dt [s].
std::vector<double> band_filter(const std::vector<double>& x, double dt, const Band& band,
                                const FilterOptions& options = {});

/// All bands at once (one forward FFT); result[k] belongs to bands[k].
std::vector<std::vector<double>> band_filter(const std::vector<double>& x, double dt, const std::vector<Band>& bands,
                                             const FilterOptions& options = {});

/// x minus its mean, end-tapered as the filter does (the signal the filter and the matrix pencil both see).
std::vector<double> prepare_signal(const std::vector<double>& x, const FilterOptions& options = {});

}  // namespace tamale::post
