// The paper's analysis chain for one run and for a vacuum/in-flow pair (pp. 7-9, Tables 2 and 4). Each step is a
// named call of the modules beside this file; what is decided here is which window each mode gets and when to warn.
#include "post/damping.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "post/error.hpp"

#include <nlohmann/json.hpp>

namespace tamale::post {
namespace {

std::string window_text(const Window& w) { return format_number(w.begin) + ":" + format_number(w.end) + " s"; }

// The paper's Table 4 amplitude for a mode: by name (bending, torsion); an unnamed mode by the run's impulse when it
// excites one mode and one was found, else by frequency order (mode 1 first bending, mode 2 first torsion).
double paper_amplitude_of(const std::string& name, std::size_t index, std::size_t count, const std::string& impulse,
                          std::string& how, bool& torsion) {
  torsion = name == "torsion";
  if (name == "bending") return kPaperAmplitudeBendingM;
  if (name == "torsion") return kPaperAmplitudeTorsionM;
  if (count == 1 && (impulse == "bending" || impulse == "torsion")) {
    how = name + " taken as the " + impulse + " mode (the run's impulse_mode, one mode found)";
    torsion = impulse == "torsion";
    return impulse == "bending" ? kPaperAmplitudeBendingM : kPaperAmplitudeTorsionM;
  }
  if (index < 2) {
    how = name + " taken as the first " + std::string(index == 0 ? "bending" : "torsion") +
          " mode by frequency order (name the modes with --names bending,torsion)";
    torsion = index == 1;
    return index == 0 ? kPaperAmplitudeBendingM : kPaperAmplitudeTorsionM;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

bool disagree(double a, double sa, double b, double sb, double factor) {
  if (!std::isfinite(a) || !std::isfinite(b)) return false;
  const double combined = std::hypot(std::isfinite(sa) ? sa : 0.0, std::isfinite(sb) ? sb : 0.0);
  return std::abs(a - b) > factor * combined;
}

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
      warnings.push_back(what + " window ends at " + format_number(given->end) + " s, inside the filter's end taper (from " +
                         format_number(usable_end) + " s)");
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

// The index of the entry not yet used whose band peak lies inside `band` and nearest its peak; items.size() if none.
// `band_of` gives an entry's Band. Matches one run's peaks to another's modes (analyse_modes' names by band, and
// analyse_damping's flow mode per vacuum mode).
template <class T, class BandOf>
std::size_t nearest_in_band(const std::vector<T>& items, const std::vector<bool>& used, const Band& band,
                            BandOf band_of) {
  std::size_t best = items.size();
  for (std::size_t k = 0; k < items.size(); ++k) {
    const double f = band_of(items[k]).peak_hz;
    if (!used[k] && f >= band.low_hz && f < band.high_hz &&
        (best == items.size() || std::abs(f - band.peak_hz) < std::abs(band_of(items[best]).peak_hz - band.peak_hz)))
      best = k;
  }
  return best;
}

}  // namespace

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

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
    run.warnings.push_back("t not uniform (steps " + format_number(series.source_dt_min) + " to " +
                           format_number(series.source_dt_max) + " s): resampled at dt = " + format_number(series.dt) + " s");

  run.spectrum = compute_psd(x, series.dt, options.spectrum);
  auto search = search_peaks(run.spectrum, options.peaks);
  if (search.kept.empty())
    throw AnalysisError(run.source + ": no spectral peak found in column '" + options.column + "'");
  run.rejected_peaks = std::move(search.rejected);
  const auto& peaks = search.kept;
  const auto bands = compute_bands(run.spectrum, peaks);
  auto responses = band_filter(x, series.dt, bands, options.filter);
  const bool tapered = options.filter.edges == EdgeHandling::taper || options.filter.edges == EdgeHandling::reflect;
  const double usable_end =
      series.t.back() - (tapered ? std::clamp(options.filter.end_taper_fraction, 0.0, 1.0) : 0.0) * series.duration();
  // The paper's default windows belong to a mode kind: a mode named bending or torsion gets that kind's windows
  // wherever it sits (e.g. torsion alone above --fmin); other modes go by their index in frequency order.
  // Names from another run's bands (options.names_by_band), or options.names in frequency order.
  std::vector<std::string> hinted(bands.size());
  std::vector<bool> named(bands.size(), false);
  for (const auto& [name, vband] : options.names_by_band) {
    const std::size_t best = nearest_in_band(bands, named, vband, [](const Band& b) -> const Band& { return b; });
    if (best == bands.size()) continue;
    hinted[best] = name;
    named[best] = true;
  }
  const bool by_band = !options.names_by_band.empty();
  const auto name_of = [&](std::size_t m) {
    if (by_band) return hinted[m].empty() ? "mode" + std::to_string(m + 1) : hinted[m];
    return m < options.names.size() ? options.names[m] : "mode" + std::to_string(m + 1);
  };
  const auto kind_of = [&](std::size_t m) -> std::size_t {
    const auto name = name_of(m);
    return name == "bending" ? 0 : name == "torsion" ? 1 : m;
  };
  double second_hz = bands.size() > 1 ? bands[1].peak_hz : bands[0].peak_hz;
  for (std::size_t m = 0; m < bands.size(); ++m)
    if (kind_of(m) == 1) second_hz = bands[m].peak_hz;
  // The pencil models the whole (low-passed) signal, so it counts the weak peaks that pass its low-pass filter too:
  // left out, they would take the spare poles or bend the modes' own.
  std::size_t pencil_modes = bands.size();
  const double pencil_cutoff = 0.4 * options.pencil.samples_per_period * bands.back().peak_hz;
  for (const auto& p : run.rejected_peaks)
    if (p.peak.frequency_hz < pencil_cutoff) ++pencil_modes;

  for (std::size_t m = 0; m < bands.size(); ++m) {
    ModeResult mode;
    mode.name = name_of(m);
    const std::size_t kind = kind_of(m);
    mode.band = bands[m];
    mode.peak_relative_psd = peaks[m].relative_psd;
    mode.response = std::move(responses[m]);
    const double f_peak = mode.band.peak_hz;
    // A window given for "bending"/"torsion" goes, when no mode carries that name, to the mode that gets that kind's
    // default windows (mode 1, mode 2), as the default windows do.
    const auto given = [&](const std::map<std::string, Window>& windows) -> const Window* {
      if (const Window* w = find_window(windows, mode.name, m)) return w;
      const std::string kind_name = kind == 0 ? "bending" : kind == 1 ? "torsion" : "";
      if (kind_name.empty() || std::find(options.names.begin(), options.names.end(), kind_name) != options.names.end())
        return nullptr;
      const auto it = windows.find(kind_name);
      return it == windows.end() ? nullptr : &it->second;
    };
    const Window* given_frequency_window = given(options.frequency_windows);
    const Window* given_fit_window = given(options.fit_windows);
    // Asked for: named, given a window, or counted by max_modes. Only such a mode's failure fails the analysis.
    const bool requested = by_band ? !hinted[m].empty()
                                   : m < options.names.size() || given_frequency_window || given_fit_window ||
                                         options.peaks.max_modes > 0;
    const std::string label = mode.name + " (" + format_number(f_peak) + " Hz)";
    const double chatter_gap = 0.25 / f_peak;
    const double t0 = series.t.front();
    try {
      // The paper's method: windows, extrema, frequency, envelope.
      mode.frequency_window = choose_window(given_frequency_window, default_frequency_window(kind, f_peak, second_hz),
                                            run, usable_end, mode.name + " frequency", mode.warnings);
      mode.fit_window = choose_window(given_fit_window, default_fit_window(kind, f_peak, second_hz), run, usable_end,
                                      mode.name + " fit", mode.warnings);
      const auto freq_extrema = find_extrema(mode.response, t0, series.dt, mode.frequency_window.begin,
                                             mode.frequency_window.end, chatter_gap);
      mode.frequency = frequency_from_extrema(freq_extrema);
      mode.fit_extrema =
          find_extrema(mode.response, t0, series.dt, mode.fit_window.begin, mode.fit_window.end, chatter_gap);
      mode.fit = fit_envelope(mode.fit_extrema, 2 * std::numbers::pi * mode.frequency.frequency_hz);
    } catch (const AnalysisError& e) {
      std::string what = e.what();
      if (what.rfind(run.source, 0) == 0) what = what.substr(run.source.size() + 2);  // choose_window's prefix
      if (requested) throw AnalysisError(run.source + ": " + label + ": " + what);
      run.warnings.push_back(label + " dropped (not named, no window given): " + what +
                             "; name it or set --window/--freq-window to make this an error, or --max-modes/--fmax "
                             "to exclude it");
      continue;
    }
    // The second estimator is a cross-check: its failure on one mode is reported, not fatal.
    try {
      mode.alt = estimate_pencil(x, t0, series.dt, mode.fit_window.begin, mode.fit_window.end, f_peak,
                                 mode.band.low_hz, mode.band.high_hz, pencil_modes, bands.back().peak_hz,
                                 options.pencil);
    } catch (const AnalysisError& e) {
      constexpr double nan = std::numeric_limits<double>::quiet_NaN();
      mode.alt = PencilEstimate{nan, nan, nan, nan, 0, 0};
      mode.warnings.push_back(std::string("second estimator failed, zeta_alt = n/a: ") + e.what());
    }
    if (mode.frequency.extrema < options.min_extrema)
      mode.warnings.push_back("only " + std::to_string(mode.frequency.extrema) + " extrema in the frequency window " +
                              window_text(mode.frequency_window) + " (the paper uses at least " +
                              std::to_string(options.min_extrema) + ")");
    if (mode.fit_extrema.size() < options.min_extrema)
      mode.warnings.push_back("only " + std::to_string(mode.fit_extrema.size()) + " extrema in the fit window " +
                              window_text(mode.fit_window) + " (the paper uses at least " +
                              std::to_string(options.min_extrema) + ")");
    // Plausibility: the extrema frequency must be the spectral peak's (and inside the band).
    const double f = mode.frequency.frequency_hz;
    const double allowed = options.peak_mismatch_resolutions * run.spectrum.resolution_hz;
    if (f < mode.band.low_hz || f >= mode.band.high_hz)
      mode.warnings.push_back("frequency from the extrema " + format_number(f) + " Hz lies outside the band " +
                              format_number(mode.band.low_hz) + "-" + format_number(mode.band.high_hz) +
                              " Hz: the filtered response is not this mode's");
    else if (std::abs(f - f_peak) > allowed)
      mode.warnings.push_back("frequency from the extrema " + format_number(f) + " Hz differs from the spectral peak " +
                              format_number(f_peak) + " Hz by more than " + format_number(allowed) + " Hz (" +
                              format_number(options.peak_mismatch_resolutions) + " x the resolution 1/T)");
    if (std::isfinite(mode.alt.frequency_hz) && std::abs(mode.alt.frequency_hz - f_peak) > allowed)
      mode.warnings.push_back("matrix pencil pole at " + format_number(mode.alt.frequency_hz) +
                              " Hz differs from the spectral peak " + format_number(f_peak) + " Hz by more than " +
                              format_number(allowed) + " Hz: zeta_alt may belong to another pole");
    if (!(mode.fit.zeta > 0))
      mode.warnings.push_back("envelope zeta " + format_number(mode.fit.zeta) +
                              " <= 0: the extrema do not decay in the fit window (too short a window, or beating)");
    const double combined = std::hypot(mode.fit.zeta_std, std::isfinite(mode.alt.zeta_std) ? mode.alt.zeta_std : 0.0);
    if (std::abs(mode.fit.zeta - mode.alt.zeta) > options.disagreement_factor * combined)
      mode.warnings.push_back("zeta estimates disagree: envelope " + format_number(mode.fit.zeta) + " +- " +
                              format_number(mode.fit.zeta_std) + ", matrix pencil " + format_number(mode.alt.zeta) + " +- " +
                              format_number(mode.alt.zeta_std) + " (more than " + format_number(options.disagreement_factor) +
                              "x their combined uncertainty)");
    for (const auto& w : mode.warnings) run.warnings.push_back(mode.name + ": " + w);
    run.modes.push_back(std::move(mode));
  }
  // A window that no mode took (a misspelt name, an index beyond the modes found) would otherwise pass unnoticed.
  for (const auto* windows : {&options.fit_windows, &options.frequency_windows})
    for (const auto& [key, w] : *windows) {
      bool used = false;
      for (std::size_t m = 0; m < bands.size(); ++m) {
        const std::size_t kind = kind_of(m);
        used = used || key == name_of(m) || key == std::to_string(m + 1) ||
               (((kind == 0 && key == "bending") || (kind == 1 && key == "torsion")) &&
                std::find(options.names.begin(), options.names.end(), key) == options.names.end());
      }
      if (!used)
        run.warnings.push_back(std::string(windows == &options.fit_windows ? "--window " : "--freq-window ") + key +
                               "=" + window_text(w) + " matches no mode found (modes are named by --names or "
                               "numbered from 1 in frequency order)");
    }
  if (run.modes.empty())
    throw AnalysisError(run.source + ": no mode could be analysed (" + run.warnings.back() + ")");
  if (bands.size() < options.names.size()) {
    std::string missing;
    for (std::size_t m = bands.size(); m < options.names.size(); ++m)
      missing += (missing.empty() ? "" : ", ") + options.names[m];
    std::string weaker;
    for (const auto& p : run.rejected_peaks)
      weaker += (weaker.empty() ? "" : ", ") + format_number(p.peak.frequency_hz) + " Hz (" + format_number(p.peak.relative_psd) + ")";
    run.warnings.push_back("no significant peak for " + missing + " (a single-mode impulse barely excites the other "
                           "mode)" + (weaker.empty() ? "" : "; weaker peaks, PSD relative to the strongest: " + weaker +
                                                                 ": see --min-peak"));
  }
  return run;
}

ImpulseForces impulse_forces_of(const Series& series) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  ImpulseForces f;
  // The history's metadata first (a key that is there but not a number gives NaN, not a guess)...
  auto metadata_force = [&](const char* key, double& out) {
    if (!series.metadata.count(key)) return false;
    try {
      out = series.metadata_number(key);
    } catch (const InputError&) {
      out = nan;
    }
    return true;
  };
  const bool bending_known = metadata_force("impulse_force_n", f.bending);
  bool torsion_known = metadata_force("impulse_torsion_force_n", f.torsion);
  if (const auto it = series.metadata.find("impulse_mode"); it != series.metadata.end()) f.mode = it->second;
  // ... then, for what it lacks, the run.json beside it, read once.
  if (!bending_known || !torsion_known || f.mode.empty()) {
    std::ifstream in(series.source.parent_path() / "run.json");
    if (in) {
      try {
        const auto j = nlohmann::json::parse(in);
        const auto& im = j.at("parameters").at("impulse");
        if (!bending_known && im.contains("force_n") && im.at("force_n").is_number()) f.bending = im.at("force_n").get<double>();
        if (!torsion_known && im.contains("torsion_force_n") && im.at("torsion_force_n").is_number()) {
          f.torsion = im.at("torsion_force_n").get<double>();
          torsion_known = true;
        }
        if (f.mode.empty() && im.contains("mode") && im.at("mode").is_string()) f.mode = im.at("mode").get<std::string>();
      } catch (const nlohmann::json::exception&) {
      }
    }
  }
  if (!torsion_known) f.torsion = f.bending;  // impulse.torsion_force_n defaults to impulse.force_n
  return f;
}

DampingReport analyse_damping(const Series& vacuum, const Series& flow, const AnalysisOptions& options) {
  DampingReport report;
  report.vacuum = analyse_modes(vacuum, options);
  AnalysisOptions flow_options = options;
  if (options.flow_extra_modes > 0) {  // the flow peaks named after the vacuum modes they lie nearest (damping.hpp)
    if (flow_options.peaks.max_modes > 0) flow_options.peaks.max_modes += options.flow_extra_modes;
    flow_options.names_by_band.clear();
    for (const auto& m : report.vacuum.modes) flow_options.names_by_band.emplace_back(m.name, m.band);
  }
  report.flow = analyse_modes(flow, flow_options);
  const auto& vm = report.vacuum.modes;
  const auto& fm = report.flow.modes;
  const auto list = [](const std::vector<ModeResult>& modes) {
    std::string s;
    for (const auto& m : modes) s += (s.empty() ? "" : ", ") + format_number(m.band.peak_hz);
    return s + " Hz";
  };
  std::vector<bool> flow_used(fm.size(), false);
  for (std::size_t m = 0; m < vm.size(); ++m) {
    // The flow mode whose spectral peak lies in the vacuum mode's band (the nearest if several).
    const std::size_t match =
        nearest_in_band(fm, flow_used, vm[m].band, [](const ModeResult& r) -> const Band& { return r.band; });
    if (match == fm.size()) {
      const std::string what = "no flow mode in the vacuum " + vm[m].name + " band " + format_number(vm[m].band.low_hz) +
                               "-" + format_number(vm[m].band.high_hz) + " Hz (flow run " + report.flow.source + " has " +
                               list(fm) + ")";
      const bool named = std::any_of(options.names.begin(), options.names.end(),
                                     [&](const std::string& n) { return n == vm[m].name; });
      if (named) throw AnalysisError("cannot match modes: " + what);
      report.warnings.push_back(vm[m].name + " skipped: " + what);
      continue;
    }
    flow_used[match] = true;
    DampingMode d;
    d.name = vm[m].name;
    d.vacuum = vm[m];
    d.flow = fm[match];
    // Paper p. 8: the impulse is short, so both runs start from the same amplitude; the first pass estimates it, the
    // second fits zeta alone with A fixed at the mean.
    d.amplitude_fixed = 0.5 * (d.vacuum.fit.amplitude + d.flow.fit.amplitude);
    // The second pass rests on that: first-pass amplitudes far apart mean different impulses (or a poor fit).
    const double spread = std::abs(d.vacuum.fit.amplitude - d.flow.fit.amplitude) / d.amplitude_fixed;
    if (spread > options.amplitude_mismatch)
      d.warnings.push_back("first-pass amplitudes differ by " + format_number(std::round(100 * spread)) +
                           " % (vacuum " + format_number(d.vacuum.fit.amplitude) + ", flow " + format_number(d.flow.fit.amplitude) +
                           "): the fixed-A second pass assumes the same impulse in both runs (paper p. 8)");
    d.vacuum_fixed = fit_envelope_fixed_amplitude(d.vacuum.fit_extrema, d.vacuum.fit.omega_n, d.amplitude_fixed);
    d.flow_fixed = fit_envelope_fixed_amplitude(d.flow.fit_extrema, d.flow.fit.omega_n, d.amplitude_fixed);
    d.zeta_aero = d.flow_fixed.zeta - d.vacuum_fixed.zeta;  // eq. (22): zeta_a = zeta_tot - zeta_v
    d.zeta_aero_std = std::hypot(d.flow_fixed.zeta_std, d.vacuum_fixed.zeta_std);
    d.zeta_aero_alt = d.flow.alt.zeta - d.vacuum.alt.zeta;
    d.zeta_aero_alt_std = std::hypot(d.flow.alt.zeta_std, d.vacuum.alt.zeta_std);
    const double combined =
        std::hypot(d.zeta_aero_std, std::isfinite(d.zeta_aero_alt_std) ? d.zeta_aero_alt_std : 0.0);
    if (std::abs(d.zeta_aero - d.zeta_aero_alt) > options.disagreement_factor * combined)
      d.warnings.push_back("zeta_a estimates disagree: two-pass envelope " + format_number(d.zeta_aero) + " +- " +
                           format_number(d.zeta_aero_std) + ", matrix pencil " + format_number(d.zeta_aero_alt) + " +- " +
                           format_number(d.zeta_aero_alt_std));
    for (const auto& w : d.warnings) report.warnings.push_back(d.name + ": " + w);
    report.modes.push_back(std::move(d));
  }
  // The third estimator, from the flow run alone: all its filtered modes enter the energy fit.
  if (const auto b = flow.metadata.find("baseline"); b != flow.metadata.end()) {
    // baseline.hpp: the energies and the interface work are quadratic in the motion, so the unimpulsed run's part of
    // them cannot be taken out of scalar histories (the cross terms of the two motions, forced in the same band, stay).
    report.interface_work.note = "interface-work estimate not available with a baseline: the blade's energy and the "
                                 "interface work are quadratic in the motion, so " + b->second +
                                 "'s part of them does not subtract";
    report.notes.push_back("flow response = " + flow.source.string() + " less the unimpulsed baseline " + b->second +
                           " (displacement columns; both from one relaxed state)");
  } else {
    try {
      report.interface_work = estimate_interface_work(flow, report.flow, options.interface_work);
    } catch (const AnalysisError& e) {
      report.interface_work = {};
      report.interface_work.note = std::string("interface-work estimate failed: ") + e.what();
      report.warnings.push_back(report.interface_work.note);
    }
  }
  for (const auto& w : report.interface_work.warnings) report.warnings.push_back("interface work: " + w);
  for (auto& d : report.modes)
    for (const auto& iw : report.interface_work.modes)
      if (iw.name == d.flow.name) {
        d.zeta_aero_iw = iw.zeta;
        d.zeta_aero_iw_std = iw.zeta_std;
      }
  // Where the estimators disagree by more than their uncertainties, say so.
  for (auto& d : report.modes) {
    if (disagree(d.zeta_aero_iw, d.zeta_aero_iw_std, d.zeta_aero, d.zeta_aero_std, options.disagreement_factor))
      report.warnings.push_back(d.name + ": zeta_a from the interface work " + format_number(d.zeta_aero_iw) + " +- " +
                                format_number(d.zeta_aero_iw_std) + " and from the two-pass envelope " + format_number(d.zeta_aero) +
                                " +- " + format_number(d.zeta_aero_std) + " differ by more than " +
                                format_number(options.disagreement_factor) + "x their combined uncertainty");
    if (disagree(d.zeta_aero_iw, d.zeta_aero_iw_std, d.zeta_aero_alt, d.zeta_aero_alt_std, options.disagreement_factor))
      report.warnings.push_back(d.name + ": zeta_a from the interface work " + format_number(d.zeta_aero_iw) + " +- " +
                                format_number(d.zeta_aero_iw_std) + " and from the matrix pencil " + format_number(d.zeta_aero_alt) +
                                " +- " + format_number(d.zeta_aero_alt_std) + " differ by more than " +
                                format_number(options.disagreement_factor) + "x their combined uncertainty");
  }
  // zeta_a scaled to the paper's blade (issue 12): x A_paper / A_ours at the paper's 5 N impulse, each mode by the
  // force of the term of eqs. (20)-(21) that loads it (a torsion-only impulse has no bending force acting).
  report.flow_impulse = impulse_forces_of(flow);
  report.vacuum_impulse = impulse_forces_of(vacuum);
  const ImpulseForces& fi = report.flow_impulse;
  const ImpulseForces& vi = report.vacuum_impulse;
  {
    const bool bending_acts = fi.mode != "torsion", torsion_acts = fi.mode == "torsion" || fi.mode == "both";
    std::string differs;
    auto compare = [&](const char* term, double v, double f) {
      if (std::isfinite(v) && std::isfinite(f) && v != f)
        differs += std::string(differs.empty() ? "" : "; ") + term + " force: vacuum " + format_number(v) + " N, flow " +
                   format_number(f) + " N";
    };
    if (!vi.mode.empty() && !fi.mode.empty() && vi.mode != fi.mode)
      differs = "impulse mode: vacuum " + vi.mode + ", flow " + fi.mode;
    if (bending_acts) compare("bending", vi.bending, fi.bending);
    if (torsion_acts) compare("torsion", vi.torsion, fi.torsion);
    if (!differs.empty())
      report.warnings.push_back("impulse differs (" + differs + "): the two-pass fit assumes the same impulse, paper p. 8");
  }
  for (std::size_t m = 0; m < report.modes.size(); ++m) {
    auto& d = report.modes[m];
    std::string how;
    bool torsion = false;
    d.paper_amplitude = paper_amplitude_of(d.name, m, report.modes.size(), fi.mode, how, torsion);
    d.scaling_force_n = fi.loading(torsion);
    if (!std::isfinite(d.scaling_force_n) || !(d.scaling_force_n > 0)) {
      report.notes.push_back(d.name + ": zeta_a scaled to the paper's blade: n/a (the flow run's impulse force for this "
                             "mode is not known: no '# impulse_force_n:' / '# impulse_torsion_force_n:' metadata and no "
                             "run.json parameters.impulse)");
      continue;
    }
    if (!how.empty()) report.notes.push_back("paper A: " + how);
    d.amplitude_at_paper_impulse = d.flow.fit.amplitude * kPaperImpulseForceN / d.scaling_force_n;
    d.mass_scale = d.paper_amplitude / d.amplitude_at_paper_impulse;
    d.zeta_aero_scaled = d.zeta_aero * d.mass_scale;
    d.zeta_aero_alt_scaled = d.zeta_aero_alt * d.mass_scale;
    d.zeta_aero_iw_scaled = d.zeta_aero_iw * d.mass_scale;
    report.notes.push_back(d.name + ": zeta_a scaled to the paper's blade = zeta_a x A_paper / A_ours, A_ours = flow "
                           "first-pass A x 5 N / " + format_number(d.scaling_force_n) + " N (the flow run's " +
                           (fi.torsion_term(torsion) ? "torsion" : "bending") +
                           " force, eqs. (20)-(21); the paper's is 5 N, p. 6): the same aerodynamic damping force on a "
                           "blade of the paper's modal mass");
  }
  for (std::size_t k = 0; k < fm.size(); ++k)
    if (!flow_used[k])
      report.warnings.push_back("flow " + fm[k].name + " (" + format_number(fm[k].band.peak_hz) +
                                " Hz) matches no vacuum mode: skipped");
  if (report.modes.empty())
    throw AnalysisError("cannot match modes: vacuum run " + report.vacuum.source + " has " + list(vm) +
                        ", flow run " + report.flow.source + " has " + list(fm));
  return report;
}

}  // namespace tamale::post
