// One-element math against independent answers: the 2x2x2 Gauss integral of the trilinear map (exact for det J and
// for ∫∇N dV of a hexahedron), and the defining properties of the B vectors and hourglass shapes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solver/element/hex8.hpp"

using namespace tamale;

namespace {

constexpr double kRef[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                               {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

struct Element {
  hex8::Nodal x, y, z;
};

Element distorted(unsigned seed, double amount) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  Element e;
  for (int i = 0; i < 8; ++i) {
    e.x[i] = 0.5 * (kRef[i][0] + 1) * 2.0 + u(rng);
    e.y[i] = 0.5 * (kRef[i][1] + 1) * 1.5 + u(rng);
    e.z[i] = 0.5 * (kRef[i][2] + 1) * 0.7 + u(rng);
  }
  return e;
}

// Gauss 2x2x2: volume and ∫ ∂N_I/∂x_j dV, computed from the isoparametric map directly.
void gauss_reference(const Element& e, double& volume, double (&b)[8][3]) {
  volume = 0;
  for (auto& r : b) r[0] = r[1] = r[2] = 0;
  const double g = 1.0 / std::sqrt(3.0);
  for (int a = 0; a < 8; ++a) {
    const double xi = kRef[a][0] * g, eta = kRef[a][1] * g, zeta = kRef[a][2] * g;
    double dn[8][3], j[3][3] = {};
    for (int i = 0; i < 8; ++i) {
      dn[i][0] = 0.125 * kRef[i][0] * (1 + kRef[i][1] * eta) * (1 + kRef[i][2] * zeta);
      dn[i][1] = 0.125 * kRef[i][1] * (1 + kRef[i][0] * xi) * (1 + kRef[i][2] * zeta);
      dn[i][2] = 0.125 * kRef[i][2] * (1 + kRef[i][0] * xi) * (1 + kRef[i][1] * eta);
      const double p[3] = {e.x[i], e.y[i], e.z[i]};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) j[r][c] += p[r] * dn[i][c];  // J_rc = ∂x_r/∂ξ_c
    }
    const double det = j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1]) - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0]) +
                       j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0]);
    double inv[3][3];  // (J⁻¹)_cr = ∂ξ_c/∂x_r
    inv[0][0] = (j[1][1] * j[2][2] - j[1][2] * j[2][1]) / det;
    inv[0][1] = (j[0][2] * j[2][1] - j[0][1] * j[2][2]) / det;
    inv[0][2] = (j[0][1] * j[1][2] - j[0][2] * j[1][1]) / det;
    inv[1][0] = (j[1][2] * j[2][0] - j[1][0] * j[2][2]) / det;
    inv[1][1] = (j[0][0] * j[2][2] - j[0][2] * j[2][0]) / det;
    inv[1][2] = (j[0][2] * j[1][0] - j[0][0] * j[1][2]) / det;
    inv[2][0] = (j[1][0] * j[2][1] - j[1][1] * j[2][0]) / det;
    inv[2][1] = (j[0][1] * j[2][0] - j[0][0] * j[2][1]) / det;
    inv[2][2] = (j[0][0] * j[1][1] - j[0][1] * j[1][0]) / det;
    volume += det;
    for (int i = 0; i < 8; ++i)
      for (int r = 0; r < 3; ++r) b[i][r] += det * (dn[i][0] * inv[0][r] + dn[i][1] * inv[1][r] + dn[i][2] * inv[2][r]);
  }
}

}  // namespace

TEST(Hex8, UnitCubeGeometry) {
  Element e;
  for (int i = 0; i < 8; ++i) {
    e.x[i] = 0.5 * (kRef[i][0] + 1);
    e.y[i] = 0.5 * (kRef[i][1] + 1);
    e.z[i] = 0.5 * (kRef[i][2] + 1);
  }
  hex8::Geometry g;
  hex8::compute_geometry(e.x, e.y, e.z, g);
  EXPECT_NEAR(g.volume, 1.0, 1e-15);
  EXPECT_NEAR(g.max_face_area, 1.0, 1e-15);
  EXPECT_NEAR(hex8::characteristic_length(g), 1.0, 1e-15);
  // On a parallelepiped each node gets a quarter of each of its three faces' outward area vectors (eq. 11's ΔS' n').
  EXPECT_NEAR(g.bx[0], -0.25, 1e-15);
  EXPECT_NEAR(g.by[6], 0.25, 1e-15);
}

TEST(Hex8, FaceIntegralsMatchGaussQuadratureOnDistortedElements) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Element e = distorted(seed, 0.25);
    hex8::Geometry g;
    hex8::compute_geometry(e.x, e.y, e.z, g);
    double v_ref, b_ref[8][3];
    gauss_reference(e, v_ref, b_ref);
    EXPECT_NEAR(g.volume, v_ref, 1e-13 * v_ref);
    for (int i = 0; i < 8; ++i) {
      EXPECT_NEAR(g.bx[i], b_ref[i][0], 1e-13);
      EXPECT_NEAR(g.by[i], b_ref[i][1], 1e-13);
      EXPECT_NEAR(g.bz[i], b_ref[i][2], 1e-13);
    }
  }
}

// hex8::volume (the x form alone) against the Gauss integral and compute_geometry's volume, on distorted elements and
// on the thin slab a face sweeps in one remap step (ale/advect.cpp): there the volume is 1e-6 of the face's size cubed,
// so round-off relative to that size shows.
TEST(Hex8, VolumeAloneMatchesGaussQuadratureAndTheFullGeometry) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Element e = distorted(seed, 0.3);
    double v_ref, b[8][3];
    gauss_reference(e, v_ref, b);
    hex8::Geometry g;
    hex8::compute_geometry(e.x, e.y, e.z, g);
    EXPECT_NEAR(hex8::volume(e.x, e.y, e.z), v_ref, 1e-13 * v_ref);
    EXPECT_NEAR(hex8::volume(e.x, e.y, e.z), g.volume, 1e-14 * v_ref);
  }
  for (unsigned seed = 1; seed <= 20; ++seed) {  // a warped face (5 % of its size out of plane) swept by 1e-6 of it
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.05, 0.05), w(0.5e-6, 1.5e-6);
    Element e;
    const double sx = 0.3 * u(rng), sy = 0.3 * u(rng);  // the sweep's tangential part
    for (int j = 0; j < 4; ++j) {
      const double fx = kRef[j][0] + u(rng), fy = kRef[j][1] + u(rng), fz = u(rng);
      e.x[j] = fx, e.y[j] = fy, e.z[j] = fz;
      const double d = w(rng);
      e.x[4 + j] = fx + sx * d, e.y[4 + j] = fy + sy * d, e.z[4 + j] = fz + d;
    }
    double v_ref, b[8][3];
    gauss_reference(e, v_ref, b);
    hex8::Geometry g;
    hex8::compute_geometry(e.x, e.y, e.z, g);
    EXPECT_GT(v_ref, 0.0);
    EXPECT_NEAR(hex8::volume(e.x, e.y, e.z), v_ref, 1e-8 * v_ref) << "seed " << seed;
    EXPECT_NEAR(hex8::volume(e.x, e.y, e.z), g.volume, 1e-8 * v_ref) << "seed " << seed;
  }
}

TEST(Hex8, BVectorsReproduceLinearFieldsAndTranslations) {
  const Element e = distorted(7, 0.3);
  hex8::Geometry g;
  hex8::compute_geometry(e.x, e.y, e.z, g);
  double sum[3] = {0, 0, 0}, xb[3][3] = {};
  for (int i = 0; i < 8; ++i) {
    sum[0] += g.bx[i];
    sum[1] += g.by[i];
    sum[2] += g.bz[i];
    const double p[3] = {e.x[i], e.y[i], e.z[i]}, b[3] = {g.bx[i], g.by[i], g.bz[i]};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) xb[r][c] += p[r] * b[c];
  }
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(sum[r], 0.0, 1e-14);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(xb[r][c], r == c ? g.volume : 0.0, 1e-13);
  }
}

TEST(Hex8, Table1HourglassVectorsAreOrthogonalToRigidAndLinearModes) {
  const double lin[4][8] = {{1, 1, 1, 1, 1, 1, 1, 1},
                            {-1, 1, 1, -1, -1, 1, 1, -1},
                            {-1, -1, 1, 1, -1, -1, 1, 1},
                            {1, 1, 1, 1, -1, -1, -1, -1}};
  for (int k = 0; k < 4; ++k) {
    for (int m = 0; m < 4; ++m) {
      double dot = 0, hh = 0;
      for (int i = 0; i < 8; ++i) {
        dot += hex8::kGamma[k][i] * lin[m][i];
        hh += hex8::kGamma[k][i] * hex8::kGamma[m][i];
      }
      EXPECT_EQ(dot, 0.0);
      EXPECT_EQ(hh, k == m ? 8.0 : 0.0);
    }
  }
}

TEST(Hex8, OrthogonalHourglassShapesAnnihilateLinearVelocityOnDistortedElements) {
  const Element e = distorted(11, 0.3);
  hex8::Geometry g;
  hex8::compute_geometry(e.x, e.y, e.z, g);
  double gamma[4][8];
  hex8::compute_hourglass_shapes<true>(e.x, e.y, e.z, g, gamma);
  for (int k = 0; k < 4; ++k) {
    double h = 0, h_raw = 0;
    for (int i = 0; i < 8; ++i) {
      const double v = 0.3 + 1.7 * e.x[i] - 0.4 * e.y[i] + 2.2 * e.z[i];  // any linear field
      h += v * gamma[k][i];
      h_raw += v * hex8::kGamma[k][i];
    }
    EXPECT_NEAR(h, 0.0, 1e-13);
    EXPECT_GT(std::fabs(h_raw), 1e-3);  // Table 1 Γ alone sees this field on a distorted element
  }
}
