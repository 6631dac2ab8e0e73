// Running a study across processes with MPI (docs/studies.md, "On a
// cluster"): `mpirun -n N blockwork sweep STUDY.yaml --out DIR`.
//
//   if (mpi::StartedByMpiLauncher()) {
//     mpi::MpiSession session(argc, argv);            // MPI_Init_thread; MPI_Finalize at scope end
//     const StudySummary s = mpi::RunStudyMpi(study, options, session);
//   }
//
// Rank 0 owns the output folder and the journal (StudyRecorder) and hands
// out case ids from a dynamic queue as ranks become free; it runs cases too,
// on worker threads, while its main thread serves the queue. Every rank
// runs options.threads worker threads. Waiting is MPI_Iprobe and a short
// sleep, never a blocking receive (OpenMPI's spins a core). Each finished
// case's row goes to rank 0, which journals it at once; the rows are
// written in case order at the end, so results.csv is the same for any
// number of ranks and threads. The only MPI code of blockwork is in this
// folder.
#pragma once

#include <blockwork/studies/run_study.h>

namespace blockwork::studies::mpi {

/// True when this process was started by an MPI launcher (mpirun, mpiexec,
/// srun): it finds the launcher's environment (OMPI_COMM_WORLD_SIZE,
/// PMIX_RANK, PMI_RANK, ...). A plain run never initializes MPI.
bool StartedByMpiLauncher();

/// MPI initialized for this process (MPI_THREAD_FUNNELED: only the thread
/// that made the session calls MPI) and finalized when the session ends.
class MpiSession {
 public:
  /// MPI_Init_thread; throws blockwork::Error when MPI cannot give the
  /// thread support needed.
  MpiSession(int& argc, char**& argv);
  /// MPI_Finalize, unless an error only this rank has is leaving the
  /// session's scope (an exception RunStudyMpi did not agree on with every
  /// rank): then the process ends without it, which makes the launcher end
  /// the other ranks instead of leaving them waiting for this one.
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }  ///< this process's rank in MPI_COMM_WORLD
  int size() const { return size_; }  ///< the number of ranks

 private:
  friend StudySummary RunStudyMpi(const StudyFile& study, const StudyOptions& options, const MpiSession& session);
  int rank_{0};
  int size_{1};
  int uncaught_{0};                     // std::uncaught_exceptions() when the session began
  mutable bool failed_together_{false};  // every rank is throwing the same error (RunStudyMpi)
};

/// Runs `study` on every rank of `session` (RunStudy's contract, with
/// ranks beside threads). Every rank calls it with the same study file;
/// the ranks check that they read the same files (the same SHA-256) before
/// any case runs. Rank 0 writes the output and returns the totals; the
/// other ranks return their own share (summary.ran) and write nothing.
/// options.progress is called on rank 0 only. Throws blockwork::Error on
/// every rank when the study cannot start (rank 0's folder, a rank whose
/// files differ).
StudySummary RunStudyMpi(const StudyFile& study, const StudyOptions& options, const MpiSession& session);

}  // namespace blockwork::studies::mpi
