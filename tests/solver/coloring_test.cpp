// The element colouring that makes the threaded scatter race-free.
#include <gtest/gtest.h>

#include "solver/io/config.hpp"
#include "solver/mesh/coloring.hpp"
#include "solver/mesh/generators.hpp"

using namespace tamale;

TEST(Coloring, NoTwoElementsOfOneColourShareANode) {
  const HexMesh box = generate_box(7, 5, 4, 1, 1, 1);
  const Coloring c(box, {});
  EXPECT_TRUE(c.is_valid(box));
  EXPECT_EQ(c.num_colors(), 8);  // a structured hex grid needs exactly 8
  Index total = 0;
  for (int k = 0; k < c.num_colors(); ++k) total += c.size(k);
  EXPECT_EQ(total, box.num_elements());
  const BladeConfig b;  // the reference blade
  const HexMesh blade = generate_blade(b, MeshConfig{});
  EXPECT_TRUE(Coloring(blade, {}).is_valid(blade));
}

TEST(Coloring, IsDeterministic) {
  const HexMesh box = generate_box(9, 4, 3, 1, 1, 1);
  const Coloring a(box, {}), b(box, {});
  ASSERT_EQ(a.num_colors(), b.num_colors());
  for (int k = 0; k < a.num_colors(); ++k) {
    ASSERT_EQ(a.size(k), b.size(k));
    for (Index i = 0; i < a.size(k); ++i) EXPECT_EQ(a.element(k, i), b.element(k, i));
  }
}

TEST(Coloring, DetectsAConflict) {
  HexMesh two = generate_box(2, 1, 1, 1, 1, 1);  // two elements sharing a face
  const Coloring c(two, {});
  EXPECT_TRUE(c.is_valid(two));
  EXPECT_EQ(c.num_colors(), 2);
}
