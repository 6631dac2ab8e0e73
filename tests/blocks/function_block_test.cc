#include <blockwork/blocks/function_block.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/blocks/mux.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include "block_test_util.h"
#include "support/allocation_counter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace blockwork {
namespace {

using block_test::ErrorOf;
using block_test::Vec;
using ::testing::HasSubstr;

TEST(FunctionBlock, ComputesFromTimeAndInput) {
  FunctionBlock f(
      2, 1, [](double t, ConstVectorMap u, Vector& y) { y[0] = t * u[0] + u[1] * u[1]; }, true, "f");
  EXPECT_TRUE(f.get_output_port().HasDirectFeedthrough(f.u()));
  auto ctx = f.CreateDefaultContext();
  ctx->SetTime(2.0);
  ctx->FixInputPortValue(f.u(), Vec({3.0, -4.0}));
  EXPECT_EQ(f.get_output_port().Eval(*ctx), Vec({22.0}));  // 2 * 3 + (-4)^2
  Vector y(1);
  f.CalcOutput(*ctx, f.y(), y);
  EXPECT_EQ(y, Vec({22.0}));
}

TEST(FunctionBlock, RightSizedEvaluationDoesNotAllocate) {
  // Element writes, a sized expression, and a copy from a vector the caller
  // holds (what a binding does with a callable's result) all reuse the
  // context's storage.
  const Vector held = Vec({5.0, 6.0});
  for (int form = 0; form < 3; ++form) {
    FunctionBlock f(
        2, 2,
        [form, &held](double t, ConstVectorMap u, Vector& y) {
          if (form == 0) {
            y[0] = t * u[0];
            y[1] = u[1];
          } else if (form == 1) {
            y = t * u;
          } else {
            y = held;
          }
        },
        true, "f");
    auto ctx = f.CreateDefaultContext();
    ctx->FixInputPortValue(f.u(), Vec({3.0, -4.0}));
    Vector y(2);
    long n = test::CountAllocations([&] {
      for (int k = 0; k < 100; ++k) {
        ctx->SetTime(0.5 * k);
        f.CalcOutput(*ctx, f.y(), y);
        f.get_output_port().Eval(*ctx);
      }
    });
    EXPECT_EQ(n, 0) << "form " << form;
    const double t = 0.5 * 99;
    const Vector expected = form == 0 ? Vec({t * 3.0, -4.0}) : form == 1 ? Vec({t * 3.0, t * -4.0}) : held;
    EXPECT_EQ(f.get_output_port().Eval(*ctx), expected) << "form " << form;
  }
}

TEST(FunctionBlock, WithoutFeedthroughTheFunctionSeesNoInput) {
  int seen_size = -1;
  FunctionBlock f(
      2, 1,
      [&seen_size](double t, ConstVectorMap u, Vector& y) {
        seen_size = static_cast<int>(u.size());
        y[0] = std::cos(t);
      },
      false, "f");
  EXPECT_TRUE(f.get_output_port().feedthrough().empty());
  EXPECT_EQ(f.num_input_ports(), 1);
  auto ctx = f.CreateDefaultContext();  // the input need not even be fixed
  ctx->SetTime(0.5);
  EXPECT_EQ(f.get_output_port().Eval(*ctx), Vec({std::cos(0.5)}));
  EXPECT_EQ(seen_size, 0);
}

TEST(FunctionBlock, NoInputPort) {
  FunctionBlock f(0, 2, [](double t, ConstVectorMap, Vector& y) { y << t, -t; }, true, "f");
  EXPECT_EQ(f.num_input_ports(), 0);
  EXPECT_FALSE(f.u().is_valid());
  EXPECT_TRUE(f.get_output_port().feedthrough().empty());
  auto ctx = f.CreateDefaultContext();
  ctx->SetTime(1.5);
  EXPECT_EQ(f.get_output_port().Eval(*ctx), Vec({1.5, -1.5}));
}

TEST(FunctionBlock, RejectsBadArguments) {
  auto fn = [](double, ConstVectorMap, Vector&) {};
  EXPECT_THAT(ErrorOf([&] { FunctionBlock(-1, 1, fn, true, "f"); }),
              HasSubstr("FunctionBlock 'f': parameter 'input_size' is -1; expected a size >= 0 (0: no input port)"));
  EXPECT_THAT(ErrorOf([&] { FunctionBlock(1, 0, fn, true, "f"); }),
              HasSubstr("FunctionBlock 'f': parameter 'output_size' is 0; expected a size > 0"));
  EXPECT_THAT(ErrorOf([] { FunctionBlock(1, 1, FunctionBlock::Function(), true, "f"); }),
              HasSubstr("FunctionBlock 'f': parameter 'f' is empty; expected a callable"));
}

// p = 2; from t = 0.5 on the function writes `wrong` entries (all ones).
FunctionBlock::Function WritesWrongSizeFromHalf(int wrong) {
  return [wrong](double t, ConstVectorMap u, Vector& y) {
    if (t < 0.5) {
      y[0] = u[0];
      y[1] = t;
    } else {
      y = Vector::Ones(wrong);
    }
  };
}

TEST(FunctionBlock, AWrongSizeWriteThrowsNamingTheBlock) {
  for (int wrong : {3, 1}) {
    SCOPED_TRACE(wrong);
    FunctionBlock f(1, 2, WritesWrongSizeFromHalf(wrong), true, "f");
    auto ctx = f.CreateDefaultContext();
    ctx->FixInputPortValue(f.u(), Vec({7.0}));
    ctx->SetTime(0.25);
    EXPECT_EQ(f.get_output_port().Eval(*ctx), Vec({7.0, 0.25}));
    ctx->SetTime(0.75);
    const std::string expected = "FunctionBlock 'f': the function wrote an output of size " +
                                 std::to_string(wrong) + "; expected 2 (at t = 0.75)";
    EXPECT_EQ(ErrorOf([&] { f.get_output_port().Eval(*ctx); }), expected);
    Vector y(2);
    EXPECT_EQ(ErrorOf([&] { f.CalcOutput(*ctx, f.y(), y); }), expected);
    // The context's storage is size p again: the next right-sized write works.
    ctx->SetTime(0.125);
    EXPECT_EQ(f.get_output_port().Eval(*ctx), Vec({7.0, 0.125}));
  }
  // Without feedthrough the same check applies.
  FunctionBlock g(0, 2, [](double, ConstVectorMap, Vector& y) { y.resize(5); }, false, "g");
  auto ctx = g.CreateDefaultContext();
  EXPECT_EQ(ErrorOf([&] { g.get_output_port().Eval(*ctx); }),
            "FunctionBlock 'g': the function wrote an output of size 5; expected 2 (at t = 0)");
}

TEST(FunctionBlock, AWrongSizeWriteStopsASimulationWithTheError) {
  for (int wrong : {3, 1}) {
    for (IntegratorKind kind : {IntegratorKind::kCvodeBdf, IntegratorKind::kArkodeErk}) {
      SCOPED_TRACE(std::to_string(wrong) + " " + to_string(kind));
      // clock (t) -> f -> integrator (size 2).
      DiagramBuilder b("d");
      auto* clock = b.AddSystem<TimeFunctionSource>(1, [](double t, VectorRef y) { y(0) = t; }, "clock");
      auto* f = b.AddSystem<FunctionBlock>(1, 2, WritesWrongSizeFromHalf(wrong), true, "f");
      auto* x = b.AddSystem<Integrator>(2, "x");
      b.Connect(clock->get_output_port(), f->get_input_port());
      b.Connect(f->get_output_port(), x->get_input_port());
      auto d = b.Build();
      SimulatorConfig config;
      config.integrator = kind;
      config.max_step = 0.01;
      Simulator sim(*d, config);
      const std::string msg = ErrorOf([&] { sim.AdvanceTo(1.0); });
      EXPECT_THAT(msg, HasSubstr("FunctionBlock 'f': the function wrote an output of size " +
                                 std::to_string(wrong) + "; expected 2 (at t = "))
          << msg;
      const double t = test::TimeIn(msg);
      EXPECT_GE(t, 0.5) << msg;
      EXPECT_LE(t, 0.5 + 0.011) << msg;  // within one (limited) step
    }
  }
}

// Van der Pol, x1' = x2, x2' = f(x1, x2) = mu (1 - x1^2) x2 - x1, with f a
// FunctionBlock reading [x1; x2] through a Mux.
std::unique_ptr<Diagram> VanDerPolWithFunction(double mu) {
  DiagramBuilder b("vdp");
  auto* x1 = b.AddSystem<Integrator>(Vec({2.0}), "x1");
  auto* x2 = b.AddSystem<Integrator>(Vec({0.0}), "x2");
  auto* mux = b.AddSystem<Mux>(std::vector<int>{1, 1}, "x");
  auto* f = b.AddSystem<FunctionBlock>(
      2, 1, [mu](double, ConstVectorMap x, Vector& y) { y[0] = mu * (1.0 - x[0] * x[0]) * x[1] - x[0]; }, true,
      "f");
  b.Connect(x2->get_output_port(), x1->get_input_port());
  b.Connect(x1->get_output_port(), mux->get_input_port(mux->u(0)));
  b.Connect(x2->get_output_port(), mux->get_input_port(mux->u(1)));
  b.Connect(mux->get_output_port(), f->get_input_port());
  b.Connect(f->get_output_port(), x2->get_input_port());
  return b.Build();
}

TEST(FunctionBlock, DiagramDerivativesDoNotAllocate) {
  const double mu = 1.5;
  auto d = VanDerPolWithFunction(mu);
  auto ctx = d->CreateDefaultContext();
  Vector xdot(2);
  d->CalcTimeDerivatives(*ctx, xdot);  // warm-up
  const long n = test::CountAllocations([&] {
    for (int i = 0; i < 1000; ++i) {
      ctx->get_mutable_continuous_state() << 1e-3 * i, -2.0;
      d->CalcTimeDerivatives(*ctx, xdot);
    }
  });
  EXPECT_EQ(n, 0);
  const double x1 = 0.999, x2 = -2.0;
  EXPECT_DOUBLE_EQ(xdot[0], x2);
  EXPECT_DOUBLE_EQ(xdot[1], mu * (1.0 - x1 * x1) * x2 - x1);
}

// The explicit and fixed-point integrators: the implicit ones allocate in
// their linear solver's setup whatever the blocks are (the primitive Van der
// Pol diagram of tests/support/vanderpol.h does the same).
TEST(FunctionBlock, SteppingADiagramWithAFunctionBlockDoesNotAllocate) {
  auto d = VanDerPolWithFunction(1.0);
  for (IntegratorKind kind : {IntegratorKind::kCvodeAdams, IntegratorKind::kArkodeErk}) {
    SimulatorConfig config;
    config.integrator = kind;
    Simulator sim(*d, config);
    sim.AdvanceTo(0.1);  // warm-up: creates the integrator
    const long steps_before = sim.stats().steps;
    EXPECT_EQ(test::CountAllocations([&] { sim.AdvanceTo(5.0); }), 0) << to_string(kind);
    EXPECT_GT(sim.stats().steps, steps_before + 5) << to_string(kind);
  }
  // The counter does see an allocation inside a function (a right-sized
  // vector swapped in: correct, but a heap block per call).
  FunctionBlock f(
      0, 1,
      [](double t, ConstVectorMap, Vector& y) {
        Vector fresh = Vector::Constant(1, t);
        y.swap(fresh);
      },
      true, "f");
  auto ctx = f.CreateDefaultContext();
  ctx->SetTime(3.0);
  if (test::kCountsMalloc) {
    EXPECT_GE(test::CountAllocations([&] { f.get_output_port().Eval(*ctx); }), 1);
  }
  EXPECT_EQ(f.get_output_port().Eval(*ctx), Vec({3.0}));
}

}  // namespace
}  // namespace blockwork
