// Simulator failures: bad configuration, NaN/Inf with the culprit named,
// integrator failures with the flag's meaning.
#include "support/error_of.h"
#include "simulator/test_systems.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace blockwork::simtest {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

using test::ErrorOf;

std::string ConfigError(const SimulatorConfig& config) {
  LinearOde ode("decay", Matrix::Constant(2, 2, -1.0), Vector::Ones(2));
  return ErrorOf([&] { Simulator sim(ode, config); });
}

TEST(SimulatorErrors, BadConfigurationNamesSettingAndValue) {
  SimulatorConfig c;
  c.rtol = -1e-6;
  EXPECT_EQ(ConfigError(c), "SimulatorConfig.rtol = -1e-06 is invalid: must be finite and >= 0");
  c = {};
  c.atol = std::nan("");
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.atol = nan is invalid"));
  c = {};
  c.rtol = 0;
  c.atol = 0;
  EXPECT_THAT(ConfigError(c), HasSubstr("must be > 0 when rtol = 0"));
  c = {};
  c.atol_per_state = Vector::Constant(3, 1e-8);
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.atol_per_state = (a vector of size 3) is invalid: "
                                        "must be empty or have one entry per continuous state (2)"));
  c = {};
  c.atol_per_state = Vector::Constant(2, 1e-8);
  c.atol_per_state[1] = -1;
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.atol_per_state[1] = -1 is invalid"));
  c = {};
  c.max_step = -0.5;
  EXPECT_EQ(ConfigError(c), "SimulatorConfig.max_step = -0.5 is invalid: must be >= 0 (0: no limit)");
  c = {};
  c.initial_step = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.initial_step = inf is invalid"));
  c = {};
  c.max_steps = 0;
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.max_steps = 0 is invalid: must be > 0"));
  c = {};
  c.max_bdf_order = 6;
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.max_bdf_order = 6 is invalid: must be in 1..5"));
  c = {};
  c.linear_solver = LinearSolverKind::kBanded;
  c.band_upper = 2;
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.band_upper = 2 is invalid: must be -1 (derived) or in 0..1"));
  c = {};
  c.max_nonlinear_iterations = -1;
  EXPECT_EQ(ConfigError(c),
            "SimulatorConfig.max_nonlinear_iterations = -1 is invalid: must be >= 0 (0: the method's default)");
  c = {};
  c.nonlinear_convergence_coefficient = 1.5;
  EXPECT_EQ(ConfigError(c),
            "SimulatorConfig.nonlinear_convergence_coefficient = 1.5 is invalid: must be 0 (the method's default) "
            "or in (0, 1] (a fraction of the local error tolerance)");
  c.nonlinear_convergence_coefficient = -0.1;
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.nonlinear_convergence_coefficient = -0.1 is invalid"));
  c.nonlinear_convergence_coefficient = std::nan("");
  EXPECT_THAT(ConfigError(c), HasSubstr("SimulatorConfig.nonlinear_convergence_coefficient = nan is invalid"));
  c = {};
  c.max_nonlinear_iterations = 10;
  c.nonlinear_convergence_coefficient = 1.0;
  EXPECT_EQ(ConfigError(c), "(no error)");
  c = {};
  EXPECT_EQ(ConfigError(c), "(no error)");
}

TEST(SimulatorErrors, IntegratorNamesAndAdvanceToThePast) {
  EXPECT_EQ(IntegratorKindFromString("esdirk"), IntegratorKind::kArkodeEsdirk);
  EXPECT_EQ(IntegratorKindFromString(to_string(IntegratorKind::kCvodeAdams)), IntegratorKind::kCvodeAdams);
  EXPECT_THAT(ErrorOf([] { IntegratorKindFromString("rk45"); }),
              HasSubstr("Unknown integrator 'rk45'; valid names: 'bdf', 'adams', 'erk', 'esdirk'"));
  LinearOde ode("decay", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  Simulator sim(ode);
  sim.AdvanceTo(1.0);
  EXPECT_THAT(ErrorOf([&] { sim.AdvanceTo(0.5); }),
              HasSubstr("AdvanceTo(0.5): the final time must be finite and >= the current time 1"));
}

TEST(SimulatorErrors, NanInBlockOutputNamesBlockPortAndTime) {
  // The source turns NaN at t = 0.5 (a declared breakpoint, so the first
  // evaluation past it is at exactly 0.5), feeding an integrator through a gain.
  DiagramBuilder builder("loop");
  auto* src = builder.AddSystem<TimeSource>(
      "bad_source", [](double t) { return t < 0.5 ? 1.0 : std::nan(""); }, std::vector<double>{0.5});
  auto* gain = builder.AddSystem<TestGain>("gain", 1, 2.0);
  auto* integ = builder.AddSystem<TestIntegrator>("integ", 1);
  builder.Connect(src->get_output_port(), gain->get_input_port());
  builder.Connect(gain->get_output_port(), integ->get_input_port());
  auto diagram = builder.Build();
  for (IntegratorKind kind : kAllIntegrators) {
    SimulatorConfig config;
    config.integrator = kind;
    Simulator sim(*diagram, config);
    const std::string msg = ErrorOf([&] { sim.AdvanceTo(1.0); });
    // The first non-finite output in evaluation order is the source's, not
    // the gain's; no integrator evaluates past the breakpoint before it.
    EXPECT_EQ(msg,
              "Simulator: non-finite time derivative at t = 0.5: block 'loop/bad_source', output port 'y' "
              "element 0 = nan (the first non-finite output in evaluation order)")
        << to_string(kind);
    // The context is left at the last accepted state: t = 0.5, x = 2 * 0.5.
    EXPECT_EQ(sim.get_context().time(), 0.5);
    EXPECT_NEAR(sim.get_context().GetSubsystemContext(*integ).continuous_state()[0], 1.0, 1e-9);
  }
}

TEST(SimulatorErrors, NanInAnOutputThatFeedsNoStateIsReportedBeforeItIsPublished) {
  // sqrt(1 - t) turns NaN after t = 1 and reaches only a recorder; the
  // integrated state does not read it. The check after each step finds it.
  DiagramBuilder builder("open");
  auto* src = builder.AddSystem<TimeSource>("f", [](double t) { return std::sqrt(1.0 - t); });
  auto* rec = builder.AddSystem<Recorder>("rec", 1, 0.0);
  builder.Connect(src->get_output_port(), rec->get_input_port());
  builder.AddSystem<LinearOde>("x", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  auto diagram = builder.Build();
  for (IntegratorKind kind : kAllIntegrators) {
    SimulatorConfig config;
    config.integrator = kind;
    config.max_step = 0.01;
    Simulator sim(*diagram, config);
    const std::string msg = ErrorOf([&] { sim.AdvanceTo(2.0); });
    EXPECT_THAT(msg, MatchesRegex("Simulator: non-finite output at t = 1\\.0[0-9]*: block 'open/f', output port 'y' "
                                  "element 0 = nan \\(the first non-finite output in evaluation order\\)"))
        << to_string(kind);
    EXPECT_GT(sim.get_context().time(), 1.0);
    EXPECT_LE(sim.get_context().time(), 1.0 + 0.01 + 1e-12);
    for (const Vector& v : rec->values()) EXPECT_TRUE(v.allFinite());  // never published
  }
  // Without the check the NaN is recorded silently.
  SimulatorConfig unchecked;
  unchecked.check_finite = false;
  Simulator sim(*diagram, unchecked);
  sim.AdvanceTo(2.0);
  EXPECT_TRUE(std::isnan(rec->values().back()[0]));
}

TEST(SimulatorErrors, InfInDerivativeNamesBlockAndState) {
  class Blowup : public LeafSystem {
   public:
    Blowup() : LeafSystem("blowup") {
      DeclareContinuousState(Vector::Ones(2), {"position", "speed"});
      DeclareVectorOutputPort("y", 1, Feedthrough::None(),
                              [](const Context& c, VectorRef y) { y[0] = c.continuous_state()[0]; });
      DeclareTimeBreakpoints({0.25});
    }

   private:
    void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
      xdot[0] = c.continuous_state()[1];
      xdot[1] = c.time() < 0.25 ? 0.0 : std::numeric_limits<double>::infinity();
    }
  } blowup;
  Simulator sim(blowup);
  EXPECT_EQ(ErrorOf([&] { sim.AdvanceTo(1.0); }),
            "Simulator: non-finite time derivative at t = 0.25: block 'blowup', derivative of continuous "
            "state 'speed' = inf (state value 1; all outputs are finite)");
}

TEST(SimulatorErrors, NonFiniteCheckCanBeDisabledAndIntegratorFailureIsReported) {
  // With the check off the NaN reaches CVODE, which fails on its error test;
  // the failure names the flag and its meaning.
  LinearOde ode("decay", Matrix::Constant(1, 1, std::nan("")), Vector::Ones(1));
  SimulatorConfig config;
  config.check_finite = false;
  Simulator sim(ode, config);
  const std::string msg = ErrorOf([&] { sim.AdvanceTo(1.0); });
  EXPECT_THAT(msg, MatchesRegex("Simulator \\(cvode_bdf\\) failed at t = .*: CV_[A-Z_]+: .*"));
  SimulatorConfig checked;
  Simulator sim2(ode, checked);
  EXPECT_THAT(ErrorOf([&] { sim2.AdvanceTo(1.0); }),
              HasSubstr("t = 0: block 'decay', derivative of continuous state 'x0' = nan (state value 1; "
                        "all outputs are finite)"));
}

TEST(SimulatorErrors, TooManyStepsForANonStiffMethod) {
  Matrix a(2, 2);
  a << -1, 0, 1, -1e6;
  LinearOde ode("stiff", a, Vector::Ones(2));
  SimulatorConfig config;
  config.integrator = IntegratorKind::kArkodeErk;
  config.max_steps = 1000;
  Simulator sim(ode, config);
  EXPECT_THAT(ErrorOf([&] { sim.AdvanceTo(1.0); }),
              HasSubstr("more than SimulatorConfig.max_steps = 1000 integrator steps without an event"));
  EXPECT_EQ(sim.stats().steps, 1001);
}

TEST(SimulatorErrors, ExceptionFromABlockPropagates) {
  class Thrower : public LeafSystem {
   public:
    Thrower() : LeafSystem("thrower") { DeclareContinuousState(Vector::Ones(1)); }

   private:
    void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
      if (c.time() > 0.1) throw Error("thrower: model left its valid range");
      xdot.setZero();
    }
  } thrower;
  Simulator sim(thrower);
  EXPECT_EQ(ErrorOf([&] { sim.AdvanceTo(1.0); }), "thrower: model left its valid range");
}

TEST(SimulatorErrors, ContextOfAnotherSystemIsRejected) {
  LinearOde a("a", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  LinearOde b("b", Matrix::Constant(1, 1, -1.0), Vector::Ones(1));
  EXPECT_THAT(ErrorOf([&] { Simulator sim(a, b.CreateDefaultContext()); }), HasSubstr("'b'"));
}

// ẋ = -x with a sampler whose 5th update (t = 0.4) writes NaN: four
// restarts, then the discrete-state check throws. The statistics after the
// throw are the run's, not those of the last successful call.
TEST(SimulatorErrors, StatisticsSurviveAThrowAfterRestarts) {
  class NanOnFifth : public LeafSystem {
   public:
    NanOnFifth() : LeafSystem("sampler") {
      DeclareContinuousState(Vector::Ones(1));
      DeclareDiscreteState(Vector::Zero(1));
      DeclarePeriodicDiscreteUpdate(0.1, 0.0, [](const Context& c, VectorRef next) {
        next(0) = c.discrete_state()(0) >= 4 ? std::numeric_limits<double>::quiet_NaN() : c.discrete_state()(0) + 1;
      });
    }

   private:
    void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override { xdot = -c.continuous_state(); }
  } block;
  Simulator reference(block);
  reference.AdvanceTo(0.35);  // the same run, stopped before the failure
  const SimulatorStats before = reference.stats();
  ASSERT_EQ(before.reinitializations, 3);

  Simulator sim(block);
  EXPECT_THAT(ErrorOf([&] { sim.AdvanceTo(1.0); }), HasSubstr("non-finite discrete state at t = 0.4"));
  const SimulatorStats& s = sim.stats();
  EXPECT_EQ(s.discrete_updates, 5);
  EXPECT_EQ(s.reinitializations, 3);  // restarts happen lazily, before the next step
  EXPECT_GT(s.steps, before.steps);   // the steps of (0.35, 0.4] are counted too
  EXPECT_GT(s.rhs_evals, before.rhs_evals);
}

// With the finite checks off, a NaN stalls the integrator until max_steps:
// the message then says the state is not finite instead of blaming stiffness.
TEST(SimulatorErrors, MaxStepsWithANonFiniteStateSaysSo) {
  class GoesNan : public LeafSystem {
   public:
    GoesNan() : LeafSystem("nan") { DeclareContinuousState(Vector::Ones(1)); }

   private:
    void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
      xdot(0) = c.time() > 0.5 ? std::numeric_limits<double>::quiet_NaN() : 1.0;
    }
  } block;
  SimulatorConfig config;
  config.check_finite = false;
  config.integrator = IntegratorKind::kArkodeErk;
  config.max_steps = 50;
  Simulator sim(block, config);
  const std::string error = ErrorOf([&] { sim.AdvanceTo(10.0); });
  EXPECT_THAT(error, HasSubstr("Simulator: more than SimulatorConfig.max_steps = 50 integrator steps without an event"));
  EXPECT_THAT(error, HasSubstr("the continuous state or its derivative is not finite: a NaN or Inf, not stiffness, "
                               "stalls the integrator; SimulatorConfig.check_finite = true names where it was born"));
}

}  // namespace
}  // namespace blockwork::simtest
