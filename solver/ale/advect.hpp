// Advection (remap) of the gas from the Lagrangian mesh x^{n+1} to the relaxed mesh (paper: "Mesh Relaxation and
// Advection", eqs. 8-10): mass, internal energy and momentum, conservative to round-off.
//  - Elements: every face sweeps a volume δV between its Lagrangian and relaxed positions (the hexahedron of the old
//    and new face; exact, so Σ_f δV_f = V_new − V_old); the donor (upwind) element's density and specific energy,
//    reconstructed linearly at the swept centroid with a least-squares gradient and a Barth–Jespersen limiter (no new
//    extrema), give the mass and energy fluxes. Boundary faces draw from their ghost (wall: none).
//  - Nodes (dual mesh): the element's face mass fluxes give the flux across the dual faces inside it, ½(F_ξ− − F_ξ+)
//    along ξ split over the four ξ edges (likewise η, ζ); on a boundary face ¼ F per face node. With these, the nodal
//    mass change equals the change of M' = Σ m_e/8 exactly, so a uniform velocity stays uniform. Momentum crosses each
//    dual face with the donor node's velocity, reconstructed with the nodal velocity gradient and a van Leer limiter.
//  - The kinetic energy the remap loses, ½M|u|² before + transported − after, is reported and (by default) given back
//    to the internal energy of the elements around each node in proportion to their share of M'.
#pragma once
#include <array>
#include <vector>

#include "solver/ale/topology.hpp"
#include "solver/boundary/periodic.hpp"
#include "solver/lagrange/fields.hpp"
#include "solver/lagrange/gas_block.hpp"
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

struct AleOptions {
  bool enabled = true;         ///< false: a purely Lagrangian gas (no relaxation, no advection)
  double relax = 1.0;          ///< fraction of the way to the reference position per step (1: Eulerian when fixed)
  bool ke_to_internal = true;  ///< return the kinetic energy lost in advection to internal energy
  bool second_order = true;    ///< limited linear reconstruction (false: donor cell)
};

/// The state advection needs from outside: the inflow ghost (density, energy, per-node velocity).
struct GhostState {
  double density = 0, energy = 0;
  const double *ux = nullptr, *uy = nullptr, *uz = nullptr;  ///< per node; read on inflow-face nodes only
  /// Optional, per element (read for elements on inflow faces): the ghost density and energy instead of the scalars
  /// (a non-reflecting inflow: the specified entropy at the boundary's own pressure).
  const double *density_of = nullptr, *energy_of = nullptr;
  /// Outflow backflow (boundary.outflow.backflow = "total_pressure", boundary/inflow_outflow.hpp): > 0, the exit
  /// pressure p_0, and e_0 = c_v T_0 of the air outside; air entering through an outflow face at u_n = u·n < 0 then
  /// has T_b/T_0 = 1 − u_n²/(2γe_0), e_b = e_0 T_b/T_0 and ρ_b = p_0 (T_b/T_0)^(γ/(γ−1)) / ((γ−1)e_b), the
  /// isentropic expansion from rest outside. 0: the donor element's own state.
  double backflow_total_pressure = 0, backflow_energy = 0, gamma = 1.4;
};

/// Totals of one remap.
struct RemapReport {
  double kinetic_loss = 0;   ///< kinetic energy lost (before any return to internal energy) [J]
  double mass_in = 0;        ///< mass entered through inflow faces [kg]
  double mass_out = 0;       ///< mass left through outflow faces [kg]
  double energy_in = 0, energy_out = 0;  ///< internal + kinetic energy through them [J]
};

class Remapper {
 public:
  Remapper(const HexMesh& mesh, const std::vector<GasBlock>& blocks, FaceTopology topology, const PeriodicLinks& periodic,
           AleOptions options);

  /// Step 1: fluxes from the Lagrangian mesh (x_l, state `s`, masses) to the relaxed positions x_r; new element mass,
  /// energy and volume into scratch and new nodal velocities into (vx, vy, vz). False if an element would empty or
  /// invert (the caller's state is then untouched except the velocities).
  bool remap(const double* xl, const double* yl, const double* zl, const double* xr, const double* yr,
             const double* zr, const ElementState& s, const std::vector<double>& element_mass, const GhostState& ghost,
             double* vx, double* vy, double* vz);
  /// Step 2 (after the caller re-applied its velocity constraints): kinetic-energy loss, its return to internal
  /// energy, and the commit of masses, energies and volumes into `s`, `element_mass`, `node_mass`/`inv_mass`.
  RemapReport finish(const double* vx, const double* vy, const double* vz, ElementState& s,
                     std::vector<double>& element_mass, std::vector<double>& node_mass, std::vector<double>& inv_mass);

  const FaceTopology& topology() const { return topo_; }
  const std::vector<Index>& fluid_nodes() const { return fluid_nodes_; }
  /// Dual mass M' = Σ m_e/8 (periodic pairs added, the total on both), for the given element masses.
  void compute_dual_mass(const std::vector<double>& element_mass, std::vector<double>& out) const;
  Index failed_element() const { return failed_; }

 private:
  const HexMesh& mesh_;
  const std::vector<GasBlock>& blocks_;
  FaceTopology topo_;
  const PeriodicLinks& periodic_;
  AleOptions opt_;
  std::vector<Index> elements_, fluid_nodes_;
  std::vector<char> is_fluid_node_;
  // scratch
  std::vector<double> cx_, cy_, cz_, rho_, en_;
  std::vector<double> grad_rho_, grad_en_;  // 3 per element, limited
  std::vector<double> vgrad_e_, vgrad_n_;   // 9 per element / node
  std::vector<double> face_dm_, face_de_;
  std::vector<double> face_dk_;  ///< per open boundary face: the kinetic energy its mass brings to its nodes [J]
  std::vector<double> new_mass_, new_energy_, new_volume_;
  std::vector<double> mold_, mnew_, dpx_, dpy_, dpz_, dk_, kin_, loss_;
  std::vector<double> uox_, uoy_, uoz_;
  std::vector<std::array<double, 4>> face_sums_;
  std::vector<std::array<double, 1>> node_sums_;
  Index failed_ = -1;
};

}  // namespace tamale
