// Comparing two runs (histories, modal frequencies, damping) within stated tolerances, so CI can hold a run
// against a stored reference (tamale-post compare).
#pragma once

#include <string>
#include <vector>

#include "post/damping.hpp"
#include "post/series.hpp"

namespace tamale::post {

struct CompareOptions {
  double rtol = 1e-3;   ///< relative tolerance: per history column relative to the column's max |value|
  double atol = 1e-12;  ///< absolute tolerance added to every allowance
  bool histories = true;
  bool modes = true;    ///< the modal analysis needs whole records; off for a short run held against a long one
  double t_end = 0;     ///< > 0: compare histories over t <= t_end only (both runs must reach it)
  AnalysisOptions analysis;
};

/// One compared quantity.
struct Difference {
  std::string quantity;  ///< e.g. "history tip_le_normal (max over t)", "mode1 zeta"
  double a = 0, b = 0;
  double difference = 0;  ///< |a - b| (for histories: the max over t)
  double allowed = 0;     ///< atol + rtol * scale
  [[nodiscard]] bool ok() const { return difference <= allowed; }
};

struct CompareReport {
  std::string a, b;
  std::vector<Difference> checked;
  std::vector<std::string> notes;    ///< e.g. "B interpolated onto A's grid"
  std::vector<std::string> problems; ///< structural differences (missing columns, mode counts)
  [[nodiscard]] bool ok() const;
};

/// Compares B against A. Histories: common columns, B interpolated onto A's t over their overlap when the grids
/// differ. Modes: frequency, zeta and zeta_alt per mode (the analysis runs on options.analysis.column).
CompareReport compare_runs(const Series& a, const Series& b, const CompareOptions& options = {});

}  // namespace tamale::post
