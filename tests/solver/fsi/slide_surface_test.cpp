// The slide surface (solver/fsi/slide_surface.hpp, eq. 19) on small hand-built surfaces: the coincident pair obeys
// eq. (19) with its typo corrected; non-coincident slaves meet the constraint and the impulses are equal and opposite
// (normal momentum exchanged exactly); in the rotating frame the impulses do no net work (no energy pumped by the
// Coriolis solve); slaves follow the moved surface across face edges; a slave off its master is an input error.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "solver/core/error.hpp"
#include "solver/fsi/slide_surface.hpp"

namespace {

using tamale::Index;

// Two master quads side by side in the plane z = 0 (nodes 0..5), the slaves above them from node 6 on.
struct Patch {
  std::vector<double> x{0, 1, 2, 0, 1, 2}, y{0, 0, 0, 1, 1, 1}, z{0, 0, 0, 0, 0, 0};
  tamale::SlideSurfaceSpec spec;
  Patch() {
    spec.sides.push_back({"patch", {{0, 1, 4, 3}, {1, 2, 5, 4}}, {}});
  }
  Index add_slave(double px, double py, double pz = 0.0) {
    x.push_back(px);
    y.push_back(py);
    z.push_back(pz);
    const Index n = static_cast<Index>(x.size()) - 1;
    spec.sides[0].slaves.push_back(n);
    return n;
  }
};

// Warps the patch's faces and adds `count` slaves at random points of the bilinear surface (z interpolated on the
// face each falls in).
void add_warped_slaves(Patch& p, std::mt19937& rng, int count) {
  p.z = {0, 0.1, 0, 0.05, -0.1, 0.02};
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (int k = 0; k < count; ++k) {
    const double px = 2 * u(rng), py = u(rng);
    const int f = px < 1 ? 0 : 1;
    const double xi = (px - f) * 2 - 1, eta = py * 2 - 1;
    const int q[2][4] = {{0, 1, 4, 3}, {1, 2, 5, 4}};
    const double phi[4] = {0.25 * (1 - xi) * (1 - eta), 0.25 * (1 + xi) * (1 - eta), 0.25 * (1 + xi) * (1 + eta),
                           0.25 * (1 - xi) * (1 + eta)};
    double pz = 0;
    for (int j = 0; j < 4; ++j) pz += phi[j] * p.z[q[f][j]];
    p.add_slave(px, py, pz);
  }
}

// Mobility of free nodes of mass m: (I + cJ)⁻¹ / m, J v = ẑ × v (rotating_frame.hpp); c = 0 without rotation.
tamale::MobilityFn free_nodes(const std::vector<double>& mass, double c) {
  return [&mass, c](Index k, double (&b)[9]) {
    const double d = 1.0 / (1.0 + c * c), im = 1.0 / mass[k];
    const double full[9] = {d, c * d, 0, -c * d, d, 0, 0, 0, 1};
    for (int i = 0; i < 9; ++i) b[i] = full[i] * im;
  };
}

TEST(SlideSurface, CoincidentPairMovesAsOneBodyNormalToTheSurface) {
  Patch p;
  for (int i = 0; i < 6; ++i) p.add_slave(p.x[i], p.y[i]);
  tamale::SlideSurface s(p.spec, p.x.data(), p.y.data(), p.z.data());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> mass(12), vx(12), vy(12), vz(12);
  for (int i = 0; i < 12; ++i) {
    mass[i] = i < 6 ? 10.0 + i : 0.1 * (i - 5);
    vx[i] = u(rng);
    vy[i] = u(rng);
    vz[i] = u(rng);
  }
  const std::vector<double> v0x = vx, v0y = vy, v0z = vz;
  ASSERT_TRUE(s.correct_velocity(p.x.data(), p.y.data(), p.z.data(), v0x.data(), v0y.data(), v0z.data(), vx.data(),
                                 vy.data(), vz.data(), free_nodes(mass, 0.0)));
  for (int m = 0; m < 6; ++m) {
    const int sl = m + 6;
    // The surface normal is +z: eq. (19), a_n = (M_s a_s + M_m a_m)·n / (M_s + M_m), here on velocities.
    const double vn = (mass[sl] * v0z[sl] + mass[m] * v0z[m]) / (mass[sl] + mass[m]);
    EXPECT_NEAR(vz[sl], vn, 1e-14);
    EXPECT_NEAR(vz[m], vn, 1e-14);
    EXPECT_EQ(vx[sl], v0x[sl]);  // tangential motion free (inviscid)
    EXPECT_EQ(vy[m], v0y[m]);
  }
  const auto sum = s.last_impulse_sum();
  EXPECT_NEAR(sum[2], 0.0, 1e-15);
}

TEST(SlideSurface, NonCoincidentSlavesMeetTheConstraintAndExchangeMomentumExactly) {
  Patch p;
  std::mt19937 rng(3);
  add_warped_slaves(p, rng, 9);
  tamale::SlideSurface s(p.spec, p.x.data(), p.y.data(), p.z.data());
  const std::size_t nn = p.x.size();
  std::vector<double> mass(nn), vx(nn), vy(nn), vz(nn);
  std::uniform_real_distribution<double> v(-1, 1);
  for (std::size_t i = 0; i < nn; ++i) {
    mass[i] = i < 6 ? 5.0 : 0.3;
    vx[i] = v(rng);
    vy[i] = v(rng);
    vz[i] = v(rng);
  }
  double p0[3] = {0, 0, 0};
  for (std::size_t i = 0; i < nn; ++i) {
    p0[0] += mass[i] * vx[i];
    p0[1] += mass[i] * vy[i];
    p0[2] += mass[i] * vz[i];
  }
  const std::vector<double> v0x = vx, v0y = vy, v0z = vz;
  ASSERT_TRUE(s.correct_velocity(p.x.data(), p.y.data(), p.z.data(), v0x.data(), v0y.data(), v0z.data(), vx.data(),
                                 vy.data(), vz.data(), free_nodes(mass, 0.0)));
  // Every row: the slave's normal velocity is the master point's (to round-off of the sparse solve).
  for (std::size_t r = 0; r < s.rows(); ++r) {
    const auto& pt = s.points()[r];
    const int q[2][4] = {{0, 1, 4, 3}, {1, 2, 5, 4}};
    const double xi = pt.xi, eta = pt.eta;
    const double phi[4] = {0.25 * (1 - xi) * (1 - eta), 0.25 * (1 + xi) * (1 - eta), 0.25 * (1 + xi) * (1 + eta),
                           0.25 * (1 - xi) * (1 + eta)};
    double um[3] = {0, 0, 0};
    for (int j = 0; j < 4; ++j) {
      um[0] += phi[j] * vx[q[pt.face][j]];
      um[1] += phi[j] * vy[q[pt.face][j]];
      um[2] += phi[j] * vz[q[pt.face][j]];
    }
    const Index sl = s.row_slave(r);
    const auto n = s.last_normal(r);
    const double gap = n[0] * (vx[sl] - um[0]) + n[1] * (vy[sl] - um[1]) + n[2] * (vz[sl] - um[2]);
    EXPECT_NEAR(gap, 0.0, 1e-13) << "row " << r;
  }
  double p1[3] = {0, 0, 0};
  for (std::size_t i = 0; i < nn; ++i) {
    p1[0] += mass[i] * vx[i];
    p1[1] += mass[i] * vy[i];
    p1[2] += mass[i] * vz[i];
  }
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(p1[d], p0[d], 1e-13) << "momentum component " << d;
  EXPECT_GT(s.last_master_impulse_norm(), 0.0);
}

// The coupled rows' system K λ = −g solved iteratively (the default) and by the sparse LU gives the same velocities
// to round-off, on the warped patch with light slaves on heavy masters (the air on the blade: the iterative solve
// converges, no LU) and with slaves 100 times heavier than their masters, in the rotating frame (K not symmetric).
TEST(SlideSurface, IterativeSolveMatchesTheSparseLu) {
  for (const double slave_mass : {0.01, 500.0}) {
    Patch p;
    std::mt19937 rng(11);
    add_warped_slaves(p, rng, 12);
    const std::size_t nn = p.x.size();
    std::vector<double> mass(nn), vx(nn), vy(nn), vz(nn);
    std::uniform_real_distribution<double> v(-1, 1);
    for (std::size_t i = 0; i < nn; ++i) {
      mass[i] = i < 6 ? 5.0 : slave_mass;
      vx[i] = v(rng);
      vy[i] = v(rng);
      vz[i] = v(rng);
    }
    std::vector<double> out[2][3];
    long direct[2] = {0, 0};
    for (int solver = 0; solver < 2; ++solver) {
      tamale::SlideSurfaceSpec spec = p.spec;
      spec.iterative_solve = solver == 0;
      tamale::SlideSurface s(spec, p.x.data(), p.y.data(), p.z.data());
      std::vector<double> wx = vx, wy = vy, wz = vz;
      ASSERT_TRUE(s.correct_velocity(p.x.data(), p.y.data(), p.z.data(), vx.data(), vy.data(), vz.data(), wx.data(),
                                     wy.data(), wz.data(), free_nodes(mass, 0.05)));
      out[solver][0] = wx, out[solver][1] = wy, out[solver][2] = wz;
      direct[solver] = s.direct_solves();
    }
    EXPECT_EQ(direct[1], 1);  // the LU path solved it
    if (slave_mass < 1.0) {
      EXPECT_EQ(direct[0], 0) << "light slaves: the iterative solve converges";
    }
    for (int d = 0; d < 3; ++d)
      for (std::size_t i = 0; i < nn; ++i)
        EXPECT_NEAR(out[0][d][i], out[1][d][i], 1e-13) << "slave mass " << slave_mass << ", node " << i << ", axis " << d;
  }
}

TEST(SlideSurface, ImpulsesDoNoNetWorkInTheRotatingFrame) {
  // A slave on a master face, both moving tangentially with equal normal velocity (the constraint holds at t^n); a
  // large normal load on the slave (a supported pressure or centrifugal force) and the time-centred Coriolis solve at
  // ωΔt = 0.05: the impulses on slave and master must cancel in work (λ · g⁻ / 2 = 0).
  Patch p;
  for (int i = 0; i < 6; ++i) p.add_slave(p.x[i], p.y[i]);
  tamale::SlideSurface s(p.spec, p.x.data(), p.y.data(), p.z.data());
  const double c = 0.05, dt = 1e-3;
  std::vector<double> mass(12);
  for (int i = 0; i < 12; ++i) mass[i] = i < 6 ? 7.0 : 0.2;
  std::vector<double> v0x(12), v0y(12), v0z(12, 0.3);  // equal normal velocity: no gap
  for (int i = 0; i < 12; ++i) {
    v0x[i] = 1.0 + 0.1 * i;
    v0y[i] = -0.5 + 0.05 * i;
  }
  std::vector<double> vx(12), vy(12), vz(12);
  for (int i = 0; i < 12; ++i) {  // (I + cJ) v⁺ = v⁻ + Δt a − cJ v⁻, a = (0, 0, −1e3) on slaves
    const double ax = 0, ay = 0, az = i >= 6 ? -1e3 : 0.0;
    const double rx = v0x[i] + dt * ax + c * v0y[i], ry = v0y[i] + dt * ay - c * v0x[i];
    vx[i] = (rx + c * ry) / (1 + c * c);
    vy[i] = (ry - c * rx) / (1 + c * c);
    vz[i] = v0z[i] + dt * az;
  }
  ASSERT_TRUE(s.correct_velocity(p.x.data(), p.y.data(), p.z.data(), v0x.data(), v0y.data(), v0z.data(), vx.data(),
                                 vy.data(), vz.data(), free_nodes(mass, c)));
  const double w = s.last_master_work() + s.last_slave_work();
  std::printf("rotating frame: impulse work on masters %.6e J, on slaves %.6e J, net %.3e J\n", s.last_master_work(),
              s.last_slave_work(), w);
  EXPECT_NEAR(w, 0.0, 1e-13 * std::fabs(s.last_master_work()) + 1e-18);
  for (int m = 0; m < 6; ++m) EXPECT_NEAR(vz[m], vz[m + 6], 1e-14);
}

TEST(SlideSurface, SlavesFollowTheMovedSurfaceAcrossFaceEdges) {
  Patch p;
  const Index sl = p.add_slave(0.9, 0.5);
  tamale::SlideSurface s(p.spec, p.x.data(), p.y.data(), p.z.data());
  ASSERT_EQ(s.points()[0].face, 0);
  // The slave slides past the shared edge and off the (now lifted) surface; the surface moves up by 0.1.
  for (int i = 0; i < 6; ++i) p.z[i] += 0.1;
  p.x[sl] = 1.3;
  p.z[sl] = 0.25;
  s.project_positions(p.x.data(), p.y.data(), p.z.data());
  EXPECT_EQ(s.points()[0].face, 1);
  EXPECT_NEAR(p.z[sl], 0.1, 1e-14);
  EXPECT_NEAR(p.x[sl], 1.3, 1e-14);
}

// A blunt trailing edge in section: the wetted face A (z = 0, 0 <= x <= 1, normal +z) and the base B (x = 1,
// -0.2 <= z <= 0, normal +x, downstream) meeting at the convex corner line x = 1, z = 0. Slave 6 sits on the corner
// line, slave 7 on the base.
struct TrailingEdge {
  std::vector<double> x{0, 1, 1, 0, 1, 1, 1, 1}, y{0, 0, 1, 1, 0, 1, 0.5, 0.5}, z{0, 0, 0, 0, -0.2, -0.2, 0, -0.1};
  tamale::SlideSurfaceSpec spec;
  explicit TrailingEdge(bool leave) {
    spec.sides.push_back({"blade", {{0, 1, 2, 3}, {1, 4, 5, 2}}, {6, 7}});
    if (leave) spec.sides[0].trailing = {0, 1};
  }
};

// fsi.trailing_edge = "leave": the corner slave takes the wetted face's normal (not the area-weighted average with
// the base's) and, carried downstream past the corner, stays on the wetted face's extension instead of wrapping
// round onto the base; its rows still exchange normal momentum exactly; the base slave takes the base's own normal.
TEST(SlideSurface, TrailingFacesLetTheCornerSlaveLeaveAlongTheWettedFace) {
  for (const bool leave : {false, true}) {
    SCOPED_TRACE(leave ? "leave" : "wrap");
    TrailingEdge te(leave);
    tamale::SlideSurface s(te.spec, te.x.data(), te.y.data(), te.z.data());
    ASSERT_EQ(s.rows(), 2u);
    std::vector<double> mass(8, 1.0);
    mass[6] = mass[7] = 0.01;  // light slaves (air) on heavy masters (steel)
    std::vector<double> v0x(8, 0.0), v0y(8, 0.0), v0z(8, 0.0);
    v0x[6] = 300.0;  // the flow leaving the corner
    v0z[6] = 5.0;
    v0x[7] = 2.0;
    std::vector<double> vx = v0x, vy = v0y, vz = v0z;
    ASSERT_TRUE(s.correct_velocity(te.x.data(), te.y.data(), te.z.data(), v0x.data(), v0y.data(), v0z.data(), vx.data(),
                                   vy.data(), vz.data(), free_nodes(mass, 0.0)));
    const auto n_corner = s.last_normal(0), n_base = s.last_normal(1);
    if (leave) {  // the wetted face's normal exactly
      EXPECT_NEAR(n_corner[0], 0.0, 1e-15);
      EXPECT_NEAR(n_corner[2], 1.0, 1e-15);
    } else {  // the faces' area vectors summed: A's (0, 0, 1) and B's (0.2, 0, 0)
      EXPECT_NEAR(n_corner[0], 0.2 / std::sqrt(1.04), 1e-15);
      EXPECT_NEAR(n_corner[2], 1.0 / std::sqrt(1.04), 1e-15);
    }
    if (leave)  // the base slave: the base's own normal
      EXPECT_NEAR(n_base[0], 1.0, 1e-15);
    else  // halfway between the corner's averaged normal and the base's
      EXPECT_NEAR(n_base[0], (0.5 * 0.2 / std::sqrt(1.04) + 0.5) / std::hypot(0.5 * 0.2 / std::sqrt(1.04) + 0.5, 0.5 / std::sqrt(1.04)), 1e-15);
    // Constraint met and momentum exchanged exactly.
    const auto sum = s.last_impulse_sum();
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(sum[d], 0.0, 1e-14 * s.last_master_impulse_norm());
    for (std::size_t r = 0; r < 2; ++r) {
      const Index sl = s.row_slave(r);
      const auto n = s.last_normal(r);
      const auto& p = s.points()[r];
      double phi[4];
      tamale::face_weights(p.xi, p.eta, phi);
      const auto& f = te.spec.sides[0].faces[static_cast<std::size_t>(p.face)];
      double g = n[0] * vx[sl] + n[1] * vy[sl] + n[2] * vz[sl];
      for (int j = 0; j < 4; ++j) g -= phi[j] * (n[0] * vx[f[j]] + n[1] * vy[f[j]] + n[2] * vz[f[j]]);
      EXPECT_NEAR(g, 0.0, 1e-12) << "row " << r;
    }
    // Carried past the corner, downstream and a little down (nearer the base than the wetted face).
    te.x[6] = 1.1;
    te.z[6] = -0.05;
    s.project_positions(te.x.data(), te.y.data(), te.z.data());
    if (leave) {  // on the wetted face's extension, its normal offset taken out
      EXPECT_EQ(s.points()[0].face, 0);
      EXPECT_NEAR(te.x[6], 1.1, 1e-14);
      EXPECT_NEAR(te.z[6], 0.0, 1e-14);
    } else {  // wrapped round the corner onto the base
      EXPECT_EQ(s.points()[0].face, 1);
      EXPECT_NEAR(te.x[6], 1.0, 1e-14);
      EXPECT_NEAR(te.z[6], -0.05, 1e-14);
    }
  }
}

// A restart state of a "wrap" run (the corner slave on the base) continued with "leave": the row is re-found on the
// wetted face, from the slave's position, at the next projection.
TEST(SlideSurface, LeavingRowOnATrailingFaceInARestartStateIsReplaced) {
  TrailingEdge wrap(false), leave(true);
  tamale::SlideSurface a(wrap.spec, wrap.x.data(), wrap.y.data(), wrap.z.data());
  tamale::SlideSurface b(leave.spec, leave.x.data(), leave.y.data(), leave.z.data());
  wrap.x[6] = 1.05;
  wrap.z[6] = -0.06;
  a.project_positions(wrap.x.data(), wrap.y.data(), wrap.z.data());
  ASSERT_EQ(a.points()[0].face, 1);
  *b.restart_state() = *a.restart_state();
  b.restart_loaded();
  EXPECT_EQ(b.points()[0].face, 1);  // as written, until positions are at hand
  leave.x[6] = 1.02;                 // where the wrap run left it, moved on a little
  leave.z[6] = -0.06;
  b.project_positions(leave.x.data(), leave.y.data(), leave.z.data());
  EXPECT_EQ(b.points()[0].face, 0);
  EXPECT_NEAR(leave.x[6], 1.02, 1e-14);
  EXPECT_NEAR(leave.z[6], 0.0, 1e-14);
  EXPECT_EQ(b.points()[1].face, 1);  // the base slave stays on the base
}

TEST(SlideSurface, SlaveOffItsMasterIsAnInputErrorNamingNodeAndDistance) {
  Patch p;
  p.add_slave(0.5, 0.5, 0.0);
  p.add_slave(1.5, 0.5, 0.003);
  try {
    tamale::SlideSurface s(p.spec, p.x.data(), p.y.data(), p.z.data());
    FAIL() << "no error";
  } catch (const tamale::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("slave node 7"), std::string::npos) << m;
    EXPECT_NE(m.find("0.003"), std::string::npos) << m;
  }
}

}  // namespace
