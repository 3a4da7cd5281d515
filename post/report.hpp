// Markdown tables (stdout) and JSON (--json) for tamale-post. The JSON keys listed in post/README.md are a
// contract: keep them, add freely.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "post/compare.hpp"
#include "post/damping.hpp"

namespace tamale::post {

/// Per-mode table of one run (frequency, std, zeta both ways, windows, extrema) and its warnings.
std::string modes_markdown(const ModesReport& report);
/// The paper's Table 2 layout: one row per run (labelled by its rpm metadata, else its file), per mode frequency
/// and standard deviation.
std::string table2_markdown(const std::vector<ModesReport>& reports);
/// The paper's Table 4 layout: rows A, interval, zeta_v, zeta_tot, zeta_a (plus tau and the pencil estimate),
/// one column per mode.
std::string table4_markdown(const DampingReport& report);
std::string compare_markdown(const CompareReport& report);

nlohmann::json mode_json(const ModeResult& mode);
/// {"source", "column", "resampled", "dt_s", "modes": [...], "warnings"}.
nlohmann::json modes_json(const ModesReport& report);
/// {"vacuum", "flow", "modes": [...]} with the damping keys of post/README.md.
nlohmann::json damping_json(const DampingReport& report);
nlohmann::json compare_json(const CompareReport& report);

}  // namespace tamale::post
