// The one wrapper around Eigen's FFT module (kissfft backend) used by spectrum, mode_filter and matrix_pencil:
// real forward transforms to the full complex spectrum and back, at padded "nice" lengths.
#pragma once

#include <complex>
#include <cstddef>
#include <vector>

namespace tamale::post::detail {

/// Smallest power of two >= n (kissfft is fastest there; padding only refines the frequency grid).
std::size_t fft_length(std::size_t n);

/// Full complex spectrum of x zero-padded to n_fft.
std::vector<std::complex<double>> forward_fft(const std::vector<double>& x, std::size_t n_fft);

/// Real part of the inverse transform (unit-normalised: inverse(forward(x)) == x), length spectrum.size().
std::vector<double> inverse_fft(const std::vector<std::complex<double>>& spectrum);

}  // namespace tamale::post::detail
