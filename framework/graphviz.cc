#include <blockwork/framework/graphviz.h>

#include <blockwork/framework/diagram.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace blockwork {

namespace {

bool IsIdChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

bool IsControl(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7f;
}

std::string Sanitize(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (!IsIdChar(c)) c = '_';
  return s;
}

// Text of a record field: the record parser gives {}|<> and space a meaning,
// so they are backslash-escaped; quotes and backslashes are escaped for DOT.
std::string EscapeRecord(const std::string& text) {
  std::string s;
  for (char c : text) {
    if (IsControl(c)) c = ' ';
    switch (c) {
      case '{': case '}': case '|': case '<': case '>': case ' ': case '"': case '\\':
        s += '\\';
        break;
      default:
        break;
    }
    s += c;
  }
  return s;
}

// Text of an ordinary label (quoted DOT string).
std::string EscapeText(const std::string& text) {
  std::string s;
  for (char c : text) {
    if (IsControl(c)) c = ' ';
    if (c == '"' || c == '\\') s += '\\';
    s += c;
  }
  return s;
}

// Indentation shows the nesting of the first levels only: deeper lines are
// indented as level kMaxIndentLevel, so a line's length never grows with the
// depth (the text stays linear in the size of the diagram).
constexpr int kMaxIndentLevel = 16;
std::string Indent(int level) { return std::string(2 * static_cast<size_t>(std::min(level, kMaxIndentLevel)), ' '); }

// Longest id made from a path ("outer__inner__leaf"); a longer one is replaced
// by a short one ("s<k>", k the system's number in pre-order), so ids, and
// the lines that repeat them, do not grow with the depth either.
constexpr size_t kMaxPathId = 64;

bool InputFeedsThrough(const InputPort& input) {
  const System& s = input.system();
  for (int j = 0; j < s.num_output_ports(); ++j)
    if (s.get_output_port(OutputPortIndex(j)).HasDirectFeedthrough(input.index())) return true;
  return false;
}

class DotWriter {
 public:
  explicit DotWriter(const GraphvizOptions& options) : options_(options) {}

  std::string Write(const System& root) {
    AssignIds(root, "", 0);
    out_ << "digraph blockwork {\n";
    out_ << "  graph [rankdir=" << options_.rankdir << ", fontname=\"Helvetica\", fontsize=12";
    if (!options_.title.empty()) out_ << ", label=\"" << EscapeText(options_.title) << "\", labelloc=t";
    out_ << "];\n";
    out_ << "  node [fontname=\"Helvetica\", fontsize=10];\n";
    out_ << "  edge [fontname=\"Helvetica\", fontsize=9];\n";
    EmitSystem(root, 1);
    for (const std::string& e : edges_) out_ << "  " << e << "\n";
    out_ << "}\n";
    return out_.str();
  }

 private:
  bool expanded(const System& s) const { return expanded_.at(&s); }
  const std::string& id(const System& s) const { return ids_.at(&s); }

  // Ids in pre-order: "outer__inner__leaf" (or "s<k>" when that would be
  // longer than kMaxPathId), made unique by a numeric suffix if sanitizing
  // merged two names. Only the traversal order decides them.
  void AssignIds(const System& s, const std::string& parent_id, int depth) {
    std::string base = parent_id.empty() ? Sanitize(s.name()) : parent_id + "__" + Sanitize(s.name());
    if (base.size() > kMaxPathId) base = "s" + std::to_string(ids_.size());
    std::string unique = base;
    for (int k = 2; used_.count(unique) > 0; ++k) unique = base + "_" + std::to_string(k);
    used_.insert(unique);
    ids_[&s] = unique;
    const bool expand = s.is_diagram() && (options_.max_depth < 0 || depth < options_.max_depth);
    expanded_[&s] = expand;
    if (!expand) return;
    const auto& d = static_cast<const Diagram&>(s);
    for (int i = 0; i < d.num_subsystems(); ++i) AssignIds(d.subsystem(i), unique, depth + 1);
  }

  std::string BlockId(const System& s) const { return "blk_" + id(s); }
  std::string InNodeId(const System& s, int k) const { return "in_" + id(s) + "_" + std::to_string(k); }
  std::string OutNodeId(const System& s, int k) const { return "out_" + id(s) + "_" + std::to_string(k); }

  // Edge endpoints: a record field, or the boundary node of an expanded diagram.
  std::string Source(const OutputPort& p) const {
    const System& s = p.system();
    return expanded(s) ? OutNodeId(s, p.index()) : BlockId(s) + ":o" + std::to_string(int(p.index()));
  }
  std::string Target(const InputPort& p) const {
    const System& s = p.system();
    return expanded(s) ? InNodeId(s, p.index()) : BlockId(s) + ":i" + std::to_string(int(p.index()));
  }

  void AddEdge(const std::string& from, const std::string& to, int size, bool on_feedthrough_path) {
    std::vector<std::string> attrs;
    if (options_.show_port_sizes) attrs.push_back("label=\"" + std::to_string(size) + "\"");
    if (options_.mark_feedthrough && on_feedthrough_path) {
      attrs.push_back("color=\"#c0392b\"");
      attrs.push_back("penwidth=2");
    }
    std::string e = from + " -> " + to;
    if (!attrs.empty()) {
      e += " [";
      for (size_t k = 0; k < attrs.size(); ++k) e += (k ? ", " : "") + attrs[k];
      e += "]";
    }
    edges_.push_back(e + ";");
  }

  void EmitSystem(const System& s, int level) {
    if (!expanded(s)) {
      EmitRecord(s, level);
      return;
    }
    const auto& d = static_cast<const Diagram&>(s);
    const std::string pad = Indent(level);
    out_ << pad << "subgraph cluster_" << id(d) << " {\n";
    out_ << pad << "  label=\"" << EscapeText(d.name()) << "\";\n";
    out_ << pad << "  style=rounded;\n";
    out_ << pad << "  color=\"#7f7f7f\";\n";
    for (int i = 0; i < d.num_subsystems(); ++i) EmitSystem(d.subsystem(i), level + 1);
    // Boundary nodes: inputs ranked first, outputs last inside the cluster.
    if (!d.exported_inputs().empty()) {
      out_ << pad << "  { rank=source;\n";
      for (size_t k = 0; k < d.exported_inputs().size(); ++k)
        out_ << pad << "    " << InNodeId(d, static_cast<int>(k)) << " [shape=cds, style=filled, fillcolor=\"#dbe9f6\", label=\""
             << EscapeText(d.exported_inputs()[k].name) << "\"];\n";
      out_ << pad << "  }\n";
    }
    if (!d.exported_outputs().empty()) {
      out_ << pad << "  { rank=sink;\n";
      for (size_t k = 0; k < d.exported_outputs().size(); ++k)
        out_ << pad << "    " << OutNodeId(d, static_cast<int>(k)) << " [shape=cds, style=filled, fillcolor=\"#fbe3d0\", label=\""
             << EscapeText(d.exported_outputs()[k].name) << "\"];\n";
      out_ << pad << "  }\n";
    }
    out_ << pad << "}\n";

    for (size_t k = 0; k < d.exported_inputs().size(); ++k)
      for (const InputPort* t : d.exported_inputs()[k].targets)
        AddEdge(InNodeId(d, static_cast<int>(k)), Target(*t), t->size(), InputFeedsThrough(*t));
    for (const Diagram::Connection& c : d.connections())
      AddEdge(Source(*c.from), Target(*c.to), c.from->size(), InputFeedsThrough(*c.to));
    for (size_t k = 0; k < d.exported_outputs().size(); ++k) {
      const OutputPort& exported = d.get_output_port(OutputPortIndex(static_cast<int>(k)));
      AddEdge(Source(*d.exported_outputs()[k].source), OutNodeId(d, static_cast<int>(k)), exported.size(),
              !exported.feedthrough().empty());
    }
  }

  // A leaf, or a diagram at the depth limit: inputs | name (+ note) | outputs.
  void EmitRecord(const System& s, int level) {
    std::vector<std::string> columns;
    if (s.num_input_ports() > 0) {
      std::string col = "{";
      for (int i = 0; i < s.num_input_ports(); ++i)
        col += (i ? "|<i" : "<i") + std::to_string(i) + "> " + EscapeRecord(s.get_input_port(InputPortIndex(i)).name());
      columns.push_back(col + "}");
    }
    std::string middle = EscapeRecord(s.name());
    if (options_.mark_feedthrough) {
      std::string note;
      for (int j = 0; j < s.num_output_ports(); ++j) {
        const OutputPort& out = s.get_output_port(OutputPortIndex(j));
        if (out.feedthrough().empty()) continue;
        std::string line;
        for (size_t k = 0; k < out.feedthrough().size(); ++k)
          line += (k ? "," : "") + s.get_input_port(out.feedthrough()[k]).name();
        line += " -> " + out.name();
        note += (note.empty() ? "" : "\\n") + EscapeRecord(line);
      }
      if (!note.empty()) middle = "{" + middle + "|" + note + "}";
    }
    columns.push_back(middle);
    if (s.num_output_ports() > 0) {
      std::string col = "{";
      for (int j = 0; j < s.num_output_ports(); ++j)
        col += (j ? "|<o" : "<o") + std::to_string(j) + "> " + EscapeRecord(s.get_output_port(OutputPortIndex(j)).name());
      columns.push_back(col + "}");
    }
    std::string label;
    for (size_t k = 0; k < columns.size(); ++k) label += (k ? "|" : "") + columns[k];
    // Records lay their top level out across the rank direction: with LR/RL
    // one more brace level puts the three columns side by side.
    if (options_.rankdir == "LR" || options_.rankdir == "RL") label = "{" + label + "}";
    out_ << Indent(level) << BlockId(s) << " [shape=" << (s.is_diagram() ? "record" : "Mrecord");
    if (s.is_diagram()) out_ << ", style=filled, fillcolor=\"#eeeeee\"";
    out_ << ", label=\"" << label << "\"];\n";
  }

  const GraphvizOptions& options_;
  std::map<const System*, std::string> ids_;  // lookup only; never iterated
  std::map<const System*, bool> expanded_;
  std::set<std::string> used_;
  std::vector<std::string> edges_;
  std::ostringstream out_;
};

}  // namespace

std::string GetGraphvizString(const System& system, const GraphvizOptions& options) {
  const std::string& r = options.rankdir;
  if (r != "LR" && r != "RL" && r != "TB" && r != "BT")
    throw Error("GetGraphvizString: GraphvizOptions::rankdir is '" + r + "'; expected 'LR', 'RL', 'TB' or 'BT'");
  if (options.max_depth < -1)
    throw Error("GetGraphvizString: GraphvizOptions::max_depth is " + std::to_string(options.max_depth) +
                "; expected -1 (unlimited) or a depth >= 0");
  return DotWriter(options).Write(system);
}

}  // namespace blockwork
