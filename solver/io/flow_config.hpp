// Case-file keys of a gas (flow) run: [fluid], [fluid.mesh], [initial], [ale], [boundary], [[output.line]].
// Read by read_flow_config() between read_config() and reader.finish(); a run is a flow run when case.kind = "flow".
#pragma once
#include <string>
#include <vector>

#include "solver/io/case_file.hpp"
#include "solver/io/config.hpp"
#include "solver/mesh/column_generator.hpp"
#include "solver/mesh/passage_generator.hpp"  // passage (issue 6)

namespace tamale {

struct LineProbeConfig {
  std::vector<double> start, end;  ///< end points [m]
  int count = 100;                 ///< samples along the line
  std::vector<double> times;       ///< sample times [s] (empty: the end time)
};

/// The elastic column radiating into a duct (fluid.mesh.kind = "column"; cases/verification/column).
struct ColumnConfig {
  double solid_length = 1.0, gas_length = 1.0, width = 0.01;  ///< [m]
  int solid_elements = 20, gas_elements = 60, cross_elements = 1;
  std::string far_end = "open";     ///< "open" (non-reflecting) or "wall"
  std::string excitation = "mode1"; ///< initial velocity amplitude·sin(πx/2L) along x in the solid, or "none"
  double amplitude = 0.01;          ///< [m/s]
  /// The mesh of these keys (mesh/column_generator.hpp).
  ColumnSpec mesh_spec() const { return {solid_length, gas_length, width, solid_elements, gas_elements, cross_elements}; }
};

struct FlowConfig {
  bool enabled = false;            ///< case.kind == "flow"
  double gamma = 1.4, gas_constant = 287.0;
  double q_linear = 0.1, q_quadratic = 1.0, hourglass_q = 0.05;
  bool hourglass_orthogonal = false;  ///< fluid.hourglass_basis = "orthogonal" (GasBlock::hourglass_orthogonal)
  // mesh: a box [0,lx]×[0,ly]×[0,lz] of nx×ny×nz hexahedra (face sets xmin … zmax), or an annular sector of one
  // blade passage (solver/mesh/fluid_generators.hpp: face sets inflow, outflow, hub, tip, periodic_low/high)
  std::string mesh_kind = "box";
  int nx = 100, ny = 1, nz = 1;
  double lx = 1, ly = 0.01, lz = 0.01;
  double hub_radius = 0.117, tip_radius = 0.150, axial_length = 0.05;
  int blades = 24, radial = 4, pitchwise = 8, axial = 20;
  bool slip_hub = true, slip_tip = true;
  /// passage (issue 6): mesh.kind = "passage", the air of generate_passage around the rigid [blade] (a slip wall); the
  /// radii and the blade count come from [blade] and [rotor].
  PassageSpec passage;
  /// The coupled model (issue 11): the solid joined to the air by the slide surface (fsi/slide_surface.hpp).
  bool fsi = false;          ///< fsi.enabled (passage) or a column
  bool lock_blade = false;   ///< fsi.lock_blade: every blade node held
  double steady_time_s = 0;  ///< fsi.steady_time_s: the blade held while the flow settles, then released [s]
  bool relax_blade = false;  ///< fsi.relax: the released blade relaxed in the flow ([relax] keys) before the impulse
  double fsi_tolerance = 1e-6;  ///< fsi.tolerance [m]
  std::string fsi_trailing_edge = "wrap";  ///< fsi.trailing_edge: "wrap" or "leave" (fsi/slide_surface.hpp)
  ColumnConfig column;
  bool slip_inflow_plane = false, slip_outflow_plane = false;  ///< annulus: closed (slip) axial ends
  // initial state: uniform, or a Riemann problem split at x = split_x
  std::string initial = "uniform";
  double rho = 1.2, p = 101325, split_x = 0.5, rho_right = 0.125, p_right = 0.1;
  std::vector<double> velocity{0, 0, 0};
  bool velocity_absolute = false;  ///< initial.frame = "absolute": `velocity` is absolute, relative = it − Ω × x
  // ALE
  bool ale = true, ke_to_internal = true, second_order = true;
  double relax = 1.0;
  // boundaries
  std::vector<std::string> slip;   ///< face sets that are slip walls (planar)
  std::string periodic;            ///< "", or box directions to make periodic, e.g. "x", "xy"
  std::string inflow_faces, outflow_faces;
  double inflow_density = 1.2, inflow_pressure = 101325, outflow_pressure = 101325;
  std::vector<double> inflow_velocity{0, 0, 0};
  /// Radial inflow profile (annulus): piecewise linear in r through (profile_r[i], axial[i], tangential[i], radial[i]),
  /// relative-frame velocity components along e_z, e_θ, e_r [m/s]; empty: the uniform inflow_velocity.
  std::vector<double> profile_r, profile_axial, profile_tangential, profile_radial;
  /// Harmonic disturbance of the inflow's axial (normal) velocity: u' sin(2π f t) [m/s], [Hz] (0: none).
  double inflow_perturbation = 0, inflow_perturbation_hz = 0;
  bool inflow_reflective = true, outflow_reflective = true;
  /// boundary.outflow.backflow: "none" (the paper's held static pressure) or "total_pressure" (the exit pressure is
  /// the total pressure of air entering through the outflow; solver/boundary/inflow_outflow.hpp, OutflowBackflow).
  std::string outflow_backflow = "none";
  /// c_v T_0 of the air outside the exit for the backflow (boundary.outflow.backflow_temperature, or the inflow's
  /// (initial) state's p/((γ−1)ρ) when that is 0) [J/kg].
  double outflow_backflow_energy = 0;
  /// The paper's exit-pressure consistency loop (p. 6): the exit pressure is driven until the mean density and energy
  /// of the inflow elements match the specified ones, dp_exit/dt = (p_spec − p_inflow_elements) / time constant.
  bool consistency = false;
  double consistency_time_s = 2e-4;
  std::vector<LineProbeConfig> lines;
  // steadiness (issue 6); restart.file and output.restart_interval_s are the study's (config.hpp)
  double steady_tolerance = 0;     ///< time.steady_tolerance: stop when steady to this (0: run to time.end_s)
  /// time.cfl_start, time.cfl_ramp_s: the CFL factor rises linearly from cfl_start to time.cfl over the first
  /// cfl_ramp_s of the run (0: no ramp), for an impulsive start (a supersonic relative inflow meeting the blade).
  double cfl_start = 0.5, cfl_ramp_s = 0;
  /// time.dt_min_ratio: the run stops as failed (last good state written) when the stable time step falls below this
  /// fraction of the run's first one (0: never). A flow that blows up without inverting an element (a growing hot
  /// spot) shows itself so: on the passage the stable step fell tenfold within 0.1 ms before the numbers lost meaning.
  double dt_min_ratio = 0;
  /// time.subcycle (issue 14): a coupled model's solid on its own substeps inside the air's step (lagrange/subcycle.cpp).
  bool subcycle = true;
  double steady_window_s = 1e-3;   ///< time.steady_window_s: how long the steadiness must have held [s]
  double average_window_s = 1e-3;  ///< output.average_window_s: run.json time_average over the run's last this long [s]
};

/// A reader without a file (`tamale keys`) goes on past case.kind to document the flow keys too.
FlowConfig read_flow_config(CaseReader& reader, const StudyConfig& study);

}  // namespace tamale
