// Reading histories: the run-directory format, one-line errors for bad input, and resampling of a non-uniform t.
#include <gtest/gtest.h>

#include <cmath>

#include "post/error.hpp"
#include "post/series.hpp"
#include "tests/post/synthetic.hpp"

using namespace tamale::post;

namespace {
std::string error_of(const std::string& text) {
  try {
    (void)parse_series(text, "runs/x/history.csv", 3);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Series, ReadsMetadataAndColumns) {
  const auto s = parse_series("# tamale history v1\n# rpm: 20000\nt,step,tip_le_normal\n0,0,1\n1e-6,1,2\n2e-6,2,3\n",
                              "h.csv", 3);
  EXPECT_EQ(s.metadata.at("rpm"), "20000");
  EXPECT_EQ(s.names, (std::vector<std::string>{"step", "tip_le_normal"}));
  EXPECT_DOUBLE_EQ(s.column("tip_le_normal")[2], 3);
  EXPECT_FALSE(s.resampled);
  EXPECT_NEAR(s.dt, 1e-6, 1e-18);
}

TEST(Series, BadInputGivesOneLineErrorNamingFileAndProblem) {
  EXPECT_NE(error_of("t,a\n0,1\n1,nan\n2,3\n").find("history.csv:3: column 'a' is not a finite number"),
            std::string::npos);
  EXPECT_NE(error_of("t,a\n0,1\n2,1\n1,3\n").find("t not increasing"), std::string::npos);
  EXPECT_NE(error_of("t,a\n0,1\n1,2\n").find("signal too short"), std::string::npos);
  EXPECT_NE(error_of("t,a\n0,1\n1\n2,3\n").find("expected 2 fields"), std::string::npos);
  EXPECT_NE(error_of("time,a\n0,1\n").find("first column must be 't'"), std::string::npos);
  for (const auto& text : {"t,a\n0,1\n1,nan\n2,3\n", "t,a\n0,1\n2,1\n1,3\n"})
    EXPECT_EQ(error_of(text).find('\n'), std::string::npos);
  const auto s = parse_series("t,a\n0,1\n1,2\n2,3\n", "runs/x/history.csv", 3);
  try {
    (void)s.column("tip_le_normal");
    FAIL() << "missing column accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("runs/x/history.csv: no column 'tip_le_normal' (columns: a)"),
              std::string::npos);
  }
}

TEST(Series, NonUniformTimeIsResampledAccurately) {
  auto sig = synthetic::two_mode_signal();
  sig.noise = 0;
  std::vector<double> t{0};
  for (int i = 1; t.back() < 0.004; ++i) t.push_back(t.back() + sig.dt * (i % 3 == 0 ? 1.4 : 0.8));
  const auto s = parse_series(sig.csv(t), "jittered.csv");
  EXPECT_TRUE(s.resampled);
  const auto& x = s.column("tip_le_normal");
  double worst = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    double exact = sig.offset;
    for (const auto& m : sig.modes) exact += sig.mode_value(m, s.t[i]);
    worst = std::max(worst, std::abs(x[i] - exact));
  }
  EXPECT_LT(worst, 1e-4 * 3e-4);  // cubic spline: far below the 1e-3 relative tolerance compare uses
}
