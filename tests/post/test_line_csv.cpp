// line.csv (solver/io/line_probe.hpp): snapshots grouped by probe and time, columns found by name, bad files named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "post/error.hpp"
#include "post/line_csv.hpp"

namespace fs = std::filesystem;

namespace {
fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("tamale_line_csv_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST(LineCsv, GroupsRowsByProbeAndTime) {
  const fs::path p = write_file("ok.csv",
                                "probe,t,x,y,z,s,rho,p,e,ux,uy,uz\n"
                                "0,0.001,0,0,0,0,1.2,101325,2e5,185,0,0\n"
                                "0,0.001,0.1,0,0,0.1,1.2,101330,2e5,186,0,0\n"
                                "0,0.002,0,0,0,0,1.2,101320,2e5,184,0,0\n"
                                "1,0.002,0,0,0,0,1.1,101300,2e5,183,0,1\n");
  const auto snaps = tamale::post::read_line_csv(p);
  ASSERT_EQ(snaps.size(), 3u);
  EXPECT_EQ(snaps[0].size(), 2u);
  EXPECT_DOUBLE_EQ(snaps[0].p[1], 101330);
  EXPECT_DOUBLE_EQ(snaps[1].t, 0.002);
  EXPECT_EQ(snaps[2].probe, 1);
  EXPECT_DOUBLE_EQ(snaps[2].uz[0], 1);
  fs::remove(p);
}

TEST(LineCsv, BadFilesAreInputErrorsNamingTheFile) {
  const fs::path missing_col = write_file("nocol.csv", "probe,t,x,y,z,s,rho,p\n0,0,0,0,0,0,1,1\n");
  const fs::path bad_value = write_file("nan.csv", "x,y,z,s,rho,p,e,ux,uy,uz\n0,0,0,0,1,nan,1,0,0,0\n");
  const fs::path empty = write_file("empty.csv", "");
  for (const fs::path& p : {missing_col, bad_value, empty, fs::path("/no/such/line.csv")}) {
    try {
      (void)tamale::post::read_line_csv(p);
      ADD_FAILURE() << p << " was accepted";
    } catch (const tamale::post::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
    fs::remove(p);
  }
}
