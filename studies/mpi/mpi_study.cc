// The MPI runner of studies: see mpi_study.h and docs/studies.md, "On a cluster".
#include <blockwork/studies/mpi/mpi_study.h>

#include <blockwork/framework/run_directory.h>
#include <blockwork/studies/mpi/mpi_messages.h>

// MPI's C API only: the deprecated C++ bindings do not compile cleanly with -Wextra.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <exception>
#include <functional>
#include <list>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace blockwork::studies::mpi {

using internal::FinishedCase;
using internal::Report;

namespace {

using Clock = std::chrono::steady_clock;

// How long a rank sleeps when MPI_Iprobe or MPI_Test found nothing: short
// against a case, long against a core's time (OpenMPI's blocking calls
// busy-poll, so none is used).
constexpr auto kPollSleep = std::chrono::milliseconds(1);
constexpr int kTagReport = 1;  // rank > 0 -> 0: finished cases, and how many more it wants
constexpr int kTagAssign = 2;  // 0 -> rank: case ids, none when the queue is empty

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Waits for a nonblocking MPI operation: MPI_Test and a short sleep.
void Wait(MPI_Request& request) {
  for (;;) {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(kPollSleep);
  }
}

// Bytes broadcast from `root` (the others' `bytes` are replaced), waiting as Wait does.
void Broadcast(std::string& bytes, int root, int rank) {
  std::uint64_t n = rank == root ? bytes.size() : 0;
  MPI_Request request;
  MPI_Ibcast(&n, 1, MPI_UINT64_T, root, MPI_COMM_WORLD, &request);
  Wait(request);
  bytes.resize(n);
  if (n == 0) return;
  MPI_Ibcast(bytes.data(), static_cast<int>(n), MPI_CHAR, root, MPI_COMM_WORLD, &request);
  Wait(request);
}

// Every rank's `local_error` ("" when it has none) compared: the message of
// the lowest rank that has one (prefixed with its rank when it is not 0),
// on every rank; nullopt when no rank has one.
std::optional<std::string> AgreeOnError(const std::string& local_error, int rank, int size) {
  int mine = local_error.empty() ? size : rank, first = size;
  MPI_Request request;
  MPI_Iallreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &request);
  Wait(request);
  if (first == size) return std::nullopt;
  std::string message = local_error;
  Broadcast(message, first, rank);
  if (first != 0) message = "rank " + std::to_string(first) + ": " + message;
  return message;
}

// The error text of the exception being handled.
std::string CurrentError() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what()[0] != '\0' ? e.what() : "an error without a message";
  } catch (...) {
    return "an unknown error";
  }
}

// The SHA-256 of every file the study read (taken when it was loaded), one per line.
std::string FileHashes(const StudyFile& study) {
  std::string hashes;
  for (const std::string& h : study.file_sha256) hashes += h + "\n";
  return hashes;
}

// Where this rank's files differ from rank 0's ("" when they do not).
std::string CompareHashes(const StudyFile& study, const std::string& mine, const std::string& rank0s, int rank) {
  if (mine == rank0s) return "";
  std::vector<std::string> a, b;
  for (std::istringstream in(mine); a.emplace_back(), std::getline(in, a.back());) {}
  for (std::istringstream in(rank0s); b.emplace_back(), std::getline(in, b.back());) {}
  a.pop_back();
  b.pop_back();
  const std::string study_name = study.path.empty() ? study.name : study.path;
  const std::string rule = " (every rank must read the same study and diagram files)";
  if (a.size() != b.size())
    return study_name + ": rank " + std::to_string(rank) + " read " + std::to_string(a.size()) + " files, rank 0 read " +
           std::to_string(b.size()) + rule;
  for (size_t k = 0; k < a.size(); ++k)
    if (a[k] != b[k])
      return study.files_read[k] + ": differs from rank 0's (SHA-256 " + a[k] + " on rank " + std::to_string(rank) +
             ", " + b[k] + " on rank 0)" + rule;
  return study_name + ": the files read differ from rank 0's" + rule;
}

// The worker threads of one rank and the local queue they take case ids
// from. Only the rank's main thread calls MPI; the workers run cases and
// hand each finished one to `done` (called on the worker thread, without
// the queue's lock).
class Workers {
 public:
  using Done = std::function<void(FinishedCase&&)>;

  // `first`: a case id for each of the first threads, taken before any
  // other (rank 0 gives its own workers the first cases before it serves
  // anyone).
  Workers(const StudyFile& study, const StudyLayout& layout, const std::vector<StudyCase>& cases,
          const BlockRegistry& registry, int rank, int threads, std::vector<long> first, Done done)
      : study_(study), layout_(layout), cases_(cases), registry_(registry), rank_(rank), done_(std::move(done)) {
    running_ = static_cast<int>(first.size());
    for (int t = 0; t < threads; ++t) {
      const long id = t < static_cast<int>(first.size()) ? first[static_cast<size_t>(t)] : -1;
      threads_.emplace_back([this, t, id] { Loop(t, id); });
    }
  }
  ~Workers() { Join(); }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  // Ends the threads: they finish their case and take no other.
  void Join() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    ready_cv_.notify_all();
    for (std::thread& t : threads_)
      if (t.joinable()) t.join();
  }
  // Lets the threads end once the queue is empty.
  void Close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    ready_cv_.notify_all();
  }
  void Add(const std::vector<long>& ids) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ready_.insert(ready_.end(), ids.begin(), ids.end());
    }
    ready_cv_.notify_all();
  }
  // Up to `n` ids taken from the front of the queue.
  std::vector<long> Take(long n) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<long> ids;
    while (n-- > 0 && !ready_.empty()) {
      ids.push_back(ready_.front());
      ready_.pop_front();
    }
    return ids;
  }
  // Cases waiting and running.
  long held() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<long>(ready_.size()) + running_;
  }
  // Rethrows a worker's unexpected exception (CaseRunner does not throw for a case's own trouble).
  void RethrowError() const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (error_) std::rethrow_exception(error_);
  }

 private:
  // Runs case `id` (-1: none yet), then those it takes from the queue.
  void Loop(int thread, long id) {
    try {
      CaseRunner runner(study_, layout_, registry_);
      for (;;) {
        if (id < 0) {
          std::unique_lock<std::mutex> lock(mutex_);
          ready_cv_.wait(lock, [&] { return stop_ || closed_ || !ready_.empty(); });
          if (stop_ || ready_.empty()) return;
          id = ready_.front();
          ready_.pop_front();
          ++running_;
        }
        const Clock::time_point t0 = Clock::now();
        FinishedCase f;
        f.record = runner.Run(cases_.at(static_cast<size_t>(id)), CasePlace{rank_, thread});
        f.case_s = Since(t0);
        done_(std::move(f));
        std::lock_guard<std::mutex> lock(mutex_);
        --running_;
        id = -1;
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
      stop_ = true;
      ready_cv_.notify_all();
    }
  }

  const StudyFile& study_;
  const StudyLayout& layout_;
  const std::vector<StudyCase>& cases_;
  const BlockRegistry& registry_;
  const int rank_;
  const Done done_;
  mutable std::mutex mutex_;
  std::condition_variable ready_cv_;
  std::deque<long> ready_;
  int running_{0};
  bool closed_{false};
  bool stop_{false};
  std::exception_ptr error_;
  std::vector<std::thread> threads_;
};

// Nonblocking sends whose buffers live until they complete.
class Sends {
 public:
  void Send(std::string bytes, int to, int tag) {
    pending_.push_back({std::move(bytes), MPI_REQUEST_NULL});
    Pending& p = pending_.back();
    MPI_Isend(p.bytes.data(), static_cast<int>(p.bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD, &p.request);
  }
  // Drops the completed sends; true when none is left.
  bool Test() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : std::next(it);
    }
    return pending_.empty();
  }

 private:
  struct Pending {
    std::string bytes;
    MPI_Request request;
  };
  std::list<Pending> pending_;
};

// The probed message from `status`'s source and tag, as bytes.
std::string Receive(const MPI_Status& status) {
  int n = 0;
  MPI_Get_count(&status, MPI_BYTE, &n);
  std::string bytes(static_cast<size_t>(n), '\0');
  MPI_Recv(bytes.data(), n, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

// What a rank's run of the queue leaves: its cases run now and their wall time.
struct Share {
  long ran{0};
  double case_s{0.0};
};

// Rank 0: serves the queue of `pending` to the other ranks while its own
// workers take from it, journals every finished case at once, and returns
// when every case is recorded and every rank has been told the queue is empty.
Share ServeQueue(const StudyFile& study, const StudyLayout& layout, const std::vector<StudyCase>& cases,
                 const StudyOptions& options, const BlockRegistry& registry, StudyRecorder& recorder,
                 const std::vector<long>& pending, int size, long total, Clock::time_point t0) {
  std::mutex mutex;  // guards `share`
  Share share;
  auto record = [&](FinishedCase&& f) {
    recorder.Record(f.record);
    std::lock_guard<std::mutex> lock(mutex);
    ++share.ran;
    share.case_s += f.case_s;
  };
  const size_t first = std::min(pending.size(), static_cast<size_t>(options.threads));
  Workers workers(study, layout, cases, registry, 0, options.threads,
                  std::vector<long>(pending.begin(), pending.begin() + static_cast<long>(first)), record);
  workers.Add(std::vector<long>(pending.begin() + static_cast<long>(first), pending.end()));
  workers.Close();

  Sends sends;
  int told_empty = 0;  // the ranks told that the queue is empty (they ask no more)
  Clock::time_point last_progress = Clock::now();
  auto progress = [&] {
    if (!options.progress) return;
    const auto [done, failed] = recorder.done_and_failed();
    StudyProgress p;
    p.done = done;
    p.failed = failed;
    p.total = total;
    p.resumed = recorder.resumed();
    p.wall_s = Since(t0);
    options.progress(p);
    last_progress = Clock::now();
  };
  for (;;) {
    workers.RethrowError();
    bool served = false;
    for (;;) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &flag, &status);
      if (!flag) break;
      served = true;
      Report report = internal::DecodeReport(Receive(status), status.MPI_SOURCE);
      for (FinishedCase& f : report.finished) record(std::move(f));
      if (report.want > 0) {
        const std::vector<long> ids = workers.Take(report.want);
        if (ids.empty()) ++told_empty;
        sends.Send(internal::EncodeIds(ids), status.MPI_SOURCE, kTagAssign);
      }
    }
    const bool sent = sends.Test();
    if (options.progress && Since(last_progress) >= options.progress_interval_s) progress();
    long ran = 0;
    {
      std::lock_guard<std::mutex> lock(mutex);
      ran = share.ran;
    }
    if (ran == static_cast<long>(pending.size()) && told_empty == size - 1 && sent) break;
    if (!served) std::this_thread::sleep_for(kPollSleep);
  }
  workers.Join();
  workers.RethrowError();
  progress();
  return share;
}

// A rank other than 0: asks rank 0 for case ids as its workers become
// free, keeping one case waiting per worker thread to hide the round trip,
// and sends each finished case to rank 0; returns when rank 0 said the
// queue is empty and every case taken is sent.
Share WorkForRank0(const StudyFile& study, const StudyLayout& layout, const std::vector<StudyCase>& cases,
                   const StudyOptions& options, const BlockRegistry& registry, int rank) {
  std::mutex mutex;  // guards `finished` and `share`
  std::vector<FinishedCase> finished;
  Share share;
  Workers workers(study, layout, cases, registry, rank, options.threads, {}, [&](FinishedCase&& f) {
    std::lock_guard<std::mutex> lock(mutex);
    ++share.ran;
    share.case_s += f.case_s;
    finished.push_back(std::move(f));
  });
  const long target = 2L * options.threads;  // a case running and one waiting per thread
  Sends sends;
  bool asked = false;  // a request is waiting for rank 0's reply
  bool empty = false;  // rank 0 said the queue is empty
  for (;;) {
    workers.RethrowError();
    Report report;
    {
      std::lock_guard<std::mutex> lock(mutex);
      report.finished.swap(finished);
    }
    const long held = workers.held();
    if (!asked && !empty && held < target) report.want = target - held;
    if (report.want > 0 || !report.finished.empty()) {
      sends.Send(internal::EncodeReport(report), 0, kTagReport);
      asked = asked || report.want > 0;
    }
    bool got = false;
    if (asked) {
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(0, kTagAssign, MPI_COMM_WORLD, &flag, &status);
      if (flag) {
        got = true;
        asked = false;
        const std::vector<long> ids = internal::DecodeIds(Receive(status));
        if (ids.empty()) {
          empty = true;
          workers.Close();
        } else {
          workers.Add(ids);
        }
      }
    }
    const bool sent = sends.Test();
    if (empty && sent && workers.held() == 0) {
      std::lock_guard<std::mutex> lock(mutex);
      if (finished.empty()) break;
    }
    if (!got) std::this_thread::sleep_for(kPollSleep);
  }
  workers.Join();
  workers.RethrowError();
  return share;
}

}  // namespace

bool StartedByMpiLauncher() {
  // OpenMPI's mpirun, PMIx launchers (OpenMPI 4+, srun --mpi=pmix), PMI-1/2
  // launchers (MPICH's hydra, srun --mpi=pmi2).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

MpiSession::MpiSession(int& argc, char**& argv) : uncaught_(std::uncaught_exceptions()) {
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw Error("MPI: the library gives thread level " + std::to_string(provided) +
                "; blockwork's study runner needs MPI_THREAD_FUNNELED (worker threads beside the thread that calls MPI)");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  // An error of this rank alone: MPI_Finalize would wait for ranks that
  // wait for this one. A process that ends without it makes the launcher
  // end the job (OpenMPI's mpirun does, with the exit status).
  if (std::uncaught_exceptions() > uncaught_ && !failed_together_) return;
  MPI_Finalize();
}

StudySummary RunStudyMpi(const StudyFile& study, const StudyOptions& options, const MpiSession& session) {
  const Clock::time_point t0 = Clock::now();
  const int rank = session.rank(), size = session.size();
  auto agree = [&](const std::string& local_error) {
    if (std::optional<std::string> error = AgreeOnError(local_error, rank, size)) {
      session.failed_together_ = true;
      throw Error(*error);
    }
  };

  // 1. The same files on every rank.
  std::string error;
  const std::string mine = FileHashes(study);
  std::string rank0s = mine;
  Broadcast(rank0s, 0, rank);
  agree(rank == 0 ? "" : CompareHashes(study, mine, rank0s, rank));

  // 2. The cases and columns on every rank; the output folder on rank 0.
  const BlockRegistry& registry = options.registry != nullptr ? *options.registry : io::StandardBlockRegistry();
  StudyLayout layout;
  std::vector<StudyCase> cases;
  std::unique_ptr<StudyRecorder> recorder;
  std::vector<long> pending;
  try {
    if (options.threads < 1 || options.threads > 4096)
      throw Error("RunStudyMpi: threads is " + std::to_string(options.threads) + "; expected 1..4096");
    if (options.out.empty()) throw Error("RunStudyMpi: no output folder (StudyOptions::out)");
    layout = MakeStudyLayout(study, registry);
    cases = GenerateCases(study);
    if (rank == 0) {
      recorder = std::make_unique<StudyRecorder>(study, layout, options.out, options.resume);
      pending = recorder->pending(static_cast<long>(cases.size()));
    }
  } catch (...) {
    error = CurrentError();
  }
  agree(error);

  // 3. The queue.
  StudySummary summary;
  summary.total = static_cast<long>(cases.size());
  summary.threads = options.threads;
  summary.ranks = size;
  const Share share = rank == 0 ? ServeQueue(study, layout, cases, options, registry, *recorder, pending, size,
                                             summary.total, t0)
                                : WorkForRank0(study, layout, cases, options, registry, rank);
  summary.ran = share.ran;
  summary.case_s = share.case_s;

  // 4. The output, written by rank 0; its trouble is every rank's.
  if (rank == 0) {
    summary.resumed = recorder->resumed();
    summary.wall_s = Since(t0);
    try {
      recorder->Finish(summary, options.plot, options.notes);
    } catch (...) {
      error = CurrentError();
    }
  }
  agree(error);
  if (rank != 0) summary.wall_s = Since(t0);
  return summary;
}

}  // namespace blockwork::studies::mpi
