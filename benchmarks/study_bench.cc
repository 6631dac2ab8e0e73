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
// Every benchmark reports others_cores, the cores the machine's other
// processes used meanwhile (/proc/stat less this process and its
// children): this VM's 2 cores are shared, and a figure measured with
// others_cores above ~0.05 is the neighbours', not the runner's. The
// summary after the table takes each benchmark's fastest repetition (the
// least disturbed; run with --benchmark_repetitions=5
// --benchmark_enable_random_interleaving=true) and gives per family the
// cases a second on one and on two workers, the parallel efficiency
// rate(2) / (2 rate(1)) of the whole command and of the study alone
// (study.json's wall time), and the overhead.
#include "bench_util.h"

#include <cstdlib>

#include <blockwork/studies/run_study.h>
#include <blockwork/studies/study_file.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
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

// The machine's other work while a benchmark runs: this 2-core VM is shared,
// and a neighbour's build on one core halves what 2 workers can do. From
// /proc/stat (every process's CPU time) less this process's and its
// children's (getrusage): the cores the rest used on average.
class OtherLoad {
 public:
  void Start() {
    busy_s_ = MachineBusySeconds();
    own_s_ = OwnSeconds();
    start_ = Clock::now();
  }
  void Stop() {
    others_s_ += (MachineBusySeconds() - busy_s_) - (OwnSeconds() - own_s_);
    wall_s_ += Elapsed(start_);
  }
  double cores() const { return wall_s_ > 0 ? std::max(0.0, others_s_ / wall_s_) : 0.0; }

 private:
  static double MachineBusySeconds() {
    std::ifstream in("/proc/stat");
    std::string cpu;
    double user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
    in >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal;
    return (user + nice + system + irq + softirq + steal) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  static double OwnSeconds() {
    double s = 0.0;
    for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
      rusage u{};
      getrusage(who, &u);
      s += static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
    }
    return s;
  }
  double busy_s_{0}, own_s_{0}, others_s_{0}, wall_s_{0};
  Clock::time_point start_;
};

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
  OtherLoad others;
  for (auto _ : state) {
    options.out = FreshFolder("threads");
    const auto start = Clock::now();
    others.Start();
    const studies::StudySummary s = studies::RunStudy(study, options);
    others.Stop();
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
  state.counters["others_cores"] = others.cores();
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
  OtherLoad others;
  for (auto _ : state) {
    const std::string out = FreshFolder("sweep");
    std::vector<std::string> argv = launcher;
    for (const std::string& a : {std::string(BLOCKWORK_PROGRAM), std::string("sweep"), StudyPath(), std::string("--out"),
                                 out, std::string("--threads"), std::to_string(threads), std::string("--t-final"),
                                 std::to_string(kEndTime)})
      argv.push_back(a);
    const std::string log = out + ".log";
    const auto start = Clock::now();
    others.Start();
    const int status = RunProgram(argv, log);
    others.Stop();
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
  state.counters["others_cores"] = others.cores();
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

// Keeps, besides the medians, the fastest repetition of each benchmark:
// the one the neighbours disturbed least (others_cores tells by how much).
class StudyReporter : public RatioReporter {
 public:
  void ReportRuns(const std::vector<Run>& reports) override {
    RatioReporter::ReportRuns(reports);
    for (const Run& r : reports) {
      if (r.error_occurred || r.run_type != Run::RT_Iteration) continue;
      const auto rate = r.counters.find("cases_per_s");
      if (rate == r.counters.end()) continue;
      std::map<std::string, double>& best = fastest_[r.run_name.function_name][r.run_name.args];
      if (best.count("cases_per_s") != 0 && best.at("cases_per_s") >= rate->second.value) continue;
      best.clear();
      for (const auto& [name, c] : r.counters) best[name] = c.value;
    }
  }

  // Per family: cases a second on one and two workers (the fastest
  // repetitions), the efficiency rate(2) / (2 rate(1)) of the whole run and
  // of the study alone, the per-case overhead on one worker, and the cores
  // the neighbours took meanwhile.
  void PrintEfficiency() const {
    std::printf("\nfastest repetitions:\n%-10s %12s %12s %11s %17s %13s %15s\n", "family", "1 [cases/s]",
                "2 [cases/s]", "efficiency", "study efficiency", "overhead [%]", "others [cores]");
    for (const auto& [family, runs] : fastest_) {
      if (runs.count("1") == 0 || runs.count("2") == 0) continue;
      const std::map<std::string, double>& c1 = runs.at("1");
      const std::map<std::string, double>& c2 = runs.at("2");
      std::printf("%-10s %12.2f %12.2f %11.3f %17.3f", family.c_str(), c1.at("cases_per_s"), c2.at("cases_per_s"),
                  c2.at("cases_per_s") / (2.0 * c1.at("cases_per_s")),
                  c2.at("study_cases_per_s") / (2.0 * c1.at("study_cases_per_s")));
      if (c1.count("overhead_pct") != 0)
        std::printf(" %13.2f", c1.at("overhead_pct"));
      else
        std::printf(" %13s", "-");
      std::printf("   %5.2f, %5.2f\n", c1.at("others_cores"), c2.at("others_cores"));
    }
  }

 private:
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> fastest_;
};

int Main(int argc, char** argv) {
  // As `blockwork sweep` runs (studies::KeepFreedMemoryMapped); without it,
  // BLOCKWORK_DEFAULT_ALLOCATOR=1, each case's teardown and page faults
  // cost 0.4 % more (docs/performance.md, "Studies").
  const char* plain = std::getenv("BLOCKWORK_DEFAULT_ALLOCATOR");
  if (!plain || std::string(plain) != "1") studies::KeepFreedMemoryMapped();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  StudyReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.PrintEfficiency();
  benchmark::Shutdown();
  return 0;
}

}  // namespace
}  // namespace blockwork::bench

int main(int argc, char** argv) { return blockwork::bench::Main(argc, argv); }
