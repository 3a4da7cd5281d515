// Mesh pictures: boundary extraction of a block of hexahedra, the camera axes, a rendered view and the tip section.
#include <gtest/gtest.h>

#include <cmath>

#include "render/mesh_view.hpp"

using namespace tamale::render;

namespace {
// nx x ny x nz hexahedra on a box of size lx x ly x lz (VTK node order).
HexMesh box_mesh(int nx, int ny, int nz, double lx, double ly, double lz) {
  HexMesh m;
  const auto id = [&](int i, int j, int k) { return (k * (ny + 1) + j) * (nx + 1) + i; };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) m.points.push_back({lx * i / nx, ly * j / ny, lz * k / nz});
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        m.hexes.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                           id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
  return m;
}
}  // namespace

TEST(MeshView, BoundaryFacesOfABlockAreItsSurfaceQuads) {
  const HexMesh m = box_mesh(4, 2, 3, 1, 1, 1);
  EXPECT_EQ(boundary_faces(m).size(), static_cast<std::size_t>(2 * (4 * 2 + 2 * 3 + 4 * 3)));
}

TEST(MeshView, AxesFollowTheExtents) {
  const HexMesh m = box_mesh(4, 1, 8, 0.05, 0.005, 0.1);  // chord x, thickness y, span z
  const MeshAxes a = mesh_axes(m);
  EXPECT_NEAR(a.span[2], 1.0, 1e-9);
  EXPECT_NEAR(a.chord[0], 1.0, 1e-9);
  EXPECT_NEAR(std::abs(a.thickness[1]), 1.0, 1e-9);
}

TEST(MeshView, RendersTheBladeInTheMiddleOnWhite) {
  const HexMesh m = box_mesh(6, 2, 10, 0.05, 0.005, 0.1);
  MeshViewSpec spec;
  spec.width = 400;
  spec.height = 300;
  const Image img = render_mesh(m, spec);
  ASSERT_EQ(img.width(), 400);
  ASSERT_EQ(img.height(), 300);
  EXPECT_EQ(img.at(2, 2), (Rgba{255, 255, 255, 255}));
  const Rgba centre = img.at(200, 150);
  EXPECT_FALSE(centre.r == 255 && centre.g == 255 && centre.b == 255);
}

TEST(MeshView, FieldSizeMismatchAndBadIdsThrow) {
  HexMesh m = box_mesh(1, 1, 1, 1, 1, 1);
  MeshViewSpec spec;
  spec.point_field = {1.0, 2.0};
  EXPECT_THROW(render_mesh(m, spec), std::invalid_argument);
  m.hexes[0][3] = 99;
  EXPECT_THROW(boundary_faces(m), std::invalid_argument);
}

TEST(MeshView, TipSectionHasTheTopLayerFaces) {
  const HexMesh m = box_mesh(6, 2, 10, 0.05, 0.005, 0.1);
  const auto polys = tip_section(m, 100.0, {}).polygons;
  ASSERT_EQ(polys.size(), 12u);
  for (const auto& p : polys) {
    ASSERT_EQ(p.points.size(), 4u);
    for (const auto& q : p.points) {
      EXPECT_GE(q[0], -1e-9);
      EXPECT_LE(q[0], 5.0 + 1e-9);  // chord in cm
      EXPECT_LE(std::abs(q[1]), 0.5 + 1e-9);  // thickness in cm
    }
  }
}

TEST(MeshView, TipSectionAboutARotationAxisUsesTheOuterCylinder) {
  // One ring sector of hexahedra between r = 1 and r = 2 about z: only the r = 2 faces are the tip.
  HexMesh m;
  const int n = 4;
  for (int k = 0; k <= 1; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= 1; ++i) {
        const double r = 1.0 + i, th = 0.1 * j;
        m.points.push_back({r * std::cos(th), r * std::sin(th), 0.3 * k});
      }
  const auto id = [&](int i, int j, int k) { return (k * (n + 1) + j) * 2 + i; };
  for (int j = 0; j < n; ++j)
    m.hexes.push_back({id(0, j, 0), id(1, j, 0), id(1, j + 1, 0), id(0, j + 1, 0), id(0, j, 1), id(1, j, 1),
                       id(1, j + 1, 1), id(0, j + 1, 1)});
  const SectionView v = tip_section(m, 1.0, {}, 2);
  ASSERT_EQ(v.polygons.size(), static_cast<std::size_t>(n));
  for (const auto& p : v.polygons)
    for (const auto& q : p.points) {
      EXPECT_GE(q[0], -1e-12);
      EXPECT_LE(q[0], 0.3 + 1e-12);
      EXPECT_LE(q[1], 2.0 * 0.1 * n + 1e-9);  // r_max * theta
    }
}
