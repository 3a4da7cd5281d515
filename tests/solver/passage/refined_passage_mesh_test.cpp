// The refined passage (fluid.mesh.refine = 2) of issue 12's mesh-dependence study. It used to break down within three
// steps at CFL 0.9 (step 3, t = 1.75e-7 s, with time.cfl_start/cfl_ramp_s at 0.185 ms) in the cells that carry the
// blade-tip trailing edge downstream: refinement divided the 0.23 mm blunt edge into four cells of 0.064 mm, whose
// eq.-(11) shock viscosity (length V^{1/3} = 6-8 times the cell's width V/A_max) diffuses across the thin direction
// faster than the explicit step allows, and the fluid nodes on the edge face between its corners, held by those thin
// cells alone, slide along the face in a growing odd-even oscillation (cases/transonic-rotor/passage-refinement.md).
// When refining, the generator now puts one cell across each blunt edge (PassageSpec::edge_cells = 0, automatic): no
// fluid node between the edge corners, and no cell of the refined passage thinner, or longer in its q length against
// its width, than on the unrefined passage.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "solver/element/hex8.hpp"
#include "solver/mesh/passage_generator.hpp"

namespace tamale::test {
namespace {

// Per air element: the characteristic length V/A_max (the time step's, paper p. 5) and V^{1/3} (the shock
// viscosity's and eq. (15)'s length); the worst of each over the block.
struct AirCells {
  Index elements = 0;
  double shortest = INFINITY;      ///< min V/A_max [m]
  double worst_q_ratio = 0;        ///< max V^{1/3} / (V/A_max)
  double shortest_at_te = INFINITY;  ///< min V/A_max of the cells on the trailing edge
  MeshQuality quality;
};

AirCells air_cells(const PassageSpec& ps) {
  const HexMesh m = generate_passage(BladeConfig{}, MeshConfig{}, ps);
  AirCells out;
  std::vector<char> at_te(m.num_elements(), 0);
  for (const FaceRef& f : m.face_sets.at("air_trailing_edge")) at_te[f.element] = 1;
  for (Index e = 0; e < m.num_elements(); ++e) {
    if (m.block[e] != 1) continue;
    ++out.elements;
    hex8::Nodal x, y, z;
    for (int k = 0; k < 8; ++k) {
      const Index n = m.connectivity[8 * static_cast<std::size_t>(e) + k];
      x[k] = m.x[n];
      y[k] = m.y[n];
      z[k] = m.z[n];
    }
    hex8::Geometry g;
    hex8::compute_geometry(x, y, z, g);
    const double len = hex8::characteristic_length(g);
    out.shortest = std::min(out.shortest, len);
    out.worst_q_ratio = std::max(out.worst_q_ratio, std::cbrt(g.volume) / len);
    if (at_te[e]) out.shortest_at_te = std::min(out.shortest_at_te, len);
  }
  out.quality = block_quality(m).at(1).quality;
  return out;
}

// The refined passage's cells are no worse than the unrefined passage's (which runs at CFL 0.9) where it matters for
// the breakdown: the q length against the width, V^{1/3}/(V/A_max), at most the default's (the shock viscosity's
// diffusion number across a thin cell, per step at a given acoustic Courant number, scales with it: 3.3 against 7.0);
// the shortest characteristic length, over the whole block and at the trailing edge, at least the default's (1.5
// times, measured: the edge cells are now as wide as the blunt edge, 0.23 mm at the tip, and no longer set the step);
// the aspect ratio at most the default's; the scaled Jacobian above 0.35 (0.41 on both, the H-grid beside the
// staggered tip, away from the edges). The old division (edge_cells = 4 = nt x refine, the mesh that broke down)
// fails all of the first three: trailing-edge cells 0.38 of the default's, q ratio 8.0. And no air node lies on an
// edge face between its corners (the nodes that oscillated): the trailing-edge node set is the two corner lines.
TEST(RefinedPassage, EdgeCellsNoThinnerThanOnTheDefaultPassage) {
  const AirCells d = air_cells(PassageSpec{});
  PassageSpec r2;
  r2.refine = 2;
  const AirCells r = air_cells(r2);
  PassageSpec old = r2;
  old.edge_cells = 4;
  const AirCells o = air_cells(old);
  auto show = [](const char* name, const AirCells& c) {
    std::printf("%s: %ld air, shortest V/A_max %.3e m (trailing edge %.3e), max V^(1/3)/(V/A_max) %.2f, aspect %.1f, "
                "scaled Jacobian %.3f\n", name, static_cast<long>(c.elements), c.shortest, c.shortest_at_te,
                c.worst_q_ratio, c.quality.max_aspect_ratio, c.quality.min_scaled_jacobian);
  };
  show("default", d);
  show("refine 2", r);
  show("refine 2, 4 cells across the edges (before)", o);
  EXPECT_LE(r.worst_q_ratio, d.worst_q_ratio);
  EXPECT_GE(r.shortest, d.shortest);
  EXPECT_GE(r.shortest_at_te, d.shortest_at_te);
  EXPECT_LE(r.quality.max_aspect_ratio, d.quality.max_aspect_ratio);
  EXPECT_GT(r.quality.min_scaled_jacobian, 0.35);
  // 19 span x 2 x (28 x 2 axial x (14 + 1 + 14) pitchwise, less the blade's 28 x 1): 60,648 (63,840 before).
  EXPECT_EQ(r.elements, 38 * (56 * 29 - 28));
  EXPECT_GT(o.worst_q_ratio, d.worst_q_ratio);
  EXPECT_LT(o.shortest, 0.5 * d.shortest);
  EXPECT_LT(o.shortest_at_te, 0.5 * d.shortest_at_te);
  const HexMesh m = generate_passage(BladeConfig{}, MeshConfig{}, r2);
  EXPECT_EQ(m.node_set("air_trailing_edge").size(), 2u * (38 + 1));
  EXPECT_EQ(m.node_set("air_leading_edge").size(), 2u * (38 + 1));
  PassageSpec r3;
  r3.refine = 3;
  EXPECT_NO_THROW(generate_passage(BladeConfig{}, MeshConfig{}, r3));  // validates: no inverted element
}

// edge_cells = 0 only acts when refining: the default passage (refine 1) is the blade's 2 cells, the same mesh bit for
// bit as with edge_cells = 2.
TEST(RefinedPassage, DefaultPassageUnchanged) {
  PassageSpec a, b;
  b.edge_cells = 2;
  const HexMesh ma = generate_passage(BladeConfig{}, MeshConfig{}, a), mb = generate_passage(BladeConfig{}, MeshConfig{}, b);
  ASSERT_EQ(ma.num_nodes(), mb.num_nodes());
  EXPECT_EQ(ma.x, mb.x);
  EXPECT_EQ(ma.y, mb.y);
  EXPECT_EQ(ma.z, mb.z);
  EXPECT_EQ(ma.connectivity, mb.connectivity);
  EXPECT_EQ(ma.face_sets.at("air_trailing_edge").size(), mb.face_sets.at("air_trailing_edge").size());
}

}  // namespace
}  // namespace tamale::test
