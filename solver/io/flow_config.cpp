// Declarations of the flow keys.
#include "solver/io/flow_config.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace tamale {

FlowConfig read_flow_config(CaseReader& r, const StudyConfig& study) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  FlowConfig c;
  c.enabled = study.flow_case;  // case.kind, read by read_config
  if (!c.enabled && !r.path().empty()) return c;
  c.gamma = r.number("fluid.gamma", 1.4, 1.0001, 5.0, "", "ratio of specific heats of the ideal gas");
  c.gas_constant = r.number("fluid.gas_constant", 287.0, 1e-6, 1e6, "J/(kg K)", "specific gas constant");
  c.q_linear = r.number("fluid.q_linear", 0.1, 0, 10, "", "linear shock-viscosity coefficient");
  c.q_quadratic = r.number("fluid.q_quadratic", 1.0, 0, 10, "", "quadratic shock-viscosity coefficient");
  c.hourglass_q = r.number("fluid.hourglass_q", 0.05, 0, 1, "", "hourglass coefficient Q_hg of eq. (15) for the gas");
  c.hourglass_orthogonal = r.choice("fluid.hourglass_basis", "table1", {"table1", "orthogonal"},
                                    "gas hourglass shape vectors: the paper's Table 1 Γ, or Γ made orthogonal to linear fields") == "orthogonal";
  c.mesh_kind = r.choice("fluid.mesh.kind", "box", {"box", "annulus", "passage", "column"},
                         "box: [0,lx]x[0,ly]x[0,lz]; annulus: a sector of one blade passage about +z (hub/tip slip, "
                         "periodic sides, inflow at z = 0, outflow at z = length); passage: the fluid around the "
                         "[blade] (rigid, or elastic with fsi.enabled); column: an elastic column radiating into a "
                         "gas duct ([column] keys, issue 11)");
  // The coupled model (issue 11): the blade of a passage as an elastic solid joined to the air by the slide surface.
  const bool documenting = r.path().empty();  // `tamale keys`: every key, whatever the mesh kind
  if (c.mesh_kind == "passage" || documenting) {
    c.fsi = r.boolean("fsi.enabled", false,
                      "passage: the blade is elastic steel ([structure]) joined to the air by the slide surface (eq. 19); "
                      "false: a rigid slip wall");
    c.lock_blade = r.boolean("fsi.lock_blade", false,
                             "with fsi.enabled: hold every blade node (the coupled model with the blade at rest)");
    // The in-flow study (issue 12, paper p. 6-7): the steady flow about the held blade, the blade released and
    // relaxed under the air load and the centripetal load, then the impulse at t = 0.
    c.steady_time_s = r.number("fsi.steady_time_s", 0.0, 0, 10, "s",
                               "with fsi.enabled: hold the blade this long while the flow settles (steady.csv), then "
                               "release it (0: released at once)");
    c.relax_blade = r.boolean("fsi.relax", false,
                              "with fsi.enabled: relax the released blade in the flowing air by kinetic-energy stops of "
                              "the blade alone ([relax] keys; relax.csv), then the impulse at t = 0");
  }
  if (c.mesh_kind == "column" || c.fsi || documenting)
    c.fsi_tolerance = r.number("fsi.tolerance", 1e-6, 0, inf, "m",
                               "largest distance of a slave (air) node from the master (solid) surface at the start");
  if ((c.mesh_kind == "passage" && c.fsi) || documenting)
    c.fsi_trailing_edge = r.choice("fsi.trailing_edge", "wrap", {"wrap", "leave"},
                                   "passage: the air nodes at the blade's trailing-edge corners: wrap (they slide round "
                                   "the corner onto the trailing-edge face; nodal normals averaged over every face) or "
                                   "leave (the flow leaves the blade there: their normal from the suction or pressure "
                                   "side alone, and they pass the corner along that side's extension)");
  if (c.mesh_kind == "column" || documenting) {
    c.fsi = c.mesh_kind == "column";
    ColumnConfig& k = c.column;
    k.solid_length = r.number("column.solid_length", k.solid_length, 1e-9, 1e6, "m", "column: length of the elastic column");
    k.gas_length = r.number("column.gas_length", k.gas_length, 1e-9, 1e6, "m", "column: length of the gas column beyond it");
    k.width = r.number("column.width", k.width, 1e-9, 1e6, "m", "column: side of the square cross-section");
    k.solid_elements = static_cast<int>(r.integer("column.solid_elements", k.solid_elements, 1, 100000, "column: solid elements along x"));
    k.gas_elements = static_cast<int>(r.integer("column.gas_elements", k.gas_elements, 1, 1000000, "column: gas elements along x"));
    k.cross_elements = static_cast<int>(r.integer("column.cross_elements", k.cross_elements, 1, 100,
                                                  "column: gas cross-section subdivisions per direction (> 1: non-matching slide surface)"));
    k.far_end = r.choice("column.far_end", "open", {"open", "wall"},
                         "column: the gas column's far end, non-reflecting (open) or a slip wall");
    k.excitation = r.choice("column.excitation", "mode1", {"mode1", "none"},
                            "column: initial velocity in the clamped-free first mode shape, or none");
    k.amplitude = r.number("column.amplitude", k.amplitude, 0, 1e6, "m/s", "column: amplitude of the initial velocity");
  }
  if (c.mesh_kind == "passage") {  // passage (issue 6): solver/mesh/passage_generator.hpp
    PassageSpec& ps = c.passage;
    ps.upstream = r.number("fluid.mesh.upstream", ps.upstream, 1e-6, 10, "m", "passage: inflow plane below the blade's lowest z");
    ps.downstream = r.number("fluid.mesh.downstream", ps.downstream, 1e-6, 10, "m", "passage: outflow plane above the blade's highest z");
    ps.upstream_elements = static_cast<int>(r.integer("fluid.mesh.upstream_elements", ps.upstream_elements, 1, 10000, "passage: axial elements upstream"));
    ps.downstream_elements = static_cast<int>(r.integer("fluid.mesh.downstream_elements", ps.downstream_elements, 1, 10000, "passage: axial elements downstream"));
    ps.suction_elements = static_cast<int>(r.integer("fluid.mesh.suction_elements", ps.suction_elements, 1, 10000, "passage: pitchwise elements periodic_low to suction side"));
    ps.pressure_elements = static_cast<int>(r.integer("fluid.mesh.pressure_elements", ps.pressure_elements, 1, 10000, "passage: pitchwise elements pressure side to periodic_high"));
    ps.refine = static_cast<int>(r.integer("fluid.mesh.refine", 1, 1, 64, "passage: fluid refinement factor (every direction)"));
    ps.fan_edges = r.boolean("fluid.mesh.fan_edges", false,
                             "passage: widen the pitchwise spacing of the cells up- and downstream of the blade's edges "
                             "within a cell or two (false: the smooth cubic blend)");
    c.slip_hub = r.boolean("boundary.slip.hub", true, "passage: slip wall on the hub cylinder");
    c.slip_tip = r.boolean("boundary.slip.tip", true, "passage: slip wall on the tip cylinder");
    c.slip_inflow_plane = r.boolean("boundary.slip.inflow", false, "passage: close the inflow plane with a slip wall");
    c.slip_outflow_plane = r.boolean("boundary.slip.outflow", false, "passage: close the outflow plane with a slip wall");
  }
  if (c.mesh_kind == "annulus") {
    c.hub_radius = r.number("fluid.mesh.hub_radius", 0.117, 1e-6, 1e3, "m", "annulus: hub radius");
    c.tip_radius = r.number("fluid.mesh.tip_radius", 0.150, 1e-6, 1e3, "m", "annulus: tip radius");
    if (!(c.tip_radius > c.hub_radius)) r.error("fluid.mesh.tip_radius", "must exceed fluid.mesh.hub_radius");
    c.blades = static_cast<int>(r.integer("fluid.mesh.blades", 24, 1, 10000, "annulus: blade count N (pitch 2 pi / N)"));
    c.axial_length = r.number("fluid.mesh.length", 0.05, 1e-9, 1e6, "m", "annulus: axial length");
    c.radial = static_cast<int>(r.integer("fluid.mesh.radial", 4, 1, 100000, "annulus: elements hub to tip"));
    c.pitchwise = static_cast<int>(r.integer("fluid.mesh.pitchwise", 8, 1, 100000, "annulus: elements across the pitch"));
    c.axial = static_cast<int>(r.integer("fluid.mesh.axial", 20, 1, 100000, "annulus: elements along the axis"));
    c.slip_hub = r.boolean("boundary.slip.hub", true, "annulus: slip wall on the hub cylinder");
    c.slip_tip = r.boolean("boundary.slip.tip", true, "annulus: slip wall on the tip cylinder");
    c.slip_inflow_plane = r.boolean("boundary.slip.inflow", false, "annulus: close the z = 0 end with a slip wall");
    c.slip_outflow_plane = r.boolean("boundary.slip.outflow", false, "annulus: close the z = length end with a slip wall");
  }
  if (c.mesh_kind == "box") {
    c.nx = static_cast<int>(r.integer("fluid.mesh.nx", 100, 1, 100000, "elements along x"));
    c.ny = static_cast<int>(r.integer("fluid.mesh.ny", 1, 1, 100000, "elements along y"));
    c.nz = static_cast<int>(r.integer("fluid.mesh.nz", 1, 1, 100000, "elements along z"));
    c.lx = r.number("fluid.mesh.lx", 1.0, 1e-9, 1e6, "m", "box length along x");
    c.ly = r.number("fluid.mesh.ly", 0.01, 1e-9, 1e6, "m", "box length along y");
    c.lz = r.number("fluid.mesh.lz", 0.01, 1e-9, 1e6, "m", "box length along z");
  }
  c.initial = r.choice("initial.kind", "uniform", {"uniform", "riemann"}, "initial state: uniform, or two states split at x = initial.split_x");
  c.rho = r.number("initial.density", 1.2, 0, inf, "kg/m^3", "density (left state of a Riemann problem)");
  c.p = r.number("initial.pressure", 101325, 0, inf, "Pa", "pressure (left state)");
  c.rho_right = r.number("initial.density_right", 0.125, 0, inf, "kg/m^3", "right density of a Riemann problem");
  c.p_right = r.number("initial.pressure_right", 0.1, 0, inf, "Pa", "right pressure of a Riemann problem");
  c.split_x = r.number("initial.split_x", 0.5, -inf, inf, "m", "diaphragm position of a Riemann problem");
  c.velocity = r.numbers("initial.velocity", std::vector<double>{0, 0, 0}, 3, "m/s", "initial velocity (in initial.frame)");
  c.velocity_absolute = r.choice("initial.frame", "relative", {"relative", "absolute"},
                                 "frame of initial.velocity: relative (rotating with the rotor) or absolute "
                                 "(the relative velocity is then initial.velocity - Omega x r)") == "absolute";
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
  if (c.mesh_kind == "box")
    for (const auto& s : sides)
      if (r.boolean("boundary.slip." + s, false, "slip wall on the box face set " + s)) c.slip.push_back(s);
  c.periodic = r.string("boundary.periodic", std::string(), "box directions made periodic, e.g. \"y\" or \"xyz\"");
  for (char ch : c.periodic)
    if (ch != 'x' && ch != 'y' && ch != 'z') r.error("boundary.periodic", "letters other than x, y, z");
  c.inflow_faces = r.string("boundary.inflow.faces", std::string(), "face set of the inflow (empty: none)");
  c.inflow_density = r.number("boundary.inflow.density", 1.2, 0, inf, "kg/m^3", "inflow density");
  c.inflow_pressure = r.number("boundary.inflow.pressure", 101325, 0, inf, "Pa", "inflow static pressure (gives the internal energy)");
  c.inflow_velocity = r.numbers("boundary.inflow.velocity", std::vector<double>{0, 0, 0}, 3, "m/s", "inflow velocity");
  c.profile_r = r.numbers("boundary.inflow.profile_r", std::vector<double>{}, 0, "m",
                          "annulus: radii of the inflow velocity profile (increasing; empty: uniform velocity)");
  if (!c.profile_r.empty()) {
    const std::size_t n = c.profile_r.size();
    c.profile_axial = r.numbers("boundary.inflow.profile_axial", std::nullopt, n, "m/s", "axial velocity at profile_r");
    c.profile_tangential = r.numbers("boundary.inflow.profile_tangential", std::vector<double>(n, 0.0), n, "m/s",
                                     "tangential (e_theta, relative frame) velocity at profile_r");
    c.profile_radial = r.numbers("boundary.inflow.profile_radial", std::vector<double>(n, 0.0), n, "m/s",
                                 "radial velocity at profile_r");
    if (c.mesh_kind == "box") r.error("boundary.inflow.profile_r", "a radial profile needs fluid.mesh.kind = \"annulus\" or \"passage\"");
    for (std::size_t i = 1; i < n; ++i)
      if (!(c.profile_r[i] > c.profile_r[i - 1])) r.error("boundary.inflow.profile_r", "radii must increase strictly");
  }
  c.inflow_perturbation = r.number("boundary.inflow.perturbation", 0.0, 0, inf, "m/s",
                                   "amplitude u' of a harmonic disturbance u' sin(2 pi f t) of the inflow normal velocity");
  c.inflow_perturbation_hz = r.number("boundary.inflow.perturbation_hz", 0.0, 0, inf, "Hz", "its frequency f");
  c.inflow_reflective = r.boolean("boundary.inflow.reflective", true, "velocity held (paper); false: non-reflecting for plane waves");
  c.outflow_faces = r.string("boundary.outflow.faces", std::string(), "face set of the outflow (empty: none)");
  c.outflow_pressure = r.number("boundary.outflow.pressure", 101325, 0, inf, "Pa", "outflow static pressure");
  c.outflow_reflective = r.boolean("boundary.outflow.reflective", true, "pressure held (paper); false: non-reflecting for plane waves");
  c.consistency = r.boolean("boundary.outflow.consistency", false,
                            "paper p. 6: drive the exit pressure until the inflow elements' mean density and energy "
                            "match the inflow specification (reported in run.json)");
  c.consistency_time_s = r.number("boundary.outflow.consistency_time_s", 2e-4, 1e-12, 1e6, "s",
                                  "time constant of the consistency loop: dp_exit/dt = (p_spec - p_inflow) / tau");
  c.outflow_backflow = r.choice("boundary.outflow.backflow", "none", {"none", "total_pressure"},
                                "air entering through the outflow (u.n < 0). none: the static exit pressure held on the "
                                "face, the element's own state enters (paper); total_pressure: the exit pressure is the "
                                "entering air's total pressure: the face carries p_exit (T_b/T_0)^(gamma/(gamma-1)), "
                                "T_b/T_0 = 1 - (u.n)^2/(2 c_p T_0) (~ p_exit - rho (u.n)^2/2), and the air enters at "
                                "that state (solver/boundary/inflow_outflow.hpp)");
  const double backflow_t0 = r.number("boundary.outflow.backflow_temperature", 0.0, 0, 1e5, "K",
                                      "with backflow = total_pressure: total temperature T_0 of the air outside the "
                                      "exit (0: the temperature of the boundary.inflow state, or of the initial "
                                      "state without an inflow)");
  if (c.outflow_backflow != "none" && c.outflow_faces.empty())
    r.error("boundary.outflow.backflow", "needs boundary.outflow.faces (a column's open far end keeps its own outflow)");
  if (backflow_t0 > 0 && c.outflow_backflow == "none")
    r.error("boundary.outflow.backflow_temperature", "has no effect with boundary.outflow.backflow = \"none\"");
  {  // e_0 = c_v T_0 = R T_0/(γ−1), or p/((γ−1)ρ) of the inflow (initial) state
    const bool in = !c.inflow_faces.empty();
    const double rho = in ? c.inflow_density : c.rho, p = in ? c.inflow_pressure : c.p;
    c.outflow_backflow_energy = backflow_t0 > 0 ? c.gas_constant * backflow_t0 / (c.gamma - 1.0)
                                                : (rho > 0 && p > 0 ? p / ((c.gamma - 1.0) * rho) : 0.0);
  }
  if (c.consistency && (c.inflow_faces.empty() || c.outflow_faces.empty()))
    r.error("boundary.outflow.consistency", "needs both boundary.inflow.faces and boundary.outflow.faces");
  const std::vector<std::string> annulus_sets{"inflow", "outflow", "hub", "tip"};
  const bool sector = c.mesh_kind == "annulus" || c.mesh_kind == "passage";  // passage (issue 6): the annulus's sets
  const auto& known = sector ? annulus_sets : sides;
  const std::string listing = sector ? "inflow, outflow, hub, tip" : "xmin, xmax, ymin, ymax, zmin, zmax";
  for (const auto& [key, name] : {std::pair{"boundary.inflow.faces", c.inflow_faces}, std::pair{"boundary.outflow.faces", c.outflow_faces}})
    if (!name.empty() && std::find(known.begin(), known.end(), name) == known.end())
      r.error(key, "the " + c.mesh_kind + " mesh has no face set '" + name + "' (it has " + listing + ")");
  if (sector && !c.periodic.empty())
    r.error("boundary.periodic", "the annulus pairs its periodic_low/periodic_high sides itself; leave this empty");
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
  // steadiness (issue 6; docs/run-directory.md)
  c.cfl_ramp_s = r.number("time.cfl_ramp_s", 0.0, 0, inf, "s",
                          "flow: the CFL factor rises linearly from time.cfl_start to time.cfl over this long (0: no ramp)");
  c.cfl_start = r.number("time.cfl_start", 0.5, 1e-6, 10, "", "flow: the CFL factor at t = 0 when time.cfl_ramp_s > 0");
  c.subcycle = r.boolean("time.subcycle", true,
                         "coupled runs (fsi.enabled, column): the solid takes n = ceil(air step / its own stable step) "
                         "substeps per air step, the interface exchanging energy and normal momentum exactly (issue "
                         "14); false: the paper's one common step, the smaller medium's");
  c.dt_min_ratio = r.number("time.dt_min_ratio", 0.0, 0, 1, "",
                            "flow: stop the run as failed, with its last good state, when the stable time step falls "
                            "below this fraction of the first step's (0: never)");
  c.steady_tolerance = r.number("time.steady_tolerance", 0.0, 0, 1, "",
                                "flow: stop when, over time.steady_window_s, the history residual stayed below this, "
                                "mdot_mismatch below 0.5 % and pt_ratio varied by less than this relative (0: off)");
  c.steady_window_s = r.number("time.steady_window_s", 1e-3, 1e-12, 1e3, "s",
                               "flow: the window over which time.steady_tolerance must hold");
  c.average_window_s = r.number("output.average_window_s", 1e-3, 1e-12, 1e3, "s",
                                "flow: run.json time_average (mean, min, max of the history's flow columns) over the "
                                "run's last this long; a whole number of periods of any remaining oscillation");
  return c;
}

}  // namespace tamale
