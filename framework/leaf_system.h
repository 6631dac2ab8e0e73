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
// Evaluation reads the context only; the block itself holds no changing data.
#pragma once

#include "framework/context.h"
#include "framework/system.h"
#include "framework/types.h"

#include <any>
#include <functional>
#include <string>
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
  struct WitnessFunction {
    std::string name;
    CrossingDirection direction;
    WitnessGuard guard;
    ContextHandler handler;  // may change discrete state or reset continuous state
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
  /// inputs `calc` reads directly.
  OutputPortIndex DeclareVectorOutputPort(std::string name, int size, Feedthrough feedthrough,
                                          OutputCalc calc);
  template <class S>
  OutputPortIndex DeclareVectorOutputPort(std::string name, int size, Feedthrough feedthrough,
                                          void (S::*calc)(const Context&, VectorRef) const) {
    const S* self = static_cast<const S*>(this);
    return DeclareVectorOutputPort(std::move(name), size, std::move(feedthrough),
                                   [self, calc](const Context& c, VectorRef y) { (self->*calc)(c, y); });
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

  void DoEvalAllOutputs(const Context& context) const final;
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
};

}  // namespace blockwork
