// A straight duct for the plane-wave tests: a column of cubes along x with slip side walls, inflow at xmin
// (velocity U, density, energy given) and outflow at xmax (static pressure), either end reflective or not.
#pragma once
#include <memory>

#include "tests/solver/fluid/fluid_support.hpp"

namespace tamale::test {

struct DuctSpec {
  int nx = 200;
  double length = 1.0;           ///< [m]
  double rho = 1.2, p = 101325;  ///< mean state
  double u = 0.0;                ///< mean axial velocity [m/s]
  bool inflow_reflective = true, outflow_reflective = true;
  double q_linear = 0.1, q_quadratic = 1.0;  ///< shock viscosity (the defaults of the case file)
};

struct Duct {
  HexMesh mesh;
  std::unique_ptr<LagrangeSolver> solver;
  double dx = 0;
  explicit Duct(const DuctSpec& d) {
    dx = d.length / d.nx;
    mesh = generate_box(d.nx, 1, 1, d.length, dx, dx);
    FlowSetup flow;
    flow.blocks.push_back(air_block(mesh));
    flow.blocks[0].q_linear = d.q_linear;
    flow.blocks[0].q_quadratic = d.q_quadratic;
    add_box_walls(mesh, flow.boundaries.slip, {"ymin", "ymax", "zmin", "zmax"});
    const Index nn = mesh.num_nodes();
    Inflow& in = flow.boundaries.inflow;
    in.faces = mesh.face_sets.at("xmin");
    in.nodes = mesh.node_set("xmin");
    in.density = d.rho;
    in.pressure = d.p;
    in.energy = flow.blocks[0].material.energy(d.rho, d.p);
    in.reflective = d.inflow_reflective;
    in.ux.assign(nn, d.u);
    in.uy.assign(nn, 0.0);
    in.uz.assign(nn, 0.0);
    in.nx.assign(nn, -1.0);
    in.ny.assign(nn, 0.0);
    in.nz.assign(nn, 0.0);
    flow.boundaries.outflow.faces = mesh.face_sets.at("xmax");
    flow.boundaries.outflow.pressure = d.p;
    flow.boundaries.outflow.reflective = d.outflow_reflective;
    solver = std::make_unique<LagrangeSolver>(mesh, std::vector<SolidBlock>{}, 0.0, std::move(flow));
  }
  /// x of element k's centre (one element across the duct).
  double xc(Index k) const { return (k + 0.5) * dx; }
};

}  // namespace tamale::test
