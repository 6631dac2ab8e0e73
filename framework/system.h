// System: the common interface of leaf blocks and diagrams.
//
// A System has a name, named fixed-size vector input and output ports, and
// (through its leaves) continuous state, discrete state, parameters and
// events. A Diagram is a System, so diagrams nest. Every System evaluates
// through a Context that it created (CreateDefaultContext); the Context holds
// everything that changes, the System nothing.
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

/// Signature of an output port's computation: write the value into `out`
/// (already sized to the port size).
using OutputCalc = std::function<void(const Context&, VectorRef out)>;
/// The same computation as a const member function of a leaf. Ports declared
/// from a member function are called through this pointer directly (one
/// indirect call, no std::function) in the diagram's evaluation loop.
using MemberOutputCalc = void (LeafSystem::*)(const Context&, VectorRef out) const;

/// An input port: a named slot of fixed size on a system.
class InputPort {
 public:
  const System& system() const { return *system_; }
  InputPortIndex index() const { return index_; }
  const std::string& name() const { return name_; }
  int size() const { return size_; }
  /// "system.port", the name used in error messages and by Connect.
  std::string qualified_name() const;
  /// Convenience for tests: the value this port sees in `context` (the
  /// context of the port's own system). Allocates; not for hot loops.
  Vector Eval(const Context& context) const;

 private:
  friend class System;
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
  const System& system() const { return *system_; }
  OutputPortIndex index() const { return index_; }
  const std::string& name() const { return name_; }
  int size() const { return size_; }
  std::string qualified_name() const;
  /// Input ports that this output reads directly (resolved: "all" expanded).
  const std::vector<InputPortIndex>& feedthrough() const { return feedthrough_; }
  bool HasDirectFeedthrough(InputPortIndex input) const;
  /// Convenience for tests: evaluates this port in `context`. Allocates.
  Vector Eval(const Context& context) const;
  /// A leaf port that is a view of its leaf's continuous state (declared with
  /// DeclareStateOutputPort): it has no computation; its buffer is the state.
  bool is_state_view() const { return state_offset_ >= 0; }
  int state_offset() const { return state_offset_; }
  /// A leaf port that shows a member of one of its leaf's cache entries
  /// (declared with DeclareCacheOutputPort): its buffer is that member.
  bool is_cache_view() const { return cache_view_ >= 0; }
  CacheIndex cache_view() const { return CacheIndex(cache_view_); }
  std::ptrdiff_t cache_view_offset() const { return cache_view_offset_; }  // bytes into the value
  /// A leaf port that shows one of its leaf's numeric parameters (declared
  /// with DeclareParameterOutputPort): its buffer is the parameter.
  bool is_parameter_view() const { return parameter_view_ >= 0; }
  ParameterIndex parameter_view() const { return ParameterIndex(parameter_view_); }
  /// Any kind of view: nothing computes or copies it.
  bool is_view() const { return is_state_view() || is_cache_view() || is_parameter_view(); }
  /// Cache entries of the leaf that this port reads (with their own
  /// prerequisites, in declaration order).
  const std::vector<CacheIndex>& cache_prerequisites() const { return caches_; }

 private:
  friend class System;
  friend class LeafSystem;
  friend class Diagram;
  OutputPort(const System* system, OutputPortIndex index, std::string name, int size,
             std::vector<InputPortIndex> feedthrough, OutputCalc calc)
      : system_(system), index_(index), name_(std::move(name)), size_(size),
        feedthrough_(std::move(feedthrough)), calc_(std::move(calc)) {}
  const System* system_;
  OutputPortIndex index_;
  std::string name_;
  int size_;
  std::vector<InputPortIndex> feedthrough_;
  OutputCalc calc_;  // set for leaf ports only
  MemberOutputCalc member_calc_{nullptr};  // fast path of calc_, when declared from a member
  std::vector<CacheIndex> caches_;
  int state_offset_{-1};  // >= 0: view of the continuous state from this index
  int cache_view_{-1};    // >= 0: view of a member of this cache entry
  int parameter_view_{-1};  // >= 0: view of this numeric parameter
  std::ptrdiff_t cache_view_offset_{0};
};

class System {
 public:
  virtual ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  // ---- cheap accessors -------------------------------------------------
  const std::string& name() const { return name_; }
  /// The name with the names of the enclosing diagrams, "outer/inner/leaf".
  std::string path_name() const;
  const System* parent() const { return parent_; }
  int num_input_ports() const { return static_cast<int>(inputs_.size()); }
  int num_output_ports() const { return static_cast<int>(outputs_.size()); }
  const InputPort& get_input_port(InputPortIndex index) const;
  const OutputPort& get_output_port(OutputPortIndex index) const;
  /// Lookup by name; an unknown name throws, listing the valid ones.
  const InputPort& get_input_port(const std::string& name) const;
  const OutputPort& get_output_port(const std::string& name) const;
  bool HasInputPort(const std::string& name) const;
  bool HasOutputPort(const std::string& name) const;
  /// Convenience: the only input / output port (throws if not exactly one).
  const InputPort& get_input_port() const;
  const OutputPort& get_output_port() const;

  int num_continuous_states() const { return num_continuous_states_; }
  int num_discrete_states() const { return num_discrete_states_; }
  virtual bool is_diagram() const = 0;

  /// The leaf systems in evaluation storage order ({this} for a leaf).
  const std::vector<const LeafSystem*>& leaves() const { return leaves_; }

  // ---- work --------------------------------------------------------------
  /// A context with default state and parameters, and no fixed inputs.
  virtual std::unique_ptr<Context> CreateDefaultContext() const = 0;

  /// Computes every output port of every leaf into the context's buffers,
  /// in dependency order. Inputs of the root must be fixed.
  void EvalAllOutputs(const Context& context) const;

  /// Output port `index` into `out` (sized to the port).
  void CalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const;

  /// Time derivatives of the whole continuous state (size num_continuous_states()).
  /// Evaluates only the outputs and cache entries that some derivative
  /// depends on; the others (ports read only by loggers, or by nobody) keep
  /// their last values.
  void CalcTimeDerivatives(const Context& context, VectorRef derivatives) const;

  /// The outputs CalcTimeDerivatives leaves alone, at the context's current
  /// time and state: after CalcTimeDerivatives and this, every output is as
  /// EvalAllOutputs would make it. For a lone leaf, all its outputs.
  void EvalOutputsNotNeededByDerivatives(const Context& context) const;

  /// The outputs and cache entries that the witness guards read, and all
  /// upstream of them: the inputs and cache entries a guard declares, or, for
  /// a guard that declares nothing, its leaf's inputs, cache entries and own
  /// outputs. Enough to evaluate every witness guard. For a lone leaf, all.
  void EvalOutputsNeededByWitnesses(const Context& context) const;

  /// Throws a clear error if `context` was not created by this system.
  void ValidateContext(const Context& context, const char* caller) const;

 protected:
  explicit System(std::string name);

  InputPortIndex AddInputPort(std::string name, int size);
  OutputPortIndex AddOutputPort(std::string name, int size, std::vector<InputPortIndex> feedthrough,
                                OutputCalc calc);
  OutputPort& mutable_output_port(OutputPortIndex index) { return *outputs_[index]; }
  void set_num_continuous_states(int n) { num_continuous_states_ = n; }
  void set_num_discrete_states(int n) { num_discrete_states_ = n; }
  std::vector<const LeafSystem*> leaves_;

 private:
  friend class DiagramBuilder;
  friend class Diagram;
  virtual void DoEvalAllOutputs(const Context& context) const = 0;
  virtual void DoEvalOutputsNotNeededByDerivatives(const Context& context) const = 0;
  virtual void DoEvalOutputsNeededByWitnesses(const Context& context) const = 0;
  virtual void DoCalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const = 0;
  virtual void DoCalcAllTimeDerivatives(const Context& context, VectorRef derivatives) const = 0;

  std::string name_;
  const System* parent_{nullptr};
  std::vector<std::unique_ptr<InputPort>> inputs_;
  std::vector<std::unique_ptr<OutputPort>> outputs_;
  int num_continuous_states_{0};
  int num_discrete_states_{0};
};

/// Joins names for messages: "'a', 'b', 'c'".
std::string QuoteList(const std::vector<std::string>& names);

}  // namespace blockwork
