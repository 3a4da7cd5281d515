// The refined passage (fluid.mesh.refine = 2) through the CLI: it used to break down within three steps at CFL 0.9 in
// the cells behind the blade-tip trailing edge (refined_passage_mesh_test.cpp, cases/transonic-rotor/passage-refinement.md).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "passage_cli_support.hpp"

namespace tamale::test {
namespace {

// The refined passage through the CLI at steady.toml's CFL 0.9, past the old breakdown (step 3, 1.75e-7 s) by a
// factor 57: 1e-5 s, about 30 steps, 20-40 s on one loaded core. steady.toml's time.dt_min_ratio = 0.1 turns a
// breakdown (the stable step collapsing) into a failed run, so exit 0 with status ok means none began.
TEST(RefinedPassage, RefinedPassageRunsPastTheFormerBreakdown) {
  const auto dir = scratch_dir("refined");
  const int rc = run_tamale("run " + kSteadyCase + " -o " + (dir / "run").string() +
                                " --set fluid.mesh.refine=2 --set time.end_s=1e-5 --set output.history_interval_s=5e-7",
                            dir / "log.txt");
  ASSERT_EQ(rc, 0) << read_text(dir / "log.txt");
  std::ifstream in(dir / "run" / "run.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("status"), "ok");
  EXPECT_GE(j.at("steps").get<long>(), 15);
  const CsvText h = read_csv(dir / "run" / "history.csv");
  ASSERT_GE(h.rows.size(), 5u);
  const double dt_first = std::stod(h.rows[1][h.column("dt")]), dt_last = std::stod(h.rows.back()[h.column("dt")]);
  std::printf("refined passage: %ld steps to 1e-5 s, dt %.3e s at the first record, %.3e s at the last\n",
              j.at("steps").get<long>(), dt_first, dt_last);
  EXPECT_GT(dt_last, 0.5 * dt_first) << "the stable step fell: the edge cells' instability is back";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tamale::test
