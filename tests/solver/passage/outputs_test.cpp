// Outputs of a steady passage run (issue 6) on the coarse passage: surface_pressure.csv (three sections, both sides,
// chord ordered in [0, 1], the pressure side loaded above the suction side), the steadiness columns of history.csv
// (appended after the older ones; the rotor does work: tt_out > tt_in), and time.steady_tolerance stopping the run
// early with "converged" in run.json.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <string>

#include "passage_cli_support.hpp"

namespace {

using namespace tamale::test;
namespace fs = std::filesystem;

const std::string kRun = " run " + kSteadyCase + kCoarsePassage;

TEST(PassageOutputs, SurfacePressureHasThreeSectionsBothSidesAndTheLoadedPressureSide) {
  const fs::path dir = scratch_dir("surface");
  ASSERT_EQ(run_tamale(kRun + " --set time.end_s=2e-3 --set output.history_interval_s=1e-4 -o " + (dir / "r").string(),
                       dir / "r.log"),
            0)
      << read_text(dir / "r.log");
  const std::string text = read_text(dir / "r" / "surface_pressure.csv");
  ASSERT_EQ(text.rfind("# tamale blade surface pressure v1\n# t: 0.002\nsection,span,r,side,chord,x,y,z,p\n", 0), 0u) << text;
  const CsvText csv = read_csv(dir / "r" / "surface_pressure.csv");
  const std::size_t sec = csv.column("section"), side = csv.column("side"), chord = csv.column("chord"),
                    p = csv.column("p"), span = csv.column("span"), r = csv.column("r");
  std::set<std::string> sections, sides;
  std::map<std::pair<std::string, std::string>, std::vector<double>> chords, pressures;
  for (const auto& row : csv.rows) {
    sections.insert(row[sec]);
    sides.insert(row[side]);
    chords[{row[sec], row[side]}].push_back(std::stod(row[chord]));
    pressures[{row[sec], row[side]}].push_back(std::stod(row[p]));
    EXPECT_GT(std::stod(row[r]), 0.112);
    EXPECT_LT(std::stod(row[r]), 0.150);
    EXPECT_GE(std::stod(row[span]), 0.0);
    EXPECT_LE(std::stod(row[span]), 1.0);
  }
  EXPECT_EQ(sections, (std::set<std::string>{"hub", "mid", "tip"}));
  EXPECT_EQ(sides, (std::set<std::string>{"pressure", "suction"}));
  for (const auto& [key, c] : chords) {
    ASSERT_GE(c.size(), 8u) << key.first << " " << key.second;  // 8 chordwise faces, plus the edge faces
    EXPECT_GE(c.front(), 0.0);
    EXPECT_LE(c.back(), 1.0);
    for (std::size_t i = 1; i < c.size(); ++i) EXPECT_GT(c[i], c[i - 1]) << key.first << " " << key.second;
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  for (const char* s : {"hub", "mid", "tip"})
    std::printf("%s: pressure side %.0f Pa, suction side %.0f Pa\n", s, mean(pressures[{s, "pressure"}]),
                mean(pressures[{s, "suction"}]));
  EXPECT_GT(mean(pressures[{"mid", "pressure"}]), mean(pressures[{"mid", "suction"}]) + 5000.0)
      << "a compressor blade loads its pressure side";
  fs::remove_all(dir);
}

TEST(PassageOutputs, HistoryAppendsTheSteadinessColumns) {
  const fs::path dir = scratch_dir("history");
  ASSERT_EQ(run_tamale(kRun + " --set time.end_s=1e-3 --set output.history_interval_s=1e-4 -o " + (dir / "r").string(),
                       dir / "r.log"),
            0);
  const CsvText h = read_csv(dir / "r" / "history.csv");
  const std::vector<std::string> older{"t", "step", "dt", "mass", "energy_internal", "energy_kinetic", "energy_total",
                                       "ke_loss_remap", "mdot_in", "mdot_out", "pt_in", "pt_out", "pt_ratio", "p_exit"};
  const std::vector<std::string> added{"residual", "mdot_mismatch", "tt_in", "tt_out", "efficiency"};
  ASSERT_EQ(h.header.size(), older.size() + added.size());
  for (std::size_t k = 0; k < older.size(); ++k) EXPECT_EQ(h.header[k], older[k]);
  for (std::size_t k = 0; k < added.size(); ++k) EXPECT_EQ(h.header[older.size() + k], added[k]);
  const auto& last = h.rows.back();
  auto at = [&](const std::string& c) { return std::stod(last[h.column(c)]); };
  EXPECT_GT(at("residual"), 0.0);
  EXPECT_NEAR(at("mdot_mismatch"), std::fabs(at("mdot_in") - at("mdot_out")) / at("mdot_in"), 1e-8);
  EXPECT_NEAR(at("tt_in"), 288.15, 0.05 * 288.15) << "standard inflow stagnation temperature";
  EXPECT_GT(at("tt_out"), at("tt_in")) << "the rotor does work on the air";
  const double eta = (std::pow(at("pt_ratio"), 0.4 / 1.4) - 1.0) / (at("tt_out") / at("tt_in") - 1.0);
  EXPECT_NEAR(at("efficiency"), eta, 1e-6 * std::fabs(eta));
  EXPECT_GT(at("efficiency"), 0.0);
  EXPECT_LT(at("efficiency"), 1.0);
  fs::remove_all(dir);
}

TEST(PassageOutputs, SteadyToleranceStopsTheRunEarlyAndRunJsonSaysSo) {
  const fs::path dir = scratch_dir("steady");
  // Measured on this passage: residual below 1e-3, mass flows within 0.3 % and pt_ratio within 2e-4 from ~3.5 ms.
  ASSERT_EQ(run_tamale(kRun + " --set time.end_s=8e-3 --set output.history_interval_s=1e-4"
                              " --set time.steady_tolerance=1e-3 --set time.steady_window_s=1e-3 -o " + (dir / "r").string(),
                       dir / "r.log"),
            0)
      << read_text(dir / "r.log");
  auto j = nlohmann::json::parse(read_text(dir / "r" / "run.json"));
  ASSERT_TRUE(j.at("converged").get<bool>()) << j.dump(2);
  const double at = j.at("converged_at_s").get<double>();
  std::printf("converged at %.2f ms, residual %.2e\n", 1e3 * at, j.at("residual_final").get<double>());
  EXPECT_GT(at, 2e-3);
  EXPECT_LT(at, 7e-3);
  const CsvText h = read_csv(dir / "r" / "history.csv");
  EXPECT_NEAR(std::stod(h.rows.back()[0]), at, 1e-9 * at) << "the last history row is the converged state";
  EXPECT_NEAR(j.at("t_end_s").get<double>(), at, 1e-12);
  EXPECT_LT(j.at("residual_final").get<double>(), 1e-3);
  EXPECT_TRUE(fs::exists(dir / "r" / "restart.bin")) << "a converged state can be continued (in-flow runs)";

  // An unreachable tolerance: the run goes to time.end_s and says it did not converge.
  ASSERT_EQ(run_tamale(kRun + " --set time.end_s=5e-4 --set output.history_interval_s=1e-4"
                              " --set time.steady_tolerance=1e-9 -o " + (dir / "n").string(),
                       dir / "n.log"),
            0);
  j = nlohmann::json::parse(read_text(dir / "n" / "run.json"));
  EXPECT_FALSE(j.at("converged").get<bool>());
  EXPECT_FALSE(j.contains("converged_at_s"));
  EXPECT_GT(j.at("residual_final").get<double>(), 1e-9);
  EXPECT_EQ(j.at("t_end_s").get<double>(), 5e-4);
  fs::remove_all(dir);
}

}  // namespace
