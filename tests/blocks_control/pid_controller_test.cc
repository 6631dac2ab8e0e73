#include <blockwork/blocks/control/pid_controller.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/allocation_counter.h"
#include "support/error_of.h"
#include "support/evaluate.h"
#include "support/step_times.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

namespace blockwork {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;


Vector One(double x) { return Vector::Constant(1, x); }

SimulatorConfig Tight() {
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  return config;
}

// e = f(t) -> pid; the diagram exports the pid's y.
struct Loop {
  std::unique_ptr<Diagram> diagram;
  const PidController* pid{nullptr};
};
Loop Drive(std::function<double(double)> f, std::unique_ptr<PidController> pid) {
  DiagramBuilder b("loop");
  auto* src = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([f](double t, VectorRef y) { y[0] = f(t); }), "src");
  auto* p = b.AddSystem(std::move(pid));
  b.Connect(src->get_output_port(), p->get_input_port());
  b.ExportOutput(p->get_output_port(), "y");
  return {b.Build(), p};
}

TEST(PidController, OpenLoopPiOnAConstantErrorIsARamp) {
  auto loop = Drive([](double) { return 0.8; }, std::make_unique<PidController>(1.5, 2.0, 0.0, 10.0, 1, "pid"));
  Simulator sim(*loop.diagram, Tight());
  for (double t : {0.5, 1.0, 2.5}) {
    sim.AdvanceTo(t);
    EXPECT_NEAR(loop.diagram->get_output_port().Eval(sim.get_context())[0], 1.5 * 0.8 + 2.0 * 0.8 * t, 1e-9);
  }
}

TEST(PidController, TheFilteredDerivativeOfARamp) {
  // e = r t: D = kd r (1 - exp(-N t)).
  const double r = 2.0, kd = 0.3, N = 5.0;
  auto loop = Drive([r](double t) { return r * t; }, std::make_unique<PidController>(0.0, 0.0, kd, N, 1, "pid"));
  Simulator sim(*loop.diagram, Tight());
  for (double t : {0.1, 0.4, 1.0, 3.0}) {
    sim.AdvanceTo(t);
    EXPECT_NEAR(loop.diagram->get_output_port().Eval(sim.get_context())[0], kd * r * (1.0 - std::exp(-N * t)), 1e-9)
        << "t = " << t;
  }
}

TEST(PidController, TheDerivativeStartsAtRestUnlessAskedNotTo) {
  // e = 2 (constant): at rest, D = 0 throughout; else D = kd N e exp(-N t).
  const double kd = 0.5, N = 4.0;
  for (bool at_rest : {true, false}) {
    PidController::Options options;
    options.derivative_at_rest = at_rest;
    auto loop = Drive([](double) { return 2.0; }, std::make_unique<PidController>(1.0, 0.0, kd, N, 1, "pid", options));
    EXPECT_EQ(loop.pid->num_initialization_events(), at_rest ? 1 : 0);
    Simulator sim(*loop.diagram, Tight());
    sim.AdvanceTo(0.3);
    const double d = at_rest ? 0.0 : kd * N * 2.0 * std::exp(-N * 0.3);
    EXPECT_NEAR(loop.diagram->get_output_port().Eval(sim.get_context())[0], 2.0 + d, 1e-8) << at_rest;
  }
}

TEST(PidController, BackCalculationInSaturationIsAFirstOrderRelaxation) {
  // e = c: u = kp c + I, I = ki c t until u = upper at t_s = (upper - kp c)/(ki c);
  // then dI/dt = ki c + kb (upper - kp c - I): I -> I* = upper - kp c + ki c/kb,
  // I(t) = I* + (I(t_s) - I*) exp(-kb (t - t_s)).
  const double c = 1.0, kp = 0.5, ki = 2.0, kb = 3.0, upper = 1.0;
  PidController::Options options;
  options.upper = One(upper);
  options.kb = One(kb);
  auto loop = Drive([c](double) { return c; }, std::make_unique<PidController>(kp, ki, 0.0, 10.0, 1, "pid", options));
  Simulator sim(*loop.diagram, Tight());
  const double t_s = (upper - kp * c) / (ki * c);
  const double i_s = ki * c * t_s, i_star = upper - kp * c + ki * c / kb;
  sim.AdvanceTo(0.2);  // before saturation: the plain ramp
  EXPECT_NEAR(loop.pid->unsaturated(sim.get_context(), 0), kp * c + ki * c * 0.2, 1e-9);
  for (double t : {0.3, 0.6, 1.0, 2.0, 5.0}) {
    sim.AdvanceTo(t);
    const double integral = sim.get_context().GetSubsystemContext(*loop.pid).continuous_state()[0];
    EXPECT_NEAR(integral, i_star + (i_s - i_star) * std::exp(-kb * (t - t_s)), 1e-8) << "t = " << t;
    EXPECT_EQ(loop.diagram->get_output_port().Eval(sim.get_context())[0], upper);
  }
  // At equilibrium the unsaturated control sits ki c / kb above the limit.
  EXPECT_NEAR(loop.pid->unsaturated(sim.get_context(), 0) - upper, ki * c / kb, 1e-6);
}

// u(t) = kp t + ki t^2/2 + kd (1 - exp(-N t)) for e = t (until saturation).
double RampU(double t) { return 1.0 * t + 2.0 * t * t / 2.0 + 0.1 * (1.0 - std::exp(-10.0 * t)); }

// Step times of the ramp-driven PID limited to [-1, 1.3].
std::vector<double> StepTimes(bool zero_crossings, long* witness_events) {
  PidController::Options options;
  options.lower = One(-1.0);
  options.upper = One(1.3);
  options.zero_crossings = zero_crossings;
  auto loop =
      Drive([](double t) { return t; }, std::make_unique<PidController>(1.0, 2.0, 0.1, 10.0, 1, "pid", options));
  EXPECT_EQ(loop.pid->witness_functions().size(), zero_crossings ? 2u : 0u);
  Simulator sim(*loop.diagram, Tight());
  std::vector<double> times;
  test::RecordStepTimes(sim, times);
  sim.AdvanceTo(2.0);
  *witness_events = sim.stats().witness_events;
  return times;
}


TEST(PidController, AStepLandsOnTheSaturationSwitch) {
  // The switching time: RampU(t_s) = 1.3, by Newton.
  double t_s = 0.5;
  for (int k = 0; k < 50; ++k) {
    const double du = 1.0 + 2.0 * t_s + 0.1 * 10.0 * std::exp(-10.0 * t_s);
    t_s -= (RampU(t_s) - 1.3) / du;
  }
  ASSERT_NEAR(RampU(t_s), 1.3, 1e-14);
  long events_on = 0, events_off = 0;
  const std::vector<double> on = StepTimes(true, &events_on);
  const std::vector<double> off = StepTimes(false, &events_off);
  EXPECT_LT(test::DistanceToNearest(on, t_s), 1e-8);
  EXPECT_EQ(events_on, 1);
  EXPECT_GT(test::DistanceToNearest(off, t_s), 1e-8);  // without witnesses nothing stops there
  EXPECT_EQ(events_off, 0);
}

TEST(PidController, FeedthroughPortsAndState) {
  PidController pi(Vector::Constant(2, 1.0), Vector::Constant(2, 2.0), Vector::Zero(2), Vector::Constant(2, 10.0),
                   "pi");
  EXPECT_EQ(pi.get_output_port().feedthrough().size(), 1u);
  EXPECT_EQ(pi.num_continuous_states(), 4);
  EXPECT_EQ(pi.continuous_state_name(1), "integral1");
  EXPECT_EQ(pi.continuous_state_name(2), "filter0");
  PidController i_only(0.0, 3.0, 0.0, 10.0, 1, "i");
  EXPECT_TRUE(i_only.get_output_port().feedthrough().empty());  // a pure I controller does not feed through
  EXPECT_TRUE(i_only.witness_functions().empty());               // no finite limits: no witnesses
  // Derivatives by hand, in and out of saturation.
  PidController::Options options;
  options.upper = One(1.0);
  options.kb = One(4.0);
  PidController pid(2.0, 3.0, 0.5, 10.0, 1, "pid", options);
  auto ctx = pid.CreateDefaultContext();
  ctx->FixInputPortValue(pid.e(), One(0.25));
  Vector x(2);
  x << 0.1, 0.05;
  ctx->get_mutable_continuous_state() = x;
  const double u = 2.0 * 0.25 + 0.1 + 0.5 * 10.0 * (0.25 - 0.05);  // 1.6
  EXPECT_DOUBLE_EQ(pid.unsaturated(*ctx, 0), u);
  EXPECT_EQ(pid.get_output_port().Eval(*ctx)[0], 1.0);
  const Vector xdot = test::Derivatives(pid, *ctx);
  EXPECT_DOUBLE_EQ(xdot[0], 3.0 * 0.25 + 4.0 * (1.0 - u));
  EXPECT_DOUBLE_EQ(xdot[1], 10.0 * (0.25 - 0.05));
  EXPECT_DOUBLE_EQ(pid.CalcWitnessValue(*ctx, 0), u - 1.0);
  EXPECT_TRUE(pid.HandleWitness(*ctx, 0).did_nothing());
  Vector y(1), d(2);
  const long allocations = test::CountAllocations([&] {
    pid.CalcOutput(*ctx, pid.y(), y);
    pid.CalcTimeDerivatives(*ctx, d);
  });
  EXPECT_EQ(allocations, 0);
}

TEST(PidController, RejectsBadArguments) {
  const Vector one = One(1.0);
  auto make = [&](PidController::Options o, double N = 10.0) { PidController(one, one, one, One(N), "pid", o); };
  EXPECT_THAT(ErrorOf([&] { make({}, 0.0); }),
              HasSubstr("PidController 'pid': parameter 'filter_coefficient' is [0]; expected every entry finite and "
                        "> 0"));
  EXPECT_THAT(ErrorOf([&] { make({}, -5.0); }), HasSubstr("parameter 'filter_coefficient' is [-5]"));
  PidController::Options o;
  o.kb = One(-1.0);
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("PidController 'pid': parameter 'kb' is [-1]"));
  o = {};
  o.lower = One(2.0);
  o.upper = One(1.0);
  EXPECT_THAT(ErrorOf([&] { make(o); }),
              HasSubstr("PidController 'pid': parameter 'lower' is [2]; expected lower <= upper entrywise"));
  o = {};
  o.upper = Vector::Ones(2);
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("PidController 'pid': parameter 'upper'"));
  o = {};
  o.initial_integral = Vector::Ones(3);
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("PidController 'pid': parameter 'initial_integral'"));
  EXPECT_THAT(ErrorOf([&] { PidController(one, Vector::Ones(2), one, one, "pid"); }),
              HasSubstr("PidController 'pid': parameter 'ki'"));
  EXPECT_THAT(ErrorOf([&] { PidController(one, one, One(NAN), one, "pid"); }),
              HasSubstr("PidController 'pid': parameter 'kd'"));
  EXPECT_THAT(ErrorOf([&] { PidController(Vector(), Vector(), Vector(), Vector(), "pid"); }),
              HasSubstr("PidController 'pid': parameter 'kp' is empty"));
  EXPECT_THAT(ErrorOf([&] { PidController(1.0, 1.0, 1.0, 1.0, 0, "pid"); }),
              HasSubstr("PidController 'pid': parameter 'size' is 0"));
}

TEST(PidController, ByNameWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterControlBlocks(registry);
  auto made = registry.Make("pid_controller", "pid",
                            {{"kp", {1.0}}, {"ki", {2.0}}, {"kd", {0.1}}, {"filter_coefficient", {20.0}},
                             {"size", {2}}, {"lower", {-1.0}}, {"upper", {1.0, 2.0}}, {"kb", {0.5}},
                             {"initial_integral", {0.25}}, {"derivative_at_rest", {0}}, {"zero_crossings", {1}}});
  const auto& pid = dynamic_cast<const PidController&>(*made);
  EXPECT_EQ(pid.size(), 2);
  EXPECT_EQ(pid.kp(), Vector::Constant(2, 1.0));
  EXPECT_EQ(pid.ki(), Vector::Constant(2, 2.0));
  EXPECT_EQ(pid.kd(), Vector::Constant(2, 0.1));
  EXPECT_EQ(pid.filter_coefficient(), Vector::Constant(2, 20.0));
  EXPECT_EQ(pid.kb(), Vector::Constant(2, 0.5));
  EXPECT_EQ(pid.lower(), Vector::Constant(2, -1.0));
  EXPECT_EQ(pid.upper()[1], 2.0);
  EXPECT_FALSE(pid.derivative_at_rest());
  EXPECT_TRUE(pid.zero_crossings());
  EXPECT_EQ(pid.witness_functions().size(), 4u);
  EXPECT_EQ(pid.witness_functions()[0].name, "u0_upper");
  EXPECT_EQ(pid.get_input_port("e").size(), 2);
  EXPECT_EQ(pid.get_output_port("y").size(), 2);
  auto ctx = pid.CreateDefaultContext();
  EXPECT_EQ(ctx->continuous_state()[1], 0.25);
  auto plain = registry.Make("pid_controller", "p", {{"ki", {1.0}}, {"zero_crossings", {0}}});
  EXPECT_TRUE(plain->get_output_port(OutputPortIndex(0)).feedthrough().empty());
  EXPECT_THAT(registry.Describe("pid_controller"), HasSubstr("output y (size 1) reads e"));
  EXPECT_THAT(ErrorOf([&] { registry.Make("pid_controller", "p", {{"zero_crossings", {3}}}); }),
              HasSubstr("zero_crossings"));
}

}  // namespace
}  // namespace blockwork
