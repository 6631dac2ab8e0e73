// The simulator's events: what happens at one instant (ProcessEventsAt, in
// the order docs/simulator.md gives), publishing, the witness checks of the
// Zeno guard, and the checks between AdvanceTo calls and after each step.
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
      SystemAccess::CalcAllTimeDerivatives(system_, context_, zeno_xdot_);  // the context is at the root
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

}  // namespace blockwork
