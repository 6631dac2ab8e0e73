// Diagram: an immutable composition of systems, itself a System.
//
// Made only by DiagramBuilder::Build. At Build the nested structure is
// flattened: every leaf at any depth gets a flat index, every input port of
// every leaf knows the output port it reads, and a static schedule (output
// ports in dependency order, from a Boost.Graph topological sort of the
// port graph) is computed once. Evaluating the diagram runs that schedule.
#pragma once

#include <blockwork/framework/leaf_system.h>
#include <blockwork/framework/system.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace blockwork {

class Diagram final : public System {
 public:
  /// A port of a leaf, by flat leaf index and port index.
  struct FlatPort {
    int leaf;  // index into leaves(); -1 for "an exported input of this diagram"
    int port;
  };
  /// A connection between two direct children (for drawing and inspection).
  struct Connection {
    const OutputPort* from;
    const InputPort* to;
  };
  /// An exported input: one diagram input feeding one or more child inputs.
  struct ExportedInput {
    std::string name;
    std::vector<const InputPort*> targets;
  };
  struct ExportedOutput {
    std::string name;
    const OutputPort* source;
  };

  ~Diagram() override;
  bool is_diagram() const override { return true; }
  std::unique_ptr<Context> CreateDefaultContext() const override;

  // ---- structure ----------------------------------------------------------
  int num_subsystems() const { return static_cast<int>(children_.size()); }
  const System& subsystem(int i) const { return *children_.at(i); }
  /// A direct child by name; an unknown name throws, listing the valid ones.
  const System& GetSubsystemByName(const std::string& name) const;
  /// A system at any depth by its path relative to this diagram ("ctrl/observer").
  const System& GetSystemByPath(const std::string& path) const;
  const std::vector<Connection>& connections() const { return connections_; }
  const std::vector<ExportedInput>& exported_inputs() const { return exported_inputs_; }
  const std::vector<ExportedOutput>& exported_outputs() const { return exported_outputs_; }

  // ---- flat view (used by Context, Simulator, tools) ----------------------
  /// Flat index of `leaf` in leaves(), or -1.
  int leaf_index(const System& leaf) const;
  /// The output port that input `port` of leaf `leaf` reads; {-1, i} when it
  /// reads exported input i of this diagram.
  const FlatPort& flat_input_source(int leaf, int port) const {
    return input_sources_[leaf_input_offset_[leaf] + port];
  }
  const std::vector<FlatPort>& flat_exported_input_targets(InputPortIndex i) const {
    return flat_exported_inputs_.at(i);
  }
  const FlatPort& flat_exported_output_source(OutputPortIndex i) const {
    return flat_exported_outputs_.at(i);
  }
  /// Output ports of all leaves in evaluation order (all but state views,
  /// which nobody computes; cache entries are scheduled among them).
  const std::vector<FlatPort>& schedule() const { return schedule_; }
  /// Leaf indices in initialization order (a leaf after the leaves it reads
  /// directly, where the port graph allows).
  const std::vector<int>& initialization_order() const { return init_order_; }
  /// Offsets of each leaf's continuous state in the whole state vector.
  int continuous_state_offset(int leaf) const { return xc_offsets_[leaf]; }
  int discrete_state_offset(int leaf) const { return xd_offsets_[leaf]; }

 private:
  friend class DiagramBuilder;
  struct Blueprint {
    std::vector<std::unique_ptr<System>> systems;
    std::vector<Connection> connections;
    std::vector<ExportedInput> exported_inputs;
    std::vector<ExportedOutput> exported_outputs;
  };
  Diagram(std::string name, Blueprint blueprint);

  void DoEvalAllOutputs(const Context& context) const override;
  void DoEvalOutputsNotNeededByDerivatives(const Context& context) const override;
  void DoEvalOutputsNeededByWitnesses(const Context& context) const override;
  static void Run(const std::vector<Context::OutputStep>& plan);  // one evaluation plan of a context
  void DoCalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const override;
  void DoCalcAllTimeDerivatives(const Context& context, VectorRef derivatives) const override;

  void Flatten();
  void ComputeSchedule();

  std::vector<std::unique_ptr<System>> children_;
  std::vector<Connection> connections_;
  std::vector<ExportedInput> exported_inputs_;
  std::vector<ExportedOutput> exported_outputs_;

  std::vector<int> leaf_input_offset_;     // per leaf: start in input_sources_
  std::vector<FlatPort> input_sources_;    // per leaf input port
  std::vector<std::vector<FlatPort>> flat_exported_inputs_;
  std::vector<FlatPort> flat_exported_outputs_;
  std::vector<FlatPort> schedule_;
  std::vector<int> init_order_;
  std::vector<int> xc_offsets_, xd_offsets_;
  std::vector<int> stateful_leaves_;  // leaves with continuous state
  struct EvalNode {
    int leaf;
    int port;   // an output port, or -1
    int cache;  // a cache entry, or -1
    bool for_derivatives;  // some stateful leaf's input or cache entry depends on it
    bool for_witnesses;    // some witness guard reads it, directly or not
  };
  std::vector<EvalNode> evaluation_order_;  // schedule_ with the cache entries
  std::map<const System*, int> leaf_index_;
};

}  // namespace blockwork
