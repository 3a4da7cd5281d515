// tamale-post compare: B against A (the reference). History columns are compared relative to the column's largest
// |value| rather than pointwise, because a pointwise relative test fails at every zero crossing of an oscillation;
// `step` and `dt` are bookkeeping of the time integrator, not results, and are skipped.
#include "post/compare.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "post/error.hpp"
#include "post/interface_work.hpp"

namespace tamale::post {

bool CompareReport::ok() const {
  return problems.empty() && std::all_of(checked.begin(), checked.end(), [](const auto& d) { return d.ok(); });
}

namespace {

// The blade's energy columns of a vacuum history and their names in a flow history (whose energy_kinetic,
// energy_internal and energy_total are the air's).
constexpr std::pair<const char*, const char*> kBladeColumns[] = {{"energy_kinetic", "energy_solid_kinetic"},
                                                                 {"energy_strain", "energy_solid_strain"},
                                                                 {"energy_internal", "energy_solid_internal"},
                                                                 {"work_hourglass", "work_solid_hourglass"}};

// The column of B that holds what `name` holds in A: the same name, except between a vacuum and a flow history,
// where the blade's energies are renamed and the air's have no counterpart ("").
std::string counterpart(const std::string& name, bool a_flow, bool b_flow) {
  if (a_flow == b_flow) return name;
  for (const auto& [vacuum_name, flow_name] : kBladeColumns) {
    if (!a_flow && name == vacuum_name) return flow_name;
    if (a_flow && name == flow_name) return vacuum_name;
  }
  if (a_flow && (name == "energy_kinetic" || name == "energy_internal" || name == "energy_total")) return "";
  return name;
}

void compare_histories(const Series& a, const Series& b, const CompareOptions& o, CompareReport& r) {
  const bool a_flow = is_flow_history(a), b_flow = is_flow_history(b);
  if (a_flow != b_flow)
    r.notes.push_back(std::string("A is a ") + (a_flow ? "flow" : "vacuum") + " history, B a " +
                      (b_flow ? "flow" : "vacuum") + " one: the blade's energies are compared under their names in each "
                      "(energy_kinetic <-> energy_solid_kinetic, ...), the air's energies are not compared");
  // Aligned: the same uniform grid from the same t0 (B may be shorter), so row i of A is row i of B.
  const bool aligned = std::abs(a.dt - b.dt) <= 1e-9 * a.dt && std::abs(a.t.front() - b.t.front()) <= 1e-9 * a.dt;
  std::vector<std::size_t> rows;  // rows of A inside B's time span (and before t_end, if set)
  std::vector<double> at;
  const bool limited = o.t_end > 0;
  if (limited && b.t.back() < o.t_end - 1e-9 * a.dt)
    r.problems.push_back("B ends at " + std::to_string(b.t.back()) + " s, before the compared span's end " +
                         std::to_string(o.t_end) + " s");
  if (limited && a.t.back() < o.t_end - 1e-9 * a.dt)
    r.problems.push_back("A ends at " + std::to_string(a.t.back()) + " s, before the compared span's end " +
                         std::to_string(o.t_end) + " s");
  std::size_t wanted = 0;  // rows of A in the compared span
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (limited && a.t[i] > o.t_end + 1e-9 * a.dt) continue;
    ++wanted;
    if (aligned ? i < b.size() : a.t[i] >= b.t.front() && a.t[i] <= b.t.back()) {
      rows.push_back(i);
      at.push_back(a.t[i]);
    }
  }
  if (limited)
    r.notes.push_back("histories compared over t <= " + std::to_string(o.t_end) + " s (" + std::to_string(rows.size()) +
                      " samples of A)");
  if (!aligned)
    r.notes.push_back("time grids differ (A: " + std::to_string(a.size()) + " samples, dt " + std::to_string(a.dt) +
                      " s; B: " + std::to_string(b.size()) + " samples, dt " + std::to_string(b.dt) +
                      " s): B interpolated onto A's t over their overlap");
  if (at.size() < wanted * 9 / 10)
    r.problems.push_back("B covers only " + std::to_string(at.size()) + " of A's " + std::to_string(wanted) +
                         " samples" + (limited ? "" : " (set a span with --t-end to compare a shorter run)"));
  if (at.size() < 2) return;
  for (std::size_t k = 0; k < a.names.size(); ++k) {
    const auto& a_name = a.names[k];
    if (a_name == "step" || a_name == "dt") continue;
    const std::string name = counterpart(a_name, a_flow, b_flow);
    if (name.empty()) {
      r.notes.push_back("column '" + a_name + "' of A is the air's: not compared with the vacuum run B");
      continue;
    }
    if (!b.has_column(name)) {
      if (a_flow != b_flow)  // a flow run's air and interface columns have no vacuum counterpart
        r.notes.push_back("column '" + a_name + "' only in A (" + (a_flow ? "flow" : "vacuum") + " history)");
      else
        r.problems.push_back("column '" + name + "' missing in B");
      continue;
    }
    const auto& xa = a.columns[k];
    const auto xb = aligned ? b.column(name) : spline_resample(b.t, b.column(name), at);
    double scale = 0, worst = 0, worst_a = 0, worst_b = 0;
    for (std::size_t j = 0; j < rows.size(); ++j) {
      const double va = xa[rows[j]], vb = xb[aligned ? rows[j] : j];
      scale = std::max(scale, std::abs(va));
      if (std::abs(va - vb) >= worst) {
        worst = std::abs(va - vb);
        worst_a = va;
        worst_b = vb;
      }
    }
    r.checked.push_back({"history " + (name == a_name ? name : a_name + " / B's " + name) +
                             " (largest difference over t)",
                         worst_a, worst_b, worst, o.atol + o.rtol * scale});
  }
  for (const auto& name : b.names) {
    const std::string in_a = counterpart(name, b_flow, a_flow);
    if ((in_a.empty() || !a.has_column(in_a)) && name != "step" && name != "dt")
      r.notes.push_back("column '" + name + "' only in B");
  }
}

void compare_modes(const Series& a, const Series& b, const CompareOptions& o, CompareReport& r) {
  std::optional<ModesReport> ma, mb;
  std::string error_a, error_b;
  try {
    ma = analyse_modes(a, o.analysis);
  } catch (const AnalysisError& e) {
    error_a = e.what();
  }
  try {
    mb = analyse_modes(b, o.analysis);
  } catch (const AnalysisError& e) {
    error_b = e.what();
  }
  if (!ma && !mb) {
    r.notes.push_back("no modal analysis on either run (" + error_a + ")");
    return;
  }
  if (!ma || !mb) {
    r.problems.push_back("modal analysis failed on " + std::string(ma ? "B: " + error_b : "A: " + error_a));
    return;
  }
  if (ma->modes.size() != mb->modes.size())
    r.problems.push_back("A has " + std::to_string(ma->modes.size()) + " modes, B has " +
                         std::to_string(mb->modes.size()));
  const std::size_t n = std::min(ma->modes.size(), mb->modes.size());
  for (std::size_t m = 0; m < n; ++m) {
    const auto& x = ma->modes[m];
    const auto& y = mb->modes[m];
    const auto add = [&](const std::string& what, double va, double vb) {
      // An estimate that failed (NaN) in both runs agrees; in one run only, that is a difference.
      if (std::isnan(va) && std::isnan(vb)) {
        r.notes.push_back(x.name + " " + what + ": not estimable in either run");
        return;
      }
      if (std::isnan(va) != std::isnan(vb)) {
        r.problems.push_back(x.name + " " + what + " not estimable in " + (std::isnan(va) ? "A" : "B") + " only");
        return;
      }
      r.checked.push_back({x.name + " " + what, va, vb, std::abs(va - vb), o.atol + o.rtol * std::abs(va)});
    };
    add("frequency [Hz]", x.frequency.frequency_hz, y.frequency.frequency_hz);
    add("zeta (envelope)", x.fit.zeta, y.fit.zeta);
    add("zeta (matrix pencil)", x.alt.zeta, y.alt.zeta);
    add("amplitude", x.fit.amplitude, y.fit.amplitude);
  }
}

}  // namespace

CompareReport compare_runs(const Series& a, const Series& b, const CompareOptions& options) {
  CompareReport r;
  r.a = a.source.string();
  r.b = b.source.string();
  if (options.histories) compare_histories(a, b, options, r);
  if (options.modes) compare_modes(a, b, options, r);
  return r;
}

}  // namespace tamale::post
