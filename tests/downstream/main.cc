// Downstream use of an installed blockwork: a block written here, a diagram,
// a simulation checked against its closed form. Exit status 0 on success.
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include <cmath>
#include <cstdio>

using namespace blockwork;

// ẋ = −x, y = x.
class Decay : public LeafSystem {
 public:
  Decay() : LeafSystem("decay") {
    DeclareContinuousState(Vector::Ones(1));
    DeclareVectorOutputPort("x", 1, Feedthrough::None(),
                            [](const Context& c, VectorRef y) { y = c.continuous_state(); });
  }

 private:
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override { xdot = -c.continuous_state(); }
};

int main() {
  DiagramBuilder builder("downstream");
  auto* decay = builder.AddSystem<Decay>();
  builder.ExportOutput(decay->get_output_port(), "x");
  auto diagram = builder.Build();
  SimulatorConfig config;
  config.rtol = 1e-10;
  config.atol = 1e-12;
  Simulator sim(*diagram, config);
  sim.AdvanceTo(1.0);
  const double x = diagram->get_output_port("x").Eval(sim.get_context())(0);
  const double err = std::abs(x - std::exp(-1.0));
  std::printf("x(1) = %.12f, error %.3g\n", x, err);
  return err < 1e-7 ? 0 : 1;
}
