// Running a diagram file: build it, set its initial state, simulate it to
// its end time with the divergence guard, and evaluate its metrics on what
// was logged. `blockwork run` is this plus the run directory
// (io/run_directory.h).
//
//   const DiagramFile file = LoadDiagramFile("loop.yaml");
//   const RunResult r = RunDiagramFile(file);          // throws for bad input only
//   if (r.status == RunStatus::kFailed) std::cerr << r.reason << "\n";
//
// Bad input (a build error, an initial state that does not fit, no end
// time, invalid solver settings) throws blockwork::Error before anything is
// simulated. What happens during the simulation never throws: the result
// says how the run ended, in the words of framework/guarded_run.h, so a
// file run and the C++ runners (diagrams/paper_run.h) report a diverging or
// failing run identically.
#pragma once

#include <blockwork/framework/simulator.h>
#include <blockwork/io/diagram_file.h>
#include <blockwork/io/metrics.h>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace blockwork::io {

/// Where a run is, for a progress display.
struct RunProgress {
  double t{0.0};        ///< simulated time reached [s]
  double t_final{0.0};  ///< the end time [s]
  long steps{0};        ///< integrator steps (and event steps) so far
  double wall_s{0.0};   ///< wall time since the simulation started [s]
};

/// A run's budget; 0: no bound. The step and evaluation bounds are
/// deterministic (a run over them is over them on any machine); the wall
/// time is a safety net against a run that hangs.
struct RunLimits {
  long max_steps{0};            ///< integrator steps
  long max_rhs_evaluations{0};  ///< right-hand-side evaluations (SimulatorStats::rhs_evals)
  double wall_s{0.0};           ///< wall time of the simulation [s]
};

/// How RunDiagramFile runs a file.
struct RunSettings {
  /// The end time [s]; overrides the file's simulation.t_final.
  std::optional<double> t_final;
  /// Called after a step when at least progress_interval_s of wall time
  /// has passed since the previous call (or the start); may be empty.
  std::function<void(const RunProgress&)> progress;
  /// The least wall time between two progress calls [s].
  double progress_interval_s{0.1};
  /// The run's budget: the run ends as kTooSlow (steps, evaluations) or
  /// kTimedOut (wall time) after the first step that passes a bound.
  RunLimits limits;
};

/// How a run ended.
enum class RunStatus {
  kCompleted,  ///< reached its end time
  kStopped,    ///< a block ended it (EventStatus::ReachedTermination, e.g. range_stop): a normal end
  kFailed,     ///< diverged (the guard), or the simulation threw (a solver failure, a Zeno run, a NaN, ...)
  kTooSlow,    ///< passed RunLimits::max_steps or max_rhs_evaluations
  kTimedOut    ///< passed RunLimits::wall_s
};
/// "completed", "stopped", "failed", "too_slow", "timed_out".
std::string to_string(RunStatus status);

/// What one run did.
struct RunResult {
  RunStatus status{RunStatus::kCompleted};  ///< how the run ended
  /// Empty when completed; else why, naming the block: the block's reason
  /// ("block 'loop/stop' reached termination at t = ..."), DivergedMessage
  /// or SolverFailureMessage (framework/guarded_run.h).
  std::string reason;
  std::string stopped_by;      ///< kStopped: the path of the block that ended the run
  double t_final{0.0};         ///< the end time the run was given [s]
  double t_reached{0.0};       ///< the time it ended at [s]
  SimulatorStats stats;        ///< the simulator's statistics of the run
  double wall_s{0.0};          ///< wall time of the simulation (initialization included) [s]
  LoggedData logged;           ///< the samples logged up to t_reached
  std::vector<MetricValue> metrics;  ///< EvaluateMetrics(file.metrics, logged)
};

/// A file made ready to run: built, its initial state set, its end time and
/// solver settings checked. The constructor throws blockwork::Error for
/// bad input; Run() simulates once. Lets a caller act between the two
/// (`blockwork run` prepares its output folder only for a valid file).
class PreparedRun {
 public:
  /// Builds `file` (BuildDiagram) and checks everything a run needs; throws
  /// blockwork::Error "<file position>: ..." for an initial_state path that
  /// names no system or a value of the wrong size, "... no end time" when
  /// neither settings.t_final nor the file's gives one, a negative or
  /// non-finite end time, and the Simulator's errors for invalid settings.
  PreparedRun(const DiagramFile& file, RunSettings settings = {},
              const BlockRegistry& registry = StandardBlockRegistry());
  /// Frees the diagram and the simulator.
  ~PreparedRun();
  PreparedRun(const PreparedRun&) = delete;
  PreparedRun& operator=(const PreparedRun&) = delete;

  /// The end time the run will be given [s].
  double t_final() const { return t_final_; }
  /// The built diagram (with the loggers of the file's log section).
  const Diagram& diagram() const { return *built_.diagram; }
  /// The built diagram and its logged ports.
  const BuiltDiagram& built() const { return built_; }

  /// Simulates to t_final (once; a second call throws) with the divergence
  /// guard when simulation.state_limit > 0, and evaluates the metrics.
  /// Never throws for what happens in the simulation.
  RunResult Run();

 private:
  RunSettings settings_;
  std::vector<MetricDescription> metrics_;
  double state_limit_{0.0};
  BuiltDiagram built_;
  std::unique_ptr<Simulator> simulator_;
  double t_final_{0.0};
  bool ran_{false};
};

/// PreparedRun(file, settings, registry).Run().
RunResult RunDiagramFile(const DiagramFile& file, const RunSettings& settings = {},
                         const BlockRegistry& registry = StandardBlockRegistry());

}  // namespace blockwork::io
