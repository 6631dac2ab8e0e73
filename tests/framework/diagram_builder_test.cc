// Builder and Build errors, each with its message checked; structure of a
// built diagram.
#include "support/error_of.h"
#include <blockwork/framework/diagram_builder.h>
#include "test_blocks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace blockwork {
namespace {

using test::TestGain;
using test::TestLag;
using test::TestSplit;
using ::testing::HasSubstr;

using test::ErrorOf;

TEST(DiagramBuilder, SizeMismatchNamesBothEnds) {
  DiagramBuilder b("d");
  auto* plant = b.AddSystem<TestLag>("plant", 2, -1.0);
  auto* ctrl = b.AddSystem<TestGain>("ctrl", 3, 1.0);
  EXPECT_EQ(ErrorOf([&] { b.Connect(plant->get_output_port("y"), ctrl->get_input_port("u0")); }),
            "Connect: output port 'y' of system 'plant' (size 2) does not match input port 'u0' of system "
            "'ctrl' (size 3)");
}

TEST(DiagramBuilder, InputConnectedTwice) {
  DiagramBuilder b("d");
  b.AddSystem<TestLag>("a", 1, -1.0);
  b.AddSystem<TestLag>("b", 1, -1.0);
  b.AddSystem<TestGain>("k", 1, 1.0);
  b.Connect("a.y", "k.u0");
  EXPECT_THAT(ErrorOf([&] { b.Connect("b.y", "k.u0"); }),
              HasSubstr("input port 'u0' of system 'k' is already connected to output port 'y' of system 'a'"));
}

TEST(DiagramBuilder, DuplicateAndUnknownNamesListValidOnes) {
  DiagramBuilder b("d");
  b.AddSystem<TestLag>("plant", 1, -1.0);
  EXPECT_THAT(ErrorOf([&] { b.AddSystem<TestGain>("plant", 1, 1.0); }),
              HasSubstr("already has a system named 'plant'"));
  b.AddSystem<TestGain>("ctrl", 1, 1.0);
  EXPECT_THAT(ErrorOf([&] { b.Connect("plnt.y", "ctrl.u0"); }),
              HasSubstr("has no system named 'plnt'; valid systems: 'plant', 'ctrl'"));
  EXPECT_THAT(ErrorOf([&] { b.Connect("plant.q", "ctrl.u0"); }),
              HasSubstr("system 'plant' has no output port 'q'; valid output ports: 'y'"));
  EXPECT_THAT(ErrorOf([&] { b.Connect("plant", "ctrl.u0"); }), HasSubstr("is not of the form \"system.port\""));
}

TEST(DiagramBuilder, UnconnectedInputsAreAllListed) {
  DiagramBuilder b("d");
  b.AddSystem<TestLag>("a", 1, -1.0);
  b.AddSystem<TestSplit>("s");
  EXPECT_EQ(ErrorOf([&] { b.Build(); }),
            "Build: diagram 'd' has 3 unconnected input port(s): 'a.u', 's.u0', 's.u1'; connect each one or "
            "export it with ExportInput");
}

TEST(DiagramBuilder, EmptyDiagramAndSingleUse) {
  DiagramBuilder empty("nothing");
  EXPECT_THAT(ErrorOf([&] { empty.Build(); }), HasSubstr("diagram 'nothing' is empty"));
  DiagramBuilder b("d");
  auto* a = b.AddSystem<TestLag>("a", 1, -1.0);
  b.ExportInput(a->get_input_port("u"));
  auto d = b.Build();
  EXPECT_THAT(ErrorOf([&] { b.AddSystem<TestGain>("g", 1, 1.0); }), HasSubstr("single-use"));
  EXPECT_THAT(ErrorOf([&] { b.Build(); }), HasSubstr("single-use"));
}

TEST(DiagramBuilder, AlgebraicLoopReportedPortByPort) {
  DiagramBuilder b("loop");
  b.AddSystem<TestGain>("ctrl", 1, 1.0);
  b.AddSystem<TestGain>("plant", 1, 1.0);
  b.Connect("ctrl.y0", "plant.u0");
  b.Connect("plant.y0", "ctrl.u0");
  const std::string msg = ErrorOf([&] { b.Build(); });
  EXPECT_THAT(msg, HasSubstr("Build: diagram 'loop' has an algebraic loop: "));
  // The cycle may start anywhere; it must list all four ports in order.
  const bool a = msg.find("ctrl.u0 -> ctrl.y0 -> plant.u0 -> plant.y0 -> ctrl.u0") != std::string::npos;
  const bool c = msg.find("plant.u0 -> plant.y0 -> ctrl.u0 -> ctrl.y0 -> plant.u0") != std::string::npos;
  EXPECT_TRUE(a || c) << msg;
}

TEST(DiagramBuilder, PerPortFeedthroughAvoidsFalseLoop) {
  // s.y1 does not read any input, so s.y1 -> s.u1 is not a loop even though
  // the block-level view "every input feeds every output" would say so.
  DiagramBuilder b("d");
  b.AddSystem<TestSplit>("s");
  b.AddSystem<TestGain>("k", 1, 2.0);
  b.Connect("s.y1", "k.u0");
  b.Connect("k.y0", "s.u1");
  b.Connect("s.y1", "s.u0");
  auto d = b.Build();
  auto ctx = d->CreateDefaultContext();
  const System& k = d->GetSubsystemByName("k");
  const System& s = d->GetSubsystemByName("s");
  EXPECT_EQ(k.get_output_port(OutputPortIndex(0)).Eval(ctx->GetSubsystemContext(k))(0), 6.0);
  EXPECT_EQ(s.get_output_port(OutputPortIndex(0)).Eval(ctx->GetSubsystemContext(s))(0), 3.0);
}

TEST(DiagramBuilder, LoopThroughNestedDiagramIsFound) {
  // The inner diagram passes its input straight to its output; a loop around
  // it in the outer diagram is a real algebraic loop.
  DiagramBuilder ib("inner");
  auto* g = ib.AddSystem<TestGain>("g", 1, 1.0);
  ib.ExportInput(g->get_input_port(), "in");
  ib.ExportOutput(g->get_output_port(), "out");
  auto inner = ib.Build();
  EXPECT_EQ(inner->get_output_port("out").feedthrough().size(), 1u);
  DiagramBuilder b("outer");
  b.AddSystem(std::move(inner));
  b.AddSystem<TestGain>("h", 1, 1.0);
  b.Connect("inner.out", "h.u0");
  b.Connect("h.y0", "inner.in");
  EXPECT_THAT(ErrorOf([&] { b.Build(); }), HasSubstr("inner/g.u0 -> inner/g.y0 -> h.u0 -> h.y0 -> inner/g.u0"));
}

TEST(DiagramBuilder, DisconnectAndRemoveSystemForAblations) {
  DiagramBuilder b("d");
  b.AddSystem<TestLag>("a", 1, -1.0);
  b.AddSystem<TestGain>("k", 1, 2.0);
  b.AddSystem<TestGain>("k2", 1, 5.0);
  b.Connect("a.y", "k.u0");
  b.Connect("k.y0", "a.u");
  EXPECT_THAT(ErrorOf([&] { b.Disconnect("a.y", "k2.u0"); }),
              HasSubstr("output port 'y' of system 'a' is not connected to input port 'u0' of system 'k2'"));
  b.Connect("a.y", "k2.u0");
  b.RemoveSystem("k2");
  b.Disconnect("k.y0", "a.u");
  b.ExportInput(b.GetInputPortByName("a.u"), "u");
  auto d = b.Build();
  EXPECT_EQ(d->num_subsystems(), 2);
  EXPECT_EQ(d->num_input_ports(), 1);
  auto ctx = d->CreateDefaultContext();
  ctx->FixInputPortValue("u", Vector::Constant(1, 0.5));
  Vector xdot(1);
  d->CalcTimeDerivatives(*ctx, xdot);
  EXPECT_DOUBLE_EQ(xdot(0), -1.0 + 0.5);
}

TEST(DiagramBuilder, OneOutputFeedsManyInputsAndOneExportFeedsMany) {
  DiagramBuilder b("d");
  auto* g1 = b.AddSystem<TestGain>("g1", 2, 2.0);
  auto* g2 = b.AddSystem<TestGain>("g2", 2, 3.0);
  auto* g3 = b.AddSystem<TestGain>("g3", 2, 4.0);
  b.ExportInput(g1->get_input_port(), "u");
  b.ExportInput(g2->get_input_port(), "u");
  b.Connect(g1->get_output_port(), g3->get_input_port());
  b.ExportOutput(g2->get_output_port(), "y2");
  b.ExportOutput(g3->get_output_port(), "y3");
  auto d = b.Build();
  ASSERT_EQ(d->num_input_ports(), 1);
  auto ctx = d->CreateDefaultContext();
  ctx->FixInputPortValue(InputPortIndex(0), Vector::Constant(2, 1.5));
  EXPECT_DOUBLE_EQ(d->get_output_port("y2").Eval(*ctx)(1), 4.5);
  EXPECT_DOUBLE_EQ(d->get_output_port("y3").Eval(*ctx)(0), 12.0);
}

}  // namespace
}  // namespace blockwork
