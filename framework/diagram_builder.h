// DiagramBuilder: assembles systems into a Diagram. Single use.
//
//   DiagramBuilder b("loop");
//   auto* plant = b.AddSystem(std::make_unique<Integrator>(1, "plant"));
//   auto* ctrl  = b.AddSystem(std::make_unique<Gain>(-2.0, 1, "ctrl"));
//   b.Connect(plant->get_output_port(), ctrl->get_input_port());
//   b.Connect("ctrl.y", "plant.u");          // by "system.port" name
//   b.ExportOutput(plant->get_output_port(), "x");
//   std::unique_ptr<Diagram> d = b.Build();  // checks everything, then freezes
//
// Connect checks sizes and double connections at once; Build checks for
// unconnected inputs (all listed), algebraic loops (reported port by port)
// and an empty diagram.
//
// Ablations of a diagram that other code assembled: the builder lists what
// it holds (connections(), GetConnections(system), GetConnectedSource,
// GetConnectedTargets, exported_inputs(), exported_outputs(),
// GetExportedInputName) and undoes any step (Disconnect, RemoveSystem,
// UnexportInput, DisconnectExportedInput, UnexportOutput,
// RepointExportedOutput). An input is fed by exactly one thing: a
// connection or a diagram input; to feed it from elsewhere, undo that first.
//
// Errors throw blockwork::Error starting with the operation that failed and
// naming the builder's diagram, the systems and the ports involved:
//   "Disconnect: output port 'y' of system 'a' is not connected to input port 'u0' of system 'k'"
// After Build every method throws (the systems belong to the diagram then).
#pragma once

#include <blockwork/framework/diagram.h>
#include <blockwork/framework/system.h>

#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace blockwork {

/// Assembles systems into a Diagram; single use (see the file comment).
class DiagramBuilder {
 public:
  /// A builder of the diagram `name`.
  explicit DiagramBuilder(std::string name = "diagram");
  ~DiagramBuilder();
  DiagramBuilder(const DiagramBuilder&) = delete;
  DiagramBuilder& operator=(const DiagramBuilder&) = delete;

  /// The name the built diagram will have.
  const std::string& name() const { return name_; }

  // ---- adding and wiring ----------------------------------------------------
  /// Takes ownership; the name must be unique in this builder. Throws when
  /// the systems added (and not removed) would need more than
  /// limits::kMaxContextEntries numbers in a context or have more than
  /// limits::kMaxWitnesses witness functions: Build would refuse them, and
  /// a builder fed from a file stops at the first such system.
  template <class S>
  S* AddSystem(std::unique_ptr<S> system) {
    S* raw = system.get();
    AddSystemImpl(std::unique_ptr<System>(std::move(system)));
    return raw;
  }
  /// Constructs the system in place: AddSystem<Gain>(2.0, 1, "k").
  template <class S, class... Args>
  S* AddSystem(Args&&... args) {
    return AddSystem(std::make_unique<S>(std::forward<Args>(args)...));
  }

  /// `to` reads `from`. Both systems must be in this builder, the sizes
  /// equal, and `to` neither connected nor exported.
  void Connect(const OutputPort& from, const InputPort& to);
  /// By name: Connect("plant.q", "ctrl.q").
  void Connect(const std::string& from, const std::string& to);

  /// Exports an inner input as an input of the diagram. Exporting several
  /// inner inputs under one name makes one diagram input feed all of them
  /// (their sizes must agree). `input` must be neither connected nor exported.
  InputPortIndex ExportInput(const InputPort& input, std::string name = "");
  /// Exports an inner output as an output of the diagram; the name must be
  /// new (RepointExportedOutput changes the source of an existing one).
  OutputPortIndex ExportOutput(const OutputPort& output, std::string name = "");

  // ---- undoing (ablations) --------------------------------------------------
  /// Removes the connection from -> to; throws if there is none (and says
  /// so when `to` is fed by a diagram input instead).
  void Disconnect(const OutputPort& from, const InputPort& to);
  /// The same by name: Disconnect("plant.q", "ctrl.q").
  void Disconnect(const std::string& from, const std::string& to);
  /// Removes a system and every connection and export that touches it; a
  /// diagram input left without targets is removed too.
  void RemoveSystem(const System& system);
  /// The same by name.
  void RemoveSystem(const std::string& name);
  /// Removes the diagram input `name`; the inner inputs it fed become
  /// unconnected. The diagram inputs after it move up one index.
  void UnexportInput(const std::string& name);
  /// Stops diagram input `name` from feeding `target` (which becomes
  /// unconnected); the other inner inputs it feeds keep it. Removing its
  /// last target removes the diagram input (as UnexportInput).
  void DisconnectExportedInput(const std::string& name, const InputPort& target);
  /// The same with the target by name: DisconnectExportedInput("tau_j_meas", "jtc.tau_j").
  void DisconnectExportedInput(const std::string& name, const std::string& target);
  /// Removes the diagram output `name`. The diagram outputs after it move up one index.
  void UnexportOutput(const std::string& name);
  /// Makes the diagram output `name` show `output` instead of its current
  /// source, keeping its name and index. `output` must have the same size
  /// (to change the size, UnexportOutput and ExportOutput).
  void RepointExportedOutput(const std::string& name, const OutputPort& output);
  /// The same with the new source by "system.port" name.
  void RepointExportedOutput(const std::string& name, const std::string& output);

  // ---- what the builder holds so far ----------------------------------------
  // References and pointers returned here are valid until the next change
  // to the builder (a removed system's ports are gone with it).
  /// Whether a system of this name was added.
  bool HasSystem(const std::string& name) const;
  /// A system added to this builder, by name (unknown names list the valid ones).
  System& GetSystemByName(const std::string& name) const;
  /// The names of the systems, in the order they were added.
  std::vector<std::string> GetSystemNames() const;
  /// An output port by "system.port" name; unknown names list the valid ones.
  const OutputPort& GetOutputPortByName(const std::string& qualified) const;
  /// An input port by "system.port" name; unknown names list the valid ones.
  const InputPort& GetInputPortByName(const std::string& qualified) const;
  /// Every connection between the builder's systems, in the order made.
  const std::vector<Diagram::Connection>& connections() const;
  /// The connections that feed `system` or read from it, in the order made
  /// (`&c.to->system() == &system` for the ones into it).
  std::vector<Diagram::Connection> GetConnections(const System& system) const;
  /// The same by system name.
  std::vector<Diagram::Connection> GetConnections(const std::string& system) const;
  /// The output port connected to `to`, or nullptr (not connected, or fed by
  /// a diagram input: see GetExportedInputName).
  const OutputPort* GetConnectedSource(const InputPort& to) const;
  /// The same with `to` by "system.port" name.
  const OutputPort* GetConnectedSource(const std::string& to) const;
  /// The inputs connected to `from`, in the order made (not the diagram
  /// outputs showing it: see exported_outputs()).
  std::vector<const InputPort*> GetConnectedTargets(const OutputPort& from) const;
  /// The diagram inputs so far, in port order, each with the inner inputs it feeds.
  const std::vector<Diagram::ExportedInput>& exported_inputs() const;
  /// The diagram outputs so far, in port order, each with the inner output it shows.
  const std::vector<Diagram::ExportedOutput>& exported_outputs() const;
  /// The name of the diagram input that feeds `input`, or nullopt.
  std::optional<std::string> GetExportedInputName(const InputPort& input) const;

  /// Checks the whole diagram and makes it; the builder is spent afterwards.
  std::unique_ptr<Diagram> Build();

 private:
  void AddSystemImpl(std::unique_ptr<System> system);
  void ThrowIfBuilt(const char* what) const;
  void ThrowIfNotOwned(const System& system, const char* what) const;
  void ThrowIfNotOwned(const InputPort& port, const char* what) const;
  void ThrowIfNotOwned(const OutputPort& port, const char* what) const;
  [[noreturn]] void ThrowNotOwned(const void* p, const char* kind, const char* what) const;
  void SetLive(const System& system, bool live);  // the system and its ports, by address
  // Lookups whose errors start with `what`, the public operation.
  System& SystemByName(const std::string& name, const char* what) const;
  const OutputPort& OutputPortByName(const std::string& qualified, const char* what) const;
  const InputPort& InputPortByName(const std::string& qualified, const char* what) const;
  std::pair<std::string, std::string> SplitQualified(const std::string& qualified, const char* what) const;
  int FindExportedInput(const std::string& name, const char* what) const;   // index, or throws
  int FindExportedOutput(const std::string& name, const char* what) const;  // index, or throws
  void RemoveExportedInput(int k);
  void RebuildPortIndexes();  // after removing systems or exports

  std::string name_;
  bool built_{false};
  std::vector<std::unique_ptr<System>> systems_;
  std::vector<Diagram::Connection> connections_;
  std::vector<Diagram::ExportedInput> exported_inputs_;
  std::vector<Diagram::ExportedOutput> exported_outputs_;
  // Indexes that keep AddSystem, Connect and Build O(1) per call (a builder
  // of 100,000 blocks would be quadratic with linear searches). The edits
  // that remove systems or exports rebuild them; the listings scan.
  std::unordered_map<std::string, System*> by_name_;
  std::unordered_set<const void*> live_;  // the systems added and not removed, and their ports
  std::unordered_map<const void*, std::string> removed_;  // what was removed, by address: for messages
  std::unordered_map<const InputPort*, const OutputPort*> source_of_;
  std::unordered_map<const InputPort*, int> exported_input_of_;  // index in exported_inputs_
  // What the systems added (and not removed) hold, for the limits of
  // framework/limits.h: numbers of a context and witness functions.
  long long entries_{0};
  long long witnesses_{0};
};

}  // namespace blockwork
