// Gas ALE step throughput (issue 5): ns per fluid element per step (Lagrange step + mesh relaxation + advection) at
// 1 and 2 threads on a 40 × 30 × 25 = 30,000-element periodic box of air carrying a smooth density and velocity
// disturbance at Mach 0.3, Eulerian mesh. All scratch lives in the solver and is allocated before the timed loop.
// Prints a table; --json FILE writes {"fluid": {"elements": N, "ns_per_element_step": {"1": x, "2": y},
// "bytes_per_element": b}, "omp": {"wait_policy": ...}} (b: VmRSS growth of the first measurement).
#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "bench/bench_support.hpp"
#include "solver/core/omp_runtime.hpp"
#include "solver/lagrange/lagrange_step.hpp"
#include "solver/mesh/generators.hpp"

using namespace tamale;

namespace {

using bench::resident_bytes;

/// VmRSS growth of the first measurement (mesh, solver, initial state, timed steps) [bytes]; later measurements reuse
/// freed memory, so only the first is meaningful.
double g_rss = -1;

double ns_per_element_step(int threads, int steps, int& elements) {
  omp_set_num_threads(threads);
  const double rss0 = resident_bytes();
  const double lx = 0.04, ly = 0.03, lz = 0.025, k = 2.0 * std::numbers::pi;
  const HexMesh mesh = generate_box(40, 30, 25, lx, ly, lz);
  elements = mesh.num_elements();
  FlowSetup flow;
  GasBlock b;
  b.name = "air";
  for (Index e = 0; e < mesh.num_elements(); ++e) b.elements.push_back(e);
  flow.blocks.push_back(std::move(b));
  flow.boundaries.periodic = pair_periodic_nodes(
      mesh, {{"xmin", "xmax", {0, {lx, 0, 0}}}, {"ymin", "ymax", {0, {0, ly, 0}}}, {"zmin", "zmax", {0, {0, 0, lz}}}});
  LagrangeSolver s(mesh, {}, 0.0, std::move(flow));
  const Index ne = mesh.num_elements(), nn = mesh.num_nodes();
  std::vector<double> rho(ne), e(ne), vx(nn), vy(nn), vz(nn);
  for (Index q = 0; q < ne; ++q) {
    double x = 0, y = 0;
    for (int i = 0; i < 8; ++i) {
      x += 0.125 * mesh.x[mesh.element_nodes(q)[i]];
      y += 0.125 * mesh.y[mesh.element_nodes(q)[i]];
    }
    rho[q] = 1.2 * (1.0 + 0.05 * std::sin(k * x / lx) * std::cos(k * y / ly));
    e[q] = 101325.0 / (0.4 * rho[q]);
  }
  for (Index i = 0; i < nn; ++i) {
    vx[i] = 100.0 + 5.0 * std::sin(k * mesh.y[i] / ly);
    vy[i] = 5.0 * std::sin(k * mesh.z[i] / lz);
    vz[i] = 5.0 * std::sin(k * mesh.x[i] / lx);
  }
  s.initialize_gas(rho, e, vx, vy, vz);
  const double dt = 0.5 * s.stable_dt();
  for (int q = 0; q < 5; ++q)
    if (!s.advance(dt, dt, 0.0)) throw std::runtime_error("bench_fluid: warm-up step failed");
  const auto t0 = std::chrono::steady_clock::now();
  for (int q = 0; q < steps; ++q)
    if (!s.advance(dt, dt, 0.0)) throw std::runtime_error("bench_fluid: step failed");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (g_rss < 0) g_rss = resident_bytes() - rss0;
  return 1e9 * wall / (static_cast<double>(steps) * ne);
}

}  // namespace

int main(int argc, char** argv) {
  setup_omp_runtime(argc, argv);  // the wait policy tamale runs with (issue 14)
  CLI::App app{"tamale gas ALE step benchmark"};
  std::string json_path;
  int steps = 30, max_threads = 2;
  app.add_option("--json", json_path, "write the results as JSON to this file");
  app.add_option("--max-threads", max_threads, "measure 1 .. this many threads (default 2)")->check(CLI::Range(1, 2));
  app.add_option("--steps", steps, "timed steps per measurement")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  nlohmann::json out;
  std::printf("| mesh | elements | threads | ns / element / step (Lagrange + relaxation + advection) |\n|---|---|---|---|\n");
  for (int th = 1; th <= max_threads; ++th) {
    int elements = 0;
    const double v = ns_per_element_step(th, steps, elements);
    out["fluid"]["elements"] = elements;
    out["fluid"]["ns_per_element_step"][std::to_string(th)] = v;
    std::printf("| fluid box | %d | %d | %.1f |\n", elements, th, v);
  }
  if (out.contains("fluid")) {
    out["fluid"]["bytes_per_element"] = g_rss / out["fluid"]["elements"].get<double>();
    std::printf("\nmemory (VmRSS growth, mesh + solver): %.0f B per element\n", out["fluid"]["bytes_per_element"].get<double>());
  }
  out["omp"]["wait_policy"] = omp_wait_policy_description();
  if (!json_path.empty()) {
    const std::string tmp = json_path + ".tmp";
    std::ofstream(tmp) << out.dump(2) << "\n";
    std::rename(tmp.c_str(), json_path.c_str());
  }
  return 0;
}
