// The figure sets of tamale-post figures: Figs. 2-3 (mesh), 4-6 (vacuum tip responses and PSD) and 7-13 (modal
// responses before/after filtering with fitted envelopes) of Gottfried & Fleeter, drawn from run directories.
// The analysis comes from post/ (spectrum, mode_filter, extrema, envelope_fit); this file only chooses and draws.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "post/damping.hpp"

namespace tamale::post {

/// What to draw and how large.
struct FigureOptions {
  int width = 1600;                      ///< image width  [px]
  int height = 1000;                     ///< image height [px]
  std::string column = "tip_le_normal";  ///< history.csv column analysed as the tip response
  std::vector<std::string> names;        ///< display names of the runs (legend); empty = derived from run.json/dir name
  /// How every per-mode fit the figures draw finds and fits the modes (Fig. 6's peaks, Figs. 7-13, the
  /// interface-work figure): the options of tamale-post damping (mode names, max_modes, windows, peak tests, the
  /// interface-work energy), so a figure's ζ equals the damping table's for the same options. Its column is replaced
  /// by `column` above. Without names the modes are fitted as bending, torsion in frequency order and shown under
  /// names chosen from the impulse (a torsion run's one mode is "torsion"); with names, under those names.
  AnalysisOptions analysis;
  /// An in-flow run without impulse from the flow runs' relaxed state (tamale-post damping --baseline): when set,
  /// every impulsed flow run's history is taken less it (post/baseline.hpp), so the pairs show the free decay.
  std::filesystem::path baseline;
};

/// One drawn figure.
struct FigureRecord {
  std::string file;     ///< PNG file name, relative to out_dir
  std::string caption;  ///< one-line caption, as listed in index.md
  double seconds = 0;   ///< wall time to analyse and draw it [s]
  /// A plot's legend entries and annotations as drawn, in drawing order (e.g. "fit ... bending ζ_a = 0.0101"); empty
  /// for mesh views and the gas-only flow figures.
  std::vector<std::string> labels;
};

/// Draws the figure set for the runs into out_dir and writes out_dir/index.md listing them.
std::vector<FigureRecord> write_figures(const std::vector<std::filesystem::path>& runs,
                                        const std::filesystem::path& out_dir, const FigureOptions& options);

}  // namespace tamale::post
