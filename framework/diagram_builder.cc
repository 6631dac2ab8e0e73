#include <blockwork/framework/diagram_builder.h>

#include <blockwork/framework/internal/access.h>

#include <algorithm>

namespace blockwork {

namespace {
std::string Describe(const OutputPort& p) {
  return "output port '" + p.name() + "' of system '" + p.system().name() + "'";
}
std::string Describe(const InputPort& p) {
  return "input port '" + p.name() + "' of system '" + p.system().name() + "'";
}
}  // namespace

DiagramBuilder::DiagramBuilder(std::string name) : name_(std::move(name)) {}
DiagramBuilder::~DiagramBuilder() = default;

void DiagramBuilder::ThrowIfBuilt(const char* what) const {
  if (built_)
    throw Error(std::string(what) + ": the builder of diagram '" + name_ +
                "' was already used by Build(); a builder is single-use");
}

void DiagramBuilder::ThrowIfNotOwned(const System& system, const char* what) const {
  const auto it = by_name_.find(system.name());
  if (it != by_name_.end() && it->second == &system) return;
  throw Error(std::string(what) + ": system '" + system.name() + "' was not added to the builder of diagram '" +
              name_ + "'");
}

std::vector<std::string> DiagramBuilder::SystemNames() const {
  std::vector<std::string> names;
  for (const auto& s : systems_) names.push_back(s->name());
  return names;
}

void DiagramBuilder::AddSystemImpl(std::unique_ptr<System> system) {
  ThrowIfBuilt("AddSystem");
  if (!system) throw Error("AddSystem: null system added to diagram '" + name_ + "'");
  if (system->parent() != nullptr)
    throw Error("AddSystem: system '" + system->name() + "' already belongs to diagram '" +
                system->parent()->name() + "'");
  if (HasSystem(system->name()))
    throw Error("AddSystem: diagram '" + name_ + "' already has a system named '" + system->name() +
                "'; names must be unique (existing: " + QuoteList(SystemNames()) + ")");
  by_name_.emplace(system->name(), system.get());
  systems_.push_back(std::move(system));
}

bool DiagramBuilder::HasSystem(const std::string& name) const { return by_name_.count(name) != 0; }

System& DiagramBuilder::GetSystemByName(const std::string& name) const {
  const auto it = by_name_.find(name);
  if (it != by_name_.end()) return *it->second;
  throw Error("diagram '" + name_ + "' has no system named '" + name + "'; valid systems: " +
              QuoteList(SystemNames()));
}

namespace {
std::pair<std::string, std::string> SplitQualified(const std::string& qualified, const char* what) {
  const auto dot = qualified.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == qualified.size())
    throw Error(std::string(what) + ": '" + qualified + "' is not of the form \"system.port\"");
  return {qualified.substr(0, dot), qualified.substr(dot + 1)};
}
}  // namespace

const OutputPort& DiagramBuilder::GetOutputPortByName(const std::string& qualified) const {
  auto [sys, port] = SplitQualified(qualified, "Connect");
  return GetSystemByName(sys).get_output_port(port);
}

const InputPort& DiagramBuilder::GetInputPortByName(const std::string& qualified) const {
  auto [sys, port] = SplitQualified(qualified, "Connect");
  return GetSystemByName(sys).get_input_port(port);
}

const OutputPort* DiagramBuilder::GetConnectedSource(const InputPort& to) const {
  const auto it = source_of_.find(&to);
  return it == source_of_.end() ? nullptr : it->second;
}

void DiagramBuilder::Connect(const OutputPort& from, const InputPort& to) {
  ThrowIfBuilt("Connect");
  ThrowIfNotOwned(from.system(), "Connect");
  ThrowIfNotOwned(to.system(), "Connect");
  if (from.size() != to.size())
    throw Error("Connect: " + Describe(from) + " (size " + std::to_string(from.size()) + ") does not match " +
                Describe(to) + " (size " + std::to_string(to.size()) + ")");
  if (const OutputPort* prev = GetConnectedSource(to))
    throw Error("Connect: " + Describe(to) + " is already connected to " + Describe(*prev) +
                "; an input reads exactly one output (Disconnect it first)");
  if (const auto e = exported_input_of_.find(&to); e != exported_input_of_.end())
    throw Error("Connect: " + Describe(to) + " is already exported as diagram input '" +
                exported_inputs_[e->second].name + "'");
  connections_.push_back({&from, &to});
  source_of_[&to] = &from;
}

void DiagramBuilder::Connect(const std::string& from, const std::string& to) {
  ThrowIfBuilt("Connect");
  Connect(GetOutputPortByName(from), GetInputPortByName(to));
}

void DiagramBuilder::Disconnect(const OutputPort& from, const InputPort& to) {
  ThrowIfBuilt("Disconnect");
  auto it = std::find_if(connections_.begin(), connections_.end(),
                         [&](const Diagram::Connection& c) { return c.from == &from && c.to == &to; });
  if (it == connections_.end())
    throw Error("Disconnect: " + Describe(from) + " is not connected to " + Describe(to));
  connections_.erase(it);
  source_of_.erase(&to);
}

void DiagramBuilder::Disconnect(const std::string& from, const std::string& to) {
  ThrowIfBuilt("Disconnect");
  Disconnect(GetOutputPortByName(from), GetInputPortByName(to));
}

void DiagramBuilder::RemoveSystem(const System& system) {
  ThrowIfBuilt("RemoveSystem");
  ThrowIfNotOwned(system, "RemoveSystem");
  connections_.erase(std::remove_if(connections_.begin(), connections_.end(),
                                    [&](const Diagram::Connection& c) {
                                      return &c.from->system() == &system || &c.to->system() == &system;
                                    }),
                     connections_.end());
  for (auto& e : exported_inputs_)
    e.targets.erase(std::remove_if(e.targets.begin(), e.targets.end(),
                                   [&](const InputPort* t) { return &t->system() == &system; }),
                    e.targets.end());
  exported_inputs_.erase(std::remove_if(exported_inputs_.begin(), exported_inputs_.end(),
                                        [](const Diagram::ExportedInput& e) { return e.targets.empty(); }),
                         exported_inputs_.end());
  exported_outputs_.erase(std::remove_if(exported_outputs_.begin(), exported_outputs_.end(),
                                         [&](const Diagram::ExportedOutput& e) { return &e.source->system() == &system; }),
                          exported_outputs_.end());
  by_name_.erase(system.name());  // before the system is destroyed
  systems_.erase(std::find_if(systems_.begin(), systems_.end(), [&](const auto& s) { return s.get() == &system; }));
  RebuildPortIndexes();
}

void DiagramBuilder::RebuildPortIndexes() {
  source_of_.clear();
  for (const auto& c : connections_) source_of_[c.to] = c.from;
  exported_input_of_.clear();
  for (size_t k = 0; k < exported_inputs_.size(); ++k)
    for (const InputPort* t : exported_inputs_[k].targets) exported_input_of_[t] = static_cast<int>(k);
}

void DiagramBuilder::RemoveSystem(const std::string& name) { RemoveSystem(GetSystemByName(name)); }

InputPortIndex DiagramBuilder::ExportInput(const InputPort& input, std::string name) {
  ThrowIfBuilt("ExportInput");
  ThrowIfNotOwned(input.system(), "ExportInput");
  if (name.empty()) name = input.name();
  if (const OutputPort* prev = GetConnectedSource(input))
    throw Error("ExportInput: " + Describe(input) + " is already connected to " + Describe(*prev));
  if (const auto it = exported_input_of_.find(&input); it != exported_input_of_.end())
    throw Error("ExportInput: " + Describe(input) + " is already exported as '" + exported_inputs_[it->second].name +
                "'");
  for (size_t k = 0; k < exported_inputs_.size(); ++k) {
    auto& e = exported_inputs_[k];
    if (e.name == name) {
      if (e.targets.front()->size() != input.size())
        throw Error("ExportInput: diagram input '" + name + "' has size " + std::to_string(e.targets.front()->size()) +
                    ", but " + Describe(input) + " has size " + std::to_string(input.size()));
      e.targets.push_back(&input);
      exported_input_of_[&input] = static_cast<int>(k);
      return InputPortIndex(static_cast<int>(k));
    }
  }
  exported_input_of_[&input] = static_cast<int>(exported_inputs_.size());
  exported_inputs_.push_back({name, {&input}});
  return InputPortIndex(static_cast<int>(exported_inputs_.size()) - 1);
}

OutputPortIndex DiagramBuilder::ExportOutput(const OutputPort& output, std::string name) {
  ThrowIfBuilt("ExportOutput");
  ThrowIfNotOwned(output.system(), "ExportOutput");
  if (name.empty()) name = output.name();
  for (const auto& e : exported_outputs_)
    if (e.name == name)
      throw Error("ExportOutput: diagram '" + name_ + "' already exports an output named '" + name + "' (" +
                  Describe(*e.source) + ")");
  exported_outputs_.push_back({name, &output});
  return OutputPortIndex(static_cast<int>(exported_outputs_.size()) - 1);
}

std::unique_ptr<Diagram> DiagramBuilder::Build() {
  ThrowIfBuilt("Build");
  built_ = true;
  if (systems_.empty()) throw Error("Build: diagram '" + name_ + "' is empty; add systems before Build()");
  std::vector<std::string> unconnected;
  for (const auto& s : systems_)
    for (int i = 0; i < s->num_input_ports(); ++i) {
      const InputPort& port = s->get_input_port(InputPortIndex(i));
      if (GetConnectedSource(port) == nullptr && exported_input_of_.count(&port) == 0)
        unconnected.push_back(port.qualified_name());
    }
  if (!unconnected.empty())
    throw Error("Build: diagram '" + name_ + "' has " + std::to_string(unconnected.size()) +
                " unconnected input port(s): " + QuoteList(unconnected) +
                "; connect each one or export it with ExportInput");
  internal::DiagramAccess::Blueprint bp{std::move(systems_), std::move(connections_), std::move(exported_inputs_),
                                        std::move(exported_outputs_)};
  return internal::DiagramAccess::Make(name_, std::move(bp));
}

}  // namespace blockwork
