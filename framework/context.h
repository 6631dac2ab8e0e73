// Context: everything about a system that changes during a simulation.
//
// A root Context (made by System::CreateDefaultContext) owns one block of
// storage for time, continuous state, discrete state, numeric parameters,
// abstract state, every output port's buffer and the values of fixed
// inputs. For a diagram it also holds one leaf Context per leaf, each a view
// on its own segments of that storage, whose input ports point straight at
// the connected output buffers (no copies). Nothing is allocated after
// creation, so evaluation does not touch the heap.
#pragma once

#include <blockwork/framework/system.h>
#include <blockwork/framework/types.h>

#include <any>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace blockwork {

class Diagram;

class Context {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  // ---- cheap accessors (this context's own segments) --------------------
  const System& system() const { return *system_; }
  double time() const { return *time_; }
  void SetTime(double t) { *time_ = t; }

  ConstVectorMap continuous_state() const {
    return ConstVectorMap(xc_, xc_size_);
  }
  VectorMap get_mutable_continuous_state() { return VectorMap(xc_, xc_size_); }
  ConstVectorMap discrete_state() const { return ConstVectorMap(xd_, xd_size_); }
  VectorMap get_mutable_discrete_state() { return VectorMap(xd_, xd_size_); }
  int num_continuous_states() const { return xc_size_; }
  int num_discrete_states() const { return xd_size_; }

  /// The value seen by input port `index` of this context's leaf. Throws if
  /// the port is neither connected nor fixed.
  ConstVectorMap input(InputPortIndex index) const {
    const double* p = inputs_[index];
    if (p == nullptr) ThrowUnconnectedInput(index);
    return ConstVectorMap(p, input_sizes_[index]);
  }
  bool has_input_value(InputPortIndex index) const { return inputs_.at(index) != nullptr; }

  /// Inline: blocks read their parameters in every evaluation.
  ConstVectorMap numeric_parameter(ParameterIndex index) const {
    if (static_cast<unsigned>(int(index)) >= param_offsets_.size()) ThrowBadParameter(index);
    return ConstVectorMap(params_ + param_offsets_[index], param_sizes_[index]);
  }
  VectorMap get_mutable_numeric_parameter(ParameterIndex index);

  template <class T>
  const T& get_abstract_state(AbstractStateIndex index) const {
    return std::any_cast<const T&>(abstract_slot(index));
  }
  template <class T>
  T& get_mutable_abstract_state(AbstractStateIndex index) {
    return std::any_cast<T&>(abstract_slot(index));
  }

  /// Cache entry `index` of this context's leaf, as computed by the last
  /// evaluation (see LeafSystem::DeclareCacheEntry). T must be the type the
  /// entry was declared with; a wrong index or type throws.
  template <class T>
  const T& cache(CacheIndex index) const {
    if (static_cast<unsigned>(int(index)) >= caches_.size() || caches_[index].type != internal::TypeTag<T>())
      ThrowBadCache(index);
    return *static_cast<const T*>(caches_[index].value);
  }

  /// The buffer of output port `index` of this context's system (a leaf's
  /// own buffer, or for a diagram the buffer of the exported source port).
  /// Valid after EvalAllOutputs.
  ConstVectorMap output_buffer(OutputPortIndex index) const {
    return ConstVectorMap(outputs_[index], output_sizes_[index]);
  }
  VectorMap mutable_output_buffer(OutputPortIndex index) const {
    return VectorMap(outputs_[index], output_sizes_[index]);
  }

  // ---- root-only operations ----------------------------------------------
  bool is_root() const { return root_ == this; }
  /// Gives input port `index` of the root system a fixed value (unit tests,
  /// open-loop runs). Size must match the port.
  void FixInputPortValue(InputPortIndex index, const Vector& value);
  void FixInputPortValue(const std::string& port_name, const Vector& value);

  /// The context of `leaf`, a leaf at any depth inside this root's diagram.
  /// Throws, naming both systems, if `leaf` is not part of it.
  const Context& GetSubsystemContext(const System& leaf) const;
  Context& GetMutableSubsystemContext(const System& leaf);

  /// Leaf contexts in the order of system().leaves().
  int num_leaf_contexts() const { return is_leaf_root() ? 1 : static_cast<int>(leaves_.size()); }
  const Context& leaf_context(int k) const { return is_leaf_root() ? *this : *leaves_[k]; }
  Context& leaf_context(int k) { return is_leaf_root() ? *this : *leaves_[k]; }

  /// Copies time, state, parameters, abstract state and fixed inputs from
  /// another root context of the same system.
  void SetFrom(const Context& other);
  /// A deep copy (a new root context with the same values).
  std::unique_ptr<Context> Clone() const;

  /// Every computed output port's buffer of the whole system, contiguous
  /// (root only; state views are not in it): one finiteness scan.
  ConstVectorMap all_output_values() const;

  /// Whole-system views (root only): all continuous / discrete state.
  VectorMap all_continuous_state();
  ConstVectorMap all_continuous_state() const;
  VectorMap all_discrete_state();
  ConstVectorMap all_discrete_state() const;

 private:
  friend class System;
  friend class LeafSystem;
  friend class Diagram;
  struct Storage;
  explicit Context(const System* system);
  static std::unique_ptr<Context> CreateFor(const System& root);

  bool is_leaf_root() const { return leaves_.empty(); }
  std::any& abstract_slot(AbstractStateIndex index) const;
  [[noreturn]] void ThrowUnconnectedInput(InputPortIndex index) const;
  [[noreturn]] void ThrowBadParameter(ParameterIndex index) const;
  [[noreturn]] void ThrowBadCache(CacheIndex index) const;
  void* cache_value(CacheIndex index) const { return caches_[index].value; }

  const System* system_;
  Context* root_{nullptr};
  Storage* storage_{nullptr};               // owned by the root
  std::unique_ptr<Storage> owned_storage_;  // set on the root only
  double* time_{nullptr};
  double* xc_{nullptr};
  double* xd_{nullptr};
  double* params_{nullptr};  // start of the whole parameter storage
  int xc_offset_{0}, xc_size_{0};
  int xd_offset_{0}, xd_size_{0};
  int abstract_offset_{0};
  std::vector<int> param_offsets_, param_sizes_;
  std::vector<const double*> inputs_;
  std::vector<int> input_sizes_;
  std::vector<double*> outputs_;
  std::vector<int> output_sizes_;
  struct CacheSlot {
    void* value;  // inside the root's storage
    const void* type;
  };
  std::vector<CacheSlot> caches_;  // a leaf's cache entries
  std::vector<std::unique_ptr<Context>> leaves_;  // root of a diagram only

  // Evaluation plans of a diagram's root context, made once by
  // Diagram::CreateDefaultContext: the diagram's schedule resolved to this
  // context's buffers, so evaluating is one flat loop with one call per
  // output port (no lookups through leaf contexts per call).
  // One step computes one output port or one cache entry: a member-function
  // port is called directly through `member`, other ports through `calc`,
  // cache entries through `cache_calc`.
  struct OutputStep {
    MemberOutputCalc member;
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
  std::vector<OutputStep> output_plan_;             // every step, in schedule order
  std::vector<OutputStep> derivative_output_plan_;  // the steps the derivatives depend on
  std::vector<OutputStep> other_output_plan_;       // the rest
  std::vector<OutputStep> witness_output_plan_;     // the steps witness guards depend on
  std::vector<DerivativeStep> derivative_plan_;
};

}  // namespace blockwork
