// blockwork: runs, checks, draws and saves diagram files (docs/diagram-files.md).
//
//   blockwork run FILE [--set PATH=VALUE]... [--t-final T] [--out DIR] [--plot]
//   blockwork check FILE [--set PATH=VALUE]...
//   blockwork graph FILE [--set PATH=VALUE]... [--format dot|svg] [--out PATH]
//   blockwork blocks [TYPE]
//   blockwork save FILE [--set PATH=VALUE]... --out OUT
//   blockwork sweep STUDY --out DIR [--threads N] [--t-final T] [--plot]
//   blockwork sweep --resume DIR [--threads N] [--plot]
//   blockwork version
//
// `sweep` runs a study file (docs/studies.md) on threads, or on MPI ranks
// under mpirun; its exit status is 0 when the study finished, whatever its
// cases did (their statuses are in results.csv).
// `run` prints how the run ended and its metrics on stdout; with --out it
// writes the run directory (docs/diagram-files.md, "Run directory"). A
// progress bar is drawn on stderr when stderr is a terminal, never on a pipe.
//
// Exit status: 0 the command did what was asked (a run completed, or a
// block stopped it); 1 a run failed (diverged, a solver failure, a Zeno run,
// ...: the message names the block), or an output could not be written or
// made (`dot` missing for --format svg); 2 bad input: the file (loading,
// building, its settings) or the command line, every parse error included.
// Nothing is written for bad input. SIGINT/SIGTERM during `run`: the
// temporary files are removed, no marker is written, exit 128 + the signal.
#include "check_listing.h"
#include "progress_bar.h"
#include "sweep.h"

#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/helper_program.h>
#include <blockwork/framework/run_directory.h>
#include <blockwork/io/diagram_file.h>
#include <blockwork/io/numbers.h>
#include <blockwork/io/run.h>
#include <blockwork/io/run_directory.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

using namespace blockwork;

namespace {

constexpr const char* kProgram = "blockwork";
constexpr int kOk = 0, kFailed = 1, kBadInput = 2;

using tools::UsageError;

// Runs `write` (an output of a valid input): its errors are exit status 1, not bad input.
template <class F>
int Output(F write) {
  try {
    write();
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return kFailed;
  }
  return kOk;
}

// The options the subcommands share.
struct Args {
  std::string file;
  std::vector<std::string> sets;
  std::optional<std::string> t_final;
  std::string out;
  bool out_given{false};  // --out was on the command line (perhaps as "")
  bool plot{false};
  std::string format{"dot"};
  std::string type;
};

std::vector<io::ParameterSetting> Settings(const Args& a) {
  std::vector<io::ParameterSetting> settings;
  for (const std::string& s : a.sets) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--set '" + s + "': expected PATH=VALUE (e.g. --set controller/observer.eps_o=0.002)");
    settings.push_back({s.substr(0, eq), s.substr(eq + 1)});
  }
  return settings;
}

io::DiagramFile Load(const Args& a) { return io::LoadDiagramFile(a.file, Settings(a)); }

// --out: not empty or blank (an unset shell variable), not an option taken for the value.
void CheckOut(const std::string& out, const std::string& what) {
  if (out.find_first_not_of(" \t\n") == std::string::npos)
    throw UsageError("--out '" + out + "' is empty; expected " + what);
  if (out[0] == '-') throw UsageError("--out '" + out + "' looks like an option; expected " + what);
}

// ---- run ----------------------------------------------------------------------

int Run(const Args& a) {
  io::RunSettings settings;
  if (a.t_final) {
    const double t = io::ParseNumber(*a.t_final, "--t-final '" + *a.t_final + "'");
    if (!std::isfinite(t) || t < 0) throw UsageError("--t-final " + *a.t_final + ": expected a finite time >= 0 s");
    settings.t_final = t;
  }
  if (a.out_given) CheckOut(a.out, "a folder");
  if (a.plot && !a.out_given) throw UsageError("--plot needs --out DIR (the figures go into DIR/figures/)");
  tools::ProgressBar bar;
  if (bar.enabled()) settings.progress = [&bar](const io::RunProgress& p) { bar.Show(p); };
  const io::DiagramFile file = Load(a);
  io::PreparedRun prepared(file, settings);  // bad input throws here, before anything is written

  // The output folder before the run, so that a folder that cannot be made
  // is known before a long simulation, not after.
  const std::string run_id = NewRunId();
  if (!a.out.empty()) {
    try {
      CreateFolders(a.out);
    } catch (const Error& e) {
      std::cerr << kProgram << ": " << e.what() << "\n";
      return kFailed;
    }
    std::cerr << kProgram << ": run " << run_id << " of " << a.file << " into " << a.out << "/\n";
  }
  const io::RunResult r = prepared.Run();
  bar.Clear();

  std::cout << to_string(r.status);
  if (r.status == io::RunStatus::kCompleted) std::cout << ": t = " << io::FormatNumber(r.t_reached) << " s";
  else std::cout << " at t = " << io::FormatNumber(r.t_reached) << " s: " << r.reason;
  std::cout << " (" << r.stats.steps << " steps, " << io::FormatNumber(r.wall_s) << " s wall)\n";
  for (const io::MetricValue& m : r.metrics)
    std::cout << m.name << " = " << io::FormatNumber(m.value) << (m.note.empty() ? "" : " (" + m.note + ")") << "\n";
  if (r.status == io::RunStatus::kFailed) std::cerr << kProgram << ": " << a.file << ": " << r.reason << "\n";

  if (!a.out.empty()) {
    io::RunDirectoryOptions options;
    options.run_id = run_id;
    options.plot = a.plot;
    options.notes = &std::cerr;
    try {
      const std::vector<std::string> written = io::WriteRunDirectory(a.out, file, r, options);
      std::cerr << kProgram << ": run " << run_id << " " << to_string(r.status) << "; " << a.out << "/"
                << kRunMarker << " lists its " << written.size() - 1 << " files\n";
    } catch (const Error& e) {
      std::cerr << kProgram << ": " << e.what() << "\n";
      return kFailed;
    }
  }
  return r.status == io::RunStatus::kFailed ? kFailed : kOk;
}

// ---- check, graph, blocks, save -------------------------------------------------

int Check(const Args& a) {
  const io::DiagramFile file = Load(a);
  // Everything a run checks, without simulating; a file without an end
  // time is valid (`blockwork run --t-final` gives one).
  io::RunSettings settings;
  if (!file.simulation.t_final) settings.t_final = 0.0;
  const io::PreparedRun prepared(file, settings);
  std::cout << a.file << ": valid\n" << tools::CheckListing(file, prepared);
  if (!file.simulation.t_final)
    std::cout << "note: no simulation.t_final; `blockwork run` needs --t-final\n";
  return kOk;
}

int Graph(const Args& a) {
  if (a.format != "dot" && a.format != "svg")
    throw UsageError("--format '" + a.format + "': expected dot or svg");
  if (a.out_given) CheckOut(a.out, "a file");
  const std::string dot_text = io::DiagramGraphviz(Load(a));
  if (a.format == "dot") {
    if (a.out.empty()) {
      std::cout << dot_text;
      return kOk;
    }
    return Output([&] { WriteFileAtomically(a.out, dot_text, kProgram); });
  }
  const std::string dot = FindProgram("dot");
  if (dot.empty()) {
    std::cerr << kProgram << ": dot (graphviz) not found; --format svg needs it (--format dot does not)\n";
    return kFailed;
  }
  // dot reads the text from a temporary file (removed when done or on a
  // signal) and writes the SVG to stdout, or atomically to --out.
  const std::string target = a.out.empty() ? (std::filesystem::temp_directory_path() / "blockwork_graph.dot").string()
                                           : a.out + ".dot";
  return Output([&] {
    PendingTemporary input(target, kProgram);
    {
      std::ofstream f(input.path(), std::ios::binary);
      f << dot_text;
      if (!f.flush()) throw Error("cannot write '" + input.path() + "'");
    }
    const int rc = a.out.empty() ? RunHelperProgram(dot, {"-Tsvg", ProgramArgument(input.path())}, "")
                                 : WriteSvgWithDot(dot, input.path(), a.out);
    if (rc != 0) throw Error("dot exited with status " + std::to_string(rc));
  });
}

int Blocks(const Args& a) {
  const BlockRegistry& registry = io::StandardBlockRegistry();
  if (!a.type.empty()) {
    std::cout << registry.Describe(a.type);  // an unknown type throws, listing the types
    return kOk;
  }
  const std::vector<std::string> names = registry.type_names();
  for (size_t i = 0; i < names.size(); ++i) std::cout << (i ? "\n" : "") << registry.Describe(names[i]);
  return kOk;
}

int Save(const Args& a) {
  CheckOut(a.out, "a file");
  const io::DiagramFile file = Load(a);
  return Output([&] { io::SaveDiagramFile(file, a.out); });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"blockwork: run, check, draw and save diagram files (docs/diagram-files.md)", kProgram};
  app.require_subcommand(1);
  app.failure_message([](const CLI::App* cli, const CLI::Error& e) {
    return std::string(kProgram) + ": " + e.what() + " (see " + cli->get_name() + " --help)\n";
  });
  app.footer(
      "Exit status: 0 done (a run completed or a block stopped it); 1 a run failed (diverged, solver failure) or an "
      "output could not be written; 2 bad input (the file or the command line).");
  Args a;
  auto file_option = [&](CLI::App* sub) { sub->add_option("FILE", a.file, "the diagram file (YAML)")->required(); };
  auto set_option = [&](CLI::App* sub) {
    sub->add_option("--set", a.sets, "set a parameter by path: PATH=VALUE (YAML value); repeatable")
        ->type_name("PATH=VALUE")
        ->allow_extra_args(false);
  };

  CLI::App* run = app.add_subcommand("run", "simulate a file; with --out, write its run directory");
  file_option(run);
  set_option(run);
  run->add_option("--t-final", a.t_final, "end time [s], instead of the file's simulation.t_final")->type_name("T");
  run->add_option("--out", a.out, "the run directory: trace.csv, metrics.json, diagram.*, run.json")
      ->type_name("DIR");
  run->add_flag("--plot", a.plot, "draw figures/ of every logged port with gnuplot (needs --out)");

  CLI::App* check = app.add_subcommand("check", "validate a file without simulating; list its blocks, states, ports");
  file_option(check);
  set_option(check);

  CLI::App* graph = app.add_subcommand("graph", "the diagram as Graphviz DOT or SVG, to stdout or --out");
  file_option(graph);
  set_option(graph);
  graph->add_option("--format", a.format, "dot (default) or svg (runs Graphviz's dot)")->type_name("dot|svg");
  graph->add_option("--out", a.out, "write to this file instead of stdout")->type_name("PATH");

  CLI::App* blocks = app.add_subcommand("blocks", "the registered block types, with parameters and ports");
  blocks->add_option("TYPE", a.type, "only this type");

  CLI::App* save = app.add_subcommand("save", "write the file as resolved (base, includes, --set) and explicit");
  file_option(save);
  set_option(save);
  save->add_option("--out", a.out, "the file to write")->required()->type_name("OUT");

  tools::SweepArgs sweep_args;
  CLI::App* sweep = app.add_subcommand("sweep", "run a study: a sweep or Monte Carlo of a diagram file (docs/studies.md)");
  sweep->add_option("STUDY", sweep_args.study, "the study file (YAML)");
  sweep->add_option("--out", sweep_args.out, "the output folder: results.csv, timing.csv, study.json, journal.txt")
      ->type_name("DIR");
  sweep->add_option("--resume", sweep_args.resume, "finish the study journaled in DIR, without re-running its cases")
      ->type_name("DIR");
  sweep->add_option("--threads", sweep_args.threads, "worker threads (per rank under mpirun); default: one per core (under mpirun: cores / ranks on the machine)")
      ->type_name("N");
  sweep->add_option("--t-final", sweep_args.t_final, "each case's end time [s], instead of the study's")->type_name("T");
  sweep->add_flag("--plot", sweep_args.plot, "draw figures/ of each metric with gnuplot");

  CLI::App* version = app.add_subcommand("version", "print the version");

  // A first word that names no command: say so (CLI11 would only say that one is required).
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> commands;
    for (const CLI::App* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
    if (std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
      std::cerr << kProgram << ": unknown command '" << argv[1] << "'; the commands: " << QuoteList(commands)
                << " (see " << kProgram << " --help)\n";
      return kBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help arrives here too: app.exit prints it and returns 0.
    return app.exit(e) == 0 ? kOk : kBadInput;
  }
  for (const CLI::App* sub : {run, graph, save})
    if (sub->get_option("--out")->count() > 0) a.out_given = true;
  try {
    if (*run) {
      InstallTerminationHandlers();
      return Run(a);
    }
    if (*check) return Check(a);
    if (*graph) return Graph(a);
    if (*blocks) return Blocks(a);
    if (*save) return Save(a);
    if (*sweep) {
      InstallTerminationHandlers();
      return tools::Sweep(sweep_args, argc, argv);
    }
    if (*version) {
      std::cout << kProgram << " " << BLOCKWORK_VERSION << "\n";
      return kOk;
    }
  } catch (const UsageError& e) {
    std::cerr << kProgram << ": " << e.what() << " (see " << kProgram << " --help)\n";
    return kBadInput;
  } catch (const Error& e) {
    // The file's errors ("file:line:column: ...") and the run's preparation.
    std::cerr << kProgram << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return kFailed;
  }
  return kBadInput;
}
