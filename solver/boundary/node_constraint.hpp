// The one interface of the step's constraint phases (paper p. 4-6): after eq. (17) every constraint corrects the
// velocities u^{n+1/2} (at the positions x^n), after eq. (18) the positions x^{n+1}. A new constraint is a new class
// plus one add_constraint() line where the model is built; the step (lagrange_step.cpp) calls them in order.
#pragma once
#include <functional>
#include <string_view>
#include <vector>

#include "solver/lagrange/fields.hpp"

namespace tamale {

/// Per-node impulse response B (row-major 3×3): Δu = B p, under the node's own constraints (clamp, slip walls) and
/// the implicit Coriolis solve; the solver provides it.
using MobilityFn = std::function<void(Index node, double (&b)[9])>;

/// What a constraint sees of the step: both node levels, masses, the rotation and the step sizes, and the impulse
/// response of every node under the constraints applied before it (mobility).
struct ConstraintStep {
  NodeState& cur;        ///< x^n, u^{n−1/2}
  NodeState& next;       ///< u^{n+1/2} (velocity phase), x^{n+1} (position phase)
  const NodeFields& nodes;
  double omega = 0, dt_half = 0, dt = 0;
  const MobilityFn* mobility = nullptr;
};

class NodeConstraint {
 public:
  virtual ~NodeConstraint() = default;
  virtual std::string_view name() const noexcept = 0;
  /// Corrects next.v; false if the constraint cannot be met (the step then fails, naming it).
  virtual bool apply_velocity(ConstraintStep& step) = 0;
  /// Corrects next.x.
  virtual void apply_position(ConstraintStep& step) = 0;
  /// Work of the constraint's impulses in the last velocity phase on each medium [J] (0 for workless constraints).
  virtual double last_work(Medium) const noexcept { return 0.0; }
  /// The nodes of the other medium that this constraint ties to the solid (the slide surface's slaves; nullptr: none
  /// named). Structural subcycling moves them on the solid's substeps (lagrange/subcycle.cpp).
  virtual const std::vector<Index>* tied_nodes() const noexcept { return nullptr; }
  /// Structural subcycling: the tied nodes' normal gap velocity at the start of an air step (what the ALE remap left)
  /// closed on the tied nodes alone, the reactions on the solid's nodes added to (rx, ry, rz) [N s] and the work on the
  /// tied nodes to `work`; false if it cannot be met. Constraints that tie no node have nothing to close.
  virtual bool close_tied_gaps(ConstraintStep&, double*, double*, double*, double& work) {
    work = 0.0;
    return true;
  }
  /// Restart: the constraint's evolving state packed into one array (nullptr: none), and its unpacking after a load.
  virtual std::vector<double>* restart_state() { return nullptr; }
  virtual void restart_loaded() {}
};

}  // namespace tamale
