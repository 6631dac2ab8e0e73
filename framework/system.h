// System: the common interface of leaf blocks and diagrams.
//
// A System has a name, named fixed-size vector input and output ports, and
// (through its leaves) continuous state, discrete state, parameters and
// events. A Diagram is a System, so diagrams nest. Every System evaluates
// through a Context that it created (CreateDefaultContext); the Context holds
// everything that changes, the System nothing.
//
// Verbs: `Calc...` computes into storage the caller passes; `Eval...`
// computes and returns a reference to the value inside the context. Both
// compute from the context's current time, state, parameters and fixed
// inputs (there is no cache to go stale).
#pragma once

#include <blockwork/framework/types.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace blockwork {

class Context;
class LeafSystem;
class System;
namespace internal {
class PortAccess;
class SystemAccess;
}  // namespace internal

/// Signature of an output port's computation: write the value into `out`
/// (already sized to the port size).
using OutputCalc = std::function<void(const Context&, VectorRef out)>;

/// An input port: a named slot of fixed size on a system.
class InputPort {
 public:
  /// The system the port belongs to.
  const System& system() const { return *system_; }
  /// Its index among the system's input ports.
  InputPortIndex index() const { return index_; }
  /// Its name, unique among the system's input ports.
  const std::string& name() const { return name_; }
  /// Number of entries of the vector it carries.
  int size() const { return size_; }
  /// "system.port", the name used in error messages and by Connect.
  std::string qualified_name() const;
  /// The value this port sees in `context`, a context of the port's system
  /// (its own root context, or its subsystem context inside a diagram's):
  /// upstream outputs are computed first. A view into the context, valid
  /// until the context is changed or destroyed. Throws if `context` belongs
  /// to another system, or the port is neither connected nor fixed.
  ConstVectorMap Eval(const Context& context) const;

 private:
  friend class internal::PortAccess;
  InputPort(const System* system, InputPortIndex index, std::string name, int size)
      : system_(system), index_(index), name_(std::move(name)), size_(size) {}
  const System* system_;
  InputPortIndex index_;
  std::string name_;
  int size_;
};

/// An output port: a named vector of fixed size, with the set of input ports
/// of the same system that it reads directly (its feedthrough).
class OutputPort {
 public:
  /// The system the port belongs to.
  const System& system() const { return *system_; }
  /// Its index among the system's output ports.
  OutputPortIndex index() const { return index_; }
  /// Its name, unique among the system's output ports.
  const std::string& name() const { return name_; }
  /// Number of entries of the vector it carries.
  int size() const { return size_; }
  /// "system.port", the name used in error messages and by Connect.
  std::string qualified_name() const;
  /// Input ports of the same system that this output reads directly, in the
  /// same evaluation (declared with the port; "all" expanded, ascending).
  const std::vector<InputPortIndex>& feedthrough() const { return feedthrough_; }
  /// Whether `input` is in feedthrough().
  bool HasDirectFeedthrough(InputPortIndex input) const;
  /// Computes this port in `context`, a context of the port's system (its
  /// own root context, or its subsystem context inside a diagram's), and
  /// returns a view of the value inside the context, valid until the context
  /// is changed or destroyed. Throws if `context` belongs to another system.
  ConstVectorMap Eval(const Context& context) const;

 private:
  friend class internal::PortAccess;
  enum class View { kNone, kState, kCache, kParameter };
  OutputPort(const System* system, OutputPortIndex index, std::string name, int size,
             std::vector<InputPortIndex> feedthrough, OutputCalc calc)
      : system_(system), index_(index), name_(std::move(name)), size_(size),
        feedthrough_(std::move(feedthrough)), calc_(std::move(calc)) {}
  const System* system_;
  OutputPortIndex index_;
  std::string name_;
  int size_;
  std::vector<InputPortIndex> feedthrough_;
  OutputCalc calc_;  // leaf ports only; for views, a copy into a caller's vector
  void (LeafSystem::*member_calc_)(const Context&, VectorRef) const {nullptr};  // fast path of calc_
  std::vector<CacheIndex> caches_;  // cache entries the port reads, with theirs, ascending
  View view_{View::kNone};
  int view_index_{-1};                 // state offset, cache entry or parameter index
  std::ptrdiff_t cache_view_offset_{0};  // bytes into the cache entry's value
};

/// The common interface of leaf blocks and diagrams (see the file comment).
class System {
 public:
  virtual ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  // ---- cheap accessors -------------------------------------------------
  /// The system's own name (unique among its siblings in a diagram).
  const std::string& name() const { return name_; }
  /// The name with the names of the enclosing diagrams, "outer/inner/leaf".
  std::string path_name() const;
  /// The diagram this system is part of, or nullptr.
  const System* parent() const { return parent_; }
  /// Number of input ports.
  int num_input_ports() const { return static_cast<int>(inputs_.size()); }
  /// Number of output ports.
  int num_output_ports() const { return static_cast<int>(outputs_.size()); }
  /// The input port with this index; a bad index throws.
  const InputPort& get_input_port(InputPortIndex index) const;
  /// The output port with this index; a bad index throws.
  const OutputPort& get_output_port(OutputPortIndex index) const;
  /// Lookup by name; an unknown name throws, listing the valid ones.
  const InputPort& get_input_port(const std::string& name) const;
  /// Lookup by name; an unknown name throws, listing the valid ones.
  const OutputPort& get_output_port(const std::string& name) const;
  /// Whether an input port of this name exists.
  bool HasInputPort(const std::string& name) const;
  /// Whether an output port of this name exists.
  bool HasOutputPort(const std::string& name) const;
  /// The only input port (throws if there is not exactly one).
  const InputPort& get_input_port() const;
  /// The only output port (throws if there is not exactly one).
  const OutputPort& get_output_port() const;

  /// Size of the whole continuous state (all leaves, for a diagram).
  int num_continuous_states() const { return num_continuous_states_; }
  /// Size of the whole discrete state (all leaves, for a diagram).
  int num_discrete_states() const { return num_discrete_states_; }
  /// True for a Diagram, false for a LeafSystem.
  virtual bool is_diagram() const = 0;

  /// The leaf systems at any depth, in storage order ({this} for a leaf):
  /// the order of their segments in the context's state vectors.
  const std::vector<const LeafSystem*>& leaves() const { return leaves_; }

  // ---- work --------------------------------------------------------------
  /// A context with default state and parameters, and no fixed inputs.
  virtual std::unique_ptr<Context> CreateDefaultContext() const = 0;

  /// Output port `index` computed in `context` into `out` (sized to the
  /// port). `context` is this system's root context or, for a leaf in a
  /// diagram, its subsystem context (upstream outputs are computed first).
  void CalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const;

  /// Time derivatives of this system's continuous state, into `derivatives`
  /// (size num_continuous_states()), in `context` as for CalcOutput.
  void CalcTimeDerivatives(const Context& context, VectorRef derivatives) const;

 protected:
  /// Throws if `name` breaks the one name rule of systems, ports and exports
  /// (CheckName in framework/limits.h; docs/framework.md "Names").
  explicit System(std::string name);

  /// Throws a clear error if `context` was not created by this system (for a
  /// leaf: its own context, or its subsystem context inside a diagram's).
  void ValidateContext(const Context& context, const char* caller) const;

 private:
  friend class internal::SystemAccess;
  InputPortIndex AddInputPort(std::string name, int size);
  OutputPortIndex AddOutputPort(std::string name, int size, std::vector<InputPortIndex> feedthrough,
                                OutputCalc calc);

  // Evaluation on a root context of this system (the simulator's hooks).
  virtual void DoCalcAllOutputs(const Context& context) const = 0;
  virtual void DoCalcOutputsNotNeededByDerivatives(const Context& context) const = 0;
  virtual void DoCalcOutputsNeededByWitnesses(const Context& context) const = 0;
  virtual void DoCalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const = 0;
  virtual void DoCalcAllTimeDerivatives(const Context& context, VectorRef derivatives) const = 0;

  std::string name_;
  const System* parent_{nullptr};
  std::vector<std::unique_ptr<InputPort>> inputs_;
  std::vector<std::unique_ptr<OutputPort>> outputs_;
  int num_continuous_states_{0};
  int num_discrete_states_{0};
  std::vector<const LeafSystem*> leaves_;
};

/// Joins names for messages: "'a', 'b', 'c'" ("(none)" for no names); after
/// `max_items` of them, "... and N more".
std::string QuoteList(const std::vector<std::string>& names, std::size_t max_items = 20);

}  // namespace blockwork
