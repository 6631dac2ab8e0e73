// The public evaluation API: Calc... into the caller's storage, Eval...
// returning a view into the context, both computed from the context's
// current values, on a root context and on a leaf's subsystem context
// (where upstream outputs are computed first); and a leaf's events run on
// its own context.
#include <blockwork/framework/diagram_builder.h>

#include "framework/test_blocks.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork {
namespace {

using test::ErrorOf;
using test::TestGain;
using test::TestLag;
using ::testing::HasSubstr;

// in -> lag (x0 = 1, ẋ = -x + in) -> gain k = 3 -> lag2 (x0 = 2, ẋ = -2 x + u);
// the contexts fix in = 0.
struct Chain {
  std::unique_ptr<Diagram> diagram;
  const TestLag* lag{nullptr};
  const TestGain* gain{nullptr};
  const TestLag* lag2{nullptr};
};

Chain MakeChain() {
  Chain c;
  DiagramBuilder inner("inner");
  c.gain = inner.AddSystem<TestGain>("gain", 1, 3.0);
  c.lag2 = inner.AddSystem<TestLag>("lag2", 1, -2.0, 2.0);
  inner.Connect(c.gain->get_output_port(), c.lag2->get_input_port());
  inner.ExportInput(c.gain->get_input_port(), "u");
  inner.ExportOutput(c.lag2->get_output_port(), "y");
  DiagramBuilder outer("outer");
  c.lag = outer.AddSystem<TestLag>("lag", 1, -1.0, 1.0);
  auto* in = outer.AddSystem(inner.Build());
  outer.Connect(c.lag->get_output_port(), in->get_input_port("u"));
  outer.ExportInput(c.lag->get_input_port(), "in");
  outer.ExportOutput(in->get_output_port("y"), "y");
  c.diagram = outer.Build();
  return c;
}

std::unique_ptr<Context> ContextOf(const Chain& c) {
  auto root = c.diagram->CreateDefaultContext();
  root->FixInputPortValue("in", Vector::Zero(1));
  return root;
}

TEST(EvaluationApi, EvalOnASubsystemContextComputesUpstreamFirst) {
  Chain c = MakeChain();
  auto root = ContextOf(c);
  // Nothing was evaluated: the gain's buffer holds its initial 0, but Eval
  // computes the lag's output (1) and then the gain (3 * 1).
  const Context& gc = root->GetSubsystemContext(*c.gain);
  EXPECT_EQ(c.gain->get_output_port().Eval(gc)(0), 3.0);
  EXPECT_EQ(c.gain->get_input_port().Eval(gc)(0), 1.0);
  // A state change is seen at once: there is no cache to go stale.
  root->GetMutableSubsystemContext(*c.lag).get_mutable_continuous_state()(0) = 5.0;
  EXPECT_EQ(c.gain->get_output_port().Eval(gc)(0), 15.0);
  Vector out(1);
  c.gain->CalcOutput(gc, OutputPortIndex(0), out);
  EXPECT_EQ(out(0), 15.0);
}

TEST(EvaluationApi, EvalReturnsAViewIntoTheContext) {
  Chain c = MakeChain();
  auto root = ContextOf(c);
  const Context& gc = root->GetSubsystemContext(*c.gain);
  const ConstVectorMap y = c.gain->get_output_port().Eval(gc);
  EXPECT_EQ(y(0), 3.0);
  // The view shows the value the context holds: the next evaluation writes
  // the same storage.
  root->GetMutableSubsystemContext(*c.lag).get_mutable_continuous_state()(0) = 2.0;
  c.gain->get_output_port().Eval(gc);
  EXPECT_EQ(y(0), 6.0);
}

TEST(EvaluationApi, DerivativesOnASubsystemContextReadCurrentInputs) {
  Chain c = MakeChain();
  auto root = ContextOf(c);
  // lag2: ẋ = -2 x + u, x = 2, u = 3 * lag.x = 3.
  Vector xdot(1);
  c.lag2->CalcTimeDerivatives(root->GetSubsystemContext(*c.lag2), xdot);
  EXPECT_EQ(xdot(0), -4.0 + 3.0);
  root->GetMutableSubsystemContext(*c.lag).get_mutable_continuous_state()(0) = 4.0;
  c.lag2->CalcTimeDerivatives(root->GetSubsystemContext(*c.lag2), xdot);
  EXPECT_EQ(xdot(0), -4.0 + 12.0);
  // The whole diagram's derivatives: [lag, lag2] in leaves() order.
  Vector all(2);
  c.diagram->CalcTimeDerivatives(*root, all);
  EXPECT_EQ(all(0), -4.0);
  EXPECT_EQ(all(1), 8.0);
}

TEST(EvaluationApi, ExportedOutputOfTheRootContext) {
  Chain c = MakeChain();
  auto root = ContextOf(c);
  EXPECT_EQ(c.diagram->get_output_port("y").Eval(*root)(0), 2.0);  // lag2's state
}

TEST(EvaluationApi, StateOffsetsBySystemAtAnyDepth) {
  Chain c = MakeChain();
  const Diagram& d = *c.diagram;
  EXPECT_EQ(d.continuous_state_offset(*c.lag), 0);
  EXPECT_EQ(d.continuous_state_offset(*c.lag2), 1);
  EXPECT_EQ(d.continuous_state_offset(d.GetSubsystemByName("inner")), 1);  // gain and lag2
  EXPECT_EQ(d.continuous_state_offset(*c.gain), 1);  // no state of its own: where it would start
  TestLag stranger("stranger", 1, -1.0);
  EXPECT_THAT(ErrorOf([&] { d.continuous_state_offset(stranger); }),
              HasSubstr("system 'stranger' is not part of diagram 'outer'"));
  EXPECT_THAT(ErrorOf([&] { d.subsystem(2); }), HasSubstr("diagram 'outer' has no subsystem with index 2 (it has 2)"));
}

TEST(EvaluationApi, ContextOfAnotherSystemIsRefused) {
  Chain c = MakeChain();
  auto root = ContextOf(c);
  const Context& lc = root->GetSubsystemContext(*c.lag);
  EXPECT_THAT(ErrorOf([&] { c.gain->get_output_port().Eval(lc); }),
              HasSubstr("OutputPort::Eval: the context was created by system 'outer/lag', not by system "
                        "'outer/inner/gain'"));
  EXPECT_THAT(ErrorOf([&] { c.gain->get_input_port().Eval(*root); }), HasSubstr("InputPort::Eval"));
}

// A leaf with one of each event kind, to run them on its own context.
class Events : public LeafSystem {
 public:
  Events() : LeafSystem("events") {
    u_ = DeclareInputPort("u", 1);
    DeclareDiscreteState(Vector::Constant(1, 1.0));
    log_ = DeclareAbstractState(std::vector<double>{});
    DeclarePeriodicDiscreteUpdate(0.5, 0.0, [this](const Context& c, VectorRef next) {
      next(0) = 2.0 * next(0) + c.input(u_)(0);
    });
    DeclarePeriodicPublish(0.1, 0.0, [this](Context& c) {
      c.get_mutable_abstract_state<std::vector<double>>(log_).push_back(c.input(u_)(0));
    });
    DeclareWitnessFunction("above", CrossingDirection::kRising,
                           [this](const Context& c) { return c.input(u_)(0) - c.discrete_state()(0); },
                           [](Context& c) { c.get_mutable_discrete_state()(0) = -1.0; });
    DeclareInitializationEvent([](Context& c) { c.get_mutable_discrete_state()(0) = 10.0; });
  }
  const std::vector<double>& log(const Context& c) const { return c.get_abstract_state<std::vector<double>>(log_); }
  InputPortIndex u_;

 private:
  AbstractStateIndex log_;
};

TEST(EvaluationApi, LeafEventsOnTheirOwnContext) {
  Events e;
  auto c = e.CreateDefaultContext();
  c->FixInputPortValue(e.u_, Vector::Constant(1, 4.0));
  ASSERT_EQ(e.periodic_discrete_updates().size(), 1u);
  EXPECT_EQ(e.periodic_discrete_updates()[0].period, 0.5);
  EXPECT_EQ(e.publish_events()[0].period, 0.1);
  ASSERT_EQ(e.witness_functions().size(), 1u);
  EXPECT_EQ(e.witness_functions()[0].name, "above");
  EXPECT_EQ(e.num_initialization_events(), 1);

  Vector next(1);
  e.CalcDiscreteUpdate(*c, next);
  EXPECT_EQ(next(0), 2.0 * 1.0 + 4.0);
  EXPECT_EQ(c->discrete_state()(0), 1.0);  // Calc writes the caller's vector only
  EXPECT_EQ(e.CalcWitnessValue(*c, 0), 4.0 - 1.0);
  e.HandleWitness(*c, 0);
  EXPECT_EQ(c->discrete_state()(0), -1.0);
  e.Publish(*c);
  EXPECT_EQ(e.log(*c), std::vector<double>{4.0});
  e.RunInitializationEvents(*c);
  EXPECT_EQ(c->discrete_state()(0), 10.0);

  EXPECT_THAT(ErrorOf([&] { e.CalcWitnessValue(*c, 1); }),
              HasSubstr("CalcWitnessValue: system 'events' has no witness function with index 1 (it has 1)"));
  Vector wrong(2);
  EXPECT_THAT(ErrorOf([&] { e.CalcDiscreteUpdate(*c, wrong); }),
              HasSubstr("has 1 discrete states, but the vector for the next state has size 2"));
}

TEST(EvaluationApi, LeafEventsOnASubsystemContextSeeCurrentInputs) {
  DiagramBuilder b("d");
  auto* k = b.AddSystem<TestGain>("k", 1, 5.0);
  auto* e = b.AddSystem<Events>();
  b.Connect(k->get_output_port(), e->get_input_port());
  b.ExportInput(k->get_input_port(), "in");
  auto d = b.Build();
  auto root = d->CreateDefaultContext();
  root->FixInputPortValue("in", Vector::Constant(1, 2.0));
  // No evaluation ran before: the witness sees u = 5 * 2 computed on the spot.
  EXPECT_EQ(e->CalcWitnessValue(root->GetSubsystemContext(*e), 0), 10.0 - 1.0);
  e->Publish(root->GetMutableSubsystemContext(*e));
  EXPECT_EQ(e->log(root->GetSubsystemContext(*e)), std::vector<double>{10.0});
}

}  // namespace
}  // namespace blockwork
