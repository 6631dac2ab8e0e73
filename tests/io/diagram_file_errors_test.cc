// Bad diagram files: every error is a blockwork::Error that starts with the
// "file:line:column" of the offending node and says what was expected
// (io/diagram_file.h, io/yaml_tree.h). One test per error.
#include <blockwork/io/diagram_file.h>

#include <blockwork/blocks/robot/sliding_observer.h>
#include <blockwork/framework/limits.h>
#include <blockwork/io/yaml_tree.h>

#include <support/error_of.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <string>

namespace blockwork::io {
namespace {

namespace fs = std::filesystem;
using test::ErrorOf;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The lines joined by "\n": line k of the text is lines[k - 1], so the
// positions asserted below can be counted on the line as written.
std::string Lines(std::initializer_list<const char*> lines) {
  std::string text;
  for (const char* line : lines) text += std::string(line) + "\n";
  return text;
}

// The message ParseDiagramFile(text, "bad.yaml") throws; with `build`, the
// text must load and BuildDiagram must throw instead.
std::string LoadError(const std::string& text) {
  return ErrorOf([&] { ParseDiagramFile(text, "bad.yaml"); });
}
std::string BuildError(const std::string& text) {
  const DiagramFile file = ParseDiagramFile(text, "bad.yaml");
  return ErrorOf([&] { BuildDiagram(file); });
}

// A fresh folder for files that name other files; removed at the end.
class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("blockwork_io_errors_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  // Writes `text` as `name` in the folder; returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// ---- block types and parameters ------------------------------------------------------

TEST(DiagramFileErrors, UnknownBlockTypeSuggestsTheClosestNames) {
  const std::string e = LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: gian}"}));
  EXPECT_THAT(e, StartsWith("bad.yaml:3:21: unknown block type 'gian' (did you mean 'gain'"));
  EXPECT_THAT(e, HasSubstr("`blockwork blocks` lists every type"));
}

TEST(DiagramFileErrors, UnknownParameterSuggestsTheClosestNamesAndListsTheValidOnes) {
  const std::string e = LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {kk: 1}}"}));
  EXPECT_EQ(e, "bad.yaml:3:40: block 'a' (gain) has no parameter 'kk' (did you mean 'k'?); valid parameters: 'k', "
               "'size', 'matrix'");
}

TEST(DiagramFileErrors, MissingRequiredParameterNamesTheBlockAndWhatTheParameterIs) {
  const std::string e = LoadError(Lines({"name: d", "blocks:", "  - {name: g, type: gain, parameters: {k: 1}}",
                                         "  - {name: c, type: constant}"}));
  EXPECT_EQ(e, "bad.yaml:4:5: block 'c' (constant) is missing parameter 'value' (the output vector)");
}

TEST(DiagramFileErrors, TextWhereNumbersAreExpected) {
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: constant, parameters: {value: abc}}"})),
            "bad.yaml:3:51: parameter 'value' of block 'a' (constant): expected a number, got 'abc'");
  // Inside a list, the entry is named and placed.
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: constant, parameters: {value: [1, 0x10]}}"})),
            "bad.yaml:3:55: entry [1] of parameter 'value' of block 'a' (constant): expected a number, got '0x10'");
  // Quoted (or tagged) values are text, even when they read as numbers.
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: constant, parameters: {value: \"1\"}}"})),
            "bad.yaml:3:51: parameter 'value' of block 'a' (constant) must be a number, not the text \"1\" (quoted or "
            "tagged values are text)");
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: constant, parameters: {value: }}"})),
            "bad.yaml:3:51: parameter 'value' of block 'a' (constant) must be a number or a list of numbers, not nothing");
  EXPECT_THAT(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: constant, parameters: {value: [1, {x: 2}]}}"})),
              StartsWith("bad.yaml:3:55: entry [1] of parameter 'value' of block 'a' (constant) must be a number, not a map"));
}

TEST(DiagramFileErrors, ListOrMapWhereAStringIsExpected) {
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: adder, parameters: {size: 1, signs: [+, -]}}"})),
            "bad.yaml:3:57: parameter 'signs' of block 'a' (adder) must be a string, not a list");
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - name: a", "    type: adder", "    parameters:", "      size: 1",
                             "      signs: {first: +}"})),
            "bad.yaml:7:14: parameter 'signs' of block 'a' (adder) must be a string, not a map");
}

TEST(DiagramFileErrors, MatrixNotWrittenAsRowsColsData) {
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {matrix: [1, 2]}}"})),
            "bad.yaml:3:48: parameter 'matrix' of block 'a' (gain) is a matrix: write {rows: R, cols: C, data: "
            "[row-major entries]}, not a list");
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {matrix: {rows: 1, data: [1]}}}"})),
            "bad.yaml:3:48: parameter 'matrix' of block 'a' (gain) has no 'cols': a matrix is written {rows: R, cols: C, "
            "data: [row-major entries]}");
  EXPECT_THAT(LoadError(Lines({"name: d", "blocks:",
                               "  - {name: a, type: gain, parameters: {matrix: {rows: 1, cols: 1, dat: [1]}}}"})),
              StartsWith("bad.yaml:3:67: unknown key 'dat' in parameter 'matrix' of block 'a' (gain) (did you mean 'data'?)"));
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:",
                             "  - {name: a, type: gain, parameters: {matrix: {rows: 1.5, cols: 1, data: [1]}}}"})),
            "bad.yaml:3:55: 'rows' of parameter 'matrix' of block 'a' (gain) must be an integer in 1..1048576, not 1.5");
}

TEST(DiagramFileErrors, MatrixWithTheWrongDataCount) {
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - name: a", "    type: gain", "    parameters:",
                             "      matrix: {rows: 2, cols: 2, data: [1, 2, 3]}"})),
            "bad.yaml:6:40: 'data' of parameter 'matrix' of block 'a' (gain) has 3 entries; expected rows * cols = 2 * 2 "
            "= 4");
}

// ---- numbers ------------------------------------------------------------------------------

TEST(DiagramFileErrors, NanIsRefusedEverywhereInEverySpelling) {
  const char* kNaN = "NaN is not accepted in a diagram file";
  for (const char* nan : {"nan", "NaN", ".nan", ".NAN", "-nan", "+.NaN", "nAn", "nan(1)"}) {
    SCOPED_TRACE(nan);
    const std::string block = std::string("  - {name: a, type: constant, parameters: {value: [1, ") + nan + "]}}";
    EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", block.c_str()})),
              std::string("bad.yaml:3:55: entry [1] of parameter 'value' of block 'a' (constant): ") + kNaN);
  }
  const std::string ok_block = "  - {name: a, type: integrator, parameters: {size: 1}}";
  auto with = [&](std::initializer_list<const char*> tail) {
    std::string text = Lines({"name: d", "blocks:", ok_block.c_str()});
    for (const char* line : tail) text += std::string(line) + "\n";
    return LoadError(text);
  };
  EXPECT_EQ(with({"simulation: {rtol: .nan}"}), std::string("bad.yaml:4:20: simulation.rtol: ") + kNaN);
  EXPECT_EQ(with({"simulation:", "  state_limit: nan"}), std::string("bad.yaml:5:16: simulation.state_limit: ") + kNaN);
  EXPECT_EQ(with({"simulation:", "  initial_state: {a: [NaN]}"}),
            std::string("bad.yaml:5:23: entry [0] of simulation.initial_state.a: ") + kNaN);
  EXPECT_EQ(with({"log: {period: 0.1, ports: [a.y]}", "metrics:", "  - {name: m, kind: max, of: a.y, window: [0, nan]}"}),
            std::string("bad.yaml:6:47: window end: ") + kNaN);
  EXPECT_EQ(with({"set:", "  a.initial_value: nan"}),
            std::string("bad.yaml:5:20: parameter 'initial_value' of block 'a' (integrator): ") + kNaN);
}

TEST(DiagramFileErrors, InfinityThatABlockRejectsIsReportedAtTheParameter) {
  // The loader takes inf for any number; the block's factory refuses it at
  // build, and the error points at the parameter's value, not the block.
  EXPECT_EQ(BuildError(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {k: inf}}"})),
            "bad.yaml:3:43: Gain 'a': parameter 'k' is [inf]; expected every entry finite (entry 0 is not)");
  EXPECT_EQ(BuildError(Lines({"name: d", "blocks:", "  - name: lag", "    type: first_order_lag", "    parameters:",
                              "      initial_value: 0", "      tau: [1, -.inf]"})),
            "bad.yaml:7:12: FirstOrderLag 'lag': parameter 'tau' is [1, -inf]; expected every entry finite and > 0 "
            "(entry 1 is not)");
}

TEST(DiagramFileErrors, InfinityIsTakenWhereTheBlockAcceptsIt) {
  // The sliding observer's c_u: inf is "no cap".
  auto observer = [](const char* c_u) {
    const std::string block = std::string("  - {name: obs, type: sliding_observer, parameters: {c_u: ") + c_u + "}}";
    return Lines({"name: d", "blocks:", block.c_str(), "inputs:", "  - {name: tau_j, to: obs.tau_j}",
                  "  - {name: u, to: obs.u}", "  - {name: qdd, to: obs.qdd}"});
  };
  auto built_c_u = [](const std::string& text) {
    const DiagramFile file = ParseDiagramFile(text, "observer.yaml");
    const BuiltDiagram built = BuildDiagram(file);
    return static_cast<const robot::SlidingObserver&>(built.diagram->GetSystemByPath("obs")).params().c_u;
  };
  for (const char* inf : {"inf", ".inf", "+.Inf", "Infinity"}) {
    SCOPED_TRACE(inf);
    const DiagramFile file = ParseDiagramFile(observer(inf), "observer.yaml");
    EXPECT_EQ(file.diagram.blocks[0].numbers.at("c_u"), std::vector<double>{kInf});
    EXPECT_EQ(built_c_u(observer(inf)), kInf);
  }
  EXPECT_EQ(built_c_u(observer("5")), 5.0);  // the value is read, not a default that happens to be inf
  EXPECT_THAT(BuildError(observer("-.inf")),
              StartsWith("bad.yaml:3:59: SlidingObserver 'obs': parameter 'c_u' is -inf; expected a value >= 0"));
}

TEST(DiagramFileErrors, NumbersOutOfTheDoubleRange) {
  auto value = [](const char* x) {
    const std::string block = std::string("  - {name: a, type: constant, parameters: {value: ") + x + "}}";
    return LoadError(Lines({"name: d", "blocks:", block.c_str()}));
  };
  EXPECT_EQ(value("1e999"),
            "bad.yaml:3:51: parameter 'value' of block 'a' (constant): '1e999' is out of the range of a double (about "
            "±1.8e308)");
  EXPECT_THAT(value("-0.001e312"), HasSubstr("'-0.001e312' is out of the range of a double"));
  EXPECT_EQ(value("1e-999"),
            "bad.yaml:3:51: parameter 'value' of block 'a' (constant): '1e-999' is too small for a double: it would be "
            "0 (the smallest is about 4.9e-324)");
  EXPECT_THAT(value("12000e-330"), HasSubstr("is too small for a double"));
  // The extremes that are doubles read exactly.
  const DiagramFile file = ParseDiagramFile(
      Lines({"name: d", "blocks:", "  - {name: a, type: constant, parameters: {value: [1.7976931348623157e308, 5e-324]}}"}),
      "ok.yaml");
  EXPECT_EQ(file.diagram.blocks[0].numbers.at("value"),
            (std::vector<double>{std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min()}));
}

TEST(DiagramFileErrors, NotAnIntegerWhereOneIsNeeded) {
  // A block's size: the factory refuses it at build, at the parameter.
  EXPECT_EQ(BuildError(Lines({"name: d", "blocks:", "  - {name: sum, type: adder, parameters: {signs: \"+-\", size: 2.5}}"})),
            "bad.yaml:3:62: MakeBlock('adder', 'sum'): parameter 'size' is 2.5; expected an integer");
  // A simulation setting: the loader refuses it.
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: c, type: constant, parameters: {value: 1}}", "simulation:",
                             "  max_steps: 2.5"})),
            "bad.yaml:5:14: simulation.max_steps must be an integer in 1..9007199254740992, not 2.5");
}

// ---- limits ---------------------------------------------------------------------------

TEST(DiagramFileErrors, YamlNestedDeeperThanTheLimitIsNamedWithItsDepth) {
  static_assert(kMaxYamlDepth < kYamlCppDepthLimit, "the depth is checked before yaml-cpp's own guard");
  const std::string too_deep = "YAML nested " + std::to_string(kMaxYamlDepth + 1) +
                               " levels deep; diagram files allow at most " + std::to_string(kMaxYamlDepth) +
                               " (yaml-cpp's own limit is " + std::to_string(kYamlCppDepthLimit) + ")";
  // Deeper than yaml-cpp's limit: the first node too deep is named.
  const int deep = 10 * kYamlCppDepthLimit;
  const std::string flow = std::string(deep, '[') + std::string(deep, ']');
  EXPECT_EQ(LoadError(flow), "bad.yaml:1:" + std::to_string(kMaxYamlDepth + 1) + ": " + too_deep);
  // Block style: line k holds a map at depth k, and its key is one level deeper.
  std::string block;
  for (int k = 0; k < deep; ++k) block += std::string(k, ' ') + "a:\n";
  const std::string line = std::to_string(kMaxYamlDepth);
  EXPECT_EQ(LoadError(block), "bad.yaml:" + line + ":" + line + ": " + too_deep);
  // At the limit the text parses (and fails later, for what it is).
  const std::string at_limit = std::string(kMaxYamlDepth, '[') + std::string(kMaxYamlDepth, ']');
  EXPECT_EQ(ErrorOf([&] { ParseYaml(at_limit, "ok.yaml"); }), "(no error)");
  EXPECT_EQ(LoadError(at_limit), "bad.yaml:1:1: a diagram file must be a map, not a list");
}

TEST(DiagramFileErrors, IncludeChainDeeperThanTheFrameworkNestingLimit) {
  // File k includes file k + 1, and the last holds a leaf: loaded from file
  // k, the root is diagram level 1 and file j is level j - k + 1, as the
  // framework counts nesting (limits::kMaxDiagramDepth).
  const auto start = std::chrono::steady_clock::now();
  const int limit = limits::kMaxDiagramDepth;
  TempDir dir;
  auto path = [&](int k) { return (dir.path() / ("f" + std::to_string(k) + ".yaml")).string(); };
  for (int k = 1; k <= limit; ++k) {
    dir.Write("f" + std::to_string(k) + ".yaml",
              "name: d\nblocks:\n  - {name: inner, include: f" + std::to_string(k + 1) + ".yaml}\n");
  }
  dir.Write("f" + std::to_string(limit + 1) + ".yaml", "name: d\nblocks:\n  - {name: c, type: constant, parameters: {value: 1}}\n");
  // At the limit (files 2 .. limit + 1): it loads, as deep as the framework builds.
  const DiagramFile file = LoadDiagramFile(path(2));
  EXPECT_EQ(file.files_read.size(), static_cast<std::size_t>(limit));
  const DiagramDescription* d = &file.diagram;
  int depth = 1;
  while (!d->blocks.empty() && d->blocks[0].is_diagram()) {
    d = d->blocks[0].diagram.get();
    ++depth;
  }
  EXPECT_EQ(depth, limit);
  EXPECT_EQ(d->blocks.at(0).type, "constant");
  // One file more: refused at the entry that names it, before reading it.
  EXPECT_EQ(ErrorOf([&] { LoadDiagramFile(path(1)); }),
            path(limit) + ":3:28: include file '" + path(limit + 1) + "' would be file " + std::to_string(limit + 1) +
                " of a chain of base and include files; at most " + std::to_string(limit) +
                " (limits::kMaxDiagramDepth, the framework's nesting limit)");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.5);
}

// ---- connections ------------------------------------------------------------------------

const char* const kTwoBlocks[] = {"name: d", "blocks:", "  - {name: a, type: constant, parameters: {value: [1, 2]}}",
                                  "  - {name: b, type: gain, parameters: {k: 1}}", "connections:"};

std::string WithConnection(const char* connection) {
  const auto& l = kTwoBlocks;
  return Lines({l[0], l[1], l[2], l[3], l[4], connection});
}

TEST(DiagramFileErrors, UnknownBlockInAConnection) {
  EXPECT_EQ(BuildError(WithConnection("  - \"a.y -> c.u\"")),
            "bad.yaml:6:5: Connect: diagram 'd' has no system named 'c'; valid systems: 'a', 'b'");
}

TEST(DiagramFileErrors, UnknownPortInAConnection) {
  EXPECT_EQ(BuildError(WithConnection("  - \"a.out -> b.u\"")),
            "bad.yaml:6:5: Connect: system 'a' of diagram 'd' has no output port 'out'; valid output ports: 'y'");
  EXPECT_EQ(BuildError(WithConnection("  - \"a.y -> b.x\"")),
            "bad.yaml:6:5: Connect: system 'b' of diagram 'd' has no input port 'x'; valid input ports: 'u'");
}

TEST(DiagramFileErrors, SizeMismatchIsReportedAtTheConnection) {
  EXPECT_EQ(BuildError(WithConnection("  - \"a.y -> b.u\"")),
            "bad.yaml:6:5: Connect: output port 'y' of system 'a' (size 2) does not match input port 'u' of system 'b' "
            "(size 1)");
}

TEST(DiagramFileErrors, AlgebraicLoopIsReportedPortByPortWithEachConnectionsLine) {
  const std::string e = BuildError(Lines({
      "name: d",                                          // 1
      "blocks:",                                          // 2
      "  - {name: a, type: gain, parameters: {k: 1}}",    // 3
      "  - name: s",                                      // 4
      "    diagram:",                                     // 5
      "      blocks:",                                    // 6
      "        - {name: g, type: gain, parameters: {k: 2}}",
      "        - {name: h, type: gain, parameters: {k: 3}}",
      "      connections:",                               // 9
      "        - \"g.y -> h.u\"",                         // 10
      "      inputs: [{name: u, to: g.u}]",
      "      outputs: [{name: y, from: h.y}]",
      "connections:",                                     // 13
      "  - \"a.y -> s.u\"",                               // 14
      "  - \"s.y -> a.u\"",                               // 15
  }));
  EXPECT_EQ(e,
            "bad.yaml:14:5: Build: diagram 'd' has an algebraic loop: a.u -> a.y -> s/g.u -> s/g.y -> s/h.u -> s/h.y "
            "-> a.u. Around the cycle:\n"
            "  a.u -> a.y (block 'a': output y reads input u directly)\n"
            "  a.y -> s/g.u (connection 'a.y -> s.u' at bad.yaml:14:5)\n"
            "  s/g.u -> s/g.y (block 's/g': output y reads input u directly)\n"
            "  s/g.y -> s/h.u (connection 'g.y -> h.u' at bad.yaml:10:11)\n"
            "  s/h.u -> s/h.y (block 's/h': output y reads input u directly)\n"
            "  s/h.y -> a.u (connection 's.y -> a.u' at bad.yaml:15:5)\n"
            "Every output on this path reads an input directly; break the loop with a block that has state, or check "
            "whether a block declares more feedthrough than it uses.");
}

TEST(DiagramFileErrors, DuplicateBlockNamesNameBothEntries) {
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {k: 1}}",
                             "  - {name: b, type: gain, parameters: {k: 1}}", "  - {name: a, type: gain, parameters: {k: 2}}"})),
            "bad.yaml:5:5: duplicate block name 'a' in the diagram (the first is at bad.yaml:3:5); names within one "
            "diagram must differ");
}

TEST(DiagramFileErrors, InputConnectedTwiceIsReportedAtTheSecondConnection) {
  EXPECT_EQ(BuildError(Lines({"name: d", "blocks:", "  - {name: a, type: constant, parameters: {value: 1}}",
                              "  - {name: c, type: constant, parameters: {value: 2}}",
                              "  - {name: b, type: gain, parameters: {k: 1}}", "connections:", "  - \"a.y -> b.u\"",
                              "  - \"c.y -> b.u\""})),
            "bad.yaml:8:5: Connect: input port 'u' of system 'b' is already connected to output port 'y' of system 'a'; "
            "an input reads exactly one output (Disconnect it first)");
}

TEST(DiagramFileErrors, ConnectionNotWrittenWithAnArrow) {
  auto connection = [](const char* c) {
    const std::string line = std::string("  - ") + c;
    return LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {k: 1}}", "connections:",
                            line.c_str()}));
  };
  EXPECT_EQ(connection("\"a.y => a.u\""),
            "bad.yaml:5:5: a connection is written \"block.output -> block.input\", not 'a.y => a.u'");
  EXPECT_EQ(connection("\"a.y -> a.u -> a.u\""),
            "bad.yaml:5:5: a connection is written \"block.output -> block.input\", not 'a.y -> a.u -> a.u'");
  EXPECT_EQ(connection("\"a -> a.u\""), "bad.yaml:5:5: in connection 'a -> a.u': path 'a' must name a port: block.port");
  EXPECT_EQ(connection("\"x/a.y -> a.u\""),
            "bad.yaml:5:5: in connection 'x/a.y -> a.u': 'x/a.y' must be a port of a block of this diagram: block.port");
  EXPECT_EQ(connection("[a.y, a.u]"), "bad.yaml:5:5: a connection must be a single value, not a list");
}

TEST(DiagramFileErrors, ExportsNameAPortOfAChildBlock) {
  auto with = [](const char* exports) {
    return LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {k: 1}}", exports}));
  };
  // Without a name, the input's name would come from its first target.
  EXPECT_EQ(with("inputs: [{to: []}]"), "bad.yaml:4:15: an exported input's 'to' lists no input port");
  EXPECT_EQ(with("inputs: [{name: u, to: []}]"), "bad.yaml:4:24: an exported input's 'to' lists no input port");
  EXPECT_EQ(with("outputs: [{from: x/a.y}]"), "bad.yaml:4:18: 'x/a.y' must be a port of a block of this diagram: block.port");
}

// ---- files -----------------------------------------------------------------------------

TEST(DiagramFileErrors, MissingIncludeOrBaseFile) {
  TempDir dir;
  const std::string root = dir.Write("root.yaml", Lines({"name: d", "blocks:", "  - name: sub", "    include: nothere.yaml"}));
  EXPECT_EQ(ErrorOf([&] { LoadDiagramFile(root); }),
            root + ":4:14: cannot read include file '" + (dir.path() / "nothere.yaml").string() + "': no such file");
  const std::string variant = dir.Write("variant.yaml", Lines({"blockwork: 1", "base: missing_base.yaml"}));
  EXPECT_EQ(ErrorOf([&] { LoadDiagramFile(variant); }),
            variant + ":2:7: cannot read base file '" + (dir.path() / "missing_base.yaml").string() + "': no such file");
  fs::create_directories(dir.path() / "folder.yaml");
  const std::string folder = dir.Write("folder_root.yaml", Lines({"name: d", "blocks:", "  - {name: sub, include: folder.yaml}"}));
  EXPECT_THAT(ErrorOf([&] { LoadDiagramFile(folder); }),
              AllOf(StartsWith(folder + ":3:26: cannot read include file"), HasSubstr("not a regular file")));
}

TEST(DiagramFileErrors, IncludeCycleIsReportedWhereItCloses) {
  TempDir dir;
  const std::string a = dir.Write("a.yaml", Lines({"name: a", "blocks:", "  - {name: b, include: b.yaml}"}));
  const std::string b = dir.Write("b.yaml", Lines({"name: b", "blocks:", "  - {name: c, type: constant, parameters: {value: 1}}",
                                                   "  - {name: a, include: a.yaml}"}));
  EXPECT_EQ(ErrorOf([&] { LoadDiagramFile(a); }),
            b + ":4:24: include file '" + a + "' is already being read: the files name each other in a cycle: " + a +
                " -> " + b + " -> " + a);
  // A file that is its own base.
  const std::string self = dir.Write("self.yaml", Lines({"base: self.yaml"}));
  EXPECT_THAT(ErrorOf([&] { LoadDiagramFile(self); }),
              StartsWith(self + ":1:7: base file '" + self + "' is already being read"));
}

// ---- set ---------------------------------------------------------------------------------

TEST(DiagramFileErrors, SetPathThatDoesNotExist) {
  auto set = [](const char* entry) {
    return LoadError(Lines({"name: d", "blocks:", "  - {name: gain, type: gain, parameters: {k: [1, 2], size: 2}}",
                            "  - name: sub", "    diagram:",
                            "      blocks: [{name: m, type: gain, parameters: {matrix: {rows: 1, cols: 2, data: [1, 2]}}}]",
                            "set:", entry}));
  };
  EXPECT_EQ(set("  gian.k: 3"), "bad.yaml:8:3: set: path 'gian.k': no block 'gian' in diagram 'd' (did you mean 'gain'?)");
  EXPECT_EQ(set("  sub/x.k: 3"), "bad.yaml:8:3: set: path 'sub/x.k': no block 'x' in diagram 'sub'");  // no 'm' suggested
  EXPECT_EQ(set("  gain/x.k: 3"), "bad.yaml:8:3: path 'gain/x.k': block 'gain' is not a diagram");
  EXPECT_EQ(set("  gain.kk: 3"),
            "bad.yaml:8:3: block 'gain' (gain) has no parameter 'kk' (did you mean 'k'?); valid parameters: 'k', "
            "'size', 'matrix'");
  EXPECT_EQ(set("  gain.k[2]: 3"),
            "bad.yaml:8:3: parameter 'k' of block 'gain' (gain) has no entry [2]: it has 2 entries (indices start at 0)");
  EXPECT_EQ(set("  sub/m.matrix[1][0]: 3"),
            "bad.yaml:8:3: parameter 'matrix' of block 'm' (gain) has no entry [1][0]: it is 1 x 2 (indices start at 0)");
  EXPECT_EQ(set("  sub/m.matrix[0]: 3"), "bad.yaml:8:3: parameter 'matrix' of block 'm' (gain) is a matrix: index it as [row][column]");
  EXPECT_EQ(set("  sub.k: 3"), "bad.yaml:8:3: set: 'sub' is a diagram; name one of its blocks");
  EXPECT_EQ(set("  gain.k[-1]: 3"),
            "bad.yaml:8:3: path 'gain.k[-1]': an index must be a non-negative integer, at character 8 (the grammar: "
            "block/inner.member[i][j]; see docs/diagram-files.md, \"Paths\")");
  // The value is checked as a parameter in the file is.
  EXPECT_EQ(set("  gain.k[1]: x"), "bad.yaml:8:14: entry [1] of parameter 'k' of block 'gain' (gain): expected a number, got 'x'");
}

// ---- YAML -------------------------------------------------------------------------------

TEST(DiagramFileErrors, YamlSyntaxErrorNamesTheUnclosedBracket) {
  // The '{' of line 3 is never closed: yaml-cpp stops where a ',' or '}' was
  // due; the message says where the map opened.
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {k: 1}", "connections: []"})),
            "bad.yaml:4:1: YAML syntax error: end of map flow not found (expected ',' or '}' after an entry of the {...} "
            "map opened at bad.yaml:3:5)");
  // Open to the end of the text: the error is placed at the bracket itself.
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {k: 1}"})),
            "bad.yaml:3:5: YAML syntax error: end of map flow not found (the map opened by '{' here is never closed by "
            "'}'; the text ends at bad.yaml:4:1)");
}

TEST(DiagramFileErrors, AliasBombIsRefusedAtItsFirstAnchor) {
  // "Billion laughs": nine levels of nine aliases each would expand to 9^9 nodes.
  std::string bomb = "a0: &a0 [lol]\n";
  for (int k = 1; k < 9; ++k) {
    const std::string prev = "*a" + std::to_string(k - 1);
    bomb += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [";
    for (int j = 0; j < 9; ++j) bomb += (j ? ", " : "") + prev;
    bomb += "]\n";
  }
  EXPECT_EQ(LoadError(bomb), "bad.yaml:1:5: YAML anchors (&a0) are not accepted in diagram files: write the value out");
  // An alias without its anchor: yaml-cpp's own error, with why it would not help.
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - *block"})),
            "bad.yaml:3:5: YAML syntax error: the referenced anchor is not defined (YAML aliases (*name) are not "
            "accepted in diagram files: write the value out)");
}

TEST(DiagramFileErrors, DuplicateMapKeys) {
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks: []", "name: e"})), "bad.yaml:3:1: duplicate key 'name'");
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {k: 1, k: 2}}"})),
            "bad.yaml:3:46: duplicate key 'k'");
}

TEST(DiagramFileErrors, EveryYamlCppExceptionBecomesAnErrorWithItsPosition) {
  // Each of these makes yaml-cpp throw (or, for the open quotes, read past
  // the end): none may escape as a YAML:: exception (ErrorOf would let it
  // through and fail the test).
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks: [{name: a, type: gain, parameters: {k: [1, 2}}]"})),
            "bad.yaml:2:53: YAML syntax error: illegal flow end (a ']' or '}' that closes no bracket open here: check "
            "the brackets)");
  EXPECT_EQ(LoadError("name: [a, b\n"),
            "bad.yaml:1:7: YAML syntax error: end of sequence flow not found (the list opened by '[' here is never "
            "closed by ']'; the text ends at bad.yaml:2:1)");
  EXPECT_EQ(LoadError("blocks: [{name: a} {name: b}]\n"),
            "bad.yaml:1:20: YAML syntax error: end of sequence flow not found (expected ',' or ']' after an entry of "
            "the [...] list opened at bad.yaml:1:9)");
  EXPECT_EQ(LoadError(Lines({"name: d", " blocks: []"})),
            "bad.yaml:2:8: YAML syntax error: illegal map value (a ':' where no key can be: check the indentation, or "
            "quote a value that holds ': ')");
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "  - name: a", "   type: gain"})),
            "bad.yaml:4:4: YAML syntax error: end of sequence not found (check the indentation: the entries of one map "
            "or list start in the same column)");
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks:", "\t- {name: a, type: gain}"})),
            "bad.yaml:3:2: YAML syntax error: illegal block entry (a '- ' list entry where no list can be: check the "
            "indentation, in spaces: YAML refuses tabs)");
  EXPECT_EQ(LoadError(Lines({"name: \"d", "blocks: []"})),
            "bad.yaml:1:7: YAML syntax error: the quoted text starting here has no closing \"");
  EXPECT_EQ(LoadError(Lines({"name: 'it''s", "blocks: []"})),
            "bad.yaml:1:7: YAML syntax error: the quoted text starting here has no closing '");
  EXPECT_EQ(LoadError("name: \"\\q\"\n"), "bad.yaml:1:10: YAML syntax error: unknown escape character: q");
  EXPECT_EQ(LoadError(Lines({"name: d", "blocks: []", "---", "name: e"})),
            "bad.yaml:3:1: a diagram file holds one YAML document; this is a second one");
  EXPECT_EQ(LoadError(Lines({"? [a, b]", ": 1"})), "bad.yaml:1:3: a map key must be a plain name, not a list");
}

// ---- nothing written ----------------------------------------------------------------------

TEST(DiagramFileErrors, AnInvalidFileWritesNothing) {
  TempDir dir;
  const std::string bad = dir.Write("bad.yaml", Lines({"name: d", "blocks:", "  - {name: a, type: gian}"}));
  const fs::path out = dir.path() / "out.yaml";
  // Load then save, as a converter does: the load throws, so no output appears.
  EXPECT_THAT(ErrorOf([&] { SaveDiagramFile(LoadDiagramFile(bad), out.string()); }),
              StartsWith(bad + ":3:21: unknown block type 'gian'"));
  EXPECT_FALSE(fs::exists(out));
  // A description that cannot be written (a type the registry lacks) leaves
  // an existing output as it was, and no temporary file beside it.
  dir.Write("out.yaml", "previous\n");
  DiagramFile file = ParseDiagramFile(Lines({"name: d", "blocks:", "  - {name: a, type: gain, parameters: {k: 1}}"}), "ok.yaml");
  file.diagram.blocks[0].type = "gian";
  EXPECT_THAT(ErrorOf([&] { SaveDiagramFile(file, out.string()); }), HasSubstr("unknown block type 'gian'"));
  std::ifstream in(out);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "previous\n");
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 2);  // bad.yaml and out.yaml
}

}  // namespace
}  // namespace blockwork::io
