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

struct Outflow {
  std::vector<FaceRef> faces;
  double pressure = 0;                 ///< static exit pressure (adjusted by the consistency loop when on) [Pa]
  bool reflective = true;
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
