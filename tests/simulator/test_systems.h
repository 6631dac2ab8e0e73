// Small blocks used only by the simulator tests (the primitive block library
// is tested on its own; these keep the simulator tests independent of it).
#pragma once

#include <blockwork/framework/diagram.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/leaf_system.h>
#include <blockwork/framework/simulator.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace blockwork::simtest {

/// xdot = A x (+ B u when has_input); y = x. Counts derivative evaluations.
class LinearOde : public LeafSystem {
 public:
  LinearOde(std::string name, Matrix a, Vector x0, bool has_input = false,
            std::vector<std::string> state_names = {})
      : LeafSystem(std::move(name)), a_(std::move(a)) {
    if (has_input) u_ = DeclareInputPort("u", static_cast<int>(x0.size()));
    DeclareContinuousState(x0, std::move(state_names));
    DeclareVectorOutputPort("y", static_cast<int>(x0.size()), Feedthrough::None(), &LinearOde::CalcY);
  }
  long derivative_calls() const { return calls_.load(std::memory_order_relaxed); }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.continuous_state(); }
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    calls_.fetch_add(1, std::memory_order_relaxed);
    xdot.noalias() = a_ * c.continuous_state();
    if (u_.is_valid()) xdot += c.input(u_);
  }
  Matrix a_;
  InputPortIndex u_;
  // Test instrumentation; atomic because simulators in several threads may
  // share one LinearOde (a block's own members are shared by its contexts).
  mutable std::atomic<long> calls_{0};
};

/// xdot = u; y = x.
class TestIntegrator : public LeafSystem {
 public:
  TestIntegrator(std::string name, int n, double x0 = 0.0) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort("u", n);
    DeclareContinuousState(Vector::Constant(n, x0));
    DeclareVectorOutputPort("y", n, Feedthrough::None(), &TestIntegrator::CalcY);
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.continuous_state(); }
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override { xdot = c.input(u_); }
  InputPortIndex u_;
};

/// y = k u.
class TestGain : public LeafSystem {
 public:
  TestGain(std::string name, int n, double k) : LeafSystem(std::move(name)), k_(k) {
    u_ = DeclareInputPort("u", n);
    DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &TestGain::CalcY);
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = k_ * c.input(u_); }
  double k_;
  InputPortIndex u_;
};

/// A source y = f(t) with optional declared breakpoints.
class TimeSource : public LeafSystem {
 public:
  TimeSource(std::string name, std::function<double(double)> f, std::vector<double> breakpoints = {})
      : LeafSystem(std::move(name)), f_(std::move(f)) {
    DeclareVectorOutputPort("y", 1, Feedthrough::None(), &TimeSource::CalcY);
    if (!breakpoints.empty()) DeclareTimeBreakpoints(std::move(breakpoints));
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y[0] = f_(c.time()); }
  std::function<double(double)> f_;
};

/// x[k+1] = a x[k] + b at t = offset + k * period; y = x.
class DiscreteAffine : public LeafSystem {
 public:
  DiscreteAffine(std::string name, double a, double b, double x0, double period, double offset = 0.0)
      : LeafSystem(std::move(name)), a_(a), b_(b) {
    DeclareDiscreteState(Vector::Constant(1, x0));
    DeclareVectorOutputPort("y", 1, Feedthrough::None(), &DiscreteAffine::CalcY);
    DeclarePeriodicDiscreteUpdate(period, offset, &DiscreteAffine::Update);
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.discrete_state(); }
  void Update(const Context& c, VectorRef next) const { next[0] = a_ * c.discrete_state()[0] + b_; }
  double a_, b_;
};

/// Discrete sample-and-hold of its input: x := u at every sample; y = x.
class TestSampler : public LeafSystem {
 public:
  TestSampler(std::string name, double period, double offset = 0.0) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort("u", 1);
    DeclareDiscreteState(Vector::Zero(1));
    DeclareVectorOutputPort("y", 1, Feedthrough::None(), &TestSampler::CalcY);
    DeclarePeriodicDiscreteUpdate(period, offset, &TestSampler::Update);
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.discrete_state(); }
  void Update(const Context& c, VectorRef next) const { next = c.input(u_); }
  InputPortIndex u_;
};

/// Ball: state (h, v), hdot = v, vdot = -g; witness on h falling, handler
/// v := -e v. Records impact times.
class BouncingBall : public LeafSystem {
 public:
  BouncingBall(double h0, double g, double e) : LeafSystem("ball"), g_(g), e_(e) {
    impacts_.reserve(64);  // the handler must not allocate (allocation test)
    DeclareContinuousState((Vector(2) << h0, 0.0).finished(), {"h", "v"});
    DeclareVectorOutputPort("y", 2, Feedthrough::None(), &BouncingBall::CalcY);
    DeclareWitnessFunction(
        "ground", CrossingDirection::kFalling, [](const Context& c) { return c.continuous_state()[0]; },
        [this](Context& c) {
          impacts_.push_back(c.time());
          c.get_mutable_continuous_state()[1] *= -e_;
        });
  }
  const std::vector<double>& impacts() const { return impacts_; }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.continuous_state(); }
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    xdot[0] = c.continuous_state()[1];
    xdot[1] = -g_;
  }
  double g_, e_;
  std::vector<double> impacts_;  // test instrumentation only
};

/// First-order lag x' = (u - x) / tau that starts at rest on its input.
class LagStartingOnInput : public LeafSystem {
 public:
  LagStartingOnInput(std::string name, double tau) : LeafSystem(std::move(name)), tau_(tau) {
    u_ = DeclareInputPort("u", 1);
    DeclareContinuousState(Vector::Zero(1));
    DeclareVectorOutputPort("y", 1, Feedthrough::None(), &LagStartingOnInput::CalcY);
    DeclareInitializationEvent(
        [this](Context& c) { c.get_mutable_continuous_state() = c.input(u_); });
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.continuous_state(); }
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    xdot = (c.input(u_) - c.continuous_state()) / tau_;
  }
  double tau_;
  InputPortIndex u_;
};

/// Records (t, input) at a fixed period, or after every step (period 0).
class Recorder : public LeafSystem {
 public:
  Recorder(std::string name, int n, double period) : LeafSystem(std::move(name)) {
    u_ = DeclareInputPort("u", n);
    auto record = [this](Context& c) {
      times_.push_back(c.time());
      values_.push_back(c.input(u_));
    };
    if (period > 0) DeclarePeriodicPublish(period, 0.0, record);
    else DeclarePerStepPublish(record);
  }
  const std::vector<double>& times() const { return times_; }
  const std::vector<Vector>& values() const { return values_; }

 private:
  InputPortIndex u_;
  std::vector<double> times_;  // test instrumentation only
  std::vector<Vector> values_;
};

/// A diagram "source -> recorder" style helper: the system `plant` with its
/// output y recorded at `period` (0: every step). Returns the diagram; the
/// raw pointers stay valid while it lives.
struct Recorded {
  std::unique_ptr<Diagram> diagram;
  const Recorder* recorder{nullptr};
};

inline Recorded WithRecorder(std::unique_ptr<LeafSystem> plant, double period) {
  DiagramBuilder b("recorded");
  const int n = plant->get_output_port(std::string("y")).size();
  auto* p = b.AddSystem(std::move(plant));
  auto* r = b.AddSystem(std::make_unique<Recorder>("recorder", n, period));
  b.Connect(p->get_output_port(std::string("y")), r->get_input_port(std::string("u")));
  Recorded out;
  out.recorder = r;
  out.diagram = b.Build();
  return out;
}

inline const IntegratorKind kAllIntegrators[] = {IntegratorKind::kCvodeBdf, IntegratorKind::kCvodeAdams,
                                                 IntegratorKind::kArkodeErk, IntegratorKind::kArkodeEsdirk};

}  // namespace blockwork::simtest
