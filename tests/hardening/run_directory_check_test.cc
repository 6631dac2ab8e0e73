// The run-directory functions (framework/run_directory.h) with
// paper_reproduction's layout (PaperRunLayout), in-process: the completion
// marker lists every file (size, SHA-256) under the run's id, the check
// refuses any folder that does not hold exactly one run, and a new run's
// clearing removes the previous run's files and nothing else.
#include "support/test_folders.h"
#include <blockwork/diagrams/paper_run.h>
#include <blockwork/framework/atomic_file.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace blockwork::diagrams {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

fs::path Fresh(const std::string& name) { return test::FreshFolder("hardening_run_directory_check", name); }

void Put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// A folder as one run leaves it: two variants' files, a figure, the tables.
std::vector<std::string> MakeRun(const fs::path& dir, const std::string& id) {
  std::vector<std::string> files;
  for (const std::string v : {"nominal", "no_observer"}) {
    Put(dir / v / "trace.csv", "t,x\n0,1\n");
    Put(dir / v / "metrics.json", "{\n  \"run_id\": \"" + id + "\",\n  \"status\": \"completed\"\n}\n");
    Put(dir / v / "figures" / "fig01_motor_angle_1.png", "PNG");
    for (const char* f : {"trace.csv", "metrics.json", "figures/fig01_motor_angle_1.png"}) files.push_back(v + "/" + f);
  }
  Put(dir / "ablations.md", "# Ablations\n\nRun `" + id + "`.\n");
  files.push_back("ablations.md");
  WriteRunMarker(dir.string(), id, "test", files);
  return files;
}

TEST(RunDirectoryCheck, AWholeRunPasses) {
  const fs::path dir = Fresh("whole");
  MakeRun(dir, "run-1");
  EXPECT_EQ(CheckRunDirectory(dir.string(), PaperRunLayout()), "");
  // A file the program never writes (a user's note, an image of theirs
  // beside the figures) does not matter.
  Put(dir / "notes.txt", "mine\n");
  Put(dir / "nominal" / "figures" / "sketch.png", "mine");
  EXPECT_EQ(CheckRunDirectory(dir.string(), PaperRunLayout()), "");
}

TEST(RunDirectoryCheck, EveryWayOfMixingRunsIsRefused) {
  const fs::path dir = Fresh("mixed");
  EXPECT_THAT(CheckRunDirectory(dir.string(), PaperRunLayout()), StartsWith("no completion marker 'run.json'"));
  MakeRun(dir, "run-1");
  // A file rewritten by another run (same size, other bytes).
  Put(dir / "nominal" / "trace.csv", "t,x\n0,2\n");
  EXPECT_THAT(CheckRunDirectory(dir.string(), PaperRunLayout()), HasSubstr("'nominal/trace.csv' is not the file run run-1 wrote"));
  MakeRun(dir, "run-1");
  Put(dir / "nominal" / "trace.csv", "t,x\n0,1\n0.001,1\n");
  EXPECT_THAT(CheckRunDirectory(dir.string(), PaperRunLayout()), HasSubstr("'nominal/trace.csv' has 16 bytes; run run-1 wrote 8"));
  // A metrics.json of another run, listed as if it were this run's.
  std::vector<std::string> files = MakeRun(dir, "run-1");
  Put(dir / "no_observer" / "metrics.json", "{\n  \"run_id\": \"run-2\"\n}\n");
  WriteRunMarker(dir.string(), "run-1", "test", files);
  EXPECT_THAT(CheckRunDirectory(dir.string(), PaperRunLayout()),
              HasSubstr("'no_observer/metrics.json' is from run 'run-2', the marker names run run-1"));
  // A listed file gone.
  MakeRun(dir, "run-1");
  fs::remove(dir / "ablations.md");
  EXPECT_THAT(CheckRunDirectory(dir.string(), PaperRunLayout()), HasSubstr("'ablations.md' of run run-1 is missing"));
  // A file a run writes, not listed (left by another run).
  MakeRun(dir, "run-1");
  Put(dir / "nominal" / "figures" / "fig05_force.svg", "<svg/>");
  EXPECT_THAT(CheckRunDirectory(dir.string(), PaperRunLayout()), HasSubstr("'nominal/figures/fig05_force.svg' is not listed"));
  fs::remove(dir / "nominal" / "figures" / "fig05_force.svg");
  Put(dir / "metrics.md", "# Metrics\n");
  EXPECT_THAT(CheckRunDirectory(dir.string(), PaperRunLayout()), HasSubstr("'metrics.md' is not listed"));
  fs::remove(dir / "metrics.md");
  // A temporary file: a run in progress, or one that was killed.
  Put(dir / "nominal" / ".trace.csv.tmp.123.456", "partial");
  EXPECT_THAT(CheckRunDirectory(dir.string(), PaperRunLayout()), HasSubstr("'nominal/.trace.csv.tmp.123.456' is a temporary file"));
  fs::remove(dir / "nominal" / ".trace.csv.tmp.123.456");
  EXPECT_EQ(CheckRunDirectory(dir.string(), PaperRunLayout()), "");
  // A marker without an id, or listing a path outside the folder.
  Put(dir / "run.json", "{\n  \"files\": []\n}\n");
  EXPECT_THAT(CheckRunDirectory(dir.string(), PaperRunLayout()), HasSubstr("'run.json' names no run id"));
  Put(dir / "run.json",
      "{\n  \"run_id\": \"x\",\n  \"files\": [\n    {\"path\": \"../escape\", \"size\": 0, \"sha256\": \"" +
          std::string(64, '0') + "\"}\n  ]\n}\n");
  EXPECT_THAT(CheckRunDirectory(dir.string(), PaperRunLayout()), HasSubstr("lists '../escape', outside the folder"));
}

TEST(RunDirectoryCheck, TheMarkerListsOnlyPlainPathsInsideTheFolder) {
  const fs::path dir = Fresh("plain");
  Put(dir / "a.txt", "a");
  for (const std::string bad : {"../a.txt", "/etc/passwd", "./a.txt", "", "a\"b"})
    EXPECT_THROW(WriteRunMarker(dir.string(), "id", "test", {bad}), Error) << bad;
  EXPECT_THROW(WriteRunMarker(dir.string(), "id", "test", {"missing.txt"}), Error);
  EXPECT_FALSE(fs::exists(dir / "run.json"));
}

TEST(RunDirectoryCheck, ClearingRemovesThePreviousRunAndNothingElse) {
  const fs::path dir = Fresh("clear");
  MakeRun(dir, "run-1");
  // What else a run may have left: files of the single-variant layout, an
  // old figure, the fixed-name temporaries of old versions, a dead
  // process's temporary (pid 999999999 > pid_max) and gnuplot folder.
  for (const char* f : {"trace.csv", "metrics.json", "diagram.dot", "diagram_overview.svg", "figures/fig10_x.png",
                        "figures/ablation_x_error.svg", "diagram.svg.tmp", ".metrics.json.tmp.999999999.42",
                        "figures/.tmp.999999999.AbC123/fig01.png", "figures/.tmp/fig02.png"})
    Put(dir / f, "old");
  // What must stay: a user's files, and a temporary of a live process (this one).
  const std::string live = ".trace.csv.tmp." + std::to_string(::getpid()) + ".7";
  for (const std::string& f :
       std::vector<std::string>{"notes.txt", "nominal/my_analysis.py", "figures/README", "figures/logo.png", live})
    Put(dir / f, "keep");
  ClearRunDirectory(dir.string(), PaperRunLayout());
  EXPECT_EQ(test::SortedEntries(dir, true), (std::vector<std::string>{live, "figures", "figures/README", "figures/logo.png", "nominal",
                                            "nominal/my_analysis.py", "notes.txt"}));
  // Twice is the same as once.
  ClearRunDirectory(dir.string(), PaperRunLayout());
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
}

}  // namespace
}  // namespace blockwork::diagrams
