// restart.bin (issue 6): a run stopped at t1 and continued from its restart.bin to t2 is bit-identical to the run that
// went to t2 uninterrupted (its whole history, final fields, surface pressure, the restart.bin at t2); a restart
// file of another mesh, a damaged, truncated or missing one is a clear input error (exit 2) naming the file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "passage_cli_support.hpp"

namespace {

using namespace tamale::test;
namespace fs = std::filesystem;

// The uninterrupted run writes a checkpoint at t1 = 3e-4 s (output.restart_interval_s): its time step lands on t1
// as the stopped run's lands on its end time, so both pass through the same state at t1.
const std::string kRun = " run " + kSteadyCase + kCoarsePassage +
                         " --set output.history_interval_s=2e-5 --set output.restart_interval_s=3e-4";

TEST(PassageRestart, ContinuedRunIsBitIdenticalToTheUninterruptedOne) {
  const fs::path dir = scratch_dir("restart");
  ASSERT_EQ(run_tamale(kRun + " --set time.end_s=1e-3 -o " + (dir / "a").string(), dir / "a.log"), 0)
      << read_text(dir / "a.log");
  ASSERT_EQ(run_tamale(kRun + " --set time.end_s=3e-4 -o " + (dir / "b").string(), dir / "b.log"), 0)
      << read_text(dir / "b.log");
  ASSERT_TRUE(fs::exists(dir / "b" / "restart.bin"));
  ASSERT_EQ(run_tamale(kRun + " --set time.end_s=1e-3 --restart " + (dir / "b" / "restart.bin").string() + " -o " +
                           (dir / "c").string(),
                       dir / "c.log"),
            0)
      << read_text(dir / "c.log");

  // History: the continued run's rows after t1 are the uninterrupted run's, to the last character, and the rows up
  // to t1 come with restart.bin (issue 15), so the continued record is the uninterrupted one, whole.
  const CsvText a = read_csv(dir / "a" / "history.csv"), c = read_csv(dir / "c" / "history.csv");
  const CsvText b = read_csv(dir / "b" / "history.csv");
  EXPECT_EQ(a.header, c.header);
  std::size_t before = 0;
  for (const auto& row : a.rows) before += std::stod(row[0]) <= 3e-4 * (1 + 1e-12);
  ASSERT_GT(c.rows.size(), 20u);
  EXPECT_EQ(before, b.rows.size());
  EXPECT_EQ(c.rows.size(), a.rows.size());
  EXPECT_TRUE(c.rows == a.rows) << "first rows: " << c.rows.front()[0] << " vs " << a.rows.front()[0];
  EXPECT_EQ(std::stod(c.rows.back()[0]), 1e-3);
  EXPECT_NE(read_text(dir / "c" / "history.csv").find("the rows up to it are that run's record"), std::string::npos);

  // Final state: restart.bin at t2 (header with time, step and case hash included), the fields and the surface pressure.
  for (const char* f : {"restart.bin", "fields/final.vtu", "surface_pressure.csv"}) {
    const std::string ta = read_text(dir / "a" / f), tc = read_text(dir / "c" / f);
    EXPECT_FALSE(ta.empty()) << f;
    EXPECT_TRUE(ta == tc) << f << " differs";
  }
  const auto j = nlohmann::json::parse(read_text(dir / "c" / "run.json"));
  EXPECT_EQ(j.at("restart").at("from_t_s").get<double>(), 3e-4);
  EXPECT_GT(j.at("restart").at("from_step").get<long>(), 0);
  fs::remove_all(dir);
}

TEST(PassageRestart, RestartFileOfAnotherMeshIsAnInputErrorNamingTheFile) {
  const fs::path dir = scratch_dir("restart_mesh");
  ASSERT_EQ(run_tamale(kRun + " --set time.end_s=1e-4 -o " + (dir / "b").string(), dir / "b.log"), 0)
      << read_text(dir / "b.log");
  const std::string file = (dir / "b" / "restart.bin").string();
  std::string out;
  EXPECT_EQ(run_tamale(kRun + " --set mesh.span_elements=5 --set time.end_s=2e-4 --restart " + file + " -o " +
                           (dir / "c").string(),
                       dir / "c.log", &out),
            2);
  EXPECT_NE(out.find(file), std::string::npos) << out;
  EXPECT_NE(out.find("nodes"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "c" / "run.json")) << "nothing was started";

  // Truncated, damaged (one byte changed), missing, and not a restart file at all; and an end time not after it.
  const std::string bytes = read_text(file);
  std::ofstream(dir / "truncated.bin", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x5a);
  std::ofstream(dir / "damaged.bin", std::ios::binary) << flipped;
  for (const auto& [name, why] : {std::pair{"truncated.bin", "truncated"}, std::pair{"damaged.bin", "checksum"},
                                  std::pair{"missing.bin", "cannot open"}, std::pair{"b.log", "not a usable"}}) {
    const std::string path = (dir / name).string();
    EXPECT_EQ(run_tamale(kRun + " --set time.end_s=2e-4 --restart " + path + " -o " + (dir / "d").string(), dir / "d.log", &out), 2)
        << name;
    EXPECT_NE(out.find(path), std::string::npos) << out;
    EXPECT_NE(out.find(why), std::string::npos) << out;
  }
  EXPECT_EQ(run_tamale(kRun + " --set time.end_s=1e-4 --restart " + file + " -o " + (dir / "d").string(), dir / "d.log", &out), 2);
  EXPECT_NE(out.find("must be later"), std::string::npos) << out;
  fs::remove_all(dir);
}

}  // namespace
