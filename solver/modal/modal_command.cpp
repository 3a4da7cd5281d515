// tamale modal: relax the blade at each speed (the same dynamic relaxation as tamale run), then the lowest modes of
// the tangent stiffness (solver/modal/modal.hpp). Writes DIR/modes.json, DIR/modes.vtu and DIR/campbell.png.
#include "solver/modal/modal_command.hpp"

#include <omp.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "post/campbell.hpp"
#include "solver/core/error.hpp"
#include "solver/driver.hpp"
#include "solver/io/atomic_file.hpp"
#include "solver/io/case_file.hpp"
#include "solver/io/config.hpp"
#include "solver/io/flow_config.hpp"
#include "solver/io/vtu_io.hpp"
#include "solver/modal/modal.hpp"
#include "solver/time/dynamic_relaxation.hpp"

namespace fs = std::filesystem;

namespace tamale {
namespace {

std::vector<double> parse_rpm_list(const std::string& list) {
  std::vector<double> v;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double r = 0;
    try {
      r = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !(r >= 0 && r <= 2e5))
      throw InputError("--rpm " + list + ": '" + item + "' is not a speed in [0, 200000] rev/min");
    v.push_back(r);
  }
  if (v.empty()) throw InputError("--rpm: give at least one speed, e.g. --rpm 0,10000,20000");
  return v;
}

struct SpeedResult {
  double rpm = 0;
  bool relaxed = false;
  RelaxationResult relax;
  double asymmetry = 0;
  std::vector<ModeShape> modes;
  std::vector<double> x, y, z;  // steady positions
};

SpeedResult analyse_speed(const StudyConfig& config, const HexMesh& mesh, const TipFrame& tip, double rpm, bool quiet) {
  SpeedResult r;
  r.rpm = rpm;
  const double omega = rpm * 2.0 * std::numbers::pi / 60.0;
  LagrangeSolver s(mesh, make_solid_blocks(mesh, config.structure), omega);
  for (Index n : mesh.node_set("hub")) s.nodes().fixed[n] = 7;  // clamped hub, as BladeStudy
  if (rpm > 0 && config.relax.enabled) {
    bool ok = true;
    const TimeStepController tc{config.time.cfl, config.time.dt_max_s, config.time.growth};
    r.relax = relax_dynamically(s, tc, config.relax, ok);
    if (!ok) throw SimulationError("modal: relaxation at " + std::to_string(rpm) + " rpm failed (element " +
                                   std::to_string(s.failed_element()) + " inverted or non-finite)");
    if (!r.relax.converged)
      throw SimulationError("modal: relaxation at " + std::to_string(rpm) + " rpm did not converge within relax.max_time_s");
    r.relaxed = true;
  }
  r.asymmetry = assemble_tangent_stiffness(s).asymmetry;
  r.modes = compute_modes(s, config.modal.count, tip);
  r.x = s.nodes().cur.x;
  r.y = s.nodes().cur.y;
  r.z = s.nodes().cur.z;
  if (!quiet) {
    std::fprintf(stderr, "modal: %.0f rpm:", rpm);
    for (const ModeShape& m : r.modes) std::fprintf(stderr, " %.1f Hz (%s)", m.frequency_hz, m.label.c_str());
    std::fprintf(stderr, "\n");
  }
  return r;
}

void write_outputs(const fs::path& out, const StudyConfig& config, const HexMesh& mesh, const std::string& case_file,
                   const std::string& sha, const std::vector<SpeedResult>& speeds, double wall_s) {
  fs::create_directories(out);
  nlohmann::json j;
  j["case"] = case_file;
  j["case_sha256"] = sha;
  j["hourglass"] = to_string(config.structure.hourglass);
  j["count"] = config.modal.count;
  j["wall_s"] = wall_s;
  j["method"] = "tangent stiffness of the solid kernel by element central differences about the relaxed state "
                "(geometric stiffening, spin softening; no Coriolis), lumped mass, Spectra shift-invert Lanczos";
  if (config.structure.hourglass == HourglassKind::Viscous || config.structure.hourglass == HourglassKind::None)
    j["warning"] = "this hourglass control has no stiffness: the modes are those of the single-point stiffness alone, "
                   "whose hourglass patterns have (near) zero or, under spin softening, imaginary (negative) frequency; "
                   "eq. (15)'s viscous resistance, which the time-domain run feels, is not a stiffness and is absent";
  j["speeds"] = nlohmann::json::array();
  for (const SpeedResult& s : speeds) {
    nlohmann::json sj;
    sj["rpm"] = s.rpm;
    sj["relaxed"] = s.relaxed;
    if (s.relaxed)
      sj["relaxation"] = {{"stops", s.relax.stops}, {"steps", s.relax.steps}, {"time_s", s.relax.time_s},
                          {"residual", s.relax.residual}};
    sj["tangent_asymmetry"] = s.asymmetry;
    sj["modes"] = nlohmann::json::array();
    for (std::size_t k = 0; k < s.modes.size(); ++k) {
      const ModeShape& m = s.modes[k];
      sj["modes"].push_back({{"mode", k + 1},
                             {"frequency_hz", m.frequency_hz},
                             {"label", m.label},
                             {"tip_normal_le_mid_te", {m.tip_normal[0], m.tip_normal[1], m.tip_normal[2]}}});
    }
    j["speeds"].push_back(std::move(sj));
  }
  write_text_file(out / "modes.json", j.dump(2) + "\n");

  // Shapes as point vectors on the undeformed mesh (ParaView: Warp By Vector), plus each speed's steady deflection.
  std::vector<std::vector<double>> store;
  store.reserve(speeds.size() * (1 + speeds.front().modes.size()));
  std::vector<VtuField> fields;
  auto rpm_tag = [](double rpm) {
    std::ostringstream t;
    t << static_cast<long>(std::lround(rpm)) << "rpm";
    return t.str();
  };
  for (const SpeedResult& s : speeds) {
    std::vector<double> d(3 * static_cast<std::size_t>(mesh.num_nodes()));
    for (Index i = 0; i < mesh.num_nodes(); ++i) {
      d[3 * i] = s.x[i] - mesh.x[i];
      d[3 * i + 1] = s.y[i] - mesh.y[i];
      d[3 * i + 2] = s.z[i] - mesh.z[i];
    }
    store.push_back(std::move(d));
    fields.push_back({"steady_displacement_" + rpm_tag(s.rpm), 3, &store.back(), true});
    for (std::size_t k = 0; k < s.modes.size(); ++k) {
      const ModeShape& m = s.modes[k];
      std::vector<double> v(3 * static_cast<std::size_t>(mesh.num_nodes()));
      for (Index i = 0; i < mesh.num_nodes(); ++i) {
        v[3 * i] = m.ux[i];
        v[3 * i + 1] = m.uy[i];
        v[3 * i + 2] = m.uz[i];
      }
      store.push_back(std::move(v));
      std::string name = "mode" + std::to_string(k + 1) + "_" + rpm_tag(s.rpm) + "_" + m.label;
      for (char& c : name)
        if (c == ' ') c = '_';
      fields.push_back({name, 3, &store.back(), true});
    }
  }
  write_vtu(out / "modes.vtu", mesh, mesh.x, mesh.y, mesh.z, fields);

  // Campbell diagram: one curve per label, in the order the labels first appear.
  CampbellSpec cs;
  cs.title = "Campbell diagram (" + std::string(to_string(config.structure.hourglass)) + " hourglass control)";
  cs.engine_orders = config.modal.engine_orders;
  cs.case_hash = sha;
  std::map<std::string, std::size_t> curve_of;
  for (const SpeedResult& s : speeds)
    for (const ModeShape& m : s.modes) {
      auto it = curve_of.find(m.label);
      if (it == curve_of.end()) {
        it = curve_of.emplace(m.label, cs.curves.size()).first;
        cs.curves.push_back({m.label, {}, {}});
      }
      cs.curves[it->second].rpm.push_back(s.rpm);
      cs.curves[it->second].hz.push_back(m.frequency_hz);
    }
  write_campbell_png(cs, out / "campbell.png");
}

}  // namespace

int run_modal_command(int argc, char** argv) {
  CLI::App app{"tamale modal: natural frequencies, mode shapes and a Campbell diagram of the blade about its steady "
               "rotating state (the solver's discretisation: single-point hexahedra, the hourglass stiffness, lumped "
               "mass)"};
  app.name("tamale modal");
  std::string case_file, out, rpm_list;
  std::vector<std::string> sets;
  int threads = 0;
  bool quiet = false;
  app.add_option("case", case_file, "case file (TOML)")->required()->check(CLI::ExistingFile);
  app.add_option("-o,--output", out, "directory to write modes.json, modes.vtu, campbell.png")->required();
  app.add_option("--rpm", rpm_list, "comma-separated speeds [rev/min], e.g. 0,10000,20000 (default: modal.rpm, else rotor.rpm)");
  app.add_option("--set", sets, "override a case key: --set section.key=value (repeatable)");
  app.add_option("-t,--threads", threads, "OpenMP threads of the relaxation (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::PositiveNumber);
  app.add_flag("-q,--quiet", quiet, "no progress lines on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    const auto t0 = std::chrono::steady_clock::now();
    if (threads > 0) omp_set_num_threads(threads);
    CaseReader reader(case_file, sets);
    const StudyConfig config = read_config(reader);
    const FlowConfig flow = read_flow_config(reader, config);
    reader.finish();
    if (flow.enabled) throw InputError(case_file + ": tamale modal analyses a blade case (case.kind = \"blade\")");
    if (out.empty()) throw InputError("-o: the output directory is empty text");
    std::vector<double> rpms = !rpm_list.empty()        ? parse_rpm_list(rpm_list)
                               : !config.modal.rpm.empty() ? config.modal.rpm
                                                           : std::vector<double>{config.rotor.rpm};
    const HexMesh mesh = build_study_mesh(config, fs::path(case_file).parent_path());
    const TipProbes probes = TipProbes::from_mesh(mesh);
    TipFrame tip;
    tip.le = probes.le;
    tip.mid = probes.mid;
    tip.te = probes.te;
    for (int c = 0; c < 3; ++c) tip.normal[c] = probes.normal[c];
    std::vector<SpeedResult> speeds;
    for (double rpm : rpms) speeds.push_back(analyse_speed(config, mesh, tip, rpm, quiet));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_outputs(out, config, mesh, case_file, reader.sha256(), speeds, wall);
    std::printf("modal: %zu speed(s) x %d modes, wall %.2f s -> %s\n", speeds.size(), config.modal.count, wall,
                out.c_str());
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "tamale: error: %s\n", e.what());
    return 2;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "tamale: cannot write: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tamale: modal failed: %s\n", e.what());
    return 1;
  }
}

}  // namespace tamale
