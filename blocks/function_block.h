// FunctionBlock: a stateless block computing y = f(t, u) with a user function.
//
//   input ports:  u (size m; no input port when m = 0)
//   output ports: y (size p), Feedthrough::On({u}) if declared direct
//                 feedthrough, else Feedthrough::None
//   state:        none
//   parameters:   f (fixed), sizes, direct_feedthrough (fixed)
//   equation:     y = f(t, u)
//
// f writes into y (sized p) and should not allocate. The feedthrough must
// be declared: with direct_feedthrough = false the block promises that y
// does not depend on u in the same evaluation, and f is then given an
// empty u (size 0) so it cannot read a value that is not computed yet.
//
//   throws: m < 0, p <= 0, empty function
// Spec: issue 2, "Primitive blocks"; issue 5 item 5 (Van der Pol from primitives).
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <functional>
#include <string>

namespace blockwork {

class FunctionBlock final : public LeafSystem {
 public:
  using Function = std::function<void(double t, ConstVectorMap u, VectorRef y)>;

  FunctionBlock(int input_size, int output_size, Function f, bool direct_feedthrough,
                std::string name = "function");

  /// Invalid (is_valid() false) when input_size is 0.
  InputPortIndex u() const { return u_; }
  OutputPortIndex y() const { return y_; }
  int input_size() const { return input_size_; }
  int output_size() const { return output_size_; }
  bool direct_feedthrough() const { return direct_feedthrough_; }

 private:
  void CalcY(const Context& context, VectorRef y) const;

  int input_size_, output_size_;
  Function f_;
  bool direct_feedthrough_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
