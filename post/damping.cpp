// The paper's analysis chain for one run and for a vacuum/in-flow pair (pp. 7-9, Tables 2 and 4). Each step is a
// named call of the modules beside this file; what is decided here is which window each mode gets and when to warn.
#include "post/damping.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "post/error.hpp"

namespace tamale::post {
namespace {

std::string format(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string window_text(const Window& w) { return format(w.begin) + ":" + format(w.end) + " s"; }

const Window* find_window(const std::map<std::string, Window>& windows, const std::string& name, std::size_t index) {
  if (const auto it = windows.find(name); it != windows.end()) return &it->second;
  if (const auto it = windows.find(std::to_string(index + 1)); it != windows.end()) return &it->second;
  return nullptr;
}

// A window given by the user must lie in the signal (AnalysisError); a default one is clipped to the part the
// filter's end taper leaves undistorted, with a warning, so short records still get an answer.
Window choose_window(const Window* given, Window fallback, const ModesReport& run, double usable_end,
                     const std::string& what, std::vector<std::string>& warnings) {
  const double t_first = run.t.front(), t_last = run.t.back();
  if (given) {
    if (!(given->begin < given->end) || given->begin < t_first || given->end > t_last)
      throw AnalysisError(run.source + ": " + what + " window " + window_text(*given) + " outside the signal (" +
                          window_text({t_first, t_last}) + ")");
    if (given->end > usable_end)
      warnings.push_back(what + " window ends at " + format(given->end) + " s, inside the filter's end taper (from " +
                         format(usable_end) + " s)");
    return *given;
  }
  const Window clipped{std::max(fallback.begin, t_first), std::min(fallback.end, usable_end)};
  if (!(clipped.begin < clipped.end))
    throw AnalysisError(run.source + ": default " + what + " window " + window_text(fallback) +
                        " outside the usable signal (" + window_text({t_first, usable_end}) + "); set --window");
  if (clipped.end < fallback.end)
    warnings.push_back("default " + what + " window " + window_text(fallback) + " clipped to " + window_text(clipped));
  return clipped;
}

}  // namespace

Window default_frequency_window(std::size_t index, double frequency_hz, double second_mode_hz) {
  if (index == 0) return {0.002, 0.008};  // first bending, p. 8
  const double scale = index == 1 ? 1.0 : second_mode_hz / frequency_hz;
  return {0.001 * scale, 0.004 * scale};  // first torsion, p. 8
}

Window default_fit_window(std::size_t index, double frequency_hz, double second_mode_hz) {
  if (index == 0) return {0.001, 0.010};  // bending-only impulse, p. 8
  const double scale = index == 1 ? 1.0 : second_mode_hz / frequency_hz;
  return {0.0005 * scale, 0.006 * scale};  // torsion-only impulse, p. 9
}

ModesReport analyse_modes(const Series& series, const AnalysisOptions& options) {
  ModesReport run;
  run.source = series.source.string();
  run.column = options.column;
  run.metadata = series.metadata;
  run.resampled = series.resampled;
  run.dt = series.dt;
  run.duration = series.duration();
  run.t = series.t;
  const auto& x = series.column(options.column);
  if (series.resampled)
    run.warnings.push_back("t not uniform (steps " + format(series.source_dt_min) + " to " +
                           format(series.source_dt_max) + " s): resampled at dt = " + format(series.dt) + " s");

  run.spectrum = compute_psd(x, series.dt, options.spectrum);
  const auto peaks = find_peaks(run.spectrum, options.peaks);
  if (peaks.empty())
    throw AnalysisError(run.source + ": no spectral peak found in column '" + options.column + "'");
  const auto bands = compute_bands(run.spectrum, peaks);
  auto responses = band_filter(x, series.dt, bands, options.filter);
  const bool tapered = options.filter.edges == EdgeHandling::taper || options.filter.edges == EdgeHandling::reflect;
  const double usable_end =
      series.t.back() - (tapered ? std::clamp(options.filter.end_taper_fraction, 0.0, 1.0) : 0.0) * series.duration();
  const double second_hz = bands.size() > 1 ? bands[1].peak_hz : bands[0].peak_hz;

  for (std::size_t m = 0; m < bands.size(); ++m) {
    ModeResult mode;
    mode.name = m < options.names.size() ? options.names[m] : "mode" + std::to_string(m + 1);
    mode.band = bands[m];
    mode.response = std::move(responses[m]);
    const double f_peak = mode.band.peak_hz;
    mode.frequency_window =
        choose_window(find_window(options.frequency_windows, mode.name, m),
                      default_frequency_window(m, f_peak, second_hz), run, usable_end,
                      mode.name + " frequency", mode.warnings);
    mode.fit_window = choose_window(find_window(options.fit_windows, mode.name, m),
                                    default_fit_window(m, f_peak, second_hz), run, usable_end, mode.name + " fit",
                                    mode.warnings);
    const double chatter_gap = 0.25 / f_peak;
    const double t0 = series.t.front();
    try {
      const auto freq_extrema = find_extrema(mode.response, t0, series.dt, mode.frequency_window.begin,
                                             mode.frequency_window.end, chatter_gap);
      mode.frequency = frequency_from_extrema(freq_extrema);
      mode.fit_extrema =
          find_extrema(mode.response, t0, series.dt, mode.fit_window.begin, mode.fit_window.end, chatter_gap);
      mode.fit = fit_envelope(mode.fit_extrema, 2 * std::numbers::pi * mode.frequency.frequency_hz);
      mode.alt = estimate_pencil(x, t0, series.dt, mode.fit_window.begin, mode.fit_window.end, f_peak,
                                 mode.band.low_hz, mode.band.high_hz, bands.size(), bands.back().peak_hz,
                                 options.pencil);
    } catch (const AnalysisError& e) {
      throw AnalysisError(run.source + ": " + mode.name + " (" + format(f_peak) + " Hz): " + e.what());
    }
    if (mode.frequency.extrema < options.min_extrema)
      mode.warnings.push_back("only " + std::to_string(mode.frequency.extrema) + " extrema in the frequency window " +
                              window_text(mode.frequency_window) + " (the paper uses at least " +
                              std::to_string(options.min_extrema) + ")");
    if (mode.fit_extrema.size() < options.min_extrema)
      mode.warnings.push_back("only " + std::to_string(mode.fit_extrema.size()) + " extrema in the fit window " +
                              window_text(mode.fit_window) + " (the paper uses at least " +
                              std::to_string(options.min_extrema) + ")");
    const double combined = std::hypot(mode.fit.zeta_std, std::isfinite(mode.alt.zeta_std) ? mode.alt.zeta_std : 0.0);
    if (std::abs(mode.fit.zeta - mode.alt.zeta) > options.disagreement_factor * combined)
      mode.warnings.push_back("zeta estimates disagree: envelope " + format(mode.fit.zeta) + " +- " +
                              format(mode.fit.zeta_std) + ", matrix pencil " + format(mode.alt.zeta) + " +- " +
                              format(mode.alt.zeta_std) + " (more than " + format(options.disagreement_factor) +
                              "x their combined uncertainty)");
    for (const auto& w : mode.warnings) run.warnings.push_back(mode.name + ": " + w);
    run.modes.push_back(std::move(mode));
  }
  return run;
}

DampingReport analyse_damping(const Series& vacuum, const Series& flow, const AnalysisOptions& options) {
  DampingReport report;
  report.vacuum = analyse_modes(vacuum, options);
  report.flow = analyse_modes(flow, options);
  const auto& vm = report.vacuum.modes;
  const auto& fm = report.flow.modes;
  const auto list = [](const std::vector<ModeResult>& modes) {
    std::string s;
    for (const auto& m : modes) s += (s.empty() ? "" : ", ") + format(m.band.peak_hz);
    return s + " Hz";
  };
  if (vm.size() != fm.size())
    throw AnalysisError("cannot match modes: vacuum run " + report.vacuum.source + " has " + list(vm) +
                        ", flow run " + report.flow.source + " has " + list(fm));
  for (std::size_t m = 0; m < vm.size(); ++m) {
    if (fm[m].band.peak_hz < vm[m].band.low_hz || fm[m].band.peak_hz >= vm[m].band.high_hz)
      throw AnalysisError("cannot match modes: flow " + fm[m].name + " at " + format(fm[m].band.peak_hz) +
                          " Hz lies outside the vacuum band " + format(vm[m].band.low_hz) + "-" +
                          format(vm[m].band.high_hz) + " Hz");
    DampingMode d;
    d.name = vm[m].name;
    d.vacuum = vm[m];
    d.flow = fm[m];
    // Paper p. 8: the impulse is short, so both runs start from the same amplitude; the first pass estimates it, the
    // second fits zeta alone with A fixed at the mean.
    d.amplitude_fixed = 0.5 * (d.vacuum.fit.amplitude + d.flow.fit.amplitude);
    d.vacuum_fixed = fit_envelope_fixed_amplitude(d.vacuum.fit_extrema, d.vacuum.fit.omega_n, d.amplitude_fixed);
    d.flow_fixed = fit_envelope_fixed_amplitude(d.flow.fit_extrema, d.flow.fit.omega_n, d.amplitude_fixed);
    d.zeta_aero = d.flow_fixed.zeta - d.vacuum_fixed.zeta;  // eq. (22): zeta_a = zeta_tot - zeta_v
    d.zeta_aero_std = std::hypot(d.flow_fixed.zeta_std, d.vacuum_fixed.zeta_std);
    d.zeta_aero_alt = d.flow.alt.zeta - d.vacuum.alt.zeta;
    d.zeta_aero_alt_std = std::hypot(d.flow.alt.zeta_std, d.vacuum.alt.zeta_std);
    const double combined =
        std::hypot(d.zeta_aero_std, std::isfinite(d.zeta_aero_alt_std) ? d.zeta_aero_alt_std : 0.0);
    if (std::abs(d.zeta_aero - d.zeta_aero_alt) > options.disagreement_factor * combined)
      d.warnings.push_back("zeta_a estimates disagree: two-pass envelope " + format(d.zeta_aero) + " +- " +
                           format(d.zeta_aero_std) + ", matrix pencil " + format(d.zeta_aero_alt) + " +- " +
                           format(d.zeta_aero_alt_std));
    for (const auto& w : d.warnings) report.warnings.push_back(d.name + ": " + w);
    report.modes.push_back(std::move(d));
  }
  return report;
}

}  // namespace tamale::post
