// Builder and Build errors, each with its message checked; structure of a
// built diagram.
#include "support/error_of.h"
#include "support/port_names.h"
#include <blockwork/framework/diagram_builder.h>
#include "test_blocks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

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
  EXPECT_EQ(ErrorOf([&] { b.Connect("plnt.y", "ctrl.u0"); }),
            "Connect: diagram 'd' has no system named 'plnt'; valid systems: 'plant', 'ctrl'");
  EXPECT_EQ(ErrorOf([&] { b.Connect("plant.q", "ctrl.u0"); }),
            "Connect: system 'plant' of diagram 'd' has no output port 'q'; valid output ports: 'y'");
  EXPECT_EQ(ErrorOf([&] { b.Connect("plant.y", "ctrl.v"); }),
            "Connect: system 'ctrl' of diagram 'd' has no input port 'v'; valid input ports: 'u0'");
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

// The ports and the system of a removed block are freed memory: every call
// that takes them says so, naming them from the removal, and reads nothing
// (ASan would report a heap-use-after-free otherwise).
TEST(DiagramBuilder, PortsOfARemovedSystemAreRefusedBeforeTheyAreRead) {
  DiagramBuilder b("d");
  b.AddSystem<TestLag>("a", 1, -1.0);
  auto* k = b.AddSystem<TestGain>("k", 1, 2.0);
  const OutputPort& y = k->get_output_port();
  const InputPort& u = k->get_input_port();
  b.RemoveSystem("k");
  const std::string gone = "output port 'y0' of system 'k' was removed from the builder of diagram 'd'";
  EXPECT_EQ(ErrorOf([&] { b.Connect(y, b.GetInputPortByName("a.u")); }), "Connect: " + gone);
  EXPECT_EQ(ErrorOf([&] { b.Connect(b.GetOutputPortByName("a.y"), u); }),
            "Connect: input port 'u0' of system 'k' was removed from the builder of diagram 'd'");
  EXPECT_EQ(ErrorOf([&] { b.ExportOutput(y, "y"); }), "ExportOutput: " + gone);
  EXPECT_EQ(ErrorOf([&] { b.ExportInput(u, "u"); }),
            "ExportInput: input port 'u0' of system 'k' was removed from the builder of diagram 'd'");
  EXPECT_EQ(ErrorOf([&] { b.Disconnect(y, b.GetInputPortByName("a.u")); }), "Disconnect: " + gone);
  EXPECT_EQ(ErrorOf([&] { b.GetConnectedTargets(y); }), "GetConnectedTargets: " + gone);
  EXPECT_EQ(ErrorOf([&] { b.RemoveSystem(*k); }),
            "RemoveSystem: system 'k' was removed from the builder of diagram 'd'");
  // A new block may reuse the freed address: it is then the new block's.
  auto* k2 = b.AddSystem<TestGain>("k2", 1, 3.0);
  b.Connect(k2->get_output_port(), b.GetInputPortByName("a.u"));
  EXPECT_EQ(b.connections().size(), 1u);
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

// ---- listings and edits for ablations of a diagram built elsewhere --------------

using test::Names;

TEST(DiagramBuilder, ListsTheConnectionsOfASystemInBothDirections) {
  DiagramBuilder b("d");
  auto* a = b.AddSystem<TestLag>("a", 1, -1.0);
  b.AddSystem<TestGain>("k", 1, 2.0);
  b.AddSystem<TestGain>("k2", 1, 5.0);
  b.Connect("a.y", "k.u0");
  b.Connect("k.y0", "a.u");
  b.Connect("a.y", "k2.u0");
  EXPECT_EQ(b.name(), "d");
  EXPECT_EQ(b.GetSystemNames(), (std::vector<std::string>{"a", "k", "k2"}));
  EXPECT_EQ(Names(b.connections()), (std::vector<std::string>{"a.y -> k.u0", "k.y0 -> a.u", "a.y -> k2.u0"}));
  EXPECT_EQ(Names(b.GetConnections("k")), (std::vector<std::string>{"a.y -> k.u0", "k.y0 -> a.u"}));
  EXPECT_EQ(Names(b.GetConnections(*a)), (std::vector<std::string>{"a.y -> k.u0", "k.y0 -> a.u", "a.y -> k2.u0"}));
  EXPECT_EQ(b.GetConnectedSource("a.u"), &b.GetOutputPortByName("k.y0"));
  EXPECT_EQ(b.GetConnectedSource(b.GetInputPortByName("k2.u0")), &a->get_output_port("y"));
  EXPECT_EQ(Names(b.GetConnectedTargets(a->get_output_port("y"))), (std::vector<std::string>{"k.u0", "k2.u0"}));
  EXPECT_TRUE(b.GetConnectedTargets(b.GetOutputPortByName("k2.y0")).empty());
  // After an edit the listings follow.
  b.Disconnect("a.y", "k.u0");
  EXPECT_EQ(Names(b.GetConnections("k")), (std::vector<std::string>{"k.y0 -> a.u"}));
  EXPECT_EQ(b.GetConnectedSource("k.u0"), nullptr);
  b.RemoveSystem("k2");
  EXPECT_EQ(Names(b.GetConnections(*a)), (std::vector<std::string>{"k.y0 -> a.u"}));
  // Errors name the operation, the builder's diagram and the system.
  EXPECT_EQ(ErrorOf([&] { b.GetConnections("k2"); }),
            "GetConnections: diagram 'd' has no system named 'k2'; valid systems: 'a', 'k'");
  TestGain stranger("stranger", 1, 1.0);
  EXPECT_EQ(ErrorOf([&] { b.GetConnections(stranger); }),
            "GetConnections: the system is not in the builder of diagram 'd' (it was added to another builder, or never added)");
  EXPECT_EQ(ErrorOf([&] { b.GetConnectedSource("k.v"); }),
            "GetConnectedSource: system 'k' of diagram 'd' has no input port 'v'; valid input ports: 'u0'");
  EXPECT_EQ(ErrorOf([&] { b.GetOutputPortByName("k"); }),
            "GetOutputPortByName: 'k' is not of the form \"system.port\"");
  EXPECT_EQ(ErrorOf([&] { b.GetSystemByName("x"); }),
            "GetSystemByName: diagram 'd' has no system named 'x'; valid systems: 'a', 'k'");
}

// Gains g1, g2, g3 (2, 3 and 4) of `size`; g1 and g2 exported as one input
// 'u', g3 as `g3_input` unless empty, and the output of gain k exported as
// "y<k>" for each k in `outputs`.
struct ThreeGains {
  TestGain *g1, *g2, *g3;
};
ThreeGains AddThreeGains(DiagramBuilder& b, int size, const std::string& g3_input, std::vector<int> outputs) {
  ThreeGains g{b.AddSystem<TestGain>("g1", size, 2.0), b.AddSystem<TestGain>("g2", size, 3.0),
               b.AddSystem<TestGain>("g3", size, 4.0)};
  b.ExportInput(g.g1->get_input_port(), "u");
  b.ExportInput(g.g2->get_input_port(), "u");
  if (!g3_input.empty()) b.ExportInput(g.g3->get_input_port(), g3_input);
  const TestGain* gains[] = {g.g1, g.g2, g.g3};
  for (int k : outputs) b.ExportOutput(gains[k - 1]->get_output_port(), "y" + std::to_string(k));
  return g;
}

TEST(DiagramBuilder, ListsExportedInputsWithTargetsAndExportedOutputsWithSources) {
  DiagramBuilder b("d");
  auto [g1, g2, g3] = AddThreeGains(b, 2, "v", {2, 3});
  const auto& in = b.exported_inputs();
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].name, "u");
  EXPECT_EQ(Names(in[0].targets), (std::vector<std::string>{"g1.u0", "g2.u0"}));
  EXPECT_EQ(in[1].name, "v");
  EXPECT_EQ(Names(in[1].targets), (std::vector<std::string>{"g3.u0"}));
  const auto& out = b.exported_outputs();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].name, "y2");
  EXPECT_EQ(out[0].source, &g2->get_output_port());
  EXPECT_EQ(out[1].source, &g3->get_output_port());
  EXPECT_EQ(b.GetExportedInputName(g2->get_input_port()), std::optional<std::string>("u"));
  EXPECT_EQ(b.GetExportedInputName(g3->get_input_port()), std::optional<std::string>("v"));
  EXPECT_EQ(b.GetConnectedSource(g1->get_input_port()), nullptr);  // exported, not connected
  // A connection into an exported input is refused, naming what to undo.
  EXPECT_EQ(ErrorOf([&] { b.Connect("g3.y0", "g1.u0"); }),
            "Connect: input port 'u0' of system 'g1' is already exported as diagram input 'u' of diagram 'd' "
            "(DisconnectExportedInput it first)");
}

TEST(DiagramBuilder, UnexportInputLeavesItsTargetsUnconnectedAndRenumbersTheRest) {
  DiagramBuilder b("d");
  auto [g1, g2, g3] = AddThreeGains(b, 1, "v", {1, 2, 3});
  EXPECT_EQ(ErrorOf([&] { b.UnexportInput("w"); }),
            "UnexportInput: diagram 'd' exports no input named 'w'; exported inputs: 'u', 'v'");
  b.UnexportInput("u");
  ASSERT_EQ(b.exported_inputs().size(), 1u);
  EXPECT_EQ(b.exported_inputs()[0].name, "v");
  EXPECT_EQ(b.GetExportedInputName(g1->get_input_port()), std::nullopt);
  EXPECT_EQ(b.GetExportedInputName(g3->get_input_port()), std::optional<std::string>("v"));  // index rebuilt
  // The next export under v's name joins v, at its new index 0.
  b.AddSystem<TestGain>("g4", 1, 1.0);
  EXPECT_EQ(int(b.ExportInput(b.GetInputPortByName("g4.u0"), "v")), 0);
  // g1 and g2 are free: connect them, or Build lists them.
  b.Connect("g3.y0", "g1.u0");
  b.Connect("g3.y0", "g2.u0");
  auto d = b.Build();
  ASSERT_EQ(d->num_input_ports(), 1);
  EXPECT_EQ(d->get_input_port(InputPortIndex(0)).name(), "v");
  auto ctx = d->CreateDefaultContext();
  ctx->FixInputPortValue("v", Vector::Constant(1, 0.5));
  EXPECT_DOUBLE_EQ(d->get_output_port("y1").Eval(*ctx)(0), 2.0 * 4.0 * 0.5);
  EXPECT_DOUBLE_EQ(d->get_output_port("y2").Eval(*ctx)(0), 3.0 * 4.0 * 0.5);
}

TEST(DiagramBuilder, DisconnectExportedInputRemovesOneTarget) {
  DiagramBuilder b("d");
  auto [g1, g2, g3] = AddThreeGains(b, 1, "w", {1, 2});
  EXPECT_EQ(ErrorOf([&] { b.DisconnectExportedInput("u", "g3.u0"); }),
            "DisconnectExportedInput: diagram input 'u' of diagram 'd' does not feed input port 'u0' of system "
            "'g3'; it feeds 'g1.u0', 'g2.u0'");
  EXPECT_EQ(ErrorOf([&] { b.DisconnectExportedInput("x", "g3.u0"); }),
            "DisconnectExportedInput: diagram 'd' exports no input named 'x'; exported inputs: 'u', 'w'");
  EXPECT_EQ(ErrorOf([&] { b.DisconnectExportedInput("u", "g3.v"); }),
            "DisconnectExportedInput: system 'g3' of diagram 'd' has no input port 'v'; valid input ports: 'u0'");
  b.DisconnectExportedInput("u", g1->get_input_port());
  ASSERT_EQ(b.exported_inputs().size(), 2u);
  EXPECT_EQ(Names(b.exported_inputs()[0].targets), (std::vector<std::string>{"g2.u0"}));
  EXPECT_EQ(b.GetExportedInputName(g1->get_input_port()), std::nullopt);
  // g1 now reads g3 instead (g3 is fed by w).
  b.Connect("g3.y0", "g1.u0");
  // Removing the last target of w removes w (u, before it, keeps index 0).
  b.DisconnectExportedInput("w", "g3.u0");
  ASSERT_EQ(b.exported_inputs().size(), 1u);
  EXPECT_EQ(b.exported_inputs()[0].name, "u");
  b.Connect("g2.y0", "g3.u0");
  auto d = b.Build();
  ASSERT_EQ(d->num_input_ports(), 1);
  auto ctx = d->CreateDefaultContext();
  ctx->FixInputPortValue("u", Vector::Constant(1, 1.0));
  EXPECT_DOUBLE_EQ(d->get_output_port("y2").Eval(*ctx)(0), 3.0);
  EXPECT_DOUBLE_EQ(d->get_output_port("y1").Eval(*ctx)(0), 2.0 * 4.0 * 3.0);  // u -> g2 -> g3 -> g1
}

TEST(DiagramBuilder, UnexportAndRepointExportedOutputs) {
  DiagramBuilder b("d");
  auto* g1 = b.AddSystem<TestGain>("g1", 1, 2.0);
  auto* g2 = b.AddSystem<TestGain>("g2", 1, 3.0);
  b.AddSystem<TestGain>("wide", 2, 1.0);
  b.ExportInput(g1->get_input_port(), "u");
  b.ExportInput(g2->get_input_port(), "u");
  b.ExportInput(b.GetInputPortByName("wide.u0"), "w");
  b.ExportOutput(g1->get_output_port(), "a");
  b.ExportOutput(g1->get_output_port(), "y");
  b.ExportOutput(b.GetOutputPortByName("wide.y0"), "z");
  EXPECT_EQ(ErrorOf([&] { b.ExportOutput(g2->get_output_port(), "y"); }),
            "ExportOutput: diagram 'd' already exports an output named 'y' (output port 'y0' of system 'g1'); "
            "RepointExportedOutput changes its source");
  EXPECT_EQ(ErrorOf([&] { b.RepointExportedOutput("q", "g2.y0"); }),
            "RepointExportedOutput: diagram 'd' exports no output named 'q'; exported outputs: 'a', 'y', 'z'");
  EXPECT_EQ(ErrorOf([&] { b.RepointExportedOutput("y", "wide.y0"); }),
            "RepointExportedOutput: diagram output 'y' of diagram 'd' has size 1 (output port 'y0' of system "
            "'g1'), but output port 'y0' of system 'wide' has size 2; UnexportOutput and ExportOutput change its "
            "size");
  TestGain stranger("stranger", 1, 1.0);
  EXPECT_EQ(ErrorOf([&] { b.RepointExportedOutput("y", stranger.get_output_port()); }),
            "RepointExportedOutput: the output port belongs to no system of the builder of diagram 'd' (its system was added "
            "to another builder, or never added)");
  b.RepointExportedOutput("y", "g2.y0");
  ASSERT_EQ(b.exported_outputs().size(), 3u);
  EXPECT_EQ(b.exported_outputs()[1].name, "y");  // same name, same index
  EXPECT_EQ(b.exported_outputs()[1].source, &g2->get_output_port());
  EXPECT_EQ(ErrorOf([&] { b.UnexportOutput("q"); }),
            "UnexportOutput: diagram 'd' exports no output named 'q'; exported outputs: 'a', 'y', 'z'");
  b.UnexportOutput("a");
  EXPECT_EQ(b.exported_outputs()[0].name, "y");
  b.ExportOutput(g1->get_output_port(), "a");  // the name is free again
  auto d = b.Build();
  ASSERT_EQ(d->num_output_ports(), 3);
  EXPECT_EQ(d->get_output_port(OutputPortIndex(0)).name(), "y");
  EXPECT_EQ(d->get_output_port(OutputPortIndex(2)).name(), "a");
  auto ctx = d->CreateDefaultContext();
  ctx->FixInputPortValue("u", Vector::Constant(1, 1.0));
  ctx->FixInputPortValue("w", Vector::Zero(2));
  EXPECT_DOUBLE_EQ(d->get_output_port("y").Eval(*ctx)(0), 3.0);  // g2's now
  EXPECT_DOUBLE_EQ(d->get_output_port("a").Eval(*ctx)(0), 2.0);
}

TEST(DiagramBuilder, DisconnectErrorsNameDisconnectAndWhatFeedsTheInput) {
  DiagramBuilder b("d");
  b.AddSystem<TestLag>("a", 1, -1.0);
  auto* g = b.AddSystem<TestGain>("g", 1, 2.0);
  b.AddSystem<TestGain>("h", 1, 2.0);
  b.ExportInput(g->get_input_port(), "u");
  b.ExportOutput(g->get_output_port(), "y");
  b.Connect("g.y0", "a.u");
  // The exported input's name where a port is expected: the message is Disconnect's and says what 'u' is.
  EXPECT_EQ(ErrorOf([&] { b.Disconnect("u", "g.u0"); }),
            "Disconnect: 'u' is not of the form \"system.port\"; 'u' is an input that diagram 'd' exports "
            "(DisconnectExportedInput or UnexportInput edit it)");
  EXPECT_EQ(ErrorOf([&] { b.Disconnect("y", "a.u"); }),
            "Disconnect: 'y' is not of the form \"system.port\"; 'y' is an output that diagram 'd' exports "
            "(RepointExportedOutput or UnexportOutput edit it)");
  EXPECT_EQ(ErrorOf([&] { b.Disconnect("a.y", "g.u0"); }),
            "Disconnect: output port 'y' of system 'a' is not connected to input port 'u0' of system 'g'; it is "
            "fed by diagram input 'u' of diagram 'd' (DisconnectExportedInput removes that)");
  EXPECT_EQ(ErrorOf([&] { b.Disconnect("h.y0", "a.u"); }),
            "Disconnect: output port 'y0' of system 'h' is not connected to input port 'u' of system 'a'; it "
            "reads output port 'y0' of system 'g'");
  EXPECT_EQ(ErrorOf([&] { b.Disconnect("a.q", "a.u"); }),
            "Disconnect: system 'a' of diagram 'd' has no output port 'q'; valid output ports: 'y'");
  EXPECT_EQ(ErrorOf([&] { b.Disconnect("b.y", "a.u"); }),
            "Disconnect: diagram 'd' has no system named 'b'; valid systems: 'a', 'g', 'h'");
  TestGain stranger("stranger", 1, 1.0);
  EXPECT_EQ(ErrorOf([&] { b.Disconnect(stranger.get_output_port(), b.GetInputPortByName("a.u")); }),
            "Disconnect: the output port belongs to no system of the builder of diagram 'd' (its system was added to another "
            "builder, or never added)");
  EXPECT_EQ(ErrorOf([&] { b.RemoveSystem("zz"); }),
            "RemoveSystem: diagram 'd' has no system named 'zz'; valid systems: 'a', 'g', 'h'");
}

TEST(DiagramBuilder, EveryMethodThrowsAfterBuild) {
  DiagramBuilder b("d");
  auto* g = b.AddSystem<TestGain>("g", 1, 1.0);
  b.ExportInput(g->get_input_port(), "u");
  b.ExportOutput(g->get_output_port(), "y");
  auto d = b.Build();
  const std::vector<std::pair<std::string, std::function<void()>>> calls = {
      {"HasSystem", [&] { b.HasSystem("g"); }},
      {"GetSystemByName", [&] { b.GetSystemByName("g"); }},
      {"GetSystemNames", [&] { b.GetSystemNames(); }},
      {"GetOutputPortByName", [&] { b.GetOutputPortByName("g.y0"); }},
      {"GetInputPortByName", [&] { b.GetInputPortByName("g.u0"); }},
      {"connections", [&] { b.connections(); }},
      {"GetConnections", [&] { b.GetConnections("g"); }},
      {"GetConnectedSource", [&] { b.GetConnectedSource("g.u0"); }},
      {"GetConnectedTargets", [&] { b.GetConnectedTargets(g->get_output_port()); }},
      {"exported_inputs", [&] { b.exported_inputs(); }},
      {"exported_outputs", [&] { b.exported_outputs(); }},
      {"GetExportedInputName", [&] { b.GetExportedInputName(g->get_input_port()); }},
      {"Connect", [&] { b.Connect("g.y0", "g.u0"); }},
      {"Disconnect", [&] { b.Disconnect("g.y0", "g.u0"); }},
      {"RemoveSystem", [&] { b.RemoveSystem("g"); }},
      {"ExportInput", [&] { b.ExportInput(g->get_input_port(), "v"); }},
      {"ExportOutput", [&] { b.ExportOutput(g->get_output_port(), "z"); }},
      {"UnexportInput", [&] { b.UnexportInput("u"); }},
      {"DisconnectExportedInput", [&] { b.DisconnectExportedInput("u", "g.u0"); }},
      {"UnexportOutput", [&] { b.UnexportOutput("y"); }},
      {"RepointExportedOutput", [&] { b.RepointExportedOutput("y", "g.y0"); }},
      {"AddSystem", [&] { b.AddSystem<TestGain>("g2", 1, 1.0); }},
      {"Build", [&] { b.Build(); }}};
  for (const auto& [what, call] : calls)
    EXPECT_EQ(ErrorOf(call), what + ": the builder of diagram 'd' was already used by Build(); a builder is single-use");
}

}  // namespace
}  // namespace blockwork
