// run.json header and atomic write.
#include "solver/io/run_record.hpp"

#include <omp.h>

#include <cmath>

#include "solver/io/atomic_file.hpp"
#include "solver/lagrange/simd_dispatch.hpp"
#include "tamale_version.hpp"

namespace tamale {

nlohmann::json run_record_header(const RunProvenance& p, const HexMesh& mesh) {
  return {{"version", kVersion},
          {"status", "running"},
          {"case_file", p.case_file},
          {"case_sha256", p.case_sha256},
          {"overrides", p.overrides},
          {"parameters", p.parameters},
          {"threads", omp_get_max_threads()},
          {"simd", simd_isa_name(active_simd_isa())},  // the element kernels' instruction set (same bits on each)
          {"mesh", {{"nodes", mesh.num_nodes()}, {"elements", mesh.num_elements()}, {"blocks", mesh.block_names}}}};
}

void write_run_record(const std::filesystem::path& dir, nlohmann::json& j, const RunOutcome& o) {
  j["status"] = o.status;
  if (!o.error.empty()) j["error"] = o.error;
  j["wall_time_s"] = o.wall_s;
  j["steps"] = o.steps;
  j["dt_min_s"] = std::isfinite(o.dt_min_s) ? o.dt_min_s : 0.0;
  j["dt_max_s"] = o.dt_max_s;
  write_text_file(dir / "run.json", j.dump(2) + "\n");
}

}  // namespace tamale
