// Contexts: fixed inputs, state segments, parameters, mix-up errors, nested
// diagrams evaluate like flat ones, and evaluation does not allocate.
#include "support/error_of.h"
#include <blockwork/framework/context.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/internal/access.h>
#include "test_blocks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "support/allocation_counter.h"

namespace blockwork {
namespace {

using test::TestGain;
using test::TestLag;
using ::testing::HasSubstr;

using test::ErrorOf;

class Scaled : public LeafSystem {
 public:
  Scaled() : LeafSystem("scaled") {
    u_ = DeclareInputPort("u", 2);
    k_ = DeclareNumericParameter("k", Vector::Constant(1, 2.0));
    DeclareVectorOutputPort("y", 2, Feedthrough::On({u_}), &Scaled::CalcY);
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.numeric_parameter(k_)(0) * c.input(u_); }
  InputPortIndex u_;
  ParameterIndex k_;
};

TEST(Context, FixedInputsParametersAndErrors) {
  Scaled s;
  auto ctx = s.CreateDefaultContext();
  EXPECT_EQ(ErrorOf([&] { s.get_output_port("y").Eval(*ctx); }),
            "input port 'u' of system 'scaled' is not connected and has no fixed value (use FixInputPortValue)");
  EXPECT_THAT(ErrorOf([&] { ctx->FixInputPortValue("u", Vector::Zero(3)); }),
              HasSubstr("input port 'u' of system 'scaled' has size 2, but the value has size 3"));
  ctx->FixInputPortValue("u", Vector::Constant(2, 1.5));
  EXPECT_DOUBLE_EQ(s.get_output_port("y").Eval(*ctx)(1), 3.0);
  ctx->get_mutable_numeric_parameter(s.GetParameterIndex("k"))(0) = -1.0;
  EXPECT_DOUBLE_EQ(s.get_output_port("y").Eval(*ctx)(0), -1.5);
  EXPECT_THAT(ErrorOf([&] { s.GetParameterIndex("gain"); }), HasSubstr("valid parameters: 'k'"));
}

// Every index a user can pass is checked: a named error, never a read past
// the end (output_buffer, once public, is internal now).
TEST(Context, EveryIndexAUserCanPassIsChecked) {
  Scaled s;
  auto ctx = s.CreateDefaultContext();
  for (int bad : {-1, 1, 9}) {
    const std::string i = std::to_string(bad);
    EXPECT_EQ(ErrorOf([&] { ctx->input(InputPortIndex(bad)); }),
              "input: system 'scaled' has no input port with index " + i + " (it has 1)");
    EXPECT_EQ(ErrorOf([&] { ctx->has_input_value(InputPortIndex(bad)); }),
              "input: system 'scaled' has no input port with index " + i + " (it has 1)");
    EXPECT_THAT(ErrorOf([&] { ctx->FixInputPortValue(InputPortIndex(bad), Vector::Zero(2)); }),
                HasSubstr("has no input port with index " + i));
    EXPECT_THAT(ErrorOf([&] { ctx->numeric_parameter(ParameterIndex(bad)); }),
                HasSubstr("system 'scaled' has no parameter with index " + i));
    EXPECT_THAT(ErrorOf([&] { ctx->get_mutable_numeric_parameter(ParameterIndex(bad)); }),
                HasSubstr("has no parameter with index " + i));
    EXPECT_THAT(ErrorOf([&] { ctx->get_abstract_state<int>(AbstractStateIndex(bad)); }),
                HasSubstr("has no abstract state with index " + i));
    EXPECT_THAT(ErrorOf([&] { ctx->cache<int>(CacheIndex(bad)); }), HasSubstr("has no cache entry with index " + i));
    Vector out(2);
    EXPECT_THAT(ErrorOf([&] { s.CalcOutput(*ctx, OutputPortIndex(bad), out); }),
                HasSubstr("has no output port with index " + i));
    EXPECT_THAT(ErrorOf([&] { s.numeric_parameter_name(ParameterIndex(bad)); }),
                HasSubstr("has no parameter with index " + i));
  }
}

TEST(Context, AbstractStateReadAsAnotherTypeIsANamedError) {
  class Holder : public LeafSystem {
   public:
    Holder() : LeafSystem("holder") { index_ = DeclareAbstractState(std::string("log")); }
    AbstractStateIndex index_;
  } h;
  auto ctx = h.CreateDefaultContext();
  EXPECT_EQ(ctx->get_abstract_state<std::string>(h.index_), "log");
  EXPECT_EQ(ErrorOf([&] { ctx->get_abstract_state<double>(h.index_); }),
            "abstract state: abstract state 0 of system 'holder' holds a different type than the one it was read as");
  EXPECT_EQ(ErrorOf([&] { ctx->get_mutable_abstract_state<int>(h.index_); }),
            "abstract state: abstract state 0 of system 'holder' holds a different type than the one it was read as");
}

TEST(Context, ContextFromAnotherSystemIsDiagnosed) {
  DiagramBuilder b("d");
  auto* lag = b.AddSystem<TestLag>("lag", 1, -1.0);
  b.ExportInput(lag->get_input_port("u"), "u");
  auto d = b.Build();
  auto dctx = d->CreateDefaultContext();
  Vector xdot(1);
  EXPECT_THAT(ErrorOf([&] { lag->CalcTimeDerivatives(*dctx, xdot); }),
              HasSubstr("CalcTimeDerivatives: the context was created by system 'd', not by system 'd/lag'; for a "
                        "block inside a diagram pass diagram_context.GetSubsystemContext(block)"));
  TestGain other("other", 1, 1.0);
  EXPECT_THAT(ErrorOf([&] { dctx->GetSubsystemContext(other); }),
              HasSubstr("system 'other' is not part of system 'd'"));
  // The right context works and sees the diagram's fixed input.
  dctx->FixInputPortValue("u", Vector::Constant(1, 4.0));
  lag->CalcTimeDerivatives(dctx->GetSubsystemContext(*lag), xdot);
  EXPECT_DOUBLE_EQ(xdot(0), -1.0 + 4.0);
}

TEST(Context, CloneCopiesValuesIndependently) {
  TestLag lag("lag", 2, -1.0);
  auto ctx = lag.CreateDefaultContext();
  ctx->FixInputPortValue("u", Vector::Constant(2, 1.0));
  ctx->get_mutable_continuous_state()(1) = 7.0;
  ctx->SetTime(0.25);
  auto copy = ctx->Clone();
  ctx->get_mutable_continuous_state()(1) = 0.0;
  EXPECT_EQ(copy->continuous_state()(1), 7.0);
  EXPECT_EQ(copy->time(), 0.25);
  EXPECT_EQ(copy->input(InputPortIndex(0))(0), 1.0);
}

// A chain lag -> gain -> lag -> gain ... closed around, built flat or nested.
std::unique_ptr<Diagram> MakeChain(bool nested) {
  auto stage = [](int i) {
    DiagramBuilder sb("stage" + std::to_string(i));
    auto* lag = sb.AddSystem<TestLag>("lag", 2, -1.0 - i, 1.0 + i);
    auto* g = sb.AddSystem<TestGain>("g", 2, 0.5);
    sb.Connect(lag->get_output_port(), g->get_input_port());
    sb.ExportInput(lag->get_input_port(), "u");
    sb.ExportOutput(g->get_output_port(), "y");
    return sb.Build();
  };
  DiagramBuilder b(nested ? "nested" : "flat");
  const int n = 4;
  for (int i = 0; i < n; ++i) {
    if (nested) {
      b.AddSystem(stage(i));
    } else {
      b.AddSystem<TestLag>("lag" + std::to_string(i), 2, -1.0 - i, 1.0 + i);
      b.AddSystem<TestGain>("g" + std::to_string(i), 2, 0.5);
      b.Connect("lag" + std::to_string(i) + ".y", "g" + std::to_string(i) + ".u0");
    }
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if (nested)
      b.Connect("stage" + std::to_string(i) + ".y", "stage" + std::to_string(j) + ".u");
    else
      b.Connect("g" + std::to_string(i) + ".y0", "lag" + std::to_string(j) + ".u");
  }
  return b.Build();
}

TEST(Context, NestedDiagramEvaluatesLikeItsFlatTwin) {
  auto flat = MakeChain(false);
  auto nested = MakeChain(true);
  ASSERT_EQ(flat->num_continuous_states(), 8);
  ASSERT_EQ(nested->num_continuous_states(), 8);
  auto cf = flat->CreateDefaultContext();
  auto cn = nested->CreateDefaultContext();
  for (int i = 0; i < 8; ++i) cf->get_mutable_continuous_state()(i) = cn->get_mutable_continuous_state()(i) = 0.1 * i - 0.3;
  Vector df(8), dn(8);
  flat->CalcTimeDerivatives(*cf, df);
  nested->CalcTimeDerivatives(*cn, dn);
  EXPECT_EQ(df, dn);  // bit-identical: same arithmetic in the same order
  // Stage 1's lag reads stage 0's gain: x1' = -(2) x1 + 0.5 x0.
  EXPECT_NEAR(dn(2), -2.0 * (0.1 * 2 - 0.3) + 0.5 * (0.1 * 0 - 0.3), 1e-15);
  EXPECT_EQ(nested->GetSystemByPath("stage2/lag").path_name(), "nested/stage2/lag");
  // FindSystemByPath: the same system, or nullptr where GetSystemByPath throws.
  EXPECT_EQ(nested->FindSystemByPath("stage2/lag"), &nested->GetSystemByPath("stage2/lag"));
  EXPECT_EQ(nested->FindSystemByPath("stage2"), &nested->GetSystemByPath("stage2"));
  for (const char* missing : {"stage9", "stage2/none", "stage2/lag/deeper", "", "stage2/", "/stage2"}) {
    EXPECT_EQ(nested->FindSystemByPath(missing), nullptr) << missing;
    EXPECT_THROW(nested->GetSystemByPath(missing), Error) << missing;
  }
}

TEST(Context, EvaluationDoesNotAllocate) {
  auto nested = MakeChain(true);
  auto ctx = nested->CreateDefaultContext();
  Vector xdot(nested->num_continuous_states());
  nested->CalcTimeDerivatives(*ctx, xdot);  // warm-up
  const long during = test::CountAllocations([&] {
    for (int k = 0; k < 1000; ++k) {
      ctx->SetTime(1e-3 * k);
      nested->CalcTimeDerivatives(*ctx, xdot);
      internal::SystemAccess::CalcAllOutputs(*nested, *ctx);
    }
  });
  EXPECT_EQ(during, 0);
  // The counter sees both kinds of allocation it must catch.
  static std::unique_ptr<int> escaped_int;
  static Vector escaped_vector;
  EXPECT_GE(test::CountAllocations([] { escaped_int = std::make_unique<int>(1); }), 1);
  if (test::kCountsMalloc) {
    EXPECT_GE(test::CountAllocations([] { escaped_vector = Vector::Zero(100); }), 1);
  }
}

}  // namespace
}  // namespace blockwork
