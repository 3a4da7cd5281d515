// The vectorised element kernels (lagrange/kernels_simd.cpp) against the scalar ones: every instruction set this CPU
// runs gives the scalar kernel's bits, on a distorted mesh whose colours end in short runs, for every hourglass form
// (viscous with table-1 and orthogonal shapes, none, stiffness, assumed strain), at 1 and 2 threads; the gas kernels
// likewise through whole ALE steps on a periodic distorted box; and the TAMALE_SIMD names parse or fail.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "solver/core/error.hpp"
#include "solver/core/parallel.hpp"
#include "solver/lagrange/lagrange_step.hpp"
#include "solver/lagrange/simd_dispatch.hpp"
#include "solver/mesh/generators.hpp"
#include "test_support.hpp"
#include "tests/solver/fluid/fluid_support.hpp"

using namespace tamale;

namespace {

// Threaded from 512 items as under ctest (tests/CMakeLists.txt), also when the binary is run by hand: the meshes below
// are smaller than the default threshold, and the 2-thread runs must run threaded.
const bool kThreadedFrom512 = (setenv("TAMALE_PARALLEL_MIN_ITEMS", "512", 0), true);

// 13 × 9 × 5 = 585 elements: above the threading threshold (core/parallel.hpp), colours of sizes no SIMD width
// divides (short last runs).
HexMesh distorted_box(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  return generate_box(13, 9, 5, 0.13, 0.09, 0.01, [&](double& x, double& y, double& z) {
    x += u(rng) * 0.01;
    y += u(rng) * 0.01;
    z += u(rng) * 0.002;
  });
}

/// Everything a step writes, after `steps` steps of a shaken, distorted box.
std::vector<double> march_state(SimdIsa isa, HourglassKind hg, bool orthogonal, int threads, int steps) {
  set_simd_isa(isa);
  omp_set_num_threads(threads);
  const HexMesh mesh = distorted_box(7);
  std::vector<SolidBlock> blocks{test::solid_block(mesh, 206e9, 0.28, 7830, hg, 0.1, orthogonal)};
  LagrangeSolver s(mesh, std::move(blocks), 2094.0);
  auto& n = s.nodes();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Index i = 0; i < n.size(); ++i) {  // large enough to compress elements: q and its time-step term act
    n.cur.vx[i] = 5.0 * u(rng);
    n.cur.vy[i] = 5.0 * u(rng);
    n.cur.vz[i] = 5.0 * u(rng);
  }
  const double dt = 0.5 * s.stable_dt();
  for (int k = 0; k < steps; ++k) EXPECT_TRUE(s.advance(dt, dt, 0.0));
  std::vector<double> out;
  for (const auto* v : {&n.cur.x, &n.cur.y, &n.cur.z, &n.cur.vx, &n.cur.vy, &n.cur.vz, &n.fx, &n.hx, &n.hz})
    out.insert(out.end(), v->begin(), v->end());
  const ElementFields& e = s.elements();
  for (const auto* v : {&e.cur.sxx, &e.cur.syz, &e.cur.q, &e.cur.volume, &e.cur.hourglass, &e.dt_limit})
    out.insert(out.end(), v->begin(), v->end());
  set_simd_isa(SimdIsa::Scalar);
  return out;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(SimdKernel, EveryInstructionSetGivesTheScalarKernelsBits) {
  ASSERT_TRUE(kThreadedFrom512);
  ASSERT_LE(parallel_min_items(), 585) << "the 2-thread runs would not run threaded";
  const auto isas = available_simd_isas();
  ASSERT_EQ(isas.front(), SimdIsa::Scalar);
  for (auto [hg, orthogonal] : {std::pair{HourglassKind::Viscous, false}, std::pair{HourglassKind::Viscous, true},
                                std::pair{HourglassKind::None, false}, std::pair{HourglassKind::Stiffness, true},
                                std::pair{HourglassKind::AssumedStrain, true}}) {
    const std::vector<double> ref = march_state(SimdIsa::Scalar, hg, orthogonal, 1, 40);
    for (double v : ref) ASSERT_TRUE(std::isfinite(v));
    for (SimdIsa isa : isas) {
      for (int threads : {1, 2}) {
        SCOPED_TRACE(std::string(simd_isa_name(isa)) + ", " + std::to_string(threads) + " threads, hourglass " +
                     to_string(hg) + (orthogonal ? " orthogonal" : ""));
        EXPECT_TRUE(bitwise_equal(march_state(isa, hg, orthogonal, threads, 40), ref));
      }
    }
  }
  if (isas.size() == 1) GTEST_SKIP() << "this CPU/build has no vectorised kernel: only the scalar path was checked";
}

/// The gas ALE step (Lagrange kernel, relaxation, advection, force kernel) on a periodic distorted box with a random
/// velocity and density field: everything it writes after `steps` steps.
std::vector<double> march_gas(SimdIsa isa, bool orthogonal, int threads, int steps, double* q_max = nullptr) {
  set_simd_isa(isa);
  omp_set_num_threads(threads);
  const HexMesh mesh = generate_box(9, 8, 8, 1.0, 1.0, 1.0, [](double& x, double& y, double& z) {
    const double dx = 0.04 * std::sin(6.283185307179586 * x) * std::sin(6.283185307179586 * y);
    const double dy = 0.04 * std::sin(6.283185307179586 * y) * std::cos(6.283185307179586 * z);
    x += dx;
    y += dy;
    z += 0.03 * std::sin(6.283185307179586 * z) * std::sin(6.283185307179586 * x);
  });
  FlowSetup flow;
  flow.blocks.push_back(test::air_block(mesh));
  flow.blocks.back().hourglass_orthogonal = orthogonal;
  flow.boundaries.periodic = pair_periodic_nodes(
      mesh, {{"xmin", "xmax", {0, {1, 0, 0}}}, {"ymin", "ymax", {0, {0, 1, 0}}}, {"zmin", "zmax", {0, {0, 0, 1}}}});
  LagrangeSolver s(mesh, std::vector<SolidBlock>{}, 0.0, std::move(flow));
  const Index ne = mesh.num_elements(), nn = mesh.num_nodes();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> rho(ne), e(ne, 2.5), vx(nn), vy(nn), vz(nn);
  for (double& r : rho) r = 1.0 + 0.3 * u(rng);
  for (Index i = 0; i < nn; ++i) {  // strong enough to compress elements: q acts
    vx[i] = 0.3 + 0.4 * u(rng);
    vy[i] = 0.4 * u(rng);
    vz[i] = 0.4 * u(rng);
  }
  s.initialize_gas(rho, e, vx, vy, vz);
  TimeStepController tc{0.5, 1e30, 1.1};
  double t = 0.0, prev = 0.0;
  for (int k = 0; k < steps; ++k) {
    const double dt = tc.next(s.stable_dt(), prev, t, 1e30);
    EXPECT_TRUE(s.advance(TimeStepController::half_step(dt, prev), dt, 0.0));
    t += dt;
    prev = dt;
  }
  const auto& n = s.nodes();
  std::vector<double> out;
  for (const auto* v : {&n.cur.x, &n.cur.vx, &n.cur.vz, &n.fx, &n.hy})
    out.insert(out.end(), v->begin(), v->end());
  const ElementFields& el = s.elements();
  for (const auto* v : {&el.cur.sxx, &el.cur.q, &el.cur.volume, &el.cur.energy, &el.cur.hourglass, &el.dt_limit})
    out.insert(out.end(), v->begin(), v->end());
  if (q_max)
    for (double v : el.cur.q) *q_max = std::max(*q_max, v);
  set_simd_isa(SimdIsa::Scalar);
  return out;
}

TEST(SimdKernel, TheGasKernelsGiveTheScalarBitsOnEveryInstructionSet) {
  for (bool orthogonal : {false, true}) {
    double q_max = 0.0;
    const std::vector<double> ref = march_gas(SimdIsa::Scalar, orthogonal, 1, 30, &q_max);
    EXPECT_GT(q_max, 0.0);  // the shock viscosity is in the comparison
    for (double v : ref) ASSERT_TRUE(std::isfinite(v));
    for (SimdIsa isa : available_simd_isas())
      for (int threads : {1, 2}) {
        SCOPED_TRACE(std::string(simd_isa_name(isa)) + ", " + std::to_string(threads) + " threads" +
                     (orthogonal ? ", orthogonal hourglass" : ""));
        EXPECT_TRUE(bitwise_equal(march_gas(isa, orthogonal, threads, 30), ref));
      }
  }
}

TEST(SimdKernel, TheShakenBoxExercisesShockViscosityAndHourglassForces) {
  // The comparison above means something only if q and the hourglass force are not zero.
  set_simd_isa(SimdIsa::Scalar);
  omp_set_num_threads(1);
  const HexMesh mesh = distorted_box(7);
  std::vector<SolidBlock> blocks{test::solid_block(mesh, 206e9, 0.28, 7830)};
  LagrangeSolver s(mesh, std::move(blocks), 2094.0);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto& n = s.nodes();
  for (Index i = 0; i < n.size(); ++i) {
    n.cur.vx[i] = 5.0 * u(rng);
    n.cur.vy[i] = 5.0 * u(rng);
    n.cur.vz[i] = 5.0 * u(rng);
  }
  const double dt = 0.5 * s.stable_dt();
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(s.advance(dt, dt, 0.0));
  double q = 0.0, h = 0.0;
  for (double v : s.elements().cur.q) q = std::max(q, v);
  for (double v : n.hx) h = std::max(h, std::fabs(v));
  EXPECT_GT(q, 0.0);
  EXPECT_GT(h, 0.0);
}

TEST(SimdKernel, InstructionSetNamesParseOrFailClearly) {
  EXPECT_EQ(parse_simd_isa("scalar", "x"), SimdIsa::Scalar);
  EXPECT_EQ(parse_simd_isa("avx2", "x"), SimdIsa::Avx2);
  EXPECT_EQ(parse_simd_isa("avx512", "x"), SimdIsa::Avx512);
  try {
    parse_simd_isa("avx3", "environment variable TAMALE_SIMD");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("TAMALE_SIMD"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("avx3"), std::string::npos);
  }
}
