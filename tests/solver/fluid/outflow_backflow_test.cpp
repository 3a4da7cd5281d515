// The outflow's backflow treatment (boundary.outflow.backflow, solver/boundary/inflow_outflow.hpp): air entering
// through a pressure outlet takes the exit pressure as its total pressure. Known answers on a straight duct of cubes
// with slip side walls:
//  1. Sucked duct: the xmin end draws air out at a held velocity U, so air enters through the outflow at xmax. Steady,
//     the entering air's stagnation pressure at the face is p_exit (total_pressure) or p_exit + ½ρU² (none: the face
//     holds the static p_exit, so the air enters faster than the exit state can supply, U > sqrt(2(p_exit − p)/ρ)).
//  2. Two equal reservoirs: both ends are outflow faces at the same pressure and the air starts moving at U0. Nothing
//     drives it, so with the exit pressure as the entering air's total pressure the column must slow down by the
//     entry loss: ρL dU/dt = −½ρU², U(t) = U0 / (1 + U0 t / (2L)) (incompressible slug). Without the treatment the
//     column keeps its speed: the outlet feeds it ½ρU² of free stagnation pressure for ever.
//  3. An outflow with u·n > 0 everywhere is bit for bit the same with and without the key (the treatment only acts on
//     entering faces), and the case key is validated with file, line and key.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "solver/core/error.hpp"
#include "solver/io/config.hpp"
#include "solver/io/flow_config.hpp"
#include "tests/solver/fluid/fluid_support.hpp"

namespace tamale::test {
namespace {

constexpr double kGamma = 1.4, kRho = 1.2, kP = 101325.0;

struct Tube {
  HexMesh mesh;
  std::unique_ptr<LagrangeSolver> solver;
  double dx = 0;
  Index nx = 0;
};

enum class Ends { SuckedAtXmin, ReservoirsAtBothEnds, ThroughFlow };

// A duct of nx cubes along x. SuckedAtXmin: inflow face xmin with a held velocity (set per step by the caller),
// outflow xmax at kP. ReservoirsAtBothEnds: xmin and xmax both outflow faces at kP. ThroughFlow: inflow xmin held at
// u_in, outflow xmax at kP.
Tube make_tube(int nx, double length, Ends ends, OutflowBackflow backflow, double u_in = 0.0) {
  Tube t;
  t.nx = nx;
  t.dx = length / nx;
  t.mesh = generate_box(nx, 1, 1, length, t.dx, t.dx);
  FlowSetup flow;
  flow.blocks.push_back(air_block(t.mesh, kGamma));
  add_box_walls(t.mesh, flow.boundaries.slip, {"ymin", "ymax", "zmin", "zmax"});
  const Index nn = t.mesh.num_nodes();
  if (ends != Ends::ReservoirsAtBothEnds) {
    Inflow& in = flow.boundaries.inflow;
    in.faces = t.mesh.face_sets.at("xmin");
    in.nodes = t.mesh.node_set("xmin");
    in.density = kRho;
    in.pressure = kP;
    in.energy = flow.blocks[0].material.energy(kRho, kP);
    in.ux.assign(nn, u_in);
    in.uy.assign(nn, 0.0);
    in.uz.assign(nn, 0.0);
  }
  Outflow& out = flow.boundaries.outflow;
  out.faces = t.mesh.face_sets.at("xmax");
  if (ends == Ends::ReservoirsAtBothEnds) {
    const auto& lo = t.mesh.face_sets.at("xmin");
    out.faces.insert(out.faces.end(), lo.begin(), lo.end());
  }
  out.pressure = kP;
  out.backflow = backflow;
  out.backflow_energy = kP / ((kGamma - 1) * kRho);  // the air outside at rest at the initial state (288 K)
  t.solver = std::make_unique<LagrangeSolver>(t.mesh, std::vector<SolidBlock>{}, 0.0, std::move(flow));
  return t;
}

void start_uniform(Tube& t, double u0) {
  const Index ne = t.mesh.num_elements(), nn = t.mesh.num_nodes();
  t.solver->initialize_gas(std::vector<double>(ne, kRho), std::vector<double>(ne, kP / ((kGamma - 1) * kRho)),
                           std::vector<double>(nn, u0), std::vector<double>(nn, 0.0), std::vector<double>(nn, 0.0));
}

// Mean x velocity of the four xmax face nodes (u^{n+1/2} of the current level).
double face_velocity_xmax(const Tube& t) {
  double u = 0;
  const auto& xmax = t.mesh.node_set("xmax");
  for (Index n : xmax) u += t.solver->nodes().cur.vx[n];
  return u / static_cast<double>(xmax.size());
}

// Stagnation pressure of element e's state at speed |u|: p (1 + (γ−1)/2 M²)^(γ/(γ−1)).
double stagnation(const LagrangeSolver& s, Index e, double u) {
  const double rho = s.elements().mass[e] / s.elements().cur.volume[e], p = s.pressure(e);
  const double m2 = u * u * rho / (kGamma * p);
  return p * std::pow(1.0 + 0.5 * (kGamma - 1) * m2, kGamma / (kGamma - 1));
}

double density(const LagrangeSolver& s, Index e) { return s.elements().mass[e] / s.elements().cur.volume[e]; }

struct Sucked {
  double u_face, p_face_elem, rho_face_elem, p0_face, q;  ///< time means over the last quarter-wave period
};

// The xmin end draws the air out at U (raised smoothly over t_ramp, the velocity of u^{n+1/2} set at mid-step), the
// air enters through the outflow at xmax; means over one quarter-wave period 4L/c after the ramp has settled.
Sucked sucked_duct(OutflowBackflow backflow, double U) {
  const int nx = 40;
  const double length = 0.2, c = std::sqrt(kGamma * kP / kRho);
  Tube t = make_tube(nx, length, Ends::SuckedAtXmin, backflow);
  start_uniform(t, 0.0);
  LagrangeSolver& s = *t.solver;
  const double t_ramp = 3e-3, period = 4 * length / c, t_avg = t_ramp + 4 * period, t_end = t_avg + 2 * period;
  TimeStepController tc{0.9, 1e30, 1.1};
  double time = 0, prev = 0, w = 0;
  Sucked m{0, 0, 0, 0, 0};
  const Index e_face = nx - 1;
  while (time < t_end * (1 - 1e-12)) {
    const double dt = tc.next(s.stable_dt(), prev, time, t_end);
    const double tm = time + 0.5 * dt, r = tm < t_ramp ? std::sin(0.5 * M_PI * tm / t_ramp) : 1.0;
    for (Index n : s.boundaries().inflow.nodes) s.boundaries().inflow.ux[n] = -U * r * r;
    if (!s.advance(TimeStepController::half_step(dt, prev), dt, 0.0))
      throw std::runtime_error("sucked duct: step failed at element " + std::to_string(s.failed_element()));
    time += dt;
    prev = dt;
    if (time > t_avg) {
      const double u = face_velocity_xmax(t);
      m.u_face += dt * u;
      m.p_face_elem += dt * s.pressure(e_face);
      m.rho_face_elem += dt * density(s, e_face);
      m.p0_face += dt * stagnation(s, e_face, u);
      w += dt;
    }
  }
  m.u_face /= w;
  m.p_face_elem /= w;
  m.rho_face_elem /= w;
  m.p0_face /= w;
  m.q = 0.5 * m.rho_face_elem * m.u_face * m.u_face;
  return m;
}

TEST(OutflowBackflow, SuckedDuctEntersAtTheExitTotalPressureOnlyWithTheTreatment) {
  const double U = 100.0;  // M 0.29 at the face: ½ρU² = 6 kPa, 6 % of p_exit
  const Sucked none = sucked_duct(OutflowBackflow::None, U);
  const Sucked tp = sucked_duct(OutflowBackflow::TotalPressure, U);
  for (const auto& [name, m] : {std::pair{"total_pressure", tp}, std::pair{"none", none}}) {
    const double bound = std::sqrt(2 * std::max(0.0, kP - m.p_face_elem) / m.rho_face_elem);
    std::printf("%-14s entering u = %.2f m/s, face element p = %.1f Pa, rho = %.4f; stagnation - p_exit = %+.1f Pa "
                "(= %+.3f of rho u^2/2); isentropic speed sqrt(2(p_exit - p)/rho) = %.2f m/s\n",
                name, -m.u_face, m.p_face_elem, m.rho_face_elem, m.p0_face - kP, (m.p0_face - kP) / m.q, bound);
  }
  // The held suction sets the speed (mass conservation): both enter at about U.
  EXPECT_NEAR(-tp.u_face, U, 0.05 * U);
  EXPECT_NEAR(-none.u_face, U, 0.05 * U);
  // total_pressure: the entering air's stagnation pressure is the exit pressure. The tolerance, 5 % of the dynamic
  // pressure (300 Pa), covers the half-cell between the face and the element centre where p is measured (the
  // steady duct has no gradient, but the remaining quarter-wave ringing and the shock viscosity's q at the face leave
  // a few tens of Pa) and the time average over whole periods.
  EXPECT_LT(std::fabs(tp.p0_face - kP), 0.05 * tp.q);
  // ... so its speed is the isentropic one from the exit state, sqrt(2(p_exit − p)/ρ) (incompressible form: the
  // compressible speed at M 0.29 is 1 % lower), not more.
  const double bound_tp = std::sqrt(2 * (kP - tp.p_face_elem) / tp.rho_face_elem);
  EXPECT_LT(-tp.u_face, 1.03 * bound_tp);
  EXPECT_GT(-tp.u_face, 0.95 * bound_tp);
  // none: the face keeps the static p_exit, the entering air carries p_exit + ½ρU² of stagnation pressure, and its
  // speed exceeds what the exit state can give by isentropic expansion (the face pressure is at p_exit).
  EXPECT_GT(none.p0_face - kP, 0.9 * none.q);
  EXPECT_LT(std::fabs(none.p_face_elem - kP), 0.05 * none.q);
}

// Mean velocity of the column (momentum over mass, nodal masses M').
double mean_velocity(const LagrangeSolver& s) {
  double p = 0, m = 0;
  for (std::size_t i = 0; i < s.nodes().mass.size(); ++i) {
    p += s.nodes().mass[i] * s.nodes().cur.vx[i];
    m += s.nodes().mass[i];
  }
  return p / m;
}

struct Reservoirs {
  double u_end, u_slug, p0_max_minus_pexit, q0;
};

Reservoirs two_reservoirs(OutflowBackflow backflow, double U0) {
  const int nx = 80;
  const double length = 0.2;
  Tube t = make_tube(nx, length, Ends::ReservoirsAtBothEnds, backflow);
  start_uniform(t, -U0);  // enters at xmax, leaves at xmin
  LagrangeSolver& s = *t.solver;
  const double t_end = 2 * length / U0;  // the slug's half-speed time
  double p0_max = 0;
  march(s, t_end, 0.9, [&](double time) {
    if (time > 0.2 * t_end) p0_max = std::max(p0_max, stagnation(s, nx - 1, face_velocity_xmax(t)));
  });
  return {-mean_velocity(s), U0 / (1 + U0 * t_end / (2 * length)), p0_max - kP, 0.5 * kRho * U0 * U0};
}

TEST(OutflowBackflow, ColumnBetweenTwoEqualReservoirsSlowsByTheEntryLossOnlyWithTheTreatment) {
  const double U0 = 100.0;
  const Reservoirs tp = two_reservoirs(OutflowBackflow::TotalPressure, U0);
  const Reservoirs none = two_reservoirs(OutflowBackflow::None, U0);
  std::printf("two reservoirs, U0 = %.0f m/s, after 2L/U0: total_pressure U = %.2f m/s (slug U0/(1+U0 t/2L) = %.2f), "
              "max entering stagnation - p_exit = %+.1f Pa; none U = %.2f m/s, max stagnation - p_exit = %+.1f Pa "
              "(rho U0^2/2 = %.0f Pa)\n",
              U0, tp.u_end, tp.u_slug, tp.p0_max_minus_pexit, none.u_end, none.p0_max_minus_pexit, tp.q0);
  // The slug model leaves out the acoustic waves the sudden entry loss starts (Δu = ½ρU²/(ρc) = 15 m/s, ringing at
  // 2L/c = 1.2 ms against 4 ms) and the compressibility at M 0.29: 10 % of U.
  EXPECT_NEAR(tp.u_end, tp.u_slug, 0.10 * tp.u_slug);
  EXPECT_LT(tp.p0_max_minus_pexit, 0.10 * tp.q0);  // the entering air never exceeds the exit total pressure by more
  EXPECT_GT(none.u_end, 0.97 * U0);                // nothing slows the column: inviscid, no net force
  EXPECT_GT(none.p0_max_minus_pexit, 0.8 * tp.q0); // and the entering air has p_exit + ½ρU² of stagnation pressure
}

// A pressure pulse in a Mach 0.5 through-flow: the outflow face's u·n stays positive, so the key changes nothing,
// bit for bit (the face's p_b = p_exit × 1.0 exactly; no outflow face takes in air in the advection).
TEST(OutflowBackflow, OutflowWithOutwardFlowEverywhereIsBitForBitUnchangedByTheKey) {
  const double c = std::sqrt(kGamma * kP / kRho), U = 0.5 * c;
  std::vector<std::vector<double>> result[2];
  double un_min = 1e30;
  for (int k = 0; k < 2; ++k) {
    Tube t = make_tube(100, 0.5, Ends::ThroughFlow, k ? OutflowBackflow::TotalPressure : OutflowBackflow::None, U);
    const Index ne = t.mesh.num_elements(), nn = t.mesh.num_nodes();
    std::vector<double> rho(ne), e(ne);
    for (Index i = 0; i < ne; ++i) {  // a 2 kPa Gaussian pulse at 0.35 m: |u'| ≈ 5 m/s ≪ U
      const double x = (i + 0.5) * t.dx, pp = 2000 * std::exp(-0.5 * std::pow((x - 0.35) / 0.02, 2));
      rho[i] = kRho + pp / (c * c);
      e[i] = (kP + pp) / ((kGamma - 1) * rho[i]);
    }
    t.solver->initialize_gas(rho, e, std::vector<double>(nn, U), std::vector<double>(nn, 0.0), std::vector<double>(nn, 0.0));
    march(*t.solver, 1.2e-3, 0.9, [&](double) { un_min = std::min(un_min, face_velocity_xmax(t)); });
    const LagrangeSolver& s = *t.solver;
    result[k] = {s.nodes().cur.vx, s.nodes().cur.x, s.elements().cur.energy, s.elements().cur.sxx, s.elements().mass};
  }
  std::printf("through-flow M 0.5 with a pulse leaving: smallest outflow-face u.n %.2f m/s\n", un_min);
  ASSERT_GT(un_min, 0.0);  // the premise: no entering face
  for (std::size_t f = 0; f < result[0].size(); ++f) {
    ASSERT_EQ(result[0][f].size(), result[1][f].size());
    for (std::size_t i = 0; i < result[0][f].size(); ++i) ASSERT_EQ(result[0][f][i], result[1][f][i]) << "field " << f << " entry " << i;
  }
}

const std::string kSod = std::string(TAMALE_SOURCE_DIR) + "/cases/verification/sod/case.toml";

std::string read_error(const std::string& path, const std::vector<std::string>& overrides) {
  try {
    CaseReader r(path, overrides);
    const StudyConfig study = read_config(r);
    (void)read_flow_config(r, study);
    r.finish();
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

TEST(OutflowBackflow, CaseKeyIsValidatedWithFileLineAndKey) {
  // In a case file: the Sod case with an outflow and a bad backflow choice appended; the error names file and line.
  std::ifstream in(kSod);
  std::stringstream text;
  text << in.rdbuf();
  std::string sod = text.str();
  if (sod.back() != '\n') sod += '\n';
  const long line = std::count(sod.begin(), sod.end(), '\n') + 3;
  const std::string path = "/tmp/tamale_backflow_key_" + std::to_string(::getpid()) + ".toml";
  std::ofstream(path) << sod << "[boundary.outflow]\nfaces = \"xmax\"\nbackflow = \"extrapolate\"\n";
  const std::string bad = read_error(path, {});
  std::remove(path.c_str());
  EXPECT_NE(bad.find(path + ":" + std::to_string(line) + ": key 'boundary.outflow.backflow': 'extrapolate' is not one "
                     "of: none, total_pressure"), std::string::npos) << bad;
  // From --set, and the consistency checks: the Sod box has no outflow; a temperature needs the treatment.
  const std::string no_outflow = read_error(kSod, {"boundary.outflow.backflow=total_pressure"});
  EXPECT_NE(no_outflow.find("command line (--set boundary.outflow.backflow=total_pressure): key "
                            "'boundary.outflow.backflow': needs boundary.outflow.faces"), std::string::npos) << no_outflow;
  const std::string t0 = read_error(kSod, {"boundary.outflow.faces=xmax", "boundary.outflow.backflow_temperature=300"});
  EXPECT_NE(t0.find("key 'boundary.outflow.backflow_temperature': has no effect"), std::string::npos) << t0;
  const std::string neg = read_error(kSod, {"boundary.outflow.faces=xmax", "boundary.outflow.backflow=total_pressure",
                                            "boundary.outflow.backflow_temperature=-5"});
  EXPECT_NE(neg.find("key 'boundary.outflow.backflow_temperature'"), std::string::npos) << neg;
  EXPECT_EQ(read_error(kSod, {"boundary.outflow.faces=xmax", "boundary.outflow.backflow=total_pressure"}), "");
  EXPECT_EQ(read_error(kSod, {}), "");
}

// The default T_0 is the inflow's (or initial) state's temperature: e_0 = p/((γ−1)ρ); an explicit T_0 gives R T_0/(γ−1).
TEST(OutflowBackflow, ExitTotalTemperatureDefaultsToTheInflowState) {
  auto energy = [](const std::vector<std::string>& o) {
    CaseReader r(kSod, o);
    const StudyConfig study = read_config(r);
    const FlowConfig f = read_flow_config(r, study);
    r.finish();
    return f.outflow_backflow_energy;
  };
  const std::vector<std::string> base{"boundary.outflow.faces=xmax", "boundary.outflow.backflow=total_pressure"};
  EXPECT_DOUBLE_EQ(energy(base), 1.0 / (0.4 * 1.0));  // Sod's left state, p = 1, rho = 1
  auto with = base;
  with.push_back("boundary.inflow.faces=xmin");
  with.push_back("boundary.inflow.density=1.1");
  with.push_back("boundary.inflow.pressure=90000");
  EXPECT_DOUBLE_EQ(energy(with), 90000 / (0.4 * 1.1));
  with.push_back("boundary.outflow.backflow_temperature=318");
  EXPECT_DOUBLE_EQ(energy(with), 287.0 * 318 / 0.4);
}

}  // namespace
}  // namespace tamale::test
