// Product: entrywise product of two inputs of equal size.
//
//   input ports:  u0, u1 (size n each)
//   output ports: y (size n), Feedthrough::All
//   state:        none
//   equation:     y_i = u0_i * u1_i
//   throws:       size <= 0
// Used by Van der Pol from primitive blocks (docs/performance.md §5).
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y_i = u0_i * u1_i: the entrywise product of two inputs (ports and equation above).
class Product final : public LeafSystem {
 public:
  /// Inputs and output of `size` entries; throws blockwork::Error for size <= 0.
  explicit Product(int size, std::string name = "product");

  /// The first factor u0 (size n).
  InputPortIndex u0() const { return u0_; }
  /// The second factor u1 (size n).
  InputPortIndex u1() const { return u1_; }
  /// The output y, the entrywise product (feeds through from both inputs).
  OutputPortIndex y() const { return y_; }
  /// The size n of u0, u1 and y.
  int size() const { return size_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  int size_;
  InputPortIndex u0_, u1_;
  OutputPortIndex y_;
};

}  // namespace blockwork
