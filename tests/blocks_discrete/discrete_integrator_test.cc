#include <blockwork/blocks/discrete/discrete_integrator.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/allocation_counter.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace blockwork {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;
using Method = DiscreteIntegrationMethod;

double U(double t) { return std::cos(2.0 * t) + 0.5 * t; }

constexpr double kT = 0.1, kOffset = 0.05, kGain = 1.5, kY0 = -0.3;

// The recursion of the header, by hand: y_k for k = 0..count-1.
std::vector<double> Recursion(Method method, int count, double lower, double upper) {
  std::vector<double> y(count);
  y[0] = kY0;
  for (int k = 1; k < count; ++k) {
    const double u_k = U(kOffset + k * kT), u_prev = U(kOffset + (k - 1) * kT);
    double next = 0.0;
    if (method == Method::kForwardEuler) next = y[k - 1] + kT * (kGain * u_prev);
    if (method == Method::kBackwardEuler) next = y[k - 1] + kT * (kGain * u_k);
    if (method == Method::kTrapezoidal) next = y[k - 1] + (0.5 * kT) * (kGain * (u_k + u_prev));
    y[k] = std::min(std::max(next, lower), upper);
  }
  return y;
}

void ExpectRecursion(Method method, double lower, double upper) {
  DiagramBuilder b("d");
  auto* src = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y[0] = U(t); }), "src");
  DiscreteIntegrator::Options options;
  options.method = method;
  options.offset = kOffset;
  options.initial_value = Vector::Constant(1, kY0);
  options.lower = Vector::Constant(1, lower);
  options.upper = Vector::Constant(1, upper);
  auto* integ = b.AddSystem<DiscreteIntegrator>(kGain, 1, kT, "integ", options);
  b.Connect(src->get_output_port(), integ->get_input_port());
  b.ExportOutput(integ->get_output_port(), "y");
  auto diagram = b.Build();
  const int count = 40;
  const std::vector<double> expected = Recursion(method, count, lower, upper);
  Simulator sim(*diagram);
  sim.AdvanceTo(0.01);
  EXPECT_EQ(diagram->get_output_port().Eval(sim.get_context())[0], kY0);  // before t_0
  for (int k = 0; k < count; ++k) {
    const double t_k = kOffset + k * kT;
    for (double t : {t_k, t_k + 0.5 * kT}) {  // at the tick (after its events) and held
      sim.AdvanceTo(t);
      EXPECT_DOUBLE_EQ(diagram->get_output_port().Eval(sim.get_context())[0], expected[k])
          << to_string(method) << ", k = " << k;
    }
  }
}

const double kInf = INFINITY;

TEST(DiscreteIntegrator, ForwardEulerRecursion) { ExpectRecursion(Method::kForwardEuler, -kInf, kInf); }
TEST(DiscreteIntegrator, BackwardEulerRecursion) { ExpectRecursion(Method::kBackwardEuler, -kInf, kInf); }
TEST(DiscreteIntegrator, TrapezoidalRecursion) { ExpectRecursion(Method::kTrapezoidal, -kInf, kInf); }

TEST(DiscreteIntegrator, TheLimitsSaturateTheState) {
  // The integral of U rises past 0.4, falls below -0.2 is not reached: the
  // upper limit binds and the state leaves it as soon as u turns negative.
  for (Method m : {Method::kForwardEuler, Method::kBackwardEuler, Method::kTrapezoidal}) {
    const std::vector<double> free = Recursion(m, 40, -kInf, kInf);
    const std::vector<double> limited = Recursion(m, 40, -0.35, 0.4);
    ASSERT_GT(*std::max_element(free.begin(), free.end()), 0.5);  // the limit binds: the test can fail
    ExpectRecursion(m, -0.35, 0.4);
    EXPECT_EQ(*std::max_element(limited.begin(), limited.end()), 0.4);
  }
}

TEST(DiscreteIntegrator, TheMethodsDifferAndApproachTheIntegral) {
  // u = 1 from t = 0: y_k = K T k for every method; u = t: FE under, BE over, TR exact.
  DiscreteIntegrator::Options options;
  for (Method m : {Method::kForwardEuler, Method::kBackwardEuler, Method::kTrapezoidal}) {
    options.method = m;
    DiscreteIntegrator integ(2.0, 1, 0.5, "integ", options);
    EXPECT_TRUE(integ.get_output_port().feedthrough().empty());
    EXPECT_EQ(integ.method(), m);
    auto ctx = integ.CreateDefaultContext();
    Vector next(integ.num_discrete_states());
    for (int k = 0; k <= 4; ++k) {
      ctx->FixInputPortValue(integ.u(), Vector::Constant(1, 0.5 * k));  // u(t_k) = t_k
      next = ctx->discrete_state();
      integ.CalcDiscreteUpdate(*ctx, next);
      ctx->get_mutable_discrete_state() = next;
    }
    const double y4 = integ.get_output_port().Eval(*ctx)[0];  // ≈ 2 ∫_0^2 t dt = 4
    const double expected = m == Method::kForwardEuler    ? 2.0 * 0.5 * (0 + 0.5 + 1 + 1.5)
                            : m == Method::kBackwardEuler ? 2.0 * 0.5 * (0.5 + 1 + 1.5 + 2)
                                                          : 4.0;
    EXPECT_DOUBLE_EQ(y4, expected) << to_string(m);
  }
}

TEST(DiscreteIntegrator, TheUpdateDoesNotAllocate) {
  DiscreteIntegrator::Options options;
  options.method = Method::kTrapezoidal;
  options.upper = Vector::Constant(3, 0.5);
  DiscreteIntegrator integ(2.0, 3, 0.1, "integ", options);
  auto ctx = integ.CreateDefaultContext();
  ctx->FixInputPortValue(integ.u(), Vector::Ones(3));
  Vector next(integ.num_discrete_states()), y(3);
  const long n = test::CountAllocations([&] {
    for (int k = 0; k < 5; ++k) {
      next = ctx->discrete_state();
      integ.CalcDiscreteUpdate(*ctx, next);
      ctx->get_mutable_discrete_state() = next;
      integ.CalcOutput(*ctx, integ.y(), y);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(y, Vector::Constant(3, 0.5));  // 0.2 per tick from tick 1: at the limit by tick 4
}

TEST(DiscreteIntegrator, RejectsBadArguments) {
  auto make = [](DiscreteIntegrator::Options o, double period = 0.1) {
    DiscreteIntegrator(Vector::Ones(2), period, "di", o);
  };
  DiscreteIntegrator::Options o;
  EXPECT_THAT(ErrorOf([&] { make(o, 0.0); }),
              HasSubstr("DiscreteIntegrator 'di': parameter 'period' is 0; expected a finite value > 0"));
  o.offset = -1.0;
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("DiscreteIntegrator 'di': parameter 'offset' is -1"));
  o = {};
  o.lower = Vector::Constant(2, 1.0);
  o.upper = Vector::Constant(2, 0.0);
  EXPECT_THAT(ErrorOf([&] { make(o); }),
              HasSubstr("DiscreteIntegrator 'di': parameter 'lower' is [1, 1]; expected lower <= upper entrywise"));
  o = {};
  o.lower = Vector::Constant(2, 0.5);
  EXPECT_THAT(ErrorOf([&] { make(o); }),
              HasSubstr("DiscreteIntegrator 'di': parameter 'initial_value' is [0, 0]; expected lower <= "
                        "initial_value <= upper entrywise"));
  o = {};
  o.upper = Vector::Constant(3, 0.5);
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("DiscreteIntegrator 'di': parameter 'upper'"));
  o = {};
  o.initial_value = Vector::Constant(1, 0.5);
  EXPECT_THAT(ErrorOf([&] { make(o); }), HasSubstr("DiscreteIntegrator 'di': parameter 'initial_value'"));
  EXPECT_THAT(ErrorOf([] { DiscreteIntegrator(Vector(), 0.1, "di"); }),
              HasSubstr("DiscreteIntegrator 'di': parameter 'gain' is empty"));
  EXPECT_THAT(ErrorOf([] { DiscreteIntegrator(Vector::Constant(1, NAN), 0.1, "di"); }),
              HasSubstr("DiscreteIntegrator 'di': parameter 'gain'"));
  EXPECT_THAT(ErrorOf([] { DiscreteIntegrator(1.0, 0, 0.1, "di"); }),
              HasSubstr("DiscreteIntegrator 'di': parameter 'size' is 0"));
  EXPECT_THAT(ErrorOf([] { ParseDiscreteIntegrationMethod("DiscreteIntegrator", "di", "euler"); }),
              HasSubstr("DiscreteIntegrator 'di': parameter 'method' is 'euler'; expected one of forward_euler, "
                        "backward_euler, trapezoidal"));
  EXPECT_EQ(ParseDiscreteIntegrationMethod("K", "n", "trapezoidal"), Method::kTrapezoidal);
}

TEST(DiscreteIntegrator, ByNameWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterDiscreteBlocks(registry);
  auto made = registry.Make("discrete_integrator", "di",
                            {{"period", {0.2}}, {"gain", {2.0}}, {"size", {2}}, {"offset", {0.1}},
                             {"initial_value", {0.5, -0.5}}, {"lower", {-1.0}}, {"upper", {1.0}}},
                            {{"method", "backward_euler"}});
  const auto& integ = dynamic_cast<const DiscreteIntegrator&>(*made);
  EXPECT_EQ(integ.size(), 2);
  EXPECT_EQ(integ.gain(), Vector::Constant(2, 2.0));
  EXPECT_EQ(integ.period(), 0.2);
  EXPECT_EQ(integ.offset(), 0.1);
  EXPECT_EQ(integ.method(), Method::kBackwardEuler);
  EXPECT_EQ(integ.lower(), Vector::Constant(2, -1.0));
  EXPECT_EQ(integ.upper(), Vector::Constant(2, 1.0));
  EXPECT_EQ(integ.get_input_port("u").size(), 2);
  auto ctx = integ.CreateDefaultContext();
  EXPECT_EQ(integ.get_output_port("y").Eval(*ctx)[1], -0.5);
  EXPECT_THAT(ErrorOf([&] { registry.Make("discrete_integrator", "di", {{"period", {0.2}}}, {{"method", "rk4"}}); }),
              HasSubstr("parameter 'method' is 'rk4'; expected one of forward_euler, backward_euler, trapezoidal"));
  EXPECT_EQ(dynamic_cast<const DiscreteIntegrator&>(*registry.Make("discrete_integrator", "di", {{"period", {1}}}))
                .method(),
            Method::kForwardEuler);
  EXPECT_THAT(registry.Describe("discrete_integrator"), HasSubstr("output y (size 1) reads no input"));
  EXPECT_THAT(ErrorOf([&] { registry.Make("discrete_integrator", "di", {{"period", {0.2}}, {"gain", {NAN}}}); }),
              HasSubstr("DiscreteIntegrator 'di': parameter 'gain'"));
}

}  // namespace
}  // namespace blockwork
