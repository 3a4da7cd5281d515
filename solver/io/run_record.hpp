// run.json: what every run directory records about where it came from and how it went (docs/run-directory.md).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

/// Where a run came from.
struct RunProvenance {
  std::string case_file, case_sha256;
  std::vector<std::string> overrides;
  nlohmann::json parameters;  ///< every resolved key
};

/// The fields every run.json starts with: version, status "running", case file and hash, overrides, all resolved
/// parameters, threads, mesh sizes and blocks. Drivers add their own fields.
nlohmann::json run_record_header(const RunProvenance& provenance, const HexMesh& mesh);

/// How a run ended; write_run_record fills these into the record and writes DIR/run.json atomically.
struct RunOutcome {
  std::string status, error;
  double wall_s = 0, dt_min_s = 0, dt_max_s = 0;
  long steps = 0;
};
void write_run_record(const std::filesystem::path& dir, nlohmann::json& record, const RunOutcome& outcome);

}  // namespace tamale
