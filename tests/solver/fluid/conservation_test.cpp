// Invariances of the ALE gas step on a fully periodic box: free-stream preservation on a distorted mesh whose nodes
// move (at random, and following a vibrating "blade" surface through fsi/reference_motion.hpp, as the air mesh of the
// coupled model does), and conservation of mass, momentum and total energy through Lagrange step + relaxation +
// advection with a random mesh motion.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>

#include "solver/fsi/reference_motion.hpp"
#include "solver/fsi/slide_surface.hpp"
#include "tests/solver/fluid/fluid_support.hpp"

namespace tamale::test {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A periodic box [0,1]³ whose interior is distorted by a smooth periodic displacement (boundaries still pair).
struct PeriodicBox {
  HexMesh mesh;
  std::unique_ptr<LagrangeSolver> solver;
  PeriodicBox(int n, double distortion) {
    mesh = generate_box(n, n, n, 1.0, 1.0, 1.0, [&](double& x, double& y, double& z) {
      const double dx = distortion * std::sin(kTwoPi * x) * std::sin(kTwoPi * y) * std::cos(kTwoPi * z);
      const double dy = distortion * std::sin(kTwoPi * y) * std::cos(kTwoPi * x) * std::sin(kTwoPi * z);
      const double dz = distortion * std::sin(kTwoPi * z) * std::sin(kTwoPi * x);
      x += dx;
      y += dy;
      z += dz;
    });
    FlowSetup flow;
    flow.blocks.push_back(air_block(mesh));
    flow.boundaries.periodic = pair_periodic_nodes(
        mesh, {{"xmin", "xmax", {0, {1, 0, 0}}}, {"ymin", "ymax", {0, {0, 1, 0}}}, {"zmin", "zmax", {0, {0, 0, 1}}}});
    solver = std::make_unique<LagrangeSolver>(mesh, std::vector<SolidBlock>{}, 0.0, std::move(flow));
  }
  std::array<double, 3> momentum() const {
    const auto& n = solver->nodes();
    std::array<double, 3> p{};
    for (Index i = 0; i < mesh.num_nodes(); ++i) {
      p[0] += n.mass[i] * n.cur.vx[i];
      p[1] += n.mass[i] * n.cur.vy[i];
      p[2] += n.mass[i] * n.cur.vz[i];
    }
    return p;
  }
  // Moves every reference position by a random displacement of up to `amp` (slaves follow their masters).
  void randomise_reference(std::mt19937& rng, double amp) {
    std::uniform_real_distribution<double> u(-amp, amp);
    for (Index i = 0; i < mesh.num_nodes(); ++i) {
      solver->reference_x()[i] = mesh.x[i] + u(rng);
      solver->reference_y()[i] = mesh.y[i] + u(rng);
      solver->reference_z()[i] = mesh.z[i] + u(rng);
    }
  }
};

// The free stream of the two tests below: ρ = 1, p = 1 (e = 2.5, γ = 1.4), u₀ oblique to the mesh.
constexpr double kU0[3] = {0.3, -0.2, 0.1};

void start_free_stream(LagrangeSolver& s, Index ne, Index nn) {
  s.initialize_gas(std::vector<double>(ne, 1.0), std::vector<double>(ne, 2.5), std::vector<double>(nn, kU0[0]),
                   std::vector<double>(nn, kU0[1]), std::vector<double>(nn, kU0[2]));
}

/// Largest departures from the free stream: |ρ − 1|, |p − 1| over the elements, |u − u₀| over the nodes.
struct FreeStreamError {
  double rho = 0, p = 0, u = 0;
};

FreeStreamError free_stream_error(const LagrangeSolver& s, Index ne, Index nn) {
  FreeStreamError err;
  for (Index e = 0; e < ne; ++e) {
    err.rho = std::max(err.rho, std::fabs(s.elements().mass[e] / s.elements().cur.volume[e] - 1.0));
    err.p = std::max(err.p, std::fabs(s.pressure(e) - 1.0));
  }
  const auto& c = s.nodes().cur;
  for (Index i = 0; i < nn; ++i)
    err.u = std::max({err.u, std::fabs(c.vx[i] - kU0[0]), std::fabs(c.vy[i] - kU0[1]), std::fabs(c.vz[i] - kU0[2])});
  return err;
}

TEST(GasAle, UniformFlowStaysUniformOnADistortedMovingPeriodicMesh) {
  PeriodicBox box(8, 0.03);
  LagrangeSolver& s = *box.solver;
  const Index ne = box.mesh.num_elements(), nn = box.mesh.num_nodes();
  start_free_stream(s, ne, nn);
  std::mt19937 rng(7);
  march(s, 1.0, 0.5, [&](double) { box.randomise_reference(rng, 0.01); });
  const FreeStreamError err = free_stream_error(s, ne, nn);
  std::printf("free stream after t = 1.0: max |rho-1| %.2e, |p-1| %.2e, |u-u0| %.2e\n", err.rho, err.p, err.u);
  EXPECT_LT(err.rho, 1e-12);
  EXPECT_LT(err.p, 1e-12);
  EXPECT_LT(err.u, 1e-12);
}

// Issue 11, "the air follows the blade": the same free stream, its reference mesh now moved by the coupled model's
// ReferenceMotion. A "blade" surface, the interior plane i = n/2 of the box (master faces; the air nodes on it its
// slaves), is prescribed to vibrate normal to itself, D = a sin(ωt) sin(πj/n) sin(πk/n) e_x, as a blade mode would; the
// air's reference follows it with the smooth weight that falls to zero at the (periodic) boundaries. The air does not
// see the plane (no constraint): what is tested is that relaxation and advection onto this moving reference keep a
// uniform flow uniform, to round-off, as the random motion above does. The displacement (a = 0.04 of the box,
// one cell of 8 is 0.125) and the frequency (ωt through three periods in the run) are large against a blade's.
TEST(GasAle, UniformFlowStaysUniformWhileTheAirMeshFollowsAVibratingSurface) {
  const int n = 8;
  PeriodicBox box(n, 0.03);
  LagrangeSolver& s = *box.solver;
  const HexMesh& m = box.mesh;
  const Index ne = m.num_elements(), nn = m.num_nodes();
  auto id = [&](int i, int j, int k) { return static_cast<Index>((k * (n + 1) + j) * (n + 1) + i); };
  // The surface's own (master) nodes: copies of the plane's nodes appended after the air's, in a mesh that only the
  // follower sees (a slide surface's masters and slaves are distinct nodes, as blade and air are).
  HexMesh with_surface = m;
  auto ghost = [&](int j, int k) { return nn + static_cast<Index>(k * (n + 1) + j); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j) {
      const Index p = id(n / 2, j, k);
      with_surface.x.push_back(m.x[p]);
      with_surface.y.push_back(m.y[p]);
      with_surface.z.push_back(m.z[p]);
    }
  SlideSurfaceSpec spec;
  SlideSurfaceSide side;
  side.name = "vibrating plane";
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) side.faces.push_back({ghost(j, k), ghost(j + 1, k), ghost(j + 1, k + 1), ghost(j, k + 1)});
  for (int k = 1; k < n; ++k)
    for (int j = 1; j < n; ++j) side.slaves.push_back(id(n / 2, j, k));
  spec.sides.push_back(side);
  SlideSurface surface(spec, with_surface.x.data(), with_surface.y.data(), with_surface.z.data());
  std::vector<char> is_fixed(nn, 0);
  std::vector<Index> fixed, moving;
  for (const char* b : {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"})
    for (Index i : m.node_set(b)) is_fixed[i] = 1;
  for (Index i = 0; i < nn; ++i) (is_fixed[i] ? fixed : moving).push_back(i);
  ReferenceMotion follower(with_surface, surface, moving, fixed, {});
  const double a = 0.04, omega = kTwoPi * 3.0;
  double t_now = 0;
  std::vector<double> sx = with_surface.x;  // the prescribed surface positions (only the masters' are read)
  double largest = 0;
  s.set_reference_motion([&](const double*, const double*, const double*, double* xr, double* yr, double* zr) {
    for (int k = 0; k <= n; ++k)
      for (int j = 0; j <= n; ++j)
        sx[ghost(j, k)] = with_surface.x[ghost(j, k)] + a * std::sin(omega * t_now) *
                                                       std::sin(std::numbers::pi * j / n) *
                                                       std::sin(std::numbers::pi * k / n);
    follower.update(sx.data(), with_surface.y.data(), with_surface.z.data(), xr, yr, zr);
    for (Index i = 0; i < nn; ++i) largest = std::max(largest, std::fabs(xr[i] - m.x[i]));
  });
  start_free_stream(s, ne, nn);
  march(s, 1.0, 0.5, [&](double t) { t_now = t; });
  const FreeStreamError err = free_stream_error(s, ne, nn);
  std::printf("free stream, mesh following a vibrating surface (largest reference shift %.3f): max |rho-1| %.2e, "
              "|p-1| %.2e, |u-u0| %.2e\n", largest, err.rho, err.p, err.u);
  EXPECT_GT(largest, 0.8 * a);  // the reference mesh did move by about the surface's amplitude (not a no-op)
  EXPECT_LT(err.rho, 1e-12);
  EXPECT_LT(err.p, 1e-12);
  EXPECT_LT(err.u, 1e-12);
}

TEST(GasAle, ClosedPeriodicBoxConservesMassMomentumAndTotalEnergy) {
  PeriodicBox box(8, 0.03);
  LagrangeSolver& s = *box.solver;
  const Index ne = box.mesh.num_elements(), nn = box.mesh.num_nodes();
  std::vector<double> rho(ne), e(ne), vx(nn), vy(nn), vz(nn);
  for (Index k = 0; k < ne; ++k) {
    const Index* c = box.mesh.element_nodes(k);
    double x = 0, y = 0, z = 0;
    for (int i = 0; i < 8; ++i) {
      x += 0.125 * box.mesh.x[c[i]];
      y += 0.125 * box.mesh.y[c[i]];
      z += 0.125 * box.mesh.z[c[i]];
    }
    rho[k] = 1.0 + 0.5 * std::exp(-40 * ((x - 0.5) * (x - 0.5) + (y - 0.5) * (y - 0.5) + (z - 0.5) * (z - 0.5)));
    e[k] = 2.5 / rho[k] * (1.0 + 0.3 * std::sin(kTwoPi * x));
  }
  for (Index i = 0; i < nn; ++i) {
    vx[i] = 0.3 + 0.2 * std::sin(kTwoPi * box.mesh.y[i]);
    vy[i] = 0.1 * std::cos(kTwoPi * box.mesh.z[i]);
    vz[i] = -0.2 + 0.1 * std::sin(kTwoPi * box.mesh.x[i]);
  }
  s.initialize_gas(rho, e, vx, vy, vz);
  const double m0 = s.gas_mass(), e0 = s.gas_internal_energy() + s.kinetic_energy();
  const auto p0 = box.momentum();
  std::mt19937 rng(11);
  double lost = 0;
  march(s, 1.0, 0.5, [&](double) {
    box.randomise_reference(rng, 0.02);
    lost += s.last_remap().kinetic_loss;
  });
  const auto p1 = box.momentum();
  const double dm = std::fabs(s.gas_mass() - m0) / m0;
  const double de = std::fabs(s.gas_internal_energy() + s.kinetic_energy() - e0) / e0;
  const double dp = std::max({std::fabs(p1[0] - p0[0]), std::fabs(p1[1] - p0[1]), std::fabs(p1[2] - p0[2])}) / m0;
  std::printf("closed box, random mesh motion: |dm|/m %.2e, |dp|/m %.2e m/s, |dE|/E %.2e (KE lost in remap and returned %.3e J of %.3e J)\n",
              dm, dp, de, lost, e0);
  EXPECT_LT(dm, 1e-13);
  EXPECT_LT(dp, 1e-13);
  EXPECT_LT(de, 1e-13);
  EXPECT_GT(lost, 0.0);  // the remap does dissipate (the test can tell an exact-but-trivial remap from this)
}

}  // namespace
}  // namespace tamale::test
