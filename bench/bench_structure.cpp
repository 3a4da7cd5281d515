// Structural Lagrange-step throughput: ns per element per step at 1 and 2 threads, on a ~30,000-element box
// (the size of the speed goal) and on the reference blade, and the box's resident memory per element (VmRSS growth
// while the mesh is generated and the solver built and stepped: every array the step touches). Prints a table;
// --json FILE writes {"structure": {"elements": N, "ns_per_element_step": {"1": x, "2": y},
// "bytes_per_element": {"mesh": m, "solver": s}, "ns_per_element_step_scalar_kernel": {...}}, "blade": {...},
// "omp": {...}, "simd": isa}. TAMALE_SIMD chooses the kernels' instruction set (lagrange/simd_dispatch.hpp).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "solver/io/config.hpp"
#include "bench/bench_support.hpp"
#include "solver/core/omp_runtime.hpp"
#include "solver/lagrange/lagrange_step.hpp"
#include "solver/lagrange/simd_dispatch.hpp"
#include "solver/mesh/generators.hpp"

using namespace tamale;

namespace {

using bench::resident_bytes;

/// VmRSS growth of the first (1-thread) box measurement: solver construction through the timed steps [bytes].
double g_solver_rss = -1;

// Times `steps` Lagrange steps after a warm-up, with a small initial velocity field so every kernel does real work.
double ns_per_element_step(const HexMesh& mesh, int threads, int steps, HourglassKind hg) {
  omp_set_num_threads(threads);
  StructureConfig sc;
  sc.material = {206e9, 0.28, 7830};
  sc.hourglass = hg;
  const double rss0 = resident_bytes();
  std::vector<SolidBlock> blocks(1);
  blocks[0].name = "solid";
  blocks[0].material = LinearElastic::from_engineering(206e9, 0.28, 7830);
  blocks[0].hourglass = hg;
  for (Index e = 0; e < mesh.num_elements(); ++e) blocks[0].elements.push_back(e);
  LagrangeSolver s(mesh, std::move(blocks), 2094.0);
  auto& n = s.nodes();
  for (Index i = 0; i < n.size(); ++i) {
    n.cur.vx[i] = 1e-3 * std::sin(3.0 * n.cur.y[i] / 0.01);
    n.cur.vz[i] = 1e-3 * std::cos(2.0 * n.cur.x[i] / 0.01);
  }
  const double dt = 0.5 * s.stable_dt();
  for (int k = 0; k < 20; ++k) s.advance(dt, dt, 0.0);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) s.advance(dt, dt, 0.0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (g_solver_rss < 0) g_solver_rss = resident_bytes() - rss0;
  return 1e9 * wall / (static_cast<double>(steps) * mesh.num_elements());
}

}  // namespace

int main(int argc, char** argv) {
  setup_omp_runtime(argc, argv);  // the wait policy tamale runs with (issue 14)
  CLI::App app{"tamale structural step benchmark"};
  std::string json_path;
  int steps = 200;
  app.add_option("--json", json_path, "write the results as JSON to this file");
  app.add_option("--steps", steps, "timed steps per measurement")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  const double rss_before_mesh = resident_bytes();
  const HexMesh box = generate_box(40, 30, 25, 0.04, 0.03, 0.025);
  const double mesh_rss = resident_bytes() - rss_before_mesh;
  const BladeConfig blade;  // the reference blade
  const HexMesh bl = generate_blade(blade, MeshConfig{});
  nlohmann::json out;
  const int max_threads = omp_get_num_procs();
  std::printf("| mesh | elements | hourglass | threads | ns / element / step |\n|---|---|---|---|---|\n");
  for (const auto& [name, mesh, nsteps] :
       {std::tuple<const char*, const HexMesh*, int>{"structure", &box, steps}, {"blade", &bl, steps * 20}}) {
    out[name]["elements"] = mesh->num_elements();
    for (int th = 1; th <= std::max(2, max_threads) && th <= 2; ++th) {
      const double v = ns_per_element_step(*mesh, th, nsteps, HourglassKind::Viscous);
      out[name]["ns_per_element_step"][std::to_string(th)] = v;
      std::printf("| %s | %d | viscous | %d | %.1f |\n", name, mesh->num_elements(), th, v);
    }
  }
  const double ne = box.num_elements();
  out["structure"]["bytes_per_element"] = {{"mesh", mesh_rss / ne}, {"solver", g_solver_rss / ne}};
  out["structure"]["nodes"] = box.num_nodes();
  const double vs = ns_per_element_step(box, 1, steps, HourglassKind::Stiffness);
  out["structure"]["ns_per_element_step_stiffness_1"] = vs;
  std::printf("| structure | %d | stiffness | 1 | %.1f |\n", box.num_elements(), vs);
  const double va = ns_per_element_step(box, 1, steps, HourglassKind::AssumedStrain);
  out["structure"]["ns_per_element_step_assumed_strain_1"] = va;
  std::printf("| structure | %d | assumed_strain | 1 | %.1f |\n", box.num_elements(), va);
  // The same step with the scalar element kernel, side by side (issue 14: what the vectorised kernels buy).
  const SimdIsa isa = active_simd_isa();
  out["simd"] = simd_isa_name(isa);
  if (isa != SimdIsa::Scalar) {
    set_simd_isa(SimdIsa::Scalar);
    for (int th = 1; th <= 2; ++th) {
      const double v = ns_per_element_step(box, th, steps, HourglassKind::Viscous);
      out["structure"]["ns_per_element_step_scalar_kernel"][std::to_string(th)] = v;
      std::printf("| structure, scalar kernel | %d | viscous | %d | %.1f |\n", box.num_elements(), th, v);
    }
    set_simd_isa(isa);
  }
  std::printf("\nelement kernels: %s\n", simd_isa_name(isa));
  std::printf("\nmemory (VmRSS growth, %d-element box): mesh %.0f B + solver %.0f B per element\n", box.num_elements(),
              mesh_rss / ne, g_solver_rss / ne);
  const char* spin = std::getenv("GOMP_SPINCOUNT");
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  out["omp"] = {{"wait_policy", omp_wait_policy_description()},
                {"GOMP_SPINCOUNT", spin ? spin : ""},
                {"OMP_WAIT_POLICY", policy ? policy : ""}};
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return 0;
}
