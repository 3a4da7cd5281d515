// tamale: the solver's command line (mesh, run, keys). Only this file chooses exit codes:
// 0 ok, 1 the run failed, 2 bad input or usage.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "solver/core/error.hpp"
#include "solver/core/omp_runtime.hpp"
#include "solver/core/parallel.hpp"
#include "solver/driver.hpp"
#include "solver/flow_driver.hpp"  // flow (issue 5)
#include "solver/lagrange/simd_dispatch.hpp"  // issue 14
#include "solver/io/atomic_file.hpp"
#include "solver/io/case_file.hpp"
#include "solver/io/config.hpp"
#include "solver/io/run_directory.hpp"
#include "solver/io/vtu_io.hpp"
#include "solver/mesh/coloring.hpp"
#include "solver/mesh/fluid_generators.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/mesh/passage_generator.hpp"  // passage (issue 6)
#include "solver/mesh/column_generator.hpp"   // column (issue 11)
#include "solver/modal/modal_command.hpp"  // modal (issue 13)
#include "tamale_version.hpp"

namespace fs = std::filesystem;
using namespace tamale;

namespace {

struct Loaded {
  StudyConfig config;
  RunProvenance provenance;
  FlowConfig flow;  // flow (issue 5)
  std::map<std::string, std::string> where;  // key -> "FILE:LINE" or "command line (--set ...)", for later messages
};

// Keys whose location later checks name.
const char* const kLocatedKeys[] = {"mesh.file",           "mesh.span_elements",       "mesh.chord_elements",
                                    "mesh.thickness_elements", "mesh.refine_span",      "mesh.refine_chord",
                                    "fluid.mesh.nx",       "fluid.mesh.ny",            "fluid.mesh.nz",
                                    "fluid.mesh.radial",   "fluid.mesh.pitchwise",     "fluid.mesh.axial",
                                    "fluid.mesh.refine",   "fluid.mesh.suction_elements", "fluid.mesh.pressure_elements",
                                    "fluid.mesh.upstream_elements", "fluid.mesh.downstream_elements"};

Loaded load_case(const std::string& path, const std::vector<std::string>& sets) {
  CaseReader reader(path, sets);
  Loaded l;
  l.config = read_config(reader);
  l.flow = read_flow_config(reader, l.config);  // flow (issue 5): case.kind = "flow" and its keys
  reader.finish();
  l.provenance = {path, reader.sha256(), sets, reader.resolved()};
  for (const char* k : kLocatedKeys) l.where[k] = reader.location(k);
  return l;
}

// The most hexahedra a case may ask for: a larger mesh is a typing slip (nx = 100000, ny = 100000), refused before
// anything is allocated. 2·10⁷ hexahedra need about 20 GB in the solver.
constexpr double kMaxElements = 2e7;

void check_mesh_size(const Loaded& l) {
  const StudyConfig& c = l.config;
  const FlowConfig& f = l.flow;
  double n = 0;
  std::string keys;
  if (!f.enabled || f.mesh_kind == "passage") {
    if (!c.mesh.file.empty() && !f.enabled) return;
    n = double(c.mesh.span_elements) * c.mesh.refine_span * c.mesh.chord_elements * c.mesh.refine_chord *
        c.mesh.thickness_elements;
    keys = "mesh.span_elements x mesh.refine_span x mesh.chord_elements x mesh.refine_chord x mesh.thickness_elements";
    if (f.enabled) {  // the air around the blade: every count times fluid.mesh.refine
      const PassageSpec& p = f.passage;
      const double r = p.refine;
      const double axial = (p.upstream_elements + double(c.mesh.chord_elements) * c.mesh.refine_chord / 2 +
                            p.downstream_elements) * r;
      const double pitch = (p.suction_elements + p.pressure_elements + double(c.mesh.thickness_elements)) * r;
      const double span = double(c.mesh.span_elements) * c.mesh.refine_span * r;
      n += axial * pitch * span;
      keys += " plus the passage's air (fluid.mesh.*_elements, fluid.mesh.refine)";
    }
  } else if (f.mesh_kind == "column") {  // issue 11: solid and gas columns
    n = double(f.column.solid_elements) + double(f.column.gas_elements) * f.column.cross_elements * f.column.cross_elements;
    keys = "column.solid_elements + column.gas_elements x column.cross_elements^2";
  } else if (f.mesh_kind == "annulus") {
    n = double(f.radial) * f.pitchwise * f.axial;
    keys = "fluid.mesh.radial x fluid.mesh.pitchwise x fluid.mesh.axial";
  } else {
    n = double(f.nx) * f.ny * f.nz;
    keys = "fluid.mesh.nx x fluid.mesh.ny x fluid.mesh.nz";
  }
  if (n > kMaxElements) {
    std::ostringstream s;
    s.precision(3);
    s << l.provenance.case_file << ": the mesh would have " << n << " hexahedra (" << keys << "), more than the "
      << kMaxElements << " this solver accepts";
    throw InputError(s.str());
  }
}

// The case's mesh: the flow mesh of a box, annulus or passage flow case, else the blade (generated or mesh.file). A
// damaged mesh.file is reported with the case file line and key.
HexMesh case_mesh(const Loaded& l, const std::string& case_file) {
  if (l.flow.enabled) return build_flow_mesh(l.config, l.flow);  // as FlowStudy builds it
  try {
    return build_study_mesh(l.config, fs::path(case_file).parent_path());
  } catch (const InputError& e) {
    if (l.config.mesh.file.empty()) throw;
    throw InputError(l.where.at("mesh.file") + ": key 'mesh.file': " + e.what());
  }
}

// The output file of `tamale mesh`: refuses empty text and a directory; creates the parent folder.
void prepare_output_file(const std::string& out) {
  if (out.empty()) throw InputError("-o: the output file is empty text (give a file, e.g. -o blade.vtu)");
  std::error_code ec;
  if (fs::is_directory(out, ec)) throw InputError(out + ": is a directory (give a file name, e.g. " + out + "/mesh.vtu)");
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) throw OutputError(parent.string() + ": cannot create the output folder: " + ec.message());
  }
}

// Documents the keys from the same declarations that read them (no validation: there is no file).
void print_keys() {
  CaseReader reader;
  const StudyConfig study = read_config(reader);
  read_flow_config(reader, study);  // a reader without a file documents the flow keys too
  std::cout << "| key | type | default | range / choices | unit | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& d : reader.docs())
    std::cout << "| `" << d.key << "` | " << d.type << " | " << d.default_value << " | " << d.range << " | " << d.unit
              << " | " << d.doc << " |\n";
}

}  // namespace

int main(int argc, char** argv) {
  setup_omp_runtime(argc, argv, {"run"});  // issue 14: the OpenMP wait policy (may re-execute once); keep it first
  // issue 13: tamale modal CASE -o DIR [--rpm LIST] [--set ...] parses its own options (solver/modal/modal_command.cpp)
  if (argc > 1 && std::string(argv[1]) == "modal") return tamale::run_modal_command(argc - 1, argv + 1);
  CLI::App app{"tamale: coupled fluid-structure finite-element model of turbomachine blade aeromechanics\n"
               "(explicit, staggered, single-point hexahedra; Gottfried & Fleeter, TAM-ALE3D)"};
  app.set_version_flag("--version", std::string("tamale ") + kVersion);
  app.require_subcommand(1);

  std::string case_file, out, restart;
  fs::path run_dir;  // set once the run directory is prepared: a later error marks its run.json failed
  std::vector<std::string> sets;
  bool quiet = false;
  int threads = 0;

  auto* mesh_cmd = app.add_subcommand("mesh", "Generate (or read) the case's mesh, print its quality, write it as .vtu");
  mesh_cmd->add_option("case", case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  mesh_cmd->add_option("-o,--output", out, "output .vtu file")->required();
  mesh_cmd->add_option("--set", sets, "override a case key: --set section.key=value (repeatable)");

  auto* run_cmd = app.add_subcommand("run", "Run the study: relax under rotation, impulse, march in time, write DIR");
  run_cmd->add_option("case", case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("-o,--output", out, "run directory to write (history.csv, run.json, fields/, mesh.vtu): a new or empty directory, or the "
                  "directory of an earlier tamale run, whose files are removed first (a non-empty directory of other "
                  "files is refused)")->required();
  run_cmd->add_option("--set", sets, "override a case key: --set section.key=value (repeatable), e.g. --set rotor.rpm=10000");
  run_cmd->add_option("-t,--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")->check(CLI::PositiveNumber);
  run_cmd->add_flag("-q,--quiet", quiet, "no progress lines on stderr");
  run_cmd->add_option("--restart", restart,
                      "continue from this restart.bin (a checkpoint or the end of a run) or relaxed.bin (the relaxed "
                      "state at t = 0, another impulse from it) of a run of the same mesh (same as --set "
                      "restart.file=PATH; the path is taken relative to the working directory)");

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
    (void)active_simd_isa();      // a TAMALE_SIMD the CPU lacks and a malformed TAMALE_PARALLEL_MIN_ITEMS are
    (void)parallel_min_items();   // bad input, reported before any work (issue 14)
    if (!restart.empty()) {  // a TOML literal string: the path as it is (an absolute path, as the key is case-relative)
      const std::string p = fs::absolute(restart).lexically_normal().string();
      if (p.find('\'') != std::string::npos) throw InputError("--restart " + restart + ": a path with a ' is not supported");
      sets.push_back("restart.file='" + p + "'");
    }
    const Loaded l = load_case(case_file, sets);
    check_mesh_size(l);
    if (app.got_subcommand("mesh")) {
      prepare_output_file(out);
      const bool passage = l.flow.enabled && l.flow.mesh_kind == "passage";
      const HexMesh mesh = case_mesh(l, case_file);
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
      write_vtu(out, mesh, mesh.x, mesh.y, mesh.z, {}, coloring.color_of());
      std::printf("wrote %s\n", out.c_str());
      return 0;
    }
    // tamale run: every input check (the study's constructor reads mesh.file and restart.file) comes before the run
    // directory is touched; then it is prepared and run.json says "running" until the driver writes ok or failed.
    std::unique_ptr<FlowStudy> flow;
    std::unique_ptr<BladeStudy> blade;
    if (l.flow.enabled) {  // flow (issue 5, 6): a gas run on its box, annulus or passage mesh
      flow = std::make_unique<FlowStudy>(l.config, l.flow, l.provenance, quiet);
    } else {
      blade = std::make_unique<BladeStudy>(l.config, case_mesh(l, case_file), l.provenance, quiet);
    }
    prepare_run_directory(out);
    run_dir = out;
    write_running_record(out, l.provenance);
    const RunSummary r = flow ? flow->run(out) : blade->run(out);
    std::printf("run: %ld steps, dt %.3e .. %.3e s, wall %.2f s -> %s\n", r.steps, r.dt_min, r.dt_max, r.wall_s, out.c_str());
    return 0;
  } catch (const InputError& e) {
    if (!run_dir.empty()) mark_run_failed(run_dir, e.what());
    std::fprintf(stderr, "tamale: error: %s\n", e.what());
    return 2;
  } catch (const OutputError& e) {
    if (!run_dir.empty()) mark_run_failed(run_dir, e.what());
    std::fprintf(stderr, "tamale: cannot write: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {  // SimulationError, and anything the library did not foresee
    if (!run_dir.empty()) mark_run_failed(run_dir, e.what());
    std::fprintf(stderr, "tamale: %s: %s\n", app.got_subcommand("run") ? "run failed" : "failed", e.what());
    return 1;
  }
}
