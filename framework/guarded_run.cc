#include <blockwork/framework/guarded_run.h>

#include <blockwork/framework/analysis/linearize.h>

#include <cmath>
#include <exception>
#include <iomanip>
#include <sstream>

namespace blockwork {

namespace {
std::string FormatTime(double t) {
  std::ostringstream s;
  s << std::setprecision(6) << t;
  return s.str();
}
}  // namespace

std::string DivergedMessage(double t, const std::string& state, double value, double limit) {
  std::ostringstream why;
  why << "diverged at t = " << FormatTime(t) << " s: " << state << " = " << value
      << " (guard: finite and |x| <= " << limit << ")";
  return why.str();
}

std::string SolverFailureMessage(double t, const std::string& what) {
  return "solver failure at t = " + FormatTime(t) + " s: " + what;
}

Monitor MakeDivergenceGuard(double state_limit) {
  return [state_limit](const Context& context) {
    const auto x = context.continuous_state();
    for (int i = 0; i < x.size(); ++i)
      if (!std::isfinite(x(i)) || std::abs(x(i)) > state_limit) {
        // Named only now: the names cost allocations, the check does not.
        const std::vector<std::string> names = ContinuousStateNames(context.system());
        const std::string state = i < static_cast<int>(names.size()) ? names[i] : "state " + std::to_string(i);
        return MonitorStatus::Stop(DivergedMessage(context.time(), state, x(i), state_limit));
      }
    return MonitorStatus::Continue();
  };
}

GuardedRunOutcome RunGuarded(Simulator& simulator, double t_final, const GuardedRunOptions& options) {
  using Ending = GuardedRunOutcome::Ending;
  if (!(options.state_limit >= 0.0))
    throw Error("RunGuarded: state_limit is " + FormatTime(options.state_limit) + "; expected 0 (no guard) or > 0");
  const Monitor guard = options.state_limit > 0.0 ? MakeDivergenceGuard(options.state_limit) : Monitor();
  bool diverged = false;
  simulator.set_monitor([&](const Context& context) {
    if (guard) {
      MonitorStatus status = guard(context);
      if (status.stop) {
        diverged = true;
        return status;
      }
    }
    return options.monitor ? options.monitor(context) : MonitorStatus::Continue();
  });
  GuardedRunOutcome out;
  try {
    simulator.Initialize();
    const SimulationResult r = simulator.AdvanceTo(t_final);
    out.t_reached = r.t_final;
    if (!r.stopped_early) {
      out.ending = Ending::kCompleted;
      out.message = "completed";
    } else {
      out.ending = r.reason == SimulationResult::Reason::kReachedTermination ? Ending::kTerminated
                   : diverged                                                 ? Ending::kDiverged
                                                                              : Ending::kStopped;
      out.message = r.stop_reason.empty() ? "stopped at t = " + FormatTime(r.t_final) + " s" : r.stop_reason;
      out.stopped_by = r.stopped_by;
    }
  } catch (const std::exception& e) {
    out.ending = Ending::kFailed;
    out.t_reached = simulator.get_context().time();
    out.message = SolverFailureMessage(out.t_reached, e.what());
  }
  simulator.set_monitor(nullptr);  // it refers to this call's locals
  return out;
}

}  // namespace blockwork
