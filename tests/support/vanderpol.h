// Van der Pol oscillator, x1' = x2, x2' = mu (1 - x1^2) x2 - x1, x(0) = [2, 0],
// twice: built from primitive blocks (the benchmarked diagram) and as one
// flat LeafSystem (the baseline). Both evaluate the same expression in the
// same order, mu * ((1 - x1*x1) * x2) - x1, so their results agree to the
// last bit and a simulation takes the same steps through either.
// Used by benchmarks/vanderpol_bench.cc, tests/perf_checks/ and tests/blocks/van_der_pol_test.cc.
#pragma once

#include <blockwork/blocks/adder.h>
#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/blocks/integrator.h>
#include <blockwork/blocks/product.h>
#include <blockwork/framework/diagram_builder.h>

#include <memory>
#include <string>

namespace blockwork::test {

/// Reference final states (docs/performance.md §5): x(20) for mu = 1, x(3000) for mu = 1000.
struct VanDerPolReference {
  double mu, t_final, x1, x2;
};
inline constexpr VanDerPolReference kVanDerPolMu1{1.0, 20.0, 2.008150, -0.042509};
inline constexpr VanDerPolReference kVanDerPolMu1000{1000.0, 3000.0, -1.510607, 0.001178};

/// The diagram: integrators x1, x2; x1*x1 (Product); 1 - x1^2 (Constant and
/// Adder); (1 - x1^2) x2 (Product); mu (Gain); x2' = mu(...) - x1 (Adder).
/// Leaf order puts x1 before x2, so the state vector is [x1, x2].
inline std::unique_ptr<Diagram> BuildVanDerPolDiagram(double mu) {
  DiagramBuilder b("vdp");
  Vector x10(1), x20(1);
  x10 << 2.0;
  x20 << 0.0;
  auto* x1 = b.AddSystem<Integrator>(x10, "x1");
  auto* x2 = b.AddSystem<Integrator>(x20, "x2");
  auto* one = b.AddSystem<Constant>(1.0, "one");
  auto* sq = b.AddSystem<Product>(1, "x1_squared");
  auto* damp = b.AddSystem<Adder>("+-", 1, "one_minus_x1_squared");
  auto* prod = b.AddSystem<Product>(1, "times_x2");
  auto* k = b.AddSystem<Gain>(mu, 1, "mu");
  auto* sum = b.AddSystem<Adder>("+-", 1, "x2_dot");
  b.Connect(x2->get_output_port(), x1->get_input_port());
  b.Connect(x1->get_output_port(), sq->get_input_port(sq->u0()));
  b.Connect(x1->get_output_port(), sq->get_input_port(sq->u1()));
  b.Connect(one->get_output_port(), damp->get_input_port(damp->u(0)));
  b.Connect(sq->get_output_port(), damp->get_input_port(damp->u(1)));
  b.Connect(damp->get_output_port(), prod->get_input_port(prod->u0()));
  b.Connect(x2->get_output_port(), prod->get_input_port(prod->u1()));
  b.Connect(prod->get_output_port(), k->get_input_port());
  b.Connect(k->get_output_port(), sum->get_input_port(sum->u(0)));
  b.Connect(x1->get_output_port(), sum->get_input_port(sum->u(1)));
  b.Connect(sum->get_output_port(), x2->get_input_port());
  b.ExportOutput(x1->get_output_port(), "x1");
  b.ExportOutput(x2->get_output_port(), "x2");
  return b.Build();
}

/// The baseline: the same ODE as one leaf with a 2-vector state.
class VanDerPolLeaf final : public LeafSystem {
 public:
  explicit VanDerPolLeaf(double mu) : LeafSystem("vdp_flat"), mu_(mu) {
    Vector x0(2);
    x0 << 2.0, 0.0;
    DeclareContinuousState(x0);
    DeclareVectorOutputPort("x", 2, Feedthrough::None(), &VanDerPolLeaf::CalcX);
  }

 private:
  void CalcX(const Context& c, VectorRef y) const { y = c.continuous_state(); }
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    const double x1 = c.continuous_state()[0], x2 = c.continuous_state()[1];
    xdot[0] = x2;
    xdot[1] = mu_ * ((1.0 - x1 * x1) * x2) - x1;
  }
  double mu_;
};

}  // namespace blockwork::test
