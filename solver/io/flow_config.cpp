// Declarations of the flow keys.
#include "solver/io/flow_config.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace tamale {

FlowConfig read_flow_config(CaseReader& r) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  FlowConfig c;
  c.enabled = r.choice("case.kind", "blade", {"blade", "flow"},
                       "blade: the blade study (structure in vacuum); flow: a gas run on a box ([fluid] keys)") == "flow";
  if (!c.enabled) return c;
  c.gamma = r.number("fluid.gamma", 1.4, 1.0001, 5.0, "", "ratio of specific heats of the ideal gas");
  c.gas_constant = r.number("fluid.gas_constant", 287.0, 1e-6, 1e6, "J/(kg K)", "specific gas constant");
  c.q_linear = r.number("fluid.q_linear", 0.1, 0, 10, "", "linear shock-viscosity coefficient");
  c.q_quadratic = r.number("fluid.q_quadratic", 1.0, 0, 10, "", "quadratic shock-viscosity coefficient");
  c.hourglass_q = r.number("fluid.hourglass_q", 0.05, 0, 1, "", "hourglass coefficient Q_hg of eq. (15) for the gas");
  c.nx = static_cast<int>(r.integer("fluid.mesh.nx", 100, 1, 100000, "elements along x"));
  c.ny = static_cast<int>(r.integer("fluid.mesh.ny", 1, 1, 100000, "elements along y"));
  c.nz = static_cast<int>(r.integer("fluid.mesh.nz", 1, 1, 100000, "elements along z"));
  c.lx = r.number("fluid.mesh.lx", 1.0, 1e-9, 1e6, "m", "box length along x");
  c.ly = r.number("fluid.mesh.ly", 0.01, 1e-9, 1e6, "m", "box length along y");
  c.lz = r.number("fluid.mesh.lz", 0.01, 1e-9, 1e6, "m", "box length along z");
  c.initial = r.choice("initial.kind", "uniform", {"uniform", "riemann"}, "initial state: uniform, or two states split at x = initial.split_x");
  c.rho = r.number("initial.density", 1.2, 0, inf, "kg/m^3", "density (left state of a Riemann problem)");
  c.p = r.number("initial.pressure", 101325, 0, inf, "Pa", "pressure (left state)");
  c.rho_right = r.number("initial.density_right", 0.125, 0, inf, "kg/m^3", "right density of a Riemann problem");
  c.p_right = r.number("initial.pressure_right", 0.1, 0, inf, "Pa", "right pressure of a Riemann problem");
  c.split_x = r.number("initial.split_x", 0.5, -inf, inf, "m", "diaphragm position of a Riemann problem");
  c.velocity = r.numbers("initial.velocity", std::vector<double>{0, 0, 0}, 3, "m/s", "initial velocity (relative frame)");
  if (!(c.rho > 0)) r.error("initial.density", "must be positive (a negative or zero density is not a gas state)");
  if (!(c.p > 0)) r.error("initial.pressure", "must be positive");
  if (c.initial == "riemann" && !(c.rho_right > 0)) r.error("initial.density_right", "must be positive");
  if (c.initial == "riemann" && !(c.p_right > 0)) r.error("initial.pressure_right", "must be positive");
  c.ale = r.boolean("ale.enabled", true, "relax and advect the gas mesh each step (false: Lagrangian gas)");
  c.relax = r.number("ale.relax", 1.0, 0, 1, "", "fraction of the way to the reference position per step (1: Eulerian)");
  c.ke_to_internal = r.boolean("ale.ke_to_internal", true, "return the kinetic energy lost in advection to internal energy");
  c.second_order = r.boolean("ale.second_order", true, "limited linear reconstruction in advection (false: donor cell)");
  c.slip = {};
  const std::vector<std::string> sides{"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  for (const auto& s : sides)
    if (r.boolean("boundary.slip." + s, false, "slip wall on the box face set " + s)) c.slip.push_back(s);
  c.periodic = r.string("boundary.periodic", std::string(), "box directions made periodic, e.g. \"y\" or \"xyz\"");
  for (char ch : c.periodic)
    if (ch != 'x' && ch != 'y' && ch != 'z') r.error("boundary.periodic", "letters other than x, y, z");
  c.inflow_faces = r.string("boundary.inflow.faces", std::string(), "face set of the inflow (empty: none)");
  c.inflow_density = r.number("boundary.inflow.density", 1.2, 0, inf, "kg/m^3", "inflow density");
  c.inflow_pressure = r.number("boundary.inflow.pressure", 101325, 0, inf, "Pa", "inflow static pressure (gives the internal energy)");
  c.inflow_velocity = r.numbers("boundary.inflow.velocity", std::vector<double>{0, 0, 0}, 3, "m/s", "inflow velocity");
  c.inflow_reflective = r.boolean("boundary.inflow.reflective", true, "velocity held (paper); false: non-reflecting for plane waves");
  c.outflow_faces = r.string("boundary.outflow.faces", std::string(), "face set of the outflow (empty: none)");
  c.outflow_pressure = r.number("boundary.outflow.pressure", 101325, 0, inf, "Pa", "outflow static pressure");
  c.outflow_reflective = r.boolean("boundary.outflow.reflective", true, "pressure held (paper); false: non-reflecting for plane waves");
  for (const auto& [key, name] : {std::pair{"boundary.inflow.faces", c.inflow_faces}, std::pair{"boundary.outflow.faces", c.outflow_faces}})
    if (!name.empty() && std::find(sides.begin(), sides.end(), name) == sides.end())
      r.error(key, "the box mesh has no face set '" + name + "' (it has xmin, xmax, ymin, ymax, zmin, zmax)");
  if (!c.inflow_faces.empty() && !(c.inflow_density > 0)) r.error("boundary.inflow.density", "must be positive");
  if (!c.inflow_faces.empty() && !(c.inflow_pressure > 0)) r.error("boundary.inflow.pressure", "must be positive");
  if (!c.outflow_faces.empty() && !(c.outflow_pressure > 0)) r.error("boundary.outflow.pressure", "must be positive");
  const std::size_t nl = r.table_array_size("output.line");
  for (std::size_t i = 0; i < nl; ++i) {
    const std::string k = "output.line." + std::to_string(i) + ".";
    LineProbeConfig l;
    l.start = r.numbers(k + "start", std::nullopt, 3, "m", "first end point of the probe line");
    l.end = r.numbers(k + "end", std::nullopt, 3, "m", "second end point of the probe line");
    l.count = static_cast<int>(r.integer(k + "count", 100, 1, 1000000, "samples along the line"));
    l.times = r.numbers(k + "times", std::vector<double>{}, 0, "s", "sample times (empty: the end time)");
    c.lines.push_back(l);
  }
  return c;
}

}  // namespace tamale
