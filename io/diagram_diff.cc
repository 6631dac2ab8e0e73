// Variant files from two diagram files: see diagram_diff.h.
#include <blockwork/io/diagram_diff.h>

#include <blockwork/io/yaml_text.h>

#include <algorithm>
#include <sstream>

namespace blockwork::io {

namespace {

using namespace yaml_text;
using Kind = BlockParameterSpec::Kind;

struct Edits {
  std::vector<std::string> remove, disconnect, unexport_inputs, unexport_outputs, connect;
  std::vector<std::string> add;             // YAML entries (each "  - name: ...\n    ...")
  std::vector<std::string> export_inputs;   // YAML flow maps
  std::vector<std::string> export_outputs;  // YAML flow maps
  std::vector<std::pair<std::string, std::string>> repoint;  // diagram.port -> path
  std::vector<std::pair<std::string, std::string>> set;      // path -> YAML value
};

[[noreturn]] void Cannot(const std::string& where, const std::string& what) {
  throw Error("FormatVariantFile: " + where + ": " + what + " cannot be written as edits of a variant file");
}

bool SameKind(const BlockDescription& a, const BlockDescription& b) {
  return a.is_diagram() == b.is_diagram() && a.type == b.type;
}

bool SameConnection(const ConnectionDescription& a, const ConnectionDescription& b) {
  return a.from == b.from && a.to == b.to;
}

// "ctrl/" + "obs.y" -> "ctrl/obs.y"
std::string Full(const std::string& prefix, const std::string& port) { return prefix + port; }

// `kept` must be the first items of `now`, in order; returns how many.
template <class T, class Same>
std::size_t CheckPrefix(const std::vector<T>& kept, const std::vector<T>& now, Same same, const std::string& where,
                        const std::string& what) {
  if (kept.size() > now.size() || !std::equal(kept.begin(), kept.end(), now.begin(), same)) {
    Cannot(where, what + " in another order");
  }
  return kept.size();
}

void DiffDiagram(const DiagramDescription& base, const DiagramDescription& var, const std::string& prefix,
                 const BlockRegistry& registry, Edits& e) {
  const std::string where = prefix.empty() ? "the root diagram" : "diagram '" + prefix.substr(0, prefix.size() - 1) + "'";
  // ---- blocks: removed ones, then the kept ones must lead the variant's list.
  std::vector<std::string> removed;
  std::vector<const BlockDescription*> kept;
  for (const BlockDescription& b : base.blocks) {
    const BlockDescription* v = var.FindBlock(b.name);
    if (v && SameKind(b, *v)) {
      kept.push_back(&b);
    } else {
      removed.push_back(b.name);
      e.remove.push_back(prefix + b.name);
    }
  }
  if (kept.size() > var.blocks.size()) Cannot(where, "its blocks");
  for (std::size_t k = 0; k < kept.size(); ++k) {
    if (var.blocks[k].name != kept[k]->name) Cannot(where, "block '" + kept[k]->name + "' kept but moved");
  }
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const BlockDescription& b = *kept[k];
    const BlockDescription& v = var.blocks[k];
    if (b.is_diagram()) {
      DiffDiagram(*b.diagram, *v.diagram, prefix + b.name + "/", registry, e);
      continue;
    }
    for (const BlockParameterSpec& s : registry.Get(b.type).parameters) {
      const bool in_base = s.kind == Kind::kString ? b.strings.count(s.key) != 0 : b.numbers.count(s.key) != 0;
      const bool in_var = s.kind == Kind::kString ? v.strings.count(s.key) != 0 : v.numbers.count(s.key) != 0;
      if (in_base && !in_var) Cannot(where, "parameter '" + s.key + "' of block '" + b.name + "' dropped");
      if (!in_var) continue;
      const bool same = s.kind == Kind::kString ? in_base && b.strings.at(s.key) == v.strings.at(s.key)
                                                : in_base && b.numbers.at(s.key) == v.numbers.at(s.key);
      // Compare bits, not values: -0.0 == 0.0 but is another parameter.
      bool same_bits = same;
      if (same && s.kind != Kind::kString) {
        const auto& x = b.numbers.at(s.key);
        const auto& y = v.numbers.at(s.key);
        same_bits = std::equal(x.begin(), x.end(), y.begin(), [](double p, double q) {
          return std::signbit(p) == std::signbit(q) && p == q;
        });
      }
      if (!same_bits) e.set.emplace_back(prefix + b.name + "." + s.key, ParameterText(v, s));
    }
  }
  for (std::size_t k = kept.size(); k < var.blocks.size(); ++k) {
    const BlockDescription& v = var.blocks[k];
    if (v.is_diagram()) {
      // An added nested diagram: written inline through the file writer.
      DiagramFile inner;
      inner.diagram = *v.diagram;
      std::string text = FormatDiagramFile(inner, registry);
      // Keep its body (blocks/connections/inputs/outputs), indented under `diagram:`.
      std::istringstream lines(text);
      std::string line, body;
      bool in_body = false;
      while (std::getline(lines, line)) {
        if (line.rfind("blocks:", 0) == 0) in_body = true;
        if (line.rfind("simulation:", 0) == 0) break;
        if (in_body) body += "      " + line + "\n";
      }
      e.add.push_back("  - name: " + Scalar(prefix + v.name) + "\n    diagram:\n" + body);
    } else {
      e.add.push_back("  - name: " + Scalar(prefix + v.name) + "\n    type: " + Scalar(v.type) + "\n" +
                      Parameters(v, "    ", registry));
    }
  }
  auto touches_removed = [&](const std::string& port) {
    for (const std::string& r : removed) {
      if (port.compare(0, r.size() + 1, r + ".") == 0) return true;
    }
    return false;
  };
  // ---- connections: those not removed with their blocks, minus disconnected ones, must lead.
  std::vector<ConnectionDescription> kept_connections;
  for (const ConnectionDescription& c : base.connections) {
    if (touches_removed(c.from) || touches_removed(c.to)) continue;
    const bool in_var = std::any_of(var.connections.begin(), var.connections.end(),
                                    [&](const ConnectionDescription& x) { return SameConnection(x, c); });
    if (in_var) {
      kept_connections.push_back(c);
    } else {
      e.disconnect.push_back(Full(prefix, c.from) + " -> " + Full(prefix, c.to));
    }
  }
  const std::size_t nc = CheckPrefix(kept_connections, var.connections, SameConnection, where, "connections kept");
  for (std::size_t k = nc; k < var.connections.size(); ++k) {
    e.connect.push_back(Full(prefix, var.connections[k].from) + " -> " + Full(prefix, var.connections[k].to));
  }
  // ---- exported inputs
  const std::string self = prefix.empty() ? "" : prefix.substr(0, prefix.size() - 1);
  std::vector<std::string> kept_inputs;
  for (const ExportedInputDescription& in : base.inputs) {
    std::vector<std::string> targets;
    for (const std::string& t : in.to) {
      if (!touches_removed(t)) targets.push_back(t);
    }
    if (targets.empty()) continue;  // gone with its blocks
    auto v = std::find_if(var.inputs.begin(), var.inputs.end(), [&](const auto& x) { return x.name == in.name; });
    if (v == var.inputs.end()) {
      e.unexport_inputs.push_back(self + "." + in.name);
      continue;
    }
    kept_inputs.push_back(in.name);
    std::vector<std::string> still;
    for (const std::string& t : targets) {
      if (std::find(v->to.begin(), v->to.end(), t) != v->to.end()) {
        still.push_back(t);
      } else {
        e.disconnect.push_back(self + "." + in.name + " -> " + Full(prefix, t));
      }
    }
    if (still.empty()) Cannot(where, "input '" + in.name + "' with all of its targets replaced");
    const std::size_t n = CheckPrefix(still, v->to, std::equal_to<std::string>(), where, "targets of input '" + in.name + "'");
    for (std::size_t k = n; k < v->to.size(); ++k) e.connect.push_back(self + "." + in.name + " -> " + Full(prefix, v->to[k]));
  }
  for (std::size_t k = 0; k < var.inputs.size(); ++k) {
    const ExportedInputDescription& v = var.inputs[k];
    if (k < kept_inputs.size()) {
      if (v.name != kept_inputs[k]) Cannot(where, "input '" + v.name + "' kept but moved");
      continue;
    }
    std::string to = "[";
    for (std::size_t j = 0; j < v.to.size(); ++j) to += (j ? ", " : "") + Scalar(Full(prefix, v.to[j]));
    e.export_inputs.push_back("{name: " + Scalar(self + "." + v.name) + ", to: " + to + "]}");
  }
  // ---- exported outputs
  std::vector<std::string> kept_outputs;
  for (const ExportedOutputDescription& out : base.outputs) {
    if (touches_removed(out.from)) continue;
    auto v = std::find_if(var.outputs.begin(), var.outputs.end(), [&](const auto& x) { return x.name == out.name; });
    if (v == var.outputs.end()) {
      e.unexport_outputs.push_back(self + "." + out.name);
      continue;
    }
    kept_outputs.push_back(out.name);
    if (v->from != out.from) e.repoint.emplace_back(self + "." + out.name, Full(prefix, v->from));
  }
  for (std::size_t k = 0; k < var.outputs.size(); ++k) {
    const ExportedOutputDescription& v = var.outputs[k];
    if (k < kept_outputs.size()) {
      if (v.name != kept_outputs[k]) Cannot(where, "output '" + v.name + "' kept but moved");
      continue;
    }
    e.export_outputs.push_back("{name: " + Scalar(self + "." + v.name) + ", from: " + Scalar(Full(prefix, v.from)) + "}");
  }
}

void List(std::ostringstream& out, const char* key, const std::vector<std::string>& items, bool quote) {
  if (items.empty()) return;
  out << key << ":\n";
  for (const std::string& s : items) out << "  - " << (quote ? "\"" + s + "\"" : s) << "\n";
}

// The `simulation:` keys whose values differ, as the writer formats them.
std::string SimulationLines(const SimulationDescription& s, const BlockRegistry& registry) {
  DiagramFile f;
  f.simulation = s;
  f.diagram.blocks.clear();
  std::string text = FormatDiagramFile(f, registry);
  const std::size_t at = text.find("simulation:\n");
  return at == std::string::npos ? "" : text.substr(at + 12);
}

// Splits the writer's simulation lines into top-level entries (a key with its indented lines).
std::vector<std::string> Entries(const std::string& lines) {
  std::vector<std::string> out;
  std::istringstream in(lines);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("    ", 0) == 0 && !out.empty()) {
      out.back() += line + "\n";
    } else if (line.rfind("  ", 0) == 0) {
      out.push_back(line + "\n");
    } else {
      break;
    }
  }
  return out;
}

}  // namespace

std::string FormatVariantFile(const DiagramFile& base, const DiagramFile& variant, const std::string& base_path,
                              const std::string& comment, const BlockRegistry& registry) {
  Edits e;
  DiffDiagram(base.diagram, variant.diagram, "", registry, e);
  std::ostringstream out;
  if (!comment.empty()) {
    std::istringstream lines(comment);
    std::string line;
    while (std::getline(lines, line)) out << "# " << line << "\n";
  }
  out << "blockwork: 1\nbase: " << Scalar(base_path) << "\n";
  if (variant.diagram.name != base.diagram.name) out << "name: " << Scalar(variant.diagram.name) << "\n";
  List(out, "remove", e.remove, false);
  List(out, "disconnect", e.disconnect, true);
  List(out, "unexport_inputs", e.unexport_inputs, false);
  List(out, "unexport_outputs", e.unexport_outputs, false);
  if (!e.add.empty()) {
    out << "add:\n";
    for (const std::string& a : e.add) out << a;
  }
  List(out, "connect", e.connect, true);
  List(out, "export_inputs", e.export_inputs, false);
  List(out, "export_outputs", e.export_outputs, false);
  if (!e.repoint.empty()) {
    out << "repoint_outputs:\n";
    for (const auto& [name, from] : e.repoint) out << "  " << Scalar(name) << ": " << Scalar(from) << "\n";
  }
  if (!e.set.empty()) {
    out << "set:\n";
    for (const auto& [path, value] : e.set) out << "  " << Scalar(path) << ": " << value << "\n";
  }
  // Settings: the simulation keys that differ; log whole when it differs; metrics added or changed.
  const std::vector<std::string> b = Entries(SimulationLines(base.simulation, registry));
  const std::vector<std::string> v = Entries(SimulationLines(variant.simulation, registry));
  std::string changed;
  for (const std::string& entry : v) {
    if (std::find(b.begin(), b.end(), entry) == b.end()) changed += entry;
  }
  for (const std::string& entry : b) {
    const std::string key = entry.substr(0, entry.find(':'));
    const bool still = std::any_of(v.begin(), v.end(), [&](const std::string& x) { return x.rfind(key + ":", 0) == 0; });
    if (!still) {
      if (key == "  atol_by_path" || key == "  initial_state") {
        changed += key + ": {}\n";
      } else {
        Cannot("simulation", "setting '" + key.substr(2) + "' dropped");
      }
    }
  }
  if (!changed.empty()) out << "simulation:\n" << changed;
  DiagramFile logs_only;
  logs_only.log = variant.log;
  DiagramFile base_logs;
  base_logs.log = base.log;
  const std::string vlog = FormatDiagramFile(logs_only, registry), blog = FormatDiagramFile(base_logs, registry);
  auto log_part = [](const std::string& t) {
    const std::size_t at = t.find("log:\n");
    return at == std::string::npos ? std::string() : t.substr(at, t.find("metrics:") - at);
  };
  if (log_part(vlog) != log_part(blog)) {
    if (variant.log.ports.empty()) Cannot("log", "a log dropped");
    out << log_part(vlog);
  }
  std::vector<MetricDescription> metrics;
  for (const MetricDescription& m : variant.metrics) {
    auto same = std::find_if(base.metrics.begin(), base.metrics.end(), [&](const auto& x) { return x.name == m.name; });
    const bool equal = same != base.metrics.end() && same->kind == m.kind && same->of == m.of &&
                       same->minus == m.minus && same->t_begin == m.t_begin && same->t_end == m.t_end &&
                       same->components == m.components;
    if (!equal) metrics.push_back(m);
  }
  std::vector<std::string> dropped;
  for (const MetricDescription& m : base.metrics) {
    if (std::none_of(variant.metrics.begin(), variant.metrics.end(), [&](const auto& x) { return x.name == m.name; })) {
      dropped.push_back(m.name);
    }
  }
  List(out, "remove_metrics", dropped, false);
  if (!metrics.empty()) {
    DiagramFile f;
    f.metrics = metrics;
    const std::string t = FormatDiagramFile(f, registry);
    out << t.substr(t.find("metrics:\n"));
  }
  return out.str();
}

}  // namespace blockwork::io
