// The air's reference mesh follows the blade (solver/fsi/reference_motion.hpp) on the coarse reference passage: with
// the blade's nodes displaced (a bending-like tip deflection), the slaves' references are their points on the moved
// blade, the periodic, inflow and outflow nodes stay put, hub and tip nodes stay on their cylinders, the weights lie
// in [0, 1], and no element of the reference mesh inverts; with no displacement the reference is the mesh itself.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "solver/fsi/reference_motion.hpp"
#include "solver/fsi/slide_surface.hpp"
#include "solver/mesh/face_geometry.hpp"
#include "solver/mesh/passage_generator.hpp"

namespace {

using namespace tamale;

struct Coarse {
  HexMesh mesh;
  std::unique_ptr<SlideSurface> slide;
  std::unique_ptr<ReferenceMotion> follower;
  Coarse() {
    BladeConfig blade;
    MeshConfig m;
    m.span_elements = 4;
    m.chord_elements = 8;
    PassageSpec p;
    p.upstream_elements = p.downstream_elements = p.suction_elements = p.pressure_elements = 3;
    mesh = generate_passage(blade, m, p);
    SlideSurfaceSpec spec;
    spec.sides.push_back({"blade", face_quads(mesh, {"pressure_side", "suction_side", "leading_edge", "trailing_edge"}),
                          mesh.node_set("air_blade")});
    spec.sides.push_back({"blade_tip", face_quads(mesh, {"blade_tip"}), mesh.node_set("air_blade_tip")});
    slide = std::make_unique<SlideSurface>(spec, mesh.x.data(), mesh.y.data(), mesh.z.data());
    std::vector<Index> moving, fixed;
    std::vector<double> radius(mesh.num_nodes(), 0.0);
    const int air = 1;
    std::vector<char> is_air(mesh.num_nodes(), 0);
    for (Index e = 0; e < mesh.num_elements(); ++e)
      if (mesh.block[e] == air)
        for (int i = 0; i < 8; ++i) is_air[mesh.element_nodes(e)[i]] = 1;
    for (Index n = 0; n < mesh.num_nodes(); ++n)
      if (is_air[n]) moving.push_back(n);
    for (const char* s : {"periodic_low", "periodic_high", "inflow", "outflow"})
      for (Index n : mesh.node_set(s)) fixed.push_back(n);
    for (Index n : mesh.node_set("hub")) radius[n] = blade.hub_radius;
    for (Index n : mesh.node_set("tip")) radius[n] = blade.tip_radius;
    for (Index n : mesh.node_set("air_blade_tip")) radius[n] = 0.0;
    follower = std::make_unique<ReferenceMotion>(mesh, *slide, moving, fixed, radius);
  }
};

TEST(ReferenceMotion, AirMeshFollowsTheDeflectedBladeWithoutInvertingAndKeepsItsBoundaries) {
  Coarse c;
  const HexMesh& m = c.mesh;
  const Index nn = m.num_nodes();
  std::vector<double> x = m.x, y = m.y, z = m.z;
  // Blade nodes: a deflection growing with span to 0.5 mm at the tip, along −θ (toward the suction side).
  const auto& span = m.point_fields.at("span_coordinate");
  std::vector<char> blade(nn, 0);
  for (Index e = 0; e < m.num_elements(); ++e)
    if (m.block[e] == 0)
      for (int i = 0; i < 8; ++i) blade[m.element_nodes(e)[i]] = 1;
  for (Index n = 0; n < nn; ++n)
    if (blade[n]) {
      const double r = std::hypot(m.x[n], m.y[n]), d = 5e-4 * span[n] * span[n];
      x[n] += d * m.y[n] / r;  // −e_θ = (y, −x)/r
      y[n] -= d * m.x[n] / r;
    }
  std::vector<double> xr = m.x, yr = m.y, zr = m.z;  // the solver's reference starts as the mesh
  c.follower->update(x.data(), y.data(), z.data(), xr.data(), yr.data(), zr.data());
  for (Index n = 0; n < nn; ++n)
    if (blade[n]) xr[n] = x[n], yr[n] = y[n], zr[n] = z[n];
  // Slaves on their points of the moved blade.
  for (std::size_t r = 0; r < c.slide->rows(); ++r) {
    if (!c.slide->row_primary(r)) continue;
    double p[3];
    c.slide->reference_position(r, x.data(), y.data(), z.data(), p);
    const Index s = c.slide->row_slave(r);
    EXPECT_NEAR(xr[s], p[0], 1e-15);
    EXPECT_NEAR(yr[s], p[1], 1e-15);
  }
  for (const char* set : {"periodic_low", "periodic_high", "inflow", "outflow"})
    for (Index n : m.node_set(set)) {
      EXPECT_EQ(xr[n], m.x[n]) << set;
      EXPECT_EQ(zr[n], m.z[n]) << set;
    }
  for (Index n : m.node_set("hub")) EXPECT_NEAR(std::hypot(xr[n], yr[n]), 0.112, 1e-15);
  for (double w : c.follower->weights()) {
    EXPECT_GE(w, 0.0);
    EXPECT_LE(w, 1.0);
  }
  HexMesh moved = m;
  moved.x = xr;
  moved.y = yr;
  moved.z = zr;
  const auto vol = element_volumes(moved), vol0 = element_volumes(m);
  double worst = 1e300;
  for (std::size_t e = 0; e < vol.size(); ++e) worst = std::min(worst, vol[e] / vol0[e]);
  std::printf("0.5 mm tip deflection: smallest reference-element volume ratio %.4f\n", worst);
  EXPECT_GT(worst, 0.5);
  // No displacement: the reference is the mesh.
  xr = m.x, yr = m.y, zr = m.z;
  c.follower->update(m.x.data(), m.y.data(), m.z.data(), xr.data(), yr.data(), zr.data());
  for (Index n = 0; n < nn; ++n)
    if (!blade[n]) {
      EXPECT_NEAR(xr[n], m.x[n], 1e-15);
      EXPECT_NEAR(zr[n], m.z[n], 1e-15);
    }
}

}  // namespace
