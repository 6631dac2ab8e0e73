// Running a study: its cases in parallel threads, each finished case
// journaled at once, results.csv and the rest written at the end
// (docs/studies.md, "Output").
//
//   const StudyFile study = LoadStudyFile("gains.yaml");
//   StudyOptions options;
//   options.out = "out/gains";
//   options.threads = 2;
//   const StudySummary s = RunStudy(study, options);   // s.counts: cases by status
//
// Each case is built from a copy of the parsed diagram file with its
// settings, gets its own diagram, context and simulator, and never throws:
// how it ended (completed, stopped, failed, too_slow, timed_out, invalid)
// and why go into its row, and the study goes on. What is shared between
// threads is read only: the StudyFile, the cases, the block registry.
//
// The pieces are public so that other runners (studies/mpi/) share them:
// StudyLayout fixes the columns, RunCase runs one case to its row,
// StudyRecorder owns the output folder and the journal.
#pragma once

#include <blockwork/framework/run_directory.h>
#include <blockwork/studies/cases.h>
#include <blockwork/studies/study_file.h>

#include <array>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

namespace blockwork::studies {

/// How a case ended.
enum class CaseStatus {
  kCompleted,  ///< reached its end time
  kStopped,    ///< a block ended it (range_stop and the like): a normal end
  kFailed,     ///< diverged, or the simulation threw (a solver failure, a Zeno run, a NaN, ...)
  kTooSlow,    ///< passed CaseLimits::max_steps or max_rhs_evaluations
  kTimedOut,   ///< passed CaseLimits::wall_s (not reproducible: a safety net)
  kInvalid     ///< the case's values could not be set or built (a block rejected one)
};
/// The number of CaseStatus values.
inline constexpr int kCaseStatusCount = 6;
/// "completed", "stopped", "failed", "too_slow", "timed_out", "invalid".
std::string to_string(CaseStatus status);

/// The columns of a study's results.csv and timing.csv.
struct StudyLayout {
  std::vector<std::string> parameter_columns;  ///< every axis's columns, in order
  std::vector<std::string> metric_columns;     ///< every metric value's name (components included)
  /// results.csv's header line (no newline): case, the parameters, the
  /// metrics, status, t_reached, steps, rhs_evaluations, message.
  std::string results_header() const;
  /// timing.csv's header line: case, rank, thread, build_s, run_s.
  static std::string timing_header();
};

/// The layout of `study`: the metric columns come from evaluating the
/// metrics on the base diagram's logged ports (so `components: each`
/// gives one column per component). Throws blockwork::Error for a base
/// diagram that does not build or metrics that do not evaluate.
StudyLayout MakeStudyLayout(const StudyFile& study, const BlockRegistry& registry = io::StandardBlockRegistry());

/// One finished case, as journaled and written.
struct CaseRecord {
  long id{0};  ///< the case id
  CaseStatus status{CaseStatus::kCompleted};  ///< how it ended
  std::string row;     ///< its results.csv line, without the newline
  std::string timing;  ///< its timing.csv line, without the newline
};

/// Where a case ran, for timing.csv.
struct CasePlace {
  int rank{0};    ///< the MPI rank (0 without MPI)
  int thread{0};  ///< the worker thread on that rank
};

/// Runs one case: sets the case's values on the parsed diagram file, logs
/// only the ports the metrics read (the same sample times, so the same
/// steps), builds and runs it with the study's end time and limits, and
/// formats its row. Never throws for the case's own trouble.
CaseRecord RunCase(const StudyFile& study, const StudyLayout& layout, const StudyCase& study_case,
                   const CasePlace& place = {}, const BlockRegistry& registry = io::StandardBlockRegistry());

/// RunCase for one thread's cases, one after another: it keeps one copy of
/// the parsed diagram file, sets each case's values on it, and after the
/// case's build puts back the parameters of the blocks the case touched, so
/// that a case costs no copy of the file (docs/performance.md, "Studies").
/// Each case is built from the same description as with RunCase and gives
/// the same row. Not shared between threads: one per worker.
class CaseRunner {
 public:
  /// A runner of `study`'s cases (both must outlive it), with its copy of the parsed file.
  CaseRunner(const StudyFile& study, const StudyLayout& layout,
             const BlockRegistry& registry = io::StandardBlockRegistry());
  /// The case's row; never throws for the case's own trouble.
  CaseRecord Run(const StudyCase& study_case, const CasePlace& place = {});

 private:
  const StudyFile& study_;
  const StudyLayout& layout_;
  const BlockRegistry& registry_;
  io::DiagramFile file_;  // study.diagram with the log and metrics a case runs with
};

/// Where a study is, for a progress display.
struct StudyProgress {
  long done{0};     ///< cases finished (those of a resumed journal included)
  long failed{0};   ///< of them, not completed or stopped
  long total{0};    ///< every case
  long resumed{0};  ///< cases the journal already held when the run began
  double wall_s{0.0};  ///< wall time since the run began [s]
};

/// The output of a study whose cases all ran could not be written (a full
/// disk, a folder made read-only meanwhile): the journal holds every case,
/// and `--resume` writes the output without running any.
struct StudyOutputError : Error {
  using Error::Error;
};

/// A study's totals.
struct StudySummary {
  long total{0};    ///< every case
  long resumed{0};  ///< taken from the journal, not re-run
  long ran{0};      ///< run now
  std::array<long, kCaseStatusCount> counts{};  ///< cases by CaseStatus
  double wall_s{0.0};   ///< wall time of this run [s]
  double case_s{0.0};   ///< the cases' own wall times (build + run) summed, this run's [s]
  int threads{1};       ///< worker threads per rank
  int ranks{1};         ///< MPI ranks
  std::vector<std::string> written;  ///< the files written into the output folder
};

/// The output folder of a study and its journal: starts a folder (or
/// reopens one to resume), appends each finished case to the journal and
/// flushes it, and at the end writes results.csv, timing.csv, study.json
/// and the completion marker. Record() may be called from any thread.
class StudyRecorder {
 public:
  /// Opens `dir` for `study`. Fresh (resume false): refuses a folder that
  /// holds an unfinished study (its journal and no marker), clears a
  /// finished one's files, and writes the journal's header: the study
  /// file's path and the SHA-256 of every file it read. Resume: reads the
  /// journal, refusing it when a file the study read changed since, and
  /// keeps every intact line (a torn or corrupt line is dropped, and that
  /// case runs again). Throws blockwork::Error with the folder and reason.
  StudyRecorder(const StudyFile& study, const StudyLayout& layout, std::string dir, bool resume);
  ~StudyRecorder();
  StudyRecorder(const StudyRecorder&) = delete;
  StudyRecorder& operator=(const StudyRecorder&) = delete;

  /// The ids of the cases still to run, in id order.
  std::vector<long> pending(long total) const;
  /// The cases the journal held when it was opened.
  long resumed() const { return resumed_; }
  /// Appends `record` to the journal and flushes it (thread-safe).
  void Record(const CaseRecord& record);
  /// Cases recorded so far, and how many of them failed (thread-safe).
  std::pair<long, long> done_and_failed() const;
  /// Writes results.csv and timing.csv in case order from every case
  /// recorded, study.json (the study as resolved, the files' hashes, the
  /// software, the machine, `summary`'s totals) and the marker, each
  /// atomically; fills summary.counts and summary.written. Throws
  /// blockwork::Error when a case is missing, StudyOutputError when a file
  /// cannot be written (gnuplot failing included).
  /// With `plot`, draws figures/ first (PlotStudy; notes on `notes`).
  void Finish(StudySummary& summary, bool plot = false, std::ostream* notes = nullptr);

  /// The journal's file name in the output folder.
  static constexpr const char* kJournal = "journal.txt";

 private:
  const StudyFile& study_;
  const StudyLayout& layout_;
  std::string dir_;
  mutable std::mutex mutex_;
  std::map<long, CaseRecord> records_;
  long resumed_{0};
  long failed_{0};
  std::FILE* journal_{nullptr};
  std::string run_id_;
};

/// What a study writes into its output folder (for ClearRunDirectory and
/// CheckRunDirectory): results.csv, timing.csv, study.json, the journal,
/// and figures/*.svg and their data (`blockwork sweep --plot`).
RunDirectoryLayout StudyRunLayout();

/// How RunStudy runs.
struct StudyOptions {
  std::string out;     ///< the output folder (required)
  int threads{1};      ///< worker threads (>= 1)
  bool resume{false};  ///< finish the study journaled in `out` instead of starting it
  /// Called from the calling thread at least every progress_interval_s
  /// while cases run, and once at the end; may be empty.
  std::function<void(const StudyProgress&)> progress;
  double progress_interval_s{0.2};  ///< [s]
  const BlockRegistry* registry{nullptr};  ///< nullptr: io::StandardBlockRegistry()
  bool plot{false};  ///< draw figures/ of the results with gnuplot (PlotStudy)
  std::ostream* notes{nullptr};  ///< where the figures' notes go (gnuplot missing); may be nullptr
};

/// Runs every case of `study` (those not yet journaled, when resuming) on
/// options.threads threads, taking the next case as a thread becomes free,
/// then writes the output (StudyRecorder::Finish). Throws blockwork::Error
/// for bad options or an output folder that cannot be used, before any case
/// runs; never for a case.
StudySummary RunStudy(const StudyFile& study, const StudyOptions& options);

/// Tells the C library's allocator to keep freed memory mapped (glibc:
/// mmap and trim thresholds of 64 MiB and 1 GiB; nothing elsewhere), for a
/// process that runs many cases. By default each case's larger blocks (the
/// logs, the solver's work space) go back to the system when the case is
/// freed and fault in again in the next: measured on the paper loop, that
/// is 3.5 % of a 2 s case's run time and 0.13 ms of its teardown
/// (docs/performance.md, "Studies"). It changes the whole process, so the
/// library never calls it: `blockwork sweep` does, and a program may.
void KeepFreedMemoryMapped();

/// `dir`'s study file, from its journal (for `blockwork sweep --resume DIR`).
/// Throws blockwork::Error when `dir` holds no journal.
std::string JournaledStudyPath(const std::string& dir);

}  // namespace blockwork::studies
