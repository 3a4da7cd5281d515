// Writes the synthetic run directories under tests/data/post/ that the cli tests use (committed; regenerate with
// build-post/tests/tamale_post_make_reference tests/data/post). Known answers: vacuum 1310 Hz zeta 0.002 and
// 2670 Hz zeta 0.02; flow zeta 0.0033 and 0.025 (zeta_a 0.0013 and 0.005, close to the paper's Table 4).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "tests/post/synthetic.hpp"

namespace {

using tamale::post::synthetic::SyntheticSignal;

void write(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

SyntheticSignal short_record(double zeta_bending, double zeta_torsion) {
  auto s = tamale::post::synthetic::two_mode_signal(zeta_bending, zeta_torsion);
  s.dt = 5e-6;
  s.duration = 0.012;
  return s;
}

std::string run_json(const std::string& name, const SyntheticSignal& s) {
  return "{\n  \"version\": \"synthetic\",\n  \"case\": \"" + name + "\",\n  \"note\": \"written by " +
         "tests/post/make_reference.cpp, not by the solver\",\n  \"modes\": [{\"frequency_hz\": 1310, \"zeta\": " +
         std::to_string(s.modes[0].zeta) + "}, {\"frequency_hz\": 2670, \"zeta\": " + std::to_string(s.modes[1].zeta) +
         "}]\n}\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: tamale_post_make_reference OUT_DIR\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  const auto vacuum = short_record(0.002, 0.02);
  const auto flow = short_record(0.0033, 0.025);
  auto changed = vacuum;
  changed.modes[1].zeta *= 1.1;
  write(out / "reference-run" / "history.csv", vacuum.csv(vacuum.times()));
  write(out / "reference-run" / "run.json", run_json("reference-run", vacuum));
  write(out / "reference-flow" / "history.csv", flow.csv(flow.times()));
  write(out / "reference-flow" / "run.json", run_json("reference-flow", flow));
  write(out / "changed-run" / "history.csv", changed.csv(changed.times()));
  write(out / "changed-run" / "run.json", run_json("changed-run", changed));

  // A noise-free vacuum signal on the uniform grid and on a jittered one (steps 3.5-6.5 us): they must compare equal
  // after resampling (noise would differ sample by sample, since it is drawn per sample).
  auto clean = vacuum;
  clean.noise = 0;
  write(out / "clean-run" / "history.csv", clean.csv(clean.times()));
  write(out / "clean-run" / "run.json", run_json("clean-run", clean));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(0.7, 1.3);
  std::vector<double> t{0.0};
  while (t.back() < vacuum.duration) t.push_back(t.back() + vacuum.dt * jitter(rng));
  t.back() = vacuum.duration;
  write(out / "clean-nonuniform.csv", clean.csv(t));

  write(out / "bad-nan.csv", "t,tip_le_normal\n0,0\n1e-6,nan\n2e-6,0\n");
  write(out / "bad-time.csv", "t,tip_le_normal\n0,0\n2e-6,1\n1e-6,0\n");
  return 0;
}
