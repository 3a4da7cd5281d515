// The figure sets of tamale-post figures (see figures.hpp). Early version: writes index.md only, so that
// the CLI links while render/ lands.
#include "post/figures.hpp"

#include <fstream>
#include <stdexcept>

namespace tamale::post {

std::vector<FigureRecord> write_figures(const std::vector<std::filesystem::path>& runs,
                                        const std::filesystem::path& out_dir, const FigureOptions& options) {
  (void)options;
  if (runs.empty()) throw std::invalid_argument("write_figures: no run directories given");
  std::filesystem::create_directories(out_dir);
  std::ofstream index(out_dir / "index.md");
  if (!index) throw std::runtime_error("write_figures: cannot write " + (out_dir / "index.md").string());
  index << "# Figures\n\n(no figures drawn yet)\n";
  return {};
}

}  // namespace tamale::post
