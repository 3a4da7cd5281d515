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

// More than 64 elements around one node (a user's .vtu with a pole, e.g. collapsed hexahedra around an axis): the
// greedy colouring kept one 64-bit mask per node and shifted 1 by 64 for the 65th colour (undefined behaviour,
// reported by UBSan; on x86 it set bit 0, so the 66th element got colour 64 again and the colouring was invalid:
// a data race in the threaded scatter).
TEST(Coloring, MoreThanSixtyFourElementsAroundOneNode) {
  HexMesh pole;
  const int n = 70;
  pole.x.assign(1 + 7 * n, 0.0);
  pole.y.assign(1 + 7 * n, 0.0);
  pole.z.assign(1 + 7 * n, 0.0);
  for (int e = 0; e < n; ++e) {
    pole.connectivity.push_back(0);  // every element shares node 0
    for (int i = 0; i < 7; ++i) pole.connectivity.push_back(1 + 7 * e + i);
  }
  pole.block.assign(n, 0);
  pole.block_names = {"blade"};
  const Coloring c(pole, {});
  EXPECT_EQ(c.num_colors(), n);
  EXPECT_TRUE(c.is_valid(pole));
  Index total = 0;
  for (int k = 0; k < c.num_colors(); ++k) total += c.size(k);
  EXPECT_EQ(total, n);
}
