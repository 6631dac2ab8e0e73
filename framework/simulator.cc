// The simulator proper: the hybrid event loop of docs/simulator.md
// (Initialize, AdvanceTo, ProcessEventsAt), on an Integrator from
// framework/sundials/ that sees the system as an OdeProblem.
#include <blockwork/framework/simulator.h>

#include <blockwork/framework/diagram.h>
#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/internal/config_checks.h>
#include <blockwork/framework/internal/diagnostics.h>
#include <blockwork/framework/internal/event_schedule.h>
#include <blockwork/framework/internal/zeno_guard.h>
#include <blockwork/framework/leaf_system.h>
#include <blockwork/framework/sundials/integrator.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>

namespace blockwork {

using internal::ContextAccess;
using internal::DiagramAccess;
using internal::LeafSystemAccess;
using internal::Num;
using internal::SystemAccess;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();
// SUNDIALS cannot step an interval this short: its products of the interval
// and the step underflow (measured: every integrator fails below 1.6e-162).
constexpr double kMinInterval = 1e-150;
}  // namespace

class Simulator::Impl final : public internal::OdeProblem {
 public:
  /// Marks the simulator busy for one Initialize or AdvanceTo call; a second
  /// call while it is (another thread, or a handler calling back) throws.
  class Busy {
   public:
    Busy(Impl& impl, const char* caller) : impl_(impl) {
      if (impl_.busy_.exchange(true, std::memory_order_acquire))
        throw Error(std::string("Simulator::") + caller +
                    ": the simulator is already running Initialize or AdvanceTo (in another thread, or a handler "
                    "or monitor called back into it); use one thread at a time per Simulator and its Context");
    }
    ~Busy() { impl_.busy_.store(false, std::memory_order_release); }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;

   private:
    Impl& impl_;
  };

  Impl(const System& system, Context& context, const SimulatorConfig& config);

  void Initialize();
  SimulationResult AdvanceTo(double t_final);
  const SimulatorStats& stats();
  std::optional<LinearSolverKind> linear_solver() const {
    return integrator_ ? integrator_->linear_solver() : std::nullopt;
  }
  const Vector& absolute_tolerances() const { return atol_; }
  void set_monitor(Monitor monitor) { monitor_ = std::move(monitor); }

  // OdeProblem: the system on the context.
  int Derivatives(double t, const double* x, double* xdot, bool probe) override;
  int Witnesses(double t, const double* x, double* g) override;
  [[noreturn]] void RethrowError() override;

 private:
  using Update = internal::EventSchedule::Update;
  using Publish = internal::EventSchedule::Publish;
  using Witness = internal::EventSchedule::Witness;

  void StartIntegrator();
  void RestartIntegrator();
  double DensePublishes(double t_prev, double t_cur);
  bool ProcessEventsAt(double t, bool root_found, bool at_final);
  // A sample is due at t if it is not after t or, at AdvanceTo's final time,
  // if offset + k * period rounded to within 4 eps |t| above it.
  bool Due(double sample, double t) const {
    return sample <= t || (at_final_ && sample - t <= 4 * kEps * std::abs(t));
  }
  void CheckWitnessEvents(double t);
  bool GuardChangeAtRoot(std::size_t j, double t, double interval, double* change, double* d);
  void RunInitializationEvents();
  void RunPublishesAt(double t);
  void Report(const EventStatus& status, int leaf, const char* event, double t);
  void RememberReturnState();
  void DetectExternalChanges();
  void CheckOutputsFinite(double t, bool evaluated);
  [[noreturn]] void ThrowStepFailure(int flag, double t_from, double t_stop);
  [[noreturn]] void ThrowIntervalTooShort(double t, double t_stop, double t_final) const;

  const System& system_;
  Context& context_;
  const SimulatorConfig& config_;
  const Diagram* diagram_;  // null when the simulated system is a single leaf
  Monitor monitor_;
  const int nx_;            // continuous states of the system
  int nint_{0};             // size of the integrated vector (nx, or 1 for a dummy state)
  Vector atol_;             // per state: atol, atol_per_state, atol_by_system
  std::vector<internal::ScannedView> views_;  // views the finite check scans too

  std::vector<int> xd_offset_;  // each leaf's discrete state in the whole
  internal::EventSchedule schedule_;
  std::vector<Update>& updates_;
  std::vector<Publish>& publishes_;
  const std::vector<Witness>& witnesses_;
  std::vector<int> roots_found_;
  internal::ZenoGuard zeno_;

  std::unique_ptr<internal::Integrator> integrator_;
  SimulatorStats counts_;  // the counters the simulator keeps itself; stats() adds the integrator's
  SimulatorStats stats_;
  long own_rhs_evals_{0}, own_root_evals_{0};  // the Zeno direction check's

  // Preallocated: the loop does not allocate.
  Vector x_step_;      // the integrator's state after its last step or restart
  Vector x_dense_;     // dense output at a publish time
  Vector x_accepted_;  // continuous state before the current step
  Vector xd_scratch_;  // next discrete state
  Vector xd_last_;     // discrete state when the last AdvanceTo returned
  Vector params_last_;               // numeric parameters, likewise
  std::vector<Vector> fixed_last_;   // fixed input values, likewise
  Vector zeno_x_, zeno_xdot_;
  double t_init_{0.0}, t_last_{0.0};
  bool initialized_{false};
  bool need_reinit_{false};
  bool at_final_{false};  // ProcessEventsAt runs at AdvanceTo's final time
  long steps_since_event_{0};
  bool saw_non_finite_{false};  // a derivative was NaN/Inf since the last event (check_finite off)
  std::exception_ptr pending_;  // an evaluation's error, to rethrow outside SUNDIALS
  std::atomic<bool> busy_{false};
  // The first EventStatus::ReachedTermination not yet returned by AdvanceTo.
  bool termination_pending_{false};
  std::string termination_reason_, termination_block_;
};

Simulator::Impl::Impl(const System& system, Context& context, const SimulatorConfig& config)
    : system_(system), context_(context), config_(config),
      diagram_(system.is_diagram() ? static_cast<const Diagram*>(&system) : nullptr),
      nx_(system.num_continuous_states()), schedule_(system), updates_(schedule_.updates()),
      publishes_(schedule_.publishes()), witnesses_(schedule_.witnesses()),
      roots_found_(witnesses_.size(), 0), zeno_(static_cast<int>(witnesses_.size()), config.zeno_relative_interval) {
  internal::ValidateSimulatorConfig(config_, nx_);
  atol_ = internal::ResolveAbsoluteTolerances(config_, system_);
  views_ = internal::ViewsToScan(system_, context_);
  for (int k = 0; k < static_cast<int>(system_.leaves().size()); ++k)
    xd_offset_.push_back(diagram_ ? DiagramAccess::discrete_state_offset(*diagram_, k) : 0);
  xd_scratch_ = Vector::Zero(system_.num_discrete_states());
  xd_last_ = xd_scratch_;
  x_accepted_ = Vector::Zero(nx_);
  zeno_x_ = Vector::Zero(nx_);
  zeno_xdot_ = Vector::Zero(nx_);
}

const SimulatorStats& Simulator::Impl::stats() {
  stats_ = counts_;
  const internal::IntegratorCounters c = integrator_ ? integrator_->counters() : internal::IntegratorCounters{};
  stats_.steps = c.steps;
  stats_.rhs_evals = c.rhs + own_rhs_evals_;
  stats_.jacobian_evals = c.jacobians;
  stats_.nonlinear_iterations = c.nonlinear_iterations;
  stats_.nonlinear_convergence_failures = c.convergence_failures;
  stats_.error_test_failures = c.error_test_failures;
  stats_.root_function_evals = c.root_evals + own_root_evals_;
  return stats_;
}

// ---- the system as an OdeProblem ---------------------------------------------------

int Simulator::Impl::Derivatives(double t, const double* x, double* xdot, bool probe) {
  try {
    if (nx_ == 0) {  // dummy state integrated only to locate time-only witnesses
      xdot[0] = 0.0;
      return 0;
    }
    context_.get_mutable_continuous_state() = ConstVectorMap(x, nx_);
    context_.SetTime(t);
    VectorMap d(xdot, nx_);
    system_.CalcTimeDerivatives(context_, d);
    if (!probe && !d.allFinite()) {
      if (!config_.check_finite) {
        saw_non_finite_ = true;  // for the max_steps message
        return 0;
      }
      pending_ = std::make_exception_ptr(
          Error(internal::NonFiniteDerivativeMessage(system_, context_, t, ConstVectorMap(xdot, nx_))));
      return -1;
    }
    return 0;
  } catch (...) {
    pending_ = std::current_exception();
    return -1;
  }
}

int Simulator::Impl::Witnesses(double t, const double* x, double* g) {
  try {
    if (nx_ > 0) context_.get_mutable_continuous_state() = ConstVectorMap(x, nx_);
    context_.SetTime(t);
    SystemAccess::CalcOutputsNeededByWitnesses(system_, context_);  // not the whole diagram: called every step
    for (std::size_t j = 0; j < witnesses_.size(); ++j) {
      const Witness& w = witnesses_[j];
      g[j] = (*w.guard)(ContextAccess::leaf_context(context_, w.leaf));
      if (config_.check_finite && !std::isfinite(g[j])) {
        pending_ = std::make_exception_ptr(Error("Simulator: witness function '" + w.declaration->name +
                                                 "' of block '" + system_.leaves()[w.leaf]->path_name() +
                                                 "' returned " + Num(g[j]) + " at t = " + Num(t)));
        return -1;
      }
    }
    return 0;
  } catch (...) {
    pending_ = std::current_exception();
    return -1;
  }
}

void Simulator::Impl::RethrowError() {
  std::exception_ptr e = pending_;
  pending_ = nullptr;
  if (e) std::rethrow_exception(e);
  throw Error("Simulator: an evaluation failed without an error");
}

// ---- the integrator ---------------------------------------------------------------

void Simulator::Impl::StartIntegrator() {
  integrator_.reset();
  nint_ = nx_ > 0 ? nx_ : (witnesses_.empty() ? 0 : 1);
  if (nint_ == 0) return;
  const double t0 = context_.time();
  x_step_ = Vector::Zero(nint_);
  if (nx_ > 0) x_step_ = context_.continuous_state();
  x_dense_ = x_step_;
  // One tolerance for all unless some state has its own.
  const bool per_state_atol = nx_ > 0 && (atol_.array() != config_.atol).any();
  internal::IntegratorSetup setup;
  setup.config = &config_;
  setup.n = nint_;
  setup.atol = per_state_atol ? &atol_ : nullptr;
  setup.root_directions = schedule_.root_directions();
  integrator_ = internal::CreateIntegrator(setup, *this, t0, x_step_.data());
  // A sparsity probe moved the context: back to the initial state.
  if (nx_ > 0) context_.get_mutable_continuous_state() = x_step_;
  context_.SetTime(t0);
  need_reinit_ = false;
}

void Simulator::Impl::RestartIntegrator() {
  if (nx_ > 0) x_step_ = context_.continuous_state();
  const double t = context_.time();
  const int flag = integrator_->Restart(t, x_step_.data());
  if (flag < 0) ThrowStepFailure(flag, t, t);
  ++counts_.reinitializations;
  need_reinit_ = false;
}

void Simulator::Impl::ThrowStepFailure(int flag, double t_from, double t_stop) {
  if (pending_) RethrowError();  // a callback's own error explains the failure best
  const double t_fail = integrator_ ? integrator_->current_time() : t_from;
  throw Error("Simulator (" + to_string(config_.integrator) + ") failed at t = " + Num(t_fail) +
              " (stepping from t = " + Num(t_from) + " toward " + Num(t_stop) +
              "): " + integrator_->DescribeFlag(flag));
}

void Simulator::Impl::ThrowIntervalTooShort(double t, double t_stop, double t_final) const {
  std::string which = "the final time " + Num(t_final);
  for (const Update& u : updates_)
    if (u.next == t_stop && t_stop < t_final)
      which = "the next sample of the periodic discrete update of block '" + system_.leaves()[u.leaf]->path_name() +
              "' (period " + Num(u.timing.period) + ")";
  throw Error("Simulator::AdvanceTo(" + Num(t_final) + "): the interval from t = " + Num(t) + " to " + which +
              " is " + Num(t_stop - t, 3) + " s, below the " + Num(kMinInterval, 3) +
              " s the integrator can step (a time this close is below its resolution); choose a later final time or a "
              "longer period");
}

void Simulator::Impl::CheckOutputsFinite(double t, bool evaluated) {
  // The buffers hold the outputs of the last evaluation (for a diagram, the
  // last RHS near the step's end): scanning them costs no evaluation. The
  // RHS skips the outputs no derivative depends on (e.g. read only by a
  // logger); those are evaluated here, at the step's end state.
  if (!evaluated) SystemAccess::CalcOutputsNotNeededByDerivatives(system_, context_);
  auto any = [&] {
    if (internal::AnyNonFiniteOutput(context_)) return true;
    for (const internal::ScannedView& v : views_)
      if (!ConstVectorMap(v.data, v.size).allFinite()) return true;
    return false;
  };
  if (!any()) return;
  if (!evaluated) {  // confirm at the step's end state, not a trial state
    SystemAccess::CalcAllOutputs(system_, context_);
    if (!any()) return;
  }
  std::string culprit = internal::FirstNonFiniteOutput(system_, context_);
  if (culprit.empty()) culprit = internal::FirstNonFiniteView(views_);
  throw Error("Simulator: non-finite output at t = " + Num(t) + ": " + culprit);
}

// ---- events -----------------------------------------------------------------------

void Simulator::Impl::Report(const EventStatus& status, int leaf, const char* event, double t) {
  if (status.severity() < EventStatus::Severity::kReachedTermination) return;
  const std::string block = system_.leaves()[leaf]->path_name();
  if (status.failed())
    throw Error("Simulator: " + std::string(event) + " of block '" + block + "' failed at t = " + Num(t) + ": " +
                status.message());
  if (termination_pending_) return;  // the first one of the instant is reported
  termination_pending_ = true;
  termination_block_ = block;
  termination_reason_ = "block '" + block + "' reached termination at t = " + Num(t) + " (" + event +
                        "): " + status.message();
}

void Simulator::Impl::RunInitializationEvents() {
  // Leaf order chosen by the diagram so that a block's initialization sees
  // the outputs of the blocks it reads directly already initialized.
  std::vector<int> order;
  if (diagram_) order = DiagramAccess::initialization_order(*diagram_);
  else order = {0};
  for (int k : order) {
    const LeafSystem& leaf = *system_.leaves()[k];
    for (const ContextHandler& handler : LeafSystemAccess::initialization_events(leaf)) {
      SystemAccess::CalcAllOutputs(system_, context_);
      Report(handler(ContextAccess::leaf_context(context_, k)), k, "initialization event", context_.time());
    }
  }
}

void Simulator::Impl::Initialize() {
  const double t0 = context_.time();
  if (!std::isfinite(t0)) throw Error("Simulator: the context's time " + Num(t0) + " is not finite");
  integrator_.reset();
  counts_ = SimulatorStats{};
  own_rhs_evals_ = 0;
  own_root_evals_ = 0;
  zeno_.Reset(t0);
  t_init_ = t0;
  pending_ = nullptr;
  termination_pending_ = false;
  schedule_.Reset(t0);
  RunInitializationEvents();
  ProcessEventsAt(t0, false, false);
  StartIntegrator();
  SystemAccess::CalcAllOutputs(system_, context_);
  RememberReturnState();
  initialized_ = true;
}

double Simulator::Impl::DensePublishes(double t_prev, double t_cur) {
  bool moved = false;
  for (;;) {
    double tp = kInf;
    for (const Publish& p : publishes_)
      if (!p.per_step) tp = std::min(tp, p.next);
    if (!(tp < t_cur)) break;  // publishes at t_cur run after the events at t_cur
    const int flag = integrator_->DenseOutput(tp, x_dense_.data());
    if (flag < 0) ThrowStepFailure(flag, t_prev, t_cur);
    if (nx_ > 0) context_.get_mutable_continuous_state() = x_dense_;
    context_.SetTime(tp);
    SystemAccess::CalcAllOutputs(system_, context_);
    moved = true;
    for (Publish& p : publishes_) {
      if (p.per_step || p.next != tp) continue;
      Report((*p.publish)(ContextAccess::leaf_context(context_, p.leaf)), p.leaf, "periodic publish", tp);
      schedule_.Advance(p, tp);
    }
    if (termination_pending_) return tp;  // the run ends here, at the publish's state
  }
  if (moved) {  // back to the state at the end of the step
    if (nx_ > 0) context_.get_mutable_continuous_state() = x_step_;
    context_.SetTime(t_cur);
  }
  return t_cur;
}

void Simulator::Impl::RunPublishesAt(double t) {
  for (Publish& p : publishes_) {
    if (p.per_step) {
      Report((*p.publish)(ContextAccess::leaf_context(context_, p.leaf)), p.leaf, "per-step publish", t);
    } else if (Due(p.next, t)) {
      Report((*p.publish)(ContextAccess::leaf_context(context_, p.leaf)), p.leaf, "periodic publish", t);
      schedule_.Advance(p, t);
    }
  }
}

// The change of witness j's guard across the root at t along the
// trajectory, g(t + d, x + d xdot) - g(t - d, x - d xdot), xdot the
// derivative at the root and d a quarter of the last step (or of the interval
// since the witness's previous event, if shorter). Costs one derivative and
// two witness evaluations, counted in the statistics, and puts the context
// back at the root. False when an evaluation throws (no verdict then).
bool Simulator::Impl::GuardChangeAtRoot(std::size_t j, double t, double interval, double* change, double* d) {
  const Witness& w = witnesses_[j];
  if (nx_ > 0) zeno_x_ = context_.continuous_state();  // the state at the root
  const double h_last = integrator_->last_step_size();
  *d = std::max(0.25 * std::min(std::abs(h_last), interval), 64 * kEps * std::max(std::abs(t), 1.0));
  bool ok = true;
  try {
    if (nx_ > 0) {
      system_.CalcTimeDerivatives(context_, zeno_xdot_);  // the context is at the root
      ++own_rhs_evals_;
    }
    auto guard_at = [&](double s) {
      if (nx_ > 0) context_.get_mutable_continuous_state() = zeno_x_ + s * zeno_xdot_;
      context_.SetTime(t + s);
      SystemAccess::CalcOutputsNeededByWitnesses(system_, context_);
      ++own_root_evals_;
      return (*w.guard)(ContextAccess::leaf_context(context_, w.leaf));
    };
    const double g_plus = guard_at(*d), g_minus = guard_at(-*d);
    *change = g_plus - g_minus;
    // Below this the difference is roundoff, not a direction.
    ok = std::isfinite(*change) && std::abs(*change) > 8 * kEps * std::max(std::abs(g_plus), std::abs(g_minus));
  } catch (...) {
    ok = false;
  }
  if (nx_ > 0) context_.get_mutable_continuous_state() = zeno_x_;
  context_.SetTime(t);
  return ok;
}

void Simulator::Impl::CheckWitnessEvents(double t) {
  for (std::size_t j = 0; j < witnesses_.size(); ++j) {
    if (roots_found_[j] == 0) continue;
    const internal::ZenoGuard::Crossing c = zeno_.Record(static_cast<int>(j), t);
    const Witness& w = witnesses_[j];
    auto who = [&] {
      return "Simulator: witness '" + w.declaration->name + "' of block '" + system_.leaves()[w.leaf]->path_name() +
             "'";
    };
    if (c.accumulates) throw Error(zeno_.AccumulationMessage(who(), c, t));
    if (config_.check_crossing_direction && w.direction != 0) {
      double change = 0.0, d = 0.0;
      if (GuardChangeAtRoot(j, t, c.interval, &change, &d) && w.direction * change < 0)
        throw Error(zeno_.DirectionMessage(who(), c, t, w.direction < 0, change / (2 * d)));
    }
  }
}

// The events at time t, in the documented order. Returns whether the state
// or the integrator restart changed (some event happened).
bool Simulator::Impl::ProcessEventsAt(double t, bool root_found, bool at_final) {
  at_final_ = at_final;
  bool outputs_valid = false;
  auto eval_outputs = [&] {
    if (!outputs_valid) SystemAccess::CalcAllOutputs(system_, context_);
    outputs_valid = true;
  };
  bool event = false;

  // 1. Witness handlers, leaf order then declaration order. All see the
  //    outputs evaluated before the first one ran.
  if (root_found) {
    integrator_->RootsFound(roots_found_.data());
    // The Zeno guard, before any handler changes the state.
    if (config_.zeno_relative_interval > 0 || config_.check_crossing_direction) CheckWitnessEvents(t);
    eval_outputs();
    for (std::size_t j = 0; j < witnesses_.size(); ++j) {
      if (roots_found_[j] == 0) continue;
      const EventStatus status = (*witnesses_[j].handler)(ContextAccess::leaf_context(context_, witnesses_[j].leaf));
      ++counts_.witness_events;
      Report(status, witnesses_[j].leaf, "witness handler", t);
    }
    outputs_valid = false;
    need_reinit_ = event = true;
  }

  // 2. Discrete updates due at t: all read the same context, write into a
  //    scratch copy of the discrete state, committed together.
  bool any_due = false;
  for (const Update& u : updates_) any_due = any_due || Due(u.next, t);
  if (any_due) {
    eval_outputs();
    xd_scratch_ = context_.discrete_state();
    const auto& leaves = system_.leaves();
    for (Update& u : updates_) {
      if (!Due(u.next, t)) continue;
      VectorRef next(xd_scratch_.segment(xd_offset_[u.leaf], leaves[u.leaf]->num_discrete_states()));
      const EventStatus status = (*u.update)(ContextAccess::leaf_context(context_, u.leaf), next);
      ++counts_.discrete_updates;
      Report(status, u.leaf, "periodic discrete update", t);  // a failure throws before the commit
      schedule_.Advance(u, t);
    }
    if (config_.check_finite && !xd_scratch_.allFinite()) {
      for (int k = 0; k < static_cast<int>(leaves.size()); ++k) {
        for (int i = 0; i < leaves[k]->num_discrete_states(); ++i) {
          const double v = xd_scratch_[xd_offset_[k] + i];
          if (!std::isfinite(v))
            throw Error("Simulator: non-finite discrete state at t = " + Num(t) + ": block '" +
                        leaves[k]->path_name() + "', discrete state element " + std::to_string(i) + " = " + Num(v) +
                        " after its periodic update");
        }
      }
    }
    context_.get_mutable_discrete_state() = xd_scratch_;
    outputs_valid = false;
    need_reinit_ = event = true;
  }

  // 3. Breakpoints: nothing to run, but the integrator restarts here.
  if (schedule_.PassBreakpoints(t)) {
    ++counts_.breakpoints;
    need_reinit_ = event = true;
  }

  // 4. Publishes due at t (periodic ones at exactly t, per-step ones), on the
  //    state after the events above. The monitor may read outputs too. A
  //    NaN/Inf output stops the run here, before it is published.
  bool any_publish = false;
  for (const Publish& p : publishes_) any_publish = any_publish || p.per_step || Due(p.next, t);
  if (any_publish || monitor_) eval_outputs();
  if (config_.check_finite && outputs_valid) CheckOutputsFinite(t, true);
  if (any_publish) RunPublishesAt(t);
  return event;
}

// What a user may change between AdvanceTo calls: the state, the
// parameters, the fixed inputs (and the time, which needs Initialize).
void Simulator::Impl::RememberReturnState() {
  t_last_ = context_.time();
  xd_last_ = context_.discrete_state();
  const ContextAccess::Storage& s = ContextAccess::storage(context_);
  params_last_ = s.params;  // sized once: no allocation after the first return
  if (fixed_last_.size() != s.fixed.size()) fixed_last_ = s.fixed;
  for (std::size_t i = 0; i < s.fixed.size(); ++i) fixed_last_[i] = s.fixed[i];
}

void Simulator::Impl::DetectExternalChanges() {
  if (!integrator_ || need_reinit_) return;
  const ContextAccess::Storage& s = ContextAccess::storage(context_);
  auto differs = [](const auto& a, const auto& b) { return !(a.array() == b.array()).all(); };
  bool changed = context_.time() != t_last_;
  if (!changed && nx_ > 0) changed = differs(context_.continuous_state(), x_step_);
  if (!changed && xd_last_.size() > 0) changed = differs(context_.discrete_state(), xd_last_);
  if (!changed && s.params.size() > 0) changed = differs(s.params, params_last_);
  for (std::size_t i = 0; !changed && i < s.fixed.size(); ++i) changed = differs(s.fixed[i], fixed_last_[i]);
  if (changed) need_reinit_ = true;
}

SimulationResult Simulator::Impl::AdvanceTo(double t_final) {
  if (!initialized_) Initialize();
  double t = context_.time();
  if (!std::isfinite(t))
    throw Error("Simulator::AdvanceTo(" + Num(t_final) + "): the context's time is " + Num(t) +
                ", not finite (after SetTime, call Initialize)");
  if (!std::isfinite(t_final) || t_final < t)
    throw Error("Simulator::AdvanceTo(" + Num(t_final) + "): the final time must be finite and >= the current time " +
                Num(t));
  DetectExternalChanges();
  schedule_.CheckFirings(t, t_final, config_.max_events);
  steps_since_event_ = 0;
  saw_non_finite_ = false;
  SimulationResult result;
  while (t < t_final && !termination_pending_) {  // a termination at Initialize returns at once
    const double t_stop = std::min(schedule_.NextEventTime(integrator_ != nullptr), t_final);
    bool root_found = false;
    // Two event times within roundoff of each other: SUNDIALS refuses to
    // step that far; treat it as the same instant.
    const bool too_close = t_stop - t <= 4 * kEps * std::max(std::abs(t), std::abs(t_stop));
    if (integrator_ && !too_close && t_stop - t < kMinInterval) ThrowIntervalTooShort(t, t_stop, t_final);
    if (integrator_ && !too_close) {
      if (need_reinit_) RestartIntegrator();
      double t_ret = t;
      if (nx_ > 0) x_accepted_ = context_.continuous_state();
      internal::Integrator::StepEnd end = internal::Integrator::StepEnd::kStep;
      const int flag = integrator_->Step(t_stop, &t_ret, x_step_.data(), &end);
      if (pending_ || flag < 0) {
        // Leave the context at the last accepted state, not at the trial
        // state of the failing evaluation (the message names that one).
        if (nx_ > 0) context_.get_mutable_continuous_state() = x_accepted_;
        context_.SetTime(t);
        need_reinit_ = true;  // a later AdvanceTo restarts from there
        if (pending_) RethrowError();
        ThrowStepFailure(flag, t, t_stop);
      }
      root_found = end == internal::Integrator::StepEnd::kRoot;
      if (end == internal::Integrator::StepEnd::kStopTime) t_ret = t_stop;  // exactly, so events at t_stop are due
      if (nx_ > 0) context_.get_mutable_continuous_state() = x_step_;
      context_.SetTime(t_ret);
      if (config_.check_finite) CheckOutputsFinite(t_ret, false);
      if (schedule_.has_periodic_publishes()) {
        const double t_end = DensePublishes(t, t_ret);
        if (termination_pending_) {  // a publish inside the step ended the run at t_end
          t = t_end;
          need_reinit_ = true;  // the integrator is past t_end
          break;
        }
      }
      if (++steps_since_event_ > config_.max_steps) {
        // With the finite checks off, a NaN or Inf in the state or in a
        // derivative evaluated since the last event is the likelier cause.
        const bool non_finite = saw_non_finite_ || (nx_ > 0 && !context_.continuous_state().allFinite());
        throw Error("Simulator: more than SimulatorConfig.max_steps = " + std::to_string(config_.max_steps) +
                    " integrator steps without an event, at t = " + Num(t_ret) +
                    (non_finite ? " (the continuous state or its derivative is not finite: a NaN or Inf, not "
                                  "stiffness, stalls the integrator; SimulatorConfig.check_finite = true names where it "
                                  "was born)"
                                : " (a stiff system under a non-stiff integrator? raise max_steps or use bdf/esdirk)"));
      }
      t = t_ret;
    } else {
      // Nothing to integrate (or no time to integrate over): jump.
      t = t_stop;
      context_.SetTime(t);
      if (integrator_) need_reinit_ = true;
      if (config_.check_finite && !integrator_) {  // a stateless system: its outputs at each event time
        SystemAccess::CalcAllOutputs(system_, context_);
        CheckOutputsFinite(t, true);
      }
    }
    // At the final time, a sample that k * period rounds just above it is due (docs/simulator.md).
    if (ProcessEventsAt(t, root_found, t == t_final)) {
      steps_since_event_ = 0;
      saw_non_finite_ = false;
    }
    if (termination_pending_) break;
    if (monitor_) {
      MonitorStatus status = monitor_(context_);
      if (status.stop) {
        result.stopped_early = true;
        result.reason = SimulationResult::Reason::kMonitor;
        result.stop_reason = status.reason.empty() ? "stopped by the monitor" : status.reason;
        break;
      }
    }
  }
  if (termination_pending_) {
    termination_pending_ = false;
    result.stopped_early = true;
    result.reason = SimulationResult::Reason::kReachedTermination;
    result.stop_reason = std::move(termination_reason_);
    result.stopped_by = std::move(termination_block_);
  }
  SystemAccess::CalcAllOutputs(system_, context_);
  if (config_.check_finite) CheckOutputsFinite(t, true);  // the outputs a caller reads now
  RememberReturnState();
  result.t_final = t;
  return result;
}

// ---- Simulator -------------------------------------------------------------------

Simulator::Simulator(const System& system, SimulatorConfig config)
    : Simulator(system, system.CreateDefaultContext(), std::move(config)) {}

Simulator::Simulator(const System& system, std::unique_ptr<Context> context, SimulatorConfig config)
    : context_(std::move(context)), config_(std::move(config)) {
  if (!context_) throw Error("Simulator: the context for '" + system.name() + "' is null");
  SystemAccess::ValidateContext(system, *context_, "Simulator");
  if (!context_->is_root())
    throw Error("Simulator: the context given for '" + system.name() + "' is not a root context");
  impl_ = std::make_unique<Impl>(system, *context_, config_);
}

Simulator::~Simulator() = default;

const SimulatorStats& Simulator::stats() const { return impl_->stats(); }
std::optional<LinearSolverKind> Simulator::linear_solver() const { return impl_->linear_solver(); }
const Vector& Simulator::absolute_tolerances() const { return impl_->absolute_tolerances(); }
void Simulator::set_monitor(Monitor monitor) { impl_->set_monitor(std::move(monitor)); }
void Simulator::Initialize() {
  Impl::Busy busy(*impl_, "Initialize");
  impl_->Initialize();
}

SimulationResult Simulator::AdvanceTo(double t_final) {
  Impl::Busy busy(*impl_, "AdvanceTo");
  return impl_->AdvanceTo(t_final);
}

}  // namespace blockwork
