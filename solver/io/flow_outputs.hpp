// What a flow run measures and writes besides the state (issue 6, docs/run-directory.md): mass flow and mass-averaged
// absolute total pressure and temperature through a face set, the derived cell and point fields of the dumps (Mach
// numbers, temperature, absolute velocity), the density residual of steadiness, and the blade surface pressure at
// the hub, mid and tip span sections (the paper's "blade surface pressures at various sections", p. 6).
#pragma once
#include <string>
#include <vector>

#include "solver/lagrange/lagrange_step.hpp"

namespace tamale {

/// Flow through a face set (outward normals) from the adjacent element's state and the face nodes' velocity.
struct FaceFlow {
  double mdot = 0;  ///< Σ ρ u·A, outward positive [kg/s]
  double pt = 0;    ///< |ρ u·A|-weighted absolute total pressure p (1 + (γ−1)/2 M_abs²)^{γ/(γ−1)} [Pa]
  double tt = 0;    ///< |ρ u·A|-weighted absolute total temperature T + |u_abs|²/(2 c_p) [K]
};
/// ω (rad/s, about +z) turns the relative velocity into the absolute one, u_abs = u + ω ẑ × x. Serial, fixed order.
FaceFlow face_flow(const LagrangeSolver& solver, const std::vector<FaceRef>& faces, double omega);

/// Derived fields of a flow dump. Element velocity = mean of its 8 nodal velocities (relative frame).
struct FlowFields {
  std::vector<double> velocity_absolute;  ///< per node, 3 components: u + Ω × x [m/s]
  std::vector<double> mach_relative;      ///< per element: |u_rel| / c [-]
  std::vector<double> mach_absolute;      ///< per element: |u_rel + Ω × x_centre| / c [-]
  std::vector<double> temperature;        ///< per element: p / (ρ R) [K]
};
/// Fills `out` (sized here) at the solver's current level; gas elements only (others 0).
void compute_flow_fields(const LagrangeSolver& solver, double omega, FlowFields& out);

/// Density ρ = m/V of every element at the current level into `rho` (sized by the caller).
void element_densities(const LagrangeSolver& solver, std::vector<double>& rho);
/// RMS over gas elements of (ρ_now − ρ_before) / (ρ_now Δt) [1/s]; serial sum in element order.
double density_residual(const LagrangeSolver& solver, const std::vector<double>& rho_before, double dt);

/// One air face on the blade surface of a span section.
struct SurfacePressureRow {
  std::string section;  ///< hub, mid, tip (span fractions 0.05, 0.5, 0.95: the nearest layer of elements)
  double span = 0;      ///< the layer's mean span fraction [-]
  double r = 0;         ///< the layer's mean radius of its face centres [m]
  std::string side;     ///< pressure or suction (edge faces: the side whose nearest face centre is nearer)
  double chord = 0;     ///< axial-chord fraction of the face centre, 0 at the section's leading-edge z, 1 at trailing [-]
  double x = 0, y = 0, z = 0;  ///< face centre [m]
  double p = 0;         ///< static pressure of the air element owning the face [Pa]
};
/// The rows for a passage mesh (face sets air_pressure_side, air_suction_side, air_leading_edge, air_trailing_edge;
/// point field span_coordinate), sorted by section, side, chord. Throws InputError if the mesh lacks them.
std::vector<SurfacePressureRow> blade_surface_pressure(const LagrangeSolver& solver);
/// surface_pressure.csv text: "# tamale blade surface pressure v1", "# t: <t>", header, rows.
std::string surface_pressure_csv(const std::vector<SurfacePressureRow>& rows, double t);

}  // namespace tamale
