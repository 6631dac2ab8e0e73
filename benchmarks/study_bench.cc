// Studies (studies/run_study.h, docs/performance.md "Studies"): how many
// cases a second a study runs on one and on two workers, and what a case
// costs besides its simulation.
//
// The scenario: the shipped study diagrams/paper/studies/gains.yaml (75
// cases of the paper loop, diagrams/paper/nominal.yaml, over a grid of the
// rigid controller's gains) with each case's end time 2 s. Every figure is
// wall time (UseRealTime): a worker's throughput is what a study is for.
//
//   Threads/<n>:  studies::RunStudy in this process on n worker threads.
//                 Also, from the run's timing.csv and its StudySummary,
//                 the per-case overhead: build_ms (copying the parsed file,
//                 setting the case's values, building the diagram, context
//                 and simulator: timing.csv's build_s), run_ms (the
//                 simulation, PreparedRun::Run: run_s), row_ms (taking the
//                 case's diagram and simulator down, formatting the row,
//                 appending it to the journal: the worker's time per case
//                 less the two), overhead_pct = (build + row) / run, and
//                 study_ms, what the study costs
//                 once (the layout, the cases, the output files, the
//                 runner's wake-up) = wall time less the cases' times / n.
//   Overhead/case: the same overhead in CPU time, paired: each case of the
//                 study run whole (RunCase to 2 s) and ended at t = 0 (all
//                 of RunCase but the steps), next to each other in
//                 alternating order; overhead_pct = fixed / (whole - fixed).
//   Sweep/<n>:    the built `blockwork sweep STUDY --threads n --t-final 2`
//                 as a child process: the same with the program's start,
//                 the loading of the files and the writing of the output;
//                 the process-level baseline of Ranks.
//   Ranks/<n>:    `mpirun -n n blockwork sweep ... --threads 1` (local:
//                 shared memory, `--mca btl self,vader`), when blockwork is
//                 built with the MPI runner (studies/mpi/).
//
// The summary after the table gives, per family, the cases a second on one
// and on two workers and the parallel efficiency rate(2) / (2 rate(1)), of
// the whole command and of the study alone (study.json's wall time).
// With --benchmark_repetitions the medians are used; with
// --benchmark_enable_random_interleaving=true the repetitions of the
// families alternate, so that both worker counts see the same load.
#include "bench_util.h"

#include <blockwork/studies/run_study.h>
#include <blockwork/studies/study_file.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace blockwork::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kEndTime = 2.0;  // [s] each case's end time

std::string StudyPath() { return std::string(BLOCKWORK_SOURCE_DIR) + "/diagrams/paper/studies/gains.yaml"; }

// A fresh output folder for one run (a study refuses a folder that holds an
// unfinished one, so each run starts from nothing).
std::string FreshFolder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("blockwork_bench_study_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir.string();
}

void RemoveFolders() {
  fs::remove_all(fs::temp_directory_path() / ("blockwork_bench_study_" + std::to_string(getpid())));
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double Elapsed(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// ---- in-process: studies::RunStudy ----------------------------------------------------------

// The sums of timing.csv's build_s and run_s columns.
std::pair<double, double> TimingSums(const std::string& dir) {
  std::istringstream in(ReadText(dir + "/timing.csv"));
  std::string line;
  std::getline(in, line);  // case,rank,thread,build_s,run_s
  double build = 0.0, run = 0.0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() != 5) throw Error("timing.csv in '" + dir + "': a row of " + std::to_string(cells.size()) + " cells; expected 5");
    build += std::stod(cells[3]);
    run += std::stod(cells[4]);
  }
  return {build, run};
}

void BM_Threads(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  studies::StudyFile study = studies::LoadStudyFile(StudyPath());
  study.t_final = kEndTime;
  const long cases = studies::CaseCount(study);
  studies::StudyOptions options;
  options.threads = threads;
  double build = 0.0, run = 0.0, case_s = 0.0, wall = 0.0;
  long ran = 0, completed = 0;
  for (auto _ : state) {
    options.out = FreshFolder("threads");
    const auto start = Clock::now();
    const studies::StudySummary s = studies::RunStudy(study, options);
    wall += Elapsed(start);
    const auto [b, r] = TimingSums(options.out);
    build += b;
    run += r;
    case_s += s.case_s;
    ran += s.ran;
    completed += s.counts[static_cast<std::size_t>(studies::CaseStatus::kCompleted)];
  }
  RemoveFolders();
  if (completed != ran) state.SkipWithError("a case did not complete");
  const double n = static_cast<double>(ran);
  state.counters["cases_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["study_cases_per_s"] = n / wall;
  state.counters["cases"] = static_cast<double>(cases);
  state.counters["build_ms"] = 1e3 * build / n;
  state.counters["run_ms"] = 1e3 * run / n;
  state.counters["row_ms"] = 1e3 * (case_s - build - run) / n;
  state.counters["overhead_pct"] = 100.0 * (case_s - run) / run;
  const double iterations = static_cast<double>(state.iterations());
  state.counters["study_ms"] = 1e3 * (wall - case_s / threads) / iterations;
}

BENCHMARK(BM_Threads)->Name("Threads")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// Process CPU time [ns] (RunCase runs on the calling thread; the loader
// moves to a thread of its own only for deeply nested files).
double CpuNs() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e9 * static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec);
}

// One case whole (RunCase to 2 s) against the same case ended at t = 0,
// which is all of RunCase but the steps: the copy of the file, the
// settings, the diagram, context and simulator built, initialized and
// taken down, the row. Measured in the same window, in alternating order,
// over every case of the study once (an iteration per case); CPU time, so
// a neighbour's load does not count.
void BM_CaseOverhead(benchmark::State& state) {
  studies::StudyFile study = studies::LoadStudyFile(StudyPath());
  study.t_final = kEndTime;
  studies::StudyFile empty = study;
  empty.t_final = 0.0;
  const studies::StudyLayout layout = studies::MakeStudyLayout(study);
  const std::vector<studies::StudyCase> cases = studies::GenerateCases(study);
  constexpr int kEmptyRuns = 1;
  double case_ns = 0.0, empty_ns = 0.0;
  std::vector<double> share;
  std::size_t k = 0;
  bool whole_first = true;
  auto whole = [&] {
    const double start = CpuNs();
    const studies::CaseRecord r = studies::RunCase(study, layout, cases[k]);
    if (r.status != studies::CaseStatus::kCompleted) state.SkipWithError(("case " + r.row + " did not complete").c_str());
    return CpuNs() - start;
  };
  auto fixed = [&] {
    const double start = CpuNs();
    for (int j = 0; j < kEmptyRuns; ++j) benchmark::DoNotOptimize(studies::RunCase(empty, layout, cases[k]));
    return (CpuNs() - start) / kEmptyRuns;
  };
  for (auto _ : state) {
    double w, f;
    if (whole_first) {
      w = whole();
      f = fixed();
    } else {
      f = fixed();
      w = whole();
    }
    whole_first = !whole_first;
    case_ns += w;
    empty_ns += f;
    share.push_back(f / (w - f));
    k = (k + 1) % cases.size();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["case_ms"] = 1e-6 * case_ns / n;
  state.counters["fixed_ms"] = 1e-6 * empty_ns / n;
  // The fixed part against the rest, the case's steps.
  state.counters["overhead_pct"] = 100.0 * empty_ns / (case_ns - empty_ns);
  state.counters["median_pct"] = 100.0 * Quantile(share, 0.5);
}

BENCHMARK(BM_CaseOverhead)->Name("Overhead/case")->Unit(benchmark::kMillisecond)->Iterations(75);

// ---- child processes: blockwork sweep, mpirun ------------------------------------------------

// Runs `argv` with its output into `log`; returns its exit status, or -1
// when it could not be started or did not exit normally.
int RunProgram(const std::vector<std::string>& argv, const std::string& log) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int started = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

// study.json's "totals": {..., "wall_s": W, ...}: the study's own wall time.
double StudyWallSeconds(const std::string& dir) {
  const std::string json = ReadText(dir + "/study.json");
  const auto totals = json.find("\"totals\"");
  const auto at = totals == std::string::npos ? totals : json.find("\"wall_s\":", totals);
  if (at == std::string::npos) throw Error("study.json in '" + dir + "': no totals.wall_s");
  return std::stod(json.substr(at + 9));
}

// Times `launcher` + `blockwork sweep STUDY --out DIR --threads T --t-final 2`.
void TimeSweep(benchmark::State& state, const std::vector<std::string>& launcher, int threads) {
  const long cases = studies::CaseCount(studies::LoadStudyFile(StudyPath()));
  double study_wall = 0.0, wall = 0.0;
  long runs = 0;
  for (auto _ : state) {
    const std::string out = FreshFolder("sweep");
    std::vector<std::string> argv = launcher;
    for (const std::string& a : {std::string(BLOCKWORK_PROGRAM), std::string("sweep"), StudyPath(), std::string("--out"),
                                 out, std::string("--threads"), std::to_string(threads), std::string("--t-final"),
                                 std::to_string(kEndTime)})
      argv.push_back(a);
    const std::string log = out + ".log";
    const auto start = Clock::now();
    const int status = RunProgram(argv, log);
    wall += Elapsed(start);
    if (status != 0) {
      state.SkipWithError((argv[0] + " exited with " + std::to_string(status) + ": " + ReadText(log)).c_str());
      break;
    }
    study_wall += StudyWallSeconds(out);
    ++runs;
  }
  RemoveFolders();
  if (runs == 0) return;
  state.counters["cases_per_s"] = benchmark::Counter(static_cast<double>(cases * runs), benchmark::Counter::kIsRate);
  state.counters["cases"] = static_cast<double>(cases);
  // What the command costs besides the study (the program's or mpirun's
  // start, loading the files, MPI_Init and _Finalize, exiting).
  state.counters["start_ms"] = 1e3 * (wall - study_wall) / static_cast<double>(runs);
  // The study's own rate, from its study.json (its wall_s).
  state.counters["study_cases_per_s"] = static_cast<double>(cases * runs) / study_wall;
}

void BM_Sweep(benchmark::State& state) { TimeSweep(state, {}, static_cast<int>(state.range(0))); }

BENCHMARK(BM_Sweep)->Name("Sweep")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

void BM_Ranks(benchmark::State& state) {
#ifdef BLOCKWORK_MPIEXEC
  std::vector<std::string> launcher{BLOCKWORK_MPIEXEC};
  if (geteuid() == 0) launcher.push_back("--allow-run-as-root");
  for (const char* a : {"--oversubscribe", "--mca", "btl", "self,vader", "-n"}) launcher.push_back(a);
  launcher.push_back(std::to_string(state.range(0)));
  TimeSweep(state, launcher, 1);
#else
  state.SkipWithError("blockwork is built without the MPI runner (studies/mpi/)");
#endif
}

BENCHMARK(BM_Ranks)->Name("Ranks")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

// ---- the summary: efficiency ---------------------------------------------------------------------

// Per family: cases a second on one and two workers, the efficiency
// rate(2) / (2 rate(1)) of the whole run and of the study alone (without
// the program's start), and the per-case overhead on one worker.
void PrintEfficiency(const RatioReporter& reporter) {
  std::map<std::string, std::map<std::string, const RatioReporter::Entry*>> by_family;
  for (const RatioReporter::Entry& e : reporter.entries())
    if (e.counters.count("cases_per_s") != 0) by_family[e.family][e.args] = &e;
  std::printf("\n%-10s %14s %14s %12s %18s %14s\n", "family", "1 [cases/s]", "2 [cases/s]", "efficiency",
              "study efficiency", "overhead [%]");
  for (const auto& [family, runs] : by_family) {
    if (runs.count("1") == 0 || runs.count("2") == 0) continue;
    const std::map<std::string, double>& c1 = runs.at("1")->counters;
    const std::map<std::string, double>& c2 = runs.at("2")->counters;
    const double efficiency = c2.at("cases_per_s") / (2.0 * c1.at("cases_per_s"));
    const double study_efficiency = c2.at("study_cases_per_s") / (2.0 * c1.at("study_cases_per_s"));
    std::printf("%-10s %14.2f %14.2f %12.3f %18.3f", family.c_str(), c1.at("cases_per_s"), c2.at("cases_per_s"),
                efficiency, study_efficiency);
    if (c1.count("overhead_pct") != 0)
      std::printf(" %14.2f\n", c1.at("overhead_pct"));
    else
      std::printf(" %14s\n", "-");
  }
}

int Main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  PrintEfficiency(reporter);
  benchmark::Shutdown();
  return 0;
}

}  // namespace
}  // namespace blockwork::bench

int main(int argc, char** argv) { return blockwork::bench::Main(argc, argv); }
