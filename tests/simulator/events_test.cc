// Hybrid semantics: periodic discrete updates, witness functions, time
// breakpoints, initialization events, publishes and the monitor.
#include "simulator/test_systems.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace blockwork::simtest {
namespace {

TEST(SimulatorEvents, DiscreteSystemMatchesDifferenceEquationExactly) {
  const double a = 0.9, b = 0.37, x0 = 1.0, h = 0.1;
  auto rec = WithRecorder(std::make_unique<DiscreteAffine>("affine", a, b, x0, h), h);
  Simulator sim(*rec.diagram);
  sim.AdvanceTo(2.0);
  const auto& t = rec.recorder->times();
  const auto& v = rec.recorder->values();
  ASSERT_EQ(t.size(), 21u);  // samples at 0, 0.1, ..., 2.0
  // The update at t_k runs before the publish at t_k: the value seen at t_k
  // is x[k+1] of x[k+1] = a x[k] + b, x[0] = x0 (the update at t = 0 included).
  double x = x0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    x = a * x + b;
    EXPECT_EQ(t[k], static_cast<double>(k) * h);  // multiplied, not accumulated
    EXPECT_EQ(v[k][0], x) << "k = " << k;
  }
  EXPECT_EQ(sim.stats().discrete_updates, 21);
  EXPECT_EQ(sim.stats().steps, 0);  // no continuous state: no integrator
}

TEST(SimulatorEvents, PeriodicUpdateAtTimeZeroAndAtOffsets) {
  DiagramBuilder builder("counters");
  auto* at_zero = builder.AddSystem<DiscreteAffine>("at_zero", 1.0, 1.0, 0.0, 0.1);
  auto* offset = builder.AddSystem<DiscreteAffine>("offset", 1.0, 1.0, 0.0, 0.25, 0.1);
  auto diagram = builder.Build();
  Simulator sim(*diagram);
  sim.Initialize();
  const Context& c = sim.get_context();
  EXPECT_EQ(c.GetSubsystemContext(*at_zero).discrete_state()[0], 1.0);  // the update at t = 0 ran
  EXPECT_EQ(c.GetSubsystemContext(*offset).discrete_state()[0], 0.0);   // first at t = 0.1
  sim.AdvanceTo(1.0);
  EXPECT_EQ(c.GetSubsystemContext(*at_zero).discrete_state()[0], 11.0);  // 0, 0.1, ..., 1.0
  EXPECT_EQ(c.GetSubsystemContext(*offset).discrete_state()[0], 4.0);    // 0.1, 0.35, 0.6, 0.85
  EXPECT_EQ(c.time(), 1.0);
}

TEST(SimulatorEvents, SimultaneousUpdatesReadTheSamePreUpdateContext) {
  DiagramBuilder builder("chain");
  auto* counter = builder.AddSystem<DiscreteAffine>("counter", 1.0, 1.0, 0.0, 0.1);
  auto* sampler = builder.AddSystem<TestSampler>("sampler", 0.1);
  builder.Connect(counter->get_output_port(), sampler->get_input_port());
  auto diagram = builder.Build();
  Simulator sim(*diagram);
  for (int k = 1; k <= 5; ++k) {
    sim.AdvanceTo(0.1 * k);
    const Context& c = sim.get_context();
    // The sampler saw the counter's value from before the same instant's update.
    EXPECT_EQ(c.GetSubsystemContext(*counter).discrete_state()[0], k + 1.0);
    EXPECT_EQ(c.GetSubsystemContext(*sampler).discrete_state()[0], k + 0.0);
  }
}

TEST(SimulatorEvents, SampledContinuousSignalAndIntegratorRestarts) {
  // A sampler reading a continuous decay samples exp(-t_k) at the exact times.
  DiagramBuilder builder("sampled");
  auto* ode = builder.AddSystem<LinearOde>("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  auto* sampler = builder.AddSystem<TestSampler>("sampler", 0.25);
  builder.Connect(ode->get_output_port(), sampler->get_input_port());
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*diagram, config);
  sim.AdvanceTo(1.0);
  EXPECT_NEAR(sim.get_context().GetSubsystemContext(*sampler).discrete_state()[0], std::exp(-1.0), 1e-9);
  EXPECT_EQ(sim.stats().discrete_updates, 5);   // 0, 0.25, 0.5, 0.75, 1.0
  EXPECT_EQ(sim.stats().reinitializations, 3);  // after 0.25, 0.5, 0.75 (lazily, before the next step)
  EXPECT_EQ(sim.stats().events(), 5);
}

TEST(SimulatorEvents, BouncingBallImpactTimesMatchAnalytic) {
  const double h0 = 1.0, g = 9.81, e = 0.8;
  for (IntegratorKind kind : kAllIntegrators) {
    BouncingBall ball(h0, g, e);
    SimulatorConfig config;
    config.integrator = kind;
    config.rtol = 1e-11;
    config.atol = 1e-12;
    Simulator sim(ball, config);
    // Impacts: t1 = sqrt(2 h0 / g); each flight after impact k lasts 2 e^k v1 / g.
    const double t1 = std::sqrt(2 * h0 / g), v1 = g * t1;
    std::vector<double> expected{t1};
    for (int k = 1; k < 6; ++k) expected.push_back(expected.back() + 2 * std::pow(e, k) * v1 / g);
    sim.AdvanceTo(expected.back() + 0.1);
    ASSERT_EQ(ball.impacts().size(), expected.size()) << to_string(kind);
    for (std::size_t k = 0; k < expected.size(); ++k)
      EXPECT_NEAR(ball.impacts()[k], expected[k], 1e-8) << to_string(kind) << " impact " << k;
    EXPECT_EQ(sim.stats().witness_events, 6);
    // Energy after impact k is e^(2k) of the initial one.
    const auto x = sim.get_context().continuous_state();
    const double energy = 0.5 * x[1] * x[1] + g * x[0];
    EXPECT_NEAR(energy, g * h0 * std::pow(e, 12), 1e-7) << to_string(kind);
  }
}

// The Zeno ball of docs/simulator.md ("Zeno guard"): h0 = 1 m, e = 0.5.
// Impact k (0-based) at t_k = t* - 2 t0 e^(k+1) / (1 - e), t0 = sqrt(2 h0 / g),
// accumulating at t* = t0 (1 + e) / (1 - e) = 1.35457 s; impact k comes
// d_k = t_k - t_(k-1) = 2 t0 e^k after the one before.
struct ZenoBall {
  static constexpr double h0 = 1.0, g = 9.81, e = 0.5;
  static double t0() { return std::sqrt(2 * h0 / g); }
  static double t_star() { return t0() * (1 + e) / (1 - e); }
  static double impact(int k) { return t_star() - 2 * t0() * std::pow(e, k + 1) / (1 - e); }
};

// The settings of the Zeno tests: rtol 1e-10, atol as given.
SimulatorConfig ZenoConfig(IntegratorKind kind, double atol) {
  SimulatorConfig config;
  config.integrator = kind;
  config.rtol = 1e-10;
  config.atol = atol;
  return config;
}

// The number after `key` in `message` (e.g. "up to t = 1.35457046815").
double NumberAfter(const std::string& message, const std::string& key) {
  const auto pos = message.find(key);
  if (pos == std::string::npos) return std::nan("");
  return std::stod(message.substr(pos + key.size()));
}

TEST(SimulatorEvents, ZenoBallPastTheAccumulationTimeThrowsNamingWitnessAndBlock) {
  // Without the guard this run locates 25 impacts (BDF), the last two 4.9e-11 s
  // apart, and the ball then falls through the floor without an error.
  for (IntegratorKind kind : kAllIntegrators) {
    BouncingBall ball(ZenoBall::h0, ZenoBall::g, ZenoBall::e);
    Simulator sim(ball, ZenoConfig(kind, 1e-14));
    const std::string message = test::ErrorOf([&] { sim.AdvanceTo(ZenoBall::t_star() + 0.5); });
    ASSERT_THAT(message, testing::HasSubstr("Simulator: witness 'ground' of block 'ball' fired 3 times within "))
        << to_string(kind);
    EXPECT_THAT(message, testing::HasSubstr("the events accumulate (Zeno behaviour)")) << to_string(kind);
    EXPECT_THAT(message, testing::HasSubstr("SimulatorConfig.zeno_relative_interval = 1e-06")) << to_string(kind);
    EXPECT_THAT(message, testing::HasSubstr("crossing 22 of this witness since t = 0")) << to_string(kind);
    // tau = 1e-6 * t = 1.35e-6 s: d_19 = 1.7e-6 s is above it, d_20 = 8.6e-7 s and
    // d_21 = 4.3e-7 s below, so the guard stops at the crossing of impact 21
    // (the 22nd), 4.3e-7 s before t*, before its handler runs.
    const double t_reported = NumberAfter(message, "up to t = ");
    EXPECT_NEAR(t_reported, ZenoBall::impact(21), 5e-8) << to_string(kind) << ": " << message;
    EXPECT_LT(t_reported, ZenoBall::t_star()) << to_string(kind);
    EXPECT_GT(t_reported, ZenoBall::t_star() - 1e-6) << to_string(kind);
    EXPECT_NEAR(sim.get_context().time(), t_reported, 1e-10) << to_string(kind);  // the context is at the crossing
    ASSERT_EQ(ball.impacts().size(), 21u) << to_string(kind);             // its handler did not run
    EXPECT_EQ(sim.stats().witness_events, 21) << to_string(kind);
    EXPECT_GT(sim.get_context().continuous_state()[0], -1e-12) << to_string(kind);  // not below the floor
    // The intervals the message quotes are d_20 and d_21.
    EXPECT_NEAR(NumberAfter(message, "(intervals "), 2 * ZenoBall::t0() * std::pow(ZenoBall::e, 20), 2e-8)
        << to_string(kind);
  }
}

TEST(SimulatorEvents, ZenoBallBeforeTheAccumulationMatchesAnalyticImpacts) {
  // The same ball to 1 ms before t*: impacts 0..9 (t* - t_9 = 1.8e-3 s,
  // t* - t_10 = 8.8e-4 s), all located, the guard silent.
  for (IntegratorKind kind : kAllIntegrators) {
    BouncingBall ball(ZenoBall::h0, ZenoBall::g, ZenoBall::e);
    Simulator sim(ball, ZenoConfig(kind, 1e-14));
    sim.AdvanceTo(ZenoBall::t_star() - 1e-3);
    ASSERT_EQ(ball.impacts().size(), 10u) << to_string(kind);
    for (int k = 0; k < 10; ++k)
      EXPECT_NEAR(ball.impacts()[k], ZenoBall::impact(k), 1e-8) << to_string(kind) << " impact " << k;
    EXPECT_EQ(sim.stats().witness_events, 10) << to_string(kind);
  }
}

TEST(SimulatorEvents, ZenoGuardDisabledLetsTheBallFallThroughSilently) {
  // The behaviour before the guard, kept behind the switches: no error, and
  // the ball ends 1.2 m below the floor.
  BouncingBall ball(ZenoBall::h0, ZenoBall::g, ZenoBall::e);
  SimulatorConfig config = ZenoConfig(IntegratorKind::kCvodeBdf, 1e-14);
  config.zeno_relative_interval = 0;
  config.check_crossing_direction = false;
  Simulator sim(ball, config);
  EXPECT_NO_THROW(sim.AdvanceTo(ZenoBall::t_star() + 0.5));
  EXPECT_GT(ball.impacts().size(), 21u);
  EXPECT_LT(sim.get_context().continuous_state()[0], -1.0);
}

TEST(SimulatorEvents, ZenoFalseCrossingAgainstTheWitnessDirectionThrows) {
  // At the default atol 1e-8 CVODE resolves h only to ~1e-8 m: 14 impacts
  // later the bounces are lower than that, and it reports a "falling"
  // crossing while the ball rises, 1e-8 s after the last impact (previous
  // interval 6.4e-5 s: no accumulation of short intervals to see). The
  // handler would turn the ball downwards below the floor.
  for (IntegratorKind kind : {IntegratorKind::kCvodeBdf, IntegratorKind::kCvodeAdams}) {
    BouncingBall ball(ZenoBall::h0, ZenoBall::g, ZenoBall::e);
    Simulator sim(ball, ZenoConfig(kind, SimulatorConfig{}.atol));  // the default atol
    const std::string message = test::ErrorOf([&] { sim.AdvanceTo(ZenoBall::t_star() + 0.5); });
    ASSERT_THAT(message, testing::HasSubstr("Simulator: witness 'ground' of block 'ball' reported a falling crossing "
                                            "at t = "))
        << to_string(kind);
    EXPECT_THAT(message, testing::HasSubstr("but its guard is rising there (rate ")) << to_string(kind);
    EXPECT_THAT(message, testing::HasSubstr("Zeno behaviour")) << to_string(kind);
    const double t_reported = NumberAfter(message, "crossing at t = ");
    EXPECT_LT(t_reported, ZenoBall::t_star()) << to_string(kind);
    EXPECT_GT(t_reported, ZenoBall::t_star() - 1e-3) << to_string(kind);
    // The rate is the ball's (upward) speed there: positive, and far below
    // the 4.4 m/s of the first impact.
    const double rate = NumberAfter(message, "(rate ");
    EXPECT_GT(rate, 0) << to_string(kind);
    EXPECT_LT(rate, 1e-3) << to_string(kind);
    EXPECT_NEAR(sim.get_context().time(), t_reported, 1e-10) << to_string(kind);
    EXPECT_GT(sim.get_context().continuous_state()[1], 0) << to_string(kind);  // rising, handler not run
  }
}

TEST(SimulatorEvents, ZenoGuardSettingIsValidated) {
  BouncingBall ball(1.0, 9.81, 0.5);
  for (double bad : {-1e-6, 1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    SimulatorConfig config;
    config.zeno_relative_interval = bad;
    EXPECT_THAT(test::ErrorOf([&] { Simulator sim(ball, config); }),
                testing::AllOf(testing::HasSubstr("SimulatorConfig.zeno_relative_interval = "),
                               testing::HasSubstr(" is invalid: must be 0 (no Zeno guard) or in (0, 1) (a fraction of "
                                                  "the simulated time)")))
        << bad;
  }
  SimulatorConfig config;
  config.zeno_relative_interval = -1e-6;
  EXPECT_EQ(test::ErrorOf([&] { Simulator sim(ball, config); }),
            "SimulatorConfig.zeno_relative_interval = -1e-06 is invalid: must be 0 (no Zeno guard) or in (0, 1) (a "
            "fraction of the simulated time)");
}

// A sawtooth: x' = rate, and witness "wrap" resets x to 0 at x = 1, so it
// fires every 1 / rate s. From crossing `speed_up_after` on, each crossing
// multiplies the rate by `growth`: the crossings then accumulate
// geometrically (intervals shrinking by 1 / growth).
class Sawtooth : public LeafSystem {
 public:
  Sawtooth(double rate, long speed_up_after, double growth = 2.0)
      : LeafSystem("saw"), speed_up_after_(speed_up_after), growth_(growth) {
    DeclareContinuousState(Vector::Zero(1));
    DeclareDiscreteState((Vector(2) << rate, 0.0).finished());  // rate, crossings so far
    DeclareWitnessFunction(
        "wrap", CrossingDirection::kRising, [](const Context& c) { return c.continuous_state()[0] - 1.0; },
        [this](Context& c) {
          auto xd = c.get_mutable_discrete_state();
          xd[1] += 1.0;
          if (xd[1] >= static_cast<double>(speed_up_after_)) xd[0] *= growth_;
          c.get_mutable_continuous_state()[0] = 0.0;
        });
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override { xdot[0] = c.discrete_state()[0]; }
  long speed_up_after_;
  double growth_;
};

TEST(SimulatorEvents, ZenoGuardLetsASteadyRateWitnessFireIndefinitely) {
  // 5,000 crossings 1 ms apart at zeno_relative_interval = 4e-4: from
  // t = 2.5 s on, 1 ms is below 4e-4 t, but the witness has 2,000 crossings
  // behind it and its last intervals are its mean: steady, not accumulating.
  Sawtooth saw(1000.0, std::numeric_limits<long>::max());
  SimulatorConfig config;
  config.zeno_relative_interval = 4e-4;
  Simulator sim(saw, config);
  EXPECT_EQ(test::ErrorOf([&] { sim.AdvanceTo(5.0005); }), "(no error)");
  EXPECT_EQ(sim.stats().witness_events, 5000);
  EXPECT_EQ(sim.get_context().discrete_state()[1], 5000.0);
}

TEST(SimulatorEvents, ZenoGuardLetsAPwmWithADutyCycleFireIndefinitely) {
  // A comparator on sin(2 pi 1000 t) at level 0.5 (kBoth): crossings
  // alternate 1/3 ms and 2/3 ms apart. Each interval alone is below the
  // window's mean half the time; the pair always sums to one period, twice
  // the mean interval, so the witness counts as steady. 5,000 crossings at
  // zeno_relative_interval = 4e-4 (the rule alone throws at t = 1.667 s,
  // when both intervals are below 4e-4 t).
  class Pwm : public LeafSystem {
   public:
    Pwm() : LeafSystem("pwm") {
      DeclareDiscreteState(Vector::Zero(1));
      DeclareWitnessFunction(
          "comparator", CrossingDirection::kBoth,
          [](const Context& c) { return std::sin(2.0 * 3.14159265358979323846 * 1000.0 * c.time()) - 0.5; },
          [](Context& c) { c.get_mutable_discrete_state()[0] += 1; });
    }
  } pwm;
  SimulatorConfig config;
  config.zeno_relative_interval = 4e-4;
  config.max_step = 1e-4;  // the stepper must not step over a period
  Simulator sim(pwm, config);
  EXPECT_EQ(test::ErrorOf([&] { sim.AdvanceTo(2.5); }), "(no error)");
  EXPECT_EQ(sim.get_context().discrete_state()[0], 5000.0);
}

TEST(SimulatorEvents, ZenoGuardCatchesAnAccumulationAfterThousandsOfSteadyCrossings) {
  // 3,000 crossings 1 ms apart, then the k-th next one d / 2^k after the one
  // before (d = 1 ms). tau = 1e-6 t = 3.0e-6 s: d / 2^9 = 1.95e-6 s is the
  // first interval below it, d / 2^10 the second, so the guard stops at
  // crossing 3,010, as without the steady-rate exception: those two
  // intervals are far below the window's mean (~1 ms).
  Sawtooth saw(1000.0, 3000);
  Simulator sim(saw, SimulatorConfig{});
  const std::string message = test::ErrorOf([&] { sim.AdvanceTo(4.0); });
  EXPECT_THAT(message, testing::HasSubstr("Simulator: witness 'wrap' of block 'saw' fired 3 times within "));
  EXPECT_THAT(message, testing::HasSubstr("crossing 3010 of this witness since t = 0"));
  EXPECT_THAT(message, testing::HasSubstr("times the 3 s simulated = 3e-06 s"));
  const double t_reported = NumberAfter(message, "up to t = ");
  EXPECT_NEAR(t_reported, 3.0 + 1e-3 * (1.0 - std::pow(0.5, 10)), 1e-9);
  EXPECT_EQ(sim.stats().witness_events, 3009);  // the 3,010th handler did not run
}

TEST(SimulatorEvents, ZenoGuardCatchesASlowAccumulationOfThousandsOfCrossings) {
  // Intervals 1 ms, then each 0.998 of the one before: they accumulate at
  // t* = 1 ms / 0.002 = 0.5 s and fall below 1e-6 t only at crossing 3,799
  // (computed with the guard's rule). With 2,000 crossings behind it the
  // witness is not steady: the window's mean interval is 3 to 13 times the
  // latest one. (Measured against the span of a window of recent crossings
  // instead of t - t0, this accumulation would never count as short.)
  Sawtooth saw(1000.0, 0, 1.0 / 0.998);
  Simulator sim(saw, SimulatorConfig{});
  const std::string message = test::ErrorOf([&] { sim.AdvanceTo(1.0); });
  EXPECT_THAT(message, testing::HasSubstr("Simulator: witness 'wrap' of block 'saw' fired 3 times within "));
  const double crossing = NumberAfter(message, "; crossing ");
  EXPECT_NEAR(crossing, 3799, 2) << message;
  EXPECT_LT(NumberAfter(message, "up to t = "), 0.5);
}

TEST(SimulatorEvents, WitnessOnTimeWithoutContinuousState) {
  // Discrete-only diagram with a time witness: a dummy state carries the
  // root finding.
  class Alarm : public LeafSystem {
   public:
    Alarm() : LeafSystem("alarm") {
      DeclareDiscreteState(Vector::Zero(2));
      DeclareVectorOutputPort("y", 2, Feedthrough::None(),
                              [](const Context& c, VectorRef y) { y = c.discrete_state(); });
      DeclareWitnessFunction(
          "t_alarm", CrossingDirection::kRising, [](const Context& c) { return c.time() - 0.625; },
          [](Context& c) {
            c.get_mutable_discrete_state()[0] += 1;
            c.get_mutable_discrete_state()[1] = c.time();
          });
    }
  } alarm;
  Simulator sim(alarm);
  sim.AdvanceTo(2.0);
  EXPECT_EQ(sim.get_context().discrete_state()[0], 1.0);
  EXPECT_NEAR(sim.get_context().discrete_state()[1], 0.625, 1e-12);
}

TEST(SimulatorEvents, WitnessAtAnUpdateTimeRunsBeforeTheUpdate) {
  // Witness g = t - 0.5 and a periodic update (period 0.25) at the same
  // instant: the handler (a := 1) runs first, the update (b := a) sees it.
  class Both : public LeafSystem {
   public:
    Both() : LeafSystem("both") {
      DeclareDiscreteState(Vector::Zero(3));
      DeclareVectorOutputPort("y", 3, Feedthrough::None(),
                              [](const Context& c, VectorRef y) { y = c.discrete_state(); });
      DeclareWitnessFunction(
          "half", CrossingDirection::kRising, [](const Context& c) { return c.time() - 0.5; },
          [](Context& c) {
            c.get_mutable_discrete_state()[0] = 1;
            c.get_mutable_discrete_state()[2] = c.time();
          });
      DeclarePeriodicDiscreteUpdate(0.25, 0.0,
                                    [](const Context& c, VectorRef next) { next[1] = c.discrete_state()[0]; });
    }
  } both;
  for (IntegratorKind kind : kAllIntegrators) {
    SimulatorConfig config;
    config.integrator = kind;
    Simulator sim(both, config);
    sim.AdvanceTo(0.25);
    EXPECT_EQ(sim.get_context().discrete_state()[1], 0.0);
    sim.AdvanceTo(0.5);
    const auto x = sim.get_context().discrete_state();
    EXPECT_EQ(x[0], 1.0) << to_string(kind);
    EXPECT_EQ(x[1], 1.0) << to_string(kind);  // the update at 0.5 saw the handler's a = 1
    EXPECT_DOUBLE_EQ(x[2], 0.5) << to_string(kind);
    EXPECT_EQ(sim.stats().witness_events, 1);
    EXPECT_EQ(sim.stats().discrete_updates, 3);  // 0, 0.25, 0.5
  }
}

TEST(SimulatorEvents, TimeBreakpointIsHitExactly) {
  // y = max(0, t - 0.3) integrated: x(1) = 0.7^2 / 2.
  DiagramBuilder builder("kink");
  auto* src = builder.AddSystem<TimeSource>(
      "ramp", [](double t) { return std::max(0.0, t - 0.3); }, std::vector<double>{0.3});
  auto* integ = builder.AddSystem<TestIntegrator>("integ", 1);
  auto* rec = builder.AddSystem<Recorder>("steps", 1, 0.0);
  builder.Connect(src->get_output_port(), integ->get_input_port());
  builder.Connect(integ->get_output_port(), rec->get_input_port());
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*diagram, config);
  sim.AdvanceTo(1.0);
  const auto& t = rec->times();
  EXPECT_EQ(std::count(t.begin(), t.end(), 0.3), 1);  // a step ended exactly at the kink
  EXPECT_EQ(sim.stats().breakpoints, 1);
  EXPECT_EQ(sim.stats().reinitializations, 1);
  EXPECT_NEAR(sim.get_context().GetSubsystemContext(*integ).continuous_state()[0], 0.245, 1e-9);
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]);
}

TEST(SimulatorEvents, InitializationEventSetsStateFromInput) {
  DiagramBuilder builder("init");
  auto* src = builder.AddSystem<TimeSource>("level", [](double) { return 3.5; });
  auto* lag = builder.AddSystem<LagStartingOnInput>("lag", 0.1);
  builder.Connect(src->get_output_port(), lag->get_input_port());
  auto diagram = builder.Build();
  Simulator sim(*diagram);
  sim.Initialize();
  EXPECT_EQ(sim.get_context().GetSubsystemContext(*lag).continuous_state()[0], 3.5);
  sim.AdvanceTo(1.0);  // at rest on its input: stays there
  EXPECT_NEAR(sim.get_context().GetSubsystemContext(*lag).continuous_state()[0], 3.5, 1e-12);
}

TEST(SimulatorEvents, InitializationRunsUpstreamFirst) {
  // Two lags in series, declared downstream first: the downstream lag must
  // start on the upstream lag's initialized value, not on its default 0.
  DiagramBuilder builder("init_chain");
  auto* second = builder.AddSystem<LagStartingOnInput>("second", 0.1);
  auto* first = builder.AddSystem<LagStartingOnInput>("first", 0.1);
  auto* src = builder.AddSystem<TimeSource>("level", [](double) { return -2.0; });
  builder.Connect(src->get_output_port(), first->get_input_port());
  builder.Connect(first->get_output_port(), second->get_input_port());
  auto diagram = builder.Build();
  Simulator sim(*diagram);
  sim.Initialize();
  EXPECT_EQ(sim.get_context().GetSubsystemContext(*first).continuous_state()[0], -2.0);
  EXPECT_EQ(sim.get_context().GetSubsystemContext(*second).continuous_state()[0], -2.0);
}

TEST(SimulatorEvents, MonitorStopsEarlyWithReasonAndState) {
  LinearOde ode("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  SimulatorConfig config;
  config.rtol = 1e-9;
  config.atol = 1e-12;
  Simulator sim(ode, config);
  int calls = 0;
  sim.set_monitor([&](const Context& c) {
    ++calls;
    if (c.continuous_state()[0] < 0.5) return MonitorStatus::Stop("x fell below 0.5");
    return MonitorStatus::Continue();
  });
  const SimulationResult r = sim.AdvanceTo(10.0);
  EXPECT_TRUE(r.stopped_early);
  EXPECT_EQ(r.stop_reason, "x fell below 0.5");
  EXPECT_EQ(sim.get_context().time(), r.t_final);
  EXPECT_GT(r.t_final, std::log(2.0));  // stopped on the first step past x = 0.5
  EXPECT_LT(r.t_final, 2.0);
  EXPECT_NEAR(sim.get_context().continuous_state()[0], std::exp(-r.t_final), 1e-8);
  EXPECT_EQ(calls, sim.stats().steps);  // once after every step
  // Without a stop the run reaches the end and says so.
  sim.set_monitor(nullptr);
  const SimulationResult r2 = sim.AdvanceTo(3.0);
  EXPECT_FALSE(r2.stopped_early);
  EXPECT_TRUE(r2.stop_reason.empty());
  EXPECT_EQ(r2.t_final, 3.0);
  EXPECT_NEAR(sim.get_context().continuous_state()[0], std::exp(-3.0), 1e-8);
}

TEST(SimulatorEvents, PeriodicPublishUsesDenseOutputWithoutForcingSteps) {
  auto rec = WithRecorder(
      std::make_unique<LinearOde>("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1)), 0.01);
  SimulatorConfig config;
  config.rtol = 1e-8;
  config.atol = 1e-10;
  Simulator sim(*rec.diagram, config);
  sim.AdvanceTo(5.0);
  const auto& t = rec.recorder->times();
  ASSERT_EQ(t.size(), 501u);
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(t[k], static_cast<double>(k) * 0.01);
    EXPECT_NEAR(rec.recorder->values()[k][0], std::exp(-t[k]), 1e-7);
  }
  EXPECT_LT(sim.stats().steps, 250);  // far fewer steps than publishes
  EXPECT_EQ(sim.stats().reinitializations, 0);
  EXPECT_EQ(sim.stats().events(), 0);  // publishes are not events
}

TEST(SimulatorEvents, AdvanceToContinuesAndPicksUpStateChanges) {
  LinearOde ode("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(ode, config);
  for (int k = 1; k <= 4; ++k) {
    const SimulationResult r = sim.AdvanceTo(0.25 * k);
    EXPECT_EQ(r.t_final, 0.25 * k);
    EXPECT_EQ(sim.get_context().time(), 0.25 * k);
  }
  EXPECT_NEAR(sim.get_context().continuous_state()[0], std::exp(-1.0), 1e-9);
  EXPECT_EQ(sim.stats().reinitializations, 0);  // plain continuation, no restart
  // A state change between calls restarts the integrator from the new state.
  sim.get_mutable_context().get_mutable_continuous_state()[0] = 2.0;
  sim.AdvanceTo(2.0);
  EXPECT_NEAR(sim.get_context().continuous_state()[0], 2.0 * std::exp(-1.0), 1e-9);
  EXPECT_EQ(sim.stats().reinitializations, 1);
}

}  // namespace
}  // namespace blockwork::simtest
