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
// and an empty diagram. Disconnect and RemoveSystem support ablations.
#pragma once

#include <blockwork/framework/diagram.h>
#include <blockwork/framework/system.h>

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace blockwork {

class DiagramBuilder {
 public:
  explicit DiagramBuilder(std::string name = "diagram");
  ~DiagramBuilder();
  DiagramBuilder(const DiagramBuilder&) = delete;
  DiagramBuilder& operator=(const DiagramBuilder&) = delete;

  /// Takes ownership; the name must be unique in this builder.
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

  void Connect(const OutputPort& from, const InputPort& to);
  /// By name: Connect("plant.q", "ctrl.q").
  void Connect(const std::string& from, const std::string& to);
  /// Removes a connection made before (throws if there is none).
  void Disconnect(const OutputPort& from, const InputPort& to);
  void Disconnect(const std::string& from, const std::string& to);
  /// Removes a system and every connection and export that touches it.
  void RemoveSystem(const System& system);
  void RemoveSystem(const std::string& name);

  /// Exports an inner input as an input of the diagram. Exporting several
  /// inner inputs under one name makes one diagram input feed all of them.
  InputPortIndex ExportInput(const InputPort& input, std::string name = "");
  OutputPortIndex ExportOutput(const OutputPort& output, std::string name = "");

  /// A system added to this builder, by name (unknown names list the valid ones).
  System& GetSystemByName(const std::string& name) const;
  const OutputPort& GetOutputPortByName(const std::string& qualified) const;
  const InputPort& GetInputPortByName(const std::string& qualified) const;
  bool HasSystem(const std::string& name) const;
  /// The output port connected to `to`, or nullptr.
  const OutputPort* GetConnectedSource(const InputPort& to) const;

  std::unique_ptr<Diagram> Build();

 private:
  void AddSystemImpl(std::unique_ptr<System> system);
  void ThrowIfBuilt(const char* what) const;
  void ThrowIfNotOwned(const System& system, const char* what) const;
  std::vector<std::string> SystemNames() const;
  void RebuildPortIndexes();  // after RemoveSystem

  std::string name_;
  bool built_{false};
  std::vector<std::unique_ptr<System>> systems_;
  std::vector<Diagram::Connection> connections_;
  std::vector<Diagram::ExportedInput> exported_inputs_;
  std::vector<Diagram::ExportedOutput> exported_outputs_;
  // Indexes that keep AddSystem, Connect and Build O(1) per call (a builder
  // of 100,000 blocks would be quadratic with linear searches).
  std::unordered_map<std::string, System*> by_name_;
  std::unordered_map<const InputPort*, const OutputPort*> source_of_;
  std::unordered_map<const InputPort*, int> exported_input_of_;  // index in exported_inputs_
};

}  // namespace blockwork
