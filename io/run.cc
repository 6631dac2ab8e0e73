// Running a diagram file: see run.h.
#include <blockwork/io/run.h>

#include <blockwork/framework/guarded_run.h>
#include <blockwork/io/numbers.h>

#include <chrono>
#include <cmath>

namespace blockwork::io {

std::string to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kCompleted: return "completed";
    case RunStatus::kStopped: return "stopped";
    case RunStatus::kFailed: return "failed";
    case RunStatus::kTooSlow: return "too_slow";
    case RunStatus::kTimedOut: return "timed_out";
  }
  return "?";
}

PreparedRun::PreparedRun(const DiagramFile& file, RunSettings settings, const BlockRegistry& registry)
    : settings_(std::move(settings)), metrics_(file.metrics), state_limit_(file.simulation.state_limit) {
  const SimulationDescription& sim = file.simulation;
  const SourcePosition& where = sim.where.file.empty() ? file.diagram.where : sim.where;
  if (settings_.t_final) {
    t_final_ = *settings_.t_final;
    if (!std::isfinite(t_final_) || t_final_ < 0)
      throw Error("the end time (RunSettings::t_final, --t-final) is " + FormatNumber(t_final_) + "; expected a finite time >= 0 s");
  } else if (sim.t_final) {
    t_final_ = *sim.t_final;
    if (t_final_ < 0) FailAt(where, "simulation.t_final is " + FormatNumber(t_final_) + "; expected a time >= 0 s");
  } else {
    FailAt(where, "no end time: give simulation.t_final in the file (or --t-final)");
  }
  if (!(state_limit_ >= 0)) FailAt(where, "simulation.state_limit must be >= 0 (0: no guard)");
  built_ = BuildDiagram(file, registry);
  const Diagram& diagram = *built_.diagram;
  auto context = diagram.CreateDefaultContext();
  for (const auto& [path, x] : sim.initial_state) {
    const System* system = path.empty() ? &diagram : diagram.FindSystemByPath(path);
    if (!system)
      FailAt(where, "simulation.initial_state: no block '" + path + "' in diagram '" + diagram.name() + "'");
    const int n = system->num_continuous_states();
    if (x.size() != n)
      FailAt(where, "simulation.initial_state['" + path + "'] has " + std::to_string(x.size()) +
                        " numbers; '" + path + "' has " + std::to_string(n) + " continuous states");
    const int offset = system == &diagram ? 0 : diagram.continuous_state_offset(*system);
    context->get_mutable_continuous_state().segment(offset, n) = x;
  }
  // The metrics on no samples: what cannot be evaluated (an unlogged port,
  // an entry out of range) is bad input, found now rather than after the run.
  LoggedData shape;
  for (const LoggedPort& port : built_.logged)
    shape.signals.push_back({port.path, std::vector<std::vector<double>>(port.size)});
  EvaluateMetrics(metrics_, shape);
  try {
    simulator_ = std::make_unique<Simulator>(diagram, std::move(context), sim.config);
  } catch (const Error& e) {
    FailAt(where, std::string("simulation: ") + e.what());
  }
}

PreparedRun::~PreparedRun() = default;

RunResult PreparedRun::Run() {
  if (ran_) throw Error("PreparedRun::Run: called twice; prepare the file again for another run");
  ran_ = true;
  using Clock = std::chrono::steady_clock;
  RunResult result;
  result.t_final = t_final_;
  const auto wall0 = Clock::now();
  auto last = wall0;
  long steps = 0;
  GuardedRunOptions guard;
  guard.state_limit = state_limit_;
  const RunLimits& limits = settings_.limits;
  const bool bounded = limits.max_steps > 0 || limits.max_rhs_evaluations > 0 || limits.wall_s > 0;
  RunStatus over = RunStatus::kCompleted;  // kTooSlow or kTimedOut once a bound stopped the run
  if (settings_.progress || bounded) {
    guard.monitor = [&](const Context& context) {
      ++steps;
      const auto now = Clock::now();
      const double wall = std::chrono::duration<double>(now - wall0).count();
      if (bounded) {
        // The simulator's counters are read only when a bound may have
        // been passed: after more monitor calls than max_steps (each
        // integrator step is one), and every 16th call for the RHS bound
        // (a fixed stride, so the stopping step is the same on every run).
        const bool check_steps = limits.max_steps > 0 && steps > limits.max_steps;
        const bool check_rhs = limits.max_rhs_evaluations > 0 && steps % 16 == 0;
        if (check_steps || check_rhs) {
          const SimulatorStats& s = simulator_->stats();
          const std::string at = " by t = " + FormatNumber(context.time()) + " s";
          if (check_steps && s.steps > limits.max_steps) {
            over = RunStatus::kTooSlow;
            return MonitorStatus::Stop("too slow: " + std::to_string(s.steps) + " integrator steps" + at +
                                       ", over the limit max_steps = " + std::to_string(limits.max_steps));
          }
          if (check_rhs && s.rhs_evals > limits.max_rhs_evaluations) {
            over = RunStatus::kTooSlow;
            return MonitorStatus::Stop("too slow: " + std::to_string(s.rhs_evals) + " right-hand-side evaluations" +
                                       at + ", over the limit max_rhs_evaluations = " +
                                       std::to_string(limits.max_rhs_evaluations));
          }
        }
        if (limits.wall_s > 0 && wall > limits.wall_s) {
          over = RunStatus::kTimedOut;
          return MonitorStatus::Stop("timed out: " + FormatNumber(wall) + " s of wall time by t = " +
                                     FormatNumber(context.time()) + " s, over the limit wall_s = " +
                                     FormatNumber(limits.wall_s));
        }
      }
      if (settings_.progress && std::chrono::duration<double>(now - last).count() >= settings_.progress_interval_s) {
        last = now;
        settings_.progress({context.time(), t_final_, steps, wall});
      }
      return MonitorStatus::Continue();
    };
  }
  const GuardedRunOutcome out = RunGuarded(*simulator_, t_final_, guard);
  result.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  result.t_reached = out.t_reached;
  result.stats = simulator_->stats();
  switch (out.ending) {
    case GuardedRunOutcome::Ending::kCompleted:
      result.status = RunStatus::kCompleted;
      break;
    case GuardedRunOutcome::Ending::kStopped:  // only a bound stops the run from the monitor
      result.status = over;
      result.reason = out.message;
      break;
    case GuardedRunOutcome::Ending::kTerminated:
      result.status = RunStatus::kStopped;
      result.reason = out.message;
      result.stopped_by = out.stopped_by;
      break;
    case GuardedRunOutcome::Ending::kDiverged:
    case GuardedRunOutcome::Ending::kFailed:
      result.status = RunStatus::kFailed;
      result.reason = out.message;
      break;
  }
  result.logged = CollectLoggedData(built_, simulator_->get_context());
  result.metrics = EvaluateMetrics(metrics_, result.logged);
  return result;
}

RunResult RunDiagramFile(const DiagramFile& file, const RunSettings& settings, const BlockRegistry& registry) {
  return PreparedRun(file, settings, registry).Run();
}

}  // namespace blockwork::io
