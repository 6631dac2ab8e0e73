#include <blockwork/framework/diagram_builder.h>

#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/limits.h>

#include <algorithm>

namespace blockwork {

using internal::ContextAccess;

namespace {
std::string Describe(const OutputPort& p) {
  return "output port '" + p.name() + "' of system '" + p.system().name() + "'";
}
std::string Describe(const InputPort& p) {
  return "input port '" + p.name() + "' of system '" + p.system().name() + "'";
}
template <class Exports>
std::vector<std::string> ExportNames(const Exports& exports) {
  std::vector<std::string> names;
  for (const auto& e : exports) names.push_back(e.name);
  return names;
}
}  // namespace

DiagramBuilder::DiagramBuilder(std::string name) : name_(std::move(name)) {
  CheckName(name_, "DiagramBuilder: the diagram");
}
DiagramBuilder::~DiagramBuilder() = default;

void DiagramBuilder::ThrowIfBuilt(const char* what) const {
  if (built_)
    throw Error(std::string(what) + ": the builder of diagram '" + name_ +
                "' was already used by Build(); a builder is single-use");
}

// Ownership is checked by address before anything is dereferenced: a
// system removed from this builder, and its ports, are freed memory (their
// names are kept from the removal).
void DiagramBuilder::ThrowNotOwned(const void* p, const char* kind, const char* what) const {
  const auto removed = removed_.find(p);
  if (removed != removed_.end())
    throw Error(std::string(what) + ": " + removed->second + " was removed from the builder of diagram '" + name_ +
                "'");
  const bool is_system = std::string(kind) == "system";
  throw Error(std::string(what) + ": the " + kind + (is_system ? " is not in" : " belongs to no system of") +
              " the builder of diagram '" + name_ + "' (" + (is_system ? "it was" : "its system was") +
              " added to another builder, or never added)");
}

void DiagramBuilder::ThrowIfNotOwned(const System& system, const char* what) const {
  if (live_.count(&system) == 0) ThrowNotOwned(&system, "system", what);
}

void DiagramBuilder::ThrowIfNotOwned(const InputPort& port, const char* what) const {
  if (live_.count(&port) == 0) ThrowNotOwned(&port, "input port", what);
}

void DiagramBuilder::ThrowIfNotOwned(const OutputPort& port, const char* what) const {
  if (live_.count(&port) == 0) ThrowNotOwned(&port, "output port", what);
}

void DiagramBuilder::SetLive(const System& system, bool live) {
  auto mark = [&](const void* p, std::string description) {
    if (live) {
      live_.insert(p);
      removed_.erase(p);  // the address may be reused by a new system
    } else {
      live_.erase(p);
      removed_[p] = std::move(description);
    }
  };
  const std::string of = "of system '" + system.name() + "'";
  mark(&system, "system '" + system.name() + "'");
  for (int i = 0; i < system.num_input_ports(); ++i) {
    const InputPort& port = system.get_input_port(InputPortIndex(i));
    mark(&port, "input port '" + port.name() + "' " + of);
  }
  for (int j = 0; j < system.num_output_ports(); ++j) {
    const OutputPort& port = system.get_output_port(OutputPortIndex(j));
    mark(&port, "output port '" + port.name() + "' " + of);
  }
}

std::vector<std::string> DiagramBuilder::GetSystemNames() const {
  ThrowIfBuilt("GetSystemNames");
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
  if (by_name_.count(system->name()) != 0)
    throw Error("AddSystem: diagram '" + name_ + "' already has a system named '" + system->name() +
                "'; names must be unique (existing: " + QuoteList(GetSystemNames()) + ")");
  // Build's size limits, checked as the systems come in: a builder fed from
  // a file stops at the first system past a limit instead of making the rest.
  const long long entries = entries_ + ContextAccess::Entries(system->leaves());
  const long long witnesses = witnesses_ + ContextAccess::Witnesses(system->leaves());
  if (entries > limits::kMaxContextEntries)
    throw Error("AddSystem: diagram '" + name_ + "' with system '" + system->name() + "' would need " +
                std::to_string(entries) + " numbers in a context, more than the limit of " +
                std::to_string(limits::kMaxContextEntries) + " (limits::kMaxContextEntries)");
  if (witnesses > limits::kMaxWitnesses)
    throw Error("AddSystem: diagram '" + name_ + "' with system '" + system->name() + "' would have " +
                std::to_string(witnesses) + " witness functions, more than the limit of " +
                std::to_string(limits::kMaxWitnesses) + " (limits::kMaxWitnesses)");
  entries_ = entries;
  witnesses_ = witnesses;
  by_name_.emplace(system->name(), system.get());
  SetLive(*system, true);
  systems_.push_back(std::move(system));
}

bool DiagramBuilder::HasSystem(const std::string& name) const {
  ThrowIfBuilt("HasSystem");
  return by_name_.count(name) != 0;
}

System& DiagramBuilder::SystemByName(const std::string& name, const char* what) const {
  ThrowIfBuilt(what);
  const auto it = by_name_.find(name);
  if (it != by_name_.end()) return *it->second;
  throw Error(std::string(what) + ": diagram '" + name_ + "' has no system named '" + name +
              "'; valid systems: " + QuoteList(GetSystemNames()));
}

System& DiagramBuilder::GetSystemByName(const std::string& name) const {
  return SystemByName(name, "GetSystemByName");
}

std::pair<std::string, std::string> DiagramBuilder::SplitQualified(const std::string& qualified,
                                                                   const char* what) const {
  const auto dot = qualified.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == qualified.size()) {
    std::string hint;
    const auto is = [&](const auto& exports) {
      return std::any_of(exports.begin(), exports.end(), [&](const auto& e) { return e.name == qualified; });
    };
    if (is(exported_inputs_))
      hint = "; '" + qualified + "' is an input that diagram '" + name_ +
             "' exports (DisconnectExportedInput or UnexportInput edit it)";
    else if (is(exported_outputs_))
      hint = "; '" + qualified + "' is an output that diagram '" + name_ +
             "' exports (RepointExportedOutput or UnexportOutput edit it)";
    throw Error(std::string(what) + ": '" + qualified + "' is not of the form \"system.port\"" + hint);
  }
  return {qualified.substr(0, dot), qualified.substr(dot + 1)};
}

const OutputPort& DiagramBuilder::OutputPortByName(const std::string& qualified, const char* what) const {
  ThrowIfBuilt(what);
  auto [sys, port] = SplitQualified(qualified, what);
  const System& s = SystemByName(sys, what);
  if (!s.HasOutputPort(port)) {
    std::vector<std::string> valid;
    for (int i = 0; i < s.num_output_ports(); ++i) valid.push_back(s.get_output_port(OutputPortIndex(i)).name());
    throw Error(std::string(what) + ": system '" + sys + "' of diagram '" + name_ + "' has no output port '" +
                port + "'; valid output ports: " + QuoteList(valid));
  }
  return s.get_output_port(port);
}

const InputPort& DiagramBuilder::InputPortByName(const std::string& qualified, const char* what) const {
  ThrowIfBuilt(what);
  auto [sys, port] = SplitQualified(qualified, what);
  const System& s = SystemByName(sys, what);
  if (!s.HasInputPort(port)) {
    std::vector<std::string> valid;
    for (int i = 0; i < s.num_input_ports(); ++i) valid.push_back(s.get_input_port(InputPortIndex(i)).name());
    throw Error(std::string(what) + ": system '" + sys + "' of diagram '" + name_ + "' has no input port '" +
                port + "'; valid input ports: " + QuoteList(valid));
  }
  return s.get_input_port(port);
}

const OutputPort& DiagramBuilder::GetOutputPortByName(const std::string& qualified) const {
  return OutputPortByName(qualified, "GetOutputPortByName");
}

const InputPort& DiagramBuilder::GetInputPortByName(const std::string& qualified) const {
  return InputPortByName(qualified, "GetInputPortByName");
}

// ---- wiring -----------------------------------------------------------------------

void DiagramBuilder::Connect(const OutputPort& from, const InputPort& to) {
  ThrowIfBuilt("Connect");
  ThrowIfNotOwned(from, "Connect");
  ThrowIfNotOwned(to, "Connect");
  if (from.size() != to.size())
    throw Error("Connect: " + Describe(from) + " (size " + std::to_string(from.size()) + ") does not match " +
                Describe(to) + " (size " + std::to_string(to.size()) + ")");
  if (const auto it = source_of_.find(&to); it != source_of_.end())
    throw Error("Connect: " + Describe(to) + " is already connected to " + Describe(*it->second) +
                "; an input reads exactly one output (Disconnect it first)");
  if (const auto e = exported_input_of_.find(&to); e != exported_input_of_.end())
    throw Error("Connect: " + Describe(to) + " is already exported as diagram input '" +
                exported_inputs_[e->second].name + "' of diagram '" + name_ +
                "' (DisconnectExportedInput it first)");
  connections_.push_back({&from, &to});
  source_of_[&to] = &from;
}

void DiagramBuilder::Connect(const std::string& from, const std::string& to) {
  Connect(OutputPortByName(from, "Connect"), InputPortByName(to, "Connect"));
}

InputPortIndex DiagramBuilder::ExportInput(const InputPort& input, std::string name) {
  ThrowIfBuilt("ExportInput");
  ThrowIfNotOwned(input, "ExportInput");
  if (name.empty()) name = input.name();
  CheckName(name, "ExportInput: diagram '" + name_ + "': the input");
  if (const auto it = source_of_.find(&input); it != source_of_.end())
    throw Error("ExportInput: " + Describe(input) + " is already connected to " + Describe(*it->second) +
                " (Disconnect it first)");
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
  ThrowIfNotOwned(output, "ExportOutput");
  if (name.empty()) name = output.name();
  CheckName(name, "ExportOutput: diagram '" + name_ + "': the output");
  for (const auto& e : exported_outputs_)
    if (e.name == name)
      throw Error("ExportOutput: diagram '" + name_ + "' already exports an output named '" + name + "' (" +
                  Describe(*e.source) + "); RepointExportedOutput changes its source");
  exported_outputs_.push_back({name, &output});
  return OutputPortIndex(static_cast<int>(exported_outputs_.size()) - 1);
}

// ---- undoing ----------------------------------------------------------------------

void DiagramBuilder::Disconnect(const OutputPort& from, const InputPort& to) {
  ThrowIfBuilt("Disconnect");
  ThrowIfNotOwned(from, "Disconnect");
  ThrowIfNotOwned(to, "Disconnect");
  auto it = std::find_if(connections_.begin(), connections_.end(),
                         [&](const Diagram::Connection& c) { return c.from == &from && c.to == &to; });
  if (it == connections_.end()) {
    std::string now;
    if (const auto s = source_of_.find(&to); s != source_of_.end())
      now = "; it reads " + Describe(*s->second);
    else if (const auto e = exported_input_of_.find(&to); e != exported_input_of_.end())
      now = "; it is fed by diagram input '" + exported_inputs_[e->second].name + "' of diagram '" + name_ +
            "' (DisconnectExportedInput removes that)";
    throw Error("Disconnect: " + Describe(from) + " is not connected to " + Describe(to) + now);
  }
  connections_.erase(it);
  source_of_.erase(&to);
}

void DiagramBuilder::Disconnect(const std::string& from, const std::string& to) {
  Disconnect(OutputPortByName(from, "Disconnect"), InputPortByName(to, "Disconnect"));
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
  entries_ -= ContextAccess::Entries(system.leaves());
  witnesses_ -= ContextAccess::Witnesses(system.leaves());
  by_name_.erase(system.name());  // before the system is destroyed
  SetLive(system, false);
  systems_.erase(std::find_if(systems_.begin(), systems_.end(), [&](const auto& s) { return s.get() == &system; }));
  RebuildPortIndexes();
}

void DiagramBuilder::RemoveSystem(const std::string& name) { RemoveSystem(SystemByName(name, "RemoveSystem")); }

void DiagramBuilder::RebuildPortIndexes() {
  source_of_.clear();
  for (const auto& c : connections_) source_of_[c.to] = c.from;
  exported_input_of_.clear();
  for (size_t k = 0; k < exported_inputs_.size(); ++k)
    for (const InputPort* t : exported_inputs_[k].targets) exported_input_of_[t] = static_cast<int>(k);
}

int DiagramBuilder::FindExportedInput(const std::string& name, const char* what) const {
  ThrowIfBuilt(what);
  for (size_t k = 0; k < exported_inputs_.size(); ++k)
    if (exported_inputs_[k].name == name) return static_cast<int>(k);
  throw Error(std::string(what) + ": diagram '" + name_ + "' exports no input named '" + name +
              "'; exported inputs: " + QuoteList(ExportNames(exported_inputs_)));
}

int DiagramBuilder::FindExportedOutput(const std::string& name, const char* what) const {
  ThrowIfBuilt(what);
  for (size_t k = 0; k < exported_outputs_.size(); ++k)
    if (exported_outputs_[k].name == name) return static_cast<int>(k);
  throw Error(std::string(what) + ": diagram '" + name_ + "' exports no output named '" + name +
              "'; exported outputs: " + QuoteList(ExportNames(exported_outputs_)));
}

void DiagramBuilder::RemoveExportedInput(int k) {
  exported_inputs_.erase(exported_inputs_.begin() + k);
  RebuildPortIndexes();  // the indexes of the later diagram inputs change
}

void DiagramBuilder::UnexportInput(const std::string& name) {
  RemoveExportedInput(FindExportedInput(name, "UnexportInput"));
}

void DiagramBuilder::DisconnectExportedInput(const std::string& name, const InputPort& target) {
  const char* what = "DisconnectExportedInput";
  const int k = FindExportedInput(name, what);
  ThrowIfNotOwned(target, what);
  auto& targets = exported_inputs_[k].targets;
  const auto it = std::find(targets.begin(), targets.end(), &target);
  if (it == targets.end()) {
    std::vector<std::string> fed;
    for (const InputPort* t : targets) fed.push_back(t->qualified_name());
    throw Error(std::string(what) + ": diagram input '" + name + "' of diagram '" + name_ + "' does not feed " +
                Describe(target) + "; it feeds " + QuoteList(fed));
  }
  targets.erase(it);
  exported_input_of_.erase(&target);
  if (targets.empty()) RemoveExportedInput(k);
}

void DiagramBuilder::DisconnectExportedInput(const std::string& name, const std::string& target) {
  DisconnectExportedInput(name, InputPortByName(target, "DisconnectExportedInput"));
}

void DiagramBuilder::UnexportOutput(const std::string& name) {
  exported_outputs_.erase(exported_outputs_.begin() + FindExportedOutput(name, "UnexportOutput"));
}

void DiagramBuilder::RepointExportedOutput(const std::string& name, const OutputPort& output) {
  const char* what = "RepointExportedOutput";
  const int k = FindExportedOutput(name, what);
  ThrowIfNotOwned(output, what);
  Diagram::ExportedOutput& e = exported_outputs_[k];
  if (e.source->size() != output.size())
    throw Error(std::string(what) + ": diagram output '" + name + "' of diagram '" + name_ + "' has size " +
                std::to_string(e.source->size()) + " (" + Describe(*e.source) + "), but " + Describe(output) +
                " has size " + std::to_string(output.size()) + "; UnexportOutput and ExportOutput change its size");
  e.source = &output;
}

void DiagramBuilder::RepointExportedOutput(const std::string& name, const std::string& output) {
  RepointExportedOutput(name, OutputPortByName(output, "RepointExportedOutput"));
}

// ---- listings ---------------------------------------------------------------------

const std::vector<Diagram::Connection>& DiagramBuilder::connections() const {
  ThrowIfBuilt("connections");
  return connections_;
}

std::vector<Diagram::Connection> DiagramBuilder::GetConnections(const System& system) const {
  ThrowIfBuilt("GetConnections");
  ThrowIfNotOwned(system, "GetConnections");
  std::vector<Diagram::Connection> out;
  for (const auto& c : connections_)
    if (&c.from->system() == &system || &c.to->system() == &system) out.push_back(c);
  return out;
}

std::vector<Diagram::Connection> DiagramBuilder::GetConnections(const std::string& system) const {
  return GetConnections(SystemByName(system, "GetConnections"));
}

const OutputPort* DiagramBuilder::GetConnectedSource(const InputPort& to) const {
  ThrowIfBuilt("GetConnectedSource");
  ThrowIfNotOwned(to, "GetConnectedSource");
  const auto it = source_of_.find(&to);
  return it == source_of_.end() ? nullptr : it->second;
}

const OutputPort* DiagramBuilder::GetConnectedSource(const std::string& to) const {
  return GetConnectedSource(InputPortByName(to, "GetConnectedSource"));
}

std::vector<const InputPort*> DiagramBuilder::GetConnectedTargets(const OutputPort& from) const {
  ThrowIfBuilt("GetConnectedTargets");
  ThrowIfNotOwned(from, "GetConnectedTargets");
  std::vector<const InputPort*> out;
  for (const auto& c : connections_)
    if (c.from == &from) out.push_back(c.to);
  return out;
}

const std::vector<Diagram::ExportedInput>& DiagramBuilder::exported_inputs() const {
  ThrowIfBuilt("exported_inputs");
  return exported_inputs_;
}

const std::vector<Diagram::ExportedOutput>& DiagramBuilder::exported_outputs() const {
  ThrowIfBuilt("exported_outputs");
  return exported_outputs_;
}

std::optional<std::string> DiagramBuilder::GetExportedInputName(const InputPort& input) const {
  ThrowIfBuilt("GetExportedInputName");
  ThrowIfNotOwned(input, "GetExportedInputName");
  const auto it = exported_input_of_.find(&input);
  if (it == exported_input_of_.end()) return std::nullopt;
  return exported_inputs_[it->second].name;
}

// ---- build ------------------------------------------------------------------------

std::unique_ptr<Diagram> DiagramBuilder::Build() {
  ThrowIfBuilt("Build");
  built_ = true;
  if (systems_.empty()) throw Error("Build: diagram '" + name_ + "' is empty; add systems before Build()");
  std::vector<std::string> unconnected;
  for (const auto& s : systems_)
    for (int i = 0; i < s->num_input_ports(); ++i) {
      const InputPort& port = s->get_input_port(InputPortIndex(i));
      if (source_of_.count(&port) == 0 && exported_input_of_.count(&port) == 0)
        unconnected.push_back(port.qualified_name());
    }
  if (!unconnected.empty())
    throw Error("Build: diagram '" + name_ + "' has " + std::to_string(unconnected.size()) +
                " unconnected input port(s): " + QuoteList(unconnected) +
                "; connect each one or export it with ExportInput");
  // The systems go to the diagram: nothing here may point at them any more.
  by_name_.clear();
  source_of_.clear();
  exported_input_of_.clear();
  internal::DiagramAccess::Blueprint bp{std::move(systems_), std::move(connections_), std::move(exported_inputs_),
                                        std::move(exported_outputs_)};
  return internal::DiagramAccess::Make(name_, std::move(bp));
}

}  // namespace blockwork
