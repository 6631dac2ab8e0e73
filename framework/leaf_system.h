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
#include <blockwork/framework/event_status.h>
#include <blockwork/framework/system.h>
#include <blockwork/framework/types.h>

#include <any>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace blockwork {

namespace internal {
class LeafSystemAccess;
}  // namespace internal

/// Writes the next discrete state (whole discrete state of the block; it
/// starts equal to the current one) from the current context.
using DiscreteUpdateFn = std::function<EventStatus(const Context&, VectorRef next_discrete_state)>;
/// A publish or event handler that may change the block's own context.
using ContextHandler = std::function<EventStatus(Context&)>;
/// A witness (zero-crossing) function of time, state and inputs.
using WitnessGuard = std::function<double(const Context&)>;

namespace internal {
template <class T>
struct IsStdFunction : std::false_type {};
template <class R, class... A>
struct IsStdFunction<std::function<R(A...)>> : std::true_type {};

/// `f` as a handler returning EventStatus: a void `f` reports Succeeded.
/// Throws (naming `what`) if `f` is an empty std::function or a null pointer.
template <class... Args, class F>
std::function<EventStatus(Args...)> StatusHandler(F&& f, const std::string& what) {
  using D = std::decay_t<F>;
  if constexpr (std::is_pointer_v<D> || IsStdFunction<D>::value)
    if (!f) throw Error(what + " is empty");
  if constexpr (std::is_void_v<std::invoke_result_t<D&, Args...>>) {
    return [g = D(std::forward<F>(f))](Args... args) mutable {
      g(std::forward<Args>(args)...);
      return EventStatus::Succeeded();
    };
  } else {
    static_assert(std::is_same_v<std::invoke_result_t<D&, Args...>, EventStatus>,
                  "an event handler returns void or blockwork::EventStatus");
    return std::function<EventStatus(Args...)>(std::forward<F>(f));
  }
}
}  // namespace internal

/// The base class of every block (see the file comment).
class LeafSystem : public System {
 public:
  /// When a periodic event happens: t = offset + k * period, k = 0, 1, ...
  /// (a publish with period 0 runs after every integrator step).
  struct EventTiming {
    double period;  ///< > 0; 0 for a publish after every step
    double offset;  ///< time of the first event, >= 0
  };
  /// What a witness function declares (its guard and handler aside).
  struct WitnessDeclaration {
    std::string name;             ///< unique name within the block, for messages
    CrossingDirection direction;  ///< which crossings of zero trigger the handler
    /// Whether the guard declared what it reads; if not, the simulator
    /// evaluates every input, cache entry and output of the block first.
    bool reads_declared{false};
    std::vector<InputPortIndex> inputs;  ///< the inputs the guard declared it reads (with its caches')
    std::vector<CacheIndex> caches;      ///< the cache entries it declared it reads (with theirs)
  };

  ~LeafSystem() override;
  bool is_diagram() const final { return false; }
  std::unique_ptr<Context> CreateDefaultContext() const override;

  // ---- declarations (cheap accessors) ------------------------------------
  /// Number of numeric parameters (DeclareNumericParameter).
  int num_numeric_parameters() const { return static_cast<int>(parameters_.size()); }
  /// The name a numeric parameter was declared with; a bad index throws.
  const std::string& numeric_parameter_name(ParameterIndex index) const;
  /// The index of the numeric parameter `name`; an unknown name throws,
  /// listing the valid ones.
  ParameterIndex GetParameterIndex(const std::string& name) const;
  /// Name of continuous state entry i, for messages ("x0", "x1", ... unless
  /// the block named its states).
  std::string continuous_state_name(int i) const;
  /// Number of cache entries (DeclareCacheEntry).
  int num_cache_entries() const { return static_cast<int>(caches_.size()); }
  /// Timings of the periodic discrete updates, in declaration order.
  const std::vector<EventTiming>& periodic_discrete_updates() const { return update_timings_; }
  /// Timings of the publishes (periodic, or period 0: every step), in
  /// declaration order.
  const std::vector<EventTiming>& publish_events() const { return publish_timings_; }
  /// The witness functions, in declaration order.
  const std::vector<WitnessDeclaration>& witness_functions() const { return witness_declarations_; }
  /// Number of initialization events.
  int num_initialization_events() const { return static_cast<int>(init_events_.size()); }
  /// Declared time breakpoints, in declaration order.
  const std::vector<double>& time_breakpoints() const { return breakpoints_; }

  // ---- this block's events on a context of its own (unit tests) ----------
  // `context` is this block's own root context or its subsystem context in
  // a diagram's; a context of another system throws. The simulator runs the
  // same handlers, in the order docs/simulator.md gives.

  // Each returns the most severe status its handlers reported (the first
  // at that severity), and stops at the first failure.

  /// Applies every periodic discrete update in declaration order (as if all
  /// were due) to `next` (size num_discrete_states()), which starts as the
  /// current discrete state.
  EventStatus CalcDiscreteUpdate(const Context& context, VectorRef next) const;
  /// The value of witness function `witness` (0-based, declaration order).
  double CalcWitnessValue(const Context& context, int witness) const;
  /// Runs the handler of witness function `witness`, as at its crossing.
  EventStatus HandleWitness(Context& context, int witness) const;
  /// Runs every publish handler (periodic and per-step) in declaration order.
  EventStatus Publish(Context& context) const;
  /// Runs this block's initialization events in declaration order.
  EventStatus RunInitializationEvents(Context& context) const;

 protected:
  /// Throws if `name` is not a valid system name (see System).
  explicit LeafSystem(std::string name);

  // What the block was built with, for its own accessors (the initial value
  // a saver writes, say); users read a default context instead.

  /// The continuous state a default context starts with, as declared (empty
  /// without continuous state).
  const Vector& default_continuous_state() const { return default_xc_; }
  /// The discrete state a default context starts with, as declared (empty
  /// without discrete state).
  const Vector& default_discrete_state() const { return default_xd_; }
  /// The value numeric parameter `index` has in a default context, as
  /// declared (a context may hold another); a bad index throws.
  const Vector& default_numeric_parameter(ParameterIndex index) const;

  /// An input port; an empty name becomes "u<k>".
  InputPortIndex DeclareInputPort(std::string name, int size);
  /// An output port; an empty name becomes "y<k>". `feedthrough` says which
  /// inputs `calc` reads directly; `caches`, which of this block's cache
  /// entries it reads (their inputs count as its feedthrough too).
  OutputPortIndex DeclareVectorOutputPort(std::string name, int size, Feedthrough feedthrough,
                                          OutputCalc calc, std::vector<CacheIndex> caches = {});
  /// The same with a const member function of the block as the calc: the
  /// diagram calls it through the member pointer (one indirect call, no
  /// std::function) in its evaluation loop.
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
    SetMemberCalc(index, static_cast<void (LeafSystem::*)(const Context&, VectorRef) const>(calc));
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

  /// Continuous state of `size` entries, starting at zero.
  void DeclareContinuousState(int size);
  /// Continuous state starting at `initial_value`, optionally with a name per
  /// entry (for messages).
  void DeclareContinuousState(const Vector& initial_value, std::vector<std::string> names = {});
  /// Discrete state starting at `initial_value`.
  void DeclareDiscreteState(const Vector& initial_value);
  /// A vector-valued parameter stored in the context (changeable per context).
  ParameterIndex DeclareNumericParameter(std::string name, const Vector& default_value);
  /// Abstract state of any copyable type (a log, an RNG), stored in the context.
  template <class T>
  AbstractStateIndex DeclareAbstractState(T model_value) {
    abstract_models_.emplace_back(std::move(model_value));
    return AbstractStateIndex(static_cast<int>(abstract_models_.size()) - 1);
  }

  // Event handlers: any callable, or a const member function of the block,
  // returning void (reports EventStatus::Succeeded()) or EventStatus (see
  // framework/event_status.h: a handler can end the run, or fail it).

  /// A discrete update at t = offset + k * period, k = 0, 1, ... (offset >=
  /// 0): `update(context, next)` writes the block's next discrete state.
  template <class F>
  void DeclarePeriodicDiscreteUpdate(double period, double offset, F&& update) {
    AddPeriodicDiscreteUpdate(
        period, offset,
        internal::StatusHandler<const Context&, VectorRef>(std::forward<F>(update), UpdateWhat()));
  }
  /// The same with a const member function of the block as the update.
  template <class S, class R>
  void DeclarePeriodicDiscreteUpdate(double period, double offset, R (S::*update)(const Context&, VectorRef) const) {
    const S* self = static_cast<const S*>(this);
    DeclarePeriodicDiscreteUpdate(period, offset,
                                  [self, update](const Context& c, VectorRef x) { return (self->*update)(c, x); });
  }
  /// A publish at t = offset + k * period (read-only work such as logging).
  template <class F>
  void DeclarePeriodicPublish(double period, double offset, F&& publish) {
    AddPublish(period, offset, false, internal::StatusHandler<Context&>(std::forward<F>(publish), PublishWhat()));
  }
  /// A publish after every integrator step and at the initial time.
  template <class F>
  void DeclarePerStepPublish(F&& publish) {
    AddPublish(0.0, 0.0, true, internal::StatusHandler<Context&>(std::forward<F>(publish), PublishWhat()));
  }
  /// A zero-crossing function: the simulator locates the time where `guard`
  /// crosses zero in `direction` and then calls `handler(context)`.
  template <class H>
  void DeclareWitnessFunction(std::string name, CrossingDirection direction, WitnessGuard guard, H&& handler) {
    ContextHandler h = internal::StatusHandler<Context&>(std::forward<H>(handler), WitnessWhat(name));
    AddWitnessFunction(std::move(name), direction, std::move(guard), std::move(h), nullptr, {});
  }
  /// The same for a guard that reads only the inputs `reads` (and the cache
  /// entries `caches`; Feedthrough::None() for a guard on state and time):
  /// before calling the guards, the simulator then evaluates only what those
  /// depend on, not everything upstream of the block (its guards run at every
  /// step). As with a port's feedthrough, the declaration is trusted: an input
  /// the guard reads but does not declare holds the last evaluation's value.
  template <class H>
  void DeclareWitnessFunction(std::string name, CrossingDirection direction, Feedthrough reads, WitnessGuard guard,
                              H&& handler, std::vector<CacheIndex> caches = {}) {
    ContextHandler h = internal::StatusHandler<Context&>(std::forward<H>(handler), WitnessWhat(name));
    AddWitnessFunction(std::move(name), direction, std::move(guard), std::move(h), &reads, std::move(caches));
  }
  /// A witness that only locates a switch: the simulator ends a step where
  /// `guard` (reading only the inputs `reads`) crosses zero in `direction`,
  /// and its handler does nothing (for a block whose output, or its slope,
  /// jumps with its input: a saturation's corner, a sign's zero).
  void DeclareSwitchWitness(std::string name, CrossingDirection direction, Feedthrough reads, WitnessGuard guard);
  /// DeclareSwitchWitness on entry `entry` of input `u` crossing `level`
  /// (g = u[entry] - level, both directions).
  void DeclareInputLevelWitness(std::string name, InputPortIndex u, int entry, double level);
  /// Runs once before the first step, in schedule order (upstream blocks'
  /// outputs are already valid), for example to start a filter at rest on its input.
  template <class F>
  void DeclareInitializationEvent(F&& handler) {
    AddInitializationEvent(
        internal::StatusHandler<Context&>(std::forward<F>(handler), "DeclareInitializationEvent: system '" + name() +
                                                                     "': the handler"));
  }
  /// Known times where an output is not smooth: the simulator stops exactly
  /// there and restarts the integrator.
  void DeclareTimeBreakpoints(std::vector<double> times);

 private:
  friend class internal::LeafSystemAccess;
  struct NumericParameter {
    std::string name;
    Vector default_value;
  };
  struct CacheEntry {
    std::string name;
    std::vector<InputPortIndex> inputs;  // inputs it reads, directly or through `caches`
    std::vector<CacheIndex> caches;      // cache entries it reads, with theirs, ascending
    std::any model;                      // copied into each context: the storage
    std::function<void(const Context&, void* value)> calc;
    void* (*value_in)(std::any&);        // the value inside a std::any made from `model`
    const void* type;                    // internal::TypeTag<T>()
  };
  struct Witness {
    WitnessGuard guard;
    ContextHandler handler;  // may change discrete state or reset continuous state
  };

  /// Blocks with continuous state override this.
  virtual void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const;

  void AddPeriodicDiscreteUpdate(double period, double offset, DiscreteUpdateFn update);
  void AddPublish(double period, double offset, bool per_step, ContextHandler publish);
  void AddWitnessFunction(std::string name, CrossingDirection direction, WitnessGuard guard, ContextHandler handler,
                          const Feedthrough* reads, std::vector<CacheIndex> caches);
  void AddInitializationEvent(ContextHandler handler);
  std::string UpdateWhat() const;
  std::string PublishWhat() const;
  std::string WitnessWhat(const std::string& witness) const;

  CacheIndex AddCacheEntry(std::string name, Feedthrough inputs, std::vector<CacheIndex> caches, std::any model,
                           std::function<void(const Context&, void*)> calc, void* (*value_in)(std::any&),
                           const void* type);
  /// `name`, or "y<k>" for the next port k when it is empty.
  std::string OutputPortName(std::string name) const;
  void SetMemberCalc(OutputPortIndex index, void (LeafSystem::*calc)(const Context&, VectorRef) const);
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
  /// Before a handler runs on `context` (CalcDiscreteUpdate, ...): the
  /// block's inputs and cache entries computed.
  void PrepareForEvent(const Context& context) const;

  void DoCalcAllOutputs(const Context& context) const final;
  void DoCalcOutputsNotNeededByDerivatives(const Context& context) const final { DoCalcAllOutputs(context); }
  void DoCalcOutputsNeededByWitnesses(const Context& context) const final { DoCalcAllOutputs(context); }
  void DoCalcOutput(const Context& context, OutputPortIndex index, VectorRef out) const final;
  void DoCalcAllTimeDerivatives(const Context& context, VectorRef derivatives) const final;

  Vector default_xc_;
  std::vector<std::string> xc_names_;
  Vector default_xd_;
  std::vector<NumericParameter> parameters_;
  std::vector<std::any> abstract_models_;
  std::vector<EventTiming> update_timings_;
  std::vector<DiscreteUpdateFn> updates_;
  std::vector<EventTiming> publish_timings_;
  std::vector<ContextHandler> publishes_;
  std::vector<WitnessDeclaration> witness_declarations_;
  std::vector<Witness> witnesses_;
  std::vector<ContextHandler> init_events_;
  std::vector<double> breakpoints_;
  std::vector<CacheEntry> caches_;
};

}  // namespace blockwork
