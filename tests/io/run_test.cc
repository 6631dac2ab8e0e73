// RunDiagramFile (io/run.h) on diagrams with closed-form solutions: an
// integrator of a constant completes on the exact line; x' = x diverges
// with the guard's message, the same as the framework's RunGuarded gives on
// the same diagram; a range_stop ends a run as "stopped"; bad input throws
// before anything is simulated.
#include <blockwork/io/run.h>

#include <blockwork/framework/guarded_run.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace blockwork::io {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

// x' = c with x(0) = x0: x(t) = x0 + c t, logged every 0.25 s.
std::string Ramp(const std::string& simulation, const std::string& extra_blocks = "",
                 const std::string& extra_connections = "") {
  return R"(
name: ramp
blocks:
  - {name: c, type: constant, parameters: {value: 1.5}}
  - {name: x, type: integrator, parameters: {initial_value: 0.5}}
)" + extra_blocks + R"(
connections:
  - "c.y -> x.u"
)" + extra_connections + R"(
simulation: )" + simulation + R"(
log: {period: 0.25, ports: [x.y]}
metrics:
  - {name: x_end, kind: final, of: x.y}
  - {name: x_peak, kind: max, of: x.y, window: [0, 1]}
)";
}

TEST(RunDiagramFile, AnIntegratorOfAConstantFollowsTheLine) {
  const DiagramFile file = ParseDiagramFile(Ramp("{t_final: 2, rtol: 1e-10, atol: 1e-12}"), "ramp.yaml");
  const RunResult r = RunDiagramFile(file);
  EXPECT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_EQ(to_string(r.status), "completed");
  EXPECT_EQ(r.reason, "");
  EXPECT_EQ(r.t_final, 2.0);
  EXPECT_EQ(r.t_reached, 2.0);
  EXPECT_GT(r.stats.steps, 0);
  EXPECT_GT(r.wall_s, 0.0);
  ASSERT_EQ(r.logged.times.size(), 9u);
  ASSERT_EQ(r.logged.signals.size(), 1u);
  for (size_t k = 0; k < 9; ++k) {
    const double t = 0.25 * static_cast<double>(k);
    EXPECT_EQ(r.logged.times[k], t);
    EXPECT_NEAR(r.logged.signals[0].columns[0][k], 0.5 + 1.5 * t, 1e-12) << "t = " << t;
  }
  ASSERT_EQ(r.metrics.size(), 2u);
  EXPECT_EQ(r.metrics[0].name, "x_end");
  EXPECT_NEAR(r.metrics[0].value, 3.5, 1e-12);
  EXPECT_EQ(r.metrics[1].value, r.logged.signals[0].columns[0][4]);  // t = 1
}

TEST(RunDiagramFile, TheEndTimeAndInitialStateComeFromTheSettingsAndTheFile) {
  const DiagramFile file = ParseDiagramFile(Ramp("{t_final: 2, initial_state: {x: [3]}}"), "ramp.yaml");
  RunSettings settings;
  settings.t_final = 1.0;  // overrides the file's 2
  std::vector<RunProgress> seen;
  settings.progress = [&](const RunProgress& p) { seen.push_back(p); };
  settings.progress_interval_s = 0.0;  // every step
  const RunResult r = RunDiagramFile(file, settings);
  EXPECT_EQ(r.t_reached, 1.0);
  ASSERT_EQ(r.logged.times.size(), 5u);
  EXPECT_EQ(r.logged.signals[0].columns[0][0], 3.0);  // initial_state replaced 0.5
  EXPECT_NEAR(r.metrics[0].value, 4.5, 1e-9);
  ASSERT_FALSE(seen.empty());
  for (size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].t_final, 1.0);
    EXPECT_EQ(seen[i].steps, static_cast<long>(i + 1));
    if (i) {
      EXPECT_GE(seen[i].t, seen[i - 1].t);
    }
  }
  EXPECT_EQ(seen.back().t, 1.0);
}

// x' = x, x(0) = 1: e^t passes 100 at t = ln 100.
const char* kGrowth = R"(
name: loop
blocks:
  - {name: x, type: integrator, parameters: {initial_value: 1}}
  - {name: k, type: gain, parameters: {k: 1}}
connections: ["x.y -> k.u", "k.y -> x.u"]
simulation: {t_final: 10, state_limit: 100, max_step: 0.01}
log: {period: 0.5, ports: [x.y]}
metrics: [{name: late, kind: max, of: x.y, window: [8, 10]}]
)";

TEST(RunDiagramFile, ADivergingRunFailsWithTheGuardsMessageAsTheFrameworkGivesIt) {
  const DiagramFile file = ParseDiagramFile(kGrowth, "growth.yaml");
  const RunResult r = RunDiagramFile(file);
  EXPECT_EQ(r.status, RunStatus::kFailed);
  EXPECT_GT(r.t_reached, std::log(100.0));
  EXPECT_LT(r.t_reached, std::log(100.0) + 0.01 + 1e-12);
  EXPECT_THAT(r.reason, StartsWith("diverged at t = 4.6"));
  EXPECT_THAT(r.reason, HasSubstr(": loop/x.x0 = 10"));
  EXPECT_THAT(r.reason, HasSubstr("(guard: finite and |x| <= 100)"));
  // The same diagram run by the framework's guard directly: the same words.
  const BuiltDiagram built = BuildDiagram(file);
  Simulator sim(*built.diagram, file.simulation.config);
  GuardedRunOptions guard;
  guard.state_limit = 100;
  const GuardedRunOutcome direct = RunGuarded(sim, 10.0, guard);
  EXPECT_EQ(r.reason, direct.message);
  EXPECT_EQ(r.t_reached, direct.t_reached);
  // What was logged before the end is there; the late window is empty.
  EXPECT_EQ(r.logged.times.size(), 10u);  // t = 0, 0.5, ..., 4.5
  ASSERT_EQ(r.metrics.size(), 1u);
  EXPECT_TRUE(std::isnan(r.metrics[0].value));
  EXPECT_THAT(r.metrics[0].note, StartsWith("no sample in the window [8, 10] s"));
}

TEST(RunDiagramFile, ABlockThatEndsTheRunStopsIt) {
  const DiagramFile file = ParseDiagramFile(
      Ramp("{t_final: 5}", "  - {name: stop, type: range_stop, parameters: {lower: [-inf], upper: [2]}}\n",
           "  - \"x.y -> stop.u\"\n"),
      "ramp.yaml");
  const RunResult r = RunDiagramFile(file);
  EXPECT_EQ(r.status, RunStatus::kStopped);
  EXPECT_EQ(r.stopped_by, "ramp/stop");
  EXPECT_THAT(r.reason, StartsWith("block 'ramp/stop' reached termination at t = 1"));
  EXPECT_NEAR(r.t_reached, 1.0, 1e-9);  // 0.5 + 1.5 t = 2
}

TEST(RunDiagramFile, BadInputThrowsBeforeSimulating) {
  auto error = [](const std::string& text, RunSettings settings = {}) {
    try {
      PreparedRun run(ParseDiagramFile(text, "bad.yaml"), settings);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error(Ramp("{rtol: 1e-8}")), HasSubstr("no end time: give simulation.t_final"));
  EXPECT_THAT(error(Ramp("{rtol: 1e-8}")), StartsWith("bad.yaml:"));
  RunSettings negative;
  negative.t_final = -1;
  EXPECT_THAT(error(Ramp("{t_final: 1}"), negative), HasSubstr("is -1; expected a finite time >= 0 s"));
  EXPECT_THAT(error(Ramp("{t_final: 1, initial_state: {nothing: [1]}}")),
              HasSubstr("simulation.initial_state: no block 'nothing' in diagram 'ramp'"));
  EXPECT_THAT(error(Ramp("{t_final: 1, initial_state: {x: [1, 2]}}")),
              HasSubstr("simulation.initial_state['x'] has 2 numbers; 'x' has 1 continuous states"));
  EXPECT_THAT(error(Ramp("{t_final: 1, initial_state: {c: [1]}}")), HasSubstr("'c' has 0 continuous states"));
  // The Simulator's own check of its settings, with the file's position.
  EXPECT_THAT(error(Ramp("{t_final: 1, rtol: 0, atol: 0}")), StartsWith("bad.yaml:"));
  // A valid file prepares, and runs once.
  const DiagramFile file = ParseDiagramFile(Ramp("{t_final: 1}"), "ramp.yaml");
  PreparedRun run(file);
  EXPECT_EQ(run.t_final(), 1.0);
  EXPECT_EQ(run.diagram().name(), "ramp");
  EXPECT_EQ(run.Run().status, RunStatus::kCompleted);
  EXPECT_THROW(run.Run(), Error);
}

}  // namespace
}  // namespace blockwork::io
