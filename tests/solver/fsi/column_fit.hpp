// The column tests' measurement (column_test.cpp, subcycle_test.cpp): the first mode of a column run's interface
// displacement by the paper's estimator (p. 8): the extrema, the frequency from their mean spacing, the decay from a
// least-squares exponential envelope (post/extrema.hpp, post/envelope_fit.hpp).
#pragma once
#include <cmath>
#include <numbers>
#include <string>

#include "post/envelope_fit.hpp"
#include "post/extrema.hpp"
#include "post/series.hpp"

namespace tamale::test {

struct ColumnFit {
  double frequency_hz, decay_per_s, zeta;
};

inline ColumnFit fit_interface(const std::string& dir) {
  const post::Series s = post::read_series(dir);
  const auto& x = s.column("interface_x");
  const auto ext = post::find_extrema(x, s.t.front(), s.t[1] - s.t[0], s.t.front(), s.t.back());
  const double f = post::frequency_from_extrema(ext).frequency_hz;
  const auto env = post::fit_envelope(ext, 2 * std::numbers::pi * f);
  return {f, env.zeta * env.omega_n, env.zeta};
}

}  // namespace tamale::test
