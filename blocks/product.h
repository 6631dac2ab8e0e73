// Product: entrywise product of two inputs of equal size.
//
//   input ports:  u0, u1 (size n each)
//   output ports: y (size n), Feedthrough::All
//   state:        none
//   equation:     y_i = u0_i * u1_i
//   throws:       size <= 0
// Spec: issue 2, "Primitive blocks"; issue 5 item 5 (Van der Pol from primitives).
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

class Product final : public LeafSystem {
 public:
  explicit Product(int size, std::string name = "product");

  InputPortIndex u0() const { return u0_; }
  InputPortIndex u1() const { return u1_; }
  OutputPortIndex y() const { return y_; }
  int size() const { return size_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  int size_;
  InputPortIndex u0_, u1_;
  OutputPortIndex y_;
};

}  // namespace blockwork
