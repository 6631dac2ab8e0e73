// `mpirun -n N blockwork sweep`, run as a user runs it: the built command
// under OpenMPI's mpirun (both paths from CMake), kept on this machine
// (shared memory between the ranks, the launcher on loopback), each run
// killed with its process group after 120 s. The same study run on
// threads and on 1 or 2 ranks must give the same results.csv byte for
// byte; a long case on rank 0 must leave every other case to rank 1; a
// start-up error must end every rank; --resume must finish a journal.
#include "support/child_process.h"
#include "support/test_folders.h"

#include <blockwork/framework/run_directory.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace blockwork {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr int kTimeoutS = 120;

void Write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

using Result = test::ProgramResult;

// Runs `args` (args[0] a program path) in `cwd` with `env` added to the
// environment, its process group killed whole after kTimeoutS.
Result Launch(const fs::path& cwd, std::vector<std::string> args, const std::vector<std::string>& env = {}) {
  return test::RunProgram(cwd, args, env, kTimeoutS);
}

// OpenMPI kept on this machine and quiet: shared memory between ranks
// (vader, without the cross-memory attach a sandbox may forbid), the
// launcher's own channel on loopback, more ranks than cores allowed, no
// binding (a rank's worker threads use every core), OpenMPI's leaks at exit
// suppressed for the sanitized build (nothing of blockwork's).
std::vector<std::string> MpirunArgs(int ranks) {
  std::vector<std::string> a = {BLOCKWORK_MPIEXEC};
  if (::geteuid() == 0) a.push_back("--allow-run-as-root");
  for (const char* s : {"--oversubscribe", "--bind-to", "none", "--mca", "btl", "self,vader", "--mca",
                        "btl_vader_single_copy_mechanism", "none", "--mca", "oob_tcp_if_include", "lo", "-x",
                        "LSAN_OPTIONS"})
    a.push_back(s);
  a.push_back("-n");
  a.push_back(std::to_string(ranks));
  return a;
}
// OpenMPI's libraries have no frame pointers: only the slow unwinder
// finds their frames in a leak's stack, for the suppressions to match.
const std::string kLsan =
    std::string("LSAN_OPTIONS=suppressions=") + BLOCKWORK_MPI_SUPPRESSIONS + ":fast_unwind_on_malloc=0";

// For a run that must fail on every rank by itself: mpirun leaves each rank
// to end on its own (it would kill the others when the first one fails) and
// each rank's exit status is printed, "rank exited N". A rank left waiting
// shows as the timeout.
const std::vector<std::string> kNoAbort = {"--mca", "orte_abort_on_non_zero_status", "0"};
const std::vector<std::string> kExitStatus = {"/bin/sh", "-c",
                                              "\"$0\" \"$@\"; s=$?; echo \"rank exited $s\" >&2; exit $s",
                                              BLOCKWORK_PROGRAM};

// `mpirun -n ranks blockwork sweep args...` in `cwd`.
Result MpiSweep(const fs::path& cwd, int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> all = MpirunArgs(ranks);
  all.push_back(BLOCKWORK_PROGRAM);
  all.push_back("sweep");
  all.insert(all.end(), args.begin(), args.end());
  return Launch(cwd, all, {kLsan});
}
// `blockwork sweep args...` in `cwd`, without MPI.
Result Sweep(const fs::path& cwd, const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  std::vector<std::string> all = {BLOCKWORK_PROGRAM, "sweep"};
  all.insert(all.end(), args.begin(), args.end());
  return Launch(cwd, all, env);
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

// timing.csv's rank of each case (header: case, rank, thread, build_s, run_s).
std::map<long, int> RankOfCase(const fs::path& out) {
  const std::vector<std::string> lines = Lines(test::ReadFileText(out / "timing.csv"));
  EXPECT_FALSE(lines.empty());
  if (lines.empty()) return {};
  EXPECT_EQ(Cells(lines[0]).at(0), "case");
  EXPECT_EQ(Cells(lines[0]).at(1), "rank");
  std::map<long, int> ranks;
  for (size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> c = Cells(lines[k]);
    EXPECT_TRUE(ranks.emplace(std::stol(c.at(0)), std::stoi(c.at(1))).second) << "case " << c.at(0) << " twice";
  }
  return ranks;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// x' = c, x(0) = x0: x(t) = x0 + c t, sampled by a zero-order hold of
// period h.period (each sample an event of the simulator: the smaller the
// period, the longer the case).
const char* kHeld = R"(name: held
blocks:
  - {name: c, type: constant, parameters: {value: 1.5}}
  - {name: x, type: integrator, parameters: {initial_value: 0.5}}
  - {name: h, type: zero_order_hold, parameters: {period: 0.01, size: 1}}
connections: ["c.y -> x.u", "x.y -> h.u"]
simulation: {t_final: 0.5, rtol: 1e-9, atol: 1e-12}
log: {period: 0.125, ports: [x.y, h.y]}
metrics:
  - {name: x_end, kind: final, of: x.y}
  - {name: h_end, kind: final, of: h.y}
)";

// 3 grid points x 4 draws: 12 cases, each with its own drawn x0.
const char* kGrid = R"(name: grid
diagram: held.yaml
seed: 7
parameters:
  - {path: c.value, values: [-1, 0.5, 2]}
  - {path: x.initial_value, uniform: [0, 1]}
samples: 4
)";

// Case 0 samples 400 times as often as the others: 400 x the events, so
// that even on a loaded machine rank 1 is through the other five long
// before rank 0 is through case 0 (at 20 x, a rank 1 descheduled for
// 40 ms let rank 0 take a short case).
const char* kOneLong = R"(name: one_long
diagram: held.yaml
parameters:
  - {path: h.period, values: [0.0000025, 0.001, 0.00099, 0.00098, 0.00097, 0.00096]}
)";

fs::path Folder(const std::string& name) {
  const fs::path dir = test::FreshFolder("studies_mpi", name);
  Write(dir / "held.yaml", kHeld);
  Write(dir / "grid.yaml", kGrid);
  Write(dir / "one_long.yaml", kOneLong);
  return dir;
}

TEST(MpiSweep, ResultsAreTheSameByteForByteOnThreadsAndOnOneOrTwoRanks) {
  const fs::path dir = Folder("same");
  const Result threads = Sweep(dir, {"grid.yaml", "--out", "threads", "--threads", "2"});
  ASSERT_EQ(threads.status, 0) << threads.err;
  const std::string expected = test::ReadFileText(dir / "threads" / "results.csv");
  const std::vector<std::string> rows = Lines(expected);
  ASSERT_EQ(rows.size(), 13u) << expected;  // the header and 12 cases
  for (size_t k = 1; k < rows.size(); ++k) EXPECT_THAT(rows[k], HasSubstr(",completed,")) << rows[k];

  struct Config {
    int ranks;
    int threads;
  };
  for (const Config run : {Config{1, 1}, Config{2, 1}, Config{2, 2}}) {
    const std::string out = "mpi_" + std::to_string(run.ranks) + "x" + std::to_string(run.threads);
    const Result r = MpiSweep(dir, run.ranks, {"grid.yaml", "--out", out, "--threads", std::to_string(run.threads)});
    ASSERT_EQ(r.status, 0) << out << "\n" << r.out << r.err;
    EXPECT_EQ(test::ReadFileText(dir / out / "results.csv"), expected) << out;
    // Each case once, on a rank of the run; study.json counts the ranks.
    const std::map<long, int> ranks = RankOfCase(dir / out);
    ASSERT_EQ(ranks.size(), 12u) << out;
    for (const auto& [id, rank] : ranks) {
      EXPECT_GE(rank, 0) << out << " case " << id;
      EXPECT_LT(rank, run.ranks) << out << " case " << id;
    }
    EXPECT_THAT(test::ReadFileText(dir / out / "study.json"), HasSubstr("\"ranks\": " + std::to_string(run.ranks)))
        << out;
    EXPECT_EQ(Lines(test::ReadFileText(dir / out / "journal.txt")).size(),
              Lines(test::ReadFileText(dir / "threads" / "journal.txt")).size())
        << out;
  }
}

TEST(MpiSweep, ALongCaseOnRankZeroLeavesEveryOtherCaseToRankOne) {
  const fs::path dir = Folder("long");
  const Result r = MpiSweep(dir, 2, {"one_long.yaml", "--out", "out", "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  // Rank 0's one worker takes case 0 before rank 1 is served; while it runs
  // that case (400 x the others' events), rank 1 takes and finishes the
  // other five: the queue never waits for rank 0.
  const std::map<long, int> ranks = RankOfCase(dir / "out");
  ASSERT_EQ(ranks.size(), 6u);
  EXPECT_EQ(ranks.at(0), 0);
  for (long id = 1; id < 6; ++id) EXPECT_EQ(ranks.at(id), 1) << "case " << id;

  const Result threads = Sweep(dir, {"one_long.yaml", "--out", "threads", "--threads", "1"});
  ASSERT_EQ(threads.status, 0) << threads.err;
  EXPECT_EQ(test::ReadFileText(dir / "out" / "results.csv"), test::ReadFileText(dir / "threads" / "results.csv"));
}

// Drops the last `n` lines of `path`.
void DropLastLines(const fs::path& path, size_t n) {
  std::vector<std::string> lines = Lines(test::ReadFileText(path));
  ASSERT_GT(lines.size(), n);
  lines.resize(lines.size() - n);
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  Write(path, text);
}

TEST(MpiSweep, AnUnfinishedStudyStopsEveryRankWithoutResumeAndResumesOnTwoRanks) {
  const fs::path dir = Folder("resume");
  const Result whole = Sweep(dir, {"grid.yaml", "--out", "whole", "--threads", "2"});
  ASSERT_EQ(whole.status, 0) << whole.err;
  // A study stopped after some cases: its journal without the last 7, no marker.
  const Result first = MpiSweep(dir, 2, {"grid.yaml", "--out", "out"});
  ASSERT_EQ(first.status, 0) << first.out << first.err;
  for (const char* f : {"results.csv", "timing.csv", "study.json", kRunMarker}) fs::remove(dir / "out" / f);
  DropLastLines(dir / "out" / "journal.txt", 7);
  const std::string journal = test::ReadFileText(dir / "out" / "journal.txt");

  // Without --resume rank 0 refuses the folder: both ranks end with its
  // message and exit status 2 (none waits for the other), and the journal
  // is untouched.
  std::vector<std::string> args = MpirunArgs(2);
  args.pop_back();  // the rank count goes after the MCA option
  args.pop_back();
  args.insert(args.end(), kNoAbort.begin(), kNoAbort.end());
  args.insert(args.end(), {"-n", "2"});
  args.insert(args.end(), kExitStatus.begin(), kExitStatus.end());
  for (const char* a : {"sweep", "grid.yaml", "--out", "out"}) args.push_back(a);
  const Result refused = Launch(dir, args, {kLsan});
  EXPECT_THAT(refused.err, Not(HasSubstr("[killed after")));
  EXPECT_EQ(Count(refused.err, "holds an unfinished study"), 2u) << refused.err;
  EXPECT_EQ(Count(refused.err, "rank exited 2"), 2u) << refused.err;
  EXPECT_EQ(test::ReadFileText(dir / "out" / "journal.txt"), journal);
  EXPECT_FALSE(fs::exists(dir / "out" / "results.csv"));

  // --resume runs the 7 cases left, on either rank, and gives the whole
  // study's results.csv.
  const Result resumed = MpiSweep(dir, 2, {"--resume", "out"});
  ASSERT_EQ(resumed.status, 0) << resumed.out << resumed.err;
  EXPECT_EQ(test::ReadFileText(dir / "out" / "results.csv"), test::ReadFileText(dir / "whole" / "results.csv"));
  EXPECT_THAT(test::ReadFileText(dir / "out" / "study.json"), HasSubstr("\"resumed\": 5"));
  EXPECT_EQ(RankOfCase(dir / "out").size(), 12u);
}

TEST(MpiSweep, ARankThatReadADifferentDiagramFileStopsEveryRankBeforeAnyCase) {
  const fs::path dir = Folder("differ");
  const fs::path a = dir / "a", b = dir / "b";
  fs::create_directories(a);
  fs::create_directories(b);
  for (const fs::path& d : {a, b}) fs::copy_file(dir / "grid.yaml", d / "grid.yaml");
  fs::copy_file(dir / "held.yaml", a / "held.yaml");
  std::string other = kHeld;
  other.replace(other.find("value: 1.5"), 10, "value: 2.5");
  Write(b / "held.yaml", other);
  // Two ranks, each started in its own folder (mpirun's MPMD form).
  std::vector<std::string> args = MpirunArgs(1);
  args.pop_back();
  args.pop_back();
  args.insert(args.end(), kNoAbort.begin(), kNoAbort.end());
  for (const fs::path& d : {a, b}) {
    if (d == b) args.push_back(":");
    args.insert(args.end(), {"-n", "1", "-wdir", d.string()});
    args.insert(args.end(), kExitStatus.begin(), kExitStatus.end());
    args.insert(args.end(), {"sweep", "grid.yaml", "--out", "out"});
  }
  const Result r = Launch(dir, args, {kLsan});
  EXPECT_THAT(r.err, Not(HasSubstr("[killed after")));
  // Both ranks end with rank 1's message (the file and both hashes) and exit status 2.
  EXPECT_EQ(Count(r.err, "rank 1: held.yaml: differs from rank 0's (SHA-256 " + Sha256Hex(other) + " on rank 1, " +
                             Sha256Hex(kHeld) + " on rank 0)"),
            2u)
      << r.err;
  EXPECT_EQ(Count(r.err, "rank exited 2"), 2u) << r.err;
  EXPECT_FALSE(fs::exists(a / "out"));  // rank 0 opened no folder
  EXPECT_FALSE(fs::exists(b / "out"));
}

TEST(MpiSweep, WithoutThreadsTheRanksShareTheMachinesCores) {
  const fs::path dir = Folder("default_threads");
  const Result r = MpiSweep(dir, 2, {"grid.yaml", "--out", "out"});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  // 2 ranks on this machine: each runs cores / 2 worker threads (at least one).
  const int expected = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / 2);
  EXPECT_THAT(test::ReadFileText(dir / "out" / "study.json"), HasSubstr("\"threads\": " + std::to_string(expected) + ","));
  for (const std::string& line : Lines(test::ReadFileText(dir / "out" / "timing.csv"))) {
    if (line.rfind("case", 0) == 0) continue;
    EXPECT_LT(std::stoi(Cells(line).at(2)), expected) << line;  // the thread column
  }
}

TEST(MpiSweep, APlainRunNeverInitializesMpi) {
  const fs::path dir = Folder("plain");
  // OpenMPI cannot initialize with a transport that does not exist: a run
  // that initialized MPI would fail.
  const std::string no_btl = "OMPI_MCA_btl=no_such_transport";
  const Result plain = Sweep(dir, {"grid.yaml", "--out", "out"}, {no_btl});
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_THAT(test::ReadFileText(dir / "out" / "study.json"), HasSubstr("\"ranks\": 1"));
  // The launcher's environment is what makes the command initialize MPI.
  const Result launched = Sweep(dir, {"grid.yaml", "--out", "launched"}, {no_btl, "OMPI_COMM_WORLD_SIZE=1"});
  EXPECT_NE(launched.status, 0);
  // OpenMPI's words vary ("MPI_INIT failed", or "An error occurred in
  // MPI_Init_thread" when its help text is lost): either names MPI_Init.
  EXPECT_THAT(launched.err, ::testing::AnyOf(HasSubstr("MPI_INIT"), HasSubstr("MPI_Init_thread"))) << launched.err;
  EXPECT_FALSE(fs::exists(dir / "launched" / "results.csv"));
}

}  // namespace
}  // namespace blockwork
