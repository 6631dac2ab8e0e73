// ZeroOrderHold: samples its input periodically and holds it.
//
//   input ports:  u (size n)
//   output ports: y (size n), Feedthrough::None (the output is the state,
//                 so a ZOH breaks algebraic loops)
//   state:        discrete x (size n), default initial_value (zeros): the
//                 output before the first sample when offset > 0
//   parameters:   period > 0, offset >= 0 (fixed)
//   equations:    at t_k = offset + k*period, k = 0, 1, ...:  x <- u(t_k)
//                 y = x
//   throws:       size <= 0, period <= 0, offset < 0, initial value of the
//                 wrong size
// Spec: issue 2, "Primitive blocks".
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

class ZeroOrderHold final : public LeafSystem {
 public:
  ZeroOrderHold(int size, double period, double offset = 0.0, std::string name = "zoh");
  ZeroOrderHold(const Vector& initial_value, double period, double offset = 0.0,
                std::string name = "zoh");

  InputPortIndex u() const { return u_; }
  OutputPortIndex y() const { return y_; }
  double period() const { return period_; }
  double offset() const { return offset_; }

 private:
  void Init(const Vector& initial_value);
  void CalcY(const Context& context, VectorRef y) const;
  void Update(const Context& context, VectorRef next) const;

  double period_, offset_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
