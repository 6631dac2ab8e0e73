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
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork {

/// y = K u: a constant matrix gain, or a scalar one (ports and equations above).
class Gain final : public LeafSystem {
 public:
  /// Matrix gain: input size K.cols(), output size K.rows(). Throws
  /// blockwork::Error for an empty K or a non-finite entry.
  explicit Gain(const Matrix& K, std::string name = "gain");
  /// Scalar gain k on a vector of `size` entries (stores one number, not k*I).
  /// Throws for size <= 0 or a non-finite k.
  Gain(double k, int size, std::string name = "gain");

  /// The input u (size m).
  InputPortIndex u() const { return u_; }
  /// The output y = K u (size p; feeds through from u).
  OutputPortIndex y() const { return y_; }
  /// The "gain" parameter: K column-major, or the scalar form's one number.
  ParameterIndex gain_parameter() const { return gain_; }
  /// True for the scalar form (y = k u).
  bool is_scalar() const { return scalar_; }
  /// The gain the block was built with (a context may hold another), in
  /// SetGain's shape: K (p x m), or the scalar form's k (1 x 1). A view.
  Eigen::Map<const Matrix> default_gain() const {
    const Vector& stored = default_numeric_parameter(gain_);  // column-major, as Matrix
    return scalar_ ? Eigen::Map<const Matrix>(stored.data(), 1, 1)
                   : Eigen::Map<const Matrix>(stored.data(), rows_, cols_);
  }
  /// m, the size of u.
  int input_size() const { return cols_; }
  /// p, the size of y.
  int output_size() const { return rows_; }

  /// The gain in `context` as a p x m matrix (k*I for the scalar form). Allocates.
  /// `context`: this block's own context or a root context containing it
  /// (throws blockwork::Error otherwise).
  Matrix GetGain(const Context& context) const;
  /// Sets the matrix form's K (shape p x m) or the scalar form's k (1 x 1) in
  /// `context` (own or root). Throws blockwork::Error for another shape.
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
