// The framework's private view of its own classes: what System, LeafSystem,
// Diagram, DiagramBuilder, Context and the Simulator share with each other.
//
// Each class's private parts are reached from another class only through
// its attorney here (PortAccess, SystemAccess, LeafSystemAccess,
// DiagramAccess, ContextAccess), each a friend of its class. This header is
// not installed and is not part of the public API: blocks, diagrams and
// users see only the documented members of the public headers.
#pragma once

#include <blockwork/framework/context.h>
#include <blockwork/framework/diagram.h>
#include <blockwork/framework/leaf_system.h>
#include <blockwork/framework/system.h>

#include <any>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace blockwork {

// The storage of a root context, and for a diagram the schedule resolved to
// this storage once (Diagram::CreateDefaultContext): evaluating is one flat
// loop with one call per output port or cache entry.
struct Context::Storage {
  double time{0.0};
  Vector xc, xd, params, outputs;
  std::vector<Vector> fixed;  // values of the root's fixed inputs
  std::vector<bool> fixed_set;
  std::vector<std::any> abstract;
  std::vector<std::any> caches;  // never resized after creation: values stay put

  // One step computes one output port or one cache entry: a member-function
  // port is called directly through `member`, other ports through `calc`,
  // cache entries through `cache_calc`.
  struct OutputStep {
    void (LeafSystem::*member)(const Context&, VectorRef) const;
    const LeafSystem* leaf;
    const OutputCalc* calc;
    const std::function<void(const Context&, void*)>* cache_calc;
    const Context* context;  // the leaf's context
    double* buffer;          // the port's buffer
    int size;
    void* value;             // the cache entry's value
  };
  struct DerivativeStep {
    const LeafSystem* leaf;
    const Context* context;
    int offset, size;  // the leaf's segment of the derivative vector
  };
  std::vector<OutputStep> output_plan;             // every step, in schedule order
  std::vector<OutputStep> derivative_output_plan;  // the steps the derivatives depend on
  std::vector<OutputStep> other_output_plan;       // the rest
  std::vector<OutputStep> witness_output_plan;     // the steps witness guards depend on
  std::vector<DerivativeStep> derivative_plan;
};

namespace internal {

using MemberOutputCalc = void (LeafSystem::*)(const Context&, VectorRef) const;

class PortAccess {
 public:
  static std::unique_ptr<InputPort> NewInputPort(const System* system, InputPortIndex index, std::string name,
                                                 int size) {
    return std::unique_ptr<InputPort>(new InputPort(system, index, std::move(name), size));
  }
  static std::unique_ptr<OutputPort> NewOutputPort(const System* system, OutputPortIndex index, std::string name,
                                                   int size, std::vector<InputPortIndex> feedthrough,
                                                   OutputCalc calc) {
    return std::unique_ptr<OutputPort>(
        new OutputPort(system, index, std::move(name), size, std::move(feedthrough), std::move(calc)));
  }
  // What a leaf port is: a computation, or a view of state, cache or parameter.
  static bool is_view(const OutputPort& p) { return p.view_ != OutputPort::View::kNone; }
  static bool is_state_view(const OutputPort& p) { return p.view_ == OutputPort::View::kState; }
  static bool is_cache_view(const OutputPort& p) { return p.view_ == OutputPort::View::kCache; }
  static bool is_parameter_view(const OutputPort& p) { return p.view_ == OutputPort::View::kParameter; }
  static int state_offset(const OutputPort& p) { return p.view_index_; }
  static int cache_view(const OutputPort& p) { return p.view_index_; }
  static std::ptrdiff_t cache_view_offset(const OutputPort& p) { return p.cache_view_offset_; }
  static int parameter_view(const OutputPort& p) { return p.view_index_; }
  /// Cache entries of the leaf the port reads (with theirs, ascending).
  static const std::vector<CacheIndex>& caches(const OutputPort& p) { return p.caches_; }
  static const OutputCalc& calc(const OutputPort& p) { return p.calc_; }
  static MemberOutputCalc member_calc(const OutputPort& p) { return p.member_calc_; }

  // Set by LeafSystem while declaring.
  static void set_member_calc(OutputPort& p, MemberOutputCalc calc) { p.member_calc_ = calc; }
  static void set_caches(OutputPort& p, std::vector<CacheIndex> caches) { p.caches_ = std::move(caches); }
  static void set_state_view(OutputPort& p, int offset) { Set(p, OutputPort::View::kState, offset); }
  static void set_parameter_view(OutputPort& p, int parameter) { Set(p, OutputPort::View::kParameter, parameter); }
  static void set_cache_view(OutputPort& p, int cache, std::ptrdiff_t offset) {
    Set(p, OutputPort::View::kCache, cache);
    p.cache_view_offset_ = offset;
  }

 private:
  static void Set(OutputPort& p, OutputPort::View view, int index) {
    p.view_ = view;
    p.view_index_ = index;
  }
};

class SystemAccess {
 public:
  static InputPortIndex AddInputPort(System& s, std::string name, int size) {
    return s.AddInputPort(std::move(name), size);
  }
  static OutputPortIndex AddOutputPort(System& s, std::string name, int size,
                                       std::vector<InputPortIndex> feedthrough, OutputCalc calc) {
    return s.AddOutputPort(std::move(name), size, std::move(feedthrough), std::move(calc));
  }
  static OutputPort& mutable_output_port(System& s, OutputPortIndex index) { return *s.outputs_[index]; }
  static void set_parent(System& child, const System* parent) { child.parent_ = parent; }
  static void set_num_continuous_states(System& s, int n) { s.num_continuous_states_ = n; }
  static void set_num_discrete_states(System& s, int n) { s.num_discrete_states_ = n; }
  static std::vector<const LeafSystem*>& mutable_leaves(System& s) { return s.leaves_; }
  static void ValidateContext(const System& s, const Context& c, const char* caller) {
    s.ValidateContext(c, caller);
  }

  // Evaluation on a root context of `s` (no validation: the simulator's
  // hot path). Every output and cache entry; the ones no derivative reads;
  // what the witness guards read.
  static void CalcAllOutputs(const System& s, const Context& c) { s.DoCalcAllOutputs(c); }
  static void CalcOutputsNotNeededByDerivatives(const System& s, const Context& c) {
    s.DoCalcOutputsNotNeededByDerivatives(c);
  }
  static void CalcOutputsNeededByWitnesses(const System& s, const Context& c) {
    s.DoCalcOutputsNeededByWitnesses(c);
  }
  static void CalcAllTimeDerivatives(const System& s, const Context& c, VectorRef xdot) {
    s.DoCalcAllTimeDerivatives(c, xdot);
  }
  static void DoCalcOutput(const System& s, const Context& c, OutputPortIndex index, VectorRef out) {
    s.DoCalcOutput(c, index, out);
  }
};

class LeafSystemAccess {
 public:
  using CacheEntry = LeafSystem::CacheEntry;
  static const std::vector<CacheEntry>& cache_entries(const LeafSystem& l) { return l.caches_; }
  static const Vector& default_continuous_state(const LeafSystem& l) { return l.default_xc_; }
  static const Vector& default_discrete_state(const LeafSystem& l) { return l.default_xd_; }
  static const Vector& default_parameter(const LeafSystem& l, int i) { return l.parameters_[i].default_value; }
  static const std::vector<std::any>& abstract_state_models(const LeafSystem& l) { return l.abstract_models_; }
  static const DiscreteUpdateFn& discrete_update(const LeafSystem& l, int i) { return l.updates_[i]; }
  static const ContextHandler& publish(const LeafSystem& l, int i) { return l.publishes_[i]; }
  static const WitnessGuard& witness_guard(const LeafSystem& l, int i) { return l.witnesses_[i].guard; }
  static const ContextHandler& witness_handler(const LeafSystem& l, int i) { return l.witnesses_[i].handler; }
  static const std::vector<ContextHandler>& initialization_events(const LeafSystem& l) { return l.init_events_; }
  static void DoCalcTimeDerivatives(const LeafSystem& l, const Context& c, VectorRef xdot) {
    l.DoCalcTimeDerivatives(c, xdot);
  }
  /// Cache entries `which` on the leaf's own context.
  static void CalcCaches(const LeafSystem& l, const Context& c, const std::vector<CacheIndex>& which) {
    l.CalcCaches(c, which);
  }
};

class DiagramAccess {
 public:
  using FlatPort = Diagram::FlatPort;
  using Blueprint = Diagram::Blueprint;
  static std::unique_ptr<Diagram> Make(std::string name, Blueprint blueprint) {
    return std::unique_ptr<Diagram>(new Diagram(std::move(name), std::move(blueprint)));
  }
  /// Flat index of `leaf` in leaves(), or -1.
  static int leaf_index(const Diagram& d, const System& leaf) { return d.leaf_index(leaf); }
  /// The output port that input `port` of leaf `leaf` reads; {-1, i} when it
  /// reads exported input i of the diagram.
  static const FlatPort& flat_input_source(const Diagram& d, int leaf, int port) {
    return d.flat_input_source(leaf, port);
  }
  static const std::vector<FlatPort>& flat_exported_input_targets(const Diagram& d, InputPortIndex i) {
    return d.flat_exported_inputs_.at(i);
  }
  static const FlatPort& flat_exported_output_source(const Diagram& d, OutputPortIndex i) {
    return d.flat_exported_outputs_.at(i);
  }
  /// Output ports of all leaves in evaluation order (all but views, which
  /// nobody computes; cache entries are scheduled among them).
  static const std::vector<FlatPort>& schedule(const Diagram& d) { return d.schedule_; }
  /// Leaf indices in initialization order (a leaf after the leaves it reads
  /// directly, where the port graph allows).
  static const std::vector<int>& initialization_order(const Diagram& d) { return d.init_order_; }
  /// Offsets of leaf k's state in the whole state vectors.
  static int continuous_state_offset(const Diagram& d, int leaf) { return d.xc_offsets_[leaf]; }
  static int discrete_state_offset(const Diagram& d, int leaf) { return d.xd_offsets_[leaf]; }
};

class ContextAccess {
 public:
  using Storage = Context::Storage;
  /// A root context for `root` with default values (no plans yet); throws
  /// as CheckSize if it would be too large.
  static std::unique_ptr<Context> CreateFor(const System& root);
  /// Throws, naming `caller` and the diagram `who` (not yet built), if a
  /// context of these leaves would hold more than limits::kMaxContextEntries
  /// numbers, or the leaves have more than limits::kMaxWitnesses witness functions.
  static void CheckSize(const std::vector<const LeafSystem*>& leaves, const std::string& who, const char* caller);
  /// What CheckSize counts of these leaves: the numbers of a context, and the witness functions.
  static long long Entries(const std::vector<const LeafSystem*>& leaves);
  static long long Witnesses(const std::vector<const LeafSystem*>& leaves);
  static Storage& storage(const Context& c) { return *c.storage_; }
  /// The root context of `c` (c itself for a root).
  static const Context& root(const Context& c) { return *c.root_; }
  /// Leaf contexts in the order of system().leaves() (a lone leaf's root is its own).
  static const Context& leaf_context(const Context& root, int k) {
    return root.leaves_.empty() ? root : *root.leaves_[k];
  }
  static Context& leaf_context(Context& root, int k) { return root.leaves_.empty() ? root : *root.leaves_[k]; }
  /// The buffer of output port `index` of this context's system (a leaf's
  /// own, or for a diagram the exported source port's). Valid after an
  /// evaluation that computed it.
  static ConstVectorMap output_buffer(const Context& c, OutputPortIndex index) {
    return ConstVectorMap(c.outputs_[index], c.output_sizes_[index]);
  }
  static VectorMap mutable_output_buffer(const Context& c, OutputPortIndex index) {
    return VectorMap(c.outputs_[index], c.output_sizes_[index]);
  }
  /// Every computed output value of the whole system, contiguous (root only;
  /// views are not in it): one finiteness scan.
  static ConstVectorMap all_output_values(const Context& root) {
    return ConstVectorMap(root.storage_->outputs.data(), root.storage_->outputs.size());
  }
  static void* cache_value(const Context& c, int index) { return c.caches_[index].value; }
};

}  // namespace internal
}  // namespace blockwork
