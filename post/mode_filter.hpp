// Mode separation by band filtering (paper p. 7, "Filtering to Extract Individual Modal Responses"): the cutoff
// between two neighbouring peaks is the frequency of lowest PSD between them; each band is transformed back by
// inverse FFT to give one mode's time response.
#pragma once

#include <cstddef>
#include <vector>

#include "post/spectrum.hpp"

namespace tamale::post {

/// How the record's two ends are presented to the FFT (see mode_filter.cpp and post/README.md).
enum class EdgeHandling {
  circular,  ///< plain FFT of the N samples: the record wraps around (the end's step rings onto t = 0)
  zero_pad,  ///< zeros beyond the record: no wrap-around, but the record's ends are still steps or kinks
  taper,     ///< zero padding and a half-cosine taper over the record's last end_taper_fraction
  reflect,   ///< taper, and before t = 0 the record reflected point-symmetrically about its first sample: C1 there
};

struct FilterOptions {
  EdgeHandling edges = EdgeHandling::reflect;
  double end_taper_fraction = 0.1;  ///< used by taper and reflect; default windows stay out of this part
};

/// Frequency band [low_hz, high_hz) assigned to one mode.
struct Band {
  double low_hz = 0;
  double high_hz = 0;
  double peak_hz = 0;  ///< refined spectral peak inside the band
};

/// Bands around sorted peaks: inner cutoffs at the PSD minimum between neighbours (paper p. 7); below the first peak
/// the minimum between f_first / 2 and it, above the last the minimum between it and min(2 f_last, Nyquist).
std::vector<Band> compute_bands(const Spectrum& spectrum, const std::vector<SpectralPeak>& peaks);

/// Subtracts the steady part of x (its mean), applies the edge handling and returns x restricted to the band,
/// on the original N samples. dt [s].
std::vector<double> band_filter(const std::vector<double>& x, double dt, const Band& band,
                                const FilterOptions& options = {});

/// All bands at once (one forward FFT); result[k] belongs to bands[k].
std::vector<std::vector<double>> band_filter(const std::vector<double>& x, double dt, const std::vector<Band>& bands,
                                             const FilterOptions& options = {});

/// x minus its steady part (the mean): the signal whose bands band_filter returns.
std::vector<double> remove_steady(const std::vector<double>& x);

}  // namespace tamale::post
