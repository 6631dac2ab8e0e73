// Gain: y = K u, with K a matrix or a scalar.
//
//   input ports:  u (size m)
//   output ports: y (size p), Feedthrough::On({u})
//   state:        none
//   parameters:   "gain" (numeric): the p x m matrix K stored column-major
//                 (p*m numbers), or for the scalar form the single number k.
//                 It lives in the context, so a parameter sweep changes it
//                 without rebuilding the diagram (see SetGain).
//   equation:     y = K u   (scalar form: y = k u, m = p = size)
//   throws:       empty matrix, size <= 0, non-finite gain, SetGain with the
//                 wrong shape
// Spec: issue 2, "Primitive blocks".
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

class Gain final : public LeafSystem {
 public:
  /// Matrix gain: input size K.cols(), output size K.rows().
  explicit Gain(const Matrix& K, std::string name = "gain");
  /// Scalar gain k on a vector of `size` entries (stores one number, not k*I).
  Gain(double k, int size, std::string name = "gain");

  InputPortIndex u() const { return u_; }
  OutputPortIndex y() const { return y_; }
  ParameterIndex gain_parameter() const { return gain_; }
  bool is_scalar() const { return scalar_; }
  int input_size() const { return cols_; }
  int output_size() const { return rows_; }

  /// `context`: this block's own context or a root context containing it.
  /// The gain in `context` as a p x m matrix (k*I for the scalar form). Allocates.
  Matrix GetGain(const Context& context) const;
  /// Sets the matrix form's K (shape p x m) or the scalar form's k (1 x 1).
  void SetGain(Context& context, const Matrix& K) const;

 private:
  void CalcY(const Context& context, VectorRef y) const;

  bool scalar_;
  int rows_, cols_;
  ParameterIndex gain_;
  InputPortIndex u_;
  OutputPortIndex y_;
};

}  // namespace blockwork
