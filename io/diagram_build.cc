// Building a DiagramFile into a Diagram, with errors that name file positions.
#include <blockwork/io/diagram_file.h>

#include <blockwork/blocks/robot/robot_block_types.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/io/deep_stack.h>
#include <blockwork/io/path.h>

#include <algorithm>
#include <set>

namespace blockwork::io {

namespace {

// The parameter a registry or block error names ("parameter 'k' ..."), if any.
std::string NamedParameter(const std::string& message) {
  const std::string marker = "parameter '";
  const std::size_t at = message.find(marker);
  if (at == std::string::npos) return "";
  const std::size_t end = message.find('\'', at + marker.size());
  return end == std::string::npos ? "" : message.substr(at + marker.size(), end - at - marker.size());
}

struct LeafPort {
  std::string leaf;  // leaf path relative to the diagram being built
  std::string port;
  bool operator==(const LeafPort& o) const { return leaf == o.leaf && port == o.port; }
};

// Where a "block.port" of diagram `d` ends up among the leaves: an output's
// source leaf port, or every leaf input an input reaches.
void ResolveOutput(const DiagramDescription& d, const std::string& prefix, const std::string& port, std::vector<LeafPort>& out) {
  const Path p = ParsePath(port);
  const BlockDescription* b = d.FindBlock(p.blocks.front());
  if (!b) return;
  if (!b->is_diagram()) {
    out.push_back({prefix + b->name, p.member});
    return;
  }
  for (const ExportedOutputDescription& e : b->diagram->outputs) {
    if (e.name == p.member) ResolveOutput(*b->diagram, prefix + b->name + "/", e.from, out);
  }
}

void ResolveInput(const DiagramDescription& d, const std::string& prefix, const std::string& port, std::vector<LeafPort>& out) {
  const Path p = ParsePath(port);
  const BlockDescription* b = d.FindBlock(p.blocks.front());
  if (!b) return;
  if (!b->is_diagram()) {
    out.push_back({prefix + b->name, p.member});
    return;
  }
  for (const ExportedInputDescription& e : b->diagram->inputs) {
    if (e.name != p.member) continue;
    for (const std::string& t : e.to) ResolveInput(*b->diagram, prefix + b->name + "/", t, out);
  }
}

// Every connection of `d` and its nested diagrams with the leaf ports it joins.
struct ResolvedConnection {
  const ConnectionDescription* connection;
  std::vector<LeafPort> from, to;
};
void ResolveAll(const DiagramDescription& d, const std::string& prefix, std::vector<ResolvedConnection>& out) {
  for (const ConnectionDescription& c : d.connections) {
    ResolvedConnection r{&c, {}, {}};
    ResolveOutput(d, prefix, c.from, r.from);
    ResolveInput(d, prefix, c.to, r.to);
    out.push_back(std::move(r));
  }
  for (const BlockDescription& b : d.blocks) {
    if (b.is_diagram()) ResolveAll(*b.diagram, prefix + b.name + "/", out);
  }
}

// Annotates an algebraic-loop message ("... has an algebraic loop: a.y -> b.u
// -> b.y -> a.u -> a.y. Every ...") with one line per step around the cycle:
// a block's output reading its input, or a connection with its file
// position. `where` becomes the position of the first connection on the
// cycle (unchanged when the message is not a loop's).
std::string AnnotateLoop(const std::string& message, const DiagramDescription& d, SourcePosition& where) {
  const std::string marker = "has an algebraic loop: ";
  const std::size_t start = message.find(marker);
  if (start == std::string::npos) return message;
  const std::size_t body = start + marker.size();
  const std::size_t stop = message.find(". Every", body);
  if (stop == std::string::npos) return message;
  std::vector<std::string> ports;
  const std::string cycle = message.substr(body, stop - body);
  for (std::size_t pos = 0;;) {
    const std::size_t arrow = cycle.find(" -> ", pos);
    ports.push_back(cycle.substr(pos, arrow == std::string::npos ? std::string::npos : arrow - pos));
    if (arrow == std::string::npos) break;
    pos = arrow + 4;
  }
  std::vector<ResolvedConnection> all;
  ResolveAll(d, "", all);
  auto split = [](const std::string& s) {
    const std::size_t dot = s.rfind('.');
    return dot == std::string::npos ? LeafPort{s, ""} : LeafPort{s.substr(0, dot), s.substr(dot + 1)};
  };
  std::string out;
  bool located = false;
  for (std::size_t k = 0; k + 1 < ports.size(); ++k) {
    const LeafPort a = split(ports[k]), b = split(ports[k + 1]);
    std::string step;
    if (a.leaf == b.leaf) {
      step = " (block '" + a.leaf + "': output " + b.port + " reads input " + a.port + " directly)";
    } else {
      for (const ResolvedConnection& r : all) {
        if (std::find(r.from.begin(), r.from.end(), a) != r.from.end() &&
            std::find(r.to.begin(), r.to.end(), b) != r.to.end()) {
          step = " (connection '" + r.connection->from + " -> " + r.connection->to + "' at " +
                 r.connection->where.ToString() + ")";
          if (!located) where = r.connection->where;
          located = true;
          break;
        }
      }
    }
    out += "\n  " + ports[k] + " -> " + ports[k + 1] + step;
  }
  std::string rest = message.substr(stop + 1);
  if (!rest.empty() && rest.front() == ' ') rest.erase(0, 1);
  return message.substr(0, stop + 1) + " Around the cycle:" + out + "\n" + rest;
}

class Builder {
 public:
  Builder(const DiagramFile& file, const BlockRegistry& registry) : file_(file), registry_(registry) {}

  BuiltDiagram Build() {
    // Which logged ports go into which diagram (by block path of that diagram).
    for (std::size_t k = 0; k < file_.log.ports.size(); ++k) {
      const Path p = ParsePath(file_.log.ports[k]);
      std::vector<std::string> parent(p.blocks.begin(), p.blocks.end() - 1);
      logs_by_diagram_[Path{parent, "", {}}.block_path()].push_back(static_cast<int>(k));
    }
    BuiltDiagram out;
    logged_.resize(file_.log.ports.size());
    out.diagram = BuildOne(file_.diagram, "", file_.diagram.name.empty() ? "diagram" : file_.diagram.name);
    // The loggers, looked up in the built diagram by their paths.
    for (std::size_t k = 0; k < logged_.size(); ++k) {
      if (logged_[k].logger_path.empty()) {
        const SourcePosition& where = file_.log.port_where.empty() ? file_.log.where : file_.log.port_where[k];
        FailAt(where, "log: '" + file_.log.ports[k] + "' is not in any diagram of the file (no such diagram path)");
      }
      out.logged.push_back({file_.log.ports[k], logged_[k].size,
                            static_cast<const SignalLogger*>(&out.diagram->GetSystemByPath(logged_[k].logger_path))});
    }
    return out;
  }

 private:
  struct Logged {
    int size{0};
    std::string logger_path;
  };

  std::unique_ptr<Diagram> BuildOne(const DiagramDescription& d, const std::string& path, const std::string& name) {
    DiagramBuilder builder(name);
    for (const BlockDescription& b : d.blocks) {
      if (b.is_diagram()) {
        std::unique_ptr<Diagram> child = BuildOne(*b.diagram, path + b.name + "/", b.name);
        Add(builder, std::move(child), b);
        continue;
      }
      std::unique_ptr<System> block;
      try {
        block = registry_.Make(b.type, b.name, b.numbers, b.strings);
      } catch (const Error& e) {
        const std::string key = NamedParameter(e.what());
        auto at = b.parameter_where.find(key);
        FailAt(at != b.parameter_where.end() ? at->second : b.where, e.what());
      }
      Add(builder, std::move(block), b);
    }
    for (const ConnectionDescription& c : d.connections) {
      try {
        builder.Connect(c.from, c.to);
      } catch (const Error& e) {
        FailAt(c.where, e.what());
      }
    }
    for (const ExportedInputDescription& e : d.inputs) {
      for (const std::string& t : e.to) {
        try {
          builder.ExportInput(builder.GetInputPortByName(t), e.name);
        } catch (const Error& err) {
          FailAt(e.where, err.what());
        }
      }
    }
    for (const ExportedOutputDescription& e : d.outputs) {
      try {
        builder.ExportOutput(builder.GetOutputPortByName(e.from), e.name);
      } catch (const Error& err) {
        FailAt(e.where, err.what());
      }
    }
    AddLoggers(builder, path);
    try {
      return builder.Build();
    } catch (const Error& e) {
      SourcePosition where = d.where;
      const std::string message = AnnotateLoop(e.what(), d, where);
      FailAt(where, message);
    }
  }

  // AddSystem refuses the block that takes the diagram past a size limit
  // (framework/limits.h): named at the block's entry.
  static void Add(DiagramBuilder& builder, std::unique_ptr<System> system, const BlockDescription& b) {
    try {
      builder.AddSystem(std::move(system));
    } catch (const Error& e) {
      FailAt(b.where, e.what());
    }
  }

  void AddLoggers(DiagramBuilder& builder, const std::string& path) {
    const std::string key = path.empty() ? "" : path.substr(0, path.size() - 1);
    auto it = logs_by_diagram_.find(key);
    if (it == logs_by_diagram_.end()) return;
    for (int k : it->second) {
      const Path p = ParsePath(file_.log.ports[k]);
      const std::string port = p.blocks.back() + "." + p.member;
      const SourcePosition& where = file_.log.port_where.empty() ? file_.log.where : file_.log.port_where[k];
      const OutputPort* source = nullptr;
      try {
        source = &builder.GetOutputPortByName(port);
      } catch (const Error& e) {
        FailAt(where, "log: " + std::string(e.what()));
      }
      std::string name = "log_" + std::to_string(k);
      while (builder.HasSystem(name)) name += "_";
      auto* logger = builder.AddSystem<SignalLogger>(source->size(), file_.log.period, 0.0, name);
      builder.Connect(*source, logger->get_input_port());
      logged_[k] = {source->size(), path + name};
    }
  }

  const DiagramFile& file_;
  const BlockRegistry& registry_;
  std::map<std::string, std::vector<int>> logs_by_diagram_;
  std::vector<Logged> logged_;
};

}  // namespace

const BlockRegistry& StandardBlockRegistry() {
  static const BlockRegistry registry = [] {
    BlockRegistry r = BlockRegistry::WithPrimitiveBlocks();
    robot::RegisterRobotBlockTypes(r);
    return r;
  }();
  return registry;
}

BuiltDiagram BuildDiagram(const DiagramFile& file, const BlockRegistry& registry) {
  for (std::size_t k = 0; k < file.log.ports.size(); ++k) {
    const Path p = ParsePath(file.log.ports[k]);
    if (p.blocks.empty()) FailAt(file.log.where, "log: '" + file.log.ports[k] + "' names no block");
  }
  BuiltDiagram built;
  auto build = [&] {
    Builder builder(file, registry);
    built = builder.Build();
  };
  // The builder recurses once per nested diagram: on the caller's stack up
  // to internal::kInPlaceNesting levels, deeper on the deep stack.
  int depth = 0;
  std::vector<std::pair<const DiagramDescription*, int>> open{{&file.diagram, 1}};
  while (!open.empty() && depth <= internal::kInPlaceNesting) {
    const auto [d, level] = open.back();
    open.pop_back();
    depth = std::max(depth, level);
    for (const BlockDescription& b : d->blocks) {
      if (b.is_diagram()) open.emplace_back(b.diagram.get(), level + 1);
    }
  }
  if (depth <= internal::kInPlaceNesting) {
    build();
  } else {
    internal::RunOnDeepStack(build);
  }
  return built;
}

}  // namespace blockwork::io
