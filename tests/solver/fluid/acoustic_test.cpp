// Plane acoustic waves in a duct: (1) the paper's own check (p. 5): a 7200 Hz harmonic disturbance carried down a
// duct at axial Mach 0.54 decays by 1.7 % (CFL time step) and 2.0 % (31× smaller) over 5 cm; (2) the reflection
// coefficient of a plane pulse leaving the duct through the outflow and through the inflow, reflective (paper) and
// non-reflecting (beyond the paper; inflow_outflow.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "tests/solver/fluid/duct_support.hpp"

namespace tamale::test {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kGamma = 1.4, kRho = 1.2, kP = 101325.0;
const double kC = std::sqrt(kGamma * kP / kRho);  // 343.1 m/s

// Least-squares fit p(t) = a cos ωt + b sin ωt + c; returns sqrt(a² + b²).
double harmonic_amplitude(const std::vector<double>& t, const std::vector<double>& p, double omega) {
  double m[3][4] = {};
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double f[3] = {std::cos(omega * t[i]), std::sin(omega * t[i]), 1.0};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m[r][c] += f[r] * f[c];
      m[r][3] += f[r] * p[i];
    }
  }
  for (int k = 0; k < 3; ++k)  // Gauss elimination (the normal matrix is well conditioned over whole periods)
    for (int r = k + 1; r < 3; ++r) {
      const double q = m[r][k] / m[k][k];
      for (int c = k; c < 4; ++c) m[r][c] -= q * m[k][c];
    }
  double x[3];
  for (int k = 2; k >= 0; --k) {
    x[k] = m[k][3];
    for (int c = k + 1; c < 3; ++c) x[k] -= m[k][c] * x[c];
    x[k] /= m[k][k];
  }
  return std::hypot(x[0], x[1]);
}

struct Decay {
  double decay;  ///< 1 − A(x1 + 5 cm) / A(x1)
  long steps;
};

// The inflow velocity is U + u' sin(2π f t) (u' = 1 m/s: p' ≈ ρ c u' ≈ 0.4 % of p, linear); the pressure at two element
// centres 5 cm apart is fitted with the 7200 Hz harmonic over 7 whole periods after the wave front has passed both
// and before anything reflected at the outlet (0.2 m away, returning at c − U) comes back.
Decay acoustic_decay(int per_cm, double cfl) {
  DuctSpec d;
  d.length = 0.20;
  d.nx = 20 * per_cm;
  d.u = 0.54 * kC;
  d.outflow_reflective = false;
  Duct duct(d);
  LagrangeSolver& s = *duct.solver;
  const Index ne = duct.mesh.num_elements(), nn = duct.mesh.num_nodes();
  s.initialize_gas(std::vector<double>(ne, kRho), std::vector<double>(ne, kP / ((kGamma - 1) * kRho)),
                   std::vector<double>(nn, d.u), std::vector<double>(nn, 0.0), std::vector<double>(nn, 0.0));
  const double f = 7200.0, omega = 2 * kPi * f, period = 1.0 / f;
  const Index k1 = per_cm, k2 = per_cm + 5 * per_cm;  // centres at 1.05 cm and 6.05 cm (5 cm apart)
  const double t0 = 0.25e-3, t1 = t0 + 7 * period;    // front at x2 after 0.12 ms; reflection back after 1.27 ms
  std::vector<double> ts, p1, p2;
  TimeStepController tc{cfl, 1e30, 1.1};
  double t = 0, prev = 0;
  long steps = 0;
  while (t < t1 * (1 - 1e-12)) {
    const double dt = tc.next(s.stable_dt(), prev, t, t1);
    // u^{n+1/2} of the inflow nodes at the mid-step time t + dt/2
    for (Index n : s.boundaries().inflow.nodes) s.boundaries().inflow.ux[n] = d.u + 1.0 * std::sin(omega * (t + 0.5 * dt));
    if (!s.advance(TimeStepController::half_step(dt, prev), dt, 0.0))
      throw std::runtime_error("acoustic duct: step failed at element " + std::to_string(s.failed_element()));
    t += dt;
    prev = dt;
    ++steps;
    if (t >= t0) {
      ts.push_back(t);
      p1.push_back(s.pressure(k1));
      p2.push_back(s.pressure(k2));
    }
  }
  return {1.0 - harmonic_amplitude(ts, p2, omega) / harmonic_amplitude(ts, p1, omega), steps};
}

TEST(GasAcoustic, HarmonicDisturbanceAtMach054DecaysLittleOver5cmAtCflAndAt31TimesSmallerStep) {
  // 4 elements per cm (2.5 mm): 29 elements per acoustic wavelength (c + U)/f = 7.3 cm. The CFL step is 0.9 of the
  // open-boundary limit len/(c + |u|). TAMALE_ACOUSTIC_PER_CM=8 (or 16) runs the finer meshes of the README.
  const char* env = std::getenv("TAMALE_ACOUSTIC_PER_CM");
  const int per_cm = env ? std::atoi(env) : 4;
  const Decay big = acoustic_decay(per_cm, 0.9), small = acoustic_decay(per_cm, 0.9 / 31);
  std::printf("7200 Hz, M 0.54, %.3f mm elements: decay over 5 cm %.2f %% (CFL 0.9, %ld steps), %.2f %% (CFL 0.9/31, %ld steps); "
              "paper 1.7 %%, 2.0 %%\n", 10.0 / per_cm, 100 * big.decay, big.steps, 100 * small.decay, small.steps);
  if (env) return;  // the regression band below is for the default mesh
  // Measured 1.85 % and 1.43 % (README); a band of about ±0.5 % catches a change of the scheme's dissipation.
  EXPECT_GT(big.decay, 0.013);
  EXPECT_LT(big.decay, 0.024);
  EXPECT_GT(small.decay, 0.009);
  EXPECT_LT(small.decay, 0.020);
}

// A plane Gaussian pulse travelling towards one end (simple wave: u' = ±p'/(ρc), ρ' = p'/c²); R = signed extreme of the
// returning pulse at a probe over the incident one's.
double reflection_coefficient(bool outlet_end, bool reflective, double mach) {
  DuctSpec d;
  d.length = 1.0;
  d.nx = 400;
  d.u = mach * kC;
  d.q_linear = d.q_quadratic = 0.0;  // a linear wave: no shock viscosity
  d.inflow_reflective = d.outflow_reflective = false;  // the far end passes the pulse's start-up remnants
  (outlet_end ? d.outflow_reflective : d.inflow_reflective) = reflective;
  Duct duct(d);
  LagrangeSolver& s = *duct.solver;
  const Index ne = duct.mesh.num_elements(), nn = duct.mesh.num_nodes();
  const double amp = 100.0, width = 0.03, dir = outlet_end ? 1.0 : -1.0;
  const double x0 = 0.5, xprobe = outlet_end ? 0.85 : 0.15;  // close to the end: little travel for the reflection
  auto pulse = [&](double x) { return amp * std::exp(-0.5 * (x - x0) * (x - x0) / (width * width)); };
  std::vector<double> rho(ne), e(ne), vx(nn);
  for (Index k = 0; k < ne; ++k) {
    const double pp = pulse(duct.xc(k));
    rho[k] = kRho + pp / (kC * kC);
    e[k] = (kP + pp) / ((kGamma - 1) * rho[k]);
  }
  for (Index i = 0; i < nn; ++i) vx[i] = d.u + dir * pulse(duct.mesh.x[i]) / (kRho * kC);
  s.initialize_gas(rho, e, vx, std::vector<double>(nn, 0.0), std::vector<double>(nn, 0.0));
  const Index probe = static_cast<Index>(xprobe / duct.dx);
  const double speed_out = kC + dir * d.u, speed_back = kC - dir * d.u;
  const double t_split = 0.5 / speed_out;  // the incident peak at the end: gone from the probe, reflection not there yet
  const double dist_end = outlet_end ? 1.0 - xprobe : xprobe;
  const double t_end = (std::fabs(xprobe - x0) + dist_end) / speed_out + dist_end / speed_back + 4 * width / speed_back;
  double inc = 0, back = 0;
  march(s, t_end, 0.9, [&](double t) {
    const double pp = s.pressure(probe) - kP;
    double& slot = t < t_split ? inc : back;
    if (std::fabs(pp) > std::fabs(slot)) slot = pp;
  });
  return back / inc;
}

TEST(GasBoundary, PlanePulseReflectionCoefficientsAtOutflowAndInflow) {
  struct Row {
    bool outlet, reflective;
    double mach, r;
  } rows[] = {{true, true, 0.0, 0}, {true, false, 0.0, 0}, {true, true, 0.5, 0}, {true, false, 0.5, 0},
              {false, true, 0.0, 0}, {false, false, 0.0, 0}, {false, true, 0.5, 0}, {false, false, 0.5, 0}};
  for (Row& r : rows) {
    r.r = reflection_coefficient(r.outlet, r.reflective, r.mach);
    std::printf("%s reflective=%d M=%.1f: R = %+.4f\n", r.outlet ? "outflow" : "inflow ", r.reflective, r.mach, r.r);
  }
  for (const Row& r : rows) {
    const char* end = r.outlet ? "outflow" : "inflow";
    if (r.reflective && (r.outlet || r.mach == 0.0)) {
      // Pressure held: the pulse comes back inverted; velocity held (at rest): upright. At M 0.5 the reflected pulse
      // is three times narrower (c − U over c + U), 4 elements per σ, and loses ~10 % on its way back to the probe.
      EXPECT_NEAR(r.r, r.outlet ? -1.0 : 1.0, r.mach > 0 ? 0.2 : 0.02) << end << " M " << r.mach;
    } else if (r.reflective) {
      // The paper's inflow holds u, ρ and e: over-specified, so the inflowing material also pins the pressure and the
      // reflection falls between the velocity-held +1 and the pressure-held −1 (measured +0.35): still reflective.
      EXPECT_GT(r.r, 0.25) << end << " M " << r.mach;
    } else {
      // Non-reflecting: measured 3e-4 at rest, 3e-3 (inflow) and 9e-3 (outflow) at M 0.5.
      EXPECT_LT(std::fabs(r.r), 0.02) << end << " M " << r.mach;
    }
  }
}

}  // namespace
}  // namespace tamale::test
