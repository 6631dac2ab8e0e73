// The messages of the MPI runner's queue (studies/mpi/mpi_study.cc), as
// bytes: a rank's report to rank 0 (the cases it finished, how many more
// it wants) and rank 0's reply (case ids; none when the queue is empty).
// The numbers are written as this machine's bytes: every rank of a job is
// the same program on the same kind of machine. Internal to studies/mpi/.
#pragma once

#include <blockwork/studies/run_study.h>

#include <cstdint>
#include <string>
#include <vector>

namespace blockwork::studies::mpi::internal {

/// A case finished on some rank, and its own wall time (build + run) [s].
struct FinishedCase {
  CaseRecord record;  ///< its row, as journaled
  double case_s{0.0};  ///< its wall time on that rank (build + run) [s]
};

/// A rank's report to rank 0.
struct Report {
  long want{0};  ///< more case ids wanted (0: no reply expected)
  std::vector<FinishedCase> finished;  ///< the cases finished since the last report
};

/// `report` as bytes.
std::string EncodeReport(const Report& report);
/// The report in `bytes`; throws blockwork::Error naming `from` for bytes
/// that are not a whole report.
Report DecodeReport(const std::string& bytes, int from);

/// Case ids as bytes, and back (throws blockwork::Error for a torn list).
std::string EncodeIds(const std::vector<long>& ids);
std::vector<long> DecodeIds(const std::string& bytes);

}  // namespace blockwork::studies::mpi::internal
