// Eigen FFT wrapper (see fft.hpp).
#include "post/fft.hpp"

#include <unsupported/Eigen/FFT>

namespace tamale::post::detail {

std::size_t fft_length(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1U;
  return p;
}

std::vector<std::complex<double>> forward_fft(const std::vector<double>& x, std::size_t n_fft) {
  std::vector<double> padded(n_fft, 0.0);
  std::copy(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(std::min(x.size(), n_fft)), padded.begin());
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> out;
  fft.fwd(out, padded);
  return out;
}

std::vector<double> inverse_fft(const std::vector<std::complex<double>>& spectrum) {
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> time;
  fft.inv(time, spectrum);
  std::vector<double> out(time.size());
  for (std::size_t i = 0; i < time.size(); ++i) out[i] = time[i].real();
  return out;
}

}  // namespace tamale::post::detail
