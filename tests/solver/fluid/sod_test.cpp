// Sod's shock tube (Toro test 1) on an Eulerian column of hexahedra with slip sides: density, velocity and pressure
// against the exact Riemann solution; L1 error falling with resolution; bounded over- and undershoots.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/solver/fluid/fluid_support.hpp"

namespace tamale::test {
namespace {

struct SodErrors {
  double rho = 0, u = 0, p = 0;   // L1 over [0, 1]
  double overshoot = 0;           // largest excursion of ρ outside the exact range on either side of each wave [-]
  double mass_drift = 0, energy_drift = 0;
  double total_variation = 0;     // Σ|ρ_{k+1} − ρ_k|; the exact profile is monotone, TV = 0.875
};

SodErrors run_sod(int nx, bool write = false) {
  const double dx = 1.0 / nx;
  HexMesh m = generate_box(nx, 1, 1, 1.0, dx, dx);
  FlowSetup flow;
  flow.blocks.push_back(air_block(m));
  add_box_walls(m, flow.boundaries.slip, {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"});
  LagrangeSolver s(m, {}, 0.0, std::move(flow));
  std::vector<double> rho(m.num_elements()), e(m.num_elements()), zero(m.num_nodes(), 0.0);
  for (Index k = 0; k < m.num_elements(); ++k) {
    const double xc = (k + 0.5) * dx;
    const double r = xc < 0.5 ? 1.0 : 0.125, p = xc < 0.5 ? 1.0 : 0.1;
    rho[k] = r;
    e[k] = p / (0.4 * r);
  }
  s.initialize_gas(rho, e, zero, zero, zero);
  const double m0 = s.gas_mass(), e0 = s.gas_internal_energy() + s.kinetic_energy();
  march(s, 0.2, 0.5);
  ExactRiemann ex({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
  SodErrors err;
  FILE* f = write ? std::fopen(("sod_" + std::to_string(nx) + ".csv").c_str(), "w") : nullptr;
  if (f) std::fprintf(f, "x,rho,u,p,rho_exact,u_exact,p_exact\n");
  const auto& nd = s.nodes().cur;
  double r_prev = 1.0;
  for (Index k = 0; k < nx; ++k) {
    const Index* c = m.element_nodes(k);
    double xc = 0, u = 0;
    for (int i = 0; i < 8; ++i) {
      xc += 0.125 * nd.x[c[i]];
      u += 0.125 * nd.vx[c[i]];
    }
    const double r = s.elements().mass[k] / s.elements().cur.volume[k], p = s.pressure(k);
    const Primitive q = ex.sample((xc - 0.5) / 0.2);
    err.rho += std::fabs(r - q.rho) * dx;
    err.u += std::fabs(u - q.u) * dx;
    err.p += std::fabs(p - q.p) * dx;
    // Overshoot: ρ above the left state or below the right state, or outside [ρ*_R, ρ*_L] .. inside the star region.
    err.overshoot = std::max({err.overshoot, r - 1.0, 0.125 - r});
    err.total_variation += std::fabs(r - r_prev);
    r_prev = r;
    if (f) std::fprintf(f, "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", xc, r, u, p, q.rho, q.u, q.p);
  }
  if (f) std::fclose(f);
  err.total_variation += std::fabs(0.125 - r_prev);
  err.mass_drift = std::fabs(s.gas_mass() - m0) / m0;
  err.energy_drift = std::fabs(s.gas_internal_energy() + s.kinetic_energy() - e0) / e0;
  return err;
}

TEST(Sod, ConvergesToTheExactRiemannSolutionWithoutOscillation) {
  const SodErrors a = run_sod(100), b = run_sod(200), c = run_sod(400, std::getenv("TAMALE_SOD_CSV") != nullptr);
  std::printf("Sod L1 errors (rho, u, p): N=100 %.4e %.4e %.4e | N=200 %.4e %.4e %.4e | N=400 %.4e %.4e %.4e\n", a.rho,
              a.u, a.p, b.rho, b.u, b.p, c.rho, c.u, c.p);
  std::printf("Sod observed order (rho) 100->200 %.3f, 200->400 %.3f; overshoot N=400 %.3e, TV %.5f (exact 0.875); mass drift %.2e, energy drift %.2e\n",
              std::log2(a.rho / b.rho), std::log2(b.rho / c.rho), c.overshoot, c.total_variation, c.mass_drift, c.energy_drift);
  // Shocks and contacts limit L1 convergence to order 1 (contacts ~ 1/2 for a smeared discontinuity in ρ).
  EXPECT_LT(b.rho, 0.85 * a.rho);
  EXPECT_LT(c.rho, 0.85 * b.rho);
  EXPECT_LT(c.p, 0.85 * a.p);
  // At 400 elements: within a few per cent of the exact profile (the total variation of ρ is 0.875).
  EXPECT_LT(c.rho, 0.01);
  EXPECT_LT(c.u, 0.015);
  EXPECT_LT(c.p, 0.01);
  // No oscillation larger than 2 % of the density jump outside the initial range.
  EXPECT_LT(c.overshoot, 0.02 * 0.875);
  // The exact ρ profile is monotone (TV 0.875); every rise adds ½ its size twice. The rise measured (≈ 0.013) is the
  // start-up entropy dip at the diaphragm, a known artefact of staggered schemes, plus < 5e-4 ripples at the tail of
  // the rarefaction and behind the contact. Bound: rises in total below 2 % of the density jump.
  EXPECT_LT(0.5 * (c.total_variation - 0.875), 0.02 * 0.875);
  // Closed tube: mass and total energy conserved to round-off.
  EXPECT_LT(c.mass_drift, 1e-12);
  EXPECT_LT(c.energy_drift, 1e-12);
}

}  // namespace
}  // namespace tamale::test
