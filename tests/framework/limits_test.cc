// The name rule and the size and depth limits (framework/limits.h): a bad
// name or an absurd size is a named error before anything is allocated.
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/limits.h>

#include "framework/test_blocks.h"
#include "support/allocation_counter.h"
#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>

namespace blockwork {
namespace {

using test::ErrorOf;
using test::TestGain;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(NameRule, RefusesWhatPathsReserveAndWhatMessagesCannotShow) {
  const std::string rule = " (a name is 1 to 255 bytes of UTF-8";
  struct Case {
    std::string name, why;
  };
  const std::vector<Case> refused = {
      {"a.b", "it contains '.'"},           {"a/b", "it contains '/'"},
      {"a[0]", "it contains '['"},          {"a]", "it contains ']'"},
      {"a,b", "it contains ','"},           {"a->b", "it contains '->'"},
      {"a b", "it contains whitespace"},    {"a\tb", "it contains a control character"},
      {"a\nb", "it contains a control character"}, {"a\x7f", "it contains a control character"},
      {"a\xc2\xa0" "b", "it contains whitespace"},  // U+00A0, no-break space
      {"q'x", "it contains a quote"},       {"q\"x", "it contains a quote"},
      {"q`x", "it contains a quote"},       {"bad\xff", "it is not valid UTF-8 (at byte 3)"},
      {"\xc0\x80", "it is not valid UTF-8 (at byte 0)"},  // overlong NUL
      {"\xed\xa0\x80", "it is not valid UTF-8 (at byte 0)"},  // a surrogate
  };
  for (const Case& c : refused) {
    const std::string error = ErrorOf([&] { CheckName(c.name, "Test: the system"); });
    EXPECT_THAT(error, StartsWith("Test: the system name '")) << c.name;
    EXPECT_THAT(error, HasSubstr("' is invalid: " + c.why + rule)) << c.name;
  }
  // Control characters and invalid bytes are shown escaped, not raw.
  EXPECT_THAT(ErrorOf([] { CheckName("a\nb", "T"); }), HasSubstr("T name 'a\\x0ab' is invalid"));
  EXPECT_THAT(ErrorOf([] { CheckName("", "T"); }), StartsWith("T name is empty (a name is 1 to 255 bytes"));
  EXPECT_THAT(ErrorOf([] { CheckName(std::string(256, 'a'), "T"); }), HasSubstr("it is 256 bytes long"));
  for (const std::string& ok : std::vector<std::string>{"arm", "u0", "tau_j_meas", "a-b", "x>y", "odd{1}|<2>", "τ_j",
                                                        "μ̂", std::string(255, 'a')})
    EXPECT_EQ(ErrorOf([&] { CheckName(ok, "T"); }), "(no error)") << ok;
}

TEST(NameRule, AppliesToSystemsPortsExportsParametersAndDiagrams) {
  class Named : public LeafSystem {
   public:
    Named(std::string name, std::string port, std::string parameter) : LeafSystem(std::move(name)) {
      DeclareInputPort(std::move(port), 1);
      if (!parameter.empty()) DeclareNumericParameter(std::move(parameter), Vector::Zero(1));
    }
  };
  EXPECT_THAT(ErrorOf([] { Named("a.b", "u", ""); }), StartsWith("System: the system name 'a.b' is invalid"));
  EXPECT_THAT(ErrorOf([] { Named("ok", "u\n", ""); }),
              StartsWith("DeclareInputPort: system 'ok': the input port name 'u\\x0a' is invalid"));
  EXPECT_THAT(ErrorOf([] { Named("ok", "u", "k.x"); }),
              StartsWith("DeclareNumericParameter: system 'ok': the parameter name 'k.x' is invalid"));
  EXPECT_THAT(ErrorOf([] { DiagramBuilder b("my diagram"); }),
              StartsWith("DiagramBuilder: the diagram name 'my diagram' is invalid"));
  DiagramBuilder b("d");
  auto* g = b.AddSystem<TestGain>("g", 1, 1.0);
  EXPECT_THAT(ErrorOf([&] { b.ExportInput(g->get_input_port(), "in put"); }),
              StartsWith("ExportInput: diagram 'd': the input name 'in put' is invalid"));
  EXPECT_THAT(ErrorOf([&] { b.ExportOutput(g->get_output_port(), "y\""); }),
              StartsWith("ExportOutput: diagram 'd': the output name 'y\"' is invalid"));
}

// A port, a state of 2^30 entries, or 10^9 ports: refused before any
// allocation of that size (the allocation counter sees at most a message).
TEST(SizeLimits, AbsurdSizesAreRefusedBeforeTheyAreAllocated) {
  class Sized : public LeafSystem {
   public:
    Sized(int port, int state, int ports) : LeafSystem("sized") {
      if (port != 0) DeclareInputPort("u", port);
      if (state != 0) DeclareContinuousState(state);
      for (int i = 0; i < ports; ++i) DeclareInputPort("", 1);
    }
  };
  EXPECT_EQ(ErrorOf([] { Sized(1 << 30, 0, 0); }),
            "DeclareInputPort: input port 'u' of system 'sized' has size 1073741824, more than the limit of 1048576 "
            "entries (limits::kMaxVectorSize)");
  EXPECT_EQ(ErrorOf([] { Sized(-1, 0, 0); }),
            "DeclareInputPort: input port 'u' of system 'sized' must have a positive size, got -1");
  long allocations = test::CountAllocations([] { ErrorOf([] { Sized(0, 1 << 30, 0); }); });
  EXPECT_LT(allocations, 20);  // the message's strings, never 8 GiB
  EXPECT_EQ(ErrorOf([] { Sized(0, 1 << 30, 0); }),
            "DeclareContinuousState: the continuous state of system 'sized' has size 1073741824, more than the "
            "limit of 1048576 entries (limits::kMaxVectorSize)");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ErrorOf([] { Sized(0, 0, 1000000000); }),
            "DeclareInputPort: system 'sized' would have more than 4096 input ports (limits::kMaxPorts)");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

TEST(SizeLimits, AContextOfMoreThanTheLimitIsRefusedWhenTheSystemIsAdded) {
  // Four states of 2^20 entries fill the limit of 2^22 exactly; one more
  // output entry is one too many. (Each block allocates its 8 MiB default state.)
  class Big : public LeafSystem {
   public:
    Big(std::string name, int outputs) : LeafSystem(std::move(name)) {
      DeclareContinuousState(limits::kMaxVectorSize);
      if (outputs > 0)
        DeclareVectorOutputPort("y", outputs, Feedthrough::None(), [](const Context&, VectorRef y) { y.setZero(); });
    }

   private:
    void DoCalcTimeDerivatives(const Context&, VectorRef xdot) const override { xdot.setZero(); }
  };
  DiagramBuilder full("full");
  for (int i = 0; i < 4; ++i) full.AddSystem<Big>("b" + std::to_string(i), 0);
  EXPECT_EQ(full.Build()->num_continuous_states(), 1 << 22);
  // AddSystem refuses the system that crosses the limit (Build would), so a
  // builder fed from a file stops there instead of making every block first.
  DiagramBuilder over("over");
  for (int i = 0; i < 3; ++i) over.AddSystem<Big>("b" + std::to_string(i), 0);
  EXPECT_EQ(ErrorOf([&] { over.AddSystem<Big>("b3", 1); }),
            "AddSystem: diagram 'over' with system 'b3' would need 4194305 numbers in a context, more than the limit "
            "of 4194304 (limits::kMaxContextEntries)");
  EXPECT_EQ(over.GetSystemNames().size(), 3u);
  // A removed system no longer counts.
  over.RemoveSystem("b2");
  over.AddSystem<Big>("b3", 1);
  EXPECT_EQ(over.Build()->num_continuous_states(), 3 << 20);
  // A lone leaf past the limit: its context is refused, naming each part.
  class Huge : public LeafSystem {
   public:
    Huge() : LeafSystem("huge") {
      DeclareContinuousState(limits::kMaxVectorSize);
      DeclareDiscreteState(Vector::Zero(limits::kMaxVectorSize));
      DeclareNumericParameter("p", Vector::Zero(limits::kMaxVectorSize));
      DeclareNumericParameter("q", Vector::Zero(limits::kMaxVectorSize));
      DeclareVectorOutputPort("y", 1, Feedthrough::None(), [](const Context&, VectorRef y) { y.setZero(); });
    }

   private:
    void DoCalcTimeDerivatives(const Context&, VectorRef xdot) const override { xdot.setZero(); }
  };
  EXPECT_EQ(ErrorOf([] { Huge().CreateDefaultContext(); }),
            "CreateDefaultContext: system 'huge' needs 4194305 numbers in a context (1048576 continuous states, "
            "1048576 discrete states, 2097152 parameters, 1 outputs), more than the limit of 4194304 "
            "(limits::kMaxContextEntries)");
}

// A leaf with `n` witness functions on its input.
class Witnessed : public LeafSystem {
 public:
  Witnessed(std::string name, int n) : LeafSystem(std::move(name)) {
    const InputPortIndex u = DeclareInputPort("u", 1);
    for (int i = 0; i < n; ++i) DeclareInputLevelWitness("w" + std::to_string(i), u, 0, i);
  }
};

TEST(WitnessLimit, OneSystemAndOneDiagramHaveAtMostTheLimit) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(Witnessed("full", limits::kMaxWitnesses).witness_functions().size(), 65536u);
  EXPECT_EQ(ErrorOf([] { Witnessed("over", limits::kMaxWitnesses + 1); }),
            "DeclareWitnessFunction: witness 'w65536' would be witness function 65537 of system 'over', more than "
            "the limit of 65536 (limits::kMaxWitnesses)");
  // Summed over a diagram's leaves, nested diagrams included, when each is added.
  DiagramBuilder inner("inner");
  inner.AddSystem<Witnessed>("a", 40000);
  inner.ExportInput(inner.GetInputPortByName("a.u"), "u");
  DiagramBuilder top("top");
  top.AddSystem(inner.Build());
  EXPECT_EQ(ErrorOf([&] { top.AddSystem<Witnessed>("b", 30000); }),
            "AddSystem: diagram 'top' with system 'b' would have 70000 witness functions, more than the limit of "
            "65536 (limits::kMaxWitnesses)");
  top.AddSystem<Witnessed>("b", 25536);
  top.ExportInput(top.GetInputPortByName("inner.u"), "u");
  top.ExportInput(top.GetInputPortByName("b.u"), "v");
  EXPECT_EQ(top.Build()->leaves().size(), 2u);
  // A fraction of what 2^20 entries with two witnesses each took to make
  // before the limit (2.3 s and 420 MB in Release, three times that under ASan).
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

TEST(DepthLimit, NestingBeyondTheLimitIsRefusedAtBuild) {
  std::unique_ptr<Diagram> d;
  {
    DiagramBuilder b("level1");
    b.AddSystem<TestGain>("g", 1, 1.0);
    b.ExportInput(b.GetInputPortByName("g.u0"), "u");
    d = b.Build();
  }
  for (int level = 2; level <= limits::kMaxDiagramDepth; ++level) {
    DiagramBuilder b("level" + std::to_string(level));
    b.AddSystem(std::move(d));
    b.ExportInput(b.GetInputPortByName("level" + std::to_string(level - 1) + ".u"), "u");
    d = b.Build();
  }
  EXPECT_EQ(d->leaves().size(), 1u);
  DiagramBuilder b("level1001");
  b.AddSystem(std::move(d));
  b.ExportInput(b.GetInputPortByName("level1000.u"), "u");
  EXPECT_EQ(ErrorOf([&] { b.Build(); }),
            "Build: diagram 'level1001' would nest diagrams 1001 levels deep, more than the limit of 1000 "
            "(limits::kMaxDiagramDepth)");
}

// Messages stay readable at any size: a loop through 10,000 blocks and
// 10,000 unconnected inputs list their first items and how many more.
TEST(Messages, LongListsAreCutWithACount) {
  DiagramBuilder loop("loop");
  for (int i = 0; i < 10000; ++i) loop.AddSystem<TestGain>("g" + std::to_string(i), 1, 1.0);
  for (int i = 0; i < 10000; ++i)
    loop.Connect("g" + std::to_string(i) + ".y0", "g" + std::to_string((i + 1) % 10000) + ".u0");
  const std::string message = ErrorOf([&] { loop.Build(); });
  EXPECT_LT(message.size(), 2000u);
  EXPECT_THAT(message, StartsWith("Build: diagram 'loop' has an algebraic loop: g"));
  EXPECT_THAT(message, HasSubstr(" -> ... (19960 more) ... -> "));
  DiagramBuilder open("open");
  for (int i = 0; i < 10000; ++i) open.AddSystem<TestGain>("g" + std::to_string(i), 1, 1.0);
  const std::string unconnected = ErrorOf([&] { open.Build(); });
  EXPECT_LT(unconnected.size(), 1000u);
  EXPECT_THAT(unconnected, HasSubstr("has 10000 unconnected input port(s): 'g0.u0', 'g1.u0'"));
  EXPECT_THAT(unconnected, HasSubstr(" ... and 9980 more; connect each one"));
}

TEST(Messages, TwoSystemsWithTheSamePathAreToldApart) {
  TestGain a("d", 1, 1.0), b("d", 1, 2.0);
  auto context = a.CreateDefaultContext();
  Vector out(1);
  EXPECT_EQ(ErrorOf([&] { b.CalcOutput(*context, OutputPortIndex(0), out); }),
            "CalcOutput: the context was created by another system with the same path 'd' (two different systems "
            "of that name)");
}

}  // namespace
}  // namespace blockwork
