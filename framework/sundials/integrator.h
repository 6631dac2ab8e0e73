// The simulator's integrator: x' = f(t, x) with root finding on witness
// functions, one step at a time, with dense output. CVODE and ARKODE sit
// behind it (cvode_integrator.cc, arkode_integrator.cc); the simulator never
// sees SUNDIALS. Internal: not installed (SUNDIALS is a private dependency).
#pragma once

#include <blockwork/framework/simulator_config.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace blockwork::internal {

/// What is integrated; the simulator implements it on its context.
class OdeProblem {
 public:
  virtual ~OdeProblem() = default;
  /// xdot = f(t, x), n entries each. Returns 0, or -1 when the evaluation
  /// failed (the problem keeps the error for the simulator to rethrow).
  /// `probe`: a finite-difference probe of the Jacobian's sparsity, where a
  /// non-finite derivative is information, not an error.
  virtual int Derivatives(double t, const double* x, double* xdot, bool probe) = 0;
  /// g = every witness function at (t, x). Returns 0 or -1 as above.
  virtual int Witnesses(double t, const double* x, double* g) = 0;
  /// Throws the error kept by the last failed evaluation.
  [[noreturn]] virtual void RethrowError() = 0;
};

/// Counts since the integrator was created, summed over its restarts.
struct IntegratorCounters {
  long steps{0}, rhs{0}, jacobians{0}, nonlinear_iterations{0}, convergence_failures{0}, error_test_failures{0},
      root_evals{0};
};

/// Everything an integrator is created from.
struct IntegratorSetup {
  const SimulatorConfig* config{nullptr};
  /// Size of the integrated vector, >= 1 (the simulator integrates a dummy
  /// state for a system whose only continuous-time part is its witnesses).
  int n{0};
  /// The absolute tolerance of each entry (n of them); nullptr: config->atol.
  const Vector* atol{nullptr};
  /// One per witness: 1 rising, -1 falling, 0 both.
  std::vector<int> root_directions;
};

class Integrator {
 public:
  /// How a step ended.
  enum class StepEnd { kStep, kStopTime, kRoot };

  virtual ~Integrator() = default;
  /// Continues from (t, x) as from a new initial value (after an event);
  /// the counters carry on. Returns a SUNDIALS flag (< 0: failure).
  virtual int Restart(double t, const double* x) = 0;
  /// One step toward t_stop, never past it: the time reached into *t, the
  /// state into x (n entries), how it ended into *end. Returns a SUNDIALS
  /// flag (< 0: failure; then the problem's kept error, if any, explains it).
  virtual int Step(double t_stop, double* t, double* x, StepEnd* end) = 0;
  /// The state at t, inside the last step, from the integrator's
  /// interpolant, into x.
  virtual int DenseOutput(double t, double* x) = 0;
  /// After a step that ended at a root: found[j] != 0 for each witness j
  /// that crossed.
  virtual void RootsFound(int* found) = 0;
  /// The size of the last step taken.
  virtual double last_step_size() const = 0;
  /// The time the integrator has reached internally (a failed step's too).
  virtual double current_time() const = 0;
  /// The counters so far, the current segment's included.
  virtual IntegratorCounters counters() const = 0;
  /// The Newton linear solver, kAuto resolved; empty for Adams and ERK.
  virtual std::optional<LinearSolverKind> linear_solver() const = 0;
  /// "<FLAG_NAME>: <meaning>[. SUNDIALS: <its last error message>]".
  virtual std::string DescribeFlag(int flag) const = 0;
};

/// A CVODE or ARKODE integrator (config->integrator) started at (t0, x0).
/// Chooses and creates the Newton linear solver (kAuto resolved, a sparsity
/// probe through `problem` when needed); the probe moves no state of the
/// simulator's, but it does evaluate `problem`. Throws blockwork::Error if a
/// SUNDIALS setup call fails.
std::unique_ptr<Integrator> CreateIntegrator(const IntegratorSetup& setup, OdeProblem& problem, double t0,
                                             const double* x0);

}  // namespace blockwork::internal
