// LeafSystem: the base class of every block.
//
// A block declares, in its constructor, its input ports, its output ports
// (each with the inputs it reads directly: its feedthrough), its continuous
// and discrete state, numeric parameters and events:
//
//   class Gain : public LeafSystem {
//    public:
//     explicit Gain(double k) : LeafSystem("gain") {
//       u_ = DeclareInputPort("u", 1);
//       DeclareVectorOutputPort("y", 1, Feedthrough::On({u_}), &Gain::CalcY);
//     }
//    private:
//     void CalcY(const Context& c, VectorRef y) const { y = k_ * c.input(u_); }
//   };
//
// Quantities that several ports (and the derivatives) share, such as the
// kinematics of an arm, are declared once as a cache entry and read from the
// context; the diagram's schedule computes each cache entry once per
// evaluation, before the ports that use it:
//
//   kin_ = DeclareCacheEntry<Kinematics>("kinematics", Feedthrough::None(), &Arm::CalcKinematics);
//   DeclareVectorOutputPort("x", 2, Feedthrough::None(), &Arm::CalcX, {kin_});
//   ...
//   void CalcX(const Context& c, VectorRef y) const { y = c.cache<Kinematics>(kin_).x; }
//
// Ports that only show part of the continuous state are declared with
// DeclareStateOutputPort: they are views of the state, computed by nobody.
//
// Evaluation reads the context only; the block itself holds no changing data.
#pragma once

#include <blockwork/framework/context.h>
#include <blockwork/framework/system.h>
#include <blockwork/framework/types.h>

#include <any>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace blockwork {

/// Writes the next discrete state (whole discrete state of the block; it
/// starts equal to the current one) from the current context.
using DiscreteUpdateFn = std::function<void(const Context&, VectorRef next_discrete_state)>;
/// A publish or event handler that may change the block's own context.
using ContextHandler = std::function<void(Context&)>;
using WitnessGuard = std::function<double(const Context&)>;

class LeafSystem : public System {
 public:
  struct NumericParameter {
    std::string name;
    Vector default_value;
  };
  struct PeriodicDiscreteUpdate {
    double period;
    double offset;
    DiscreteUpdateFn update;
  };
  struct PeriodicPublish {
    double period;  // 0 means "after every integrator step"
    double offset;
    ContextHandler publish;
  };
  /// A value computed once per evaluation and read by ports and derivatives.
  struct CacheEntry {
    std::string name;
    std::vector<InputPortIndex> inputs;  // inputs it reads, directly or through `caches`
    std::vector<CacheIndex> caches;      // cache entries it reads, with theirs, ascending
    std::any model;                      // copied into each context: the storage
    std::function<void(const Context&, void* value)> calc;
    void* (*value_in)(std::any&);        // the value inside a std::any made from `model`
    const void* type;                    // internal::TypeTag<T>()
  };
  struct WitnessFunction {
    std::string name;
    CrossingDirection direction;
    WitnessGuard guard;
    ContextHandler handler;  // may change discrete state or reset continuous state
    // What the guard reads, if declared: these inputs and cache entries only.
    // Undeclared: every input, cache entry and output of the block.
    bool reads_declared{false};
    std::vector<InputPortIndex> inputs;
    std::vector<CacheIndex> caches;
  };

  ~LeafSystem() override;
  bool is_diagram() const final { return false; }
  std::unique_ptr<Context> CreateDefaultContext() const override;

  // ---- declarations, as read by the diagram and the simulator ------------
  const Vector& default_continuous_state() const { return default_xc_; }
  const Vector& default_discrete_state() const { return default_xd_; }
  const std::vector<NumericParameter>& numeric_parameters() const { return parameters_; }
  ParameterIndex GetParameterIndex(const std::string& name) const;
  const std::vector<std::any>& abstract_state_models() const { return abstract_models_; }
  const std::vector<PeriodicDiscreteUpdate>& periodic_discrete_updates() const {
    return discrete_updates_;
  }
  const std::vector<PeriodicPublish>& publish_events() const { return publishes_; }
  const std::vector<WitnessFunction>& witness_functions() const { return witnesses_; }
  const std::vector<ContextHandler>& initialization_events() const { return init_events_; }
  const std::vector<double>& time_breakpoints() const { return breakpoints_; }
  const std::vector<CacheEntry>& cache_entries() const { return caches_; }
  /// Names of the continuous states, for messages ("x0", "x1", ... by default).
  std::string continuous_state_name(int i) const;

  // ---- work on this block's own context (unit tests) ---------------------
  /// The block's own time derivatives (size num_continuous_states()).
  void CalcLeafTimeDerivatives(const Context& context, VectorRef derivatives) const;
  /// Convenience: the derivatives as a new vector. Allocates.
  Vector EvalTimeDerivatives(const Context& context) const;
  /// Convenience: applies this block's periodic discrete updates once
  /// (all of them, as if all were due) and returns the next discrete state.
  Vector EvalDiscreteUpdate(const Context& context) const;
  /// Runs this block's initialization events on its context.
  void RunInitializationEvents(Context& context) const;

 protected:
  explicit LeafSystem(std::string name);

  /// An input port; an empty name becomes "u<k>".
  InputPortIndex DeclareInputPort(std::string name, int size);
  /// An output port; an empty name becomes "y<k>". `feedthrough` says which
  /// inputs `calc` reads directly; `caches`, which of this block's cache
  /// entries it reads (their inputs count as its feedthrough too).
  OutputPortIndex DeclareVectorOutputPort(std::string name, int size, Feedthrough feedthrough,
                                          OutputCalc calc, std::vector<CacheIndex> caches = {});
  template <class S>
  OutputPortIndex DeclareVectorOutputPort(std::string name, int size, Feedthrough feedthrough,
                                          void (S::*calc)(const Context&, VectorRef) const,
                                          std::vector<CacheIndex> caches = {}) {
    static_assert(std::is_base_of_v<LeafSystem, S>);
    const S* self = static_cast<const S*>(this);
    const OutputPortIndex index =
        DeclareVectorOutputPort(std::move(name), size, std::move(feedthrough),
                                [self, calc](const Context& c, VectorRef y) { (self->*calc)(c, y); },
                                std::move(caches));
    // The diagram calls the member directly; the std::function serves the rest.
    SetMemberCalc(index, static_cast<MemberOutputCalc>(calc));
    return index;
  }
  /// An output port that shows continuous state [start, start + size): its
  /// buffer is the state itself (no computation, no copy, no feedthrough).
  /// Declare the continuous state first.
  OutputPortIndex DeclareStateOutputPort(std::string name, int start, int size);

  /// An output port that shows numeric parameter `parameter`: its buffer is
  /// the parameter in the context (a change to it is seen at once; nothing
  /// computes or copies the port; no feedthrough).
  OutputPortIndex DeclareParameterOutputPort(std::string name, ParameterIndex parameter);

  /// An output port that shows the member `member` (a double or a
  /// fixed-size Eigen column vector) of cache entry `cache` (of type T): its
  /// buffer is that member of the context's value, so nothing computes or
  /// copies it; its feedthrough is what the cache entry reads.
  template <class T, class V>
  OutputPortIndex DeclareCacheOutputPort(std::string name, CacheIndex cache, V T::*member) {
    int size = 1;
    if constexpr (!std::is_same_v<V, double>) {
      static_assert(V::ColsAtCompileTime == 1 && V::RowsAtCompileTime > 0 && sizeof(V) == sizeof(double) * V::RowsAtCompileTime,
                    "DeclareCacheOutputPort: the member must be a double or a fixed-size column vector");
      size = V::RowsAtCompileTime;
    }
    std::ptrdiff_t offset = 0;
    if (cache >= 0 && cache < static_cast<int>(caches_.size()))
      if (const T* model = std::any_cast<T>(&caches_[cache].model))
        offset = reinterpret_cast<const char*>(&(model->*member)) - reinterpret_cast<const char*>(model);
    return AddCacheOutputPort(
        std::move(name), cache, internal::TypeTag<T>(), size, offset,
        [cache, member](const Context& c, VectorRef y) {  // a copy, for CalcOutput into a caller's vector
          if constexpr (std::is_same_v<V, double>) y(0) = c.cache<T>(cache).*member;
          else y = c.cache<T>(cache).*member;
        });
  }

  /// A cache entry of type T (default-constructible, copyable), computed by
  /// `calc` from time, state, parameters, the inputs in `inputs` and the
  /// cache entries in `caches` (declared before this one). Read it with
  /// `context.cache<T>(index)` in output calcs (that list it), in
  /// DoCalcTimeDerivatives, and wherever outputs are valid (the simulator
  /// evaluates outputs before witnesses, events and publishes).
  template <class T, class S>
  CacheIndex DeclareCacheEntry(std::string name, Feedthrough inputs,
                               void (S::*calc)(const Context&, T&) const,
                               std::vector<CacheIndex> caches = {}, T model = T{}) {
    static_assert(std::is_base_of_v<LeafSystem, S>);
    // The leaf is the context's system: capturing only the member pointer
    // keeps the std::function's target in place (no heap block to chase).
    return AddCacheEntry(
        std::move(name), std::move(inputs), std::move(caches), std::any(std::move(model)),
        [calc](const Context& c, void* value) {
          (static_cast<const S&>(c.system()).*calc)(c, *static_cast<T*>(value));
        },
        [](std::any& a) -> void* { return std::any_cast<T>(&a); }, internal::TypeTag<T>());
  }

  void DeclareContinuousState(int size);
  void DeclareContinuousState(const Vector& initial_value, std::vector<std::string> names = {});
  void DeclareDiscreteState(const Vector& initial_value);
  ParameterIndex DeclareNumericParameter(std::string name, const Vector& default_value);
  template <class T>
  AbstractStateIndex DeclareAbstractState(T model_value) {
    abstract_models_.emplace_back(std::move(model_value));
    return AbstractStateIndex(static_cast<int>(abstract_models_.size()) - 1);
  }

  /// A discrete update at t = offset + k * period, k = 0, 1, ... (offset >= 0).
  void DeclarePeriodicDiscreteUpdate(double period, double offset, DiscreteUpdateFn update);
  template <class S>
  void DeclarePeriodicDiscreteUpdate(double period, double offset,
                                     void (S::*update)(const Context&, VectorRef) const) {
    const S* self = static_cast<const S*>(this);
    DeclarePeriodicDiscreteUpdate(period, offset,
                                  [self, update](const Context& c, VectorRef x) { (self->*update)(c, x); });
  }
  /// A publish at t = offset + k * period (read-only work such as logging).
  void DeclarePeriodicPublish(double period, double offset, ContextHandler publish);
  /// A publish after every integrator step and at the initial time.
  void DeclarePerStepPublish(ContextHandler publish);
  /// A zero-crossing function: the simulator locates the time where `guard`
  /// crosses zero in `direction` and then calls `handler`.
  void DeclareWitnessFunction(std::string name, CrossingDirection direction, WitnessGuard guard,
                              ContextHandler handler);
  /// The same for a guard that reads only the inputs `reads` (and the cache
  /// entries `caches`; Feedthrough::None() for a guard on state and time):
  /// before calling the guards, the simulator then evaluates only what those
  /// depend on, not everything upstream of the block (its guards run at every
  /// step). As with a port's feedthrough, the declaration is trusted: an input
  /// the guard reads but does not declare holds the last evaluation's value.
  void DeclareWitnessFunction(std::string name, CrossingDirection direction, Feedthrough reads, WitnessGuard guard,
                              ContextHandler handler, std::vector<CacheIndex> caches = {});
  /// Runs once before the first step, in schedule order (upstream blocks'
  /// outputs are already valid), e.g. to start a filter at rest on its input.
  void DeclareInitializationEvent(ContextHandler handler);
  /// Known times where an output is not smooth: the simulator stops exactly
  /// there and restarts the integrator.
  void DeclareTimeBreakpoints(std::vector<double> times);

 private:
  friend class Diagram;
  /// Blocks with continuous state override this.
  virtual void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const;

  CacheIndex AddCacheEntry(std::string name, Feedthrough inputs, std::vector<CacheIndex> caches, std::any model,
                           std::function<void(const Context&, void*)> calc, void* (*value_in)(std::any&),
                           const void* type);
  /// `name`, or "y<k>" for the next port k when it is empty.
  std::string OutputPortName(std::string name) const;
  void SetMemberCalc(OutputPortIndex index, MemberOutputCalc calc);
  OutputPortIndex AddCacheOutputPort(std::string name, CacheIndex cache, const void* type, int size,
                                     std::ptrdiff_t offset, OutputCalc copy);
  std::vector<InputPortIndex> ResolveFeedthrough(const char* caller, const std::string& what,
                                                 const Feedthrough& feedthrough) const;
  void ResolveCaches(const char* caller, const std::string& what, const std::vector<CacheIndex>& caches,
                     std::vector<InputPortIndex>* inputs, std::vector<CacheIndex>* closure) const;
  /// Cache entries `which` (ascending), then nothing else: for evaluation on
  /// the block's own context (unit tests, a lone leaf in the simulator).
  void CalcCaches(const Context& context, const std::vector<CacheIndex>& which) const;
  void CalcAllCaches(const Context& context) const;

  void DoEvalAllOutputs(const Context& context) const final;
  void DoEvalOutputsNotNeededByDerivatives(const Context& context) const final { DoEvalAllOutputs(context); }
  void DoEvalOutputsNeededByWitnesses(const Context& context) const final { DoEvalAllOutputs(context); }
  void DoCalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const final;
  void DoCalcAllTimeDerivatives(const Context& context, VectorRef derivatives) const final;

  Vector default_xc_;
  std::vector<std::string> xc_names_;
  Vector default_xd_;
  std::vector<NumericParameter> parameters_;
  std::vector<std::any> abstract_models_;
  std::vector<PeriodicDiscreteUpdate> discrete_updates_;
  std::vector<PeriodicPublish> publishes_;
  std::vector<WitnessFunction> witnesses_;
  std::vector<ContextHandler> init_events_;
  std::vector<double> breakpoints_;
  std::vector<CacheEntry> caches_;
};

}  // namespace blockwork
