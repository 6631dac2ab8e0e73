// Misuse and extreme input the simulator must answer with a named error in
// well under a second, never a hang or a silent wrong answer: periodic
// events too fine for the time resolution or the interval, a non-finite
// time, out-of-range enums, a sample at the final time that rounds just
// above it, and parameters changed between AdvanceTo calls.
#include "simulator/test_systems.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace blockwork::simtest {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

// A stateless diagram with one periodic counter x := x + 1.
std::unique_ptr<Diagram> Ticker(double period, double offset = 0.0) {
  DiagramBuilder b("d");
  b.AddSystem<DiscreteAffine>("tick", 1.0, 1.0, 0.0, period, offset);
  return b.Build();
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

TEST(SimulatorMisuse, APeriodBelowTheTimeResolutionIsAnErrorNotAHang) {
  auto d = Ticker(1e-17, 1.0);  // at t = 1, t + 1e-17 == t
  SimulatorConfig config;
  config.max_events = 1000000000000000000;  // past the firings check, to the resolution check
  Simulator sim(*d, config);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(ErrorOf([&] { sim.AdvanceTo(2.0); }),
              HasSubstr("Simulator: the periodic discrete update of block 'd/tick' (period 1e-17, offset 1) cannot "
                        "advance past t = 1: its next sample time rounds to t itself; the period is below the time "
                        "resolution there (2.22e-16)"));
  EXPECT_LT(Seconds(start), 1.0);
}

TEST(SimulatorMisuse, APeriodThatWouldNeedMoreThanMaxEventsFiringsIsAnErrorAtTheStart) {
  auto d = Ticker(1e-300);
  Simulator sim(*d);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(ErrorOf([&] { sim.AdvanceTo(1.0); }),
              HasSubstr("Simulator: the periodic discrete update of block 'd/tick' (period 1e-300, offset 0) would "
                        "fire 1e+300 times from t = 0 to 1, more than SimulatorConfig.max_events = 100000000"));
  EXPECT_EQ(sim.stats().discrete_updates, 1);  // only the one at t0 ran
  EXPECT_LT(Seconds(start), 1.0);
  // max_events is a setting: 1e-3 over 1 s is 1,001 firings.
  // after the one at t0 (Initialize), up to 1,000 more.
  SimulatorConfig config;
  config.max_events = 998;
  auto fine = Ticker(1e-3);
  Simulator limited(*fine, config);
  EXPECT_THAT(ErrorOf([&] { limited.AdvanceTo(1.0); }), HasSubstr("would fire 1e+03 times"));
  config.max_events = 1000;
  Simulator enough(*fine, config);
  enough.AdvanceTo(1.0);
  EXPECT_EQ(enough.stats().discrete_updates, 1001);
  config.max_events = 0;
  EXPECT_THAT(ErrorOf([&] { Simulator bad(*fine, config); }),
              HasSubstr("SimulatorConfig.max_events = 0 is invalid: must be > 0"));
}

TEST(SimulatorMisuse, AnIndexBeyondWhatTheSimulatorCountsIsAnError) {
  auto d = Ticker(1e-300);
  auto context = d->CreateDefaultContext();
  context->SetTime(1.0);
  Simulator sim(*d, std::move(context));
  EXPECT_THAT(ErrorOf([&] { sim.Initialize(); }),
              HasSubstr("(period 1e-300, offset 0) cannot be counted to t = 1: its sample index there would be "
                        "1e+300 (the period is far too small for this time)"));
}

TEST(SimulatorMisuse, ASampleAtTheFinalTimeThatRoundsJustAboveItIsDue) {
  // 3 * 0.1 = 0.30000000000000004 > 0.3: under the final-time rule the
  // fourth sample is due at AdvanceTo(0.3), and not run twice after.
  ASSERT_GT(3 * 0.1, 0.3);
  auto d = Ticker(0.1);
  Simulator sim(*d);
  sim.AdvanceTo(0.3);
  EXPECT_EQ(sim.stats().discrete_updates, 4);
  EXPECT_EQ(sim.get_context().discrete_state()(0), 4.0);
  sim.AdvanceTo(0.45);
  EXPECT_EQ(sim.stats().discrete_updates, 5);  // t = 0.4 only
  // The same with an integrator running (the dense-output publishes too).
  DiagramBuilder b("c");
  b.AddSystem<LinearOde>("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  b.AddSystem<DiscreteAffine>("tick", 1.0, 1.0, 0.0, 0.1);
  auto c = b.Build();
  Simulator with_state(*c);
  with_state.AdvanceTo(0.3);
  EXPECT_EQ(with_state.stats().discrete_updates, 4);
}

TEST(SimulatorMisuse, ANonFiniteTimeIsAnError) {
  LinearOde ode("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  Simulator sim(ode);
  sim.AdvanceTo(0.5);
  sim.get_mutable_context().SetTime(std::nan(""));
  EXPECT_EQ(ErrorOf([&] { sim.AdvanceTo(1.0); }),
            "Simulator::AdvanceTo(1): the context's time is nan, not finite (after SetTime, call Initialize)");
  EXPECT_THAT(ErrorOf([&] { sim.Initialize(); }), HasSubstr("the context's time nan is not finite"));
}

TEST(SimulatorMisuse, OutOfRangeEnumsAreRefused) {
  LinearOde ode("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  SimulatorConfig config;
  config.integrator = static_cast<IntegratorKind>(7);
  EXPECT_EQ(ErrorOf([&] { Simulator sim(ode, config); }),
            "SimulatorConfig.integrator = 7 is invalid: is not an IntegratorKind (kCvodeBdf, kCvodeAdams, "
            "kArkodeErk, kArkodeEsdirk)");
  config = SimulatorConfig{};
  config.linear_solver = static_cast<LinearSolverKind>(-1);
  EXPECT_THAT(ErrorOf([&] { Simulator sim(ode, config); }),
              HasSubstr("SimulatorConfig.linear_solver = -1 is invalid: is not a LinearSolverKind"));
}

// ẋ = -k x with k a numeric parameter: changing k between AdvanceTo calls
// restarts the integrator as a state change does (without it, CVODE's
// history from k = 1 meets k = 100 and its error test fails repeatedly).
class ParameterDecay : public LeafSystem {
 public:
  ParameterDecay() : LeafSystem("decay") {
    DeclareContinuousState(Vector::Ones(1));
    k_ = DeclareNumericParameter("k", Vector::Ones(1));
  }
  ParameterIndex k_;

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    xdot = -c.numeric_parameter(k_)(0) * c.continuous_state();
  }
};

TEST(SimulatorMisuse, AParameterChangedBetweenCallsRestartsTheIntegrator) {
  ParameterDecay block;
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(block, config);
  sim.AdvanceTo(1.0);
  EXPECT_EQ(sim.stats().reinitializations, 0);
  sim.get_mutable_context().get_mutable_numeric_parameter(block.k_)(0) = 100.0;
  sim.AdvanceTo(1.1);
  EXPECT_EQ(sim.stats().reinitializations, 1);
  EXPECT_NEAR(sim.get_context().continuous_state()(0), std::exp(-1.0) * std::exp(-100.0 * 0.1), 1e-11);
  sim.AdvanceTo(1.2);  // nothing changed: no restart
  EXPECT_EQ(sim.stats().reinitializations, 1);
}

TEST(SimulatorMisuse, AFixedInputChangedBetweenCallsRestartsTheIntegrator) {
  LinearOde ode("lag", Matrix::Constant(1, 1, -1.0), Vector::Zero(1), true);  // ẋ = -x + u
  auto context = ode.CreateDefaultContext();
  context->FixInputPortValue("u", Vector::Zero(1));
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(ode, std::move(context), config);
  sim.AdvanceTo(1.0);
  EXPECT_EQ(sim.get_context().continuous_state()(0), 0.0);
  sim.get_mutable_context().FixInputPortValue("u", Vector::Ones(1));
  sim.AdvanceTo(2.0);
  EXPECT_EQ(sim.stats().reinitializations, 1);
  EXPECT_NEAR(sim.get_context().continuous_state()(0), 1.0 - std::exp(-1.0), 1e-9);
}

// SUNDIALS cannot step an interval below ~1.6e-162 (it says "tstop is
// behind current t"): the simulator names which value is too close.
TEST(SimulatorMisuse, AnIntervalBelowTheIntegratorsResolutionNamesTheValue) {
  LinearOde ode("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  Simulator sim(ode);
  EXPECT_EQ(ErrorOf([&] { sim.AdvanceTo(1e-300); }),
            "Simulator::AdvanceTo(1e-300): the interval from t = 0 to the final time 1e-300 is 1e-300 s, below the "
            "1e-150 s the integrator can step (a time this close is below its resolution); choose a later final time "
            "or a longer period");
  sim.AdvanceTo(1e-100);  // far enough: integrated
  EXPECT_EQ(sim.get_context().time(), 1e-100);
  DiagramBuilder b("d");
  b.AddSystem<LinearOde>("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  b.AddSystem<DiscreteAffine>("tick", 1.0, 1.0, 0.0, 1e-300);
  auto d = b.Build();
  Simulator with_tick(*d);
  EXPECT_THAT(ErrorOf([&] { with_tick.AdvanceTo(5e-300); }),
              HasSubstr("the interval from t = 0 to the next sample of the periodic discrete update of block "
                        "'d/tick' (period 1e-300) is 1e-300 s, below the 1e-150 s"));
}

// A stateless block whose output is a view (here of a cache entry) that
// overflows: caught like a non-finite derivative when the block runs alone,
// when the view is exported, and when a logger reads it. (Views are not in
// the contiguous output storage the per-step check scans.)
class Overflowing : public LeafSystem {
 public:
  struct Value {
    double y{0.0};
  };
  explicit Overflowing(double amplitude) : LeafSystem("src"), amplitude_(amplitude) {
    value_ = DeclareCacheEntry<Value>("value", Feedthrough::None(), &Overflowing::CalcValue);
    DeclareCacheOutputPort("y", value_, &Value::y);
    DeclareTimeBreakpoints({0.5});
  }

 private:
  void CalcValue(const Context& c, Value& v) const { v.y = amplitude_ * (1.0 + c.time()); }
  double amplitude_;
  CacheIndex value_;
};

class Sink : public LeafSystem {  // publishes what it reads, as a logger would
 public:
  Sink() : LeafSystem("log") {
    DeclareInputPort("u", 1);
    DeclarePerStepPublish([](Context&) {});
  }
};

TEST(SimulatorMisuse, ANonFiniteViewAloneExportedOrLoggedIsCaught) {
  Overflowing alone(1e308);  // 1e308 * (1 + t) is inf for t > 0.8
  Simulator sim(alone);
  EXPECT_EQ(sim.AdvanceTo(0.7).t_final, 0.7);
  EXPECT_EQ(ErrorOf([&] { sim.AdvanceTo(1.0); }),
            "Simulator: non-finite output at t = 1: block 'src', output port 'y' element 0 = inf (the first "
            "non-finite output in evaluation order)");
  {
    DiagramBuilder b("d");
    auto* src = b.AddSystem<Overflowing>(1e308);
    b.ExportOutput(src->get_output_port(), "out");
    auto d = b.Build();
    Simulator exported(*d);
    EXPECT_EQ(ErrorOf([&] { exported.AdvanceTo(1.0); }),
              "Simulator: non-finite output at t = 1: exported as 'out': output port 'y' of block 'd/src' element 0 "
              "= inf");
  }
  {
    DiagramBuilder b("d");
    auto* src = b.AddSystem<Overflowing>(1e308);
    auto* sink = b.AddSystem<Sink>();
    b.Connect(src->get_output_port(), sink->get_input_port());
    auto d = b.Build();
    Simulator logged(*d);
    EXPECT_THAT(ErrorOf([&] { logged.AdvanceTo(1.0); }),
                HasSubstr("read by 'd/log': output port 'y' of block 'd/src' element 0 = inf"));
  }
  Overflowing fine(1.0);
  Simulator ok(fine);
  EXPECT_EQ(ok.AdvanceTo(1.0).t_final, 1.0);
}

}  // namespace
}  // namespace blockwork::simtest
