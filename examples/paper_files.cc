// paper_files: writes the paper loop's diagram files (diagrams/paper/*.yaml)
// from its C++ build, or checks that the shipped files are what the C++
// build gives. The C++ variant registry is the one source of truth; the
// files are generated from it (docs/diagram-files.md, "The paper's files").
//
//   paper_files --out diagrams/paper      # (re)write nominal.yaml and one file per variant
//   paper_files --check diagrams/paper    # exit 1, naming each file that differs
#include <blockwork/diagrams/paper_closed_loop.h>
#include <blockwork/diagrams/paper_run.h>
#include <blockwork/framework/atomic_file.h>
#include <blockwork/io/diagram_diff.h>
#include <blockwork/io/diagram_file.h>

#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>
#include <sstream>

using namespace blockwork;

namespace {

// The variant as a DiagramFile: its blocks as built, the simulator settings
// it runs with, the trace's ports (and τ̇_j) at the trace rate, the paper's metrics.
io::DiagramFile VariantFile(const std::string& variant) {
  diagrams::ClosedLoopOptions options = diagrams::ClosedLoopOptions::Defaults();
  options.variant = variant;
  options.log = false;
  const diagrams::ClosedLoop loop = diagrams::BuildClosedLoop(options);
  io::DiagramFile file;
  file.diagram = io::DescribeDiagram(*loop.diagram);
  file.simulation.config = loop.options.simulator;
  file.simulation.t_final = 10.0;
  file.simulation.state_limit = diagrams::RunOptions{}.state_limit;
  // The ports the C++ trace logs (plant first, then controller), then τ̇_j.
  options.log = true;
  const diagrams::ClosedLoop traced = diagrams::BuildClosedLoop(options);
  file.log.period = options.log_period;
  for (const diagrams::TraceSignal& s : traced.trace_signals) {
    const bool plant = traced.plant != nullptr && traced.plant->HasOutputPort(s.name);
    file.log.ports.push_back(std::string(plant ? "robot_environment." : "controller.") + s.name);
  }
  file.log.ports.push_back("robot_environment.tau_j_dot");
  auto logged = [&](const std::string& port) {
    return std::find(file.log.ports.begin(), file.log.ports.end(), port) != file.log.ports.end();
  };
  using M = io::MetricDescription;
  auto metric = [&](std::string name, M::Kind kind, std::string of, std::string minus, double t1) {
    M m;
    m.name = std::move(name);
    m.kind = kind;
    m.of = std::move(of);
    m.minus = std::move(minus);
    m.t_begin = 1.0;
    m.t_end = t1;
    const auto port = [](const std::string& s) { return s.substr(0, s.find('[')); };
    if (logged(port(m.of)) && (m.minus.empty() || logged(port(m.minus)))) file.metrics.push_back(m);
  };
  // docs/model.md §10 over t ∈ [1, 10] s: the paper's three claims and the effort.
  metric("x_error_max", M::Kind::kMaxAbs, "robot_environment.x[0]", "controller.x_d[0]", 10.0);
  metric("x_error_rms", M::Kind::kRms, "robot_environment.x[0]", "controller.x_d[0]", 10.0);
  metric("force_error_max", M::Kind::kMaxAbs, "robot_environment.F_n[1]", "controller.F_d[0]", 10.0);
  metric("force_error_rms", M::Kind::kRms, "robot_environment.F_n[1]", "controller.F_d[0]", 10.0);
  metric("tau_dot_error_max", M::Kind::kMaxAbs, "controller.x2_hat", "robot_environment.tau_j_dot", 10.0);
  metric("tau_dot_error_rms", M::Kind::kRms, "controller.x2_hat", "robot_environment.tau_j_dot", 10.0);
  // 1 ≤ t < 10 s: the sample at T_f = 10 s sees the Ḟ_d kink (docs/model.md §4).
  metric("max_abs_u_1_10", M::Kind::kMaxAbs, "controller.u", "", 9.9995);
  return file;
}

// The first comment lines of every file (FormatVariantFile prefixes each with "# ").
const char* kHeader =
    "Generated from the C++ build (diagrams/paper_closed_loop.cc) by examples/paper_files;\n"
    "do not edit: run `paper_files --out diagrams/paper` (ctest paper_files_current checks it).\n";

// `text` as YAML comment lines.
std::string Commented(const std::string& text) {
  std::string out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    out += "# " + text.substr(pos, end - pos) + "\n";
    pos = end == std::string::npos ? text.size() : end + 1;
  }
  return out;
}

std::map<std::string, std::string> Files() {
  std::map<std::string, std::string> out;
  const io::DiagramFile nominal = VariantFile("nominal");
  const diagrams::VariantRegistry registry = diagrams::VariantRegistry::BuiltIn();
  out["nominal.yaml"] = Commented(kHeader + registry.Get("nominal").description) + io::FormatDiagramFile(nominal);
  for (const std::string& name : registry.names()) {
    if (name == "nominal") continue;
    const diagrams::ClosedLoopVariant& v = registry.Get(name);
    const std::string comment = kHeader + v.description + (v.expected_to_diverge ? " (expected to diverge)" : "");
    out[name + ".yaml"] = io::FormatVariantFile(nominal, VariantFile(name), "nominal.yaml", comment);
  }
  return out;
}

std::string Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes or checks the paper loop's diagram files (diagrams/paper/*.yaml)"};
  std::string out, check;
  app.add_option("--out", out, "folder to write the files into");
  app.add_option("--check", check, "folder whose files must equal the generated ones");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (out.empty() == check.empty()) {
    std::cerr << "paper_files: give exactly one of --out DIR or --check DIR\n";
    return 2;
  }
  try {
    const std::map<std::string, std::string> files = Files();
    if (!out.empty()) {
      for (const auto& [name, text] : files) WriteFileAtomically(out + "/" + name, text, "paper_files");
      std::cout << "paper_files: wrote " << files.size() << " files into " << out << "\n";
      return 0;
    }
    int stale = 0;
    for (const auto& [name, text] : files) {
      if (Read(check + "/" + name) != text) {
        std::cerr << "paper_files: " << check << "/" << name
                  << " differs from the C++ build; regenerate with paper_files --out " << check << "\n";
        ++stale;
      }
    }
    if (stale == 0) std::cout << "paper_files: " << files.size() << " files match the C++ build\n";
    return stale == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "paper_files: " << e.what() << "\n";
    return 1;
  }
}
