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
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <functional>
#include <string>
#include <vector>

namespace blockwork {

/// y = f(t): a source computed by a function of time (forms of f above).
class TimeFunctionSource final : public LeafSystem {
 public:
  /// Returns f(t); must return `size` entries (checked at every evaluation). Allocates per call.
  using ReturningFunction = std::function<Vector(double t)>;
  /// Writes f(t) into y (sized n); allocates nothing.
  using WritingFunction = std::function<void(double t, VectorRef y)>;

  /// The returning form. Throws blockwork::Error for size <= 0, an empty
  /// `f` or a non-finite breakpoint; evaluating y throws, naming the block
  /// and port, when f returns another size.
  TimeFunctionSource(int size, ReturningFunction f, std::string name = "source",
                     std::vector<double> breakpoints = {});
  /// The writing form. Throws for size <= 0, an empty `f` or a non-finite breakpoint.
  TimeFunctionSource(int size, WritingFunction f, std::string name = "source",
                     std::vector<double> breakpoints = {});

  /// The output y = f(t) (no inputs).
  OutputPortIndex y() const { return y_; }
  /// The output size n.
  int size() const { return size_; }
  /// The writing form's f (empty for the returning form): a caller can ask
  /// it for its target, as IsClock (blocks/sources/clock.h) does.
  const WritingFunction& writing_function() const { return writing_; }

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
