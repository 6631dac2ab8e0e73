// The run directory of a diagram-file run: see run_directory.h.
#include <blockwork/io/run_directory.h>

#include <blockwork/framework/atomic_file.h>
#include <blockwork/framework/graphviz.h>
#include <blockwork/framework/helper_program.h>
#include <blockwork/io/numbers.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

namespace blockwork::io {

namespace fs = std::filesystem;

namespace {

// A JSON number: the shortest round-trip text, or null for NaN and infinities.
std::string JsonNumber(double x) { return std::isfinite(x) ? FormatNumber(x) : "null"; }

// The figure of logged port k: "log_<k>_<path with '/' as '_'>" (the index
// keeps the names apart: "a_b/c.y" and "a/b_c.y" are both "a_b_c.y").
std::string FigureName(size_t k, const std::string& path) {
  std::string name = "log_" + std::to_string(k) + "_";
  for (char c : path) name += c == '/' ? '_' : c;
  return name;
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Puts "<!-- run <id> -->" before the <svg> element of an SVG file (after
// its XML declaration), rewriting it atomically: so an SVG carries its id.
void MarkSvg(const fs::path& path, const std::string& run_id) {
  std::string svg = ReadAll(path);
  const size_t at = svg.find("<svg");
  if (at == std::string::npos) throw Error("'" + path.string() + "' is not an SVG file (no <svg element)");
  svg.insert(at, "<!-- blockwork run " + run_id + " -->\n");
  WriteFileAtomically(path.string(), svg, "WriteRunDirectory");
}

// The gnuplot commands that draw every logged port of `data` from `trace`
// into "<figure>.png" and "<figure>.svg" in gnuplot's working folder.
std::string GnuplotCommands(const LoggedData& data, const std::string& trace, const std::string& run_id) {
  std::ostringstream g;
  g << "set datafile separator ','; set datafile columnheaders; set datafile missing 'nan'; "
    << "set grid; set xlabel 't [s]'; set key noenhanced; ";
  int column = 2;  // column 1 is t
  for (size_t k = 0; k < data.signals.size(); ++k) {
    const LoggedData::Signal& s = data.signals[k];
    std::string plot = "plot ";
    for (int i = 0; i < s.size(); ++i)
      plot += std::string(i ? ", " : "") + GnuplotString(trace) + " using 1:" + std::to_string(column + i) +
              " with lines title " + GnuplotString(s.path + "[" + std::to_string(i) + "]");
    column += s.size();
    const std::string name = FigureName(k, s.path);
    g << "set title " << GnuplotString(s.path + " (run " + run_id + ")") << " noenhanced; ";
    g << "set terminal pngcairo size 1000,560 noenhanced font 'DejaVu Sans,11'; set output "
      << GnuplotString(name + ".png") << "; " << plot << "; unset output; ";
    g << "set terminal svg size 1000,560 dynamic noenhanced font 'DejaVu Sans,11'; set output "
      << GnuplotString(name + ".svg") << "; " << plot << "; unset output; ";
  }
  return g.str();
}

void Note(const RunDirectoryOptions& options, const std::string& text) {
  if (options.notes) *options.notes << text << "\n";
}

}  // namespace

const RunDirectoryLayout& DiagramRunLayout() {
  static const RunDirectoryLayout layout = [] {
    RunDirectoryLayout l;
    l.files = {"trace.csv", "metrics.json", "diagram.yaml", "diagram.dot", "diagram.svg"};
    l.is_figure = [](const std::string& name) {
      const fs::path p(name);
      return name.rfind("log_", 0) == 0 && (p.extension() == ".png" || p.extension() == ".svg");
    };
    return l;
  }();
  return layout;
}

std::string FormatTraceCsv(const LoggedData& data) {
  std::string s = "t";
  for (const LoggedData::Signal& signal : data.signals)
    for (int i = 0; i < signal.size(); ++i) s += "," + signal.path + "[" + std::to_string(i) + "]";
  s += '\n';
  for (size_t k = 0; k < data.times.size(); ++k) {
    s += FormatNumber(data.times[k]);
    for (const LoggedData::Signal& signal : data.signals)
      for (int i = 0; i < signal.size(); ++i) {
        s += ',';
        s += FormatNumber(signal.columns[i][k]);
      }
    s += '\n';
  }
  return s;
}

std::string FormatMetricsJson(const DiagramFile& file, const RunResult& r, const std::string& run_id) {
  const SimulatorConfig& c = file.simulation.config;
  const SimulatorStats& st = r.stats;
  std::ostringstream j;
  j << "{\n"
    << "  \"run_id\": " << JsonString(run_id) << ",\n"
    << "  \"file\": " << JsonString(file.path) << ",\n"
    << "  \"diagram\": " << JsonString(file.diagram.name) << ",\n"
    << "  \"status\": " << JsonString(to_string(r.status)) << ",\n"
    << "  \"reason\": " << JsonString(r.reason) << ",\n"
    << "  \"stopped_by\": " << JsonString(r.stopped_by) << ",\n"
    << "  \"t_final\": " << JsonNumber(r.t_final) << ",\n"
    << "  \"t_reached\": " << JsonNumber(r.t_reached) << ",\n"
    << "  \"metrics\": {";
  for (size_t i = 0; i < r.metrics.size(); ++i)
    j << (i ? "," : "") << "\n    " << JsonString(r.metrics[i].name) << ": " << JsonNumber(r.metrics[i].value);
  j << (r.metrics.empty() ? "" : "\n  ") << "},\n  \"metric_notes\": {";
  bool first = true;
  for (const MetricValue& m : r.metrics) {
    if (m.note.empty()) continue;
    j << (first ? "" : ",") << "\n    " << JsonString(m.name) << ": " << JsonString(m.note);
    first = false;
  }
  j << (first ? "" : "\n  ") << "},\n"
    << "  \"solver\": {\"integrator\": " << JsonString(to_string(c.integrator)) << ", \"rtol\": " << JsonNumber(c.rtol)
    << ", \"atol\": " << JsonNumber(c.atol) << ", \"state_limit\": " << JsonNumber(file.simulation.state_limit)
    << ", \"steps\": " << st.steps << ", \"rhs_evals\": " << st.rhs_evals << ", \"jacobian_evals\": "
    << st.jacobian_evals << ", \"nonlinear_iterations\": " << st.nonlinear_iterations
    << ", \"nonlinear_convergence_failures\": " << st.nonlinear_convergence_failures
    << ", \"error_test_failures\": " << st.error_test_failures << ", \"root_function_evals\": "
    << st.root_function_evals << ", \"discrete_updates\": " << st.discrete_updates << ", \"witness_events\": "
    << st.witness_events << ", \"breakpoints\": " << st.breakpoints << ", \"reinitializations\": "
    << st.reinitializations << "},\n"
    << "  \"wall_s\": " << JsonNumber(r.wall_s) << "\n"
    << "}\n";
  return j.str();
}

std::string DiagramGraphviz(const DiagramFile& file, const BlockRegistry& registry) {
  DiagramFile view = file;
  view.log = LogDescription{};
  view.metrics.clear();
  const BuiltDiagram built = BuildDiagram(view, registry);
  GraphvizOptions g;
  g.mark_feedthrough = true;
  g.title = file.diagram.name + "; bold red: direct feedthrough";
  return GetGraphvizString(*built.diagram, g);
}

std::vector<std::string> WriteRunDirectory(const std::string& dir, const DiagramFile& file, const RunResult& result,
                                           const RunDirectoryOptions& options, const BlockRegistry& registry) {
  const std::string run_id = options.run_id.empty() ? NewRunId() : options.run_id;
  const std::string who = "WriteRunDirectory";
  CreateFolders(dir);
  ClearRunDirectory(dir, DiagramRunLayout());  // the previous run's marker first, then its files
  std::vector<std::string> written;
  auto write = [&](const std::string& name, const std::string& text) {
    WriteFileAtomically(dir + "/" + name, text, who);
    written.push_back(name);
  };
  write("trace.csv", FormatTraceCsv(result.logged));
  write("metrics.json", FormatMetricsJson(file, result, run_id));
  DiagramFile as_run = file;
  as_run.simulation.t_final = result.t_final;
  write("diagram.yaml", "# blockwork run " + run_id + "\n" + FormatDiagramFile(as_run, registry));
  write("diagram.dot", "// blockwork run " + run_id + "\n" + DiagramGraphviz(file, registry));
  const std::string dot = FindProgram("dot");
  if (dot.empty()) {
    Note(options, "note: dot (graphviz) not found; no diagram.svg");
  } else {
    const int rc = WriteSvgWithDot(dot, dir + "/diagram.dot", dir + "/diagram.svg");
    if (rc == 0) {
      MarkSvg(fs::path(dir) / "diagram.svg", run_id);
      written.push_back("diagram.svg");
    } else {
      Note(options, "warning: dot exited with status " + std::to_string(rc) + "; no diagram.svg");
    }
  }
  if (options.plot) {
    const std::string gnuplot = FindProgram("gnuplot");
    if (gnuplot.empty()) {
      Note(options, "note: gnuplot not found; no figures (install gnuplot-nox)");
    } else if (result.logged.signals.empty() || result.logged.times.size() < 2) {
      Note(options, "note: fewer than two samples logged; no figures");
    } else {
      const std::string trace = fs::absolute(dir + "/trace.csv").string();
      const GnuplotFigures figures =
          MakeFiguresWithGnuplot(gnuplot, {"-e", GnuplotCommands(result.logged, trace, run_id)}, dir + "/figures");
      if (figures.exit_status != 0)
        Note(options, "warning: gnuplot exited with status " + std::to_string(figures.exit_status) +
                          "; no figures kept");
      for (const std::string& problem : figures.problems) Note(options, "warning: " + problem);
      for (const std::string& name : figures.names) {
        if (fs::path(name).extension() == ".svg") MarkSvg(fs::path(dir) / "figures" / name, run_id);
        written.push_back("figures/" + name);
      }
    }
  }
  WriteRunMarker(dir, run_id, options.program, written, to_string(result.status));
  written.push_back(kRunMarker);
  return written;
}

}  // namespace blockwork::io
