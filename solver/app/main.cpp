// tamale: the solver's command line (mesh, run, keys). Only this file chooses exit codes:
// 0 ok, 1 the run failed, 2 bad input or usage.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "solver/core/error.hpp"
#include "solver/driver.hpp"
#include "solver/flow_driver.hpp"  // flow (issue 5)
#include "solver/io/case_file.hpp"
#include "solver/io/config.hpp"
#include "solver/io/vtu_io.hpp"
#include "solver/mesh/coloring.hpp"
#include "solver/mesh/passage_generator.hpp"  // passage (issue 6)
#include "tamale_version.hpp"

namespace fs = std::filesystem;
using namespace tamale;

namespace {

struct Loaded {
  StudyConfig config;
  RunProvenance provenance;
  FlowConfig flow;  // flow (issue 5)
};

Loaded load_case(const std::string& path, const std::vector<std::string>& sets) {
  CaseReader reader(path, sets);
  Loaded l;
  l.config = read_config(reader);
  l.flow = read_flow_config(reader);  // flow (issue 5): case.kind = "flow" and its keys
  reader.finish();
  l.provenance = {path, reader.sha256(), sets, reader.resolved()};
  return l;
}

// Documents the keys from the same declarations that read them (no validation: there is no file).
void print_keys() {
  CaseReader reader;
  read_config(reader);
  read_flow_config(reader);  // a reader without a file documents the flow keys too
  std::cout << "| key | type | default | range / choices | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& d : reader.docs())
    std::cout << "| `" << d.key << "` | " << d.type << " | " << d.default_value << " | " << d.range << " | " << d.unit
              << " | " << d.doc << " |\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tamale: coupled fluid-structure finite-element model of turbomachine blade aeromechanics\n"
               "(explicit, staggered, single-point hexahedra; Gottfried & Fleeter, TAM-ALE3D)"};
  app.set_version_flag("--version", std::string("tamale ") + kVersion);
  app.require_subcommand(1);

  std::string case_file, out, restart;
  std::vector<std::string> sets;
  bool quiet = false;
  int threads = 0;

  auto* mesh_cmd = app.add_subcommand("mesh", "Generate (or read) the case's mesh, print its quality, write it as .vtu");
  mesh_cmd->add_option("case", case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  mesh_cmd->add_option("-o,--output", out, "output .vtu file")->required();
  mesh_cmd->add_option("--set", sets, "override a case key: --set section.key=value (repeatable)");

  auto* run_cmd = app.add_subcommand("run", "Run the study: relax under rotation, impulse, march in time, write DIR");
  run_cmd->add_option("case", case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("-o,--output", out, "run directory to write (history.csv, run.json, fields/, mesh.vtu)")->required();
  run_cmd->add_option("--set", sets, "override a case key: --set section.key=value (repeatable), e.g. --set rotor.rpm=10000");
  run_cmd->add_option("-t,--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")->check(CLI::PositiveNumber);
  run_cmd->add_flag("-q,--quiet", quiet, "no progress lines on stderr");
  run_cmd->add_option("--restart", restart,
                      "flow: continue from this restart.bin (same as --set restart.file=PATH; the path is taken "
                      "relative to the working directory)");

  app.add_subcommand("keys", "Print every case-file key with its type, default, range, unit and meaning (Markdown)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (app.got_subcommand("keys")) {
      print_keys();
      return 0;
    }
    if (threads > 0) omp_set_num_threads(threads);
    if (!restart.empty()) {  // a TOML literal string: the path as it is (an absolute path, as the key is case-relative)
      const std::string p = fs::absolute(restart).lexically_normal().string();
      if (p.find('\'') != std::string::npos) throw InputError("--restart " + restart + ": a path with a ' is not supported");
      sets.push_back("restart.file='" + p + "'");
    }
    const Loaded l = load_case(case_file, sets);
    // --- flow (issue 5): a gas run on its own box mesh ---
    if (l.flow.enabled && app.got_subcommand("run")) {
      FlowStudy flow(l.config, l.flow, l.provenance, quiet);
      const RunSummary r = flow.run(out);
      std::printf("run: %ld steps, dt %.3e .. %.3e s, wall %.2f s -> %s\n", r.steps, r.dt_min, r.dt_max, r.wall_s, out.c_str());
      return 0;
    }
    // --- end flow ---
    // passage (issue 6): a flow case on the passage mesh writes the blade and the air together
    const bool passage = l.flow.enabled && l.flow.mesh_kind == "passage";
    HexMesh mesh = passage ? build_passage_mesh(l.config, l.flow) : build_study_mesh(l.config, fs::path(case_file).parent_path());
    if (app.got_subcommand("mesh")) {
      const MeshQuality q = compute_quality(mesh);
      const Coloring coloring(mesh, {});
      std::printf("mesh: %d nodes, %d hexahedra, %d colours\n", mesh.num_nodes(), mesh.num_elements(), coloring.num_colors());
      std::printf("quality: volume %.4g .. %.4g m^3, min scaled Jacobian %.4f (element %d), max edge aspect ratio %.2f\n",
                  q.min_volume, q.max_volume, q.min_scaled_jacobian, q.worst_element, q.max_aspect_ratio);
      if (passage)  // passage (issue 6): per block (generate_passage has already refused an inverted element)
        for (const BlockQuality& b : block_quality(mesh))
          std::printf("block %-5s %d hexahedra: min scaled Jacobian %.4f, max edge aspect ratio %.2f, max skew %.3f\n",
                      b.name.c_str(), b.elements, b.quality.min_scaled_jacobian, b.quality.max_aspect_ratio, b.max_skew);
      for (const auto& [name, ids] : mesh.node_sets) std::printf("node set %-14s %zu nodes\n", name.c_str(), ids.size());
      for (const auto& [name, f] : mesh.face_sets) std::printf("face set %-14s %zu faces\n", name.c_str(), f.size());
      if (fs::path(out).has_parent_path()) fs::create_directories(fs::path(out).parent_path());
      write_vtu(out, mesh, mesh.x, mesh.y, mesh.z, {}, coloring.color_of());
      std::printf("wrote %s\n", out.c_str());
      return 0;
    }
    BladeStudy study(l.config, std::move(mesh), l.provenance, quiet);
    const RunSummary r = study.run(out);
    std::printf("run: %ld steps, dt %.3e .. %.3e s, wall %.2f s -> %s\n", r.steps, r.dt_min, r.dt_max, r.wall_s, out.c_str());
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "tamale: error: %s\n", e.what());
    return 2;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "tamale: run failed: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tamale: run failed: %s\n", e.what());
    return 1;
  }
}
