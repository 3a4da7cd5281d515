// Verification of structure.hourglass = "assumed_strain" (lagrange/hourglass.hpp, Belytschko–Bindeman ASQBI type)
// against independent answers: one rectangular element's bending and twisting energy in closed form, objectivity,
// the force as the energy's gradient, the distorted-mesh patch test, cantilever bending with 1, 2 and 4 layers
// against Euler–Bernoulli, strip torsion against Saint-Venant, the cantilever plate against Leissa, Southwell's
// rotating beam, free vibration without damping, and the reference blade at 20,000 rpm.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "solver/element/hex8.hpp"
#include "solver/driver.hpp"
#include "solver/lagrange/hourglass.hpp"
#include "solver/lagrange/lagrange_step.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/modal/modal.hpp"
#include "solver/time/dynamic_relaxation.hpp"
#include "test_support.hpp"

using namespace tamale;
using test::march;
using test::period_from_crossings;
using test::solid_block;

namespace {

constexpr double kE = 206e9, kRho = 7830;
constexpr HourglassKind kAS = HourglassKind::AssumedStrain;
constexpr double kRef[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                               {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

struct Element {
  hex8::Nodal x, y, z;
};

// Hourglass energy ½ ĝᵀKĝ of one element with nodal displacements (ux, uy, uz) from its undeformed shape, through
// the kernel's own pieces (orthogonal γ, co-rotational frame, Q̂ = ∂U/∂ĝ): U = ½ Σ Q̂ ĝ since Q̂ is linear in ĝ.
double hourglass_energy(const Element& e, const hex8::Nodal& ux, const hex8::Nodal& uy, const hex8::Nodal& uz,
                        const LinearElastic& mat) {
  hex8::Geometry g;
  hex8::compute_geometry(e.x, e.y, e.z, g);
  double gamma[4][8];
  hex8::compute_hourglass_shapes<true>(e.x, e.y, e.z, g, gamma);
  double h[3][4];
  compute_hourglass_rates(gamma, ux, uy, uz, h);  // displacements in place of rates: g = Σ u γ
  CorotationalFrame fr;
  compute_corotational_frame(e.x, e.y, e.z, g.volume, fr);
  const double zero[12] = {};
  double gh[12];
  hex8::Nodal fx, fy, fz;
  compute_assumed_strain_force(fr, gamma, h, 1.0, g.volume, AssumedStrainModuli::from(mat), zero, gh, fx, fy, fz);
  // f = −∂U/∂u, U quadratic: U = −½ Σ f·u.
  double u = 0;
  for (int i = 0; i < 8; ++i) u -= 0.5 * (fx[i] * ux[i] + fy[i] * uy[i] + fz[i] * uz[i]);
  return u;
}

Element box_element(double a, double b, double c) {  // half-lengths, centred at the origin
  Element e;
  for (int i = 0; i < 8; ++i) {
    e.x[i] = a * kRef[i][0];
    e.y[i] = b * kRef[i][1];
    e.z[i] = c * kRef[i][2];
  }
  return e;
}

}  // namespace

TEST(AssumedStrainElement, RectangularElementBendsAndTwistsExactly) {
  const double a = 0.004, b = 0.0025, c = 0.001, nu = 0.3, kappa = 0.7;
  const LinearElastic mat = LinearElastic::from_engineering(kE, nu, kRho);
  const double G = kE / (2 * (1 + nu)), L = 2 * a;
  const Element e = box_element(a, b, c);
  hex8::Nodal ux, uy, uz;
  // Beam bending about ŷ: u_x = κxz with the free Poisson contraction u_y = −νκyz (u_z's x², y², z² terms are
  // constant on the nodes: rigid). The single-point strain is zero, so all the energy is hourglass energy:
  // exactly ½ E I κ² L with I = (2b)(2c)³/12.
  for (int i = 0; i < 8; ++i) {
    ux[i] = kappa * e.x[i] * e.z[i];
    uy[i] = -nu * kappa * e.y[i] * e.z[i];
    uz[i] = 0;
  }
  const double beam = 0.5 * kE * (2 * b) * std::pow(2 * c, 3) / 12 * kappa * kappa * L;
  EXPECT_NEAR(hourglass_energy(e, ux, uy, uz, mat) / beam, 1.0, 1e-12);
  // Cylindrical plate bending (u_y held): ½ D κ² L per width, D = E t³ / 12(1 − ν²).
  for (int i = 0; i < 8; ++i) uy[i] = 0;
  EXPECT_NEAR(hourglass_energy(e, ux, uy, uz, mat) / (beam / (1 - nu * nu)), 1.0, 1e-12);
  // In-plane bending about ẑ (u_x = −κxy, free u_z = νκyz... held by nothing: the ξ-linear pair of ŷ, ẑ is free).
  for (int i = 0; i < 8; ++i) {
    ux[i] = -kappa * e.x[i] * e.y[i];
    uy[i] = 0;
    uz[i] = nu * kappa * e.y[i] * e.z[i];
  }
  const double beam_z = 0.5 * kE * (2 * c) * std::pow(2 * b, 3) / 12 * kappa * kappa * L;
  EXPECT_NEAR(hourglass_energy(e, ux, uy, uz, mat) / beam_z, 1.0, 1e-12);
  // Plate twist w = κxy (u_x = −κyz, u_y = −κxz): D(1 − ν) κ² per area, the exact Kirchhoff twisting energy.
  for (int i = 0; i < 8; ++i) {
    ux[i] = -kappa * e.y[i] * e.z[i];
    uy[i] = -kappa * e.x[i] * e.z[i];
    uz[i] = kappa * e.x[i] * e.y[i];
  }
  const double D = kE * std::pow(2 * c, 3) / (12 * (1 - nu * nu));
  EXPECT_NEAR(hourglass_energy(e, ux, uy, uz, mat) / (D * (1 - nu) * kappa * kappa * (2 * a) * (2 * b)), 1.0, 1e-12);
  // Torsion about x̂ with the thin-strip warping u_x = −θyz: ½ G J θ² L with J = (2b)(2c)³/3 (c ≪ b limit of the
  // element; here exact for the trilinear field, which is that limit's field).
  for (int i = 0; i < 8; ++i) {
    ux[i] = -kappa * e.y[i] * e.z[i];
    uy[i] = -kappa * e.x[i] * e.z[i];
    uz[i] = kappa * e.x[i] * e.y[i];
  }
  EXPECT_NEAR(hourglass_energy(e, ux, uy, uz, mat) / (0.5 * G * (2 * b) * std::pow(2 * c, 3) / 3 * kappa * kappa * L),
              1.0, 1e-12);
}

TEST(AssumedStrainElement, EnergyIsObjectiveAndForcesAreItsGradient) {
  const LinearElastic mat = LinearElastic::from_engineering(kE, 0.28, kRho);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  // A distorted element and a random nodal displacement.
  Element e;
  for (int i = 0; i < 8; ++i) {
    e.x[i] = 0.004 * kRef[i][0] + 0.0006 * u(rng);
    e.y[i] = 0.003 * kRef[i][1] + 0.0006 * u(rng);
    e.z[i] = 0.001 * kRef[i][2] + 0.0002 * u(rng);
  }
  hex8::Nodal ux, uy, uz;
  for (int i = 0; i < 8; ++i) {
    ux[i] = 1e-6 * u(rng);
    uy[i] = 1e-6 * u(rng);
    uz[i] = 1e-6 * u(rng);
  }
  const double u0 = hourglass_energy(e, ux, uy, uz, mat);
  EXPECT_GT(u0, 0.0);
  // Rotated rigidly (element and displacement): the same energy to round-off.
  const double th = 1.1, ph = 0.4;
  const double r[3][3] = {{std::cos(th), -std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph)},
                          {std::sin(th), std::cos(th) * std::cos(ph), -std::cos(th) * std::sin(ph)},
                          {0, std::sin(ph), std::cos(ph)}};
  Element er;
  hex8::Nodal rx, ry, rz;
  for (int i = 0; i < 8; ++i) {
    const double p[3] = {e.x[i], e.y[i], e.z[i]}, d[3] = {ux[i], uy[i], uz[i]};
    er.x[i] = r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2];
    er.y[i] = r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2];
    er.z[i] = r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2];
    rx[i] = r[0][0] * d[0] + r[0][1] * d[1] + r[0][2] * d[2];
    ry[i] = r[1][0] * d[0] + r[1][1] * d[1] + r[1][2] * d[2];
    rz[i] = r[2][0] * d[0] + r[2][1] * d[1] + r[2][2] * d[2];
  }
  EXPECT_NEAR(hourglass_energy(er, rx, ry, rz, mat) / u0, 1.0, 1e-12);
  // A linear displacement field adds nothing (γ is blind to it on any shape).
  hex8::Nodal lx = ux, ly = uy, lz = uz;
  for (int i = 0; i < 8; ++i) {
    lx[i] += 1e-5 * (0.3 * e.x[i] - 0.2 * e.y[i] + 0.9 * e.z[i]);
    ly[i] += 1e-5 * (0.5 * e.x[i] + 0.1 * e.z[i]);
    lz[i] += 1e-5 * (-0.4 * e.y[i] + 0.6 * e.z[i]);
  }
  EXPECT_NEAR(hourglass_energy(e, lx, ly, lz, mat) / u0, 1.0, 1e-9);
}

TEST(AssumedStrainPatch, LinearVelocityGivesUniformStressAndNoHourglassForceOnADistortedMesh) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  const int n = 4;
  const double h = 1.0 / n;
  const HexMesh mesh = generate_box(n, n, n, 1, 1, 1, [&](double& x, double& y, double& z) {
    auto inside = [](double v) { return v > 1e-12 && v < 1 - 1e-12; };
    if (inside(x)) x += u(rng) * h;
    if (inside(y)) y += u(rng) * h;
    if (inside(z)) z += u(rng) * h;
  });
  LagrangeSolver s(mesh, {solid_block(mesh, kE, 0.3, kRho, kAS)}, 0.0);
  const double g[3][3] = {{1.0, 0.3, -0.2}, {0.1, -0.5, 0.4}, {0.2, 0.0, 0.7}};  // velocity gradient [1/s]
  auto& nd = s.nodes();
  for (Index i = 0; i < nd.size(); ++i) {
    const double p[3] = {nd.cur.x[i], nd.cur.y[i], nd.cur.z[i]};
    nd.cur.vx[i] = g[0][0] * p[0] + g[0][1] * p[1] + g[0][2] * p[2];
    nd.cur.vy[i] = g[1][0] * p[0] + g[1][1] * p[1] + g[1][2] * p[2];
    nd.cur.vz[i] = g[2][0] * p[0] + g[2][1] * p[1] + g[2][2] * p[2];
    nd.mass[i] = 1e30;  // the velocity field stays the prescribed linear one
    nd.inv_mass[i] = 0.0;
  }
  const double dt = 1e-7;
  for (int step = 0; step < 3; ++step) ASSERT_TRUE(s.advance(dt, dt, 0.0));
  const ElementState& e = s.elements().cur;
  double fmax = 0, hmax = 0, gmax = 0;
  for (Index k = 1; k < mesh.num_elements(); ++k) {
    EXPECT_NEAR(e.sxx[k], e.sxx[0], 1e-9 * std::fabs(e.sxx[0]));
    EXPECT_NEAR(e.sxy[k], e.sxy[0], 1e-9 * std::fabs(e.sxx[0]));
  }
  for (double v : e.hourglass) gmax = std::max(gmax, std::fabs(v));
  for (Index i = 0; i < nd.size(); ++i) {
    fmax = std::max(fmax, std::fabs(nd.fx[i]));
    hmax = std::max({hmax, std::fabs(nd.hx[i]), std::fabs(nd.hy[i]), std::fabs(nd.hz[i])});
  }
  // Three steps: the mesh moves affinely, the field stays linear in every configuration, so the hourglass state and
  // forces are round-off (the hourglass amplitude per step is |v| Δt ≈ 1e-7 m; round-off 1e-16 of it).
  EXPECT_LT(hmax, 1e-9 * fmax);
  EXPECT_LT(gmax, 1e-12 * dt);
}

namespace {

// Euler–Bernoulli first mode shape of a clamped–free beam of length L.
double cantilever_mode(double x, double L) {
  const double beta = 1.875104069 / L, bx = beta * x;
  const double sigma = (std::sinh(beta * L) - std::sin(beta * L)) / (std::cosh(beta * L) + std::cos(beta * L));
  return std::cosh(bx) - std::cos(bx) - sigma * (std::sinh(bx) - std::sin(bx));
}

struct Cantilever {
  double f_eb = 0, f = 0;              // Euler–Bernoulli and measured first bending frequency [Hz]
  std::vector<double> t, w;            // tip deflection history
};

// Clamped–free beam (L along x, width b along y, thickness h along z) with assumed-strain hourglass control, launched
// in the Euler–Bernoulli mode shape; `periods` of the expected frequency are marched. Rotating (omega > 0): relaxed
// first (flapwise bending along the rotation axis z, rooted on the axis).
Cantilever cantilever(int nx, int nz, double nu, double omega, double periods) {
  const double L = 0.1, b = 0.01, h = 0.005;
  const HexMesh mesh = generate_box(nx, 1, nz, L, b, h);
  LagrangeSolver s(mesh, {solid_block(mesh, kE, nu, kRho, kAS)}, omega);
  for (Index i : mesh.node_set("xmin")) s.nodes().fixed[i] = 7;
  if (omega > 0) {
    bool ok = true;
    RelaxConfig rc;
    rc.max_time_s = 0.02;
    const RelaxationResult r = relax_dynamically(s, TimeStepController{0.9, 1.0, 1.1}, rc, ok);
    EXPECT_TRUE(ok && r.converged);
  }
  auto& n = s.nodes();
  for (Index i = 0; i < n.size(); ++i) n.cur.vz[i] = n.fixed[i] ? 0.0 : 0.05 * cantilever_mode(n.x0[i], L);
  const Index tip = mesh.node_set("xmax").front();
  Cantilever c;
  c.f_eb = 1.875104069 * 1.875104069 / (2 * std::numbers::pi * L * L) * std::sqrt(kE * h * h / (12 * kRho));
  march(s, periods / c.f_eb, [&](double time) {
    c.t.push_back(time);
    c.w.push_back(n.cur.z[tip] - n.z0[tip]);
  });
  c.f = 1.0 / period_from_crossings(c.t, c.w);
  return c;
}

}  // namespace

TEST(AssumedStrainBeam, OneTwoAndFourLayersBendLikeEulerBernoulli) {
  // Exact bending per element (no layering deficit: viscous control loses 1/4 of the stiffness with two layers).
  // ν = 0.3 with one element across the width: the Poisson contraction is free, so the beam is Euler–Bernoulli's.
  // Left: the along-span discretisation (20 elements, piecewise-constant curvature) and shear deformation
  // (h/L = 1/20: Timoshenko lowers f by ≈ 0.3 %). 2 % is the bound.
  for (int nz : {1, 2, 4}) {
    const Cantilever c = cantilever(10, nz, 0.3, 0.0, 2.6);
    std::printf("assumed-strain cantilever, %d layer(s): %.1f Hz, Euler-Bernoulli %.1f Hz (%+.2f %%)\n", nz, c.f, c.f_eb,
                100 * (c.f / c.f_eb - 1));
    EXPECT_NEAR(c.f / c.f_eb, 1.0, 0.02) << nz << " layers";
  }
}

TEST(AssumedStrainBeam, FreeVibrationIsUndamped) {
  // 30 ms of free vibration (12 periods): peak amplitudes fitted as A e^{−ζωt}; the stabilisation stores energy and
  // dissipates none, so ζ is the time integrator's (central difference: none) plus the fit's noise.
  const Cantilever c = cantilever(20, 1, 0.3, 0.0, 0.030 * 414.0);
  std::vector<double> tp, lp;  // |peak| times and log amplitudes (parabolic interpolation of the three samples)
  for (std::size_t i = 1; i + 1 < c.w.size(); ++i) {
    const double a = std::fabs(c.w[i - 1]), b = std::fabs(c.w[i]), d = std::fabs(c.w[i + 1]);
    if (b >= a && b > d && (c.w[i] > 0) == (c.w[i - 1] > 0) && (c.w[i] > 0) == (c.w[i + 1] > 0)) {
      const double den = a - 2 * b + d, off = den != 0 ? 0.5 * (a - d) / den : 0.0;
      tp.push_back(c.t[i] + off * (c.t[i + 1] - c.t[i]));
      lp.push_back(std::log(b - 0.25 * (a - d) * off));
    }
  }
  ASSERT_GT(tp.size(), 20u);
  double st = 0, sl = 0, stt = 0, stl = 0;
  const double m = static_cast<double>(tp.size());
  for (std::size_t i = 0; i < tp.size(); ++i) {
    st += tp[i];
    sl += lp[i];
    stt += tp[i] * tp[i];
    stl += tp[i] * lp[i];
  }
  const double slope = (m * stl - st * sl) / (m * stt - st * st);
  const double zeta = -slope / (2 * std::numbers::pi * c.f);
  std::printf("assumed-strain free vibration: f %.1f Hz, %zu peaks over %.1f ms, zeta = %.2e\n", c.f, tp.size(),
              1e3 * c.t.back(), zeta);
  EXPECT_LT(std::fabs(zeta), 1e-4);
}

TEST(AssumedStrainBeam, RotatingCantileverFollowsSouthwell) {
  // f² = f₀² + S Ω², S = 1.193 for the first flap mode of a uniform cantilever rooted on the axis. The relaxed state
  // must hold against the centrifugal load (viscous control cannot: mechanics_test.cpp) and the hourglass state
  // then carries the prestressed bending. Tolerance as the existing test's (±0.06: S from a difference of squares
  // of two measured frequencies, each within ≈ 0.3 %).
  const double rpm = 22000, omega = rpm * 2 * std::numbers::pi / 60;
  const double f0 = cantilever(20, 2, 0.0, 0.0, 2.6).f;
  const double f = cantilever(20, 2, 0.0, omega, 2.6 * 1.3).f;
  const double S = (f * f - f0 * f0) / std::pow(rpm / 60, 2);
  std::printf("assumed-strain Southwell: f0 %.1f Hz, f(%.0f rpm) %.1f Hz, S = %.3f (theory 1.193)\n", f0, rpm, f, S);
  EXPECT_NEAR(S, 1.193, 0.06);
}

TEST(AssumedStrainStrip, TorsionMatchesSaintVenant) {
  // Clamped–free strip in its first torsion mode: f = (1/4L) sqrt(G J / (ρ I_p)), J = b t³ [1/3 − 0.21 (t/b)(1 −
  // t⁴/12b⁴)] (Roark), I_p = b t (b² + t²)/12. The coarse mesh of mechanics_test's viscous strip, 10 × 4 × 2
  // (measured −1.3 %; 20 × 8 × 4: +1.7 %). Left: the edge zones of the Saint-Venant shear flow, about t wide, on
  // 2.5 mm elements (one layer, 10 × 4 × 1, is −3.8 %: the edge flow then has one element to turn in).
  const double L = 0.1, b = 0.01, t = 0.002, nu = 0.3, G = kE / (2 * (1 + nu));
  const double J = b * t * t * t * (1.0 / 3 - 0.21 * (t / b) * (1 - std::pow(t / b, 4) / 12));
  const double Ip = b * t * (b * b + t * t) / 12;
  const double f_sv = std::sqrt(G * J / (kRho * Ip)) / (4 * L);
  {
    const int nz = 2;
    const HexMesh mesh = generate_box(10, 4, nz, L, b, t);
    LagrangeSolver s(mesh, {solid_block(mesh, kE, nu, kRho, kAS)}, 0.0);
    for (Index i : mesh.node_set("xmin")) s.nodes().fixed[i] = 7;
    auto& n = s.nodes();
    for (Index i = 0; i < n.size(); ++i) {
      const double rate = n.fixed[i] ? 0.0 : 200.0 * std::sin(0.5 * std::numbers::pi * n.x0[i] / L);
      n.cur.vy[i] = -rate * (n.z0[i] - 0.5 * t);
      n.cur.vz[i] = rate * (n.y0[i] - 0.5 * b);
    }
    Index a = -1, c = -1;  // tip corners at y = 0 and y = b, bottom face
    for (Index i = 0; i < n.size(); ++i)
      if (std::fabs(n.x0[i] - L) < 1e-12 && std::fabs(n.z0[i]) < 1e-12) {
        if (std::fabs(n.y0[i]) < 1e-12) a = i;
        if (std::fabs(n.y0[i] - b) < 1e-12) c = i;
      }
    ASSERT_GE(a, 0);
    ASSERT_GE(c, 0);
    std::vector<double> ts, tw;
    march(s, 2.6 / f_sv, [&](double time) {
      ts.push_back(time);
      tw.push_back((n.cur.z[c] - n.z0[c]) - (n.cur.z[a] - n.z0[a]));
    });
    const double f = 1.0 / period_from_crossings(ts, tw);
    std::printf("assumed-strain strip torsion, %d layers: %.1f Hz, Saint-Venant %.1f Hz (%+.2f %%)\n", nz, f, f_sv,
                100 * (f / f_sv - 1));
    EXPECT_NEAR(f / f_sv, 1.0, 0.03) << nz << " layers";
  }
}

TEST(AssumedStrainPlate, CantileverPlateMatchesLeissa) {
  // Square cantilever plate (a × a × h, clamped along x = 0, ν = 0.3): Leissa's λ = ω a² sqrt(ρh/D) is 3.492 (first
  // bending) and 8.525 (first twisting). One element through the thickness, a/h = 50 (Kirchhoff plate; the
  // transverse-shear correction is below 0.3 %), 10 × 10 elements. Both modes from one run: the symmetric and
  // antisymmetric sums of the free corners' deflections. Tolerance 2 %: in-plane discretisation (measured −0.9 % and
  // −1.4 %; 12 × 12 gives −0.9 % and −1.1 %).
  const double a = 0.1, h = 0.002, nu = 0.3, D = kE * h * h * h / (12 * (1 - nu * nu));
  const double scale = std::sqrt(D / (kRho * h)) / (2 * std::numbers::pi * a * a);
  const HexMesh mesh = generate_box(10, 10, 1, a, a, h);
  LagrangeSolver s(mesh, {solid_block(mesh, kE, nu, kRho, kAS)}, 0.0);
  for (Index i : mesh.node_set("xmin")) s.nodes().fixed[i] = 7;
  auto& n = s.nodes();
  for (Index i = 0; i < n.size(); ++i) {
    const double xi = n.x0[i] / a, eta = n.y0[i] / a - 0.5;
    n.cur.vz[i] = n.fixed[i] ? 0.0 : 0.2 * xi * xi + 0.4 * xi * eta;
  }
  Index c0 = -1, c1 = -1;  // free-edge corners
  for (Index i = 0; i < n.size(); ++i)
    if (std::fabs(n.x0[i] - a) < 1e-12 && std::fabs(n.z0[i]) < 1e-12) {
      if (std::fabs(n.y0[i]) < 1e-12) c0 = i;
      if (std::fabs(n.y0[i] - a) < 1e-12) c1 = i;
    }
  std::vector<double> ts, sym, anti;
  march(s, 2.6 / (3.492 * scale), [&](double time) {
    ts.push_back(time);
    const double w0 = n.cur.z[c0] - n.z0[c0], w1 = n.cur.z[c1] - n.z0[c1];
    sym.push_back(w0 + w1);
    anti.push_back(w1 - w0);
  });
  const double l1 = 1.0 / period_from_crossings(ts, sym) / scale, l2 = 1.0 / period_from_crossings(ts, anti) / scale;
  std::printf("assumed-strain cantilever plate: lambda %.3f and %.3f, Leissa 3.492 and 8.525 (%+.2f %%, %+.2f %%)\n", l1,
              l2, 100 * (l1 / 3.492 - 1), 100 * (l2 / 8.525 - 1));
  EXPECT_NEAR(l1 / 3.492, 1.0, 0.02);
  EXPECT_NEAR(l2 / 8.525, 1.0, 0.02);
}

TEST(AssumedStrainBlade, NoHourglassGrowthAtTwentyThousandRpmThroughRelaxationAndImpulse) {
  // The reference blade's geometry on a coarser mesh (8 × 6 × 2; the thin edges set the same time step as the
  // 19 × 14 × 2 mesh), assumed-strain control, 20,000 rpm: dynamic relaxation must converge (viscous control cannot
  // hold a static hourglass deformation), then a 5 N bending + torsion impulse (eqs. 20-21) for 100 µs and 1 ms of
  // free response. No mode may grow: the largest hourglass amplitude over the elements (|ĝ| / V^{1/3}; it carries the
  // physical plate bending and twist of the thin elements, e.g. 0.34 at the edges after this impulse) and the tip
  // deflection in the last third of the window stay within the first third's envelope (a growing zero-energy
  // pattern would double them), and no element fails.
  StudyConfig cfg;
  cfg.mesh.span_elements = 8;
  cfg.mesh.chord_elements = 6;
  cfg.impulse.mode = ImpulseMode::Both;
  cfg.structure.hourglass = kAS;
  cfg.structure.material = {206e9, 0.28, 7830};  // the reference blade's steel
  const HexMesh mesh = generate_blade(cfg.blade, cfg.mesh);
  std::vector<SolidBlock> blocks = make_solid_blocks(mesh, cfg.structure);
  const double omega = 20000 * 2 * std::numbers::pi / 60;
  LagrangeSolver s(mesh, std::move(blocks), omega);
  for (Index i : mesh.node_set("hub")) s.nodes().fixed[i] = 7;
  const TipProbes probes = TipProbes::from_mesh(mesh);
  set_impulse_shape(mesh, cfg.impulse, probes, s.nodes());
  bool ok = true;
  const TimeStepController tc{0.9, 1e-5, 1.1};
  const RelaxationResult r = relax_dynamically(s, tc, cfg.relax, ok);
  ASSERT_TRUE(ok);
  EXPECT_TRUE(r.converged) << "residual " << r.residual;
  const double steady_le = probes.normal_displacement(s.nodes(), probes.le);
  auto hourglass_max = [&] {
    double m = 0;
    const ElementState& e = s.elements().cur;
    for (Index k = 0; k < mesh.num_elements(); ++k) {
      double g2 = 0;
      for (int i = 0; i < 12; ++i) g2 += e.hourglass[12 * k + i] * e.hourglass[12 * k + i];
      m = std::max(m, std::sqrt(g2) / std::cbrt(e.volume[k]));
    }
    return m;
  };
  const double g_steady = hourglass_max();
  const double t_end = 1.0e-3, third = t_end / 3;
  double t = 0, dt_prev = 0, g_first = 0, g_last = 0, w_first = 0, w_last = 0;
  while (t < t_end) {
    const double dt = tc.next(s.stable_dt(), dt_prev, t, t_end);
    ASSERT_TRUE(s.advance(TimeStepController::half_step(dt, dt_prev), dt, t < 1e-4 ? 1.0 : 0.0))
        << "element " << s.failed_element();
    t += dt;
    dt_prev = dt;
    if (t < 1.5e-4) continue;  // the forced response
    const double g = hourglass_max(), w = std::fabs(probes.normal_displacement(s.nodes(), probes.le) - steady_le);
    if (t < 1.5e-4 + third) {
      g_first = std::max(g_first, g);
      w_first = std::max(w_first, w);
    } else if (t > t_end - third) {
      g_last = std::max(g_last, g);
      w_last = std::max(w_last, w);
    }
  }
  std::printf("assumed-strain blade, 20000 rpm: relaxed in %d stops (residual %.1e), steady LE %.3f mm; hourglass "
              "amplitude max %.2e (steady) %.2e (first third) %.2e (last third); tip LE swing %.3f / %.3f mm\n",
              r.stops, r.residual, 1e3 * steady_le, g_steady, g_first, g_last, 1e3 * w_first, 1e3 * w_last);
  EXPECT_LT(g_last, 1.3 * g_first);
  EXPECT_LT(w_last, 1.3 * w_first);
}

// The peak-at-rest kinetic-energy stop (time/dynamic_relaxation.hpp, KineticStop::PeakAtRest: the in-flow study's
// stop for the undamped element) and relax.method = "damped" (no stops; damping critical at the lowest natural
// frequency, here from the modal analysis of the relaxed blade): the static equilibrium does not depend on how the
// motion is taken out, so the blade at 20,000 rpm relaxed any way comes to the same steady deflection as with the
// as-built stop (within what the force test leaves: residual 1e-4 of the centripetal load), at rest, and with every
// stop leaving less kinetic energy than the peak it stopped (the final peak ratio falls to the tolerance). Damped,
// the residual falls as e^{−ω₁t}: to 1e-5 in about ln(1e5)/ω₁ (the bound allows twice that).
TEST(AssumedStrainBlade, StopsAndDampingRelaxToTheSameSteadyState) {
  StudyConfig cfg;
  cfg.mesh.span_elements = 8;
  cfg.mesh.chord_elements = 6;
  cfg.structure.hourglass = kAS;
  cfg.structure.material = {206e9, 0.28, 7830};
  const HexMesh mesh = generate_blade(cfg.blade, cfg.mesh);
  const TipProbes probes = TipProbes::from_mesh(mesh);
  const double omega = 20000 * 2 * std::numbers::pi / 60;
  RelaxConfig rc;
  rc.tolerance = 1e-6;
  rc.residual_tolerance = 1e-4;
  rc.max_time_s = 0.05;
  double f1 = 0;  // the relaxed blade's lowest natural frequency [Hz] (the as-built run's modal analysis)
  auto relaxed = [&](KineticStop stop, RelaxationResult& r, bool damped = false) {
    LagrangeSolver s(mesh, make_solid_blocks(mesh, cfg.structure), omega);
    for (Index i : mesh.node_set("hub")) s.nodes().fixed[i] = 7;
    bool ok = true;
    RelaxConfig method = rc;
    method.damped = damped;
    method.damping_frequency_hz = f1;
    if (damped) method.residual_tolerance = 1e-5;  // cheap for it: e^{−ω₁t}
    r = relax_dynamically(s, TimeStepController{0.9, 1e-5, 1.1}, method, ok, {}, Medium::Solid, 0, {}, stop);
    if (f1 == 0) f1 = compute_modes(s, 1, {})[0].frequency_hz;
    EXPECT_TRUE(ok);
    double vmax = 0;
    for (Index i = 0; i < s.nodes().size(); ++i)
      vmax = std::max({vmax, std::fabs(s.nodes().cur.vx[i]), std::fabs(s.nodes().cur.vy[i]), std::fabs(s.nodes().cur.vz[i])});
    EXPECT_LT(vmax, 1e-3) << "the blade ends (nearly) at rest";
    return std::array<double, 2>{probes.normal_displacement(s.nodes(), probes.le),
                                 probes.normal_displacement(s.nodes(), probes.mid)};
  };
  RelaxationResult as_built, at_rest, damped;
  const auto a = relaxed(KineticStop::ZeroVelocity, as_built);
  const auto b = relaxed(KineticStop::PeakAtRest, at_rest);
  const auto d = relaxed(KineticStop::PeakAtRest, damped, true);
  std::printf("relaxed tip LE / mid [cm]: as built %.6f / %.6f (%d stops, %ld steps, residual %.2e), peak at rest "
              "%.6f / %.6f (%d stops, %ld steps, residual %.2e), damped %.6f / %.6f (%d stops, %ld steps, residual "
              "%.2e, at %.1f Hz)\n", 100 * a[0], 100 * a[1], as_built.stops, as_built.steps, as_built.residual, 100 * b[0],
              100 * b[1], at_rest.stops, at_rest.steps, at_rest.residual, 100 * d[0], 100 * d[1], damped.stops,
              damped.steps, damped.residual, f1);
  EXPECT_TRUE(as_built.converged);
  EXPECT_TRUE(at_rest.converged) << "residual " << at_rest.residual;
  EXPECT_TRUE(damped.converged) << "residual " << damped.residual;
  EXPECT_EQ(damped.stops, 0);
  EXPECT_LT(damped.time_s, 2 * std::log(1e5) / (2 * std::numbers::pi * f1));
  EXPECT_NEAR(d[0], a[0], 1e-3 * std::fabs(a[0]));
  EXPECT_NEAR(d[1], a[1], 1e-3 * std::fabs(a[1]));
  EXPECT_GT(std::fabs(a[0]), 1e-4);  // the centripetal load does deflect the blade (not a trivial equilibrium)
  // A force residual below 1e-4 of the load leaves each state a few 1e-4 from the equilibrium (measured: 4.5e-4
  // apart at the LE); 1e-3 allows both and catches a stop that settles elsewhere.
  EXPECT_NEAR(b[0], a[0], 1e-3 * std::fabs(a[0]));
  EXPECT_NEAR(b[1], a[1], 1e-3 * std::fabs(a[1]));
}
