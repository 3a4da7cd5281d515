// The figure sets of tamale-post figures (see figures.hpp). Runs are classified from their history metadata and
// run.json (vacuum or in flow, rpm, impulse mode), analysed with post/damping.hpp, and drawn with render/. Each
// figure says in its caption which figure of Gottfried & Fleeter it corresponds to. A figure whose analysis fails
// (no peak, too few extrema) is listed in index.md with the reason; only when nothing at all can be drawn is it an error.
#include "post/figures.hpp"

#include "post/baseline.hpp"
#include "post/text_file.hpp"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "post/damping.hpp"
#include "post/error.hpp"
#include "post/figure_writer.hpp"
#include "post/flow_figures.hpp"
#include "post/series.hpp"
#include "render/colormap.hpp"
#include "render/mesh_view.hpp"
#include "render/plot.hpp"
#include "render/png.hpp"
#include "tamale_version.hpp"

namespace tamale::post {
namespace fs = std::filesystem;
namespace r = tamale::render;

namespace {


// ---------- what a run is ----------

enum class Medium { vacuum, flow };

struct Run {
  fs::path dir;
  std::string name;                 ///< legend name (FigureOptions::names, else derived)
  bool named = false;               ///< name came from the user
  std::optional<Series> series;     ///< history.csv, when present
  bool has_mesh = false;
  double rpm = 0;
  std::string impulse;              ///< "bending", "torsion", "both" or "" (unknown)
  Medium medium = Medium::vacuum;
  std::string case_hash;
  double hourglass_q = std::numeric_limits<double>::quiet_NaN();
  std::string hourglass;            ///< run.json structure.hourglass: "viscous", "stiffness", "assumed_strain" or ""
  bool gas_only = false;            ///< a flow run (run.json "kind": "flow") without the blade response column
  FlowSet flow_set = FlowSet::other;
  bool mesh_has_blade = true;       ///< run.json mesh.blocks names a "blade" block (or does not list blocks)
  nlohmann::json run_json;
  bool less_baseline = false;       ///< series is this flow run less FigureOptions::baseline (post/baseline.hpp)
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// First value stored under `key` anywhere in j (depth first, object keys in order).
const nlohmann::json* find_key(const nlohmann::json& j, const std::string& key) {
  if (j.is_object()) {
    if (auto it = j.find(key); it != j.end()) return &*it;
    for (const auto& [k, v] : j.items())
      if (const auto* hit = find_key(v, key)) return hit;
  } else if (j.is_array()) {
    for (const auto& v : j)
      if (const auto* hit = find_key(v, key)) return hit;
  }
  return nullptr;
}

std::optional<double> number_of(const nlohmann::json* j) {
  if (!j) return std::nullopt;
  if (j->is_number()) return j->get<double>();
  if (j->is_string()) {
    try {
      return std::stod(j->get<std::string>());
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

std::string normalise_impulse(std::string s) {
  s = lower(s);
  if (s.find("both") != std::string::npos || (s.find("bend") != std::string::npos && s.find("tors") != std::string::npos))
    return "both";
  if (s.find("tors") != std::string::npos) return "torsion";
  if (s.find("bend") != std::string::npos) return "bending";
  return "";
}

bool truthy(const std::string& v) {
  const std::string s = lower(v);
  return !(s.empty() || s == "0" || s == "false" || s == "no" || s == "off" || s == "none" || s == "vacuum");
}

// In flow when the history says so (`medium`/`environment`: flow, or a `fluid` key that is on), else run.json
// (the same keys, or a "fluid" object), else the directory name ("flow"/"inflow" without "vacuum").
Medium medium_of(const std::map<std::string, std::string>& meta, const nlohmann::json& run_json, const fs::path& dir) {
  for (const char* key : {"medium", "environment"}) {
    if (auto it = meta.find(key); it != meta.end()) return lower(it->second).find("flow") != std::string::npos ? Medium::flow : Medium::vacuum;
    if (const auto* j = find_key(run_json, key); j && j->is_string())
      return lower(j->get<std::string>()).find("flow") != std::string::npos ? Medium::flow : Medium::vacuum;
  }
  if (auto it = meta.find("fluid"); it != meta.end()) return truthy(it->second) ? Medium::flow : Medium::vacuum;
  if (const auto* j = find_key(run_json, "fluid")) {
    if (j->is_boolean()) return j->get<bool>() ? Medium::flow : Medium::vacuum;
    if (j->is_object() && !j->empty()) return Medium::flow;
    if (j->is_string()) return truthy(j->get<std::string>()) ? Medium::flow : Medium::vacuum;
  }
  const std::string name = lower(fs::weakly_canonical(dir).filename().string());
  return name.find("flow") != std::string::npos && name.find("vacuum") == std::string::npos ? Medium::flow
                                                                                              : Medium::vacuum;
}

std::string rpm_text(double rpm) {
  auto n = static_cast<long long>(std::llround(rpm));
  std::string digits = std::to_string(n < 0 ? -n : n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return (n < 0 ? "-" : "") + out + " rpm";
}

// The column names of a history.csv (its first line that is not metadata), read without validating the rows.
std::vector<std::string> history_header(const fs::path& csv) {
  std::ifstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() == '#') continue;
    std::vector<std::string> names;
    std::stringstream ss(line);
    std::string item;
    while (std::getline(ss, item, ',')) names.push_back(item.substr(0, item.find_last_not_of(" \r") + 1));
    return names;
  }
  return {};
}

// `baseline`: FigureOptions::baseline's history, read once by write_figures (nullptr without one).
Run load_run(const fs::path& dir, std::size_t index, const FigureOptions& options, const Series* baseline) {
  Run run;
  run.dir = dir;
  if (!fs::exists(dir)) throw InputError("figures: run directory " + dir.string() + " does not exist");
  nlohmann::json run_json = nlohmann::json::object();
  if (const fs::path p = dir / "run.json"; fs::is_regular_file(p)) {
    std::ifstream f(p);
    try {
      run_json = nlohmann::json::parse(f);
    } catch (const nlohmann::json::exception& e) {
      throw InputError("figures: " + p.string() + " is not valid JSON: " + e.what());
    }
  }
  const bool has_history = fs::is_regular_file(fs::is_directory(dir) ? dir / "history.csv" : dir);
  run.has_mesh = fs::is_directory(dir) && fs::is_regular_file(dir / "mesh.vtu");
  if (!has_history && !run.has_mesh)
    throw InputError("figures: " + dir.string() + " has neither history.csv nor mesh.vtu");
  // A gas-only flow run (Sod tube, acoustic duct, steady passage) has a short history of flow diagnostics, read by
  // its own figure set; a flow run that carries the blade response goes through the paper's vacuum/in-flow pairs.
  const auto kind = run_json.is_object() ? run_json.find("kind") : run_json.end();
  const bool flow_kind = run_json.is_object() && kind != run_json.end() && kind->is_string() && kind->get<std::string>() == "flow";
  if (flow_kind) {
    const auto names = has_history ? history_header(dir / "history.csv") : std::vector<std::string>{};
    run.gas_only = std::find(names.begin(), names.end(), options.column) == names.end();
    if (run.gas_only) run.flow_set = flow_set_of(run_json, dir);
    if (const auto* blocks = find_key(run_json, "blocks"); blocks && blocks->is_array())
      run.mesh_has_blade = std::find(blocks->begin(), blocks->end(), nlohmann::json("blade")) != blocks->end();
  }
  if (has_history && !run.gas_only) run.series = read_series(dir);
  const std::map<std::string, std::string> meta = run.series ? run.series->metadata : std::map<std::string, std::string>{};

  if (auto it = meta.find("rpm"); it != meta.end()) run.rpm = run.series->metadata_number("rpm");
  else if (auto v = number_of(find_key(run_json, "rpm"))) run.rpm = *v;
  if (auto it = meta.find("impulse_mode"); it != meta.end()) run.impulse = normalise_impulse(it->second);
  else if (const auto* j = find_key(run_json, "impulse_mode"); j && j->is_string()) run.impulse = normalise_impulse(j->get<std::string>());
  else if (const auto* i = find_key(run_json, "impulse"); i && i->is_object() && i->contains("mode") && (*i)["mode"].is_string())
    run.impulse = normalise_impulse((*i)["mode"].get<std::string>());
  if (auto it = meta.find("hourglass_q"); it != meta.end()) run.hourglass_q = run.series->metadata_number("hourglass_q");
  else if (auto v = number_of(find_key(run_json, "hourglass_q"))) run.hourglass_q = *v;
  if (const auto* j = find_key(run_json, "hourglass"); j && j->is_string()) run.hourglass = j->get<std::string>();
  for (const char* key : {"case_sha256", "case_hash", "sha256"})
    if (const auto* j = find_key(run_json, key); j && j->is_string()) {
      run.case_hash = j->get<std::string>();
      break;
    }
  run.medium = medium_of(meta, run_json, dir);
  // An impulsed in-flow run less the unimpulsed baseline: the impulse's free decay alone (tamale-post damping --baseline).
  if (baseline && run.series && run.medium == Medium::flow &&
      (!meta.count("impulse_mode") || meta.at("impulse_mode") != "none")) {
    run.series = subtract_baseline(*run.series, *baseline);
    run.less_baseline = true;
  }
  run.run_json = std::move(run_json);
  if (index < options.names.size()) {
    run.name = options.names[index];
    run.named = true;
  } else {
    run.name = fs::weakly_canonical(dir).filename().string();
  }
  return run;
}

// ---------- drawing helpers ----------

struct Units {
  double scale = 1;    ///< data unit -> plotted unit
  std::string label;   ///< axis label with unit
  std::string psd_label;
};

Units units_of(const std::string& column) {
  if (column.rfind("tip_", 0) == 0) {
    const std::string where = column.find("_le_") != std::string::npos   ? "leading-edge "
                              : column.find("_te_") != std::string::npos ? "trailing-edge "
                              : column.find("_mid_") != std::string::npos ? "mid-chord "
                                                                          : "";
    return {100, "tip " + where + "displacement normal to chord [cm]", "PSD [cm²/Hz]"};
  }
  return {1, column, "PSD of " + column + " [unit²/Hz]"};
}

std::vector<double> scaled(const std::vector<double>& v, double s) {
  std::vector<double> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), [s](double x) { return x * s; });
  return out;
}

const std::vector<double>& ms_axis(const std::vector<double>& t, std::vector<double>& storage) {
  storage = scaled(t, 1e3);
  return storage;
}

using Writer = FigureWriter;

// The options of every per-mode fit (FigureOptions::analysis, on the figures' column; unnamed modes are fitted as
// bending, torsion in frequency order).
AnalysisOptions analysis_options(const FigureOptions& o) {
  AnalysisOptions a = o.analysis;
  a.column = o.column;
  if (a.names.empty()) a.names = {"bending", "torsion"};
  return a;
}

// Display name of mode k of n found, given the impulse: a torsion run with one peak found has only torsion.
std::string mode_name(std::size_t k, std::size_t n, const std::string& impulse) {
  if (n == 1 && impulse == "torsion") return "torsion";
  if (k == 0) return "bending";
  if (k == 1) return "torsion";
  return "mode " + std::to_string(k + 1);
}

// The display names of the modes an analysis found: the user's (FigureOptions::analysis.names, which the analysis
// gave them), else mode_name's.
template <class Mode>
std::vector<std::string> shown_names(const std::vector<Mode>& modes, const std::string& impulse,
                                     const FigureOptions& o) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < modes.size(); ++k)
    names.push_back(o.analysis.names.empty() ? mode_name(k, modes.size(), impulse) : modes[k].name);
  return names;
}

// The modes an impulse is meant to excite (the paper's Figs. 7, 9, 11 show those).
std::vector<std::size_t> modes_to_show(const std::vector<std::string>& names, const std::string& impulse) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < names.size(); ++k)
    if (impulse == "both" || impulse.empty() || names[k] == impulse) out.push_back(k);
  if (out.empty())
    for (std::size_t k = 0; k < names.size(); ++k) out.push_back(k);
  return out;
}

std::string impulse_text(const std::string& impulse) {
  if (impulse == "both") return "bending/torsion impulse";
  if (impulse.empty()) return "impulse";
  return impulse + " impulse";
}

// Figs. 4, 5: tip response of vacuum runs with one impulse mode at several speeds.
r::PlotSpec draw_speed_overlay(const Writer& w, const std::vector<const Run*>& runs, const std::string& impulse,
                               const Units& u, const std::string& column) {
  r::PlotSpec p = w.plot();
  p.title = "Blade tip responses in a vacuum for " + impulse_text(impulse);
  p.x.label = "time [ms]";
  p.y.label = u.label;
  const r::LineStyle styles[3] = {r::LineStyle::solid, r::LineStyle::dashed, r::LineStyle::dotted};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::vector<double> tms;
    r::Series s;
    s.label = runs[i]->named ? runs[i]->name : rpm_text(runs[i]->rpm);
    s.x = ms_axis(runs[i]->series->t, tms);
    s.y = scaled(runs[i]->series->column(column), u.scale);
    s.color = r::series_color(i);
    s.style = styles[i % 3];
    s.line_width = 2.2;
    p.series.push_back(std::move(s));
  }
  return p;
}

// Fig. 6: PSD with the detected peaks labelled and the filter cutoffs between them.
r::PlotSpec draw_psd(const Writer& w, const Run& run, const ModesReport& rep, const Units& u) {
  const std::vector<std::string> names = shown_names(rep.modes, run.impulse, w.options());
  r::PlotSpec p = w.plot();
  p.title = "Frequency response to " + impulse_text(run.impulse) + ", " + rpm_text(run.rpm) + ", vacuum";
  p.x.label = "frequency [Hz]";
  p.y.label = u.psd_label;
  p.y.log = true;
  const auto& sp = rep.spectrum;
  double f_top = 0;
  for (const auto& m : rep.modes) f_top = std::max({f_top, 1.6 * m.band.peak_hz, m.band.high_hz * 1.1});
  f_top = std::min(f_top, sp.frequency.empty() ? 1.0 : sp.frequency.back());
  const double psd_scale = u.scale * u.scale;
  r::Series s;
  s.label = "PSD";
  s.color = r::series_color(0);
  s.line_width = 2.2;
  double top = 0;
  for (std::size_t k = 1; k < sp.frequency.size() && sp.frequency[k] <= f_top; ++k) {
    s.x.push_back(sp.frequency[k]);
    s.y.push_back(sp.psd[k] * psd_scale);
    top = std::max(top, s.y.back());
  }
  p.x.min = 0.0;
  p.x.max = f_top;
  p.y.min = top * 1e-8;
  p.y.max = top * 20;
  p.series.push_back(std::move(s));
  r::Series peaks;
  peaks.label = "detected peaks";
  peaks.style = r::LineStyle::none;
  peaks.marker = r::Marker::circle;
  peaks.color = r::series_color(1);
  for (std::size_t k = 0; k < rep.modes.size(); ++k) {
    const auto& m = rep.modes[k];
    const auto bin = static_cast<std::size_t>(std::lround(m.band.peak_hz / sp.df));
    const double y = bin < sp.psd.size() ? sp.psd[bin] * psd_scale : top;
    peaks.x.push_back(m.band.peak_hz);
    peaks.y.push_back(y);
    p.annotations.push_back({m.band.peak_hz, y, fmt("%.0f Hz", m.band.peak_hz) + " (" + names[k] + ")"});
    if (k + 1 < rep.modes.size())
      p.vlines.push_back({m.band.high_hz, "filter cutoff " + fmt("%.0f Hz", m.band.high_hz), {90, 90, 90, 255},
                          r::LineStyle::dashed, 2.0});
  }
  p.series.push_back(std::move(peaks));
  return p;
}

// Figs. 8, 10, 12: the raw tip responses of the vacuum and in-flow run.
r::PlotSpec draw_pair_raw(const Writer& w, const Run& vac, const Run& flow, const Units& u, const std::string& column,
                          const std::string& title) {
  r::PlotSpec p = w.plot();
  p.title = title;
  p.x.label = "time [ms]";
  p.y.label = u.label;
  std::vector<double> tms;
  p.series.push_back({vac.named ? vac.name : "in vacuum", ms_axis(vac.series->t, tms),
                      scaled(vac.series->column(column), u.scale), r::series_color(0), r::LineStyle::solid, 2.0});
  p.series.push_back({flow.named ? flow.name : "in flow", ms_axis(flow.series->t, tms),
                      scaled(flow.series->column(column), u.scale), r::series_color(1), r::LineStyle::dashed, 2.0});
  return p;
}

// Figs. 7, 9, 11, 13: one mode's filtered responses, the extracted peaks/troughs in the fit window and the
// second-pass envelopes ±A exp(-t ω_n ζ) with the common A.
r::PlotSpec draw_pair_mode(const Writer& w, const Run& vac, const Run& flow, const DampingReport& rep, std::size_t k,
                           const Units& u, const std::string& title) {
  const DampingMode& m = rep.modes[k];
  r::PlotSpec p = w.plot();
  p.title = title;
  p.x.label = "time [ms]";
  p.y.label = u.label;
  std::vector<double> tms;
  std::vector<r::Series> lines, envelopes, markers;  // drawn in this order: markers stay visible on top
  const auto add_run = [&](const ModesReport& run_rep, const ModeResult& mode, const EnvelopeFit& fit, const Run& run,
                           const std::string& zeta_name, std::size_t color, r::LineStyle style, double width,
                           r::Marker marker) {
    const std::string who = run.named ? run.name : (run.medium == Medium::flow ? "in flow" : "vacuum");
    lines.push_back({who, ms_axis(run_rep.t, tms), scaled(mode.response, u.scale), r::series_color(color), style, width});
    r::Series ex;
    ex.label = who + " peaks/troughs";
    ex.style = r::LineStyle::none;
    ex.marker = marker;
    ex.marker_size = 10;
    ex.color = r::series_color(color);
    for (const auto& e : mode.fit_extrema) {
      ex.x.push_back(e.t * 1e3);
      ex.y.push_back(e.value * u.scale);
    }
    markers.push_back(std::move(ex));
    // The envelope over the whole record, both signs, as one series with a NaN gap between the branches.
    r::Series env;
    env.label = who + " fit " + zeta_name + " = " + fmt("%.4g", fit.zeta);
    env.style = r::LineStyle::dotted;
    env.line_width = 3.2;
    env.color = r::series_color(color);  // the run's colour, dotted: which envelope belongs to which run
    const double t_end = run_rep.t.back();
    for (int sign : {1, -1}) {
      for (int i = 0; i <= 400; ++i) {
        const double t = t_end * i / 400.0;
        env.x.push_back(t * 1e3);
        env.y.push_back(sign * fit.amplitude * std::exp(-t * fit.omega_n * fit.zeta) * u.scale);
      }
      env.x.push_back(std::numeric_limits<double>::quiet_NaN());
      env.y.push_back(std::numeric_limits<double>::quiet_NaN());
    }
    envelopes.push_back(std::move(env));
  };
  add_run(rep.vacuum, m.vacuum, m.vacuum_fixed, vac, "ζ_v", 0, r::LineStyle::solid, 1.6, r::Marker::circle);
  add_run(rep.flow, m.flow, m.flow_fixed, flow, "ζ_tot", 1, r::LineStyle::dashed, 2.4, r::Marker::square);
  for (auto* group : {&lines, &envelopes, &markers})
    for (auto& s : *group) p.series.push_back(std::move(s));
  p.vlines.push_back({m.vacuum.fit_window.begin * 1e3, "fit window", {150, 150, 150, 255}, r::LineStyle::dotted, 1.5});
  p.vlines.push_back({m.vacuum.fit_window.end * 1e3, "", {150, 150, 150, 255}, r::LineStyle::dotted, 1.5});
  // Room above the signal for the legend.
  double top = 0;
  for (const auto& s : p.series)
    for (double y : s.y)
      if (std::isfinite(y)) top = std::max(top, std::abs(y));
  p.y.min = -top * 1.15;
  p.y.max = top * 2.1;
  return p;
}

// Beside Figs. 7-13: the interface-work estimate's two fits on its window, the blade's smoothed vibration energy
// against sum_k beta_k env_k^2, and the energy the air took (-smoothed interface work change) against
// sum_k zeta_a,k X_k (interface_work.cpp).
r::PlotSpec draw_interface_work(const Writer& w, const DampingReport& rep, const std::string& title) {
  const InterfaceWorkEstimate& iw = rep.interface_work;
  r::PlotSpec p = w.plot();
  p.title = title;
  p.x.label = "time [ms]";
  p.y.label = "energy [µJ]";
  std::vector<double> tms;
  ms_axis(iw.t, tms);
  const auto micro = [](const std::vector<double>& v, double sign) { return scaled(v, sign * 1e6); };
  std::string zetas;
  for (const auto& m : iw.modes) zetas += (zetas.empty() ? "" : ", ") + m.name + " ζ_a = " + fmt("%.4g", m.zeta);
  const std::string what = iw.static_energy != 0 ? "smoothed " + iw.energy_columns + " − first sample"
                                                  : "smoothed " + iw.energy_columns;
  p.series.push_back({"blade vibration energy (" + what + ")", tms, micro(iw.energy, 1),
                      r::series_color(0), r::LineStyle::solid, 2.4});
  p.series.push_back({"Σ β_k env_k² (filtered modes)", tms, micro(iw.energy_model, 1), r::series_color(2),
                      r::LineStyle::dashed, 2.4});
  p.series.push_back({"energy taken by the air (−ΔW, smoothed)", tms, micro(iw.work, -1), r::series_color(1),
                      r::LineStyle::solid, 2.4});
  p.series.push_back({"fit Σ ζ_a,k ∫2ω_k E_k dt: " + zetas, tms, micro(iw.work_model, -1), r::series_color(3),
                      r::LineStyle::dashed, 2.4});
  double top = 0, bottom = 0;
  for (const auto& s : p.series)
    for (double y : s.y)
      if (std::isfinite(y)) {
        top = std::max(top, y);
        bottom = std::min(bottom, y);
      }
  p.y.min = bottom - 0.05 * (top - bottom);
  p.y.max = top + 0.6 * (top - bottom);  // room for the legend
  return p;
}

// ---------- the mesh set (Figs. 2, 3) ----------

r::HexMesh read_vtu_mesh(const fs::path& file, std::vector<std::array<double, 3>>* displacement = nullptr) {
  if (!fs::is_regular_file(file)) throw InputError("figures: " + file.string() + " not found");
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!grid || grid->GetNumberOfPoints() == 0) throw InputError("figures: " + file.string() + " holds no mesh");
  r::HexMesh mesh;
  mesh.points.resize(static_cast<std::size_t>(grid->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i) {
    double x[3];
    grid->GetPoint(i, x);
    mesh.points[static_cast<std::size_t>(i)] = {x[0], x[1], x[2]};
  }
  vtkDataArray* block = grid->GetCellData()->GetArray("block");
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    if (grid->GetCellType(c) != VTK_HEXAHEDRON) continue;
    grid->GetCellPoints(c, ids);
    std::array<int, 8> h{};
    for (vtkIdType k = 0; k < 8; ++k) h[static_cast<std::size_t>(k)] = static_cast<int>(ids->GetId(k));
    mesh.hexes.push_back(h);
    mesh.block.push_back(block ? static_cast<int>(block->GetTuple1(c)) : 0);
  }
  if (mesh.hexes.empty()) throw InputError("figures: " + file.string() + " has no hexahedra");
  if (displacement) {
    vtkDataArray* u = grid->GetPointData()->GetArray("displacement");
    if (!u || u->GetNumberOfComponents() != 3) throw InputError("figures: " + file.string() + " has no displacement");
    displacement->resize(mesh.points.size());
    for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i) {
      const double* d = u->GetTuple3(i);
      (*displacement)[static_cast<std::size_t>(i)] = {d[0], d[1], d[2]};
    }
  }
  return mesh;
}

// The blade alone (block 0) when the mesh also holds fluid blocks; the fluid hides the blade in 3-D.
r::HexMesh blade_only(const r::HexMesh& mesh) {
  if (std::all_of(mesh.block.begin(), mesh.block.end(), [](int b) { return b == 0; })) return mesh;
  r::HexMesh out;
  std::vector<int> map(mesh.points.size(), -1);
  for (std::size_t e = 0; e < mesh.hexes.size(); ++e) {
    if (mesh.block[e] != 0) continue;
    std::array<int, 8> h{};
    for (std::size_t k = 0; k < 8; ++k) {
      const auto old = static_cast<std::size_t>(mesh.hexes[e][k]);
      if (map[old] < 0) {
        map[old] = static_cast<int>(out.points.size());
        out.points.push_back(mesh.points[old]);
      }
      h[k] = map[old];
    }
    out.hexes.push_back(h);
    out.block.push_back(0);
  }
  return out;
}

// Fig. 2 needs a blade in the mesh and Fig. 2b a displacement field: a gas-only passage run gets Fig. 3 alone.
void draw_mesh_set(Writer& w, const Run& run, const FigureOptions& o) {
  const r::HexMesh mesh = read_vtu_mesh(run.dir / "mesh.vtu");
  // Fig. 3: the section of the mesh on the tip cylinder, blocks in the given colours.
  const auto tip_section_figure = [&](const std::string& title, const std::vector<r::Rgba>& colors) {
    w.figure("fig03_tip_section.png", title + " (cf. Fig. 3)", run.case_hash, [&] {
      const r::SectionView sec = r::tip_section(mesh, 100.0, colors, 2);
      r::PlotSpec p = w.plot();
      p.title = title;
      p.x.label = sec.x_name + " [cm]";
      p.y.label = sec.y_name + " [cm]";
      p.polygons = sec.polygons;
      p.equal_aspect = true;
      p.grid = false;
      return r::render_plot(p).image;
    });
  };
  if (run.gas_only && !run.mesh_has_blade) {
    tip_section_figure("Finite element mesh of the air at the blade tip", {{205, 228, 245, 255}, {176, 184, 196, 255}});
    return;
  }
  const r::HexMesh blade = blade_only(mesh);
  const std::string counts = std::to_string(blade.hexes.size()) + " hexahedra, " + std::to_string(blade.points.size()) +
                             " nodes (" + run.name + ")";
  w.figure("fig02_blade_mesh.png", "Rotor blade finite element mesh (cf. Fig. 2)", run.case_hash, [&] {
    r::MeshViewSpec v;
    v.width = o.width;
    v.height = o.height;
    v.title = "Rotor blade finite element mesh";
    v.caption = counts;
    return r::render_mesh(blade, v);
  });
  tip_section_figure("Finite element mesh at the blade tip", {{176, 184, 196, 255}, {205, 228, 245, 255}});
  // The last field dump, coloured by displacement magnitude (the mode shape of a free vibration).
  if (const fs::path fields = run.dir / "fields"; !run.gas_only && fs::is_directory(fields)) {
    std::vector<fs::path> steps;
    for (const auto& e : fs::directory_iterator(fields))
      if (e.path().extension() == ".vtu") steps.push_back(e.path());
    std::sort(steps.begin(), steps.end());
    if (!steps.empty()) {
      w.figure("fig02b_displacement.png", "Blade coloured by displacement magnitude, " + steps.back().filename().string(),
               run.case_hash, [&] {
                 std::vector<std::array<double, 3>> u;
                 const r::HexMesh m = read_vtu_mesh(steps.back(), &u);
                 r::MeshViewSpec v;
                 v.width = o.width;
                 v.height = o.height;
                 v.title = "Displacement magnitude, " + steps.back().stem().string();
                 v.caption = counts;
                 v.field_label = "|u| [µm]";
                 for (const auto& d : u) v.point_field.push_back(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) * 1e6);
                 return r::render_mesh(m, v);
               });
    }
  }
}

}  // namespace

std::vector<FigureRecord> write_figures(const std::vector<fs::path>& runs, const fs::path& out_dir,
                                        const FigureOptions& options) {
  if (runs.empty()) throw InputError("figures: no run directories given");
  if (options.width < 64 || options.height < 64) throw InputError("figures: size must be at least 64x64 px");
  std::vector<Run> loaded;
  std::optional<Series> baseline;
  if (!options.baseline.empty()) baseline = read_series(options.baseline);
  for (std::size_t i = 0; i < runs.size(); ++i)
    loaded.push_back(load_run(runs[i], i, options, baseline ? &*baseline : nullptr));
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir))
    throw InputError("figures: cannot create output directory " + out_dir.string() + (ec ? ": " + ec.message() : ""));

  Writer w(out_dir, options);
  const Units u = units_of(options.column);
  const AnalysisOptions aopt = analysis_options(options);

  // Figs. 2-3: the first run with a mesh.
  // (a gas-only flow run's box of air is no blade; a passage run's air has the blade's hole at the tip)
  for (const Run& run : loaded)
    if (run.has_mesh && (!run.gas_only || run.flow_set == FlowSet::passage)) {
      draw_mesh_set(w, run, options);
      break;
    }

  std::vector<const Run*> vacuum, flow;
  for (const Run& run : loaded) {
    if (!run.series || run.gas_only) continue;
    (void)run.series->column(options.column);  // a missing column is an input error, named now
    (run.medium == Medium::flow ? flow : vacuum).push_back(&run);
  }

  // Figs. 4-5: vacuum runs grouped by impulse mode, overlaid by speed.
  std::map<std::string, std::vector<const Run*>> by_impulse;
  for (const Run* run : vacuum) by_impulse[run->impulse].push_back(run);
  const std::map<std::string, std::string> overlay_file{
      {"bending", "fig04_vacuum_bending.png"}, {"torsion", "fig05_vacuum_torsion.png"},
      {"both", "fig05b_vacuum_bending_torsion.png"}, {"", "fig04_vacuum_response.png"}};
  const std::map<std::string, std::string> overlay_ref{{"bending", " (cf. Fig. 4)"}, {"torsion", " (cf. Fig. 5)"},
                                                       {"both", " (cf. Figs. 4-5)"}, {"", " (cf. Figs. 4-5)"}};
  for (auto& [impulse, group] : by_impulse) {
    std::stable_sort(group.begin(), group.end(), [](const Run* a, const Run* b) { return a->rpm < b->rpm; });
    std::string speeds;
    for (const Run* run : group) speeds += (speeds.empty() ? "" : ", ") + rpm_text(run->rpm);
    const std::string caption = "Blade tip responses in a vacuum for " + impulse_text(impulse) + ": " + speeds +
                                overlay_ref.at(impulse);
    w.plot_figure(overlay_file.at(impulse), caption, group.front()->case_hash,
                  [&, g = group, imp = impulse] { return draw_speed_overlay(w, g, imp, u, options.column); });
  }

  // Fig. 6: PSD of the fastest vacuum torsion run (else both-impulse, else any).
  const Run* psd_run = nullptr;
  for (const char* want : {"torsion", "both", "bending", ""}) {
    for (const Run* run : vacuum)
      if (run->impulse == want && (!psd_run || run->rpm > psd_run->rpm)) psd_run = run;
    if (psd_run) break;
  }
  if (psd_run) {
    const std::string file = "fig06_psd_" + (psd_run->impulse.empty() ? std::string("run") : psd_run->impulse) + "_" +
                             std::to_string(std::llround(psd_run->rpm)) + "rpm.png";
    w.plot_figure(file, "Frequency response to " + impulse_text(psd_run->impulse) + " of the blade at " +
                            rpm_text(psd_run->rpm) + " in vacuum, peaks and filter cutoff (cf. Fig. 6)",
                  psd_run->case_hash, [&] {
                    const ModesReport rep = analyse_modes(*psd_run->series, aopt);
                    return draw_psd(w, *psd_run, rep, u);
                  });
  }

  // Figs. 7-13: each in-flow run paired with the vacuum run of the same impulse mode and speed (then the nearest
  // speed) and the same hourglass form (an assumed-strain flow run is not drawn against a viscous vacuum run). Pairs of
  // the same impulse after the first (e.g. the reduced hourglass damping case) get their own numbers.
  std::map<std::string, int> seen;
  for (const Run* fl : flow) {
    const Run* vac = nullptr;
    for (const Run* v : vacuum)
      if (v->impulse == fl->impulse && v->hourglass == fl->hourglass &&
          (!vac || std::abs(v->rpm - fl->rpm) < std::abs(vac->rpm - fl->rpm) ||
           (std::abs(v->rpm - fl->rpm) == std::abs(vac->rpm - fl->rpm) && std::isfinite(fl->hourglass_q) &&
            v->hourglass_q == fl->hourglass_q)))
        vac = v;
    if (!vac) {
      w.skip(fl->dir.string(), "no vacuum run with the " + impulse_text(fl->impulse) + " to pair with");
      continue;
    }
    const int repeat = seen[fl->impulse]++;
    const std::string imp = fl->impulse;
    int before_no = 0, after_no = 0;
    if (imp == "bending") { before_no = 7; after_no = 7; }  // the paper's Fig. 7 holds both; ours are two files
    else if (imp == "torsion") { before_no = 8; after_no = 9; }
    else { before_no = repeat == 0 ? 10 : 12; after_no = repeat == 0 ? 11 : 13; }
    const std::string suffix = repeat > 0 && imp != "both" ? "_" + std::to_string(repeat + 1) : "";
    const std::string tag = (imp.empty() ? std::string("impulse") : imp) + suffix;
    std::string extra;
    // Q_hg scales eq. (15) and the stiffness form; the assumed-strain element has no coefficient.
    if (fl->hourglass == "assumed_strain") extra = ", assumed-strain element";
    else if (std::isfinite(fl->hourglass_q)) extra = ", Q_hg = " + fmt("%.3g", fl->hourglass_q);
    if (fl->hourglass == "stiffness") extra += " (stiffness form)";
    if (fl->less_baseline) extra += ", in flow less the unimpulsed baseline";
    if (before_no) {
      const std::string cap = "Tip leading-edge displacement for " + impulse_text(imp) + extra +
                              " before filtering (cf. Fig. " + std::to_string(before_no) + ")";
      w.plot_figure(fmt("fig%02.0f_", before_no) + tag + "_before_filtering.png", cap, fl->case_hash,
                    [&] { return draw_pair_raw(w, *vac, *fl, u, options.column, cap.substr(0, cap.find(" (cf."))); });
    }
    std::optional<DampingReport> rep;
    const auto analysed = [&]() -> const DampingReport& {
      if (!rep) rep = analyse_damping(*vac->series, *fl->series, aopt);
      return *rep;
    };
    std::vector<std::size_t> shown;
    try {
      shown = modes_to_show(shown_names(analysed().modes, imp, options), imp);
    } catch (const AnalysisError& e) {
      w.skip(fmt("fig%02.0f_", after_no) + tag + ".png", e.what());
      continue;
    }
    for (std::size_t k : shown) {
      const DampingReport& d = analysed();
      const std::string mode = shown_names(d.modes, imp, options)[k];
      const bool single = shown.size() == 1 && (imp == "bending" || imp == "torsion");
      const std::string cap = "Tip LE displacement for " + impulse_text(imp) + extra + ", " + mode + " mode" +
                              (imp == "bending" ? "" : " after filtering") + ": ζ_a = " +
                              fmt("%.4g", d.modes[k].zeta_aero) + " (cf. Fig. " + std::to_string(after_no) + ")";
      const std::string file = fmt("fig%02.0f_", after_no) + tag + (single ? "" : "_" + mode) +
                               (imp == "bending" ? "_envelope_fit" : "_filtered") + ".png";
      w.plot_figure(file, cap, fl->case_hash,
                    [&] { return draw_pair_mode(w, *vac, *fl, d, k, u, cap.substr(0, cap.find(" (cf."))); });
    }
    if (analysed().interface_work.available) {
      const std::string cap = "Energy the air takes from the blade, " + impulse_text(imp) + extra +
                              ": interface work against the filtered modes' energy (third ζ_a estimate, beside " +
                              (before_no == after_no ? "Fig. " + std::to_string(after_no)
                                                     : "Figs. " + std::to_string(before_no) + "-" +
                                                           std::to_string(after_no)) + ")";
      w.plot_figure("fig_interface_work_" + tag + ".png", cap, fl->case_hash, [&] {
        return draw_interface_work(w, analysed(), "Energy taken by the air, " + impulse_text(imp) + extra);
      });
    }
  }

  // The gas-only flow runs: Sod, acoustic decay, passage flow.
  std::vector<FlowRun> gas;
  for (const Run& run : loaded)
    if (run.gas_only) gas.push_back({run.dir, run.name, run.case_hash, run.run_json, run.flow_set});
  if (!gas.empty()) draw_flow_figures(w, gas);

  std::vector<FigureRecord>& records = w.records();
  std::ostringstream index;  // written whole, checked, at the end (write_text_atomic)
  index << "# Figures\n\nDrawn by tamale-post " << tamale::kVersion << " from:\n\n";
  for (const Run& run : loaded) {
    if (run.gas_only)
      index << "- `" << run.dir.string() << "`: flow run, " << flow_set_name(run.flow_set) << ", " << rpm_text(run.rpm)
            << (run.has_mesh ? ", mesh" : "") << "\n";
    else
      index << "- `" << run.dir.string() << "`: " << (run.medium == Medium::flow ? "in flow" : "vacuum") << ", "
            << rpm_text(run.rpm) << ", " << impulse_text(run.impulse) << (run.has_mesh ? ", mesh" : "") << "\n";
  }
  index << "\n| file | figure | time [s] |\n|---|---|---|\n";
  for (const auto& rec : records) index << "| [" << rec.file << "](" << rec.file << ") | " << rec.caption << " | "
                                        << fmt("%.2f", rec.seconds) << " |\n";
  if (!w.skipped().empty()) {
    index << "\nNot drawn:\n\n";
    for (const auto& s : w.skipped()) index << "- " << s << "\n";
  }
  write_text_atomic(out_dir / "index.md", index.str());
  if (records.empty()) {
    std::string why;
    for (const auto& s : w.skipped()) why += "; " + s;
    throw AnalysisError("figures: nothing could be drawn" + why);
  }
  return records;
}

}  // namespace tamale::post
