// Inflow and outflow of a blade passage (paper p. 5): at the inflow the velocity (a radial profile allowed),
// density and internal energy are given, at the outflow the static pressure. Both reflective as in the paper, or
// (beyond the paper) non-reflecting for plane waves: the boundary face then feels the pressure
//   p_b = p_ref + ρ c (u − u_ref)·n      (n the outward normal),
// the impedance of a plane wave leaving the domain (Engquist–Majda first order): a wave p' = ρc u'·n passes
// without reflection. At the inflow only the normal velocity is freed; the tangential velocity stays prescribed.
// The impedance term is a damper on each boundary node, −K (u·n − u_ref) n with K = Σ ¼ ρ c |A| over its faces; it is
// integrated time-centred (Crank–Nicolson) in the velocity update: evaluated explicitly with u^{n+1/2}, as first
// written, it made the boundary node (mass ½ρ A Δx) unstable at the CFL time step (a pulse blew up at the outlet).
#pragma once
#include <cmath>
#include <vector>

#include "solver/boundary/periodic.hpp"
#include "solver/boundary/slip_wall.hpp"
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

struct Inflow {
  std::vector<FaceRef> faces;
  std::vector<Index> nodes;            ///< nodes of the faces (periodic slaves excluded)
  double density = 0, energy = 0, pressure = 0;
  std::vector<double> ux, uy, uz;      ///< prescribed velocity per mesh node (used on `nodes`) [m/s]
  std::vector<double> nx, ny, nz;      ///< outward unit normal per mesh node (non-reflecting) [-]
  bool reflective = true;
  bool active() const { return !faces.empty(); }
};

/// What an outflow face does when air flows in through it (u·n < 0, n outward).
///  - None: the paper's outflow (p. 5: "the static pressure specified at the outflow boundary"), the static exit
///    pressure on the face whatever the flow; entering air takes the boundary element's own (reconstructed) state in
///    the advection.
///  - TotalPressure: the usual backflow treatment of a pressure outlet. The air outside is at rest at the exit
///    pressure p_0 = p_exit and the total temperature T_0 (specific energy e_0 = c_v T_0), so air that enters
///    through a face at u_n = u·n < 0 has expanded isentropically from that state: T_b/T_0 = 1 − u_n²/(2 c_p T_0)
///    = 1 − u_n²/(2γ e_0), and the face carries
///        p_b = p_0 (T_b/T_0)^(γ/(γ−1))  ≈  p_exit − ½ρ_0 u_n²  (u_n² ≪ c_0²),
///    not p_exit (a held static pressure pushes entering air in harder the faster it comes, without bound while the
///    interior is lower). The advection brings it in at that state, e_b = e_0 T_b/T_0, ρ_b = p_b/((γ−1)e_b), not at the
///    boundary element's own (a compressed, heated element would otherwise feed on itself). Faces with u_n ≥ 0 are
///    untouched (p_b = p_exit). T_b/T_0 is kept ≥ 0.01 (u_n beyond the expansion's limit speed √(2c_p T_0)).
///    The sign: the face holds the entering air's static pressure, its total pressure minus ½ρu_n², so the load falls
///    as u_n grows and resists the entry (loading p_exit + ½ρu_n² would push the entering air in harder still).
///    Beyond the paper; tests/solver/fluid/outflow_backflow_test.cpp has its known answers.
enum class OutflowBackflow : int { None = 0, TotalPressure = 1 };

/// T_b/T_0 of air entering at normal velocity un from rest at specific energy e0: 1 − un²/(2γe0), ≥ 0.01; 1 for un ≥ 0.
inline double backflow_temperature_ratio(double gamma, double e0, double un) noexcept {
  if (!(un < 0.0) || !(e0 > 0.0)) return 1.0;
  const double r = 1.0 - un * un / (2.0 * gamma * e0);
  return r > 0.01 ? r : 0.01;
}

struct Outflow {
  std::vector<FaceRef> faces;
  double pressure = 0;                 ///< static exit pressure (adjusted by the consistency loop when on) [Pa]
  bool reflective = true;
  OutflowBackflow backflow = OutflowBackflow::None;  ///< boundary.outflow.backflow
  double backflow_energy = 0;          ///< TotalPressure: e_0 = c_v T_0 of the air outside the exit [J/kg]
  bool active() const { return !faces.empty(); }
};

/// The nodes of the non-reflecting faces and their plane-wave dampers (filled by the solver).
struct ImpedanceNodes {
  std::vector<Index> nodes;              ///< masters only (a slave's damper is folded onto its master)
  std::vector<double> nx, ny, nz, u_ref; ///< per entry: outward unit normal, reference normal velocity [m/s]
  std::vector<char> inflow;              ///< per entry: an inflow node (u_ref is then the prescribed u·n, read each step)
  std::vector<double> k;                 ///< per entry: K = Σ ¼ ρ c |A| of this level [kg/s]
  std::vector<Index> entry_of;           ///< per mesh node: its entry, or −1
};

/// Everything that constrains gas nodes or loads gas faces.
struct FlowBoundaries {
  PeriodicLinks periodic;
  SlipWalls slip;
  Inflow inflow;
  Outflow outflow;
  ImpedanceNodes impedance;
  std::vector<char> is_slave;  ///< per node: periodic slave
};

}  // namespace tamale
