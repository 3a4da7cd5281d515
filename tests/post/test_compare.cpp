// tamale-post compare: identical runs pass; a run with one mode's damping changed fails and says which quantity.
#include <gtest/gtest.h>

#include "post/compare.hpp"
#include "post/report.hpp"
#include "tests/post/synthetic.hpp"

using namespace tamale::post;

TEST(Compare, IdenticalRunsPass) {
  const auto s = synthetic::two_mode_signal().series();
  const auto r = compare_runs(s, s);
  EXPECT_TRUE(r.ok());
  EXPECT_GE(r.checked.size(), 9U);  // one history column + 4 quantities per mode
}

TEST(Compare, ChangedDampingFailsWithAReadableDiff) {
  auto changed = synthetic::two_mode_signal();
  changed.modes[1].zeta = 0.022;
  const auto r = compare_runs(synthetic::two_mode_signal().series(), changed.series());
  EXPECT_FALSE(r.ok());
  const auto text = compare_markdown(r);
  EXPECT_NE(text.find("DIFFERENT"), std::string::npos);
  EXPECT_NE(text.find("| mode2 zeta (envelope) |"), std::string::npos);
  bool mode1_ok = false;
  for (const auto& d : r.checked) {
    if (d.quantity == "mode2 zeta (matrix pencil)") {
      EXPECT_FALSE(d.ok());
    }
    if (d.quantity == "mode1 frequency [Hz]") mode1_ok = d.ok();
  }
  EXPECT_TRUE(mode1_ok);
}

TEST(Compare, MissingColumnIsAProblem) {
  auto a = synthetic::two_mode_signal().series();
  auto b = a;
  a.names.push_back("tip_te_normal");
  a.columns.push_back(a.columns[0]);
  const auto r = compare_runs(a, b);
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.problems.size(), 1U);
  EXPECT_NE(r.problems[0].find("tip_te_normal"), std::string::npos);
}
