// The figure sets of tamale-post figures: Figs. 2-3 (mesh), 4-6 (vacuum tip responses and PSD) and 7-13 (modal
// responses before/after filtering with fitted envelopes) of Gottfried & Fleeter, drawn from run directories.
// The analysis comes from post/ (spectrum, mode_filter, extrema, envelope_fit); this file only chooses and draws.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace tamale::post {

/// What to draw and how large.
struct FigureOptions {
  int width = 1600;                      ///< image width  [px]
  int height = 1000;                     ///< image height [px]
  std::string column = "tip_le_normal";  ///< history.csv column analysed as the tip response
  std::vector<std::string> names;        ///< display names of the runs (legend); empty = derived from run.json/dir name
};

/// One drawn figure.
struct FigureRecord {
  std::string file;     ///< PNG file name, relative to out_dir
  std::string caption;  ///< one-line caption, as listed in index.md
  double seconds = 0;   ///< wall time to analyse and draw it [s]
};

/// Draws the figure set for the runs into out_dir and writes out_dir/index.md listing them.
std::vector<FigureRecord> write_figures(const std::vector<std::filesystem::path>& runs,
                                        const std::filesystem::path& out_dir, const FigureOptions& options);

}  // namespace tamale::post
