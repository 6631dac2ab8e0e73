// paper_reproduction: the paper's closed loop (docs/model.md), 10 s, with
// its trace, metrics, figures and diagram views; or every ablation
// (docs/results.md, "Ablations") with a comparison table and overlay figures.
//
//   paper_reproduction [--out DIR] [--variant NAME | --all-variants]
//                      [--t-final T] [--rtol R] [--atol A] [--integrator bdf|adams|erk|esdirk]
//                      (--help lists every option; --opt=value works as --opt value)
//
// Output (one variant, in DIR): trace.csv (1 kHz, SI units), metrics.json,
// metrics.md, diagram.dot and diagram_overview.dot (+ .svg when `dot` is
// installed), figures/
// (PNG + SVG, made by gnuplot from scripts/plot_paper.gp when installed).
// --all-variants: DIR/<variant>/ for each, plus DIR/ablations.{md,csv} and
// DIR/figures/ablation_*.{png,svg}. Every file is written atomically; a run
// that diverges says so in its metrics ("status"), never "completed".
//
// DIR holds one run (docs/hardening.md, "Run directories"): the run's id is
// printed and written into metrics.json, metrics.md and ablations.md; a new
// run first removes the previous run's marker and files; the completion
// marker DIR/run.json, written last, names the id and lists every file with
// its size and SHA-256. `paper_reproduction --check DIR` verifies a folder.
// SIGINT/SIGTERM: temporary files are removed, the exit status is 128 + the
// signal, and there is no marker.
//
// Exit status: 0 when every run reached its final time (or a variant
// expected to diverge did); 1 when a run stopped early or failed, or its
// output could not be written (--check: the folder is not one complete
// run); 2 for an invalid command line (one line on stderr naming the
// option, the value and what is expected); 128 + N when stopped by signal N
// (SIGINT, SIGTERM).
#include <blockwork/diagrams/paper_closed_loop.h>
#include <blockwork/diagrams/paper_run.h>
#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/graphviz.h>
#include <blockwork/framework/helper_program.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

using namespace blockwork;
using namespace blockwork::diagrams;

namespace {

namespace fs = std::filesystem;

constexpr const char* kProgram = "paper_reproduction";

/// The command line, checked. An option not given is std::nullopt (or the
/// default shown) and leaves ClosedLoopOptions::Defaults() as it is.
struct Args {
  std::string out{"results/paper"};
  std::string variant{"nominal"};
  bool all_variants{false};
  double t_final{10.0};
  int force_repeats{1};
  std::optional<double> rtol, atol, observer_atol;
  std::optional<IntegratorKind> integrator;
  std::string scripts{std::string(BLOCKWORK_SOURCE_DIR) + "/scripts"};
  bool figures{true};
  std::string check;  // --check DIR: verify a run folder instead of running
};

bool IsBlank(const std::string& text) {
  return std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c) != 0; });
}

/// A usage error: "OPTION VALUE is invalid: RULE" (an empty or blank value
/// in quotes, so that it shows).
CLI::ValidationError Invalid(const std::string& option, const std::string& text, const std::string& rule) {
  const bool quote = text.empty() || IsBlank(text);
  return CLI::ValidationError(option + " " + (quote ? "'" + text + "'" : text) + " is invalid: " + rule);
}

/// A folder named on the command line: not empty or blank (an unset or
/// mistyped shell variable), and not an option taken for the value
/// (`--out $DIR --no-figures` with DIR unset).
void CheckFolder(const std::string& option, const std::string& text) {
  if (text.empty()) throw Invalid(option, text, "must name a folder");
  if (IsBlank(text)) throw Invalid(option, text, "must name a folder (it is blank)");
  if (text[0] == '-')
    throw Invalid(option, text, "must name a folder, not an option (write ./" + text + " for a folder of that name)");
}

/// The whole of `text` as a finite double (no trailing characters, no nan,
/// inf or out-of-range value); std::nullopt otherwise.
std::optional<double> FiniteNumber(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (*end != '\0' || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// The whole of `text` as a decimal integer in [1, INT_MAX]; std::nullopt otherwise.
std::optional<int> PositiveInt(const std::string& text) {
  if (text.empty() || !std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); }))
    return std::nullopt;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), nullptr, 10);
  if (errno == ERANGE || v < 1 || v > INT_MAX) return std::nullopt;
  return static_cast<int>(v);
}

/// Declares the options on `app`, stored into `a`. Each value is checked
/// when parsed (app.parse throws CLI::ValidationError for a bad one);
/// CheckTogether then checks the values that depend on each other.
void DeclareOptions(CLI::App& app, Args& a, const VariantRegistry& registry) {
  // A repeated option: the last one counts (scripts/paper.sh passes --out
  // before the caller's arguments).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  // A finite number >= 0 (> 0 when `positive`), passed to `set`.
  auto number = [&app](const std::string& name, std::function<void(double)> set, bool positive,
                       const std::string& type, const std::string& help) {
    const std::string rule = std::string("must be a finite number ") + (positive ? "> 0" : ">= 0");
    app.add_option_function<std::string>(
           name,
           [name, rule, positive, set](const std::string& text) {
             const std::optional<double> v = FiniteNumber(text);
             if (!v || *v < 0 || (positive && *v == 0)) throw Invalid(name, text, rule);
             set(*v);
           },
           help)
        ->type_name(type);
  };
  app.add_option_function<std::string>(
         "--out",
         [&a](const std::string& dir) {
           CheckFolder("--out", dir);
           a.out = dir;
         },
         "output folder (default results/paper); it holds one run")
      ->type_name("DIR");
  app.add_option_function<std::string>(
         "--variant",
         [&a, &registry](const std::string& name) {
           if (!registry.Has(name)) throw Invalid("--variant", name, "must be one of " + QuoteList(registry.names()));
           a.variant = name;
         },
         "one variant (default nominal; the list is below)")
      ->type_name("NAME");
  // The flags take no value (no --all-variants=false).
  app.add_flag("--all-variants", a.all_variants,
               "every variant into DIR/<name>/, plus DIR/ablations.{md,csv}\n"
               "and overlay figures DIR/figures/ablation_*.{png,svg}")
      ->disable_flag_override();
  number("--t-final", [&a](double v) { a.t_final = v; }, true, "T", "simulated time [s] (default 10)");
  app.add_option_function<std::string>(
         "--force-repeats",
         [&a](const std::string& text) {
           const std::optional<int> n = PositiveInt(text);
           if (!n) throw Invalid("--force-repeats", text, "must be an integer >= 1 (at most " +
                                                               std::to_string(INT_MAX) + ")");
           a.force_repeats = *n;
         },
         "run the force profile N times back to back (long-horizon runs;\n"
         "default 1: the paper's scenario, F_d = 0 after T_f)")
      ->type_name("N");
  number("--rtol", [&a](double v) { a.rtol = v; }, false, "R",
         "relative tolerance of the integrator (default 1e-7; 0: absolute\n"
         "tolerances only)");
  number("--atol", [&a](double v) { a.atol = v; }, false, "A",
         "absolute tolerance of every state (default 1e-9; the observer's\n"
         "states 1e-6, see docs/performance.md §3); with --atol the observer's\n"
         "states get A too, unless --observer-atol is given");
  number("--observer-atol", [&a](double v) { a.observer_atol = v; }, false, "A",
         "absolute tolerance of the observer's four states (0: the --atol value)");
  app.add_option_function<std::string>(
         "--integrator",
         [&a](const std::string& name) {
           try {
             a.integrator = IntegratorKindFromString(name);
           } catch (const Error& e) {
             throw Invalid("--integrator", name, e.what());
           }
         },
         "bdf (default), adams, erk, esdirk")
      ->type_name("K");
  app.add_option_function<std::string>(
         "--scripts",
         [&a](const std::string& dir) {
           CheckFolder("--scripts", dir);
           a.scripts = dir;
         },
         "where plot_paper.gp / plot_ablations.gp are (default: the source tree)")
      ->type_name("DIR");
  app.add_flag_callback("--no-figures", [&a] { a.figures = false; }, "skip gnuplot")->disable_flag_override();
  app.add_option_function<std::string>(
         "--check",
         [&a](const std::string& dir) {
           CheckFolder("--check", dir);
           a.check = dir;
         },
         "run nothing: check that DIR holds one complete run (its run.json\n"
         "lists every file as it is); exit status 0 if so, 1 if not")
      ->type_name("DIR");
}

/// The checks after parsing: --out names a folder; with --rtol 0 every
/// absolute tolerance must be > 0 (SimulatorConfig's rule; the observer's
/// falls back to --atol).
void CheckTogether(const Args& a) {
  CheckFolder("--out", a.out);
  const ClosedLoopOptions d = ClosedLoopOptions::Defaults();
  const double rtol = a.rtol.value_or(d.simulator.rtol);
  const double atol = a.atol.value_or(d.simulator.atol);
  if (rtol == 0 && atol == 0)
    throw Invalid("--atol", "0", "must be > 0 with --rtol 0 (no tolerance at all otherwise)");
}

/// --help's text after the options: what is written, the exit status and the variants.
std::string HelpFooter(const VariantRegistry& registry) {
  std::ostringstream s;
  s << "Writes trace.csv (1 kHz, SI units), metrics.json, metrics.md, diagram.dot, diagram.svg\n"
       "(when `dot` is installed) and figures/ (PNG + SVG via gnuplot, when installed).\n"
       "DIR holds one run: the previous run's files are removed first, and run.json,\n"
       "written last, names the run's id and lists every file (size, SHA-256).\n"
       "--opt=value works as --opt value; a repeated option: the last one counts.\n"
       "\n"
       "Exit status: 0 when every run reached T (or a variant expected to diverge did);\n"
       "1 when a run stopped early or failed, or its output could not be written;\n"
       "2 for an invalid command line; 128 + N when stopped by signal N (SIGINT,\n"
       "SIGTERM: no temporary file is left, and no run.json).\n"
       "\nVariants:\n";
  for (const auto& name : registry.names())
    s << "  " << std::left << std::setw(34) << name << registry.Get(name).description << "\n";
  return s.str();
}

std::string Num(double v, int precision = 6) {
  if (std::isnan(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

std::string Md(double v, int precision = 4) { return std::isnan(v) ? "n/a" : Num(v, precision); }

// ---- metrics files -----------------------------------------------------------------------

// The paper's claims (paper §4), as this reproduction reads them (docs/results.md).
constexpr double kStroke = 0.10;     // 2 A_x [m]: "errors of end-point motion under 0.5 %"
constexpr double kForceScale = 2.0;  // |a_f| [N]: "the relevant error is less than 0.1 %"
constexpr double kDelta = 0.1;       // δ [N m/s]: "less than the predefined accuracy"

std::string StatsJson(const ErrorStats& s) {
  return "{\"max_all\": " + Num(s.max_all) + ", \"rms_all\": " + Num(s.rms_all) + ", \"max_1_10\": " +
         Num(s.max_1_10) + ", \"rms_1_10\": " + Num(s.rms_1_10) + "}";
}

std::string MetricsJson(const RunResult& r, const ClosedLoopOptions& o, double t_final_requested,
                        const Metrics& m, const std::string& run_id) {
  std::ostringstream j;
  j << "{\n"
    << "  \"run_id\": " << JsonString(run_id) << ",\n"
    << "  \"variant\": " << JsonString(r.variant) << ",\n"
    << "  \"status\": " << JsonString(r.status) << ",\n"
    << "  \"completed\": " << (r.completed ? "true" : "false") << ",\n"
    << "  \"diverged\": " << (r.diverged ? "true" : "false") << ",\n"
    << "  \"t_final_requested\": " << Num(t_final_requested) << ",\n"
    << "  \"t_reached\": " << Num(r.t_reached, 9) << ",\n"
    << "  \"x_err\": " << StatsJson(m.x_err) << ",\n"
    << "  \"force_err\": " << StatsJson(m.force_err) << ",\n"
    << "  \"tau_dot_err\": " << StatsJson(m.tau_dot_err) << ",\n"
    << "  \"mu_err\": " << StatsJson(m.mu_err) << ",\n"
    << "  \"max_abs_u\": " << Num(m.max_abs_u) << ",\n"
    << "  \"max_abs_u_1_10\": " << Num(m.max_abs_u_1_10) << ",\n"
    << "  \"solver\": {\"integrator\": \"" << to_string(o.simulator.integrator) << "\", \"rtol\": "
    << Num(o.simulator.rtol) << ", \"atol\": " << Num(o.simulator.atol)
    << ", \"observer_atol\": " << Num(o.effective_observer_atol())
    << ", \"max_nonlinear_iterations\": " << o.simulator.max_nonlinear_iterations << ", \"steps\": " << r.stats.steps
    << ", \"rhs_evals\": " << r.stats.rhs_evals << ", \"jacobian_evals\": " << r.stats.jacobian_evals
    << ", \"events\": " << r.stats.events() << ", \"error_test_failures\": " << r.stats.error_test_failures
    << ", \"nonlinear_convergence_failures\": " << r.stats.nonlinear_convergence_failures
    << ", \"reinitializations\": " << r.stats.reinitializations << ", \"wall_s\": " << Num(r.wall_s, 4) << "},\n"
    << "  \"paper_claims\": {\"x_err_max_over_stroke\": 0.005, \"stroke_m\": " << kStroke
    << ", \"force_err_max_over_amplitude\": 0.001, \"amplitude_N\": " << kForceScale
    << ", \"tau_dot_err_below_delta_after_convergence\": " << kDelta << "},\n"
    << "  \"relative\": {\"x_err_max_1_10_over_stroke\": " << Num(m.x_err.max_1_10 / kStroke)
    << ", \"force_err_max_1_10_over_amplitude\": " << Num(m.force_err.max_1_10 / kForceScale) << "}\n"
    << "}\n";
  return j.str();
}

std::string Verdict(double value, double bound) {
  if (std::isnan(value)) return "n/a";
  return value < bound ? "meets the claim" : "does not meet the claim";
}

std::string MetricsMarkdown(const RunResult& r, const ClosedLoopOptions& o, const Metrics& m,
                            const std::string& description, const std::string& run_id) {
  std::ostringstream s;
  s << "# Metrics: " << r.variant << "\n\n" << description << "\n\n"
    << "Status: **" << r.status << "** (t reached " << Num(r.t_reached, 6) << " s). Run `" << run_id << "`.\n\n"
    << "| error | max, whole run | RMS, whole run | max, t ∈ [1, 10] s | RMS, t ∈ [1, 10] s |\n"
    << "|---|---|---|---|---|\n";
  auto row = [&](const char* name, const char* unit, const ErrorStats& e) {
    s << "| " << name << " [" << unit << "] | " << Md(e.max_all) << " | " << Md(e.rms_all) << " | "
      << Md(e.max_1_10) << " | " << Md(e.rms_1_10) << " |\n";
  };
  row("x_err = \\|x − x_d\\|", "m", m.x_err);
  row("force_err = \\|f_n − F_d\\|", "N", m.force_err);
  row("tau_dot_err = max_i \\|x̂₂ − τ̇_j\\|", "N m/s", m.tau_dot_err);
  row("mu_err = \\|μ̂ − μ\\| (sliding, loaded)", "1", m.mu_err);
  s << "\nmax |u|: " << Md(m.max_abs_u) << " N m over the run, " << Md(m.max_abs_u_1_10)
    << " N m for 1 ≤ t < 10 s (leaving out the start transient and the T_f = 10 s kink of Ḟ_d).\n\n"
    << "## Beside the paper's claims (paper §4)\n\n"
    << "| claim | this run (t ∈ [1, 10] s) | |\n|---|---|---|\n"
    << "| tool position error < 0.5 % (read as of the 0.1 m stroke: < 0.5 mm) | max "
    << Md(m.x_err.max_1_10 * 1e3) << " mm = " << Md(100 * m.x_err.max_1_10 / kStroke) << " % | "
    << Verdict(m.x_err.max_1_10, 0.005 * kStroke) << " |\n"
    << "| force error < 0.1 % (read as of \\|a_f\\| = 2 N: < 2 mN) | max " << Md(m.force_err.max_1_10 * 1e3)
    << " mN = " << Md(100 * m.force_err.max_1_10 / kForceScale) << " % | "
    << Verdict(m.force_err.max_1_10, 0.001 * kForceScale) << " |\n"
    << "| torque-derivative error < δ = 0.1 N m/s after convergence | max " << Md(m.tau_dot_err.max_1_10)
    << " N m/s, RMS " << Md(m.tau_dot_err.rms_1_10) << " | "
    << Verdict(m.tau_dot_err.max_1_10, kDelta) << " |\n";
  if (!r.completed) s << "\nThe run did not reach its final time; the metrics cover t ≤ " << Num(r.t_reached) << " s.\n";
  s << "\n## Solver\n\n"
    << "| integrator | rtol | atol | observer atol | Newton iterations | steps | rhs evals | Jacobian evals | events | wall time [s] |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n"
    << "| " << to_string(o.simulator.integrator) << " | " << Num(o.simulator.rtol) << " | "
    << Num(o.simulator.atol) << " | " << Num(o.effective_observer_atol()) << " | "
    << (o.simulator.max_nonlinear_iterations > 0 ? std::to_string(o.simulator.max_nonlinear_iterations)
                                                 : std::string("method default"))
    << " | " << r.stats.steps << " | " << r.stats.rhs_evals << " | "
    << r.stats.jacobian_evals << " | " << r.stats.events() << " | " << Num(r.wall_s, 4) << " |\n";
  return s.str();
}

// ---- one variant ---------------------------------------------------------------------------------

struct VariantOutcome {
  RunResult result;
  Metrics metrics;
  std::string description;
};

/// Draws the figures of scripts/`gp` (gnuplot variables `vars`) into
/// `dir`/figures/ and adds them to `written` (as `rel`figures/<name>).
void Figures(const Args& a, const std::string& gp, const std::string& vars, const std::string& dir,
             const std::string& rel, std::vector<std::string>& written) {
  if (!a.figures) return;
  const std::string gnuplot = FindProgram("gnuplot");
  if (gnuplot.empty()) {
    std::cerr << "note: gnuplot not found; no figures (install gnuplot-nox)\n";
    return;
  }
  // outdir='.': gnuplot runs in a folder of its own, so no path is spliced
  // into the commands its scripts build.
  const std::string script = fs::absolute(a.scripts + "/" + gp).string();
  const GnuplotFigures figures =
      MakeFiguresWithGnuplot(gnuplot, {"-e", vars + "outdir='.'", ProgramArgument(script)}, dir + "/figures");
  if (figures.exit_status != 0)
    std::cerr << "warning: gnuplot exited with status " << figures.exit_status << " (" << script
              << "); no figures kept\n";
  for (const std::string& problem : figures.problems) std::cerr << "warning: " << problem << "\n";
  for (const std::string& name : figures.names) written.push_back(rel + "figures/" + name);
}

/// Runs `variant` and writes its files into `dir`, adding each (as `rel` +
/// its name) to `written`.
VariantOutcome RunVariant(const Args& a, const VariantRegistry& registry, const std::string& variant,
                          const std::string& dir, const std::string& run_id, const std::string& rel,
                          std::vector<std::string>& written) {
  ClosedLoopOptions o = ClosedLoopOptions::Defaults();
  o.variant = variant;
  o.reference.force_repeats = a.force_repeats;
  if (a.rtol) o.simulator.rtol = *a.rtol;
  if (a.atol) {
    o.simulator.atol = *a.atol;
    o.observer_atol = 0.0;  // one absolute tolerance for every state...
  }
  if (a.observer_atol) o.observer_atol = *a.observer_atol;  // ...unless told otherwise
  if (a.integrator) o.simulator.integrator = *a.integrator;
  CreateFolders(dir);

  // Diagram views first: they do not depend on the run. The views leave
  // out the trace logger (o.log = false) so they show the loop itself:
  // diagram.* fully expanded, diagram_overview.* the two clusters as blocks.
  {
    ClosedLoopOptions view = o;
    view.log = false;
    ClosedLoop loop = BuildClosedLoop(view, registry);
    GraphvizOptions g;
    g.mark_feedthrough = true;
    g.title = "paper_closed_loop (" + variant + "); bold red: direct feedthrough";
    WriteFileAtomically(dir + "/diagram.dot", GetGraphvizString(*loop.diagram, g));
    written.push_back(rel + "diagram.dot");
    g.max_depth = 1;
    WriteFileAtomically(dir + "/diagram_overview.dot", GetGraphvizString(*loop.diagram, g));
    written.push_back(rel + "diagram_overview.dot");
    const std::string dot = FindProgram("dot");
    if (!dot.empty()) {
      for (const char* name : {"diagram", "diagram_overview"}) {
        const std::string base = dir + "/" + name;
        const int rc = WriteSvgWithDot(dot, base + ".dot", base + ".svg");
        if (rc == 0) {
          written.push_back(rel + name + ".svg");
          continue;
        }
        std::cerr << "warning: dot exited with status " << rc << "; no " << name << ".svg\n";
      }
    } else {
      std::cerr << "note: dot (graphviz) not found; no diagram.svg\n";
    }
  }

  RunOptions run;
  run.t_final = a.t_final;
  run.progress = &std::cerr;
  run.label = variant;
  VariantOutcome out;
  out.description = registry.Get(variant).description;
  out.result = RunClosedLoop(o, run, registry);
  out.metrics = ComputeMetrics(out.result.trace);
  // The effective options (after the variant's configure) for the solver table.
  ClosedLoopOptions effective = o;
  if (registry.Get(variant).configure) registry.Get(variant).configure(effective);

  out.result.trace.WriteCsv(dir + "/trace.csv");
  written.push_back(rel + "trace.csv");
  WriteFileAtomically(dir + "/metrics.json", MetricsJson(out.result, effective, a.t_final, out.metrics, run_id));
  written.push_back(rel + "metrics.json");
  WriteFileAtomically(dir + "/metrics.md",
                      MetricsMarkdown(out.result, effective, out.metrics, out.description, run_id));
  written.push_back(rel + "metrics.md");
  if (out.result.trace.rows.size() >= 2) {
    // Signals this variant does not have (no finite sample, e.g. x̂ without
    // the observer): the script skips their figures and draws the rest.
    const Trace& tr = out.result.trace;
    std::string absent = " ";
    for (std::size_t c = 0; c < tr.columns.size(); ++c)
      if (std::none_of(tr.rows.begin(), tr.rows.end(), [c](const auto& row) { return std::isfinite(row[c]); }))
        absent += tr.columns[c] + " ";
    Figures(a, "plot_paper.gp",
            "trace=" + GnuplotString(fs::absolute(dir + "/trace.csv").string()) +
                "; variant=" + GnuplotString(variant) + "; absent=" + GnuplotString(absent) + "; ",
            dir, rel, written);
  } else {
    std::cerr << "[" << variant << "] fewer than two trace samples (stopped at t = " << out.result.t_reached
              << " s): no figures\n";
  }
  std::cerr << "[" << variant << "] " << out.result.status << "; wrote " << dir << "/\n";
  return out;
}

// ---- all variants ---------------------------------------------------------------------------------

void WriteComparison(const Args& a, const std::vector<VariantOutcome>& v, const std::string& run_id,
                     std::vector<std::string>& written) {
  std::ostringstream md, csv;
  md << "# Ablations (docs/model.md §11)\n\n"
     << "Run `" << run_id << "`.\n\n"
     << "Every variant is the same diagram rewired (diagrams/paper_closed_loop.cc). " << a.t_final
     << " s each; errors over t ∈ [1, 10] s unless stated; x in mm, force in mN, τ̇ in N m/s.\n\n"
     << "| variant | status | x_err max | x_err RMS | force_err max | force_err RMS | tau_dot_err max | "
        "tau_dot_err RMS | max \\|u\\|, 1 ≤ t < 10 s [N m] | x_err max, whole run | steps | wall [s] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "variant,status,completed,t_reached,x_err_max_all,x_err_rms_all,x_err_max_1_10,x_err_rms_1_10,"
         "force_err_max_all,force_err_rms_all,force_err_max_1_10,force_err_rms_1_10,tau_dot_err_max_all,"
         "tau_dot_err_rms_all,tau_dot_err_max_1_10,tau_dot_err_rms_1_10,mu_err_rms_1_10,max_abs_u_1_10,steps,"
         "rhs_evals,jacobian_evals,events,wall_s\n";
  auto c = [](double x) { return std::isnan(x) ? std::string("nan") : Num(x, 9); };
  for (const auto& o : v) {
    const Metrics& m = o.metrics;
    const RunResult& r = o.result;
    md << "| " << r.variant << " | " << r.status << " | " << Md(m.x_err.max_1_10 * 1e3) << " | "
       << Md(m.x_err.rms_1_10 * 1e3) << " | " << Md(m.force_err.max_1_10 * 1e3) << " | "
       << Md(m.force_err.rms_1_10 * 1e3) << " | " << Md(m.tau_dot_err.max_1_10) << " | "
       << Md(m.tau_dot_err.rms_1_10) << " | " << Md(m.max_abs_u_1_10) << " | " << Md(m.x_err.max_all * 1e3)
       << " | " << r.stats.steps << " | " << Md(r.wall_s, 3) << " |\n";
    std::string status = r.status;
    for (char& ch : status)
      if (ch == ',' || ch == '"') ch = ';';
    csv << r.variant << ",\"" << status << "\"," << (r.completed ? 1 : 0) << "," << c(r.t_reached) << ","
        << c(m.x_err.max_all) << "," << c(m.x_err.rms_all) << "," << c(m.x_err.max_1_10) << ","
        << c(m.x_err.rms_1_10) << "," << c(m.force_err.max_all) << "," << c(m.force_err.rms_all) << ","
        << c(m.force_err.max_1_10) << "," << c(m.force_err.rms_1_10) << "," << c(m.tau_dot_err.max_all) << ","
        << c(m.tau_dot_err.rms_all) << "," << c(m.tau_dot_err.max_1_10) << "," << c(m.tau_dot_err.rms_1_10)
        << "," << c(m.mu_err.rms_1_10) << "," << c(m.max_abs_u_1_10) << "," << r.stats.steps << ","
        << r.stats.rhs_evals << "," << r.stats.jacobian_evals << "," << r.stats.events() << "," << c(r.wall_s)
        << "\n";
  }
  md << "\nA variant that stopped early has its errors over the time it ran (see its status).\n";
  WriteFileAtomically(a.out + "/ablations.md", md.str());
  written.push_back("ablations.md");
  WriteFileAtomically(a.out + "/ablations.csv", csv.str());
  written.push_back("ablations.csv");
}

}  // namespace

int main(int argc, char** argv) {
  const VariantRegistry registry = VariantRegistry::BuiltIn();
  CLI::App app{"the paper's hybrid force/position closed loop (docs/model.md)", kProgram};
  Args a;
  DeclareOptions(app, a, registry);
  app.footer(HelpFooter(registry));
  // A usage error: one line, the program's name once (CLI11's messages do not carry it).
  app.failure_message([](const CLI::App* cli, const CLI::Error& e) {
    return cli->get_name() + ": " + e.what() + " (see --help)\n";
  });
  try {
    app.parse(argc, argv);
    CheckTogether(a);
  } catch (const CLI::ParseError& e) {
    // --help arrives here too: app.exit prints it and returns 0.
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!a.check.empty()) {
    const std::string problem = CheckRunDirectory(a.check, PaperRunLayout());
    if (!problem.empty()) {
      std::cerr << kProgram << ": " << a.check << " is not one complete run: " << problem << "\n";
      return 1;
    }
    std::cout << a.check << ": one complete run (" << kRunMarker << ")\n";
    return 0;
  }
  InstallTerminationHandlers();
  const std::string run_id = NewRunId();
  try {
    CreateFolders(a.out);
    // One run per folder: the previous run's marker and files go first.
    ClearRunDirectory(a.out, PaperRunLayout());
    std::cerr << kProgram << ": run " << run_id << " into " << a.out << "/\n";
    std::vector<std::string> written;
    bool ok = true;
    if (!a.all_variants) {
      const VariantOutcome o = RunVariant(a, registry, a.variant, a.out, run_id, "", written);
      // Exit status: 0 when the run reached t_final, or when a variant
      // expected to diverge did (its status says so); 1 otherwise.
      ok = o.result.completed || registry.Get(a.variant).expected_to_diverge;
    } else {
      std::vector<VariantOutcome> outcomes;
      std::string names;
      for (const auto& name : registry.names()) {
        if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
          throw Error("variant '" + name + "' cannot name a folder inside '" + a.out + "'");
        outcomes.push_back(RunVariant(a, registry, name, a.out + "/" + name, run_id, name + "/", written));
        if (outcomes.back().result.trace.rows.size() >= 2) names += (names.empty() ? "" : " ") + name;
        ok = ok && (outcomes.back().result.completed || registry.Get(name).expected_to_diverge);
      }
      WriteComparison(a, outcomes, run_id, written);
      Figures(a, "plot_ablations.gp",
              "dir=" + GnuplotString(fs::absolute(a.out).string()) + "; variants=" + GnuplotString(names) + "; ",
              a.out, "", written);
      std::cerr << "wrote " << a.out << "/ablations.md\n";
    }
    // Last: the marker that says the folder holds this run, whole.
    WriteRunMarker(a.out, run_id, kProgram, written);
    std::cerr << kProgram << ": run " << run_id << " complete; " << a.out << "/" << kRunMarker << " lists its "
              << written.size() << " files\n";
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << "\n";
    return 1;
  }
}
