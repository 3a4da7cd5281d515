// A smooth density wave carried by a uniform flow through a periodic column whose mesh wobbles (ALE): the L1 error
// after one period converges at second order (the limited reconstruction of the remap).
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "tests/solver/fluid/fluid_support.hpp"

namespace tamale::test {
namespace {

double pulse_error(int nx) {
  const double dx = 1.0 / nx, pi2 = 2 * std::numbers::pi;
  HexMesh m = generate_box(nx, 2, 1, 1.0, 2 * dx, dx);
  FlowSetup flow;
  flow.blocks.push_back(air_block(m));
  flow.blocks[0].q_linear = flow.blocks[0].q_quadratic = 0.0;  // smooth flow: no shock viscosity
  add_box_walls(m, flow.boundaries.slip, {"ymin", "ymax", "zmin", "zmax"});
  flow.boundaries.periodic = pair_periodic_nodes(m, {{"xmin", "xmax", {0, {1, 0, 0}}}});
  LagrangeSolver s(m, {}, 0.0, std::move(flow));
  const Index ne = m.num_elements(), nn = m.num_nodes();
  std::vector<double> rho(ne), e(ne);
  for (Index k = 0; k < ne; ++k) {
    // Cell average of the exact profile (so the error measures the scheme, not the sampling).
    const Index* c = m.element_nodes(k);
    const double a = m.x[c[0]], b = m.x[c[1]];
    rho[k] = 1.0 + 0.2 * (std::cos(pi2 * a) - std::cos(pi2 * b)) / (pi2 * (b - a));
    e[k] = 1.0 / (0.4 * rho[k]);  // p = 1
  }
  s.initialize_gas(rho, e, std::vector<double>(nn, 1.0), std::vector<double>(nn, 0.0), std::vector<double>(nn, 0.0));
  // The reference mesh oscillates: x_ref = x0 + 0.2 dx sin(2πx0) sin(2π·3t) (nodes stay ordered; x = 0, 1 fixed).
  march(s, 1.0, 0.4, [&](double t) {
    for (Index i = 0; i < nn; ++i) s.reference_x()[i] = m.x[i] + 0.2 * dx * std::sin(pi2 * m.x[i]) * std::sin(pi2 * 3 * t);
  });
  double err = 0;
  const auto& c = s.nodes().cur;
  for (Index k = 0; k < ne; ++k) {
    const Index* nd = m.element_nodes(k);
    const double a = c.x[nd[0]], b = c.x[nd[1]];
    const double avg = 1.0 + 0.2 * (std::cos(pi2 * (a - 1.0)) - std::cos(pi2 * (b - 1.0))) / (pi2 * (b - a));
    err += std::fabs(s.elements().mass[k] / s.elements().cur.volume[k] - avg) * (b - a) / 2;  // 2 elements across
  }
  return err;
}

TEST(GasAle, SmoothDensityPulseConvergesAtSecondOrderOnAMovingMesh) {
  const double e1 = pulse_error(32), e2 = pulse_error(64), e3 = pulse_error(128);
  const double o1 = std::log2(e1 / e2), o2 = std::log2(e2 / e3);
  std::printf("pulse L1 errors: N=32 %.4e, N=64 %.4e, N=128 %.4e; orders %.3f, %.3f\n", e1, e2, e3, o1, o2);
  EXPECT_GE(o2, 1.8);
}

}  // namespace
}  // namespace tamale::test
