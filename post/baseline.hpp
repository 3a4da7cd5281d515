// A flow run's impulse response as the difference of two in-flow runs from one relaxed state: the impulsed run less a
// baseline run without impulse (impulse.mode = "none"). The flowing passage is not quite steady (its small limit
// cycle, cases/transonic-rotor/README.md "In flow"), so it forces the blade by itself; in the torsion band that forced
// motion is as large as the paper's torsion response, and the in-flow record is then no free decay. The blade's
// motion is linear in its loads at these amplitudes (under 1 % of chord, paper p. 7), so the impulse's free decay is
// the displacement of the impulsed run less that of the unimpulsed one (issue 12).
#pragma once

#include <string>
#include <vector>

#include "post/series.hpp"

namespace tamale::post {

/// The columns a baseline is subtracted from: the displacement probes, linear in the motion. Every other column
/// (energies, interface power and work, the air's diagnostics) is quadratic in the motion or not the blade's, so the
/// difference of two runs' values is not the impulse response's; subtract_baseline leaves them out.
const std::vector<std::string>& baseline_columns();

/// `run` less `baseline` in the columns of baseline_columns() that both have, on run's time grid (baseline resampled by
/// the natural spline, which keeps its samples where the grids are one). Metadata as run's, plus `baseline` (the baseline's history file); the
/// result has only those columns. InputError (naming both files) when: the baseline is no flow run, was impulsed
/// (its `impulse_mode` is not "none"), turns at another rpm, does not cover run's time span, shares none of the
/// columns, or does not start from run's state (the displacement columns at run's first sample differ by more than
/// `start_tolerance_m`; two runs from one relaxed.bin agree there to round-off).
Series subtract_baseline(const Series& run, const Series& baseline, double start_tolerance_m = 1e-9);

}  // namespace tamale::post
