// SimulatorConfig and SimulatorStats: how a Simulator integrates, and what it
// counted. docs/simulator.md, "Settings", gives each setting's meaning and
// the measurements behind the defaults.
#pragma once

#include <blockwork/framework/types.h>

#include <string>
#include <utility>
#include <vector>

namespace blockwork {

/// The integration method.
enum class IntegratorKind {
  kCvodeBdf,     ///< CVODE BDF, Newton, direct linear solver (the default; stiff)
  kCvodeAdams,   ///< CVODE Adams-Moulton, fixed-point iteration (non-stiff)
  kArkodeErk,    ///< ARKODE explicit Dormand-Prince 5(4)
  kArkodeEsdirk  ///< ARKODE ESDIRK 5(4), 7 stages, L-stable, stiffly accurate, all stages inside the step (stiff)
};
/// "cvode_bdf", "cvode_adams", "arkode_erk", "arkode_esdirk".
std::string to_string(IntegratorKind kind);
/// "bdf", "adams", "erk", "esdirk" (and the to_string names); throws listing the valid names.
IntegratorKind IntegratorKindFromString(const std::string& name);

/// Linear solver of the Newton iteration (CVODE BDF, ARKODE ESDIRK).
enum class LinearSolverKind {
  kDense,   ///< difference-quotient Jacobian, LU with Eigen
  kBanded,  ///< banded difference-quotient Jacobian, band LU
  kKlu,     ///< sparse (KLU) LU of a column-grouped finite-difference Jacobian; needs SUNDIALS with KLU
  kAuto     ///< chosen when the integrator is created: dense for at most 30 states; else banded if the
            ///< band found by a sparsity probe spans at most n/10 diagonals; else KLU when available;
            ///< else dense (Simulator::linear_solver() tells which)
};
/// "dense", "banded", "klu", "auto".
std::string to_string(LinearSolverKind kind);

/// Integration settings; the Simulator checks them at construction and
/// throws a blockwork::Error naming the field and the rule it breaks.
struct SimulatorConfig {
  /// The method.
  IntegratorKind integrator{IntegratorKind::kCvodeBdf};
  /// Relative tolerance: finite, >= 0.
  double rtol{1e-6};
  /// Absolute tolerance of every continuous state: finite, >= 0 (> 0 when rtol = 0).
  double atol{1e-8};
  /// Empty, or one absolute tolerance per continuous state (the root
  /// context's continuous_state() order), replacing atol.
  Vector atol_per_state;
  /// Absolute tolerances by system, applied after atol / atol_per_state, in
  /// order (a later entry overrides an earlier one): {path, a} gives every
  /// continuous state of the system at `path` (a leaf or a sub-diagram, as
  /// Diagram::GetSystemByPath takes it, for example "controller/observer"; for a
  /// leaf simulated alone, its name) the absolute tolerance a. Unlike
  /// atol_per_state it does not depend on the order of the leaves. An
  /// unknown path, a system without continuous state or a bad value throws.
  std::vector<std::pair<std::string, double>> atol_by_system;
  /// Largest step; 0: no limit.
  double max_step{0.0};
  /// First step; 0: the integrator chooses.
  double initial_step{0.0};
  /// Most integrator steps allowed between two events (or from the start of
  /// an AdvanceTo call to the first event); exceeding it throws. > 0.
  long max_steps{100000};
  /// Most firings of one periodic event (discrete update or publish) that an
  /// AdvanceTo call may need: a call whose interval would need more throws at
  /// its start, naming the block and the period (a period far too small for
  /// the interval, which would take forever). > 0.
  long max_events{100000000};
  /// Highest BDF order, 1..5 (kCvodeBdf only).
  int max_bdf_order{5};
  /// Linear solver of the Newton iteration (kCvodeBdf and kArkodeEsdirk).
  LinearSolverKind linear_solver{LinearSolverKind::kAuto};
  /// For kBanded: the upper bandwidth, or -1 to derive it from the sparsity
  /// found by perturbation at the initial state (kAuto always derives it).
  int band_upper{-1};
  /// For kBanded: the lower bandwidth, or -1 (as band_upper).
  int band_lower{-1};
  /// Newton (BDF, ESDIRK) or fixed-point (Adams) iterations per nonlinear
  /// solve before it counts as a convergence failure; 0: the method's
  /// default (CVODE: 3; ESDIRK: 10). Ignored by ERK.
  int max_nonlinear_iterations{0};
  /// Safety factor of the nonlinear solver's convergence test, in (0, 1]
  /// (the iteration stops when its error estimate is below this fraction of
  /// the local error tolerance); 0: the method's default (CVODE: 0.1;
  /// ESDIRK: 0.3). Ignored by ERK.
  double nonlinear_convergence_coefficient{0.0};
  /// Throw (naming the block and port or state) when a derivative, an
  /// output or a discrete state is NaN or infinite.
  bool check_finite{true};
  /// Zeno guard, accumulation check (docs/simulator.md, "Zeno guard"):
  /// throws, naming the witness and the block, when three events of one
  /// witness have both intervals below zeno_relative_interval * (t - t0)
  /// (t0 the time of Initialize), unless the witness fires at a steady rate.
  /// 0 disables it; else in (0, 1).
  double zeno_relative_interval{1e-6};
  /// Zeno guard, direction check: a crossing of a kRising or kFalling
  /// witness whose guard moves the other way along the trajectory at the
  /// root throws (it is an artifact of the integration error).
  bool check_crossing_direction{true};
};

/// What a simulation counted since the last Initialize (summed over the
/// integrator's restarts).
struct SimulatorStats {
  long steps{0};                           ///< integrator steps
  long rhs_evals{0};                       ///< derivative evaluations, the Jacobian's and the probes' included
  long jacobian_evals{0};                  ///< Jacobian evaluations
  long nonlinear_iterations{0};            ///< Newton or fixed-point iterations
  long nonlinear_convergence_failures{0};  ///< nonlinear solves that failed
  long error_test_failures{0};             ///< steps rejected by the local error test
  long root_function_evals{0};             ///< evaluations of all witness functions
  long discrete_updates{0};                ///< periodic discrete updates run
  long witness_events{0};                  ///< witness handlers run
  long breakpoints{0};                     ///< time breakpoints passed
  long reinitializations{0};               ///< integrator restarts
  /// Discrete updates, witness events and breakpoints.
  long events() const { return discrete_updates + witness_events + breakpoints; }
};
/// One line, "steps=.. rhs_evals=.. ...", for logs and reports.
std::string to_string(const SimulatorStats& stats);

}  // namespace blockwork
