// What every figure set of tamale-post figures shares (internal to post/figures.cpp and post/flow_figures.cpp): the
// writer that renders, writes the PNG atomically with its caption and case hash, times it and records it for
// index.md (an analysis that fails becomes a "Not drawn" line), and printf-style number formatting for captions.
#pragma once

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "post/error.hpp"
#include "post/figures.hpp"
#include "render/plot.hpp"
#include "render/png.hpp"
#include "tamale_version.hpp"

namespace tamale::post {

class FigureWriter {
 public:
  FigureWriter(std::filesystem::path dir, const FigureOptions& o) : dir_(std::move(dir)), options_(o) {}

  /// Runs draw() (which renders the image), writes it as PNG and records it; analysis errors become skips.
  void figure(const std::string& file, const std::string& caption, const std::string& case_hash,
              const std::function<render::Image()>& draw) {
    record(file, caption, case_hash, [&] { return std::pair{draw(), std::vector<std::string>{}}; });
  }
  /// figure() for a plot: renders the spec draw() returns and records its legend entries and annotations as the
  /// figure's labels (FigureRecord::labels).
  void plot_figure(const std::string& file, const std::string& caption, const std::string& case_hash,
                   const std::function<render::PlotSpec()>& draw) {
    record(file, caption, case_hash, [&] {
      const render::PlotSpec spec = draw();
      std::vector<std::string> labels;
      for (const auto& s : spec.series)
        if (!s.label.empty()) labels.push_back(s.label);
      for (const auto& a : spec.annotations) labels.push_back(a.text);
      return std::pair{render::render_plot(spec).image, std::move(labels)};
    });
  }
  /// Lists a figure that could not be drawn, with the reason, in index.md.
  void skip(const std::string& file, const std::string& why) { skipped_.push_back(file + ": " + why); }
  /// A note for index.md that is not about one figure (e.g. what was measured and how).
  void note(const std::string& text) { notes_.push_back(text); }
  render::PlotSpec plot() const {
    render::PlotSpec p;
    p.width = options_.width;
    p.height = options_.height;
    return p;
  }
  const FigureOptions& options() const { return options_; }
  std::vector<FigureRecord>& records() { return records_; }
  const std::vector<std::string>& skipped() const { return skipped_; }
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  void record(const std::string& file, const std::string& caption, const std::string& case_hash,
              const std::function<std::pair<render::Image, std::vector<std::string>>()>& draw) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      auto [img, labels] = draw();
      render::write_png(img, dir_ / file, {caption, std::string("tamale-post ") + tamale::kVersion, case_hash});
      records_.push_back({file, caption, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                          std::move(labels)});
    } catch (const AnalysisError& e) {
      skipped_.push_back(file + ": " + e.what());
    }
  }

  std::filesystem::path dir_;
  const FigureOptions& options_;
  std::vector<FigureRecord> records_;
  std::vector<std::string> skipped_, notes_;
};

/// printf of one number, for captions and labels.
inline std::string fmt(const char* f, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace tamale::post
