// Simulator: SUNDIALS CVODE / ARKODE behind one interface, plus the hybrid
// event loop. docs/simulator.md gives the semantics as pseudocode; the code
// below follows it step by step (AdvanceTo, ProcessEventsAt).
#include <blockwork/framework/simulator.h>

#include <blockwork/framework/compiled_vector_ops.h>
#include <blockwork/framework/diagram.h>
#include <blockwork/framework/eigen_dense_solver.h>
#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/leaf_system.h>

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#ifdef BLOCKWORK_HAVE_KLU
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <ostream>
#include <sstream>

namespace blockwork {

using internal::ContextAccess;
using internal::DiagramAccess;
using internal::LeafSystemAccess;
using internal::SystemAccess;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

// LinearSolverKind::kAuto: dense up to this many states (docs/performance.md
// section 4: banded/KLU pay off from about 30 states on).
constexpr int kAutoDenseMaxStates = 30;
// ESDIRK's Newton settings when SimulatorConfig leaves them at 0 (ARKODE's own
// are 3 and 0.1). docs/performance.md, "Methods": on the paper's loop the
// Newton iteration then failed on 92 % of the steps, each failure costing a
// fresh Jacobian and a smaller step; with 10 and 0.3, 43 failures in 2,137
// steps and ~1/9 of the RHS evaluations.
constexpr int kEsdirkMaxNonlinearIterations = 10;
constexpr double kEsdirkNonlinearConvergenceCoefficient = 0.3;

#ifdef BLOCKWORK_HAVE_KLU
constexpr bool kHaveKlu = true;
#else
constexpr bool kHaveKlu = false;
#endif

std::string Num(double v, int precision = 12) {
  if (std::isnan(v)) return "nan";  // the sign of a NaN means nothing
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

// Meaning of the SUNDIALS return flags we can get from a step (CVODE and
// ARKODE share the numbering of these).
const char* FlagMeaning(int flag) {
  switch (flag) {
    case CV_TOO_MUCH_WORK: return "too many internal steps";
    case CV_TOO_MUCH_ACC: return "the requested accuracy cannot be reached (tolerances too tight)";
    case CV_ERR_FAILURE:
      return "the local error test failed repeatedly or with |h| = hmin (a discontinuity or "
             "non-smooth right-hand side?)";
    case CV_CONV_FAILURE:
      return "the nonlinear solver failed to converge repeatedly (stiff system with a "
             "non-stiff method, or a bad Jacobian?)";
    case CV_LINIT_FAIL: return "the linear solver failed to initialize";
    case CV_LSETUP_FAIL: return "the linear solver setup (Jacobian) failed";
    case CV_LSOLVE_FAIL: return "the linear solve failed";
    case CV_RHSFUNC_FAIL: return "the time-derivative evaluation failed unrecoverably";
    case CV_FIRST_RHSFUNC_ERR: return "the first time-derivative evaluation failed";
    case CV_REPTD_RHSFUNC_ERR: return "repeated recoverable time-derivative failures";
    case CV_UNREC_RHSFUNC_ERR: return "an unrecoverable time-derivative failure";
    case CV_RTFUNC_FAIL: return "a witness (root) function evaluation failed";
    case CV_ILL_INPUT: return "illegal input";
    case CV_TOO_CLOSE: return "the output time is too close to the current time";
    case CV_MEM_FAIL: return "memory allocation failed";
    default: return "integrator failure";
  }
}

}  // namespace

std::string to_string(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kCvodeBdf: return "cvode_bdf";
    case IntegratorKind::kCvodeAdams: return "cvode_adams";
    case IntegratorKind::kArkodeErk: return "arkode_erk";
    case IntegratorKind::kArkodeEsdirk: return "arkode_esdirk";
  }
  return "unknown";
}

std::string to_string(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::kDense: return "dense";
    case LinearSolverKind::kBanded: return "banded";
    case LinearSolverKind::kKlu: return "klu";
    case LinearSolverKind::kAuto: return "auto";
  }
  return "unknown";
}

std::string to_string(const SimulatorStats& s) {
  std::ostringstream os;
  os << "steps=" << s.steps << " rhs_evals=" << s.rhs_evals << " jacobian_evals=" << s.jacobian_evals
     << " nonlinear_iterations=" << s.nonlinear_iterations
     << " nonlinear_convergence_failures=" << s.nonlinear_convergence_failures
     << " error_test_failures=" << s.error_test_failures << " root_function_evals=" << s.root_function_evals
     << " discrete_updates=" << s.discrete_updates << " witness_events=" << s.witness_events
     << " breakpoints=" << s.breakpoints << " reinitializations=" << s.reinitializations;
  return os.str();
}

IntegratorKind IntegratorKindFromString(const std::string& name) {
  if (name == "bdf" || name == "cvode_bdf") return IntegratorKind::kCvodeBdf;
  if (name == "adams" || name == "cvode_adams") return IntegratorKind::kCvodeAdams;
  if (name == "erk" || name == "arkode_erk") return IntegratorKind::kArkodeErk;
  if (name == "esdirk" || name == "arkode_esdirk") return IntegratorKind::kArkodeEsdirk;
  throw Error("Unknown integrator '" + name + "'; valid names: " +
              QuoteList({"bdf", "adams", "erk", "esdirk", "cvode_bdf", "cvode_adams",
                         "arkode_erk", "arkode_esdirk"}));
}

// ============================================================================
struct Simulator::Impl {
  // ---- flattened events (leaf order, then declaration order) --------------
  struct Update {
    int leaf;
    const DiscreteUpdateFn* update;
    LeafSystem::EventTiming timing;
    long k;       // index of the next sample
    double next;  // offset + k * period
  };
  struct Publish {
    int leaf;
    const ContextHandler* publish;
    LeafSystem::EventTiming timing;
    bool per_step;
    long k;
    double next;
  };
  struct Witness {
    int leaf;
    const LeafSystem::WitnessDeclaration* declaration;
    const WitnessGuard* guard;
    const ContextHandler* handler;
  };
  // Zeno guard bookkeeping, one per witness (SimulatorConfig::zeno_relative_interval).
  struct WitnessHistory {
    long count{0};        // crossings located since Initialize
    double last{0.0};     // time of the last one
    double previous_interval{0.0};
    int short_run{0};     // consecutive intervals below the guard's threshold
    // Times of its crossings number kZenoWindow * m (newer) and
    // kZenoWindow * (m - 1) (older), m = count / kZenoWindow: from the older
    // one on, its last kZenoWindow to 2 kZenoWindow crossings, whose mean
    // interval tells a steady rate from an accumulation.
    double mark_new{0.0}, mark_old{0.0};
  };
  // A witness with at least 2 kZenoWindow crossings whose last two intervals
  // sum to at least kZenoSteadyFraction of two mean intervals of that window
  // is firing at a steady rate and does not trip the accumulation check.
  static constexpr long kZenoWindow = 1000;
  static constexpr double kZenoSteadyFraction = 0.9;
  // Integrator counters as SUNDIALS reports them for the current segment
  // (they restart at every reinitialization).
  struct Counters {
    long steps{0}, rhs{0}, jac{0}, nli{0}, ncf{0}, etf{0}, roots{0};
  };

  explicit Impl(Simulator& s);
  ~Impl() { FreeIntegrator(); }

  void Initialize();
  SimulationResult AdvanceTo(double t_final);

  // setup
  void Validate() const;
  void Flatten();
  void ResetSampleCounters(double t0);
  void CreateIntegrator();
  void FreeIntegrator();
  void DetectSparsity(std::vector<std::vector<int>>& rows_of_col);
  void ResolveAbsoluteTolerances();
  static void Bandwidths(const std::vector<std::vector<int>>& rows_of_col, int* mu, int* ml);
  void Reinitialize();

  // stepping
  double NextEventTime() const;
  int Step(double t_stop, double* t_ret);
  /// Runs the periodic publishes due strictly inside (t_prev, t_cur) on the
  /// dense output; returns t_cur, or the time of a publish that reached
  /// termination (the context is left there).
  double DensePublishes(double t_prev, double t_cur);
  bool ProcessEventsAt(double t, bool root_found);
  void CheckWitnessEvents(double t);
  bool GuardChangeAtRoot(std::size_t j, double t, double interval, double* change, double* d);
  void RunInitializationEvents();
  void RunPublishesAt(double t);
  /// Acts on a handler's status: throws for a failure, records the first
  /// termination of the instant.
  void Report(const EventStatus& status, int leaf, const char* event, double t);
  void DetectExternalChanges();

  // errors, statistics
  void RethrowPending();
  [[noreturn]] void ThrowFlag(int flag, double t_from, double t_stop);
  std::string NonFiniteDerivativeMessage(double t, ConstVectorMap xdot) const;
  /// True if an output buffer holds a NaN/Inf; describes the first one
  /// (evaluation order) into *os when given.
  bool ScanOutputs(std::ostream* os) const;
  void CheckOutputsFinite(double t, bool evaluated);
  Counters ReadCounters() const;
  void SyncStats();

  // SUNDIALS callbacks
  static int Rhs(double t, N_Vector y, N_Vector ydot, void* user);
  static int Roots(double t, N_Vector y, double* g, void* user);
  static int SparseJacobian(double t, N_Vector y, N_Vector fy, SUNMatrix J, void* user,
                            N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);
  static void ErrorHandler(int code, const char* module, const char* function, char* msg,
                           void* user);

  bool is_cvode() const {
    return config.integrator == IntegratorKind::kCvodeBdf ||
           config.integrator == IntegratorKind::kCvodeAdams;
  }
  bool uses_linear_solver() const {
    return config.integrator == IntegratorKind::kCvodeBdf ||
           config.integrator == IntegratorKind::kArkodeEsdirk;
  }
  static double SampleTime(double period, double offset, long k) {
    return offset + static_cast<double>(k) * period;  // multiplied, never accumulated
  }

  Simulator& sim;
  const System& system;
  Context& context;
  const SimulatorConfig& config;
  SimulatorStats& stats;
  const Diagram* diagram;  // null when the simulated system is a single leaf

  int num_leaves{0};
  int nx{0};    // continuous states of the system
  int nint{0};  // size of the integrated vector (nx, or 1 for a dummy state)
  std::vector<int> xc_offset, xd_offset;
  std::vector<Update> updates;
  std::vector<Publish> publishes;
  std::vector<Witness> witnesses;
  std::vector<double> breakpoints;  // sorted, unique
  std::size_t next_breakpoint{0};
  bool has_periodic_publishes{false};

  Vector xd_scratch;  // next discrete state, preallocated
  Vector xd_last;     // discrete state when the last AdvanceTo returned
  Vector x_accepted;  // continuous state before the current step
  double t_last{0.0};
  std::vector<int> root_dir, roots_found;
  std::vector<WitnessHistory> witness_history;  // sized once (Flatten); the guard never allocates
  Vector zeno_xdot;                             // derivative at a root (direction check)
  Vector atol_effective;                        // per state: atol, atol_per_state, atol_by_system
  double t_init{0.0};                           // time of the last Initialize

  // SUNDIALS objects, one SUNContext per simulator
  SUNContext sunctx{nullptr};
  void* mem{nullptr};
  N_Vector y{nullptr}, dky{nullptr}, abstol{nullptr};
  SUNMatrix A{nullptr};
  SUNLinearSolver LS{nullptr};
  SUNNonlinearSolver NLS{nullptr};
  std::optional<LinearSolverKind> linear_solver_used;  // kAuto resolved; empty: none
  // sparse finite-difference Jacobian (KLU)
  std::vector<long> jac_colptr, jac_rowidx;
  std::vector<std::vector<int>> jac_groups;
  Vector jac_delta;
  long own_rhs_evals{0};  // RHS evaluations SUNDIALS does not count (ours)
  long own_root_evals{0};  // witness evaluations SUNDIALS does not count (the Zeno direction check)

  // The first EventStatus::ReachedTermination not yet returned by AdvanceTo.
  bool termination_pending{false};
  std::string termination_reason, termination_block;

  bool initialized{false};
  bool integrating{false};
  bool need_reinit{false};
  bool in_jacobian_probe{false};
  long steps_since_event{0};
  Counters base;  // sums over finished integrator segments
  std::exception_ptr pending;
  std::string sundials_message;
};

Simulator::Impl::Impl(Simulator& s)
    : sim(s), system(s.system_), context(*s.context_), config(s.config_), stats(s.stats_),
      diagram(s.system_.is_diagram() ? static_cast<const Diagram*>(&s.system_) : nullptr) {
  nx = system.num_continuous_states();
  Validate();
  ResolveAbsoluteTolerances();
  Flatten();
  xd_scratch = Vector::Zero(system.num_discrete_states());
  xd_last = xd_scratch;
  x_accepted = Vector::Zero(nx);
  zeno_xdot = Vector::Zero(nx);
}

namespace {
// One absolute tolerance of one state or system, named `what`
// ("atol_per_state[3]", "atol_by_system['solo']").
void CheckAbsoluteTolerance(const std::string& what, double a, double rtol) {
  const std::string head = "SimulatorConfig." + what + " = " + Num(a) + " is invalid: ";
  if (!(std::isfinite(a) && a >= 0)) throw Error(head + "must be finite and >= 0");
  if (rtol == 0 && a == 0) throw Error(head + "must be > 0 when rtol = 0 (the error weight would be infinite)");
}
}  // namespace

// atol, then atol_per_state, then atol_by_system in order, into atol_effective.
void Simulator::Impl::ResolveAbsoluteTolerances() {
  atol_effective = config.atol_per_state.size() == nx ? config.atol_per_state : Vector::Constant(nx, config.atol);
  for (const auto& [path, a] : config.atol_by_system) {
    const std::string what = "SimulatorConfig.atol_by_system['" + path + "']";
    const System* target = nullptr;
    if (diagram != nullptr) {
      try {
        target = &diagram->GetSystemByPath(path);
      } catch (const Error& e) {
        throw Error(what + ": no such system in '" + system.name() + "' (" + e.what() + ")");
      }
    } else if (path == system.name()) {
      target = &system;
    } else {
      throw Error(what + ": no such system; the simulated system is the leaf '" + system.name() + "'");
    }
    if (target->num_continuous_states() == 0)
      throw Error(what + ": '" + target->path_name() + "' has no continuous state");
    CheckAbsoluteTolerance("atol_by_system['" + path + "']", a, config.rtol);
    for (const LeafSystem* leaf : target->leaves()) {
      const int n = leaf->num_continuous_states();
      if (n == 0) continue;
      const int offset = diagram != nullptr ? diagram->continuous_state_offset(*leaf) : 0;
      atol_effective.segment(offset, n).setConstant(a);
    }
  }
}

void Simulator::Impl::Validate() const {
  const SimulatorConfig& c = config;
  auto bad = [](const std::string& what, const std::string& value, const std::string& rule) {
    throw Error("SimulatorConfig." + what + " = " + value + " is invalid: " + rule);
  };
  if (!(std::isfinite(c.rtol) && c.rtol >= 0)) bad("rtol", Num(c.rtol), "must be finite and >= 0");
  if (!(std::isfinite(c.atol) && c.atol >= 0)) bad("atol", Num(c.atol), "must be finite and >= 0");
  if (c.atol_per_state.size() != 0) {
    if (c.atol_per_state.size() != nx)
      bad("atol_per_state", "(a vector of size " + std::to_string(c.atol_per_state.size()) + ")",
          "must be empty or have one entry per continuous state (" + std::to_string(nx) + ")");
    for (int i = 0; i < nx; ++i)
      CheckAbsoluteTolerance("atol_per_state[" + std::to_string(i) + "]", c.atol_per_state[i], c.rtol);
  } else if (c.rtol == 0 && c.atol == 0) {
    bad("atol", Num(c.atol), "must be > 0 when rtol = 0 (the error weight would be infinite)");
  }
  if (!(c.max_step >= 0)) bad("max_step", Num(c.max_step), "must be >= 0 (0: no limit)");
  if (!(std::isfinite(c.initial_step) && c.initial_step >= 0))
    bad("initial_step", Num(c.initial_step), "must be finite and >= 0 (0: chosen by the integrator)");
  if (c.max_steps <= 0) bad("max_steps", std::to_string(c.max_steps), "must be > 0");
  if (c.max_bdf_order < 1 || c.max_bdf_order > 5)
    bad("max_bdf_order", std::to_string(c.max_bdf_order), "must be in 1..5");
  if (c.max_nonlinear_iterations < 0)
    bad("max_nonlinear_iterations", std::to_string(c.max_nonlinear_iterations),
        "must be >= 0 (0: the method's default)");
  if (!(std::isfinite(c.nonlinear_convergence_coefficient) && c.nonlinear_convergence_coefficient >= 0 &&
        c.nonlinear_convergence_coefficient <= 1))
    bad("nonlinear_convergence_coefficient", Num(c.nonlinear_convergence_coefficient),
        "must be 0 (the method's default) or in (0, 1] (a fraction of the local error tolerance)");
  if (!(std::isfinite(c.zeno_relative_interval) && c.zeno_relative_interval >= 0 && c.zeno_relative_interval < 1))
    bad("zeno_relative_interval", Num(c.zeno_relative_interval),
        "must be 0 (no Zeno guard) or in (0, 1) (a fraction of the simulated time)");
  if (c.linear_solver == LinearSolverKind::kBanded) {
    for (auto [name, w] : {std::pair<const char*, int>{"band_upper", c.band_upper},
                           std::pair<const char*, int>{"band_lower", c.band_lower}}) {
      if (w < -1 || (nx > 0 && w > nx - 1))
        bad(name, std::to_string(w),
            "must be -1 (derived) or in 0.." + std::to_string(std::max(nx - 1, 0)));
    }
  }
#ifndef BLOCKWORK_HAVE_KLU
  if (c.linear_solver == LinearSolverKind::kKlu)
    bad("linear_solver", "kKlu", "SUNDIALS was built without KLU; use kDense, kBanded or kAuto");
#endif
}

void Simulator::Impl::Flatten() {
  const auto& leaves = system.leaves();
  num_leaves = static_cast<int>(leaves.size());
  xc_offset.assign(num_leaves, 0);
  xd_offset.assign(num_leaves, 0);
  for (int k = 0; k < num_leaves; ++k) {
    const LeafSystem& leaf = *leaves[k];
    if (diagram) {
      xc_offset[k] = DiagramAccess::continuous_state_offset(*diagram, k);
      xd_offset[k] = DiagramAccess::discrete_state_offset(*diagram, k);
    }
    const auto& ups = leaf.periodic_discrete_updates();
    for (int i = 0; i < static_cast<int>(ups.size()); ++i) {
      const LeafSystem::EventTiming& u = ups[i];
      if (!(std::isfinite(u.period) && u.period > 0 && std::isfinite(u.offset) && u.offset >= 0))
        throw Error("Simulator: block '" + leaf.path_name() + "' has a periodic discrete update with period " +
                    Num(u.period) + " and offset " + Num(u.offset) +
                    "; expected period > 0 and offset >= 0");
      updates.push_back({k, &LeafSystemAccess::discrete_update(leaf, i), u, 0, u.offset});
    }
    const auto& pubs = leaf.publish_events();
    for (int i = 0; i < static_cast<int>(pubs.size()); ++i) {
      const LeafSystem::EventTiming& p = pubs[i];
      const bool per_step = p.period == 0;
      if (!per_step && !(std::isfinite(p.period) && p.period > 0 && std::isfinite(p.offset) &&
                         p.offset >= 0))
        throw Error("Simulator: block '" + leaf.path_name() + "' has a periodic publish with period " +
                    Num(p.period) + " and offset " + Num(p.offset) +
                    "; expected period > 0 (or 0: every step) and offset >= 0");
      publishes.push_back({k, &LeafSystemAccess::publish(leaf, i), p, per_step, 0, per_step ? kInf : p.offset});
      if (!per_step) has_periodic_publishes = true;
    }
    const auto& wits = leaf.witness_functions();
    for (int i = 0; i < static_cast<int>(wits.size()); ++i)
      witnesses.push_back(
          {k, &wits[i], &LeafSystemAccess::witness_guard(leaf, i), &LeafSystemAccess::witness_handler(leaf, i)});
    for (double tb : leaf.time_breakpoints()) {
      if (!std::isfinite(tb))
        throw Error("Simulator: block '" + leaf.path_name() + "' declares a non-finite time breakpoint " +
                    Num(tb));
      breakpoints.push_back(tb);
    }
  }
  std::sort(breakpoints.begin(), breakpoints.end());
  breakpoints.erase(std::unique(breakpoints.begin(), breakpoints.end()), breakpoints.end());
  root_dir.resize(witnesses.size());
  roots_found.assign(witnesses.size(), 0);
  witness_history.assign(witnesses.size(), WitnessHistory{});
  for (std::size_t j = 0; j < witnesses.size(); ++j) {
    switch (witnesses[j].declaration->direction) {
      case CrossingDirection::kRising: root_dir[j] = 1; break;
      case CrossingDirection::kFalling: root_dir[j] = -1; break;
      case CrossingDirection::kBoth: root_dir[j] = 0; break;
    }
  }
}

void Simulator::Impl::ResetSampleCounters(double t0) {
  // k = the first sample index with offset + k * period >= t0.
  auto first = [t0](double period, double offset) {
    if (t0 <= offset) return 0L;
    long k = static_cast<long>(std::ceil((t0 - offset) / period));
    while (k > 0 && SampleTime(period, offset, k - 1) >= t0) --k;
    while (SampleTime(period, offset, k) < t0) ++k;
    return k;
  };
  for (Update& u : updates) {
    u.k = first(u.timing.period, u.timing.offset);
    u.next = SampleTime(u.timing.period, u.timing.offset, u.k);
  }
  for (Publish& p : publishes) {
    if (p.per_step) continue;
    p.k = first(p.timing.period, p.timing.offset);
    p.next = SampleTime(p.timing.period, p.timing.offset, p.k);
  }
  next_breakpoint = static_cast<std::size_t>(
      std::upper_bound(breakpoints.begin(), breakpoints.end(), t0) - breakpoints.begin());
}

// ---- SUNDIALS callbacks ------------------------------------------------------

int Simulator::Impl::Rhs(double t, N_Vector yv, N_Vector ydot, void* user) {
  Impl& s = *static_cast<Impl*>(user);
  try {
    double* dd = N_VGetArrayPointer(ydot);
    if (s.nx == 0) {  // dummy state integrated only to locate time-only witnesses
      dd[0] = 0.0;
      return 0;
    }
    VectorMap x = s.context.get_mutable_continuous_state();
    x = ConstVectorMap(N_VGetArrayPointer(yv), s.nx);
    s.context.SetTime(t);
    VectorMap xdot(dd, s.nx);
    s.system.CalcTimeDerivatives(s.context, xdot);
    if (s.config.check_finite && !s.in_jacobian_probe && !xdot.allFinite()) {
      s.pending = std::make_exception_ptr(Error(s.NonFiniteDerivativeMessage(t, ConstVectorMap(dd, s.nx))));
      return -1;
    }
    return 0;
  } catch (...) {
    s.pending = std::current_exception();
    return -1;
  }
}

int Simulator::Impl::Roots(double t, N_Vector yv, double* g, void* user) {
  Impl& s = *static_cast<Impl*>(user);
  try {
    if (s.nx > 0) {
      VectorMap x = s.context.get_mutable_continuous_state();
      x = ConstVectorMap(N_VGetArrayPointer(yv), s.nx);
    }
    s.context.SetTime(t);
    SystemAccess::CalcOutputsNeededByWitnesses(s.system, s.context);  // not the whole diagram: called every step
    for (std::size_t j = 0; j < s.witnesses.size(); ++j) {
      const Witness& w = s.witnesses[j];
      g[j] = (*w.guard)(ContextAccess::leaf_context(s.context, w.leaf));
      if (s.config.check_finite && !std::isfinite(g[j])) {
        s.pending = std::make_exception_ptr(Error(
            "Simulator: witness function '" + w.declaration->name + "' of block '" +
            s.system.leaves()[w.leaf]->path_name() + "' returned " + Num(g[j]) + " at t = " + Num(t)));
        return -1;
      }
    }
    return 0;
  } catch (...) {
    s.pending = std::current_exception();
    return -1;
  }
}

int Simulator::Impl::SparseJacobian(double t, N_Vector yv, N_Vector fy, SUNMatrix J, void* user,
                                    N_Vector tmp1, N_Vector tmp2, N_Vector tmp3) {
#ifdef BLOCKWORK_HAVE_KLU
  Impl& s = *static_cast<Impl*>(user);
  const int n = s.nint;
  const double* yd = N_VGetArrayPointer(yv);
  const double* f0 = N_VGetArrayPointer(fy);
  double* yp = N_VGetArrayPointer(tmp1);
  const double* fp = N_VGetArrayPointer(tmp2);
  const double* ewt = N_VGetArrayPointer(tmp3);
  if (s.is_cvode()) CVodeGetErrWeights(s.mem, tmp3);
  else ARKStepGetErrWeights(s.mem, tmp3);
  std::copy(yd, yd + n, yp);
  double* data = SUNSparseMatrix_Data(J);
  sunindextype* colptr = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rowidx = SUNSparseMatrix_IndexValues(J);
  for (int j = 0; j <= n; ++j) colptr[j] = static_cast<sunindextype>(s.jac_colptr[j]);
  for (std::size_t p = 0; p < s.jac_rowidx.size(); ++p)
    rowidx[p] = static_cast<sunindextype>(s.jac_rowidx[p]);
  const double srur = std::sqrt(kEps);
  for (const auto& group : s.jac_groups) {
    for (int j : group) {
      const double scale = ewt[j] > 0 ? 1.0 / ewt[j] : 1.0;
      s.jac_delta[j] = srur * std::max(std::abs(yd[j]), scale);
      yp[j] = yd[j] + s.jac_delta[j];
    }
    ++s.own_rhs_evals;
    const int ret = Rhs(t, tmp1, tmp2, user);
    if (ret != 0) return ret;
    for (int j : group) {
      for (long p = s.jac_colptr[j]; p < s.jac_colptr[j + 1]; ++p) {
        const long i = s.jac_rowidx[p];
        data[p] = (fp[i] - f0[i]) / s.jac_delta[j];
      }
      yp[j] = yd[j];
    }
  }
  return 0;
#else
  (void)t; (void)yv; (void)fy; (void)J; (void)user; (void)tmp1; (void)tmp2; (void)tmp3;
  return -1;
#endif
}

void Simulator::Impl::ErrorHandler(int code, const char* module, const char* function, char* msg,
                                   void* user) {
  if (code >= 0) return;  // warnings: not reported
  Impl& s = *static_cast<Impl*>(user);
  s.sundials_message = std::string(module ? module : "") + "::" + (function ? function : "") + ": " +
                       (msg ? msg : "");
}

// ---- integrator setup ---------------------------------------------------------

void Simulator::Impl::DetectSparsity(std::vector<std::vector<int>>& rows_of_col) {
  // Finite differences at the initial state and at a second, deterministic
  // point nearby: an entry that vanishes at one point (a product with a zero
  // state) is usually caught at the other. The diagonal is always included.
  const int n = nint;
  rows_of_col.assign(n, {});
  N_Vector yb = N_VClone(y), fb = N_VClone(y), yp = N_VClone(y), fp = N_VClone(y);
  const double t = context.time();
  Vector x0 = ConstVectorMap(N_VGetArrayPointer(y), n);
  std::vector<std::vector<char>> nz(n, std::vector<char>(n, 0));
  in_jacobian_probe = true;
  auto cleanup = [&] {
    in_jacobian_probe = false;
    N_VDestroy(yb); N_VDestroy(fb); N_VDestroy(yp); N_VDestroy(fp);
  };
  try {
    for (int pass = 0; pass < 2; ++pass) {
      double* b = N_VGetArrayPointer(yb);
      for (int i = 0; i < n; ++i)
        b[i] = x0[i] + (pass == 0 ? 0.0 : 1e-3 * (1.0 + std::abs(x0[i])) * (0.5 + 0.37 * ((i * 7) % 5)));
      ++own_rhs_evals;
      if (Rhs(t, yb, fb, this) != 0) RethrowPending();
      const double* f0 = N_VGetArrayPointer(fb);
      for (int j = 0; j < n; ++j) {
        double* p = N_VGetArrayPointer(yp);
        std::copy(b, b + n, p);
        p[j] += 1e-4 * (1.0 + std::abs(b[j]));
        ++own_rhs_evals;
        if (Rhs(t, yp, fp, this) != 0) RethrowPending();
        const double* f1 = N_VGetArrayPointer(fp);
        for (int i = 0; i < n; ++i)
          if (!(f1[i] == f0[i])) nz[i][j] = 1;  // NaN counts as a dependency
      }
    }
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
  for (int j = 0; j < n; ++j) {
    nz[j][j] = 1;
    for (int i = 0; i < n; ++i)
      if (nz[i][j]) rows_of_col[j].push_back(i);
  }
  // The probes moved the context; put the initial state back.
  if (nx > 0) context.get_mutable_continuous_state() = x0;
  context.SetTime(t);
}

void Simulator::Impl::Bandwidths(const std::vector<std::vector<int>>& rows_of_col, int* mu, int* ml) {
  *mu = *ml = 0;
  for (int j = 0; j < static_cast<int>(rows_of_col.size()); ++j)
    for (int i : rows_of_col[j]) {
      *mu = std::max(*mu, j - i);
      *ml = std::max(*ml, i - j);
    }
}

void Simulator::Impl::CreateIntegrator() {
  FreeIntegrator();
  nint = nx > 0 ? nx : (witnesses.empty() ? 0 : 1);
  integrating = nint > 0;
  if (!integrating) return;

  if (SUNContext_Create(nullptr, &sunctx) != 0) throw Error("Simulator: SUNContext_Create failed");
  y = N_VNew_Serial(nint, sunctx);
  dky = N_VNew_Serial(nint, sunctx);
  // Debian's SUNDIALS is built without optimization: its vector operations
  // were 43 % of a run. The integrator clones y (and the clones copy the
  // operations), so these two reach every vector it works with.
  UseCompiledVectorOps(y);
  UseCompiledVectorOps(dky);
  double* yd = N_VGetArrayPointer(y);
  if (nx > 0) {
    ConstVectorMap x = static_cast<const Context&>(context).continuous_state();
    std::copy(x.data(), x.data() + nx, yd);
  } else {
    yd[0] = 0.0;
  }
  const double t0 = context.time();
  // One tolerance for all unless some state has its own (atol_per_state, atol_by_system).
  const bool per_state_atol = nx > 0 && (atol_effective.array() != config.atol).any();
  if (per_state_atol) {
    abstol = N_VNew_Serial(nint, sunctx);
    std::copy(atol_effective.data(), atol_effective.data() + nx, N_VGetArrayPointer(abstol));
  }

  // Linear solver for the Newton iteration (BDF, ESDIRK).
  bool sparse_jacobian = false;
  if (uses_linear_solver()) {
    // The sparsity pattern, found by perturbation when needed (kAuto above
    // kAutoDenseMaxStates, kBanded without explicit bandwidths, kKlu), once.
    std::vector<std::vector<int>> rows;
    bool probed = false;
    auto probe = [&] {
      if (!probed) DetectSparsity(rows);
      probed = true;
    };
    LinearSolverKind kind = config.linear_solver;
    if (kind == LinearSolverKind::kAuto) {
      kind = LinearSolverKind::kDense;
      if (nint > kAutoDenseMaxStates) {
        probe();
        int dmu = 0, dml = 0;
        Bandwidths(rows, &dmu, &dml);
        // A narrow band: at most n/10 diagonals (= RHS evaluations per
        // banded difference-quotient Jacobian, against n for dense).
        if (10 * (dmu + dml + 1) <= nint) kind = LinearSolverKind::kBanded;
        else if (kHaveKlu) kind = LinearSolverKind::kKlu;
      }
    }
    switch (kind) {
      case LinearSolverKind::kAuto:  // resolved above
      case LinearSolverKind::kDense:
        kind = LinearSolverKind::kDense;
        A = SUNDenseMatrix(nint, nint, sunctx);
        if (A) UseEigenDenseMatrixOps(A);  // I − γJ at each setup, and its clones
        if (A) LS = NewEigenDenseLinearSolver(y, A, sunctx);
        break;
      case LinearSolverKind::kBanded: {
        const bool explicit_band = config.linear_solver == LinearSolverKind::kBanded;
        int mu = explicit_band ? config.band_upper : -1, ml = explicit_band ? config.band_lower : -1;
        if (mu < 0 || ml < 0) {
          probe();
          int dmu = 0, dml = 0;
          Bandwidths(rows, &dmu, &dml);
          if (mu < 0) mu = dmu;
          if (ml < 0) ml = dml;
        }
        mu = std::min(mu, nint - 1);
        ml = std::min(ml, nint - 1);
        A = SUNBandMatrix(nint, mu, ml, sunctx);
        LS = SUNLinSol_Band(y, A, sunctx);
        break;
      }
      case LinearSolverKind::kKlu: {
#ifdef BLOCKWORK_HAVE_KLU
        probe();
        jac_colptr.assign(nint + 1, 0);
        jac_rowidx.clear();
        for (int j = 0; j < nint; ++j) {
          for (int i : rows[j]) jac_rowidx.push_back(i);
          jac_colptr[j + 1] = static_cast<long>(jac_rowidx.size());
        }
        // Greedy column grouping: columns in one group share no row, so one
        // RHS evaluation gives all of their Jacobian columns.
        jac_groups.clear();
        std::vector<std::vector<char>> used;  // per group: rows touched
        for (int j = 0; j < nint; ++j) {
          std::size_t g = 0;
          for (; g < jac_groups.size(); ++g) {
            bool clash = false;
            for (int i : rows[j]) clash = clash || used[g][i];
            if (!clash) break;
          }
          if (g == jac_groups.size()) {
            jac_groups.emplace_back();
            used.emplace_back(nint, 0);
          }
          jac_groups[g].push_back(j);
          for (int i : rows[j]) used[g][i] = 1;
        }
        jac_delta = Vector::Zero(nint);
        A = SUNSparseMatrix(nint, nint, static_cast<sunindextype>(jac_rowidx.size()), CSC_MAT, sunctx);
        LS = SUNLinSol_KLU(y, A, sunctx);
        sparse_jacobian = true;
#endif
        break;
      }
    }
    if (A == nullptr || LS == nullptr) throw Error("Simulator: creating the SUNDIALS linear solver failed");
    linear_solver_used = kind;
  }

  auto check = [this](int flag, const char* what) {
    if (flag < 0)
      throw Error(std::string("Simulator: SUNDIALS setup call ") + what + " failed (flag " +
                  std::to_string(flag) + "): " + sundials_message);
  };
  const int nroots = static_cast<int>(witnesses.size());
  if (is_cvode()) {
    const bool bdf = config.integrator == IntegratorKind::kCvodeBdf;
    mem = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, sunctx);
    if (mem == nullptr) throw Error("Simulator: CVodeCreate failed");
    check(CVodeSetErrHandlerFn(mem, &Impl::ErrorHandler, this), "CVodeSetErrHandlerFn");
    check(CVodeInit(mem, &Impl::Rhs, t0, y), "CVodeInit");
    check(CVodeSetUserData(mem, this), "CVodeSetUserData");
    if (per_state_atol) check(CVodeSVtolerances(mem, config.rtol, abstol), "CVodeSVtolerances");
    else check(CVodeSStolerances(mem, config.rtol, config.atol), "CVodeSStolerances");
    if (bdf) {
      check(CVodeSetLinearSolver(mem, LS, A), "CVodeSetLinearSolver");
      if (sparse_jacobian) check(CVodeSetJacFn(mem, &Impl::SparseJacobian), "CVodeSetJacFn");
      check(CVodeSetMaxOrd(mem, config.max_bdf_order), "CVodeSetMaxOrd");
    } else {
      NLS = SUNNonlinSol_FixedPoint(y, 0, sunctx);
      check(CVodeSetNonlinearSolver(mem, NLS), "CVodeSetNonlinearSolver");
    }
    // Set once the nonlinear solver is attached, so that the limit reaches
    // it. 0 keeps CVODE's defaults (3 iterations, 0.1).
    if (config.max_nonlinear_iterations > 0)
      check(CVodeSetMaxNonlinIters(mem, config.max_nonlinear_iterations), "CVodeSetMaxNonlinIters");
    if (config.nonlinear_convergence_coefficient > 0)
      check(CVodeSetNonlinConvCoef(mem, config.nonlinear_convergence_coefficient), "CVodeSetNonlinConvCoef");
    if (config.max_step > 0 && std::isfinite(config.max_step))
      check(CVodeSetMaxStep(mem, config.max_step), "CVodeSetMaxStep");
    if (config.initial_step > 0) check(CVodeSetInitStep(mem, config.initial_step), "CVodeSetInitStep");
    check(CVodeSetMaxNumSteps(mem, config.max_steps), "CVodeSetMaxNumSteps");
    check(CVodeSetMaxHnilWarns(mem, -1), "CVodeSetMaxHnilWarns");
    if (nroots > 0) {
      check(CVodeRootInit(mem, nroots, &Impl::Roots), "CVodeRootInit");
      check(CVodeSetRootDirection(mem, root_dir.data()), "CVodeSetRootDirection");
      check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
    }
  } else {
    const bool implicit = config.integrator == IntegratorKind::kArkodeEsdirk;
    mem = implicit ? ARKStepCreate(nullptr, &Impl::Rhs, t0, y, sunctx)
                   : ARKStepCreate(&Impl::Rhs, nullptr, t0, y, sunctx);
    if (mem == nullptr) throw Error("Simulator: ARKStepCreate failed");
    check(ARKStepSetErrHandlerFn(mem, &Impl::ErrorHandler, this), "ARKStepSetErrHandlerFn");
    check(ARKStepSetUserData(mem, this), "ARKStepSetUserData");
    // ESDIRK5(4)7L[2]SA2 rather than ...SA: both are L-stable and stiffly
    // accurate, but SA has a stage at c = 1.04, i.e. it evaluates the
    // derivatives past the stop time, across a breakpoint; SA2 has all c in [0, 1].
    if (implicit)
      check(ARKStepSetTableNum(mem, ARKODE_ESDIRK547L2SA2_7_4_5, ARKODE_ERK_NONE), "ARKStepSetTableNum");
    else
      check(ARKStepSetTableNum(mem, ARKODE_DIRK_NONE, ARKODE_DORMAND_PRINCE_7_4_5), "ARKStepSetTableNum");
    if (per_state_atol) check(ARKStepSVtolerances(mem, config.rtol, abstol), "ARKStepSVtolerances");
    else check(ARKStepSStolerances(mem, config.rtol, config.atol), "ARKStepSStolerances");
    if (implicit) {
      check(ARKStepSetLinearSolver(mem, LS, A), "ARKStepSetLinearSolver");
      // Refresh I - gamma J at every step: with ARKODE's default (every 20
      // steps) the Newton iteration on a stale matrix passes its convergence
      // test early, and the harmonic oscillator came out 1e3 x less accurate
      // than the tolerance. The Jacobian itself is still reused.
      check(ARKStepSetLSetupFrequency(mem, 1), "ARKStepSetLSetupFrequency");
      if (sparse_jacobian) check(ARKStepSetJacFn(mem, &Impl::SparseJacobian), "ARKStepSetJacFn");
      // Newton settings: 10 iterations and coefficient 0.3 unless configured
      // (ARKODE's 3 and 0.1 fail the Newton iteration on most steps of a
      // stiff, non-smooth loop; docs/simulator.md, docs/performance.md).
      check(ARKStepSetMaxNonlinIters(mem, config.max_nonlinear_iterations > 0
                                              ? config.max_nonlinear_iterations
                                              : kEsdirkMaxNonlinearIterations),
            "ARKStepSetMaxNonlinIters");
      check(ARKStepSetNonlinConvCoef(mem, config.nonlinear_convergence_coefficient > 0
                                              ? config.nonlinear_convergence_coefficient
                                              : kEsdirkNonlinearConvergenceCoefficient),
            "ARKStepSetNonlinConvCoef");
    }
    if (config.max_step > 0 && std::isfinite(config.max_step))
      check(ARKStepSetMaxStep(mem, config.max_step), "ARKStepSetMaxStep");
    if (config.initial_step > 0) check(ARKStepSetInitStep(mem, config.initial_step), "ARKStepSetInitStep");
    check(ARKStepSetMaxNumSteps(mem, config.max_steps), "ARKStepSetMaxNumSteps");
    check(ARKStepSetMaxHnilWarns(mem, -1), "ARKStepSetMaxHnilWarns");
    if (nroots > 0) {
      check(ARKStepRootInit(mem, nroots, &Impl::Roots), "ARKStepRootInit");
      check(ARKStepSetRootDirection(mem, root_dir.data()), "ARKStepSetRootDirection");
      check(ARKStepSetNoInactiveRootWarn(mem), "ARKStepSetNoInactiveRootWarn");
    }
  }
  need_reinit = false;
}

void Simulator::Impl::FreeIntegrator() {
  if (mem != nullptr) {
    if (is_cvode()) CVodeFree(&mem);
    else ARKStepFree(&mem);
    mem = nullptr;
  }
  if (NLS) SUNNonlinSolFree(NLS);
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  if (y) N_VDestroy(y);
  if (dky) N_VDestroy(dky);
  if (abstol) N_VDestroy(abstol);
  NLS = nullptr;
  LS = nullptr;
  A = nullptr;
  y = dky = abstol = nullptr;
  if (sunctx) SUNContext_Free(&sunctx);
  sunctx = nullptr;
  integrating = false;
  linear_solver_used.reset();
}

void Simulator::Impl::Reinitialize() {
  // SUNDIALS restarts its counters on reinitialization: bank them first.
  const Counters c = ReadCounters();
  base.steps += c.steps;
  base.rhs += c.rhs;
  base.jac += c.jac;
  base.nli += c.nli;
  base.ncf += c.ncf;
  base.etf += c.etf;
  base.roots += c.roots;
  double* yd = N_VGetArrayPointer(y);
  if (nx > 0) {
    ConstVectorMap x = static_cast<const Context&>(context).continuous_state();
    std::copy(x.data(), x.data() + nx, yd);
  }
  const double t = context.time();
  int flag = 0;
  if (is_cvode()) flag = CVodeReInit(mem, t, y);
  else if (config.integrator == IntegratorKind::kArkodeErk) flag = ARKStepReInit(mem, &Impl::Rhs, nullptr, t, y);
  else flag = ARKStepReInit(mem, nullptr, &Impl::Rhs, t, y);
  if (flag < 0) ThrowFlag(flag, t, t);
  if (!witnesses.empty()) {
    if (is_cvode()) CVodeSetRootDirection(mem, root_dir.data());
    else ARKStepSetRootDirection(mem, root_dir.data());
  }
  ++stats.reinitializations;
  need_reinit = false;
}

// ---- statistics ------------------------------------------------------------

Simulator::Impl::Counters Simulator::Impl::ReadCounters() const {
  Counters c;
  if (mem == nullptr) return c;
  long v = 0;
  if (is_cvode()) {
    if (CVodeGetNumSteps(mem, &v) == 0) c.steps = v;
    if (CVodeGetNumRhsEvals(mem, &v) == 0) c.rhs = v;
    if (config.integrator == IntegratorKind::kCvodeBdf) {
      if (CVodeGetNumLinRhsEvals(mem, &v) == 0) c.rhs += v;
      if (CVodeGetNumJacEvals(mem, &v) == 0) c.jac = v;
    }
    if (CVodeGetNumNonlinSolvIters(mem, &v) == 0) c.nli = v;
    if (CVodeGetNumNonlinSolvConvFails(mem, &v) == 0) c.ncf = v;
    if (CVodeGetNumErrTestFails(mem, &v) == 0) c.etf = v;
    if (!witnesses.empty() && CVodeGetNumGEvals(mem, &v) == 0) c.roots = v;
  } else {
    long fe = 0, fi = 0;
    if (ARKStepGetNumSteps(mem, &v) == 0) c.steps = v;
    if (ARKStepGetNumRhsEvals(mem, &fe, &fi) == 0) c.rhs = fe + fi;
    if (config.integrator == IntegratorKind::kArkodeEsdirk) {
      if (ARKStepGetNumLinRhsEvals(mem, &v) == 0) c.rhs += v;
      if (ARKStepGetNumJacEvals(mem, &v) == 0) c.jac = v;
      if (ARKStepGetNumNonlinSolvIters(mem, &v) == 0) c.nli = v;
      if (ARKStepGetNumNonlinSolvConvFails(mem, &v) == 0) c.ncf = v;
    }
    if (ARKStepGetNumErrTestFails(mem, &v) == 0) c.etf = v;
    if (!witnesses.empty() && ARKStepGetNumGEvals(mem, &v) == 0) c.roots = v;
  }
  return c;
}

void Simulator::Impl::SyncStats() {
  const Counters c = ReadCounters();
  stats.steps = base.steps + c.steps;
  stats.rhs_evals = base.rhs + c.rhs + own_rhs_evals;
  stats.jacobian_evals = base.jac + c.jac;
  stats.nonlinear_iterations = base.nli + c.nli;
  stats.nonlinear_convergence_failures = base.ncf + c.ncf;
  stats.error_test_failures = base.etf + c.etf;
  stats.root_function_evals = base.roots + c.roots + own_root_evals;
}

// ---- errors -------------------------------------------------------------------

void Simulator::Impl::RethrowPending() {
  if (pending) {
    std::exception_ptr e = pending;
    pending = nullptr;
    SyncStats();
    std::rethrow_exception(e);
  }
}

void Simulator::Impl::ThrowFlag(int flag, double t_from, double t_stop) {
  RethrowPending();  // a callback's own error explains the failure best
  SyncStats();
  double t_fail = t_from;
  if (mem != nullptr) {
    if (is_cvode()) CVodeGetCurrentTime(mem, &t_fail);
    else ARKStepGetCurrentTime(mem, &t_fail);
  }
  char* name = is_cvode() ? CVodeGetReturnFlagName(flag) : ARKStepGetReturnFlagName(flag);
  std::string flag_name = name ? name : std::to_string(flag);
  std::free(name);
  std::string msg = "Simulator (" + to_string(config.integrator) + ") failed at t = " + Num(t_fail) +
                    " (stepping from t = " + Num(t_from) + " toward " + Num(t_stop) + "): " +
                    flag_name + ": " + FlagMeaning(flag);
  if (!sundials_message.empty()) msg += ". SUNDIALS: " + sundials_message;
  throw Error(msg);
}

bool Simulator::Impl::ScanOutputs(std::ostream* os) const {
  // Every step: one pass over the contiguous output storage; the port-by-port
  // scan below only runs to name the culprit.
  if (os == nullptr) return !ContextAccess::all_output_values(context).allFinite();
  const auto& leaves = system.leaves();
  auto check_port = [&](int leaf, int port) -> bool {
    ConstVectorMap v = ContextAccess::output_buffer(ContextAccess::leaf_context(context, leaf), OutputPortIndex(port));
    if (v.allFinite()) return false;
    if (os != nullptr) {
      int i = 0;
      while (std::isfinite(v[i])) ++i;
      const LeafSystem& l = *leaves[leaf];
      *os << "block '" << l.path_name() << "', output port '" << l.get_output_port(OutputPortIndex(port)).name()
          << "' element " << i << " = " << Num(v[i]) << " (the first non-finite output in evaluation order)";
    }
    return true;
  };
  if (diagram) {
    for (const DiagramAccess::FlatPort& p : DiagramAccess::schedule(*diagram))
      if (check_port(p.leaf, p.port)) return true;
  } else {
    for (int p = 0; p < system.num_output_ports(); ++p)
      if (check_port(0, p)) return true;
  }
  return false;
}

void Simulator::Impl::CheckOutputsFinite(double t, bool evaluated) {
  // The buffers hold the outputs of the last evaluation (for a diagram, the
  // last RHS near the step's end): scanning them costs no evaluation. The
  // RHS skips the outputs no derivative depends on (e.g. read only by a
  // logger); those are evaluated here, at the step's end state.
  if (!evaluated) SystemAccess::CalcOutputsNotNeededByDerivatives(system, context);
  if (!ScanOutputs(nullptr)) return;
  if (!evaluated) {  // confirm at the step's end state, not a trial state
    SystemAccess::CalcAllOutputs(system, context);
    if (!ScanOutputs(nullptr)) return;
  }
  std::ostringstream os;
  os.precision(12);
  os << "Simulator: non-finite output at t = " << t << ": ";
  ScanOutputs(&os);
  SyncStats();
  throw Error(os.str());
}

std::string Simulator::Impl::NonFiniteDerivativeMessage(double t, ConstVectorMap xdot) const {
  std::ostringstream os;
  os.precision(12);
  os << "Simulator: non-finite time derivative at t = " << t << ": ";
  const auto& leaves = system.leaves();
  // Outputs at the failing state (the derivative evaluation may not have
  // computed all of them), scanned in evaluation order: the first non-finite
  // output is where the NaN/Inf was born.
  bool outputs_ok = true;
  try {
    SystemAccess::CalcAllOutputs(system, context);
  } catch (...) {
    outputs_ok = false;
  }
  if (outputs_ok && ScanOutputs(&os)) return os.str();
  ConstVectorMap x = static_cast<const Context&>(context).continuous_state();
  for (int i = 0; i < xdot.size(); ++i) {
    if (std::isfinite(xdot[i])) continue;
    int k = 0;
    for (int j = 0; j < num_leaves; ++j)
      if (leaves[j]->num_continuous_states() > 0 && xc_offset[j] <= i) k = j;
    const LeafSystem& l = *leaves[k];
    os << "block '" << l.path_name() << "', derivative of continuous state '"
       << l.continuous_state_name(i - xc_offset[k]) << "' = " << Num(xdot[i]) << " (state value " << Num(x[i])
       << (outputs_ok ? "; all outputs are finite)" : ")");
    return os.str();
  }
  os << "(culprit not found)";
  return os.str();
}

// ---- the event loop -------------------------------------------------------------

void Simulator::Impl::Report(const EventStatus& status, int leaf, const char* event, double t) {
  if (status.severity() < EventStatus::Severity::kReachedTermination) return;
  const std::string block = system.leaves()[leaf]->path_name();
  if (status.failed()) {
    SyncStats();
    throw Error("Simulator: " + std::string(event) + " of block '" + block + "' failed at t = " + Num(t) + ": " +
                status.message());
  }
  if (termination_pending) return;  // the first one of the instant is reported
  termination_pending = true;
  termination_block = block;
  termination_reason = "block '" + block + "' reached termination at t = " + Num(t) + " (" + event + "): " +
                       status.message();
}

void Simulator::Impl::RunInitializationEvents() {
  // Leaf order chosen by the diagram so that a block's initialization sees
  // the outputs of the blocks it reads directly already initialized.
  std::vector<int> order;
  if (diagram) order = DiagramAccess::initialization_order(*diagram);
  else order = {0};
  for (int k : order) {
    const LeafSystem& leaf = *system.leaves()[k];
    for (const ContextHandler& handler : LeafSystemAccess::initialization_events(leaf)) {
      SystemAccess::CalcAllOutputs(system, context);
      Report(handler(ContextAccess::leaf_context(context, k)), k, "initialization event", context.time());
    }
  }
}

void Simulator::Impl::Initialize() {
  const double t0 = context.time();
  if (!std::isfinite(t0)) throw Error("Simulator: the context's time " + Num(t0) + " is not finite");
  FreeIntegrator();
  stats = SimulatorStats{};
  base = Counters{};
  own_rhs_evals = 0;
  own_root_evals = 0;
  std::fill(witness_history.begin(), witness_history.end(), WitnessHistory{});
  t_init = t0;
  pending = nullptr;
  sundials_message.clear();
  termination_pending = false;
  ResetSampleCounters(t0);
  RunInitializationEvents();
  ProcessEventsAt(t0, false);
  CreateIntegrator();
  SystemAccess::CalcAllOutputs(system, context);
  t_last = context.time();
  xd_last = static_cast<const Context&>(context).discrete_state();
  initialized = true;
}

double Simulator::Impl::NextEventTime() const {
  double t = kInf;
  for (const Update& u : updates) t = std::min(t, u.next);
  if (next_breakpoint < breakpoints.size()) t = std::min(t, breakpoints[next_breakpoint]);
  if (!integrating)  // without dense output, periodic publishes are event times too
    for (const Publish& p : publishes) t = std::min(t, p.next);
  return t;
}

int Simulator::Impl::Step(double t_stop, double* t_ret) {
  if (is_cvode()) {
    CVodeSetStopTime(mem, t_stop);
    return CVode(mem, t_stop, y, t_ret, CV_ONE_STEP);
  }
  ARKStepSetStopTime(mem, t_stop);
  return ARKStepEvolve(mem, t_stop, y, t_ret, ARK_ONE_STEP);
}

double Simulator::Impl::DensePublishes(double t_prev, double t_cur) {
  bool moved = false;
  for (;;) {
    double tp = kInf;
    for (const Publish& p : publishes)
      if (!p.per_step) tp = std::min(tp, p.next);
    if (!(tp < t_cur)) break;  // publishes at t_cur run after the events at t_cur
    const int flag = is_cvode() ? CVodeGetDky(mem, tp, 0, dky) : ARKStepGetDky(mem, tp, 0, dky);
    if (flag < 0) ThrowFlag(flag, t_prev, t_cur);
    if (nx > 0) context.get_mutable_continuous_state() = ConstVectorMap(N_VGetArrayPointer(dky), nx);
    context.SetTime(tp);
    SystemAccess::CalcAllOutputs(system, context);
    moved = true;
    for (Publish& p : publishes) {
      if (p.per_step || p.next != tp) continue;
      Report((*p.publish)(ContextAccess::leaf_context(context, p.leaf)), p.leaf, "periodic publish", tp);
      ++p.k;
      p.next = SampleTime(p.timing.period, p.timing.offset, p.k);
    }
    if (termination_pending) return tp;  // the run ends here, at the publish's state
  }
  if (moved) {  // back to the state at the end of the step
    if (nx > 0) context.get_mutable_continuous_state() = ConstVectorMap(N_VGetArrayPointer(y), nx);
    context.SetTime(t_cur);
  }
  return t_cur;
}

void Simulator::Impl::RunPublishesAt(double t) {
  for (Publish& p : publishes) {
    if (p.per_step) {
      Report((*p.publish)(ContextAccess::leaf_context(context, p.leaf)), p.leaf, "per-step publish", t);
    } else if (p.next <= t) {
      Report((*p.publish)(ContextAccess::leaf_context(context, p.leaf)), p.leaf, "periodic publish", t);
      ++p.k;
      p.next = SampleTime(p.timing.period, p.timing.offset, p.k);
    }
  }
}

// ---- Zeno guard (docs/simulator.md, "Zeno guard") ------------------------------
//
// Evidence (bouncing ball, docs/simulator.md): once the events of a witness
// accumulate, the integrator cannot locate them any more. CVODE then reports
// a false crossing inside its own integration error (a "falling" impact
// while the ball rises); the handler turns the ball downwards below the
// floor and it falls through. ARKODE takes a first step after the restart
// longer than the next flight and misses the crossing. Both were silent.
// Two checks, on the crossings just located, before any handler runs:
//  - direction (check_crossing_direction, witnesses with a direction): the
//    guard's rate along the trajectory at the root must have the declared
//    sign;
//  - accumulation (zeno_relative_interval > 0): three events of one witness
//    with both intervals below tau = zeno_relative_interval * (t - t0),
//    unless the witness fires at a steady rate: at least 2 kZenoWindow
//    crossings, and its last two intervals not shorter (by more than
//    1 - kZenoSteadyFraction) than the mean of its last kZenoWindow to
//    2 kZenoWindow. Without that exception a steady witness would trip it
//    after 1 / zeno_relative_interval crossings. (A finite window as the
//    reference instead of t - t0 would miss every accumulation that takes
//    more crossings than the window holds.) The mean test misses only
//    accumulations so slow that the window's mean interval is within 11 %
//    of the latest one: a geometric ratio above ~0.9998, i.e. tens of
//    thousands of crossings before they get short.

namespace {
std::string Short(double v) { return Num(v, 3); }  // intervals and rates in messages
}  // namespace

// The change of witness j's guard across the root at t along the
// trajectory, g(t + d, x + d xdot) - g(t - d, x - d xdot), xdot the
// derivative at the root and d a quarter of the last step (or of the interval
// since the witness's previous event, if shorter). Costs one derivative and
// two witness evaluations, counted in the statistics, and puts the context
// back at the root. False when an evaluation throws (no verdict then).
bool Simulator::Impl::GuardChangeAtRoot(std::size_t j, double t, double interval, double* change, double* d) {
  const Witness& w = witnesses[j];
  const ConstVectorMap x(N_VGetArrayPointer(y), nx);  // the state at the root (the context holds it too)
  double h_last = 0.0;
  if (is_cvode()) CVodeGetLastStep(mem, &h_last);
  else ARKStepGetLastStep(mem, &h_last);
  *d = std::max(0.25 * std::min(std::abs(h_last), interval), 64 * kEps * std::max(std::abs(t), 1.0));
  bool ok = true;
  try {
    if (nx > 0) {
      system.CalcTimeDerivatives(context, zeno_xdot);  // the context is at the root
      ++own_rhs_evals;
    }
    auto guard_at = [&](double s) {
      if (nx > 0) context.get_mutable_continuous_state() = x + s * zeno_xdot;
      context.SetTime(t + s);
      SystemAccess::CalcOutputsNeededByWitnesses(system, context);
      ++own_root_evals;
      return (*w.guard)(ContextAccess::leaf_context(context, w.leaf));
    };
    const double g_plus = guard_at(*d), g_minus = guard_at(-*d);
    *change = g_plus - g_minus;
    // Below this the difference is roundoff, not a direction.
    ok = std::isfinite(*change) && std::abs(*change) > 8 * kEps * std::max(std::abs(g_plus), std::abs(g_minus));
  } catch (...) {
    ok = false;
  }
  if (nx > 0) context.get_mutable_continuous_state() = x;
  context.SetTime(t);
  return ok;
}

void Simulator::Impl::CheckWitnessEvents(double t) {
  for (std::size_t j = 0; j < witnesses.size(); ++j) {
    if (roots_found[j] == 0) continue;
    WitnessHistory& h = witness_history[j];
    const bool first = h.count == 0;
    const double interval = first ? t - t_init : t - h.last;
    const double previous = h.previous_interval;
    ++h.count;
    h.last = t;
    h.previous_interval = interval;
    if (h.count % kZenoWindow == 0) {
      h.mark_old = h.mark_new;
      h.mark_new = t;
    }
    const double tau = config.zeno_relative_interval * (t - t_init);
    h.short_run = (!first && interval < tau) ? h.short_run + 1 : 0;
    // A witness with a long history whose last two intervals are not shorter
    // than its recent mean fires at a steady rate: short against t - t0, but
    // not accumulating.
    bool steady = false;
    if (h.short_run >= 2 && h.count >= 2 * kZenoWindow) {
      const long window = h.count - (h.count / kZenoWindow - 1) * kZenoWindow;  // crossings since mark_old
      const double mean = (t - h.mark_old) / static_cast<double>(window);
      steady = previous + interval >= kZenoSteadyFraction * 2.0 * mean;
    }
    const Witness& w = witnesses[j];
    auto who = [&] {
      return "Simulator: witness '" + w.declaration->name + "' of block '" + system.leaves()[w.leaf]->path_name() + "'";
    };
    const char* ends_it =
        "give the model a mode that ends the accumulation (e.g. a resting state when the impact speed is below "
        "a threshold)";
    if (h.short_run >= 2 && !steady) {
      SyncStats();
      throw Error(who() + " fired 3 times within " + Short(previous + interval) + " s up to t = " + Num(t) +
                  " (intervals " + Short(previous) + " s and " + Short(interval) +
                  " s, both below SimulatorConfig.zeno_relative_interval = " + Short(config.zeno_relative_interval) +
                  " times the " + Short(t - t_init) + " s simulated = " + Short(tau) + " s; crossing " +
                  std::to_string(h.count) + " of this witness since t = " + Num(t_init) +
                  "): the events accumulate (Zeno behaviour) faster than the integrator can locate them, and past "
                  "this point it misses crossings or reports false ones. To simulate on, " + ends_it +
                  "; else stop before this time (zeno_relative_interval = 0 disables this check)");
    }
    if (config.check_crossing_direction && root_dir[j] != 0) {
      double change = 0.0, d = 0.0;
      if (GuardChangeAtRoot(j, t, interval, &change, &d) && root_dir[j] * change < 0) {
        const bool falling = root_dir[j] < 0;
        SyncStats();
        throw Error(who() + " reported a " + (falling ? "falling" : "rising") + " crossing at t = " + Num(t) +
                    ", but its guard is " + (falling ? "rising" : "falling") + " there (rate " +
                    Short(change / (2 * d)) + " per s along the trajectory): the crossing is an artifact of the "
                    "integration error, not an event (crossing " + std::to_string(h.count) +
                    " of this witness since t = " + Num(t_init) +
                    (first ? "" : ", " + Short(interval) + " s after the previous one") +
                    "). The guard moves less between its events than the integrator "
                    "resolves. If the events accumulate (Zeno behaviour), " + ends_it +
                    "; else tighten atol/rtol (check_crossing_direction = false disables this check)");
      }
    }
  }
}

// The events at time t, in the documented order. Returns whether the state
// or the integrator restart changed (some event happened).
bool Simulator::Impl::ProcessEventsAt(double t, bool root_found) {
  bool outputs_valid = false;
  auto eval_outputs = [&] {
    if (!outputs_valid) SystemAccess::CalcAllOutputs(system, context);
    outputs_valid = true;
  };
  bool event = false;

  // 1. Witness handlers, leaf order then declaration order. All see the
  //    outputs evaluated before the first one ran.
  if (root_found) {
    if (is_cvode()) CVodeGetRootInfo(mem, roots_found.data());
    else ARKStepGetRootInfo(mem, roots_found.data());
    // The Zeno guard, before any handler changes the state.
    if (config.zeno_relative_interval > 0 || config.check_crossing_direction) CheckWitnessEvents(t);
    eval_outputs();
    for (std::size_t j = 0; j < witnesses.size(); ++j) {
      if (roots_found[j] == 0) continue;
      const EventStatus status = (*witnesses[j].handler)(ContextAccess::leaf_context(context, witnesses[j].leaf));
      ++stats.witness_events;
      Report(status, witnesses[j].leaf, "witness handler", t);
    }
    outputs_valid = false;
    need_reinit = event = true;
  }

  // 2. Discrete updates due at t: all read the same context, write into a
  //    scratch copy of the discrete state, committed together.
  bool any_due = false;
  for (const Update& u : updates) any_due = any_due || u.next <= t;
  if (any_due) {
    eval_outputs();
    xd_scratch = static_cast<const Context&>(context).discrete_state();
    const auto& leaves = system.leaves();
    for (Update& u : updates) {
      if (!(u.next <= t)) continue;
      VectorRef next(xd_scratch.segment(xd_offset[u.leaf], leaves[u.leaf]->num_discrete_states()));
      const EventStatus status = (*u.update)(ContextAccess::leaf_context(context, u.leaf), next);
      ++stats.discrete_updates;
      Report(status, u.leaf, "periodic discrete update", t);  // a failure throws before the commit
      ++u.k;
      u.next = SampleTime(u.timing.period, u.timing.offset, u.k);
    }
    if (config.check_finite && !xd_scratch.allFinite()) {
      for (int k = 0; k < num_leaves; ++k) {
        const int n = leaves[k]->num_discrete_states();
        for (int i = 0; i < n; ++i) {
          const double v = xd_scratch[xd_offset[k] + i];
          if (!std::isfinite(v))
            throw Error("Simulator: non-finite discrete state at t = " + Num(t) + ": block '" +
                        leaves[k]->path_name() + "', discrete state element " + std::to_string(i) +
                        " = " + Num(v) + " after its periodic update");
        }
      }
    }
    context.get_mutable_discrete_state() = xd_scratch;
    outputs_valid = false;
    need_reinit = event = true;
  }

  // 3. Breakpoints: nothing to run, but the integrator restarts here.
  if (next_breakpoint < breakpoints.size() && breakpoints[next_breakpoint] <= t) {
    while (next_breakpoint < breakpoints.size() && breakpoints[next_breakpoint] <= t) ++next_breakpoint;
    ++stats.breakpoints;
    need_reinit = event = true;
  }

  // 4. Publishes due at t (periodic ones at exactly t, per-step ones), on the
  //    state after the events above.
  //    The monitor may read output buffers too. A NaN/Inf output stops the
  //    run here, before it is published.
  bool any_publish = false;
  for (const Publish& p : publishes) any_publish = any_publish || p.per_step || p.next <= t;
  if (any_publish || sim.monitor_) eval_outputs();
  if (config.check_finite && outputs_valid) CheckOutputsFinite(t, true);
  if (any_publish) RunPublishesAt(t);
  return event;
}

void Simulator::Impl::DetectExternalChanges() {
  if (!integrating || need_reinit) return;
  const Context& c = context;
  bool changed = c.time() != t_last;
  if (!changed && nx > 0)
    changed = !(c.continuous_state().array() == ConstVectorMap(N_VGetArrayPointer(y), nx).array()).all();
  if (!changed && xd_last.size() > 0) changed = !(c.discrete_state().array() == xd_last.array()).all();
  if (changed) need_reinit = true;
}

SimulationResult Simulator::Impl::AdvanceTo(double t_final) {
  if (!initialized) Initialize();
  double t = context.time();
  if (!std::isfinite(t_final) || t_final < t)
    throw Error("Simulator::AdvanceTo(" + Num(t_final) + "): the final time must be finite and >= the current time " +
                Num(t));
  DetectExternalChanges();
  steps_since_event = 0;
  SimulationResult result;
  while (t < t_final && !termination_pending) {  // a termination at Initialize returns at once
    const double t_stop = std::min(NextEventTime(), t_final);
    bool root_found = false;
    // Two event times within roundoff of each other: SUNDIALS refuses to
    // step that far; treat it as the same instant.
    const bool too_close = t_stop - t <= 4 * kEps * std::max(std::abs(t), std::abs(t_stop));
    if (integrating && !too_close) {
      if (need_reinit) Reinitialize();
      double t_ret = t;
      if (nx > 0) x_accepted = static_cast<const Context&>(context).continuous_state();
      const int flag = Step(t_stop, &t_ret);
      if (pending || flag < 0) {
        // Leave the context at the last accepted state, not at the trial
        // state of the failing evaluation (the message names that one).
        if (nx > 0) context.get_mutable_continuous_state() = x_accepted;
        context.SetTime(t);
        need_reinit = true;  // a later AdvanceTo restarts from there
        if (pending) RethrowPending();
        ThrowFlag(flag, t, t_stop);
      }
      const bool at_stop = is_cvode() ? flag == CV_TSTOP_RETURN : flag == ARK_TSTOP_RETURN;
      root_found = is_cvode() ? flag == CV_ROOT_RETURN : flag == ARK_ROOT_RETURN;
      if (at_stop) t_ret = t_stop;  // exactly, so events at t_stop are due
      if (nx > 0) context.get_mutable_continuous_state() = ConstVectorMap(N_VGetArrayPointer(y), nx);
      context.SetTime(t_ret);
      if (config.check_finite) CheckOutputsFinite(t_ret, false);
      if (has_periodic_publishes) {
        const double t_end = DensePublishes(t, t_ret);
        if (termination_pending) {  // a publish inside the step ended the run at t_end
          t = t_end;
          need_reinit = true;  // the integrator is past t_end
          break;
        }
      }
      if (++steps_since_event > config.max_steps) {
        SyncStats();
        throw Error("Simulator: more than SimulatorConfig.max_steps = " + std::to_string(config.max_steps) +
                    " integrator steps without an event, at t = " + Num(t_ret) +
                    " (a stiff system under a non-stiff integrator? raise max_steps or use bdf/esdirk)");
      }
      t = t_ret;
    } else {
      // Nothing to integrate (or no time to integrate over): jump.
      t = t_stop;
      context.SetTime(t);
      if (integrating) need_reinit = true;
    }
    if (ProcessEventsAt(t, root_found)) steps_since_event = 0;
    if (termination_pending) break;
    if (sim.monitor_) {
      MonitorStatus status = sim.monitor_(context);
      if (status.stop) {
        result.stopped_early = true;
        result.reason = SimulationResult::Reason::kMonitor;
        result.stop_reason = status.reason.empty() ? "stopped by the monitor" : status.reason;
        break;
      }
    }
  }
  if (termination_pending) {
    termination_pending = false;
    result.stopped_early = true;
    result.reason = SimulationResult::Reason::kReachedTermination;
    result.stop_reason = std::move(termination_reason);
    result.stopped_by = std::move(termination_block);
  }
  SystemAccess::CalcAllOutputs(system, context);
  SyncStats();
  t_last = context.time();
  xd_last = static_cast<const Context&>(context).discrete_state();
  result.t_final = t;
  return result;
}

// ============================================================================

Simulator::Simulator(const System& system, SimulatorConfig config)
    : Simulator(system, system.CreateDefaultContext(), std::move(config)) {}

Simulator::Simulator(const System& system, std::unique_ptr<Context> context, SimulatorConfig config)
    : system_(system), context_(std::move(context)), config_(std::move(config)) {
  if (!context_) throw Error("Simulator: the context for '" + system.name() + "' is null");
  SystemAccess::ValidateContext(system_, *context_, "Simulator");
  if (!context_->is_root())
    throw Error("Simulator: the context given for '" + system.name() + "' is not a root context");
  impl_ = std::make_unique<Impl>(*this);
}

Simulator::~Simulator() = default;

void Simulator::Initialize() { impl_->Initialize(); }

SimulationResult Simulator::AdvanceTo(double t_final) { return impl_->AdvanceTo(t_final); }

std::optional<LinearSolverKind> Simulator::linear_solver() const { return impl_->linear_solver_used; }

const Vector& Simulator::absolute_tolerances() const { return impl_->atol_effective; }

}  // namespace blockwork
