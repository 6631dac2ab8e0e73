// The run directory of a diagram-file run (io/run_directory.h): the exact
// trace and metrics text, every file listed by a marker that passes
// CheckRunDirectory, the saved diagram reproducing the run, the status of a
// failed run in its marker, and a new run replacing the old one's files.
#include "support/test_folders.h"

#include <blockwork/io/numbers.h>
#include <blockwork/io/run_directory.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace blockwork::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// x' = 1.5, x(0) = 0.5 (x = 0.5 + 1.5 t), logged at 0.5 s with its rate.
const char* kRamp = R"(
name: ramp
blocks:
  - {name: c, type: constant, parameters: {value: 1.5}}
  - {name: x, type: integrator, parameters: {initial_value: 0.5}}
connections: ["c.y -> x.u"]
simulation: {t_final: 1, rtol: 1e-10, atol: 1e-12}
log: {period: 0.5, ports: [x.y, c.y]}
metrics: [{name: x_end, kind: final, of: x.y}, {name: never, kind: max, of: c.y, window: [5, 6]}]
)";

TEST(RunDirectoryFiles, TheTraceHasOneColumnPerEntryAndShortestNumbers) {
  LoggedData d;
  d.times = {0, 0.1, 0.30000000000000004};
  d.signals = {{"plant/a.y", {{1, 2, 3}, {0.1, 1e-7, std::numeric_limits<double>::quiet_NaN()}}},
               {"k.y", {{-2.5, 1e300, 5}}}};
  EXPECT_EQ(FormatTraceCsv(d),
            "t,plant/a.y[0],plant/a.y[1],k.y[0]\n"
            "0,1,0.1,-2.5\n"
            "0.1,2,1e-07,1e+300\n"
            "0.30000000000000004,3,nan,5\n");
  EXPECT_EQ(FormatTraceCsv(LoggedData{}), "t\n");
}

TEST(RunDirectoryFiles, ACompletedRunWritesEveryFileUnderOneMarker) {
  const fs::path dir = test::FreshFolder("io_run_directory", "completed") / "out";
  const DiagramFile file = ParseDiagramFile(kRamp, "ramp.yaml");
  const RunResult r = RunDiagramFile(file);
  RunDirectoryOptions options;
  options.run_id = "20260101T000000Z-1-0000abcd";
  std::ostringstream notes;
  options.notes = &notes;
  const std::vector<std::string> written = WriteRunDirectory(dir.string(), file, r, options);
  ASSERT_GE(written.size(), 5u);
  EXPECT_EQ(std::vector<std::string>(written.begin(), written.begin() + 4),
            (std::vector<std::string>{"trace.csv", "metrics.json", "diagram.yaml", "diagram.dot"}));
  EXPECT_EQ(written.back(), "run.json");
  EXPECT_EQ(CheckRunDirectory(dir.string(), DiagramRunLayout()), "");

  // The trace: the exact line at t = 0, 0.5, 1 (to the solver's tolerance).
  std::istringstream trace(test::ReadFileText(dir / "trace.csv"));
  std::string line;
  std::getline(trace, line);
  EXPECT_EQ(line, "t,x.y[0],c.y[0]");
  for (int k = 0; k <= 2; ++k) {
    ASSERT_TRUE(std::getline(trace, line));
    double t = 0, x = 0, c = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &x, &c), 3) << line;
    EXPECT_EQ(t, 0.5 * k);
    EXPECT_NEAR(x, 0.5 + 1.5 * t, 1e-12);
    EXPECT_EQ(c, 1.5);
  }
  EXPECT_FALSE(std::getline(trace, line));

  const std::string metrics = test::ReadFileText(dir / "metrics.json");
  EXPECT_THAT(metrics, StartsWith("{\n  \"run_id\": \"20260101T000000Z-1-0000abcd\",\n"));
  EXPECT_THAT(metrics, HasSubstr("\"status\": \"completed\",\n  \"reason\": \"\","));
  EXPECT_THAT(metrics, HasSubstr("\"t_final\": 1,\n  \"t_reached\": 1,"));
  EXPECT_THAT(metrics, HasSubstr("\"x_end\": " + FormatNumber(r.metrics[0].value) + ","));
  EXPECT_THAT(metrics, HasSubstr("\"never\": null\n"));
  EXPECT_THAT(metrics, HasSubstr("\"metric_notes\": {\n    \"never\": \"no sample in the window [5, 6] s"));
  EXPECT_THAT(metrics, HasSubstr("\"steps\": " + std::to_string(r.stats.steps) + ","));
  const std::string marker = test::ReadFileText(dir / "run.json");
  EXPECT_THAT(marker, HasSubstr("\"program\": \"blockwork\",\n  \"status\": \"completed\","));

  // The saved diagram is the file as run, and carries the id.
  const std::string yaml = test::ReadFileText(dir / "diagram.yaml");
  EXPECT_THAT(yaml, StartsWith("# blockwork run 20260101T000000Z-1-0000abcd\n"));
  const DiagramFile again = ParseDiagramFile(yaml, "diagram.yaml");
  EXPECT_EQ(FormatDiagramFile(again), FormatDiagramFile(file));
  EXPECT_THAT(test::ReadFileText(dir / "diagram.dot"), StartsWith("// blockwork run 20260101T000000Z-1-0000abcd\ndigraph"));
  EXPECT_THAT(test::ReadFileText(dir / "diagram.dot"), ::testing::Not(HasSubstr("log_")));  // the loggers are not drawn
  if (fs::exists(dir / "diagram.svg")) {
    EXPECT_THAT(test::ReadFileText(dir / "diagram.svg"), HasSubstr("<!-- blockwork run 20260101T000000Z-1-0000abcd -->\n<svg"));
  } else {
    EXPECT_THAT(notes.str(), HasSubstr("dot (graphviz) not found"));
  }
}

TEST(RunDirectoryFiles, TheEndTimeUsedIsSavedAndAFailedRunSaysSo) {
  const fs::path dir = test::FreshFolder("io_run_directory", "failed");
  const DiagramFile file = ParseDiagramFile(kRamp, "ramp.yaml");
  // A first run leaves a figure of its own and the user's notes.
  RunSettings longer;
  longer.t_final = 1.5;
  WriteRunDirectory(dir.string(), file, RunDiagramFile(file, longer));
  EXPECT_EQ(ParseDiagramFile(test::ReadFileText(dir / "diagram.yaml"), "d.yaml").simulation.t_final, 1.5);
  std::ofstream(dir / "notes.txt") << "mine";
  fs::create_directories(dir / "figures");
  std::ofstream(dir / "figures" / "log_0_x.y.png") << "old";
  // A second run that failed: its files replace the first's, the marker says "failed".
  RunResult failed = RunDiagramFile(file);
  failed.status = RunStatus::kFailed;
  failed.reason = "diverged at t = 1 s: ramp/x.x0 = 2 (guard: finite and |x| <= 1)";
  const std::vector<std::string> written = WriteRunDirectory(dir.string(), file, failed);
  EXPECT_EQ(CheckRunDirectory(dir.string(), DiagramRunLayout()), "");
  EXPECT_THAT(test::ReadFileText(dir / "run.json"), HasSubstr("\"status\": \"failed\""));
  EXPECT_THAT(test::ReadFileText(dir / "metrics.json"),
              HasSubstr("\"status\": \"failed\",\n  \"reason\": \"diverged at t = 1 s: ramp/x.x0 = 2"));
  EXPECT_FALSE(fs::exists(dir / "figures"));  // the old figure is gone with its folder
  EXPECT_EQ(test::ReadFileText(dir / "notes.txt"), "mine");
  EXPECT_EQ(ParseDiagramFile(test::ReadFileText(dir / "diagram.yaml"), "d.yaml").simulation.t_final, 1.0);
}

}  // namespace
}  // namespace blockwork::io
