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

namespace internal {
class DiagramAccess;
}  // namespace internal

/// An immutable composition of systems, made by DiagramBuilder::Build.
class Diagram final : public System {
 public:
  /// A connection between two direct children.
  struct Connection {
    const OutputPort* from;  ///< the output port of one child
    const InputPort* to;     ///< the input port of another child that reads it
  };
  /// An exported input: one diagram input feeding one or more child inputs.
  struct ExportedInput {
    std::string name;                       ///< the diagram's input port name
    std::vector<const InputPort*> targets;  ///< the children's input ports it feeds
  };
  /// An exported output: a diagram output showing one child output.
  struct ExportedOutput {
    std::string name;          ///< the diagram's output port name
    const OutputPort* source;  ///< the child's output port it shows
  };

  ~Diagram() override;
  bool is_diagram() const override { return true; }
  std::unique_ptr<Context> CreateDefaultContext() const override;

  // ---- structure ----------------------------------------------------------
  /// Number of direct children.
  int num_subsystems() const { return static_cast<int>(children_.size()); }
  /// Direct child i, in the order they were added; a bad index throws.
  const System& subsystem(int i) const;
  /// A direct child by name; an unknown name throws, listing the valid ones.
  const System& GetSubsystemByName(const std::string& name) const;
  /// A system at any depth by its path relative to this diagram ("ctrl/observer").
  const System& GetSystemByPath(const std::string& path) const;
  /// The same, or nullptr when nothing is at `path` (a lookup that may fail,
  /// e.g. of a block an ablation removed).
  const System* FindSystemByPath(const std::string& path) const;
  /// Connections between direct children, in the order they were made.
  const std::vector<Connection>& connections() const { return connections_; }
  /// This diagram's inputs, in port order.
  const std::vector<ExportedInput>& exported_inputs() const { return exported_inputs_; }
  /// This diagram's outputs, in port order.
  const std::vector<ExportedOutput>& exported_outputs() const { return exported_outputs_; }

  /// Where the continuous state of `system` (a leaf or a sub-diagram at any
  /// depth inside this diagram) starts in the root context's
  /// continuous_state(); its entries are contiguous. Throws if `system` is
  /// not part of this diagram.
  int continuous_state_offset(const System& system) const;
  /// The same for the discrete state.
  int discrete_state_offset(const System& system) const;

 private:
  friend class internal::DiagramAccess;
  /// A port of a leaf, by flat leaf index and port index.
  struct FlatPort {
    int leaf;  // index into leaves(); -1 for "an exported input of this diagram"
    int port;
  };
  struct Blueprint {
    std::vector<std::unique_ptr<System>> systems;
    std::vector<Connection> connections;
    std::vector<ExportedInput> exported_inputs;
    std::vector<ExportedOutput> exported_outputs;
  };
  Diagram(std::string name, Blueprint blueprint);

  void DoCalcAllOutputs(const Context& context) const override;
  void DoCalcOutputsNotNeededByDerivatives(const Context& context) const override;
  void DoCalcOutputsNeededByWitnesses(const Context& context) const override;
  void DoCalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const override;
  void DoCalcAllTimeDerivatives(const Context& context, VectorRef derivatives) const override;

  void Flatten();
  void ComputeSchedule();
  /// Flat index of `leaf` in leaves(), or -1.
  int leaf_index(const System& leaf) const;
  /// Flat index of the first leaf of `system` (any depth), or throws naming `caller`.
  int first_leaf_of(const System& system, const char* caller) const;
  const FlatPort& flat_input_source(int leaf, int port) const {
    return input_sources_[leaf_input_offset_[leaf] + port];
  }

  std::vector<std::unique_ptr<System>> children_;
  std::vector<Connection> connections_;
  std::vector<ExportedInput> exported_inputs_;
  std::vector<ExportedOutput> exported_outputs_;

  std::vector<int> leaf_input_offset_;     // per leaf: start in input_sources_
  std::vector<FlatPort> input_sources_;    // per leaf input port
  std::vector<std::vector<FlatPort>> flat_exported_inputs_;
  std::vector<FlatPort> flat_exported_outputs_;
  std::vector<FlatPort> schedule_;         // computed output ports, in evaluation order
  std::vector<int> init_order_;            // leaves in initialization order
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
  std::map<const System*, int> first_leaf_;  // every system at any depth below this one
  int depth_{1};  // levels of diagrams: 1 for a diagram of leaves
};

}  // namespace blockwork
