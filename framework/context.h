// Context: everything about a system that changes during a simulation.
//
// A root Context (made by System::CreateDefaultContext) owns one block of
// storage for time, continuous state, discrete state, numeric parameters,
// abstract state, every output port's computed value and the values of
// fixed inputs. For a diagram it also holds one subsystem context per leaf,
// each a view on its own segments of that storage, whose input ports point
// straight at the connected outputs' values (no copies). Nothing is
// allocated after creation, so evaluation does not touch the heap.
#pragma once

#include <blockwork/framework/system.h>
#include <blockwork/framework/types.h>

#include <any>
#include <memory>
#include <string>
#include <vector>

namespace blockwork {

namespace internal {
class ContextAccess;
}  // namespace internal

/// Everything about a system that changes: time, state, parameters, fixed
/// inputs and the values computed from them (see the file comment).
///
/// A context refers to the system that created it, which must outlive it
/// (system(), Clone() and every evaluation read it). A context is used by
/// one thread at a time; contexts of one system are independent of each
/// other and may be used in parallel threads.
class Context {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  // ---- cheap accessors (this context's own segments) --------------------
  /// The system that created this context (for a subsystem context: its leaf).
  const System& system() const { return *system_; }
  /// Simulated time (shared by a root context and its subsystem contexts).
  double time() const { return *time_; }
  /// Sets the time (of the whole root context).
  void SetTime(double t) { *time_ = t; }

  /// This context's continuous state: a leaf's own segment, or for a
  /// diagram's root context the whole state (leaves end to end, in
  /// System::leaves() order).
  ConstVectorMap continuous_state() const { return ConstVectorMap(xc_, xc_size_); }
  /// Writable view of continuous_state().
  VectorMap get_mutable_continuous_state() { return VectorMap(xc_, xc_size_); }
  /// This context's discrete state (as continuous_state()).
  ConstVectorMap discrete_state() const { return ConstVectorMap(xd_, xd_size_); }
  /// Writable view of discrete_state().
  VectorMap get_mutable_discrete_state() { return VectorMap(xd_, xd_size_); }
  /// Size of continuous_state().
  int num_continuous_states() const { return xc_size_; }
  /// Size of discrete_state().
  int num_discrete_states() const { return xd_size_; }

  /// The value at input port `index` of this context's system as it stands
  /// (inside a block's calculation the schedule has computed it; to compute
  /// it from outside use InputPort::Eval). Throws if the system has no such
  /// port, or the port is neither connected nor fixed.
  ConstVectorMap input(InputPortIndex index) const {
    if (static_cast<unsigned>(int(index)) >= inputs_.size()) ThrowBadInput(index);
    const double* p = inputs_[index];
    if (p == nullptr) ThrowUnconnectedInput(index);
    return ConstVectorMap(p, input_sizes_[index]);
  }
  /// Whether input port `index` is connected or has a fixed value; throws if
  /// the system has no such port.
  bool has_input_value(InputPortIndex index) const {
    if (static_cast<unsigned>(int(index)) >= inputs_.size()) ThrowBadInput(index);
    return inputs_[index] != nullptr;
  }

  /// Numeric parameter `index` of this context's leaf (inline: blocks read
  /// their parameters in every evaluation). A bad index throws.
  ConstVectorMap numeric_parameter(ParameterIndex index) const {
    if (static_cast<unsigned>(int(index)) >= param_offsets_.size()) ThrowBadParameter(index);
    return ConstVectorMap(params_ + param_offsets_[index], param_sizes_[index]);
  }
  /// Writable view of numeric_parameter(index).
  VectorMap get_mutable_numeric_parameter(ParameterIndex index);

  /// Abstract state `index` of this context's leaf; T must be its type. A
  /// bad index or another type throws, naming the system.
  template <class T>
  const T& get_abstract_state(AbstractStateIndex index) const {
    const T* value = std::any_cast<T>(&abstract_slot(index));
    if (value == nullptr) ThrowBadAbstractType(index);
    return *value;
  }
  /// Writable abstract state `index`; T must be its type (as get_abstract_state).
  template <class T>
  T& get_mutable_abstract_state(AbstractStateIndex index) {
    T* value = std::any_cast<T>(&abstract_slot(index));
    if (value == nullptr) ThrowBadAbstractType(index);
    return *value;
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

  // ---- root operations ------------------------------------------------------
  /// True for a context made by CreateDefaultContext (or Clone), false for
  /// the subsystem context of a leaf inside a diagram.
  bool is_root() const { return root_ == this; }
  /// Gives input port `index` of the root system a fixed value (unit tests,
  /// open-loop runs). Size must match the port.
  void FixInputPortValue(InputPortIndex index, const Vector& value);
  /// The same by port name.
  void FixInputPortValue(const std::string& port_name, const Vector& value);

  /// The context of `leaf`, a leaf at any depth inside this root's diagram.
  /// Throws, naming both systems, if `leaf` is not part of it.
  const Context& GetSubsystemContext(const System& leaf) const;
  /// Writable GetSubsystemContext.
  Context& GetMutableSubsystemContext(const System& leaf);

  /// Copies time, state, parameters, abstract state and fixed inputs from
  /// another root context of the same system.
  void SetFrom(const Context& other);
  /// A deep copy (a new root context with the same values).
  std::unique_ptr<Context> Clone() const;

 private:
  friend class internal::ContextAccess;
  struct Storage;  // framework/internal/access.h
  explicit Context(const System* system);

  std::any& abstract_slot(AbstractStateIndex index) const;
  [[noreturn]] void ThrowUnconnectedInput(InputPortIndex index) const;
  [[noreturn]] void ThrowBadInput(InputPortIndex index) const;
  [[noreturn]] void ThrowBadAbstractType(AbstractStateIndex index) const;
  [[noreturn]] void ThrowBadParameter(ParameterIndex index) const;
  [[noreturn]] void ThrowBadCache(CacheIndex index) const;

  const System* system_;
  Context* root_{nullptr};
  Storage* storage_{nullptr};               // owned by the root
  std::unique_ptr<Storage> owned_storage_;  // set on the root only
  double* time_{nullptr};
  double* xc_{nullptr};
  double* xd_{nullptr};
  double* params_{nullptr};  // start of the whole parameter storage
  int xc_size_{0};
  int xd_size_{0};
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
};

}  // namespace blockwork
