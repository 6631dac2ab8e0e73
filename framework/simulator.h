// Simulator: integrates a System's continuous state with SUNDIALS and runs
// its discrete, zero-crossing, breakpoint and publish events.
//
// Hybrid semantics (docs/simulator.md has the exact pseudocode):
//   Initialize(): run initialization events (Diagram::initialization_order(),
//     outputs re-evaluated before each), then the events due at t0
//     (discrete updates, publishes), then start the integrator.
//   AdvanceTo(t_final): while t < t_final:
//     t_stop = min(next periodic update time, next breakpoint, t_final)
//     take one integrator step (ONE_STEP mode, stop time t_stop) with root
//       finding on all witness functions; periodic publishes inside the step
//       run on the dense-output state (no forced stop);
//     at the step's end time t, in this order: handlers of the triggered
//       witnesses (leaf order, then declaration order); every discrete
//       update due at t (all read the same context, committed together);
//       breakpoint bookkeeping; publishes due at t and per-step publishes
//       (leaf order, then declaration order); any of the first three
//       reinitializes the integrator; then the monitor.
//   A diagram without continuous state (and without witnesses) uses no
//   integrator: time jumps from one event time to the next.
#pragma once

#include <blockwork/framework/context.h>
#include <blockwork/framework/event_status.h>
#include <blockwork/framework/system.h>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace blockwork {

enum class IntegratorKind {
  kCvodeBdf,     // CVODE BDF, Newton, direct linear solver (default; stiff)
  kCvodeAdams,   // CVODE Adams-Moulton, fixed-point iteration (non-stiff)
  kArkodeErk,    // ARKODE explicit Dormand-Prince 5(4)
  kArkodeEsdirk  // ARKODE ESDIRK 5(4) 7 stages, L-stable, stiffly accurate
                 // (ARKODE_ESDIRK547L2SA2_7_4_5: all stage times inside the step); stiff
};
std::string to_string(IntegratorKind kind);
/// "bdf", "adams", "erk", "esdirk" (and the to_string names); throws listing the valid names.
IntegratorKind IntegratorKindFromString(const std::string& name);

/// Linear solver of the Newton iteration (CVODE BDF, ARKODE ESDIRK).
///   kDense:  SUNDIALS' difference-quotient Jacobian, LU and solves with Eigen
///            (framework/eigen_dense_solver.h; not SUNDIALS' own dense LU,
///            which is slow at these sizes).
///   kBanded: SUNDIALS' banded difference-quotient Jacobian and band LU.
///   kKlu:    sparse direct (KLU) on a column-grouped finite-difference
///            Jacobian (only if SUNDIALS was built with KLU).
///   kAuto:   chosen from the system when the integrator is created:
///            dense for n <= 30 states; else banded if the band found by the
///            sparsity probe is narrow, mu + ml + 1 <= n / 10 diagonals (mu,
///            ml: upper and lower bandwidth); else KLU when built with it;
///            else dense. Evidence (docs/performance.md section 4, the stiff
///            chain): banded/KLU cost 0.82-0.97 of dense at n = 10, 0.64 at
///            n = 30, 0.30 at n = 100. The probe costs 2(n+1) RHS evaluations
///            and runs only for n > 30. Simulator::linear_solver() tells
///            which one was picked.
enum class LinearSolverKind { kDense, kBanded, kKlu, kAuto };
/// "dense", "banded", "klu", "auto".
std::string to_string(LinearSolverKind kind);

struct SimulatorConfig {
  IntegratorKind integrator{IntegratorKind::kCvodeBdf};
  double rtol{1e-6};
  double atol{1e-8};
  Vector atol_per_state;  // empty: use atol for every state; else one per state
  /// Absolute tolerances by system, applied after atol / atol_per_state, in
  /// order (a later entry overrides an earlier one): {path, a} gives every
  /// continuous state of the system at `path` (a leaf or a sub-diagram, as
  /// Diagram::GetSystemByPath takes it, e.g. "controller/observer"; for a
  /// leaf simulated alone, its name) the absolute tolerance a. Unlike
  /// atol_per_state it does not depend on the order of the leaves, so a
  /// text-file description or a sweep can name the block. An unknown path,
  /// a system without continuous state or a bad value throws at construction.
  std::vector<std::pair<std::string, double>> atol_by_system;
  double max_step{0.0};   // 0: no limit
  double initial_step{0.0};  // 0: the integrator chooses
  /// Most integrator steps allowed between two events (or from the start of
  /// an AdvanceTo call to the first event); exceeding it throws.
  long max_steps{100000};
  int max_bdf_order{5};  // 1..5, CVODE BDF only
  /// Linear solver of the Newton iteration (kCvodeBdf and kArkodeEsdirk only;
  /// see LinearSolverKind). kAuto: dense up to 30 states, else banded for a
  /// narrow band, else KLU (else dense).
  LinearSolverKind linear_solver{LinearSolverKind::kAuto};
  /// For kBanded: -1 derives the bandwidth from the sparsity pattern found by
  /// perturbation at the initial state. (kAuto always derives it.)
  int band_upper{-1}, band_lower{-1};
  /// Newton (BDF, ESDIRK) or fixed-point (Adams) iterations per nonlinear
  /// solve before it counts as a convergence failure; 0: the method's
  /// default (CVODE: 3; ESDIRK: 10, not ARKODE's 3). Ignored by ERK.
  int max_nonlinear_iterations{0};
  /// Safety factor of the nonlinear solver's convergence test (the iteration
  /// stops when its error estimate is below this fraction of the local error
  /// tolerance); 0: the method's default (CVODE: 0.1; ESDIRK: 0.3, not
  /// ARKODE's 0.1). ESDIRK's defaults come from docs/performance.md: with
  /// ARKODE's 3 iterations and 0.1 the Newton iteration failed on 92 % of the
  /// steps of the paper's loop; 10 and 0.3 made it ~6x cheaper. Ignored by ERK.
  double nonlinear_convergence_coefficient{0.0};
  /// Throws (naming block and port/state) when a derivative or output is NaN/Inf.
  bool check_finite{true};
  /// Zeno guard (docs/simulator.md, "Zeno guard"): checks on every located
  /// witness crossing, before its handler runs, that throw a blockwork::Error
  /// naming the witness and the block when the events of a witness
  /// accumulate faster than the integrator can locate them (once they do,
  /// crossings are missed or false ones reported, silently).
  ///   Accumulation: three events of one witness with both intervals below
  ///   zeno_relative_interval * (t - t0), t0 the time of Initialize(),
  ///   unless the witness is firing at a steady rate (2,000 crossings or
  ///   more, the last two intervals at least 0.9 of its mean over its last
  ///   1,000 to 2,000), which therefore never trips it. 0 disables it.
  ///   Valid: 0 or in (0, 1).
  double zeno_relative_interval{1e-6};
  ///   Direction (witnesses declared kRising or kFalling): the guard's rate
  ///   along the trajectory at the root, from one derivative and two witness
  ///   evaluations, must have the declared sign; a "falling" crossing where
  ///   the guard rises is an artifact of the integration error.
  bool check_crossing_direction{true};
};

struct SimulatorStats {
  long steps{0};
  long rhs_evals{0};
  long jacobian_evals{0};
  long nonlinear_iterations{0};
  long nonlinear_convergence_failures{0};
  long error_test_failures{0};
  long root_function_evals{0};
  long discrete_updates{0};
  long witness_events{0};
  long breakpoints{0};
  long reinitializations{0};
  long events() const { return discrete_updates + witness_events + breakpoints; }
};
/// One line, "steps=.. rhs_evals=.. ...", for logs and reports.
std::string to_string(const SimulatorStats& stats);

/// What a monitor returns after each step.
struct MonitorStatus {
  bool stop{false};
  std::string reason;
  static MonitorStatus Continue() { return {}; }
  static MonitorStatus Stop(std::string why) { return {true, std::move(why)}; }
};
using Monitor = std::function<MonitorStatus(const Context&)>;

/// What AdvanceTo returns.
struct SimulationResult {
  /// Why the run ended.
  enum class Reason {
    kReachedFinalTime,   ///< t_final was reached
    kMonitor,            ///< the monitor returned MonitorStatus::Stop
    kReachedTermination  ///< an event handler returned EventStatus::ReachedTermination
  };
  double t_final{0.0};        ///< time reached
  bool stopped_early{false};  ///< true unless the reason is kReachedFinalTime
  Reason reason{Reason::kReachedFinalTime};
  std::string stop_reason;    ///< why, in words; empty when t_final was reached
  std::string stopped_by;     ///< path of the block that reached termination, else empty
};

class Simulator {
 public:
  /// The simulator keeps a reference to `system`, which must outlive it,
  /// and owns its context (created from the system, or the one given).
  explicit Simulator(const System& system, SimulatorConfig config = {});
  Simulator(const System& system, std::unique_ptr<Context> context, SimulatorConfig config = {});
  ~Simulator();

  Context& get_mutable_context() { return *context_; }
  const Context& get_context() const { return *context_; }
  const SimulatorConfig& config() const { return config_; }
  const SimulatorStats& stats() const { return stats_; }
  /// The Newton linear solver in use, with kAuto resolved: set when the
  /// integrator is created (Initialize or the first AdvanceTo); empty before,
  /// and for integrators or systems without one (Adams, ERK, no state).
  std::optional<LinearSolverKind> linear_solver() const;
  /// The absolute tolerance of each continuous state, as the integrator gets
  /// it (atol, atol_per_state and atol_by_system resolved).
  const Vector& absolute_tolerances() const;

  /// Called after every integrator step (after the events at its end time)
  /// with the current context, whose output buffers are then valid.
  void set_monitor(Monitor monitor) { monitor_ = std::move(monitor); }

  /// Runs initialization events and the events due at the initial time
  /// (context().time()), then (re)starts the integrator and resets the
  /// statistics. Called by the first AdvanceTo if not called before; call it
  /// again after changing the context's time.
  void Initialize();
  /// Simulates up to t_final (>= the current time), processing the events
  /// at t_final too. May be called repeatedly; changes made to the context's
  /// state between calls are picked up (the integrator restarts).
  ///
  /// An event handler that returns EventStatus::ReachedTermination ends the
  /// call at the time of its event, after the other events of that instant
  /// (result.reason kReachedTermination, the block in stopped_by); the
  /// context then holds that instant's state with valid outputs, and a later
  /// AdvanceTo continues from there. A handler that returns
  /// EventStatus::Failed makes AdvanceTo throw a blockwork::Error naming the
  /// block, the event and the message; the statistics are up to date.
  SimulationResult AdvanceTo(double t_final);

 private:
  struct Impl;
  const System& system_;
  std::unique_ptr<Context> context_;
  SimulatorConfig config_;
  SimulatorStats stats_;
  Monitor monitor_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace blockwork
