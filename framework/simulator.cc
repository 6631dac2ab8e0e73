// The simulator proper: the hybrid event loop of docs/simulator.md
// (Initialize, AdvanceTo), on an Integrator from framework/sundials/ that sees
// the system as an OdeProblem. The events of an instant are in
// simulator_events.cc.
#include <blockwork/framework/internal/simulator_impl.h>

#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/internal/config_checks.h>
#include <blockwork/framework/leaf_system.h>

#include <algorithm>
#include <cmath>

namespace blockwork {

using internal::ContextAccess;
using internal::DiagramAccess;
using internal::LeafSystemAccess;
using internal::Num;
using internal::SystemAccess;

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
    SystemAccess::CalcAllTimeDerivatives(system_, context_, d);  // the root context, checked at construction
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
