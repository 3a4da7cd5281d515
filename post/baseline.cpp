// The impulse response of an in-flow run as impulsed run less unimpulsed baseline (baseline.hpp says why).
#include "post/baseline.hpp"

#include <algorithm>
#include <cmath>

#include "post/damping.hpp"
#include "post/error.hpp"
#include "post/interface_work.hpp"

namespace tamale::post {

const std::vector<std::string>& baseline_columns() {
  static const std::vector<std::string> columns{"tip_le_normal", "tip_mid_normal", "tip_te_normal", "interface_x"};
  return columns;
}

Series subtract_baseline(const Series& run, const Series& baseline, double start_tolerance_m) {
  const std::string pair = run.source.string() + " less baseline " + baseline.source.string() + ": ";
  if (!is_flow_history(baseline)) throw InputError(pair + "the baseline is not a flow run (no '# medium: flow')");
  const auto mode = baseline.metadata.find("impulse_mode");
  if (mode == baseline.metadata.end() || mode->second != "none")
    throw InputError(pair + "the baseline must be run without impulse (impulse.mode = \"none\"), its history says '" +
                     (mode == baseline.metadata.end() ? std::string("no impulse_mode") : mode->second) + "'");
  if (run.metadata.count("rpm") && baseline.metadata.count("rpm") &&
      run.metadata_number("rpm") != baseline.metadata_number("rpm"))
    throw InputError(pair + "the runs turn at " + run.metadata.at("rpm") + " and " + baseline.metadata.at("rpm") +
                     " rpm");
  // Both runs sample at the first step end at or after each multiple of the interval, so their grids agree to a
  // fraction of a sample, and a grid rebuilt from the median step (series.hpp) may end up to a sample short (a run
  // continued from restart.bin resumes on its own grid: seen 0.54 of a sample): one sample of slack at the ends (the
  // spline below is clamped into the baseline's span there, outside every fit window).
  const double slack = std::max(run.dt, baseline.dt);
  if (baseline.t.front() > run.t.front() + slack || baseline.t.back() < run.t.back() - slack)
    throw InputError(pair + "the baseline spans " + format_number(baseline.t.front()) + " to " +
                     format_number(baseline.t.back()) + " s, the run " + format_number(run.t.front()) + " to " +
                     format_number(run.t.back()) + " s: run the baseline to time.end_s >= " +
                     format_number(run.t.back()));
  // The baseline on run's grid. On a grid that is the baseline's own the spline returns its samples exactly (at a knot
  // its weights are 1 and 0), so one path serves both.
  std::vector<double> at = run.t;  // clamp the ends into the baseline's span for the spline
  for (double& v : at) v = std::clamp(v, baseline.t.front(), baseline.t.back());

  Series out;
  out.source = run.source;
  out.metadata = run.metadata;
  out.metadata_line = run.metadata_line;
  out.metadata["baseline"] = baseline.source.string();
  out.t = run.t;
  out.dt = run.dt;
  out.resampled = run.resampled;
  out.source_dt_min = run.source_dt_min;
  out.source_dt_max = run.source_dt_max;
  for (const auto& name : baseline_columns()) {
    if (!run.has_column(name) || !baseline.has_column(name)) continue;
    const auto& x = run.column(name);
    std::vector<double> b = spline_resample(baseline.t, baseline.column(name), at);
    if (std::abs(x.front() - b.front()) > start_tolerance_m)
      throw InputError(pair + "the runs do not start from one state: " + name + " at t = " +
                       format_number(run.t.front()) + " s is " + format_number(x.front()) + " m against the baseline's " +
                       format_number(b.front()) + " m (start both from the same relaxed.bin: --restart DIR/relaxed.bin)");
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = x[i] - b[i];
    out.names.push_back(name);
    out.columns.push_back(std::move(b));
  }
  if (out.names.empty()) throw InputError(pair + "no displacement column in both runs (tip_le_normal, ...)");
  return out;
}

}  // namespace tamale::post
