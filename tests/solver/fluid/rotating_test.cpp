// Air in a periodic annular sector with slip hub and tip, computed in a frame rotating at 20,000 rpm (the blade
// study's frame): two exact steady states of the Euler equations with the eq. (12)-(13) body forces.
//  A. Air at rest in the absolute frame. Pressure is frame-independent and the absolute flow is at rest, so p and ρ
//     are uniform; in the rotating frame the air swirls as a solid body, u = −Ω×x = (Ω y, −Ω x, 0). Its centripetal
//     acceleration −Ω² r is supplied by centrifugal (+Ω² r) plus Coriolis (−2Ω×u = −2Ω² r) forces: ∇p = 0.
//     (A radial gradient dp/dr = ρΩ²r belongs to air co-rotating with the frame, case B; not to case A.)
//  B. Air at rest in the rotating frame (co-rotating): u = 0, dp/dr = ρ Ω² r. Isothermal initialisation (chosen:
//     e = RT/(γ−1) uniform, so the only non-uniform field is ρ): p = p_h exp(Ω² (r² − r_h²) / (2 R T)).
// Drift bound: the discrete steady state differs from the exact one by the truncation error of the scheme, second
// order in the element size h (central pressure differences, linear velocity reconstruction in the remap); the test
// checks the size of the drift over 1500 steps and that it falls by at least 3× (second order: 4×) when h and Δt
// are halved. u^{n+1/2} is half a step ahead of the positions, so the discrete swirl is −Ω×x turned by ½ΩΔt: a fixed
// offset, bounded separately. Negative controls (the frame turning the other way; no rotation) must drift far more.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "solver/mesh/fluid_generators.hpp"
#include "tests/solver/fluid/fluid_support.hpp"

namespace tamale::test {
namespace {

constexpr double kOmega = 20000.0 * 2.0 * std::numbers::pi / 60.0;  // 20,000 rpm [rad/s]
constexpr double kR = 287.0, kT = 288.15, kGamma = 1.4, kPHub = 101325.0;

struct Drift {
  double deviation;  ///< max |u − u_exact| / (Ω r_tip) over nodes at the end
  double velocity;   ///< drift: max |u(end) − u(step 10)| / (Ω r_tip) over nodes
  double pressure;   ///< max |p(end) − p(0)| / p(0) over elements
  double omega_dt;   ///< Ω Δt of the last step
  long steps;
};

// `corotating`: case B, else case A. `frame_sign` −1 runs the negative control (wrong sense of rotation).
Drift run_sector(int refine, bool corotating, double frame_sign, long steps, double cfl = 0.9) {
  AnnularSectorSpec spec;
  spec.hub_radius = 0.117;  // the transonic rotor's hub and tip (cases/transonic-rotor/vacuum.toml)
  spec.tip_radius = 0.150;
  spec.blades = 24;
  spec.length = 0.01;
  spec.radial = 4 * refine;
  spec.pitchwise = 6 * refine;
  spec.axial = 2;  // slip planes at both ends
  const HexMesh m = generate_annular_sector(spec);
  FlowSetup flow;
  flow.blocks.push_back(air_block(m, kGamma));
  flow.blocks[0].q_linear = flow.blocks[0].q_quadratic = 0.0;  // smooth steady flow
  for (Index n : m.node_set("hub")) flow.boundaries.slip.add_cylinder(n, spec.hub_radius);
  for (Index n : m.node_set("tip")) flow.boundaries.slip.add_cylinder(n, spec.tip_radius);
  for (Index n : m.node_set("inflow")) flow.boundaries.slip.add_plane(n, 0, 0, 1);
  for (Index n : m.node_set("outflow")) flow.boundaries.slip.add_plane(n, 0, 0, 1);
  flow.boundaries.periodic = pair_periodic_nodes(m, {{"periodic_low", "periodic_high", {sector_pitch(spec), {0, 0, 0}}}});
  const double omega = frame_sign * kOmega;
  LagrangeSolver s(m, {}, omega, std::move(flow));
  const Index ne = m.num_elements(), nn = m.num_nodes();
  std::vector<double> rho(ne), e(ne), vx(nn, 0.0), vy(nn, 0.0), vz(nn, 0.0);
  const double e0 = kR * kT / (kGamma - 1.0);
  for (Index k = 0; k < ne; ++k) {
    double xc = 0, yc = 0;
    for (int i = 0; i < 8; ++i) {
      xc += 0.125 * m.x[m.element_nodes(k)[i]];
      yc += 0.125 * m.y[m.element_nodes(k)[i]];
    }
    const double r2 = xc * xc + yc * yc, rh2 = spec.hub_radius * spec.hub_radius;
    rho[k] = kPHub / (kR * kT) * (corotating ? std::exp(kOmega * kOmega * (r2 - rh2) / (2 * kR * kT)) : 1.0);
    e[k] = e0;
  }
  if (!corotating)
    for (Index i = 0; i < nn; ++i) {  // u = −Ω×x with the true frame rate (the control keeps the same air)
      vx[i] = kOmega * m.y[i];
      vy[i] = -kOmega * m.x[i];
    }
  s.initialize_gas(rho, e, vx, vy, vz);
  std::vector<double> p0(ne);
  for (Index k = 0; k < ne; ++k) p0[k] = s.pressure(k);
  TimeStepController tc{cfl, 1e30, 1.1};
  double prev = 0;
  std::vector<double> ux10, uy10, uz10;
  for (long n = 0; n < steps; ++n) {
    const double dt = tc.next(s.stable_dt(), prev, 0.0, 1e30);
    if (!s.advance(TimeStepController::half_step(dt, prev), dt, 0.0))
      throw std::runtime_error("rotating sector: step failed at element " + std::to_string(s.failed_element()));
    prev = dt;
    if (n == 9) {
      ux10 = s.nodes().cur.vx;
      uy10 = s.nodes().cur.vy;
      uz10 = s.nodes().cur.vz;
    }
  }
  Drift d{0, 0, 0, kOmega * prev, steps};
  const auto& c = s.nodes().cur;
  const double scale = kOmega * spec.tip_radius;
  for (Index i = 0; i < nn; ++i) {
    const double ux = corotating ? 0.0 : kOmega * c.y[i], uy = corotating ? 0.0 : -kOmega * c.x[i];
    d.deviation = std::max(d.deviation, std::hypot(c.vx[i] - ux, c.vy[i] - uy, c.vz[i]) / scale);
    d.velocity = std::max(d.velocity, std::hypot(c.vx[i] - ux10[i], c.vy[i] - uy10[i], c.vz[i] - uz10[i]) / scale);
  }
  for (Index k = 0; k < ne; ++k) d.pressure = std::max(d.pressure, std::fabs(s.pressure(k) - p0[k]) / p0[k]);
  return d;
}

void print(const char* what, const Drift& d) {
  std::printf("%-34s %5ld steps, Omega dt %.4f: |u - u_exact| %.3e, drift |u(end) - u(10)| %.3e, |dp|/p %.3e (of Omega r_tip)\n",
              what, d.steps, d.omega_dt, d.deviation, d.velocity, d.pressure);
}

TEST(GasRotating, AirAtRestInTheAbsoluteFrameStaysSteadyInA20000RpmSector) {
  // 1500 steps at CFL 0.9 on the coarse mesh are ~18 ms, six revolutions of the frame.
  const Drift a1 = run_sector(1, false, 1.0, 1500), a2 = run_sector(2, false, 1.0, 3000);
  print("absolute rest, h", a1);
  print("absolute rest, h/2", a2);
  for (const Drift& a : {a1, a2}) {
    // u^{n+1/2} lives half a step after the positions: the discrete steady swirl is −Ω×x turned by ½ΩΔt (a fixed
    // offset of ½ΩΔt |u|, not a drift); allow 20 % over it.
    EXPECT_LT(a.deviation, 0.6 * a.omega_dt);
    EXPECT_LT(a.pressure, 2e-3);
  }
  // The drift (u after 10 steps to the end) is the scheme's truncation error: second order in h (Δt ∝ h).
  EXPECT_LT(a1.velocity, 2e-2);
  EXPECT_GT(a1.velocity / a2.velocity, 3.0);
  const Drift bad = run_sector(1, false, -1.0, 300);
  print("control: frame turning backwards", bad);
  EXPECT_GT(bad.pressure, 30 * a1.pressure);
}

TEST(GasRotating, AirCorotatingWithTheFrameKeepsItsRadialPressureField) {
  const Drift b1 = run_sector(1, true, 1.0, 1500), b2 = run_sector(2, true, 1.0, 3000);
  print("co-rotating isothermal, h", b1);
  print("co-rotating isothermal, h/2", b2);
  // The discrete hydrostatic balance (central pressure differences against nodal Ω²r) is second order in h.
  EXPECT_LT(b1.deviation, 1e-3);
  EXPECT_LT(b1.pressure, 1e-3);
  EXPECT_GT(b1.deviation / b2.deviation, 3.0);
  // The field is steady for ±Ω (centrifugal force is even in Ω), so the negative control is a frame at rest.
  const Drift bad = run_sector(1, true, 0.0, 300);
  print("control: no rotation", bad);
  EXPECT_GT(bad.deviation, 30 * b1.deviation);
}

}  // namespace
}  // namespace tamale::test
