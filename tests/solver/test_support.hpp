// Shared helpers of the solver tests: a solid block over a whole mesh, time marching, period from zero crossings.
#pragma once
#include <cmath>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <vector>

#include "solver/lagrange/lagrange_step.hpp"
#include "solver/mesh/hex_mesh.hpp"
#include "solver/time/time_step.hpp"

namespace tamale::test {

/// The data rows of a history.csv text (no `#` lines, no header) whose time t (the first column) is after t0; all of
/// them when t0 < 0. What a continued run is compared on.
inline std::vector<std::string> history_rows_after(const std::string& history_text, double t0) {
  std::vector<std::string> rows;
  std::istringstream in(history_text);
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    if (t0 < 0 || std::stod(line.substr(0, line.find(','))) > t0 * (1 + 1e-12)) rows.push_back(line);
  }
  return rows;
}

inline SolidBlock solid_block(const HexMesh& mesh, double youngs, double poisson, double density,
                              HourglassKind hg = HourglassKind::Viscous, double q_hg = 0.1, bool orthogonal = false) {
  SolidBlock b;
  b.name = "solid";
  b.material = LinearElastic::from_engineering(youngs, poisson, density);
  b.hourglass = hg;
  b.hourglass_q = q_hg;
  b.hourglass_orthogonal = orthogonal;
  for (Index e = 0; e < mesh.num_elements(); ++e) b.elements.push_back(e);
  return b;
}

/// Marches `t_end` seconds with the variable time step, calling sample(t) after every step.
inline void march(LagrangeSolver& s, double t_end, const std::function<void(double)>& sample, double cfl = 0.9) {
  const TimeStepController tc{cfl, 1.0, 1.1};
  double t = 0, dt_prev = 0;
  while (t < t_end) {
    const double dt = tc.next(s.stable_dt(), dt_prev, t, t_end);
    ASSERT_TRUE(s.advance(TimeStepController::half_step(dt, dt_prev), dt, 0.0)) << "element " << s.failed_element();
    t += dt;
    dt_prev = dt;
    sample(t);
  }
}

/// Mean period from the upward zero crossings of a signal (linear interpolation between samples), after removing
/// its mean; also returns the number of full periods measured.
inline double period_from_crossings(const std::vector<double>& t, const std::vector<double>& y, int* periods = nullptr) {
  double mean = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  std::vector<double> up;
  for (std::size_t i = 1; i < y.size(); ++i) {
    const double a = y[i - 1] - mean, b = y[i] - mean;
    if (a < 0 && b >= 0) up.push_back(t[i - 1] + (t[i] - t[i - 1]) * (-a) / (b - a));
  }
  if (periods) *periods = static_cast<int>(up.size()) - 1;
  if (up.size() < 2) return NAN;
  return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

}  // namespace tamale::test
