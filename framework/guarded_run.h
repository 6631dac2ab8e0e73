// A simulation run to its end time with a divergence guard, and the words
// for how it ended. Every runner uses this (diagrams/paper_run's
// RunClosedLoop, io/run's RunDiagramFile), so a diverging or failing run is
// reported the same way by each:
//
//   "diverged at t = 0.314 s: loop/plant.x1 = 1.2e+06 (guard: finite and |x| <= 1e+06)"
//   "solver failure at t = 0.5 s: Simulator: ... block 'loop/ball' ..."
//
//   Simulator sim(*diagram, config);
//   GuardedRunOptions guard;
//   guard.state_limit = 1e6;
//   const GuardedRunOutcome out = RunGuarded(sim, 10.0, guard);
//   if (out.ending != GuardedRunOutcome::Ending::kCompleted) std::cerr << out.message << "\n";
#pragma once

#include <blockwork/framework/simulator.h>

#include <string>

namespace blockwork {

/// "diverged at t = <t> s: <state> = <value> (guard: finite and |x| <= <limit>)",
/// the numbers to 6 significant digits.
std::string DivergedMessage(double t, const std::string& state, double value, double limit);

/// "solver failure at t = <t> s: <what>", t to 6 significant digits.
std::string SolverFailureMessage(double t, const std::string& what);

/// A monitor that stops the run, with DivergedMessage as the reason, at the
/// first step that ends with an entry of the continuous state not finite or
/// larger than `state_limit` in magnitude. The entry is named "<leaf
/// path>.<state name>" (ContinuousStateNames of the context's system).
Monitor MakeDivergenceGuard(double state_limit);

/// How RunGuarded runs.
struct GuardedRunOptions {
  /// The divergence guard's bound (MakeDivergenceGuard); 0: no guard (the
  /// simulator's own finiteness check, SimulatorConfig::check_finite, still
  /// applies). Must not be negative or NaN.
  double state_limit{0.0};
  /// Called after every step the guard let pass (progress output, say); a
  /// Stop ends the run with Ending::kStopped and its reason. May be empty.
  Monitor monitor;
};

/// How a guarded run ended.
struct GuardedRunOutcome {
  /// Why the run ended.
  enum class Ending {
    kCompleted,   ///< t_final reached
    kTerminated,  ///< a block's event returned EventStatus::ReachedTermination (stopped_by names it)
    kDiverged,    ///< the divergence guard stopped it
    kStopped,     ///< GuardedRunOptions::monitor stopped it
    kFailed       ///< Initialize or AdvanceTo threw (a solver failure, a Zeno run, a block's failed event, ...)
  };
  Ending ending{Ending::kCompleted};  ///< why the run ended
  double t_reached{0.0};  ///< the time the run ended at [s]
  /// "completed"; the block's reason ("block '...' reached termination at
  /// t = ... (...): ..."); DivergedMessage; the monitor's reason; or
  /// SolverFailureMessage with the exception's message.
  std::string message;
  std::string stopped_by;  ///< kTerminated: the path of the block; else empty
};

/// Initializes `simulator` and advances it to `t_final` with the guard and
/// the monitor of `options` (the simulator's monitor is replaced). Never
/// throws for what happens during the run: every exception of Initialize or
/// AdvanceTo becomes Ending::kFailed. Throws blockwork::Error for a negative
/// or NaN state_limit. The simulator's stats() are the run's afterwards.
GuardedRunOutcome RunGuarded(Simulator& simulator, double t_final, const GuardedRunOptions& options);

}  // namespace blockwork
