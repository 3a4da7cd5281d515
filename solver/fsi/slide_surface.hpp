// The fluid-structure slide surface (paper p. 5, eq. 19): the structure's wetted faces are the master side, the fluid
// nodes on them the slave side. Each slave node sits at a point (face, ξ, η) of a master bilinear face; nodes need not
// coincide ("master and slave nodes do not need to be adjacent"). Normal to the surface, slave and master point move
// as one body; tangentially the slave slides freely (inviscid air).
//
// Built here: the constraint impulse form. After eq. (17) has given every node its velocity u* under its own
// constraints (clamp, slip walls, the implicit Coriolis solve of rotating_frame.hpp), the slide surface adds impulses
// λ_r n_r on slave s(r) and −φ_j λ_r n_r on the four master nodes j of its face (φ the bilinear weights), such that
//     n_r · (u_s − Σ_j φ_j u_j) = 0          for every row r,
// where each node answers an impulse p with Δu = B p, B = (I + ωΔt P J)⁻¹ P / M' (P: the node's free directions, J the
// Coriolis operator; slip_wall.hpp). The rows give a small sparse system K λ = −g, K = C B Cᵀ, solved exactly. So:
//  - the impulses on air and blade are equal and opposite: normal momentum is exchanged exactly, for coincident and
//    non-coincident nodes alike (the master mass and acceleration "interpolated" at the slave point are what K holds);
//  - for a coincident pair (φ = δ_ij), without rotation, it is eq. (19) with its typo corrected,
//    a_n = (M_s a_s + M_m a_m)·n / (M_s + M_m);
//  - in the rotating frame, the normal impulse enters each node's implicit Coriolis solve (B), so a supported normal
//    load (pressure, centrifugal Ω²r) is not turned into tangential velocity, the trap slip walls met; the impulse
//    does no work but λ·g⁻/2, the closing of the normal gap velocity the moved normals leave (reported).
// After eq. (18) each slave is put back on the (curved, moved) master surface, following it across face edges.
// Rows: a slave may lie on more than one surface (an air node on the blade-tip edge follows the blade's side and its
// tip face: "their velocities are required to be tangent to the tip surface and to the blade", p. 6).
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "solver/boundary/node_constraint.hpp"
#include "solver/core/types.hpp"

namespace tamale {

/// Master faces and slave nodes of one surface.
struct SlideSurfaceSide {
  std::string name;                           ///< for messages, e.g. "blade"
  std::vector<std::array<Index, 4>> faces;    ///< master quads, corners in hex8::kFaces order (outward from the master)
  std::vector<Index> slaves;                  ///< slave nodes held to this surface
  /// Per face (empty: none): 1 for a face the flow leaves the surface over, a blunt trailing edge's base. A slave
  /// that starts on another face of the side (the suction or pressure side, the trailing-edge corner lines included)
  /// then takes its normal from those faces alone and passes over the edge it shares with such a face along its own
  /// face's extension, never wrapping round the corner onto the base (SlideSurface: "Trailing faces").
  std::vector<char> trailing = {};
};

struct SlideSurfaceSpec {
  std::vector<SlideSurfaceSide> sides;  ///< the first side a slave is listed in places it (position projection)
  double tolerance = 1e-6;              ///< largest distance of a slave from its master surface at the start [m]
  /// Solve the coupled rows iteratively first (Jacobi-preconditioned BiCGSTAB, the sparse LU when it does not
  /// converge); false: always the sparse LU (tests compare the two).
  bool iterative_solve = true;
};

/// Bilinear shape functions of a master face with corners (−1,−1), (1,−1), (1,1), (−1,1) (hex8::kFaces order) at
/// (xi, eta): the weights of a slave point's interpolation from, and its reaction onto, the face's nodes.
inline void face_weights(double xi, double eta, double (&phi)[4]) noexcept {
  phi[0] = 0.25 * (1 - xi) * (1 - eta);
  phi[1] = 0.25 * (1 + xi) * (1 - eta);
  phi[2] = 0.25 * (1 + xi) * (1 + eta);
  phi[3] = 0.25 * (1 - xi) * (1 + eta);
}

/// Where a slave row sits: master face (index into its side's faces) and bilinear coordinates.
struct SlidePoint {
  int side = 0;
  Index face = 0;
  double xi = 0, eta = 0;
};

class SlideSurface final : public NodeConstraint {
 public:
  /// Attaches every slave to the nearest point of its surfaces at positions (x, y, z). Throws InputError naming the
  /// first slave farther than spec.tolerance from its master surface, with the distance.
  SlideSurface(SlideSurfaceSpec spec, const double* x, const double* y, const double* z);
  ~SlideSurface();
  SlideSurface(SlideSurface&&) noexcept;
  SlideSurface& operator=(SlideSurface&&) noexcept;

  /// Velocity phase: normals at positions (x, y, z) (t^n), velocities u⁺ (vx, vy, vz) corrected in place; u⁻ (v0*) for
  /// the work. Returns false if the system is singular (a slave and its master both without mobility normal to it).
  bool correct_velocity(const double* x, const double* y, const double* z, const double* v0x, const double* v0y,
                        const double* v0z, double* vx, double* vy, double* vz, const MobilityFn& mobility);
  /// The subcycled step's closure (lagrange/subcycle.cpp): every slave's normal gap velocity against masters that do
  /// not move, closed by impulses on the slave alone (its mobility under its own constraints); the equal and opposite
  /// reactions are added to (rx, ry, rz) at the master nodes, for the caller to deliver over the step. slave_work: the
  /// impulses' work on the slaves, p · ½(u⁻ + u⁺) [J]. False if a slave with a gap cannot move normal to its rows.
  bool close_slave_gaps(const double* x, const double* y, const double* z, double* vx, double* vy, double* vz,
                        const MobilityFn& mobility, double* rx, double* ry, double* rz, double& slave_work);
  /// Position phase: every slave back onto its primary master surface at the new positions (in place), tracked across
  /// face edges; the other rows' points re-found on their surfaces.
  void project_positions(double* x, double* y, double* z);

  // NodeConstraint: the two phases on the solver's state; the work split by medium (masters: solid, slaves: gas).
  std::string_view name() const noexcept override { return "slide surface"; }
  bool apply_velocity(ConstraintStep& step) override {
    return correct_velocity(step.cur.x.data(), step.cur.y.data(), step.cur.z.data(), step.cur.vx.data(),
                            step.cur.vy.data(), step.cur.vz.data(), step.next.vx.data(), step.next.vy.data(),
                            step.next.vz.data(), *step.mobility);
  }
  bool close_tied_gaps(ConstraintStep& step, double* rx, double* ry, double* rz, double& work) override {
    return close_slave_gaps(step.cur.x.data(), step.cur.y.data(), step.cur.z.data(), step.cur.vx.data(),
                            step.cur.vy.data(), step.cur.vz.data(), *step.mobility, rx, ry, rz, work);
  }
  void apply_position(ConstraintStep& step) override {
    project_positions(step.next.x.data(), step.next.y.data(), step.next.z.data());
  }
  double last_work(Medium m) const noexcept override { return m == Medium::Solid ? last_master_work() : last_slave_work(); }
  const std::vector<Index>* tied_nodes() const noexcept override { return &slave_nodes(); }
  /// The points of the slaves' rows at the start (their ALE reference: the air mesh follows the blade).
  const std::vector<SlidePoint>& initial_points() const;
  const std::vector<SlidePoint>& points() const;
  /// Row r's slave node and whether it is the slave's primary row.
  Index row_slave(std::size_t r) const;
  bool row_primary(std::size_t r) const;
  std::size_t rows() const;
  /// Row r's unit normal in the last velocity phase.
  std::array<double, 3> last_normal(std::size_t r) const;
  /// Position of a point of a surface at nodal positions (x, y, z).
  void point_position(const SlidePoint& p, const double* x, const double* y, const double* z, double (&out)[3]) const;
  /// Displacement of the primary reference point of each slave: Σ φ_j (x_j − x0_j) at the initial (ξ, η) [m].
  void reference_position(std::size_t row, const double* x, const double* y, const double* z, double (&out)[3]) const;
  /// The point of side `side` nearest to q, searched from `start` across face edges, at positions (x, y, z).
  SlidePoint nearest_point(int side, Index start, const double (&q)[3], const double* x, const double* y,
                           const double* z) const;
  /// The master nodes of all sides (sorted, unique).
  const std::vector<Index>& master_nodes() const;
  const std::vector<Index>& slave_nodes() const;

  /// Work of the constraint impulses in the last velocity phase, on the masters and on the slaves: p · ½(u⁻ + u⁺) [J].
  /// Their sum is −λ·g⁻/2 (≤ 0 to round-off), the gap-closing loss.
  double last_master_work() const;
  double last_slave_work() const;
  /// Σ of all constraint impulses of the last phase (a vector; zero to round-off: equal and opposite) [kg m/s].
  std::array<double, 3> last_impulse_sum() const;
  /// Σ |impulse| on the masters (scale for the above) [kg m/s].
  double last_master_impulse_norm() const;
  /// Solves of coupled rows the sparse LU did (the iterative solve did not converge, or spec.iterative_solve false).
  long direct_solves() const;

  /// Restart: the tracked points of every row (face, ξ, η), packed; unpacked (and checked) after a load.
  std::vector<double>* restart_state() override;
  void restart_loaded() override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tamale
