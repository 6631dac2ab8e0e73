// `blockwork sweep`: runs a study file (docs/studies.md) on threads, or on
// MPI ranks when started by mpirun, with a progress bar on a terminal.
#pragma once

#include <blockwork/framework/types.h>

#include <optional>
#include <string>

namespace blockwork::tools {

/// A usage error found after parsing the command line: exit status 2,
/// reported like CLI11's.
struct UsageError : Error {
  using Error::Error;
};

/// The options of `blockwork sweep`.
struct SweepArgs {
  std::string study;             ///< STUDY.yaml; empty with --resume (the journal names it)
  std::string out;               ///< --out DIR
  std::string resume;            ///< --resume DIR
  std::optional<int> threads;    ///< --threads N; default: one per core (under mpirun, the cores shared among the machine's ranks)
  std::optional<std::string> t_final;  ///< --t-final T, overriding the study's
  bool plot{false};              ///< --plot: figures/ of each metric against the grid
};

/// Runs the sweep; returns the exit status: 0 the study finished, whatever
/// its cases did (their statuses are results); 1 its output could not be
/// written at the end (studies::StudyOutputError; the journal holds every
/// case). Bad input, and an output folder that cannot be used, throw
/// blockwork::Error or UsageError before any case runs (exit status 2).
/// argc and argv go to MPI_Init when started by mpirun.
int Sweep(const SweepArgs& args, int& argc, char**& argv);

}  // namespace blockwork::tools
