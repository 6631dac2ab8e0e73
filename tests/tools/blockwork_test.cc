// The blockwork command, run as a user runs it (fork/exec of the built
// program, CMake passes its path) on small files written here: exit
// statuses, what it prints, and the run directory it writes, checked
// against the exact solution of an integrator of a constant.
#include "tools/command.h"
#include "support/test_folders.h"

#include <blockwork/framework/helper_program.h>
#include <blockwork/framework/run_directory.h>
#include <blockwork/io/diagram_file.h>
#include <blockwork/io/run_directory.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace blockwork {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using ::testing::StartsWith;

void Write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// x' = 1.5, x(0) = 0.5: x(t) = 0.5 + 1.5 t, logged every 0.25 s with k = 2 x.
const char* kRamp = R"(name: ramp
blocks:
  - {name: c, type: constant, parameters: {value: 1.5}}
  - {name: x, type: integrator, parameters: {initial_value: 0.5}}
  - {name: k, type: gain, parameters: {k: 2}}
connections: ["c.y -> x.u", "x.y -> k.u"]
simulation: {t_final: 2, rtol: 1e-10, atol: 1e-12}
log: {period: 0.25, ports: [x.y, k.y]}
metrics:
  - {name: x_end, kind: final, of: x.y}
  - {name: gap, kind: max_abs, of: k.y, minus: x.y, window: [0, 1]}
)";

// x' = x, x(0) = 1, guarded at 100: diverges at t = ln 100.
const char* kGrowth = R"(name: loop
blocks:
  - {name: x, type: integrator, parameters: {initial_value: 1}}
  - {name: k, type: gain, parameters: {k: 1}}
connections: ["x.y -> k.u", "k.y -> x.u"]
simulation: {t_final: 10, state_limit: 100, max_step: 0.01}
log: {period: 0.5, ports: [x.y]}
)";

fs::path Folder(const std::string& name) {
  const fs::path dir = test::FreshFolder("tools_blockwork", name);
  Write(dir / "ramp.yaml", kRamp);
  Write(dir / "growth.yaml", kGrowth);
  return dir;
}

// The rows of a trace.csv: t and the values.
std::vector<std::vector<double>> Rows(const std::string& csv, std::string* header) {
  std::istringstream in(csv);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

TEST(BlockworkRun, WritesTheExactSolutionIntoAWholeRunDirectory) {
  const fs::path dir = Folder("run");
  const Result r = Blockwork(dir, {"run", "ramp.yaml", "--out", "out"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith("completed: t = 2 s ("));
  EXPECT_THAT(r.out, HasSubstr("\nx_end = 3.5"));
  EXPECT_THAT(r.err, Not(HasSubstr("\r")));  // no progress bar on a file
  EXPECT_THAT(r.err, HasSubstr("completed; out/run.json lists its"));

  std::string header;
  const auto rows = Rows(test::ReadFileText(dir / "out" / "trace.csv"), &header);
  EXPECT_EQ(header, "t,x.y[0],k.y[0]");
  ASSERT_EQ(rows.size(), 9u);
  for (size_t k = 0; k < rows.size(); ++k) {
    const double t = 0.25 * static_cast<double>(k);
    EXPECT_EQ(rows[k][0], t);
    EXPECT_NEAR(rows[k][1], 0.5 + 1.5 * t, 1e-12) << "t = " << t;
    EXPECT_EQ(rows[k][2], 2 * rows[k][1]);
  }
  const std::string metrics = test::ReadFileText(dir / "out" / "metrics.json");
  EXPECT_THAT(metrics, HasSubstr("\"status\": \"completed\""));
  EXPECT_THAT(metrics, HasSubstr("\"t_reached\": 2,"));
  // gap = max |2x - x| = max x over [0, 1] = x(1) = 2.
  const size_t at = metrics.find("\"gap\": ");
  ASSERT_NE(at, std::string::npos) << metrics;
  EXPECT_NEAR(std::stod(metrics.substr(at + 7)), 2.0, 1e-12);
  // The marker lists every file under the id that metrics.json names.
  EXPECT_EQ(CheckRunDirectory((dir / "out").string(), io::DiagramRunLayout()), "");
  const std::string marker = test::ReadFileText(dir / "out" / kRunMarker);
  const size_t id = marker.find("\"run_id\": \"");
  ASSERT_NE(id, std::string::npos);
  EXPECT_THAT(metrics, HasSubstr(marker.substr(id, marker.find('"', id + 11) + 1 - id)));
  EXPECT_THAT(r.err, HasSubstr(marker.substr(id + 11, marker.find('"', id + 11) - id - 11)));
  for (const char* f : {"trace.csv", "metrics.json", "diagram.yaml", "diagram.dot"})
    EXPECT_THAT(marker, HasSubstr(std::string("{\"path\": \"") + f + "\"")) << f;
}

TEST(BlockworkRun, SetAndTFinalChangeTheRunAndTheSavedFile) {
  const fs::path dir = Folder("set");
  const Result r = Blockwork(dir, {"run", "ramp.yaml", "--set", "x.initial_value=2", "--set=c.value=-1", "--t-final",
                                   "1.5", "--out", "out"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::string header;
  const auto rows = Rows(test::ReadFileText(dir / "out" / "trace.csv"), &header);
  ASSERT_EQ(rows.size(), 7u);  // t = 0 ... 1.5
  EXPECT_NEAR(rows.back()[1], 2.0 - 1.5, 1e-12);
  // diagram.yaml is the file as run: it reproduces the run without options.
  const io::DiagramFile saved = io::LoadDiagramFile((dir / "out" / "diagram.yaml").string());
  EXPECT_EQ(saved.simulation.t_final, 1.5);
  EXPECT_EQ(saved.diagram.FindBlock("x")->numbers.at("initial_value"), std::vector<double>{2});
  const Result again = Blockwork(dir, {"run", "out/diagram.yaml"});
  EXPECT_EQ(again.status, 0);
  EXPECT_THAT(again.out, HasSubstr("x_end = " + r.out.substr(r.out.find("x_end = ") + 8, 5)));
}

TEST(BlockworkRun, ADivergingRunExitsOneNamingTheStateAndItsMarkerSaysFailed) {
  const fs::path dir = Folder("diverge");
  const Result r = Blockwork(dir, {"run", "growth.yaml", "--out", "out"});
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.out, StartsWith("failed at t = 4.6"));
  EXPECT_THAT(r.out, HasSubstr(": diverged at t = 4.6"));
  EXPECT_THAT(r.err, HasSubstr("growth.yaml: diverged at t = 4.6"));
  EXPECT_THAT(r.err, HasSubstr("loop/x.x0 = 10"));
  // The folder is whole (the trace up to the divergence), and says it failed.
  EXPECT_EQ(CheckRunDirectory((dir / "out").string(), io::DiagramRunLayout()), "");
  EXPECT_THAT(test::ReadFileText(dir / "out" / kRunMarker), HasSubstr("\"status\": \"failed\""));
  EXPECT_THAT(test::ReadFileText(dir / "out" / "metrics.json"), HasSubstr("\"status\": \"failed\",\n  \"reason\": \"diverged at"));
  std::string header;
  EXPECT_EQ(Rows(test::ReadFileText(dir / "out" / "trace.csv"), &header).size(), 10u);  // t = 0 ... 4.5
}

TEST(BlockworkRun, ABlockThatStopsTheRunIsExitZero) {
  const fs::path dir = Folder("stop");
  // The ramp reaches 2 at t = 1, where the range_stop ends the run.
  Write(dir / "stop.yaml", R"(name: ramp
blocks:
  - {name: c, type: constant, parameters: {value: 1.5}}
  - {name: x, type: integrator, parameters: {initial_value: 0.5}}
  - {name: s, type: range_stop, parameters: {lower: [-inf], upper: [2]}}
connections: ["c.y -> x.u", "x.y -> s.u"]
simulation: {t_final: 5}
)");
  const Result r = Blockwork(dir, {"run", "stop.yaml"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, StartsWith("stopped at t = 1"));
  EXPECT_THAT(r.out, HasSubstr("block 'ramp/s' reached termination"));
}

TEST(BlockworkRun, BadInputIsExitTwoAndWritesNothing) {
  const fs::path dir = Folder("bad");
  std::string text = kRamp;
  text.replace(text.find("type: gain"), 10, "type: gian");
  Write(dir / "bad.yaml", text);
  // A previous complete run in the folder stays as it was.
  ASSERT_EQ(Blockwork(dir, {"run", "ramp.yaml", "--out", "old"}).status, 0);
  const std::string old_marker = test::ReadFileText(dir / "old" / kRunMarker);
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"run", "bad.yaml", "--out", "out"}, "bad.yaml:5:"},
      {{"run", "bad.yaml", "--out", "old"}, "unknown block type 'gian'"},
      {{"run", "missing.yaml", "--out", "out"}, "missing.yaml"},
      {{"run", "ramp.yaml", "--out", "out", "--set", "x.nothing=1"}, "nothing"},
      {{"run", "ramp.yaml", "--out", "out", "--set", "x.initial_value"}, "expected PATH=VALUE"},
      {{"run", "ramp.yaml", "--out", "out", "--t-final", "-1"}, "--t-final -1: expected a finite time >= 0 s"},
      {{"run", "ramp.yaml", "--out", "out", "--t-final", "soon"}, "--t-final 'soon'"},
      {{"run", "ramp.yaml", "--plot"}, "--plot needs --out"},
      {{"run", "ramp.yaml", "--out", "out", "--frobnicate"}, "--frobnicate"},
      {{"run", "ramp.yaml", "--out", ""}, "--out '' is empty"},
      {{"run"}, "FILE is required"},
      {{}, "A subcommand is required"},
      {{"fly", "ramp.yaml"}, "unknown command 'fly'; the commands: 'run'"},
      {{"graph", "ramp.yaml", "--format", "png"}, "--format 'png': expected dot or svg"},
      {{"blocks", "no_such_type"}, "unknown block type 'no_such_type'"},
      {{"save", "ramp.yaml"}, "--out is required"},
      {{"check", "bad.yaml"}, "unknown block type 'gian'"},
  };
  for (const Case& c : cases) {
    std::string line;
    for (const std::string& a : c.args) line += " '" + a + "'";
    const Result r = Blockwork(dir, c.args);
    EXPECT_EQ(r.status, 2) << line << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message)) << line;
    EXPECT_THAT(r.err, StartsWith("blockwork: ")) << line;
    EXPECT_THAT(r.out, IsEmpty()) << line;
  }
  // Nothing was made, and the old run is untouched.
  EXPECT_EQ(test::SortedEntries(dir), (std::vector<std::string>{"bad.yaml", "growth.yaml", "old", "ramp.yaml"}));
  EXPECT_EQ(test::ReadFileText(dir / "old" / kRunMarker), old_marker);
  EXPECT_EQ(CheckRunDirectory((dir / "old").string(), io::DiagramRunLayout()), "");
  // --help is not an error.
  const Result help = Blockwork(dir, {"run", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_THAT(help.out, HasSubstr("--t-final"));
}

// stderr a terminal (a pseudo-terminal here): the bar is drawn and redrawn
// in place, with the time, the steps and the ETA; stdout, a file, gets the
// result alone. (Pipes and files get no bar: the tests above.)
TEST(BlockworkRun, AProgressBarOnATerminalOnly) {
  const fs::path dir = Folder("progress");
  // About 0.4 s of wall time: sine into an integrator with small steps.
  Write(dir / "long.yaml", R"(name: long
blocks:
  - {name: w, type: sine, parameters: {amplitude: 1, frequency: 50, phase: 0, bias: 0}}
  - {name: x, type: integrator, parameters: {size: 1}}
connections: ["w.y -> x.u"]
simulation: {t_final: 300, max_step: 0.0005, max_steps: 10000000}
)");
  const Result r = BlockworkOnTerminal(dir, {"run", "long.yaml"});
  const std::string& terminal = r.err;
  EXPECT_EQ(r.status, 0) << terminal;
  EXPECT_THAT(terminal, HasSubstr("\rt = "));
  EXPECT_THAT(terminal, ::testing::MatchesRegex("(.|\r|\n)*t = [0-9.]+ / 300 s \\[#*-*\\] +[0-9]+%  [0-9]+ steps  ETA [0-9]+ s(.|\r|\n)*"));
  EXPECT_THAT(terminal, HasSubstr("\r\033[K"));  // erased at the end
  const std::string& result = r.out;
  EXPECT_THAT(result, StartsWith("completed: t = 300 s"));
  EXPECT_THAT(result, Not(HasSubstr("\r")));
}

TEST(BlockworkCommands, CheckListsBlocksStatesPortsAndFeedthrough) {
  const fs::path dir = Folder("check");
  const Result r = Blockwork(dir, {"check", "ramp.yaml"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out,
            "ramp.yaml: valid\n"
            "diagram 'ramp': 3 blocks, 1 continuous state, 0 discrete states, end time 2 s\n"
            "blocks:\n  c: constant\n  x: integrator\n  k: gain\n"
            "continuous states:\n  x.x0\n"
            "discrete states:\n  (none)\n"
            "ports:\n  c.y: output, size 1\n  x.u: input, size 1\n  x.y: output, size 1\n"
            "  k.u: input, size 1\n  k.y: output, size 1\n"
            "direct feedthrough (an output <- the inputs it reads in the same evaluation):\n  k.y <- k.u\n");
  EXPECT_EQ(test::SortedEntries(dir), (std::vector<std::string>{"growth.yaml", "ramp.yaml"}));  // nothing written
}

// Every shipped file checks (the paper's loop and its variants, base: and all).
TEST(BlockworkCommands, TheShippedDiagramFilesCheck) {
  const fs::path dir = Folder("shipped");
  int files = 0;
  for (const auto& e : fs::directory_iterator(fs::path(BLOCKWORK_SOURCE_DIR) / "diagrams" / "paper")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const Result r = Blockwork(dir, {"check", e.path().string()});
    EXPECT_EQ(r.status, 0) << e.path() << "\n" << r.err;
    EXPECT_THAT(r.out, HasSubstr(": valid\ndiagram '")) << e.path();
    if (e.path().filename() == "nominal.yaml") {
      EXPECT_THAT(r.out, HasSubstr("  controller/observer: sliding_observer\n"));
      EXPECT_THAT(r.out, HasSubstr("end time 10 s"));
    }
  }
  EXPECT_GE(files, 2);
}

TEST(BlockworkCommands, GraphBlocksSaveAndVersion) {
  const fs::path dir = Folder("commands");
  const Result dot = Blockwork(dir, {"graph", "ramp.yaml"});
  ASSERT_EQ(dot.status, 0) << dot.err;
  EXPECT_THAT(dot.out, StartsWith("digraph blockwork {"));
  EXPECT_THAT(dot.out, HasSubstr("ramp; bold red: direct feedthrough"));
  EXPECT_THAT(dot.out, Not(HasSubstr("log_0")));  // the loggers are not drawn
  EXPECT_EQ(Blockwork(dir, {"graph", "ramp.yaml", "--out", "g.dot"}).status, 0);
  EXPECT_EQ(test::ReadFileText(dir / "g.dot"), dot.out);
  if (!FindProgram("dot").empty()) {
    const Result svg = Blockwork(dir, {"graph", "ramp.yaml", "--format", "svg"});
    EXPECT_EQ(svg.status, 0) << svg.err;
    EXPECT_THAT(svg.out, StartsWith("<?xml"));
    EXPECT_THAT(svg.out, HasSubstr("</svg>"));
  }

  const Result blocks = Blockwork(dir, {"blocks"});
  ASSERT_EQ(blocks.status, 0);
  for (const char* type : {"\ngain: ", "\nintegrator: ", "\nflexible_joint_arm: ", "\nsliding_observer: "})
    EXPECT_THAT(blocks.out, HasSubstr(type)) << type;
  EXPECT_EQ(Blockwork(dir, {"blocks", "gain"}).out, io::StandardBlockRegistry().Describe("gain"));

  const Result save = Blockwork(dir, {"save", "ramp.yaml", "--set", "k.k=3", "--out", "saved.yaml"});
  ASSERT_EQ(save.status, 0) << save.err;
  io::DiagramFile expected = io::ParseDiagramFile(kRamp, "ramp.yaml");
  io::SetParameter(expected, {"k.k", "3"}, io::StandardBlockRegistry());
  EXPECT_EQ(test::ReadFileText(dir / "saved.yaml"), io::FormatDiagramFile(expected));

  const Result version = Blockwork(dir, {"version"});
  EXPECT_EQ(version.status, 0);
  EXPECT_THAT(version.out, ::testing::MatchesRegex("blockwork [0-9]+\\.[0-9]+\\.[0-9]+\n"));
}

}  // namespace
}  // namespace blockwork
