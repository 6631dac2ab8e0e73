#include <blockwork/blocks/discrete/discrete_derivative.h>

#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace blockwork {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

double U(double t) { return t * t * t - std::sin(3.0 * t) + 2.0; }

// src (u = U(t)) -> derivative.
std::unique_ptr<Diagram> Build(double period, double offset, bool suppress) {
  DiagramBuilder b("d");
  auto* src = b.AddSystem<TimeFunctionSource>(
      1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y[0] = U(t); }), "src");
  auto* der = b.AddSystem<DiscreteDerivative>(1, period, suppress, offset, "der");
  b.Connect(src->get_output_port(), der->get_input_port());
  b.ExportOutput(der->get_output_port(), "y");
  return b.Build();
}

void ExpectBackwardDifferences(bool suppress) {
  const double period = 0.1, offset = 0.05;
  auto diagram = Build(period, offset, suppress);
  Simulator sim(*diagram);
  sim.AdvanceTo(0.02);
  EXPECT_EQ(diagram->get_output_port().Eval(sim.get_context())[0], 0.0);  // before t_0
  for (int k = 0; k < 30; ++k) {
    const double t_k = offset + k * period;
    double expected;
    if (k == 0) expected = suppress ? 0.0 : U(t_k) / period;  // u(t_{-1}) = 0 unless suppressed
    else expected = (U(t_k) - U(offset + (k - 1) * period)) / period;
    for (double t : {t_k, t_k + 0.5 * period}) {  // at the tick (after its events) and held
      sim.AdvanceTo(t);
      EXPECT_DOUBLE_EQ(diagram->get_output_port().Eval(sim.get_context())[0], expected)
          << "k = " << k << ", suppress = " << suppress;
    }
  }
}

TEST(DiscreteDerivative, HeldBackwardDifferenceWithTheInitialTransientSuppressed) {
  ExpectBackwardDifferences(true);
}

TEST(DiscreteDerivative, HeldBackwardDifferenceWithTheInitialTransient) { ExpectBackwardDifferences(false); }

TEST(DiscreteDerivative, NoFeedthroughAndVectorValued) {
  DiscreteDerivative der(2, 0.5, false, 0.0, "der");
  EXPECT_TRUE(der.get_output_port().feedthrough().empty());
  EXPECT_EQ(der.num_discrete_states(), 5);
  EXPECT_FALSE(der.suppress_initial_transient());
  auto ctx = der.CreateDefaultContext();
  Vector u(2), next(5);
  u << 1.0, -2.0;
  ctx->FixInputPortValue(der.u(), u);
  next = ctx->discrete_state();
  der.CalcDiscreteUpdate(*ctx, next);
  ctx->get_mutable_discrete_state() = next;
  u << 2.0, -5.0;
  ctx->FixInputPortValue(der.u(), u);
  EXPECT_EQ(der.get_output_port().Eval(*ctx)[1], -4.0);  // held (-2 - 0) / 0.5, not the new input's
  next = ctx->discrete_state();
  der.CalcDiscreteUpdate(*ctx, next);
  ctx->get_mutable_discrete_state() = next;
  EXPECT_EQ(der.get_output_port().Eval(*ctx)[0], 2.0);
  EXPECT_EQ(der.get_output_port().Eval(*ctx)[1], -6.0);
}

TEST(DiscreteDerivative, RejectsBadArguments) {
  EXPECT_THAT(ErrorOf([] { DiscreteDerivative(1, 0.0, true, 0.0, "der"); }),
              HasSubstr("DiscreteDerivative 'der': parameter 'period' is 0; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { DiscreteDerivative(1, -1.0, true, 0.0, "der"); }), HasSubstr("'period' is -1"));
  EXPECT_THAT(ErrorOf([] { DiscreteDerivative(1, 0.1, true, -0.1, "der"); }),
              HasSubstr("DiscreteDerivative 'der': parameter 'offset' is -0.1; expected a finite value >= 0"));
  EXPECT_THAT(ErrorOf([] { DiscreteDerivative(-1, 0.1, true, 0.0, "der"); }),
              HasSubstr("DiscreteDerivative 'der': parameter 'size' is -1; expected a size > 0"));
}

TEST(DiscreteDerivative, ByNameWithEveryParameter) {
  BlockRegistry registry;
  internal::RegisterDiscreteBlocks(registry);
  auto made = registry.Make("discrete_derivative", "dd",
                            {{"period", {0.2}}, {"size", {3}}, {"offset", {0.1}}, {"suppress_initial_transient", {0}}});
  const auto& der = dynamic_cast<const DiscreteDerivative&>(*made);
  EXPECT_EQ(der.size(), 3);
  EXPECT_EQ(der.period(), 0.2);
  EXPECT_EQ(der.offset(), 0.1);
  EXPECT_FALSE(der.suppress_initial_transient());
  EXPECT_EQ(der.get_input_port("u").size(), 3);
  EXPECT_EQ(der.get_output_port("y").size(), 3);
  EXPECT_TRUE(dynamic_cast<const DiscreteDerivative&>(*registry.Make("discrete_derivative", "dd", {{"period", {1}}}))
                  .suppress_initial_transient());
  EXPECT_THAT(ErrorOf([&] {
                registry.Make("discrete_derivative", "dd", {{"period", {1}}, {"suppress_initial_transient", {2}}});
              }),
              HasSubstr("suppress_initial_transient"));
  EXPECT_THAT(registry.Describe("discrete_derivative"), HasSubstr("output y (size 1) reads no input"));
}

}  // namespace
}  // namespace blockwork
