// Dynamic relaxation to a steady state by kinetic-energy damping: the paper's blade "numerically stopped at several
// instants" (p. 6). The motion runs undamped; each time the kinetic energy passes a peak, every velocity is zeroed.
// Converged when, at a stop, the kinetic-energy peak is below `tolerance` times the largest peak AND the out-of-balance
// force is below `residual_tolerance` times the centripetal load (after at least `min_stops` stops). The force test is
// the one that proves equilibrium: stops at small high-frequency peaks alone can pass the energy test early.
// relax.method = "damped" (RelaxConfig::damped): no stops but mass-proportional damping critical for the lowest mode
// (relax.damping_frequency_hz), the tests every sixteenth of its period, the kinetic energy against its largest. For
// an undamped blade in flow, whose stops stall (dynamic_relaxation.cpp).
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
  double omega1 = 0;    ///< relax.method = "damped": the circular frequency its damping is critical for [rad/s]
};


/// What a kinetic-energy stop does. The staggered scheme (eqs. 17-18) carries u^{n+1/2} beside x^{n+1}, and the
/// drop is seen after the step past the peak:
///  - ZeroVelocity (as built, the paper's "velocities zeroed"): u^{n+1/2} = 0 at x^{n+1}. For a mode of θ per step
///    (ωΔt = 2 sin(θ/2)) this is rest half a step before the positions kept, so the mode leaves each stop with
///    amplitude x/cos(θ/2), and it lies up to 1.5 steps past its equilibrium: with eq. (15)'s damping the poorly
///    resolved modes (ωΔt ≈ 0.75-1.45) are damped anyway; without it (assumed_strain) the stops amplify them by up to
///    25 % per stop once they set the stop rhythm (measured: the coarse blade in flow, stops every 2-3 steps growing
///    about 10 % per stop to 65 times the centripetal load).
///  - PeakAtRest: the medium is taken back to x^{n-1/2} = ½(x^{n-1} + x^n), the midpoint of the step that carried
///    the peak (one step of the solver with that displacement as velocity, so stresses and hourglass state follow the
///    motion; the other medium takes that step as usual), and left at rest at that time level: u(t) = 0, i.e. the
///    staggered velocity −½Δt a, whose next step is ½Δt a, the central-difference start from rest (as at t = 0).
///    For the dominant mode this leaves at most half its amplitude (any ωΔt < 2), and every other mode leaves with at
///    most cos(θ/2) of its own: contracting for all modes, undamped or not.
enum class KineticStop { ZeroVelocity, PeakAtRest };

/// |Σ F| over the free degrees of freedom (stress, hourglass, centripetal) of one medium's nodes relative to their
/// |centripetal load|.
double out_of_balance_ratio(const LagrangeSolver& solver, Medium medium = Medium::Solid);

/// Relaxes with zero external load. `on_step(t, step)` is called after each step (progress, history); the medium
/// ends at rest. Only `medium` is stopped and tested (the blade relaxing in flowing air: the air keeps flowing, p. 6).
/// `residual` replaces out_of_balance_ratio as the force test (the blade in air: the air's load reaches it through the
/// slide surface, which the nodal force arrays do not hold). `dt_prev` continues the steps of a phase before (0: none).
/// `stop` chooses what a stop does (above). Returns false in `ok` if an element failed (the solver's `cur` then holds
/// the last good state).
RelaxationResult relax_dynamically(LagrangeSolver& solver, const TimeStepController& tc, const RelaxConfig& config,
                                   bool& ok, const std::function<void(double, long)>& on_step = {},
                                   Medium medium = Medium::Solid, double dt_prev = 0,
                                   const std::function<double()>& residual = {},
                                   KineticStop stop = KineticStop::ZeroVelocity);

}  // namespace tamale
