// The gas's hourglass shape vectors (fluid.hourglass_basis): on a distorted box, a linear shear flow u = (a y, 0, 0)
// has no hourglass content, yet the paper's Table 1 Γ projects part of it onto the hourglass modes on non-parallelepiped
// elements, so eq. (15) resists it like a viscosity. The orthogonal basis must give zero hourglass force (round-off),
// Table 1 Γ a force of the size of eq. (15)'s viscous term; on an undistorted box both give zero.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/solver/fluid/fluid_support.hpp"

namespace tamale::test {
namespace {

// Largest nodal hourglass force after the level-0 forces, relative to ρ c a V^{2/3} ℓ (the eq. (15) scale).
double hourglass_force(double distortion, bool orthogonal) {
  const double two_pi = 2.0 * std::numbers::pi;
  const HexMesh mesh = generate_box(6, 6, 6, 1.0, 1.0, 1.0, [&](double& x, double& y, double& z) {
    const double s = std::sin(two_pi * x) * std::sin(two_pi * y) * std::sin(two_pi * z);
    x += distortion * s;
    y += 0.7 * distortion * s;
    z -= 0.4 * distortion * s;
  });
  FlowSetup flow;
  flow.blocks.push_back(air_block(mesh));
  flow.blocks[0].hourglass_orthogonal = orthogonal;
  flow.blocks[0].hourglass_q = 0.05;
  LagrangeSolver s(mesh, {}, 0.0, std::move(flow));
  const Index ne = mesh.num_elements(), nn = mesh.num_nodes();
  const double a = 10.0;  // shear rate [1/s]
  std::vector<double> rho(ne, 1.2), e(ne, 101325.0 / (0.4 * 1.2)), vx(nn), vy(nn, 0.0), vz(nn, 0.0);
  for (Index i = 0; i < nn; ++i) vx[i] = a * mesh.y[i];
  s.initialize_gas(rho, e, vx, vy, vz);
  const double c = std::sqrt(1.4 * 101325.0 / 1.2), h = 1.0 / 6.0;
  const double scale = 1.2 * c * a * h * h * h;
  double fmax = 0;
  const NodeFields& n = s.nodes();
  for (Index i = 0; i < nn; ++i) fmax = std::max(fmax, std::sqrt(n.hx[i] * n.hx[i] + n.hy[i] * n.hy[i] + n.hz[i] * n.hz[i]));
  return fmax / scale;
}

TEST(GasHourglassBasis, OrthogonalShapeVectorsLeaveALinearShearFlowAlone) {
  const double table1 = hourglass_force(0.04, false), orthogonal = hourglass_force(0.04, true);
  const double table1_regular = hourglass_force(0.0, false);
  std::printf("hourglass force / (rho c a h^3): Table 1 %.3e, orthogonal %.3e (distorted); Table 1, regular box %.3e\n",
              table1, orthogonal, table1_regular);
  EXPECT_GT(table1, 1e-3);        // Table 1 Γ resists the shear on the distorted box
  EXPECT_LT(orthogonal, 1e-12);   // the orthogonal basis does not
  EXPECT_LT(table1_regular, 1e-12);  // and neither does Table 1 Γ on parallelepipeds
}

}  // namespace
}  // namespace tamale::test
