// RunGuarded (framework/guarded_run.h): how a run to its end time ends,
// in the words every runner reports, on systems whose behaviour is known in
// closed form.
#include "simulator/test_systems.h"

#include <blockwork/framework/guarded_run.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace blockwork::simtest {
namespace {

using Ending = GuardedRunOutcome::Ending;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// ẋ = x, x(0) = 1 inside diagram "loop": x(t) = e^t.
std::unique_ptr<Diagram> Growth() {
  DiagramBuilder b("loop");
  b.AddSystem<LinearOde>("plant", Matrix::Ones(1, 1), Vector::Ones(1), false, std::vector<std::string>{"x"});
  return b.Build();
}

// A discrete counter x := x + 1 at t = 0, 0.1, ... that ends the run at x = 3.
class StopAtThree : public LeafSystem {
 public:
  StopAtThree() : LeafSystem("stopper") {
    DeclareDiscreteState(Vector::Zero(1));
    DeclarePeriodicDiscreteUpdate(0.1, 0.0, &StopAtThree::Update);
  }

 private:
  EventStatus Update(const Context& c, VectorRef next) const {
    next(0) = c.discrete_state()(0) + 1.0;
    return next(0) >= 3.0 ? EventStatus::ReachedTermination("three") : EventStatus::Succeeded();
  }
};

TEST(GuardedRun, TheMessagesHaveOneForm) {
  EXPECT_EQ(DivergedMessage(0.1234567, "loop/plant.x", 1.5e6, 1e6),
            "diverged at t = 0.123457 s: loop/plant.x = 1.5e+06 (guard: finite and |x| <= 1e+06)");
  EXPECT_EQ(DivergedMessage(2, "a.x3", std::numeric_limits<double>::quiet_NaN(), 10),
            "diverged at t = 2 s: a.x3 = nan (guard: finite and |x| <= 10)");
  EXPECT_EQ(SolverFailureMessage(0.5, "Simulator: boom"), "solver failure at t = 0.5 s: Simulator: boom");
}

TEST(GuardedRun, TheGuardStopsAtTheFirstStepBeyondTheLimitNamingTheState) {
  auto d = Growth();
  SimulatorConfig config;
  config.max_step = 0.01;
  Simulator sim(*d, config);
  GuardedRunOptions options;
  options.state_limit = 100.0;
  long monitored = 0;
  double last_monitored = 0.0;
  options.monitor = [&](const Context& c) {
    ++monitored;
    last_monitored = c.continuous_state()(0);
    return MonitorStatus::Continue();
  };
  const GuardedRunOutcome out = RunGuarded(sim, 10.0, options);
  EXPECT_EQ(out.ending, Ending::kDiverged);
  // e^t passes 100 at t = ln 100; the guard sees it at the end of that step
  // (steps of at most 0.01 s).
  EXPECT_GT(out.t_reached, std::log(100.0));
  EXPECT_LT(out.t_reached, std::log(100.0) + 0.01 + 1e-12);
  const double x = sim.get_context().continuous_state()(0);
  EXPECT_GT(x, 100.0);
  EXPECT_EQ(out.message, DivergedMessage(out.t_reached, "loop/plant.x", x, 100.0));
  // The caller's monitor saw the steps the guard let pass, and none beyond.
  EXPECT_GT(monitored, 400);  // ln 100 / 0.01
  EXPECT_LE(last_monitored, 100.0);
  EXPECT_TRUE(out.stopped_by.empty());
}

TEST(GuardedRun, WithoutAGuardOrBelowItTheRunCompletes) {
  auto d = Growth();
  Simulator sim(*d);
  const GuardedRunOutcome out = RunGuarded(sim, 2.0, {});  // no guard: e^2 is fine
  EXPECT_EQ(out.ending, Ending::kCompleted);
  EXPECT_EQ(out.message, "completed");
  EXPECT_EQ(out.t_reached, 2.0);
  EXPECT_NEAR(sim.get_context().continuous_state()(0), std::exp(2.0), 1e-4 * std::exp(2.0));  // rtol 1e-6, global
  GuardedRunOptions options;
  options.state_limit = 8.0;  // e^2 = 7.39
  Simulator again(*d);
  EXPECT_EQ(RunGuarded(again, 2.0, options).ending, Ending::kCompleted);
}

TEST(GuardedRun, ABlockThatEndsTheRunIsTerminatedNotDiverged) {
  DiagramBuilder b("d");
  b.AddSystem<StopAtThree>();
  auto d = b.Build();
  Simulator sim(*d);
  GuardedRunOptions options;
  options.state_limit = 1.0;  // the discrete state is not guarded
  const GuardedRunOutcome out = RunGuarded(sim, 1.0, options);
  EXPECT_EQ(out.ending, Ending::kTerminated);
  EXPECT_EQ(out.stopped_by, "d/stopper");
  EXPECT_EQ(out.t_reached, 0.2);
  EXPECT_EQ(out.message, "block 'd/stopper' reached termination at t = 0.2 (periodic discrete update): three");
}

TEST(GuardedRun, ACallersStopAndAThrowAreReportedAsSuch) {
  auto d = Growth();
  {
    Simulator sim(*d);
    GuardedRunOptions options;
    options.monitor = [](const Context& c) {
      return c.time() >= 0.5 ? MonitorStatus::Stop("enough for now") : MonitorStatus::Continue();
    };
    const GuardedRunOutcome out = RunGuarded(sim, 10.0, options);
    EXPECT_EQ(out.ending, Ending::kStopped);
    EXPECT_EQ(out.message, "enough for now");
    EXPECT_GE(out.t_reached, 0.5);
  }
  {
    // Too few steps allowed: AdvanceTo throws, the outcome says so.
    SimulatorConfig config;
    config.max_steps = 3;
    config.max_step = 0.01;
    Simulator sim(*d, config);
    const GuardedRunOutcome out = RunGuarded(sim, 10.0, {});
    EXPECT_EQ(out.ending, Ending::kFailed);
    EXPECT_EQ(out.t_reached, sim.get_context().time());
    EXPECT_THAT(out.message, StartsWith(SolverFailureMessage(out.t_reached, "")));
    EXPECT_THAT(out.message, HasSubstr("max_steps"));
  }
  Simulator sim(*d);
  GuardedRunOptions bad;
  bad.state_limit = -1.0;
  EXPECT_THROW(RunGuarded(sim, 1.0, bad), Error);
  bad.state_limit = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RunGuarded(sim, 1.0, bad), Error);
}

}  // namespace
}  // namespace blockwork::simtest
