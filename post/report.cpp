// Markdown and JSON output of tamale-post (see report.hpp). Numbers keep 4-6 significant digits in tables; JSON
// carries full precision. NaN (an uncertainty that could not be estimated) is "n/a" in tables and null in JSON.
#include "post/report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace tamale::post {
namespace {

std::string num(double v, int digits = 5) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string interval(const Window& w) { return num(w.begin, 4) + "-" + num(w.end, 4); }

nlohmann::json finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json window_json(const Window& w) { return nlohmann::json::array({w.begin, w.end}); }

std::string run_label(const ModesReport& r) {
  if (const auto it = r.metadata.find("rpm"); it != r.metadata.end()) return it->second;
  return std::filesystem::path(r.source).parent_path().filename().string() + "/" +
         std::filesystem::path(r.source).filename().string();
}

void warnings_markdown(std::ostringstream& out, const std::vector<std::string>& warnings) {
  if (warnings.empty()) return;
  out << "\nWarnings:\n";
  for (const auto& w : warnings) out << "- " << w << "\n";
}

}  // namespace

std::string modes_markdown(const ModesReport& r) {
  std::ostringstream out;
  out << "## Modes of " << r.source << " (column " << r.column << ", dt = " << num(r.dt) << " s, "
      << num(r.duration) << " s" << (r.resampled ? ", resampled from a non-uniform t" : "") << ")\n\n";
  out << "| mode | band [Hz] | peak [Hz] | frequency [Hz] | std [Hz] | extrema (freq) | fit window [s] | extrema (fit) | "
         "A | zeta (envelope) | +- | zeta (matrix pencil) | +- |\n";
  out << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : r.modes)
    out << "| " << m.name << " | " << num(m.band.low_hz) << "-" << num(m.band.high_hz) << " | " << num(m.band.peak_hz, 6)
        << " | " << num(m.frequency.frequency_hz, 6) << " | " << num(m.frequency.std_hz, 3) << " | "
        << m.frequency.extrema << " | " << interval(m.fit_window) << " | " << m.fit_extrema.size() << " | "
        << num(m.fit.amplitude, 4) << " | " << num(m.fit.zeta, 4) << " | " << num(m.fit.zeta_std, 2) << " | "
        << num(m.alt.zeta, 4) << " | " << num(m.alt.zeta_std, 2) << " |\n";
  if (!r.rejected_peaks.empty()) {
    out << "\nSpectral peaks not analysed (see --min-peak, --max-modes, --fmin, --fmax):\n";
    for (const auto& p : r.rejected_peaks) out << "- " << num(p.peak.frequency_hz, 6) << " Hz: " << p.reason << "\n";
  }
  warnings_markdown(out, r.warnings);
  return out.str();
}

std::string table2_markdown(const std::vector<ModesReport>& reports) {
  std::ostringstream out;
  std::size_t columns = 0;
  for (const auto& r : reports) columns = std::max(columns, r.modes.size());
  out << "## Natural frequencies (layout of the paper's Table 2)\n\n| RPM |";
  for (std::size_t m = 0; m < columns; ++m) {
    // The name from the first run that has this mode (a bending-only run may lack the torsion mode).
    std::string name = "mode" + std::to_string(m + 1);
    for (const auto& r : reports)
      if (r.modes.size() > m) {
        name = r.modes[m].name;
        break;
      }
    out << " " << name << " frequency [Hz] | " << name << " standard deviation [Hz] |";
  }
  out << "\n|---|";
  for (std::size_t m = 0; m < columns; ++m) out << "---|---|";
  out << "\n";
  for (const auto& r : reports) {
    out << "| " << run_label(r) << " |";
    for (std::size_t m = 0; m < columns; ++m) {
      if (m < r.modes.size())
        out << " " << num(r.modes[m].frequency.frequency_hz, 6) << " | " << num(r.modes[m].frequency.std_hz, 3) << " |";
      else
        out << " - | - |";
    }
    out << "\n";
  }
  return out.str();
}

std::string table4_markdown(const DampingReport& r) {
  std::ostringstream out;
  out << "## Damping constants (layout of the paper's Table 4)\n\nvacuum: " << r.vacuum.source
      << "; in flow: " << r.flow.source << "\n\n|  |";
  for (const auto& m : r.modes) out << " " << m.name << " |";
  out << "\n|---|";
  for (std::size_t k = 0; k < r.modes.size(); ++k) out << "---|";
  out << "\n";
  const auto row = [&](const std::string& label, auto value) {
    out << "| " << label << " |";
    for (const auto& m : r.modes) out << " " << value(m) << " |";
    out << "\n";
  };
  row("natural frequency, vacuum / flow [Hz]", [](const DampingMode& m) {
    return num(m.vacuum.frequency.frequency_hz, 6) + " / " + num(m.flow.frequency.frequency_hz, 6);
  });
  row("amplitude A (fixed, 2nd pass)", [](const DampingMode& m) { return num(m.amplitude_fixed, 4); });
  row("curve-fit interval [s]", [](const DampingMode& m) { return interval(m.vacuum.fit_window); });
  row("extrema, vacuum / flow", [](const DampingMode& m) {
    return std::to_string(m.vacuum_fixed.points) + " / " + std::to_string(m.flow_fixed.points);
  });
  row("zeta_v", [](const DampingMode& m) { return num(m.vacuum_fixed.zeta, 4) + " +- " + num(m.vacuum_fixed.zeta_std, 2); });
  row("zeta_tot", [](const DampingMode& m) { return num(m.flow_fixed.zeta, 4) + " +- " + num(m.flow_fixed.zeta_std, 2); });
  row("zeta_a = zeta_tot - zeta_v (eq. 22)",
      [](const DampingMode& m) { return num(m.zeta_aero, 4) + " +- " + num(m.zeta_aero_std, 2); });
  row("tau_v / tau_tot [s]",
      [](const DampingMode& m) { return num(m.vacuum_fixed.tau_s, 4) + " / " + num(m.flow_fixed.tau_s, 4); });
  row("matrix pencil zeta_v / zeta_tot",
      [](const DampingMode& m) { return num(m.vacuum.alt.zeta, 4) + " / " + num(m.flow.alt.zeta, 4); });
  row("matrix pencil zeta_a",
      [](const DampingMode& m) { return num(m.zeta_aero_alt, 4) + " +- " + num(m.zeta_aero_alt_std, 2); });
  row("interface work zeta_a (flow run alone)",
      [](const DampingMode& m) { return num(m.zeta_aero_iw, 4) + " +- " + num(m.zeta_aero_iw_std, 2); });
  const auto iw_mode = [&](const DampingMode& m) -> const InterfaceWorkMode* {
    for (const auto& k : r.interface_work.modes)
      if (k.name == m.flow.name) return &k;
    return nullptr;
  };
  if (r.interface_work.available)
    row("interface work: E_k at window start / lost to the air in it [J]", [&](const DampingMode& m) {
      const auto* k = iw_mode(m);
      return k ? num(k->energy_start, 3) + " / " + num(k->energy_lost, 3) : std::string("n/a");
    });
  row("A_ours at the paper's 5 N / A_paper [cm]", [](const DampingMode& m) {
    return num(m.amplitude_at_paper_impulse * 100, 4) + " / " + num(m.paper_amplitude * 100, 4);
  });
  row("zeta_a x A_paper/A_ours: envelope / pencil / interface work", [](const DampingMode& m) {
    return num(m.zeta_aero_scaled, 4) + " / " + num(m.zeta_aero_alt_scaled, 4) + " / " + num(m.zeta_aero_iw_scaled, 4);
  });
  out << "\nInterface work: " << (r.interface_work.note.empty() ? "n/a" : r.interface_work.note);
  if (r.interface_work.available)
    out << "; smoothed work change " << num(r.interface_work.work_change, 4) << " J, energy fit rms "
        << num(100 * r.interface_work.energy_fit_rms, 3) << " %, work fit rms " << num(100 * r.interface_work.work_fit_rms, 3)
        << " %";
  out << "\n";
  if (!r.notes.empty()) {
    out << "\nNotes:\n";
    for (const auto& n : r.notes) out << "- " << n << "\n";
  }
  std::vector<std::string> warnings = r.vacuum.warnings;
  for (auto& w : warnings) w = "vacuum: " + w;
  for (const auto& w : r.flow.warnings) warnings.push_back("flow: " + w);
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  warnings_markdown(out, warnings);
  return out.str();
}

std::string compare_markdown(const CompareReport& r) {
  std::ostringstream out;
  out << "## Compare " << r.b << " against " << r.a << ": " << (r.ok() ? "within tolerance" : "DIFFERENT") << "\n\n";
  for (const auto& p : r.problems) out << "- problem: " << p << "\n";
  for (const auto& n : r.notes) out << "- note: " << n << "\n";
  if (!r.problems.empty() || !r.notes.empty()) out << "\n";
  out << "| quantity | A | B | difference | allowed | |\n|---|---|---|---|---|---|\n";
  for (const auto& d : r.checked)
    out << "| " << d.quantity << " | " << num(d.a, 7) << " | " << num(d.b, 7) << " | " << num(d.difference, 3) << " | "
        << num(d.allowed, 3) << " | " << (d.ok() ? "ok" : "**FAIL**") << " |\n";
  return out.str();
}

nlohmann::json mode_json(const ModeResult& m) {
  nlohmann::json extrema = nlohmann::json::array();
  for (const auto& e : m.fit_extrema) extrema.push_back({e.t, e.value});
  return {
      {"name", m.name},
      {"frequency_hz", m.frequency.frequency_hz},
      {"frequency_std_hz", finite(m.frequency.std_hz)},
      {"zeta", m.fit.zeta},
      {"zeta_alt", finite(m.alt.zeta)},
      {"zeta_uncertainty", finite(m.fit.zeta_std)},
      {"zeta_alt_uncertainty", finite(m.alt.zeta_std)},
      {"amplitude", m.fit.amplitude},
      {"amplitude_uncertainty", finite(m.fit.amplitude_std)},
      {"amplitude_alt", finite(m.alt.amplitude)},
      {"tau_s", m.fit.tau_s},
      {"window_s", window_json(m.fit_window)},
      {"extrema", m.fit_extrema.size()},
      {"frequency_window_s", window_json(m.frequency_window)},
      {"frequency_extrema", m.frequency.extrema},
      {"frequency_alt_hz", finite(m.alt.frequency_hz)},
      {"peak_hz", m.band.peak_hz},
      {"band_hz", {m.band.low_hz, m.band.high_hz}},
      {"peak_relative_psd", m.peak_relative_psd},
      {"fit_points", extrema},
      {"warnings", m.warnings},
  };
}

nlohmann::json modes_json(const ModesReport& r) {
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : r.modes) modes.push_back(mode_json(m));
  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& p : r.rejected_peaks)
    rejected.push_back({{"frequency_hz", p.peak.frequency_hz}, {"relative_psd", p.peak.relative_psd},
                        {"reason", p.reason}});
  return {{"source", r.source},     {"column", r.column},     {"resampled", r.resampled},
          {"dt_s", r.dt},           {"duration_s", r.duration}, {"metadata", r.metadata},
          {"modes", modes},         {"rejected_peaks", rejected}, {"warnings", r.warnings}};
}

nlohmann::json damping_json(const DampingReport& r) {
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : r.modes) {
    nlohmann::json iw = nullptr;
    for (const auto& k : r.interface_work.modes)
      if (k.name == m.flow.name)
        iw = {{"zeta", k.zeta}, {"zeta_uncertainty", finite(k.zeta_std)}, {"zeta_lsq_uncertainty", finite(k.zeta_lsq_std)},
              {"zeta_subwindow_spread", finite(k.zeta_spread)}, {"omega_rad_s", k.omega}, {"beta_j_per_m2", k.beta},
              {"energy_start_j", k.energy_start}, {"energy_integral_j", k.energy_integral},
              {"energy_lost_j", k.energy_lost}};
    // The common keys describe the answer of the pair: zeta is the paper's zeta_a, frequency the vacuum run's.
    modes.push_back({
        {"name", m.name},
        {"frequency_hz", m.vacuum.frequency.frequency_hz},
        {"frequency_std_hz", finite(m.vacuum.frequency.std_hz)},
        {"frequency_flow_hz", m.flow.frequency.frequency_hz},
        {"zeta", m.zeta_aero},
        {"zeta_alt", finite(m.zeta_aero_alt)},
        {"zeta_uncertainty", finite(m.zeta_aero_std)},
        {"amplitude", m.amplitude_fixed},
        {"window_s", window_json(m.vacuum.fit_window)},
        {"extrema", std::min(m.vacuum_fixed.points, m.flow_fixed.points)},
        {"zeta_vacuum", m.vacuum_fixed.zeta},
        {"zeta_flow", m.flow_fixed.zeta},
        {"zeta_aero", m.zeta_aero},
        {"zeta_vacuum_uncertainty", finite(m.vacuum_fixed.zeta_std)},
        {"zeta_flow_uncertainty", finite(m.flow_fixed.zeta_std)},
        {"zeta_aero_uncertainty", finite(m.zeta_aero_std)},
        {"tau_vacuum_s", m.vacuum_fixed.tau_s},
        {"tau_flow_s", m.flow_fixed.tau_s},
        {"amplitude_fixed", m.amplitude_fixed},
        {"zeta_aero_alt", finite(m.zeta_aero_alt)},
        {"zeta_aero_alt_uncertainty", finite(m.zeta_aero_alt_std)},
        {"zeta_vacuum_alt", finite(m.vacuum.alt.zeta)},
        {"zeta_flow_alt", finite(m.flow.alt.zeta)},
        {"zeta_aero_interface_work", finite(m.zeta_aero_iw)},
        {"zeta_aero_interface_work_uncertainty", finite(m.zeta_aero_iw_std)},
        {"interface_work", iw},
        {"paper_amplitude_m", finite(m.paper_amplitude)},
        {"amplitude_at_paper_impulse_m", finite(m.amplitude_at_paper_impulse)},
        {"mass_scale", finite(m.mass_scale)},
        {"zeta_aero_scaled", finite(m.zeta_aero_scaled)},
        {"zeta_aero_alt_scaled", finite(m.zeta_aero_alt_scaled)},
        {"zeta_aero_interface_work_scaled", finite(m.zeta_aero_iw_scaled)},
        {"scaling_force_n", finite(m.scaling_force_n)},
        {"first_pass", {{"vacuum", mode_json(m.vacuum)}, {"flow", mode_json(m.flow)}}},
        {"warnings", m.warnings},
    });
  }
  const auto& w = r.interface_work;
  nlohmann::json interface_work = {{"available", w.available}, {"note", w.note}, {"warnings", w.warnings}};
  if (w.available) {
    interface_work["window_s"] = window_json({w.window_begin, w.window_end});
    interface_work["energy_columns"] = w.energy_columns;
    interface_work["static_energy_j"] = w.static_energy;
    interface_work["work_change_j"] = w.work_change;
    interface_work["energy_fit_rms"] = finite(w.energy_fit_rms);
    interface_work["work_fit_rms"] = finite(w.work_fit_rms);
  }
  return {{"vacuum", r.vacuum.source},
          {"flow", r.flow.source},
          {"modes", modes},
          {"interface_work", interface_work},
          {"impulse_mode", r.flow_impulse.mode},
          {"impulse_force_n", finite(r.flow_impulse.bending)},
          {"impulse_torsion_force_n", finite(r.flow_impulse.torsion)},
          {"vacuum_impulse_mode", r.vacuum_impulse.mode},
          {"vacuum_impulse_force_n", finite(r.vacuum_impulse.bending)},
          {"vacuum_impulse_torsion_force_n", finite(r.vacuum_impulse.torsion)},
          {"notes", r.notes},
          {"warnings", r.warnings}};
}

nlohmann::json compare_json(const CompareReport& r) {
  nlohmann::json checked = nlohmann::json::array();
  for (const auto& d : r.checked)
    checked.push_back({{"quantity", d.quantity}, {"a", d.a}, {"b", d.b}, {"difference", d.difference},
                       {"allowed", d.allowed}, {"ok", d.ok()}});
  return {{"a", r.a}, {"b", r.b}, {"ok", r.ok()}, {"checked", checked}, {"notes", r.notes}, {"problems", r.problems}};
}

}  // namespace tamale::post
