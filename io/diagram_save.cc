// Writing diagram files: a built Diagram described through the registry's
// savers, and a DiagramFile formatted as YAML (docs/diagram-files.md).
#include <blockwork/io/diagram_file.h>

#include <blockwork/framework/atomic_file.h>
#include <blockwork/io/numbers.h>
#include <blockwork/io/yaml_text.h>

#include <cmath>
#include <sstream>

namespace blockwork::io {

DiagramDescription DescribeDiagram(const Diagram& diagram, const BlockRegistry& registry) {
  DiagramDescription d;
  d.name = diagram.name();
  for (int i = 0; i < diagram.num_subsystems(); ++i) {
    const System& child = diagram.subsystem(i);
    BlockDescription b;
    b.name = child.name();
    if (child.is_diagram()) {
      b.diagram = std::make_unique<DiagramDescription>(DescribeDiagram(static_cast<const Diagram&>(child), registry));
    } else {
      BlockRecipe recipe = registry.Save(child);
      b.type = std::move(recipe.type);
      b.numbers = std::move(recipe.numbers);
      b.strings = std::move(recipe.strings);
    }
    d.blocks.push_back(std::move(b));
  }
  auto port = [](const auto& p) { return p.system().name() + "." + p.name(); };
  for (const Diagram::Connection& c : diagram.connections()) d.connections.push_back({port(*c.from), port(*c.to), {}});
  for (const Diagram::ExportedInput& e : diagram.exported_inputs()) {
    ExportedInputDescription in{e.name, {}, {}};
    for (const InputPort* t : e.targets) in.to.push_back(port(*t));
    d.inputs.push_back(std::move(in));
  }
  for (const Diagram::ExportedOutput& e : diagram.exported_outputs()) d.outputs.push_back({e.name, port(*e.source), {}});
  return d;
}

namespace {

using Kind = BlockParameterSpec::Kind;
using namespace yaml_text;

class Writer {
 public:
  explicit Writer(const BlockRegistry& registry) : registry_(registry) {}

  void Diagram(const DiagramDescription& d, const std::string& indent) {
    out_ << indent << "blocks:\n";
    for (const BlockDescription& b : d.blocks) Block(b, indent);
    if (!d.connections.empty()) {
      out_ << indent << "connections:\n";
      for (const ConnectionDescription& c : d.connections) out_ << indent << "  - \"" << c.from << " -> " << c.to << "\"\n";
    }
    if (!d.inputs.empty()) {
      out_ << indent << "inputs:\n";
      for (const ExportedInputDescription& e : d.inputs) {
        out_ << indent << "  - {name: " << Scalar(e.name) << ", to: ";
        if (e.to.size() == 1) {
          out_ << Scalar(e.to[0]);
        } else {
          out_ << "[";
          for (std::size_t i = 0; i < e.to.size(); ++i) out_ << (i ? ", " : "") << Scalar(e.to[i]);
          out_ << "]";
        }
        out_ << "}\n";
      }
    }
    if (!d.outputs.empty()) {
      out_ << indent << "outputs:\n";
      for (const ExportedOutputDescription& e : d.outputs) {
        out_ << indent << "  - {name: " << Scalar(e.name) << ", from: " << Scalar(e.from) << "}\n";
      }
    }
  }

  void Block(const BlockDescription& b, const std::string& indent) {
    out_ << indent << "  - name: " << Scalar(b.name) << "\n";
    if (b.is_diagram()) {
      out_ << indent << "    diagram:\n";
      Diagram(*b.diagram, indent + "      ");
      return;
    }
    out_ << indent << "    type: " << Scalar(b.type) << "\n";
    out_ << Parameters(b, indent + "    ", registry_);
  }

  void Simulation(const SimulationDescription& s) {
    const SimulatorConfig& c = s.config;
    out_ << "simulation:\n";
    out_ << "  integrator: " << to_string(c.integrator).substr(to_string(c.integrator).find('_') + 1) << "\n";
    out_ << "  rtol: " << Number(c.rtol) << "\n";
    out_ << "  atol: " << Number(c.atol) << "\n";
    if (!c.atol_by_system.empty()) {
      out_ << "  atol_by_path:\n";
      for (const auto& [path, a] : c.atol_by_system) out_ << "    " << Scalar(path) << ": " << Number(a) << "\n";
    }
    if (s.t_final) out_ << "  t_final: " << Number(*s.t_final) << "\n";
    if (s.state_limit > 0) out_ << "  state_limit: " << Number(s.state_limit) << "\n";
    if (!s.initial_state.empty()) {
      out_ << "  initial_state:\n";
      for (const auto& [path, x] : s.initial_state) {
        out_ << "    " << Scalar(path) << ": " << Numbers(std::vector<double>(x.data(), x.data() + x.size())) << "\n";
      }
    }
    const SimulatorConfig d;
    if (c.max_step != d.max_step) out_ << "  max_step: " << Number(c.max_step) << "\n";
    if (c.initial_step != d.initial_step) out_ << "  initial_step: " << Number(c.initial_step) << "\n";
    if (c.max_steps != d.max_steps) out_ << "  max_steps: " << c.max_steps << "\n";
    if (c.max_events != d.max_events) out_ << "  max_events: " << c.max_events << "\n";
    if (c.max_bdf_order != d.max_bdf_order) out_ << "  max_bdf_order: " << c.max_bdf_order << "\n";
    if (c.linear_solver != d.linear_solver) out_ << "  linear_solver: " << to_string(c.linear_solver) << "\n";
    if (c.band_upper != d.band_upper) out_ << "  band_upper: " << c.band_upper << "\n";
    if (c.band_lower != d.band_lower) out_ << "  band_lower: " << c.band_lower << "\n";
    if (c.max_nonlinear_iterations != d.max_nonlinear_iterations)
      out_ << "  max_nonlinear_iterations: " << c.max_nonlinear_iterations << "\n";
    if (c.nonlinear_convergence_coefficient != d.nonlinear_convergence_coefficient)
      out_ << "  nonlinear_convergence_coefficient: " << Number(c.nonlinear_convergence_coefficient) << "\n";
    if (c.check_finite != d.check_finite) out_ << "  check_finite: " << (c.check_finite ? "true" : "false") << "\n";
    if (c.zeno_relative_interval != d.zeno_relative_interval)
      out_ << "  zeno_relative_interval: " << Number(c.zeno_relative_interval) << "\n";
    if (c.check_crossing_direction != d.check_crossing_direction)
      out_ << "  check_crossing_direction: " << (c.check_crossing_direction ? "true" : "false") << "\n";
  }

  void Log(const LogDescription& log) {
    if (log.ports.empty()) return;
    out_ << "log:\n  period: " << Number(log.period) << "\n  ports:\n";
    for (const std::string& p : log.ports) out_ << "    - " << Scalar(p) << "\n";
  }

  void Metrics(const std::vector<MetricDescription>& metrics) {
    if (metrics.empty()) return;
    out_ << "metrics:\n";
    for (const MetricDescription& m : metrics) {
      out_ << "  - {name: " << Scalar(m.name) << ", kind: " << to_string(m.kind) << ", of: " << Scalar(m.of);
      if (!m.minus.empty()) out_ << ", minus: " << Scalar(m.minus);
      if (std::isfinite(m.t_begin) || std::isfinite(m.t_end)) {
        out_ << ", window: [" << Number(m.t_begin) << ", " << Number(m.t_end) << "]";
      }
      out_ << ", components: " << (m.components == MetricDescription::Components::kEach ? "each" : "max") << "}\n";
    }
  }

  std::ostringstream out_;

 private:
  const BlockRegistry& registry_;
};

}  // namespace

std::string FormatDiagramFile(const DiagramFile& file, const BlockRegistry& registry) {
  Writer w(registry);
  w.out_ << "# blockwork diagram file (docs/diagram-files.md)\nblockwork: 1\n";
  w.out_ << "name: " << Scalar(file.diagram.name.empty() ? "diagram" : file.diagram.name) << "\n";
  w.Diagram(file.diagram, "");
  w.Simulation(file.simulation);
  w.Log(file.log);
  w.Metrics(file.metrics);
  return w.out_.str();
}

void SaveDiagram(const Diagram& diagram, const std::string& path, const BlockRegistry& registry) {
  DiagramFile file;
  file.diagram = DescribeDiagram(diagram, registry);
  SaveDiagramFile(file, path, registry);
}

void SaveDiagramFile(const DiagramFile& file, const std::string& path, const BlockRegistry& registry) {
  WriteFileAtomically(path, FormatDiagramFile(file, registry), "SaveDiagram");
}

}  // namespace blockwork::io
