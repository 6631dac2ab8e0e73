// CalcTimeDerivatives evaluates only what the derivatives depend on;
// EvalOutputsNotNeededByDerivatives evaluates the rest.
#include <blockwork/framework/diagram.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/leaf_system.h>
#include "test_blocks.h"

#include <gtest/gtest.h>

namespace blockwork {
namespace {

// y = 2 u, counting its evaluations (test-only mutable counter).
class CountingGain : public LeafSystem {
 public:
  explicit CountingGain(std::string name) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort("u", 1);
    DeclareVectorOutputPort("y", 1, Feedthrough::On({u_}), &CountingGain::CalcY);
  }
  mutable int calls = 0;

 private:
  void CalcY(const Context& c, VectorRef y) const {
    ++calls;
    y(0) = 2.0 * c.input(u_)(0);
  }
  InputPortIndex u_;
};

// lag (ẋ = -x + fed.y) ; lag.y -> fed -> lag.u  (needed by the derivatives)
//                       lag.y -> side          (read by nobody with state)
struct Plan {
  std::unique_ptr<Diagram> diagram;
  const CountingGain* fed;
  const CountingGain* side;
};
Plan Make() {
  DiagramBuilder b("plan");
  auto* lag = b.AddSystem<test::TestLag>("lag", 1, -1.0, 3.0);
  auto* fed = b.AddSystem<CountingGain>("fed");
  auto* side = b.AddSystem<CountingGain>("side");
  b.Connect(lag->get_output_port(), fed->get_input_port());
  b.Connect(fed->get_output_port(), lag->get_input_port("u"));
  b.Connect(lag->get_output_port(), side->get_input_port());
  b.ExportOutput(side->get_output_port(), "side");
  return {b.Build(), fed, side};
}

TEST(EvaluationPlan, DerivativesSkipOutputsNoStateDependsOn) {
  Plan p = Make();
  auto ctx = p.diagram->CreateDefaultContext();
  Vector xdot(1);
  p.diagram->CalcTimeDerivatives(*ctx, xdot);
  EXPECT_DOUBLE_EQ(xdot(0), -3.0 + 6.0);
  EXPECT_EQ(p.fed->calls, 1);
  EXPECT_EQ(p.side->calls, 0);  // only the exported output reads it
  EXPECT_DOUBLE_EQ(internal::ContextAccess::output_buffer(*ctx, OutputPortIndex(0))(0), 0.0);  // not evaluated yet

  internal::SystemAccess::CalcOutputsNotNeededByDerivatives(*p.diagram, *ctx);
  EXPECT_EQ(p.fed->calls, 1);
  EXPECT_EQ(p.side->calls, 1);
  EXPECT_DOUBLE_EQ(internal::ContextAccess::output_buffer(*ctx, OutputPortIndex(0))(0), 6.0);

  internal::SystemAccess::CalcAllOutputs(*p.diagram, *ctx);
  EXPECT_EQ(p.fed->calls, 2);
  EXPECT_EQ(p.side->calls, 2);
}

TEST(EvaluationPlan, ForALoneLeafTheOutputsAreAllNotNeeded) {
  test::TestLag lag("lag", 1, -1.0, 5.0);
  auto ctx = lag.CreateDefaultContext();
  internal::SystemAccess::CalcOutputsNotNeededByDerivatives(lag, *ctx);
  EXPECT_DOUBLE_EQ(internal::ContextAccess::output_buffer(*ctx, OutputPortIndex(0))(0), 5.0);
}

// A stateless leaf with a witness function on its input.
class Watch : public LeafSystem {
 public:
  Watch() : LeafSystem("watch") {
    auto u = DeclareInputPort("u", 1);
    DeclareWitnessFunction("crossing", CrossingDirection::kBoth,
                           [u](const Context& c) { return c.input(u)(0) - 1.0; }, [](Context&) {});
  }
};

TEST(EvaluationPlan, WitnessesEvaluateOnlyWhatTheirLeavesRead) {
  // lag -> fed -> watch (witness) ; lag -> side (nobody with a witness)
  DiagramBuilder b("w");
  auto* lag = b.AddSystem<test::TestLag>("lag", 1, -1.0, 3.0);
  auto* fed = b.AddSystem<CountingGain>("fed");
  auto* side = b.AddSystem<CountingGain>("side");
  auto* watch = b.AddSystem<Watch>();
  b.Connect(lag->get_output_port(), fed->get_input_port());
  b.Connect(fed->get_output_port(), watch->get_input_port());
  b.Connect(lag->get_output_port(), side->get_input_port());
  b.Connect(side->get_output_port(), lag->get_input_port("u"));
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  internal::SystemAccess::CalcOutputsNeededByWitnesses(*d, *ctx);
  EXPECT_EQ(fed->calls, 1);
  EXPECT_EQ(side->calls, 0);
  EXPECT_DOUBLE_EQ(internal::LeafSystemAccess::witness_guard(*watch, 0)(ctx->GetSubsystemContext(*watch)), 6.0 - 1.0);
  // The derivatives need `side`, not `fed`.
  Vector xdot(1);
  d->CalcTimeDerivatives(*ctx, xdot);
  EXPECT_EQ(fed->calls, 1);
  EXPECT_EQ(side->calls, 1);
  EXPECT_DOUBLE_EQ(xdot(0), -3.0 + 6.0);
}

// A witness whose guard declares that it reads input u only (not v).
class WatchU : public LeafSystem {
 public:
  WatchU() : LeafSystem("watch_u") {
    u_ = DeclareInputPort("u", 1);
    DeclareInputPort("v", 1);
    DeclareWitnessFunction("crossing", CrossingDirection::kBoth, Feedthrough::On({u_}),
                           [this](const Context& c) { return c.input(u_)(0) - 1.0; }, [](Context&) {});
  }
  InputPortIndex u_;
};

TEST(EvaluationPlan, AWitnessThatDeclaresItsInputsEvaluatesOnlyThose) {
  // lag -> fed -> watch_u.u (read by the guard) ; lag -> side -> watch_u.v (not read)
  DiagramBuilder b("w");
  auto* lag = b.AddSystem<test::TestLag>("lag", 1, -1.0, 3.0);
  auto* fed = b.AddSystem<CountingGain>("fed");
  auto* side = b.AddSystem<CountingGain>("side");
  auto* watch = b.AddSystem<WatchU>();
  b.Connect(lag->get_output_port(), fed->get_input_port());
  b.Connect(fed->get_output_port(), watch->get_input_port("u"));
  b.Connect(lag->get_output_port(), side->get_input_port());
  b.Connect(side->get_output_port(), watch->get_input_port("v"));
  b.Connect(lag->get_output_port(), lag->get_input_port("u"));
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  internal::SystemAccess::CalcOutputsNeededByWitnesses(*d, *ctx);
  EXPECT_EQ(fed->calls, 1);
  EXPECT_EQ(side->calls, 0);  // upstream of the block, but not of what the guard reads
  EXPECT_DOUBLE_EQ(internal::LeafSystemAccess::witness_guard(*watch, 0)(ctx->GetSubsystemContext(*watch)), 6.0 - 1.0);
  EXPECT_TRUE(watch->witness_functions()[0].reads_declared);
  ASSERT_EQ(watch->witness_functions()[0].inputs.size(), 1u);
  EXPECT_EQ(watch->witness_functions()[0].inputs[0], watch->u_);
}

TEST(EvaluationPlan, AWitnessCannotDeclareAnInputTheBlockDoesNotHave) {
  class Bad : public LeafSystem {
   public:
    Bad() : LeafSystem("bad") {
      DeclareInputPort("u", 1);
      DeclareWitnessFunction("crossing", CrossingDirection::kBoth, Feedthrough::On({InputPortIndex(1)}),
                             [](const Context&) { return 0.0; }, [](Context&) {});
    }
  };
  try {
    Bad bad;
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("DeclareWitnessFunction: witness 'crossing' of system 'bad'"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("input index 1, but the system has 1 input ports"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace blockwork
