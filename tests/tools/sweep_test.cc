// `blockwork sweep` as a user runs it: a study's output, the same
// results.csv for any number of threads, a study killed mid-way (SIGKILL,
// SIGINT) and resumed gives the uninterrupted run's results, and bad input
// is exit status 2 with nothing written.
#include "tools/command.h"

#include <blockwork/framework/run_directory.h>
#include <blockwork/studies/run_study.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <fstream>
#include <thread>

namespace blockwork {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

void Write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// x' = k x, x(0) = x0, with a step of at most 0.2 ms: about 5,000 steps a
// case, a few milliseconds.
const char* kDecay = R"(name: decay
blocks:
  - {name: x, type: integrator, parameters: {initial_value: 1}}
  - {name: k, type: gain, parameters: {k: -1}}
connections: ["x.y -> k.u", "k.y -> x.u"]
simulation: {t_final: 1, max_step: 0.0002}
log: {period: 0.5, ports: [x.y]}
metrics:
  - {name: x_end, kind: final, of: x.y}
)";

const char* kStudy = R"(blockwork_study: 1
diagram: decay.yaml
samples: 60
parameters:
  - {path: k.k, values: [-1, -2]}
  - {path: x.initial_value, uniform: [1, 2]}
)";

fs::path Folder(const std::string& name) {
  const fs::path dir = test::FreshFolder("tools_sweep", name);
  Write(dir / "decay.yaml", kDecay);
  Write(dir / "study.yaml", kStudy);
  return dir;
}

long JournaledCases(const fs::path& dir) {
  const std::string text = test::ReadFileText(dir / studies::StudyRecorder::kJournal);
  long n = 0;
  for (std::size_t at = text.find("\ncase\t"); at != std::string::npos; at = text.find("\ncase\t", at + 1)) ++n;
  return n;
}

// Starts a sweep into dir/`out`, waits until it journaled `cases` cases
// (at most 60 s) and sends it `signal`.
Result Interrupt(const fs::path& dir, const std::string& out, long cases, int signal) {
  const pid_t pid = StartBlockwork(dir, {"sweep", "study.yaml", "--out", out, "--threads", "1"});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (JournaledCases(dir / out) < cases && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ::kill(pid, signal);
  return FinishBlockwork(dir, pid);
}

TEST(BlockworkSweep, WritesAWholeStudyTheSameForAnyNumberOfThreads) {
  const fs::path dir = Folder("threads");
  const Result one = Blockwork(dir, {"sweep", "study.yaml", "--out", "one", "--threads", "1"});
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_THAT(one.out, HasSubstr("120 cases: 120 completed (120 run now; 1 thread,"));
  EXPECT_THAT(one.out, HasSubstr("one/results.csv\n"));
  EXPECT_THAT(one.err, HasSubstr("`blockwork sweep --resume one` finishes it"));
  const Result two = Blockwork(dir, {"sweep", "study.yaml", "--out", "two", "--threads", "2"});
  ASSERT_EQ(two.status, 0) << two.err;
  const std::string results = test::ReadFileText(dir / "one" / "results.csv");
  EXPECT_EQ(results, test::ReadFileText(dir / "two" / "results.csv"));
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 121);
  EXPECT_EQ(CheckRunDirectory((dir / "two").string(), studies::StudyRunLayout()), "");
  // Run again into a finished study's folder: replaced.
  const Result again = Blockwork(dir, {"sweep", "study.yaml", "--out", "two", "--threads", "2", "--t-final", "0.5"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(test::ReadFileText(dir / "two" / "results.csv"), results);
  EXPECT_EQ(CheckRunDirectory((dir / "two").string(), studies::StudyRunLayout()), "");
}

TEST(BlockworkSweep, AKilledStudyResumesToTheUninterruptedResults) {
  const fs::path dir = Folder("kill");
  ASSERT_EQ(Blockwork(dir, {"sweep", "study.yaml", "--out", "whole", "--threads", "2"}).status, 0);
  for (const int signal : {SIGKILL, SIGINT}) {
    const std::string out = signal == SIGKILL ? "killed" : "interrupted";
    const Result cut = Interrupt(dir, out, 5, signal);
    if (signal == SIGKILL) EXPECT_EQ(cut.signal, SIGKILL);
    else EXPECT_EQ(cut.status, 128 + SIGINT) << cut.err;
    const long journaled = JournaledCases(dir / out);
    ASSERT_GE(journaled, 5);
    ASSERT_LT(journaled, 120) << "the study ended before the signal; make its cases longer";
    EXPECT_FALSE(fs::exists(dir / out / "results.csv"));
    EXPECT_FALSE(fs::exists(dir / out / kRunMarker));
    // Starting afresh there is refused: it would lose the journal.
    const Result refused = Blockwork(dir, {"sweep", "study.yaml", "--out", out});
    EXPECT_EQ(refused.status, 2);
    EXPECT_THAT(refused.err, HasSubstr("holds an unfinished study"));
    const Result resumed = Blockwork(dir, {"sweep", "--resume", out, "--threads", "2"});
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_THAT(resumed.out, HasSubstr("from the journal"));
    EXPECT_EQ(test::ReadFileText(dir / out / "results.csv"), test::ReadFileText(dir / "whole" / "results.csv")) << out;
    EXPECT_EQ(CheckRunDirectory((dir / out).string(), studies::StudyRunLayout()), "");
  }
}

TEST(BlockworkSweep, AProgressBarOnATerminalOnly) {
  const fs::path dir = Folder("progress");
  const Result r = BlockworkOnTerminal(dir, {"sweep", "study.yaml", "--out", "o", "--threads", "1"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.err, ::testing::MatchesRegex("(.|\r|\n)*\rcases [0-9]+ / 120 \\[#*-*\\] +[0-9]+%  0 failed  ETA [0-9?]+( s)?(.|\r|\n)*"));
  EXPECT_THAT(r.err, HasSubstr("\rcases 120 / 120 [########################] 100%  0 failed  ETA 0 s"));
  EXPECT_THAT(r.out, ::testing::StartsWith("120 cases: 120 completed"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("\r")));
}

TEST(BlockworkSweep, BadInputIsExitTwoAndWritesNothing) {
  const fs::path dir = Folder("bad");
  Write(dir / "typo.yaml", "diagram: decay.yaml\nparameters:\n  - {path: k.kk, values: [1]}\n");
  const Result typo = Blockwork(dir, {"sweep", "typo.yaml", "--out", "o"});
  EXPECT_EQ(typo.status, 2);
  EXPECT_THAT(typo.err, HasSubstr("typo.yaml:3:"));
  EXPECT_THAT(typo.err, HasSubstr("has no parameter 'kk'"));
  EXPECT_FALSE(fs::exists(dir / "o"));
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"sweep", "study.yaml"}, {"sweep", "--out", "o"}, {"sweep", "study.yaml", "--resume", "o"},
        {"sweep", "study.yaml", "--out", "o", "--threads", "0"}, {"sweep", "study.yaml", "--out", "o", "--t-final", "-1"}}) {
    const Result r = Blockwork(dir, args);
    EXPECT_EQ(r.status, 2) << args.back() << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "o")) << args.back();
  }
  const Result nothing = Blockwork(dir, {"sweep", "--resume", "o"});
  EXPECT_EQ(nothing.status, 2);
  EXPECT_THAT(nothing.err, HasSubstr("holds no study journal"));
}

}  // namespace
}  // namespace blockwork
