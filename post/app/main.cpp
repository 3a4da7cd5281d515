// tamale-post: modal frequencies and damping from run histories (Gottfried & Fleeter pp. 7-9), run comparison and
// the figure set. The only place that chooses exit codes: 0 ok, 1 analysis failed or runs differ, 2 usage/bad input.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "post/baseline.hpp"
#include "post/compare.hpp"
#include "post/damping.hpp"
#include "post/error.hpp"
#include "post/report.hpp"
#include "post/series.hpp"
#include "post/text_file.hpp"
#ifdef TAMALE_HAVE_FIGURES
#include "post/figures.hpp"
#endif

namespace {

using namespace tamale::post;

// "NAME=T0:T1" (NAME a mode name or 1-based index, times in seconds).
std::map<std::string, Window> parse_windows(const std::vector<std::string>& specs, const std::string& option) {
  std::map<std::string, Window> out;
  for (const auto& spec : specs) {
    const auto eq = spec.find('='), colon = spec.find(':', eq == std::string::npos ? 0 : eq);
    try {
      if (eq == std::string::npos || eq == 0 || colon == std::string::npos) throw std::invalid_argument("form");
      std::size_t used0 = 0, used1 = 0;
      const std::string a = spec.substr(eq + 1, colon - eq - 1), b = spec.substr(colon + 1);
      const Window w{std::stod(a, &used0), std::stod(b, &used1)};
      if (used0 != a.size() || used1 != b.size() || !(w.begin < w.end)) throw std::invalid_argument("values");
      out[spec.substr(0, eq)] = w;
    } catch (const std::exception&) {
      throw InputError(option + " '" + spec + "': expected MODE=T0:T1 with T0 < T1 in seconds");
    }
  }
  return out;
}

std::vector<std::string> split_names(const std::string& list) {
  std::vector<std::string> names;
  std::string item;
  std::istringstream in(list);
  while (std::getline(in, item, ','))
    if (!item.empty()) names.push_back(item);
  return names;
}

void write_json(const nlohmann::json& j, const std::string& file) {
  if (file.empty()) return;
  if (file == "-") {
    std::cout << j.dump(2) << "\n";
    return;
  }
  write_text_atomic(file, j.dump(2) + "\n");
}

// The options that choose and fit the modes (spectral peaks, mode names, windows, the interface-work energy): one
// definition for modes, damping and figures, so that a figure's per-mode fit is the damping table's for the same
// options. The mode names are given by `names_flags` (damping and modes: --names or --mode-names; figures, whose
// --names names the runs: --mode-names).
struct ModeSelectionArgs {
  std::string names;
  std::vector<std::string> windows, frequency_windows;
  std::string iw_energy = "kinetic";
  PeakOptions peaks;
  std::size_t flow_extra_modes = 0;

  void add_to(CLI::App* app, const std::string& names_flags) {
    app->add_option(names_flags, names, "labels of the modes in frequency order, e.g. bending,torsion");
    app->add_option("--window", windows,
                    "damping-fit window MODE=T0:T1 [s] (MODE: name or 1-based index; default: paper p. 8-9)");
    app->add_option("--freq-window", frequency_windows, "natural-frequency window MODE=T0:T1 [s] (default: paper p. 8)");
    app->add_option("--fmin", peaks.min_frequency_hz, "ignore spectral peaks below HZ (always: below 3/T)")
        ->check(CLI::NonNegativeNumber);
    app->add_option("--fmax", peaks.max_frequency_hz, "ignore spectral peaks above HZ (0: Nyquist)")
        ->check(CLI::NonNegativeNumber);
    app->add_option("--max-modes", peaks.max_modes,
                    "analyse only the N lowest significant modes (0: all); a failure on any of them is an error")
        ->check(CLI::NonNegativeNumber);
    app->add_option("--iw-energy", iw_energy,
                    "the vibration energy the interface-work estimate fits the modes to: 'kinetic' (2 x kinetic) or "
                    "'kinetic+strain' (less the first sample)")
        ->capture_default_str()
        ->check(CLI::IsMember({"kinetic", "kinetic+strain"}));
    app->add_option("--min-peak", peaks.min_relative_to_strongest,
                    "significance: a peak's PSD relative to the strongest peak (0 keeps every peak)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1.0));
  }
  /// The commands with a vacuum and a flow run (damping, figures).
  void add_flow_options_to(CLI::App* app) {
    app->add_option("--flow-extra-modes", flow_extra_modes,
                    "the flow run keeps up to N spectral peaks more than --max-modes, and each vacuum mode takes the "
                    "flow peak nearest its frequency in its band (for a flow run less a --baseline whose residual "
                    "forcing puts a stronger peak beside a weak mode)")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
  }
  /// Sets the mode-selection part of `o` (its column and everything else are left as they are).
  void apply_to(AnalysisOptions& o) const {
    o.names = split_names(names);
    o.fit_windows = parse_windows(windows, "--window");
    o.frequency_windows = parse_windows(frequency_windows, "--freq-window");
    if (peaks.max_frequency_hz > 0 && peaks.max_frequency_hz <= peaks.min_frequency_hz)
      throw InputError("--fmax " + std::to_string(peaks.max_frequency_hz) + " must exceed --fmin " +
                       std::to_string(peaks.min_frequency_hz));
    o.peaks = peaks;
    o.flow_extra_modes = flow_extra_modes;
    o.interface_work.energy =
        iw_energy == "kinetic+strain" ? VibrationEnergy::kinetic_plus_strain : VibrationEnergy::twice_kinetic;
  }
};

struct AnalysisArgs {
  std::string column = "tip_le_normal";
  std::string json;
  ModeSelectionArgs selection;

  void add_to(CLI::App* app) {
    app->add_option("--column", column, "history column analysed")->capture_default_str();
    selection.add_to(app, "--names,--mode-names");
    app->add_option("--json", json, "also write the results as JSON to FILE ('-' for stdout only)");
  }
  [[nodiscard]] AnalysisOptions options() const {
    AnalysisOptions o;
    o.column = column;
    selection.apply_to(o);
    return o;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tamale-post: modal frequencies and aerodynamic damping from tamale run histories"};
  app.require_subcommand(1);

  auto* modes = app.add_subcommand("modes", "modes of each run: frequency (Table 2) and damping by both estimators");
  std::vector<std::string> mode_runs;
  modes->add_option("RUN", mode_runs, "run directories or history CSV files")->required();
  AnalysisArgs mode_args;
  mode_args.add_to(modes);

  auto* damping = app.add_subcommand("damping", "two-pass vacuum/in-flow damping of every mode (Table 4)");
  std::string vacuum, flow;
  damping->add_option("--vacuum", vacuum, "run in vacuum (directory or CSV)")->required();
  damping->add_option("--flow", flow, "run in flow (directory or CSV)")->required();
  std::string baseline;
  damping->add_option("--baseline", baseline,
                      "in-flow run without impulse (impulse.mode=none) from the flow run's relaxed state: its blade "
                      "displacements are subtracted from the flow run's, leaving the impulse's free decay (the passage "
                      "forces the blade by itself); no interface-work estimate then");
  AnalysisArgs damping_args;
  damping_args.add_to(damping);
  damping_args.selection.add_flow_options_to(damping);

  auto* compare = app.add_subcommand("compare", "compare run B against reference A; exit 1 when they differ");
  std::string run_a, run_b, compare_json_file, compare_column = "tip_le_normal";
  CompareOptions compare_options;
  compare->add_option("A", run_a, "reference run directory or CSV")->required();
  compare->add_option("B", run_b, "run directory or CSV to check")->required();
  compare->add_option("--rtol", compare_options.rtol, "relative tolerance")->capture_default_str();
  compare->add_option("--atol", compare_options.atol, "absolute tolerance")->capture_default_str();
  compare->add_option("--column", compare_column, "column for the modal comparison")->capture_default_str();
  compare->add_option("--json", compare_json_file, "also write the comparison as JSON to FILE");
  compare->add_option("--t-end", compare_options.t_end,
                      "compare histories over t <= T [s] only (both runs must reach T); e.g. a short fresh run "
                      "against a longer reference")
      ->check(CLI::PositiveNumber);
  bool history_only = false;
  compare->add_flag("--history-only", history_only, "skip the modal comparison (needs whole records)");

#ifdef TAMALE_HAVE_FIGURES
  auto* figures = app.add_subcommand("figures", "draw the paper's figure set for the runs into DIR");
  std::vector<std::string> figure_runs;
  std::string figure_dir, figure_names;
  FigureOptions figure_options;
  figures->add_option("RUN", figure_runs, "run directories")->required();
  figures->add_option("-o,--output", figure_dir, "output directory")->required();
  figures->add_option("--width", figure_options.width, "image width [px]")->capture_default_str();
  figures->add_option("--height", figure_options.height, "image height [px]")->capture_default_str();
  figures->add_option("--column", figure_options.column, "history column")->capture_default_str();
  figures->add_option("--names", figure_names, "legend names of the runs, comma separated");
  figures->add_option("--baseline", figure_options.baseline,
                      "in-flow run without impulse from the flow runs' relaxed state: the pairs show each impulsed "
                      "flow run less it (as damping --baseline)");
  ModeSelectionArgs figure_modes;  // the per-mode fits of Figs. 6-13 and fig_interface_work, as damping's
  figure_modes.add_to(figures, "--mode-names");
  figure_modes.add_flow_options_to(figures);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    if (modes->parsed()) {
      const auto options = mode_args.options();
      std::vector<ModesReport> reports;
      for (const auto& run : mode_runs) reports.push_back(analyse_modes(read_series(run), options));
      const bool json_only = mode_args.json == "-";
      if (!json_only) {
        for (const auto& r : reports) std::cout << modes_markdown(r) << "\n";
        std::cout << table2_markdown(reports);
      }
      if (reports.size() == 1) {
        write_json(modes_json(reports.front()), mode_args.json);
      } else {
        nlohmann::json runs = nlohmann::json::array();
        for (const auto& r : reports) runs.push_back(modes_json(r));
        write_json({{"runs", runs}, {"modes", runs.front()["modes"]}}, mode_args.json);
      }
    } else if (damping->parsed()) {
      const Series flow_series =
          baseline.empty() ? read_series(flow) : subtract_baseline(read_series(flow), read_series(baseline));
      const auto report = analyse_damping(read_series(vacuum), flow_series, damping_args.options());
      if (damping_args.json != "-") std::cout << table4_markdown(report);
      write_json(damping_json(report), damping_args.json);
    } else if (compare->parsed()) {
      compare_options.analysis.column = compare_column;
      compare_options.modes = !history_only;
      // A history comparison needs two samples; only the modal comparison needs a record long enough for a spectrum.
      const std::size_t min_samples = history_only ? 2 : 64;
      const auto report = compare_runs(read_series(run_a, min_samples), read_series(run_b, min_samples), compare_options);
      std::cout << compare_markdown(report);
      write_json(compare_json(report), compare_json_file);
      return report.ok() ? 0 : 1;
    }
#ifdef TAMALE_HAVE_FIGURES
    else if (figures->parsed()) {
      figure_options.names = split_names(figure_names);
      figure_modes.apply_to(figure_options.analysis);
      std::vector<std::filesystem::path> runs(figure_runs.begin(), figure_runs.end());
      for (const auto& f : write_figures(runs, figure_dir, figure_options))
        std::cout << f.file << "  " << f.caption << " (" << f.seconds << " s)\n";
    }
#endif
  } catch (const InputError& e) {
    std::cerr << "tamale-post: " << e.what() << "\n";
    return 2;
  } catch (const AnalysisError& e) {
    std::cerr << "tamale-post: analysis failed: " << e.what() << "\n";
    return 1;
  } catch (const OutputError& e) {
    std::cerr << "tamale-post: cannot write: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "tamale-post: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
