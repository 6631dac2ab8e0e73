// Event handlers report an EventStatus: termination ends AdvanceTo at the
// event's time with a consistent context, failure throws naming the block.
#include "simulator/test_systems.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace blockwork::simtest {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

// A counter x := x + 1 at t = 0, 0.1, 0.2, ...; its update reports `status`
// once x + 1 reaches `at`, and succeeds before.
class Counter : public LeafSystem {
 public:
  Counter(EventStatus status, double at) : LeafSystem("counter"), status_(std::move(status)), at_(at) {
    DeclareDiscreteState(Vector::Zero(1));
    DeclarePeriodicDiscreteUpdate(0.1, 0.0, &Counter::Update);
  }

 private:
  EventStatus Update(const Context& c, VectorRef next) const {
    next(0) = c.discrete_state()(0) + 1.0;
    return next(0) >= at_ ? status_ : EventStatus::Succeeded();
  }
  EventStatus status_;
  double at_;
};

// ẋ = -x, x(0) = 1, and a publish with period 0.25 that reports `status` at its n-th run.
class DecayWithPublish : public LeafSystem {
 public:
  DecayWithPublish(EventStatus status, int n, bool per_step = false)
      : LeafSystem("decay"), status_(std::move(status)), n_(n) {
    DeclareContinuousState(Vector::Ones(1));
    runs_ = DeclareAbstractState(0);
    auto publish = [this](Context& c) {
      int& runs = c.get_mutable_abstract_state<int>(runs_);
      return ++runs == n_ ? status_ : EventStatus::DidNothing();
    };
    if (per_step) DeclarePerStepPublish(publish);
    else DeclarePeriodicPublish(0.25, 0.0, publish);
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override { xdot = -c.continuous_state(); }
  EventStatus status_;
  int n_;
  AbstractStateIndex runs_;
};

template <class S, class... Args>
std::unique_ptr<Diagram> Alone(Args&&... args) {
  DiagramBuilder b("d");
  b.AddSystem<S>(std::forward<Args>(args)...);
  return b.Build();
}

TEST(EventStatus, SeverityOrderAndText) {
  EXPECT_LT(EventStatus::DidNothing().severity(), EventStatus::Succeeded().severity());
  EXPECT_LT(EventStatus::Succeeded().severity(), EventStatus::ReachedTermination("x").severity());
  EXPECT_LT(EventStatus::ReachedTermination("x").severity(), EventStatus::Failed("y").severity());
  EXPECT_EQ(EventStatus::Failed("why").message(), "why");
  EXPECT_STREQ(to_string(EventStatus::Severity::kReachedTermination), "reached termination");
}

TEST(EventStatus, AFailedUpdateThrowsNamingTheBlockAndDoesNotCommit) {
  auto d = Alone<Counter>(EventStatus::Failed("counter overflow"), 3.0);
  Simulator sim(*d);
  EXPECT_EQ(ErrorOf([&] { sim.AdvanceTo(1.0); }),
            "Simulator: periodic discrete update of block 'd/counter' failed at t = 0.2: counter overflow");
  EXPECT_EQ(sim.get_context().discrete_state()(0), 2.0);  // the failing update was not committed
  EXPECT_EQ(sim.stats().discrete_updates, 3);               // statistics are up to date
}

TEST(EventStatus, ATerminatingUpdateEndsTheRunAtItsSample) {
  auto d = Alone<Counter>(EventStatus::ReachedTermination("enough"), 4.0);
  Simulator sim(*d);
  const SimulationResult r = sim.AdvanceTo(1.0);
  EXPECT_EQ(r.reason, SimulationResult::Reason::kReachedTermination);
  EXPECT_TRUE(r.stopped_early);
  EXPECT_EQ(r.t_final, 0.30000000000000004);  // 3 * 0.1, the 4th sample
  EXPECT_EQ(r.stopped_by, "d/counter");
  EXPECT_EQ(r.stop_reason,
            "block 'd/counter' reached termination at t = 0.3 (periodic discrete update): enough");
  EXPECT_EQ(sim.get_context().discrete_state()(0), 4.0);  // the events of the instant were finished
  EXPECT_EQ(sim.get_context().time(), r.t_final);
  // Going on runs the remaining samples.
  const SimulationResult more = sim.AdvanceTo(0.55);
  EXPECT_EQ(more.reason, SimulationResult::Reason::kReachedTermination);  // it reports again at x = 5
  EXPECT_EQ(sim.get_context().discrete_state()(0), 5.0);
}

TEST(EventStatus, APublishInsideAStepEndsTheRunAtThePublishTime) {
  auto d = Alone<DecayWithPublish>(EventStatus::ReachedTermination("seen enough"), 3);  // t = 0, 0.25, 0.5
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*d, config);
  const SimulationResult r = sim.AdvanceTo(5.0);
  EXPECT_EQ(r.reason, SimulationResult::Reason::kReachedTermination);
  EXPECT_EQ(r.t_final, 0.5);
  EXPECT_EQ(sim.get_context().time(), 0.5);
  EXPECT_NEAR(sim.get_context().continuous_state()(0), std::exp(-0.5), 1e-9);  // the state at 0.5
  EXPECT_THAT(r.stop_reason, HasSubstr("(periodic publish): seen enough"));
  // The integrator restarts from the context on the next call.
  sim.AdvanceTo(1.0);
  EXPECT_NEAR(sim.get_context().continuous_state()(0), std::exp(-1.0), 1e-9);
}

TEST(EventStatus, APerStepPublishEndsTheRunAfterItsStep) {
  auto d = Alone<DecayWithPublish>(EventStatus::ReachedTermination("step 4"), 5, true);  // Initialize runs it once
  Simulator sim(*d);
  const SimulationResult r = sim.AdvanceTo(5.0);
  EXPECT_EQ(r.reason, SimulationResult::Reason::kReachedTermination);
  EXPECT_EQ(sim.stats().steps, 4);
  EXPECT_GT(r.t_final, 0.0);
  EXPECT_LT(r.t_final, 5.0);
}

TEST(EventStatus, AFailingWitnessHandlerThrows) {
  class Watch : public LeafSystem {
   public:
    Watch() : LeafSystem("watch") {
      DeclareContinuousState(Vector::Zero(1));
      DeclareWitnessFunction("half", CrossingDirection::kRising, [](const Context& c) { return c.time() - 0.5; },
                             [](Context&) { return EventStatus::Failed("no recovery"); });
    }

   private:
    void DoCalcTimeDerivatives(const Context&, VectorRef xdot) const override { xdot(0) = 1.0; }
  };
  auto d = Alone<Watch>();
  Simulator sim(*d);
  EXPECT_THAT(ErrorOf([&] { sim.AdvanceTo(1.0); }),
              HasSubstr("Simulator: witness handler of block 'd/watch' failed at t = 0.5"));
}

TEST(EventStatus, AFailingInitializationEventThrowsFromTheFirstAdvance) {
  class BadStart : public LeafSystem {
   public:
    BadStart() : LeafSystem("bad_start") {
      DeclareInitializationEvent([](Context&) { return EventStatus::Failed("no initial guess"); });
    }
  };
  auto d = Alone<BadStart>();
  Simulator sim(*d);
  EXPECT_EQ(ErrorOf([&] { sim.AdvanceTo(1.0); }),
            "Simulator: initialization event of block 'd/bad_start' failed at t = 0: no initial guess");
}

TEST(EventStatus, AnEmptyHandlerIsRefusedAtDeclaration) {
  class Empty : public LeafSystem {
   public:
    Empty() : LeafSystem("empty") {
      DeclareDiscreteState(Vector::Zero(1));
      DeclarePeriodicDiscreteUpdate(0.1, 0.0, DiscreteUpdateFn());
    }
  };
  EXPECT_EQ(ErrorOf([] { Empty e; }), "DeclarePeriodicDiscreteUpdate: system 'empty': the update is empty");
}

}  // namespace
}  // namespace blockwork::simtest
