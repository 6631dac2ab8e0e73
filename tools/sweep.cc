// `blockwork sweep`: see sweep.h.
#include "sweep.h"

#include "progress_bar.h"

#include <blockwork/io/numbers.h>
#include <blockwork/studies/run_study.h>
#include <blockwork/studies/study_file.h>
#ifdef BLOCKWORK_HAVE_MPI
#include <blockwork/studies/mpi/mpi_study.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <thread>

namespace blockwork::tools {

namespace {

constexpr const char* kProgram = "blockwork";

void PrintSummary(const studies::StudySummary& s, const std::string& out) {
  std::cout << s.total << " cases";
  const char* sep = ": ";
  for (int k = 0; k < studies::kCaseStatusCount; ++k) {
    if (s.counts[static_cast<std::size_t>(k)] == 0) continue;
    std::cout << sep << s.counts[static_cast<std::size_t>(k)] << " " << to_string(static_cast<studies::CaseStatus>(k));
    sep = ", ";
  }
  std::cout << " (" << s.ran << " run now";
  if (s.resumed > 0) std::cout << ", " << s.resumed << " from the journal";
  std::cout << "; " << s.threads << " thread" << (s.threads == 1 ? "" : "s");
  if (s.ranks > 1) std::cout << " x " << s.ranks << " ranks";
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.3g", s.wall_s);
  std::cout << ", " << wall << " s wall)\n";
  for (const std::string& f : s.written) std::cout << out << "/" << f << "\n";
}

// Worker threads when --threads is not given: one per core, shared among
// the ranks a launcher started on this machine (OpenMPI's
// OMPI_COMM_WORLD_LOCAL_SIZE, MPICH's MPI_LOCALNRANKS, Slurm's
// SLURM_NTASKS_PER_NODE; one thread a rank when none says), so that
// `mpirun -n 4` on 4 cores runs 4 cases at a time, not 16.
int DefaultThreads(bool under_launcher) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!under_launcher) return cores;
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "SLURM_NTASKS_PER_NODE"}) {
    const char* value = std::getenv(name);
    if (!value) continue;
    const long ranks = std::strtol(value, nullptr, 10);  // "8(x2)" reads 8
    if (ranks > 0) return std::max(1, cores / static_cast<int>(std::min<long>(ranks, cores)));
  }
  return 1;
}

}  // namespace

int Sweep(const SweepArgs& a, int& argc, char**& argv) {
  if (a.resume.empty() == a.study.empty())
    throw UsageError(a.study.empty() ? "sweep needs STUDY.yaml (with --out DIR), or --resume DIR"
                                     : "give STUDY.yaml with --out DIR, or --resume DIR alone (the journal names its study)");
  if (!a.study.empty() && a.out.empty()) throw UsageError("sweep STUDY.yaml needs --out DIR");
  if (!a.resume.empty() && !a.out.empty() && a.out != a.resume)
    throw UsageError("--resume DIR writes into DIR; leave out --out (or give the same folder)");
  const std::string out = a.resume.empty() ? a.out : a.resume;
  if (out.find_first_not_of(" \t\n") == std::string::npos || out[0] == '-')
    throw UsageError("the output folder '" + out + "' is empty or looks like an option");
  studies::StudyOptions options;
  options.out = out;
  options.resume = !a.resume.empty();
  options.plot = a.plot;
  options.notes = &std::cerr;
#ifdef BLOCKWORK_HAVE_MPI
  const bool under_launcher = studies::mpi::StartedByMpiLauncher();
#else
  const bool under_launcher = false;
#endif
  options.threads = a.threads ? *a.threads : DefaultThreads(under_launcher);
  if (options.threads < 1 || options.threads > 4096)
    throw UsageError("--threads " + std::to_string(options.threads) + ": expected 1..4096");

  const std::string study_path = options.resume ? studies::JournaledStudyPath(a.resume) : a.study;
  studies::StudyFile study = studies::LoadStudyFile(study_path);
  if (a.t_final) {
    const double t = io::ParseNumber(*a.t_final, "--t-final '" + *a.t_final + "'");
    if (!std::isfinite(t) || t < 0) throw UsageError("--t-final " + *a.t_final + ": expected a finite time >= 0 s");
    study.t_final = t;
  }

  studies::KeepFreedMemoryMapped();  // a case's freed memory serves the next one
  ProgressBar bar;
  int rank = 0;
  studies::StudySummary summary;
  auto progress = [&bar](const studies::StudyProgress& p) { bar.Show(p); };
#ifdef BLOCKWORK_HAVE_MPI
  if (studies::mpi::StartedByMpiLauncher()) {
    studies::mpi::MpiSession session(argc, argv);
    rank = session.rank();
    if (rank == 0 && bar.enabled()) options.progress = progress;
    if (rank == 0)
      std::cerr << kProgram << ": study '" << study.name << "' (" << studies::CaseCount(study) << " cases) on "
                << session.size() << " ranks x " << options.threads << " threads into " << out << "/\n";
    try {
      summary = studies::mpi::RunStudyMpi(study, options, session);
    } catch (const studies::StudyOutputError& e) {
      std::cerr << kProgram << ": " << e.what() << "\n";
      return 1;
    }
  } else
#endif
  {
    (void)argc;
    (void)argv;
    if (bar.enabled()) options.progress = progress;
    std::cerr << kProgram << ": study '" << study.name << "' (" << studies::CaseCount(study) << " cases) on "
              << options.threads << " threads into " << out << "/; if it is stopped, `" << kProgram
              << " sweep --resume " << out << "` finishes it\n";
    try {
      summary = studies::RunStudy(study, options);
    } catch (const studies::StudyOutputError& e) {
      bar.Clear();
      std::cerr << kProgram << ": " << e.what() << "\n";
      return 1;
    }
  }
  bar.Clear();
  if (rank != 0) return 0;
  PrintSummary(summary, out);
  return 0;
}

}  // namespace blockwork::tools
