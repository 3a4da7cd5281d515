// The figure sets of gas (flow) runs in tamale-post figures: run directories whose run.json says "kind": "flow" and
// that carry no blade response. Which set a run gets is read from its resolved parameters (run.json "parameters"):
//   Sod shock tube   initial.kind = "riemann", line.csv   density, velocity, pressure against the exact solution
//   acoustic decay   boundary.inflow.perturbation > 0, line.csv   p' along the duct and its amplitude decay (paper p. 5)
//   passage          fluid.mesh.kind = "passage"   relative-Mach contours at mid and tip span, blade surface
//                                                  pressure, convergence of mass flow and total-pressure ratio
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tamale::post {

class FigureWriter;

/// Which figure set a flow run gets.
enum class FlowSet { sod, acoustic, passage, other };

/// One flow run directory as the flow figures need it.
struct FlowRun {
  std::filesystem::path dir;
  std::string name;            ///< legend name
  std::string case_hash;       ///< SHA-256 of the case file (PNG metadata)
  nlohmann::json run_json;     ///< the whole run.json
  FlowSet set = FlowSet::other;
};

/// The set of a flow run from run.json (see the file comment); `dir` is where line.csv is looked for.
FlowSet flow_set_of(const nlohmann::json& run_json, const std::filesystem::path& dir);

/// "Sod shock tube", "acoustic decay", "passage flow", "flow".
std::string flow_set_name(FlowSet set);

/// Draws every flow set the runs call for, several runs of one set on the same figures (passage contours and
/// surface pressure from the first passage run). Figures that cannot be drawn are listed by the writer with the reason.
void draw_flow_figures(FigureWriter& w, const std::vector<FlowRun>& runs);

}  // namespace tamale::post
