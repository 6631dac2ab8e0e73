// Small blocks for the framework tests (kept here so framework tests do not
// depend on the blocks library).
#pragma once

#include <blockwork/framework/leaf_system.h>

namespace blockwork::test {

/// y = k u (feedthrough).
class TestGain : public LeafSystem {
 public:
  TestGain(std::string name, int n, double k) : LeafSystem(std::move(name)), k_(k) {
    u_ = DeclareInputPort("", n);
    DeclareVectorOutputPort("", n, Feedthrough::On({u_}), &TestGain::CalcY);
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = k_ * c.input(u_); }
  InputPortIndex u_;
  double k_;
};

/// ẋ = a x + u, y = x (no feedthrough).
class TestLag : public LeafSystem {
 public:
  TestLag(std::string name, int n, double a, double x0 = 1.0) : LeafSystem(std::move(name)), a_(a) {
    u_ = DeclareInputPort("u", n);
    DeclareVectorOutputPort("y", n, Feedthrough::None(), &TestLag::CalcY);
    DeclareContinuousState(Vector::Constant(n, x0));
  }

 private:
  void CalcY(const Context& c, VectorRef y) const { y = c.continuous_state(); }
  void DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const override {
    xdot = a_ * c.continuous_state() + c.input(u_);
  }
  InputPortIndex u_;
  double a_;
};

/// Two inputs, two outputs: y0 = u0 (feedthrough), y1 = constant (none).
class TestSplit : public LeafSystem {
 public:
  explicit TestSplit(std::string name) : LeafSystem(std::move(name)) {
    auto u0 = DeclareInputPort("", 1);
    DeclareInputPort("", 1);
    DeclareVectorOutputPort("", 1, Feedthrough::On({u0}), [u0](const Context& c, VectorRef y) { y = c.input(u0); });
    DeclareVectorOutputPort("", 1, Feedthrough::None(), [](const Context&, VectorRef y) { y(0) = 3.0; });
  }
};

}  // namespace blockwork::test
