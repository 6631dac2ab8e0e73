// TimeFunctionSource: a source whose output is a given function of time.
//
//   input ports:  none
//   output ports: y (size n), Feedthrough::None
//   state:        none
//   parameters:   the function (fixed at construction), optional breakpoints
//   equation:     y = f(t)
//
// Two forms of f:
//   * Vector f(double t): convenient; the returned size is checked at every
//     evaluation and a wrong size throws, naming the block and port. The
//     returned Vector is a heap allocation on every call, so prefer
//   * void f(double t, VectorRef y): writes into the output buffer (sized n)
//     and allocates nothing.
// `breakpoints` are times where f is not smooth (steps, ramps' corners); the
// simulator stops exactly there instead of integrating across them.
//
//   throws: size <= 0, empty function, non-finite breakpoints
// Spec: issue 2, "Primitive blocks".
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <functional>
#include <string>
#include <vector>

namespace blockwork {

class TimeFunctionSource final : public LeafSystem {
 public:
  using ReturningFunction = std::function<Vector(double t)>;
  using WritingFunction = std::function<void(double t, VectorRef y)>;

  TimeFunctionSource(int size, ReturningFunction f, std::string name = "source",
                     std::vector<double> breakpoints = {});
  TimeFunctionSource(int size, WritingFunction f, std::string name = "source",
                     std::vector<double> breakpoints = {});

  OutputPortIndex y() const { return y_; }
  int size() const { return size_; }

 private:
  void Init(std::vector<double> breakpoints);
  void CalcReturning(const Context& context, VectorRef y) const;
  void CalcWriting(const Context& context, VectorRef y) const;
  [[noreturn]] void ThrowWrongSize(double t, long returned) const;

  int size_;
  ReturningFunction returning_;
  WritingFunction writing_;
  OutputPortIndex y_;
};

}  // namespace blockwork
