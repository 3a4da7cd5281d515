// Verification of the structural Lagrange step against independent answers: patch test, rigid rotation, hourglass
// control, energy conservation, rotating-frame work, beam bending and strip torsion frequencies, Southwell's law.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "solver/element/hex8.hpp"
#include "solver/lagrange/lagrange_step.hpp"
#include "solver/mesh/generators.hpp"
#include "solver/time/dynamic_relaxation.hpp"
#include "test_support.hpp"

using namespace tamale;
using test::march;
using test::period_from_crossings;
using test::solid_block;

namespace {

constexpr double kE = 206e9, kRho = 7830;

// Box with its interior nodes moved randomly (boundary nodes kept on the faces), so elements are non-affine.
HexMesh distorted_box(int n, double amount, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  const double h = 1.0 / n;
  return generate_box(n, n, n, 1, 1, 1, [&](double& x, double& y, double& z) {
    auto inside = [](double v) { return v > 1e-12 && v < 1 - 1e-12; };
    if (inside(x)) x += u(rng) * h;
    if (inside(y)) y += u(rng) * h;
    if (inside(z)) z += u(rng) * h;
  });
}

}  // namespace

TEST(Patch, LinearVelocityGivesUniformStressAndNoHourglassForce) {
  const HexMesh mesh = distorted_box(4, 0.25, 5);
  // Orthogonal hourglass shapes: on non-affine elements Table 1's Γ would see a linear field (hex8_test).
  LagrangeSolver s(mesh, {solid_block(mesh, kE, 0.3, kRho, HourglassKind::Viscous, 0.1, true)}, 0.0);
  const double g[3][3] = {{1.0, 0.3, -0.2}, {0.1, -0.5, 0.4}, {0.2, 0.0, 0.7}};  // velocity gradient [1/s]
  auto& n = s.nodes();
  for (Index i = 0; i < n.size(); ++i) {
    const double p[3] = {n.cur.x[i], n.cur.y[i], n.cur.z[i]};
    n.cur.vx[i] = g[0][0] * p[0] + g[0][1] * p[1] + g[0][2] * p[2];
    n.cur.vy[i] = g[1][0] * p[0] + g[1][1] * p[1] + g[1][2] * p[2];
    n.cur.vz[i] = g[2][0] * p[0] + g[2][1] * p[1] + g[2][2] * p[2];
    n.mass[i] = 1e30;  // so the velocity field stays the prescribed linear one during the step
  }
  const double dt = 1e-7;
  ASSERT_TRUE(s.advance(dt, dt, 0.0));
  const ElementState& e = s.elements().cur;
  for (Index k = 1; k < mesh.num_elements(); ++k) {
    EXPECT_NEAR(e.sxx[k], e.sxx[0], 1e-9 * std::fabs(e.sxx[0]));
    EXPECT_NEAR(e.sxy[k], e.sxy[0], 1e-9 * std::fabs(e.sxx[0]));
    EXPECT_NEAR(e.szz[k], e.szz[0], 1e-9 * std::fabs(e.sxx[0]));
  }
  const LinearElastic m = s.blocks()[0].material;
  const double tr = g[0][0] + g[1][1] + g[2][2];
  EXPECT_NEAR(e.sxx[0], dt * (m.lambda * tr + 2 * m.mu * g[0][0]), 1e-6 * std::fabs(e.sxx[0]));
  EXPECT_NEAR(e.sxy[0], dt * m.mu * (g[0][1] + g[1][0]), 1e-4 * std::fabs(e.sxx[0]));
  // Uniform stress: interior nodes feel no net force; hourglass forces vanish everywhere.
  double fmax = 0, fint = 0, hmax = 0;
  for (Index i = 0; i < n.size(); ++i) {
    fmax = std::max(fmax, std::fabs(n.fx[i]));
    hmax = std::max({hmax, std::fabs(n.hx[i]), std::fabs(n.hy[i]), std::fabs(n.hz[i])});
    const bool interior = n.cur.x[i] > 1e-6 && n.cur.x[i] < 1 - 1e-6 && n.cur.y[i] > 1e-6 &&
                          n.cur.y[i] < 1 - 1e-6 && n.cur.z[i] > 1e-6 && n.cur.z[i] < 1 - 1e-6;
    if (interior) fint = std::max({fint, std::fabs(n.fx[i]), std::fabs(n.fy[i]), std::fabs(n.fz[i])});
  }
  EXPECT_LT(fint, 1e-9 * fmax);
  EXPECT_LT(hmax, 1e-9 * fmax);
}

TEST(RigidBody, SpinningFreeBlockStaysNearlyStressFree) {
  // A free block spinning at ω about z for a quarter turn: the only stress is the physical centrifugal one,
  // of order ρ ω² a² (here ~1e4 Pa); a non-objective update would create stresses of order E θ² ~ 1e11 Pa.
  const HexMesh mesh = generate_box(4, 4, 2, 0.02, 0.02, 0.01);
  LagrangeSolver s(mesh, {solid_block(mesh, kE, 0.3, kRho)}, 0.0);
  const double omega = 200.0;
  auto& n = s.nodes();
  for (Index i = 0; i < n.size(); ++i) {
    n.cur.vx[i] = -omega * (n.cur.y[i] - 0.01);
    n.cur.vy[i] = omega * (n.cur.x[i] - 0.01);
  }
  march(s, 0.5 * std::numbers::pi / omega, [](double) {});
  const ElementState& e = s.elements().cur;
  double smax = 0;
  for (Index k = 0; k < mesh.num_elements(); ++k)
    smax = std::max({smax, std::fabs(e.sxx[k]), std::fabs(e.syy[k]), std::fabs(e.sxy[k]), std::fabs(e.szz[k])});
  EXPECT_LT(smax, 10 * kRho * omega * omega * 0.01 * 0.01);
  EXPECT_GT(std::fabs(n.cur.x[0] - n.x0[0]), 0.005);  // it really turned
}

TEST(Hourglass, ViscousForceResistsAndDampsAnHourglassMode) {
  const HexMesh mesh = generate_box(1, 1, 1, 0.01, 0.01, 0.01);
  for (HourglassKind hg : {HourglassKind::Viscous, HourglassKind::None, HourglassKind::Stiffness}) {
    LagrangeSolver s(mesh, {solid_block(mesh, kE, 0.3, kRho, hg, 0.1)}, 0.0);
    auto& n = s.nodes();
    // Γ3 (the ξη twist) in the x velocity, through the element's own node order.
    for (int i = 0; i < 8; ++i) n.cur.vx[mesh.element_nodes(0)[i]] = hex8::kGamma[2][i];
    const double ke0 = s.kinetic_energy();
    double ke_min = ke0, ke_end = 0;
    march(s, 2e-5, [&](double) {
      ke_end = s.kinetic_energy();
      ke_min = std::min(ke_min, ke_end);
    });
    if (hg == HourglassKind::Viscous) {
      EXPECT_LT(ke_end, 0.5 * ke0);  // damped
    } else if (hg == HourglassKind::None) {
      EXPECT_NEAR(ke_end, ke0, 1e-9 * ke0);  // a zero-energy mode: nothing resists it
    } else {
      EXPECT_LT(ke_min, 0.1 * ke0);  // stiffness turns it around: the mode oscillates
    }
  }
}

TEST(Energy, BalanceClosesToRoundOffAndStrainEnergyTracksIt) {
  const HexMesh mesh = generate_box(10, 1, 2, 0.05, 0.005, 0.005);
  LagrangeSolver s(mesh, {solid_block(mesh, kE, 0.3, kRho, HourglassKind::Stiffness, 0.05)}, 0.0);
  for (Index i : mesh.node_set("xmin")) s.nodes().fixed[i] = 7;
  auto& n = s.nodes();
  for (Index i = 0; i < n.size(); ++i) n.cur.vz[i] = 0.5 * std::pow(n.cur.x[i] / 0.05, 2);
  for (Index i : mesh.node_set("xmin")) n.cur.vz[i] = 0;
  const double ke0 = s.kinetic_energy();
  double e_int = 0, w_hg = 0, worst_balance = 0, worst_physical = 0, strain_prev = 0;
  long steps = 0;
  march(s, 3e-3, [&](double) {
    const StepWork& w = s.last_work();
    e_int -= w.stress;
    w_hg -= w.hourglass;
    ++steps;
    worst_balance = std::max(worst_balance, std::fabs(w.kinetic + e_int + w_hg - ke0));
    // The stress work through the level-n forces is the internal energy at t^n: compare with ½σ:C⁻¹:σV at t^n.
    worst_physical = std::max(worst_physical, std::fabs(e_int - strain_prev));
    strain_prev = s.strain_energy();
  });
  EXPECT_GT(steps, 3000);
  EXPECT_LT(worst_balance, 1e-11 * ke0);
  // Stress work and ½σ:C⁻¹:σV are two quadratures of ∫σ:dε (forces at t^n with mean velocities, against the
  // stress of the midpoint strain rate); they differ by O((ωΔt)²) of each mode's energy, which for the modes near the
  // time-step limit that this initial velocity excites is a few tenths of a percent (measured ±0.3 %, no drift).
  EXPECT_LT(worst_physical, 1e-2 * ke0);
}

TEST(RotatingFrame, CoriolisDoesNoWorkAndTheBalanceCloses) {
  const HexMesh mesh = generate_box(3, 3, 3, 0.01, 0.01, 0.01, [](double& x, double&, double&) { x += 0.05; });
  LagrangeSolver s(mesh, {solid_block(mesh, kE, 0.3, kRho)}, 2094.4);  // 20,000 rpm
  auto& n = s.nodes();
  for (Index i = 0; i < n.size(); ++i) {
    n.cur.vx[i] = 3.0;
    n.cur.vy[i] = -2.0;
    n.cur.vz[i] = 1.0;
  }
  const double ke0 = s.kinetic_energy();
  double e_int = 0, w_hg = 0, w_body = 0, worst = 0;
  march(s, 2e-4, [&](double) {
    const StepWork& w = s.last_work();
    e_int -= w.stress;
    w_hg -= w.hourglass;
    w_body += w.body;
    worst = std::max(worst, std::fabs(w.kinetic + e_int + w_hg - w_body - ke0));
  });
  EXPECT_GT(w_body, 0.1 * ke0);  // the centrifugal force did real work
  EXPECT_LT(worst, 1e-10 * (ke0 + w_body));
}

namespace {

// First bending frequency of a clamped–free beam (length L along x, thickness h along z) excited in the
// Euler–Bernoulli mode shape, measured by zero crossings over two periods.
// Under rotation the stiffness form of hourglass control is used: viscous control alone cannot hold a steady
// hourglass deformation under a sustained (centrifugal) load, and a beam rooted on the axis then creeps in-plane
// through zero-energy modes during the relaxation (measured: 9 cm of tip drift); with the stiffness form the relaxed
// axial stress matches ρΩ²(L² − x²)/2 to 0.3 %.
double cantilever_bending_hz(int nx, int nz, double omega, double* f_expected = nullptr, double stiffness_q = -1) {
  const double L = 0.1, b = 0.01, h = 0.005;
  const HexMesh mesh = generate_box(nx, 1, nz, L, b, h);
  const bool stiffness = omega > 0 || stiffness_q >= 0;
  const HourglassKind hg = stiffness ? HourglassKind::Stiffness : HourglassKind::Viscous;
  LagrangeSolver s(mesh, {solid_block(mesh, kE, 0.0, kRho, hg, stiffness_q >= 0 ? stiffness_q : omega > 0 ? 0.05 : 0.1)},
                   omega);
  for (Index i : mesh.node_set("xmin")) s.nodes().fixed[i] = 7;
  if (omega > 0) {
    bool ok = true;
    RelaxConfig rc;
    rc.max_time_s = 0.02;
    const RelaxationResult r = relax_dynamically(s, TimeStepController{0.9, 1.0, 1.1}, rc, ok);
    EXPECT_TRUE(ok && r.converged);
  }
  const double beta = 1.875104069 / L;
  auto mode = [&](double x) {
    const double bx = beta * x;
    const double sigma = (std::sinh(beta * L) - std::sin(beta * L)) / (std::cosh(beta * L) + std::cos(beta * L));
    return std::cosh(bx) - std::cos(bx) - sigma * (std::sinh(bx) - std::sin(bx));
  };
  auto& n = s.nodes();
  for (Index i = 0; i < n.size(); ++i) n.cur.vz[i] = n.fixed[i] ? 0.0 : 0.05 * mode(n.x0[i]);
  const Index tip = mesh.node_set("xmax").front();
  const double f_eb = 1.875104069 * 1.875104069 / (2 * std::numbers::pi * L * L) * std::sqrt(kE * h * h / (12 * kRho));
  if (f_expected) *f_expected = f_eb;
  std::vector<double> t, w;
  march(s, 2.6 / f_eb, [&](double time) {
    t.push_back(time);
    w.push_back(n.cur.z[tip] - n.z0[tip]);
  });
  return 1.0 / period_from_crossings(t, w);
}

}  // namespace

TEST(Beam, CantileverBendingConvergesToEulerBernoulli) {
  double f_eb = 0;
  const double coarse = cantilever_bending_hz(10, 2, 0.0, &f_eb);
  const double medium = cantilever_bending_hz(20, 4, 0.0);
  const double fine = cantilever_bending_hz(40, 8, 0.0);
  const double e1 = std::fabs(coarse / f_eb - 1), e2 = std::fabs(medium / f_eb - 1), e3 = std::fabs(fine / f_eb - 1);
  std::printf("cantilever bending: EB %.1f Hz; FE %.1f / %.1f / %.1f Hz; errors %.2f / %.2f / %.2f %%\n", f_eb, coarse,
              medium, fine, 100 * e1, 100 * e2, 100 * e3);
  // Two single-point layers carry 3/4 of the bending stiffness (f −13 %); the layered error falls as 1/n².
  EXPECT_GT(e1, e2);
  EXPECT_GT(e2, e3);
  EXPECT_LT(e3, 0.02);
}

TEST(Beam, StiffnessHourglassRestoresTheBendingStiffnessOfCoarseLayers) {
  // Two single-point layers carry 3/4 of the bending stiffness (viscous control: −13.8 %). The stiffness form's scale
  // (hourglass.hpp: k = (3/16) Q (λ+2μ) V/A_max ≈ E t/48 at Q = 0.1) is derived from exact bending energy, so the same
  // coarse beam must land near Euler–Bernoulli, and Q = 0 must reproduce the layered deficit.
  double f_eb = 0;
  const double with_q = cantilever_bending_hz(10, 2, 0.0, &f_eb, 0.1);
  const double without = cantilever_bending_hz(10, 2, 0.0, nullptr, 0.0);
  std::printf("2-layer cantilever, stiffness hourglass: Q 0.1 -> %.1f Hz, Q 0 -> %.1f Hz, Euler-Bernoulli %.1f Hz\n",
              with_q, without, f_eb);
  EXPECT_NEAR(without / f_eb, std::sqrt(0.75), 0.02);
  EXPECT_NEAR(with_q / f_eb, 1.0, 0.05);
}

TEST(Beam, RotatingCantileverFollowsSouthwell) {
  // Flapwise bending (along the rotation axis) of a uniform cantilever rooted on the axis: f² = f₀² + S Ω²,
  // S = 1.193 (Southwell coefficient of the first flap mode, zero hub radius).
  const double rpm = 22000, omega = rpm * 2 * std::numbers::pi / 60;
  const double f0 = cantilever_bending_hz(20, 4, 1e-9);  // same (stiffness) hourglass form as the rotating run
  const double f = cantilever_bending_hz(20, 4, omega);
  const double S = (f * f - f0 * f0) / std::pow(rpm / 60, 2);
  std::printf("Southwell: f0 %.1f Hz, f(%.0f rpm) %.1f Hz, S = %.3f (theory 1.193)\n", f0, rpm, f, S);
  EXPECT_NEAR(S, 1.193, 0.06);
}

TEST(Strip, TorsionConvergesToSaintVenant) {
  // Clamped–free strip twisted in its first torsion mode: f = (1/4L) sqrt(G J / (ρ I_p)), J from Roark's
  // rectangle formula J = b t³ [1/3 − 0.21 (t/b)(1 − t⁴/(12 b⁴))], I_p = b t (b² + t²)/12.
  const double L = 0.1, b = 0.01, t = 0.002, nu = 0.3, G = kE / (2 * (1 + nu));
  const double J = b * t * t * t * (1.0 / 3 - 0.21 * (t / b) * (1 - std::pow(t / b, 4) / 12));
  const double Ip = b * t * (b * b + t * t) / 12;
  const double f_sv = std::sqrt(G * J / (kRho * Ip)) / (4 * L);
  auto measure = [&](int nx, int ny, int nz) {
    const HexMesh mesh = generate_box(nx, ny, nz, L, b, t);
    LagrangeSolver s(mesh, {solid_block(mesh, kE, nu, kRho, HourglassKind::Viscous, 0.1)}, 0.0);
    for (Index i : mesh.node_set("xmin")) s.nodes().fixed[i] = 7;
    auto& n = s.nodes();
    auto init = [&] {
      for (Index i = 0; i < n.size(); ++i) {
        const double rate = n.fixed[i] ? 0.0 : 200.0 * std::sin(0.5 * std::numbers::pi * n.x0[i] / L);
        n.cur.vy[i] = -rate * (n.z0[i] - 0.5 * t);
        n.cur.vz[i] = rate * (n.y0[i] - 0.5 * b);
      }
    };
    init();
    // Tip twist from the two tip corner lines at mid-thickness: (w(y=b) − w(y=0)) / b.
    Index a = -1, c = -1;
    for (Index i = 0; i < n.size(); ++i)
      if (std::fabs(n.x0[i] - L) < 1e-12 && std::fabs(n.z0[i] - 0.5 * t) < 1e-12) {
        if (std::fabs(n.y0[i]) < 1e-12) a = i;
        if (std::fabs(n.y0[i] - b) < 1e-12) c = i;
      }
    EXPECT_GE(a, 0);
    std::vector<double> ts, tw;
    march(s, 2.6 / f_sv, [&](double time) {
      ts.push_back(time);
      tw.push_back((n.cur.z[c] - n.z0[c]) - (n.cur.z[a] - n.z0[a]));
    });
    return 1.0 / period_from_crossings(ts, tw);
  };
  const double coarse = measure(10, 4, 2), fine = measure(20, 8, 4);
  const double e1 = std::fabs(coarse / f_sv - 1), e2 = std::fabs(fine / f_sv - 1);
  std::printf("strip torsion: Saint-Venant %.1f Hz; FE %.1f / %.1f Hz; errors %.2f / %.2f %%\n", f_sv, coarse, fine,
              100 * e1, 100 * e2);
  EXPECT_GT(e1, e2);
  EXPECT_LT(e2, 0.05);
}
