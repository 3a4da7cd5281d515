// The Lagrange step (paper p. 3-5, "Marching Forward in Time"): nodal accelerations from eq. (16), the central
// difference of eqs. (17)-(18), then the elemental update that also produces the forces of the next level.
#pragma once
#include <array>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "solver/ale/advect.hpp"
#include "solver/boundary/inflow_outflow.hpp"
#include "solver/boundary/node_constraint.hpp"
#include "solver/boundary/slip_wall.hpp"
#include "solver/lagrange/fields.hpp"
#include "solver/lagrange/gas_block.hpp"
#include "solver/lagrange/solid_block.hpp"
#include "solver/mesh/hex_mesh.hpp"

namespace tamale {

/// Work done on the nodes during one step by each kind of force, Δt^{n-1/2} Σ_I F_I · ½(u^{n-1/2} + u^{n+1/2}) [J],
/// and the kinetic energy at t^{n+1/2}. The Coriolis force does no work by construction (rotating_frame.hpp).
/// `constraint`: the work of the constraint impulses (the slide surface: the air's on the blade, the blade's on the air).
/// `open`: the work done on the gas at its open boundaries (inflow and outflow pressure, plane-wave dampers, the
/// prescribed inflow velocity): its nodes' kinetic-energy change less the work of the element, hourglass and body forces.
struct StepWork {
  double kinetic = 0, stress = 0, hourglass = 0, external = 0, body = 0, constraint = 0, open = 0;
};

/// The gas half of a model: gas blocks, their boundaries and the ALE choices (empty: a structure in vacuum).
struct FlowSetup {
  std::vector<GasBlock> blocks;
  FlowBoundaries boundaries;
  AleOptions ale;
};

class LagrangeSolver {
 public:
  /// Takes the mesh (positions become the initial state) and its blocks; computes masses, volumes, the forces at
  /// t^0 and the first stable time step. With gas blocks, initialize_gas() must follow before the first step.
  LagrangeSolver(const HexMesh& mesh, std::vector<SolidBlock> blocks, double omega, FlowSetup flow = {});

  /// Initial gas state: density and specific internal energy per element (gas elements read), velocity per node
  /// (taken as u^{-1/2}). Computes gas masses, M', the level-0 forces and the stable Δt.
  void initialize_gas(const std::vector<double>& density, const std::vector<double>& energy,
                      const std::vector<double>& vx, const std::vector<double>& vy, const std::vector<double>& vz);
  /// Reference positions of the gas nodes that relaxation returns to (initially the mesh; fixed: Eulerian).
  std::vector<double>& reference_x() { return xref_; }
  std::vector<double>& reference_y() { return yref_; }
  std::vector<double>& reference_z() { return zref_; }
  /// Gas totals at the current level (deterministic sums): mass [kg] and internal energy Σ m e [J].
  double gas_mass() const;
  double gas_internal_energy() const;
  /// What the last advection moved (kinetic-energy loss, boundary mass and energy).
  const RemapReport& last_remap() const { return remap_report_; }
  const std::vector<GasBlock>& gas_blocks() const { return flow_.blocks; }
  FlowBoundaries& boundaries() { return flow_.boundaries; }
  const FlowBoundaries& boundaries() const { return flow_.boundaries; }
  /// The gas block of each element (−1: not gas).
  const std::vector<int>& gas_block_of() const { return gas_block_of_; }
  /// Pressure of a gas element at the current level [Pa].
  double pressure(Index e) const { return -elems_.cur.sxx[e]; }

  /// Advances one step: Δt^{n-1/2} = dt_half, Δt^n = dt. `load` scales the external load shape (NodeFields::ex..).
  /// Returns false, leaving the state at t^n in `cur`, when an element inverts or a value is non-finite;
  /// failed_element() names it.
  bool advance(double dt_half, double dt, double load);
  /// The external load's weight on a substep whose kick spans [t^n + t_offset − ½dt_prev, t^n + t_offset + ½dt]
  /// (time/impulse.hpp's impulse_weight with t = t^n + t_offset); without it a subcycled step holds `load`.
  using SubstepLoad = std::function<double(double t_offset, double dt_prev, double dt)>;
  /// As above; with subcycling on, `substep_load` (may be null) weighs the load on each of the solid's substeps.
  bool advance(double dt_half, double dt, double load, const SubstepLoad* substep_load);

  /// Structural subcycling (issue 14, lagrange/subcycle.cpp): the gas takes the step the caller gives (stable_dt()
  /// is then the gas's), the solid and the nodes tied to it by the constraints (the slide surface's slaves) take
  /// n = ceil(Δt / (solid_cfl · stable_dt(Solid))) equal substeps inside it. Off (the default): the paper's one
  /// common step, unchanged. Throws InputError when a tied node is also on a periodic, inflow or outflow boundary.
  void set_subcycling(bool on, double solid_cfl);
  /// A common-step state continued subcycled (a restart, or the impulse phase after the relaxation's common step):
  /// the first kick spans ½(Δt⁻ + h), each medium's stable step from the saved per-element limits.
  void start_subcycling_from_common_step();
  bool subcycling() const { return subcycle_; }
  /// Substeps of the solid in the last step (1 without subcycling).
  int last_substeps() const { return last_substeps_; }

  /// Stable Δt at the current level (minimum over elements, before the CFL factor) [s].
  double stable_dt() const { return subcycle_ ? stable_dt_of_[1] : stable_dt_; }
  /// Stable Δt of one medium's elements (infinity when it has none) [s].
  double stable_dt(Medium m) const { return stable_dt_of_[static_cast<int>(m)]; }
  /// Medium of each node and element (a node belongs to the medium of its elements: the media share no node).
  const std::vector<std::uint8_t>& node_medium() const { return node_medium_; }
  const std::vector<std::uint8_t>& element_medium() const { return element_medium_; }
  bool has(Medium m) const { return has_medium_[static_cast<int>(m)]; }

  /// A constraint applied after the clamp and the gas boundaries, in the order added (the slide surface).
  void add_constraint(std::unique_ptr<NodeConstraint> c) { constraints_.push_back(std::move(c)); }
  const std::vector<std::unique_ptr<NodeConstraint>>& constraints() const { return constraints_; }
  /// Gas: the reference positions follow a moving structure. `update(x, y, z, xref, yref, zref)` is called each step
  /// with the Lagrangian positions x^{n+1} before the relaxation (fsi/reference_motion.hpp).
  using ReferenceMotion = std::function<void(const double*, const double*, const double*, double*, double*, double*)>;
  void set_reference_motion(ReferenceMotion m) { reference_motion_ = std::move(m); }
  /// The constraint that refused the last step (nullptr: an element failed).
  const NodeConstraint* failed_constraint() const { return failed_constraint_; }
  Index failed_element() const { return failed_element_; }
  /// The element whose stable time step is stable_dt() (the lowest-numbered one of equal limits); a serial scan, for
  /// error messages.
  Index dt_limiting_element() const;
  const StepWork& last_work() const { return work_; }
  const StepWork& last_work(Medium m) const { return work_of_[static_cast<int>(m)]; }

  /// Initial stress (Voigt: xx, yy, zz, xy, yz, zx) of solid elements, and the forces of the level recomputed (a solid
  /// that starts in equilibrium with a load, e.g. the gas pressure on a column's end).
  void prestress(const std::vector<Index>& elements, const std::array<double, 6>& sigma);
  /// The constraints' velocity phase on the current velocities, without forces (consistent initial velocities).
  bool apply_constraints_to_initial_velocities();
  /// Sets all velocities to zero (kinetic-energy damping of dynamic relaxation) and recomputes the forces.
  void stop_motion();
  /// Stops one medium only (the blade relaxing in flowing air: the air keeps flowing).
  void stop_motion(Medium m);
  /// Deterministic sum of ½ m |v|² over one medium's nodes [J].
  double kinetic_energy(Medium m) const;
  /// Sum over elements of ½ σ:C⁻¹:σ V [J].
  double strain_energy() const;
  /// Deterministic sum of ½ m |v|² [J].
  double kinetic_energy() const;

  /// Restart (issue 6; defined in solver_state.cpp): every mutable field a step reads, as named fields of
  /// solver/io/restart.hpp: both levels of the nodal and element state, forces of the next step, nodal and element
  /// masses, reference and relaxed positions, the inflow ghost, stable_dt and the half step, and the boundary state
  /// that evolves (exit pressure, non-reflecting dampers).
  void save_state(std::ostream& out) const;
  /// Reads what save_state wrote into a solver built from the same mesh and setup (after initialize_gas for gas);
  /// throws InputError naming the first field that does not match this model.
  void load_state(std::istream& in);

  NodeFields& nodes() { return nodes_; }
  /// After NodeFields::fixed changed (the in-flow study releasing its held blade): the clamp's node list is rebuilt.
  void fixed_changed() {
    constrained_nodes_.clear();
    solid_held_known_ = false;
  }
  const NodeFields& nodes() const { return nodes_; }
  const ElementFields& elements() const { return elems_; }
  const HexMesh& mesh() const { return mesh_; }
  const std::vector<SolidBlock>& blocks() const { return blocks_; }
  double omega() const { return omega_; }

 private:
  /// Calls io(name, field) for every field of the restart state in file order, `Self` const for saving (solver_state.cpp).
  template <class Self, class IO>
  static void visit_state(Self& self, IO&& io, std::istream* reading = nullptr);
  void advance_velocities(double dt_half, double load);
  void apply_velocity_constraints();
  void advance_positions(double dt_half, double dt, double load);
  /// Elemental update at t^{n+1} and the forces of the next step; `update_state` false only computes forces.
  bool update_elements(double dt, bool update_state);
  /// Gas: velocities of nodes on cylindrical walls turned with the node (after the energy update).
  void turn_wall_velocities();
  /// Gas: mesh relaxation and advection of the level just computed (into `next`).
  bool advance_ale();
  /// Every solid node held in every direction (the in-flow study's held blade, fsi.lock_blade): cached until
  /// fixed_changed().
  bool solid_held();
  /// After the remap, with the solid held: the tied nodes' normal gap velocity the remap left, closed on them at
  /// once (the held solid takes the reaction), before the next level's forces see it. False if it cannot be met.
  bool close_tied_gaps_on_held_solid();
  /// The tied nodes' normal gap velocity at `at`, closed by impulses on them alone (no Coriolis coupling); the
  /// reactions on the solid's nodes added to (rx, ry, rz), the impulses' work on the tied nodes to `work`. False (and
  /// failed_constraint()) if a constraint cannot meet it.
  bool close_tied_gaps(NodeState& at, double* rx, double* ry, double* rz, double& work);
  /// The gas's level-n forces recomputed from the current state (the subcycled step, after the tied nodes' gap
  /// velocity is closed: eq. (15)'s hourglass viscosity of the air reads their velocities).
  void refresh_gas_forces();
  /// Gas: forces of the next level on the final mesh, boundary tractions, periodic folding.
  void compute_gas_forces(bool update_state);
  /// Slip walls, inflow velocity and periodic copies on the velocities `v*` at positions `x*`.
  void apply_gas_velocity_constraints(const NodeState& at);
  /// Minimum stable Δt over all elements, or false naming the lowest failed element.
  bool reduce_dt_limits();

  const HexMesh& mesh_;
  std::vector<SolidBlock> blocks_;
  double omega_;
  NodeFields nodes_;
  ElementFields elems_;
  std::vector<Index> constrained_nodes_;
  double stable_dt_ = 0;
  Index failed_element_ = -1;
  StepWork work_;
  std::vector<std::array<double, 12>> reduction_scratch_;  ///< per medium: kinetic and the six works
  FlowSetup flow_;
  std::vector<int> gas_block_of_;
  std::unique_ptr<Remapper> remapper_;
  std::vector<double> xref_, yref_, zref_, xr_, yr_, zr_;
  RemapReport remap_report_;
  std::vector<double> ghost_density_, ghost_energy_;  ///< per element: non-reflecting inflow ghost (allocated once)
  double dt_half_ = 0;
  mutable std::vector<std::array<double, 1>> scalar_scratch_;
  std::vector<std::uint8_t> node_medium_, element_medium_;
  std::vector<Index> open_nodes_;             ///< nodes of inflow and outflow faces (periodic masters)
  std::vector<double> olx_, oly_, olz_;       ///< their open-boundary pressure load of this level (per mesh node) [N]
  /// Σ over open_nodes_ of the work done at the open boundaries in the step just taken (serial, fixed order) [J].
  double open_boundary_work(double dt_half) const;
  bool has_medium_[2] = {false, false};
  double stable_dt_of_[2] = {0, 0};
  StepWork work_of_[2];
  std::vector<std::unique_ptr<NodeConstraint>> constraints_;
  const NodeConstraint* failed_constraint_ = nullptr;
  bool solid_held_known_ = false, solid_held_ = false;
  std::vector<double> held_rx_, held_ry_, held_rz_;  ///< scratch: the reactions the held solid takes
  MobilityFn mobility_;
  ReferenceMotion reference_motion_;
  /// The constraint phases of the step (constraints_), velocity and position.
  bool apply_constraints_to_velocities();
  /// Forces and stable Δt of the current level recomputed from the current state (prestress, stop_motion(Medium)).
  void recompute_level_forces();
  void apply_constraints_to_positions();

  // Structural subcycling (lagrange/subcycle.cpp).
  bool advance_subcycled(double dt_half, double dt, double load, const SubstepLoad* substep_load);
  /// Eq. (18) and the work sums for the nodes outside the solid's partition (the gas but its tied nodes).
  void advance_gas_positions(double dt_half, double dt, double load);
  /// One substep of the partition (eqs. 16-19 on the solid and the tied nodes; solid elements updated).
  bool solid_substep(double h_kick, double h, double load, const ElementState* in, ElementState* out, double (&ke)[2]);
  bool reduce_solid_dt_limits();
  bool subcycle_ = false;
  double solid_cfl_ = 0.9;
  int last_substeps_ = 1;
  double dt_sub_prev_ = 0;                 ///< the last substep Δt_s, 0 before the first (state: the next step's first kick spans ½(Δt_s⁻ + Δt_s), or ½(Δt⁻ + Δt_s) after a common step)
  std::vector<Index> part_nodes_;          ///< the solid's nodes and the tied nodes, ascending
  std::vector<Index> tied_;                ///< the tied (gas) nodes, ascending
  std::vector<std::uint8_t> in_part_;      ///< per node: 1 in part_nodes_
  std::vector<Index> tied_slot_;           ///< per node: its index in tied_ (−1 none)
  std::vector<Index> solid_elements_;      ///< every solid block's elements
  std::vector<double> rfx_, rfy_, rfz_;    ///< per node: the remap gap's reaction on the solid this air step [N s]
  double reaction_rate_ = 0.0;             ///< 1 / Σ h_kick of this air step: the reaction's force per impulse [1/s]
  bool gap_closed_ = false;                ///< the tied nodes' remap gap closed after the last air step's remap (rf* hold its reaction)
  SlipWalls tied_slip_;                    ///< the walls of the tied nodes only (hub nodes on the blade)
  std::vector<double> tfx_, tfy_, tfz_, thx_, thy_, thz_;  ///< tied nodes: the gas's level-n forces, held
  std::vector<double> tx0_, ty0_, tz0_;    ///< tied nodes: x^n (the gas element update reads it)
  std::vector<double> tux_, tuy_, tuz_;    ///< tied nodes: Σ_k h_k ū_k over the substeps
  std::vector<double> tvx_, tvy_, tvz_;    ///< tied nodes: the velocity after the last substep
  std::vector<double> bkx_, bky_, bkz_, bkvx_, bkvy_, bkvz_;  ///< part_nodes_' level n (restored by a failed step)
  std::vector<double> bk_elems_;           ///< 20 per solid element: its level-n state (restored by a failed step)
  std::vector<std::array<double, 12>> sub_scratch_;
};

}  // namespace tamale
