// FunctionBlock: a stateless block computing y = f(t, u) with a user function.
//
//   input ports:  u (size m; no input port when m = 0)
//   output ports: y (size p), Feedthrough::On({u}) if declared direct
//                 feedthrough, else Feedthrough::None
//   state:        none
//   parameters:   f, m, p, direct_feedthrough (all fixed at construction)
//   equation:     y = f(t, u)
//
// f writes y into `Vector& y`, a vector the context owns (a cache entry made
// with size p in every context), and must leave it of size p. Writing p
// entries (y[i] = ..., y = expression of size p, y = a Vector of size p)
// reuses the storage and allocates nothing. The size is checked after every
// call, in every build type: a write of another size (y.resize(q),
// y = a vector of size q) throws instead of being cut off or read past its
// end. A language binding fills y by assigning the callable's result to it
// (y = result), so a wrong-sized result is caught by the same check.
//
// The feedthrough must be declared: with direct_feedthrough = false the
// block promises that y does not depend on u in the same evaluation, and f
// is then given an empty u (size 0) so it cannot read a value that is not
// computed yet.
//
//   throws: at construction, m < 0, p <= 0, an empty function; at
//           evaluation, a write of the wrong size: "FunctionBlock 'f': the
//           function wrote an output of size 3; expected 2 (at t = 0.5)"
//           (the cache value is then reset to p NaNs); whatever f throws.
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <functional>
#include <string>

namespace blockwork {

/// y = f(t, u) with a user function, stateless (ports, feedthrough and errors above).
class FunctionBlock final : public LeafSystem {
 public:
  /// Writes y = f(t, u) into `y` (size p on entry; it must stay size p).
  using Function = std::function<void(double t, ConstVectorMap u, Vector& y)>;

  /// m = input_size (0: no input port), p = output_size. Throws
  /// blockwork::Error for m < 0, p <= 0 or an empty `f`.
  FunctionBlock(int input_size, int output_size, Function f, bool direct_feedthrough,
                std::string name = "function");

  /// Invalid (is_valid() false) when input_size is 0.
  InputPortIndex u() const { return u_; }
  /// The output y (size p); evaluating it throws if f writes another size.
  OutputPortIndex y() const { return y_; }
  /// m, the size of u (0: no input port).
  int input_size() const { return input_size_; }
  /// p, the size of y.
  int output_size() const { return output_size_; }
  /// Whether y reads u in the same evaluation (else f is given an empty u).
  bool direct_feedthrough() const { return direct_feedthrough_; }

 private:
  void CalcValue(const Context& context, Vector& y) const;
  void CalcY(const Context& context, VectorRef y) const;
  [[noreturn]] void ThrowWrongSize(double t, Vector& y) const;

  int input_size_, output_size_;
  Function f_;
  bool direct_feedthrough_;
  InputPortIndex u_;
  CacheIndex value_;
  OutputPortIndex y_;
};

}  // namespace blockwork
