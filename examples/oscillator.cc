// The README's example, compiled and run by the test suite (ctest
// readme_example): a block written by hand, a position feedback gain from the block library,
// a diagram, a simulation. Prints the final state; exits non-zero if it is
// not the (undamped) oscillator's closed form.
#include <blockwork/blocks/gain.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include <cmath>
#include <iostream>

using namespace blockwork;

// A mass on a spring: state [x, v], input force f, output position x.
class Oscillator : public LeafSystem {
 public:
  explicit Oscillator(double k) : LeafSystem("osc"), k_(k) {
    f_ = DeclareInputPort("f", 1);
    DeclareContinuousState(Vector::Unit(2, 0));           // x(0) = 1, v(0) = 0
    DeclareVectorOutputPort("x", 1, Feedthrough::None(),  // reads no input directly
        [](const Context& c, VectorRef y) { y(0) = c.continuous_state()(0); });
  }
 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    const auto x = c.continuous_state();
    xdot << x(1), -k_ * x(0) + c.input(f_)(0);
  }
  InputPortIndex f_;
  double k_;
};

int main() {
  DiagramBuilder builder("loop");
  auto* osc = builder.AddSystem<Oscillator>(4.0);
  auto* feedback = builder.AddSystem<Gain>(-0.5, 1, "feedback");   // blocks/gain.h
  builder.Connect(osc->get_output_port("x"), feedback->get_input_port());
  builder.Connect("feedback.y", "osc.f");                        // or by name
  auto diagram = builder.Build();          // checks sizes, loops, unconnected inputs
  Simulator sim(*diagram);                 // CVODE BDF by default
  sim.AdvanceTo(10.0);
  std::cout << sim.get_context().continuous_state().transpose() << "\n";
  // The gain feeds back position (x'' = -4.5 x): x(t) = cos(w t), v(t) =
  // -w sin(w t), w = sqrt(4.5). At the default rtol 1e-6 the errors at t = 10
  // are 9e-6 and 5e-5; the bounds allow about twice that.
  const double w = std::sqrt(4.5);
  const auto x = sim.get_context().continuous_state();
  const bool ok = std::abs(x(0) - std::cos(w * 10.0)) < 2e-5 && std::abs(x(1) + w * std::sin(w * 10.0)) < 1e-4;
  return ok ? 0 : 1;
}
