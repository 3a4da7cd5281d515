// Dynamic relaxation to a steady state by kinetic-energy damping: the paper's blade "numerically stopped at several
// instants" (p. 6). The motion runs undamped; each time the kinetic energy passes a peak, every velocity is zeroed.
// Converged when, at a stop, the kinetic-energy peak is below `tolerance` times the largest peak AND the out-of-balance
// force is below `residual_tolerance` times the centripetal load (after at least `min_stops` stops). The force test is
// the one that proves equilibrium: stops at small high-frequency peaks alone can pass the energy test early.
#pragma once
#include <functional>

#include "solver/io/config.hpp"
#include "solver/lagrange/lagrange_step.hpp"
#include "solver/time/time_step.hpp"

namespace tamale {

struct RelaxationResult {
  bool converged = false;
  int stops = 0;
  long steps = 0;
  double time_s = 0, final_peak_ratio = 0;
  double residual = 0;  ///< |out-of-balance force| / |centripetal load| at the last stop
  double dt_prev = 0;   ///< the last step taken [s] (a following phase continues the staggered steps from it)
};


/// |Σ F| over the free degrees of freedom (stress, hourglass, centripetal) of one medium's nodes relative to their
/// |centripetal load|.
double out_of_balance_ratio(const LagrangeSolver& solver, Medium medium = Medium::Solid);

/// Relaxes with zero external load. `on_step(t, step)` is called after each step (progress, history); the medium
/// ends at rest. Only `medium` is stopped and tested (the blade relaxing in flowing air: the air keeps flowing, p. 6).
/// `residual` replaces out_of_balance_ratio as the force test (the blade in air: the air's load reaches it through the
/// slide surface, which the nodal force arrays do not hold). `dt_prev` continues the steps of a phase before (0: none).
/// Returns false in `ok` if an element failed (the solver's `cur` then holds the last good state).
RelaxationResult relax_dynamically(LagrangeSolver& solver, const TimeStepController& tc, const RelaxConfig& config,
                                   bool& ok, const std::function<void(double, long)>& on_step = {},
                                   Medium medium = Medium::Solid, double dt_prev = 0,
                                   const std::function<double()>& residual = {});

}  // namespace tamale
