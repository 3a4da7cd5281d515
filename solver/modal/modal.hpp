// Modal analysis of the blade about its steady rotating state (issue 13): the natural frequencies and mode shapes of
// the very discretisation the explicit solver marches (single-point hexahedra, the block's hourglass stiffness,
// lumped nodal masses M' of eq. 11), linearised about the relaxed state:
//   K_T φ = ω² M φ,  K_T = K_material + K_geometric(σ₀) − Ω² M P_xy  (P_xy: projection on the plane ⊥ the axis).
// K_T comes from central differences of the solid element kernel itself (lagrange/solid_kernel.hpp), element by
// element, around the relaxed positions, stresses and hourglass state: the tangent of exactly the forces the time
// integration uses (stress rotation and all), so relaxed deflection and centrifugal stiffening are in it. Spin
// softening is the derivative of the centripetal force of eq. (13). The Coriolis (gyroscopic) coupling is left out
// (a real symmetric problem; for a blade its effect on the flap and torsion frequencies is small).
// Hourglass forms: "assumed_strain" and "stiffness" are stiffnesses and enter K_T; "viscous" (eq. 15) is a damper
// with no stiffness, so its modal analysis has only the single-point stiffness: its hourglass patterns have (near)
// zero frequency and the viscous stiffening and damping the time-domain run feels are absent.
// The eigenproblem is solved in the mass-scaled standard form M^{-1/2} K_T M^{-1/2} y = λ y by Spectra's shift-invert
// Lanczos (Spectra::SymEigsShiftSolver on an Eigen sparse LU), not by a hand-written solver.
#pragma once
#include <string>
#include <vector>

#include "solver/lagrange/lagrange_step.hpp"

namespace tamale {

struct ModeShape {
  double frequency_hz = 0;   ///< sqrt(λ)/2π; negative λ (unstable) gives −sqrt(−λ)/2π
  double eigenvalue = 0;     ///< λ = ω² [1/s²]
  std::string label;         ///< "bending 1", "torsion 1", "edgewise 1", "extension 1", ...
  std::vector<double> ux, uy, uz;  ///< mass-normalised shape (φᵀ M φ = 1) per node [m/√kg]
  double tip_normal[3] = {0, 0, 0};  ///< tip LE, mid, TE displacement along the tip-chord normal, max |.| = 1
};

struct TipFrame {
  Index le = -1, mid = -1, te = -1;
  double normal[3] = {0, 0, 0};  ///< the tip-chord normal (driver.hpp TipProbes)
};

/// The tangent stiffness of the solid at the solver's current (level n) state, over every node's three
/// components (3 × nodes, node-major), by element-level central differences of the solid kernel; spin softening
/// −Ω² m on the x, y components. Symmetrised ½(K + Kᵀ). Returns the largest relative asymmetry found in `asymmetry`.
struct TangentStiffness {
  std::vector<int> row, col;
  std::vector<double> value;
  double asymmetry = 0;
};
TangentStiffness assemble_tangent_stiffness(const LagrangeSolver& solver);

/// The lowest `count` modes about the solver's current state (fixed components held). Throws SimulationError when
/// the eigen-solver does not converge.
std::vector<ModeShape> compute_modes(const LagrangeSolver& solver, int count, const TipFrame& tip);

/// The lowest natural frequency of the solid about the solver's current state [Hz] (relax.method = "damped"
/// without relax.damping_frequency_hz). Throws InputError for a viscous hourglass block (eq. 15 has no stiffness: its
/// hourglass patterns would be the lowest "modes") and SimulationError if the lowest mode is not a vibration.
double lowest_frequency_hz(const LagrangeSolver& solver);

/// Names the modes from the tip motion: flap (the mean of LE and TE along the tip-chord normal) against twist (half
/// their difference) against chordwise and radial motion of the mid-chord tip node; numbered per family in order.
void label_modes(std::vector<ModeShape>& modes, const LagrangeSolver& solver, const TipFrame& tip);

}  // namespace tamale
