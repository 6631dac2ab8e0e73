// TransferFunction: a SISO proper rational transfer function, continuous
// H(s) or discrete H(z) (Simulink's Transfer Fcn and Discrete Transfer Fcn;
// Drake builds the same from a symbolic TransferFunction).
//
//   input ports:  u (size 1)
//   output ports: y (size 1), Feedthrough::On({u}) when the function is
//                 biproper (deg num = deg den, D != 0), else Feedthrough::None
//   state:        the controllable canonical realization's x (size N =
//                 deg den): continuous, or discrete [x[k]; x[k+1]] (size
//                 2N) when period > 0 (as LinearSystem); none when N = 0
//   parameters:   num = [b_0, ..., b_M], den = [a_0, ..., a_N], descending
//                 powers of s (or z), finite; a_0 != 0; M <= N after leading
//                 zeros of num are dropped (proper); N <= 1024 (A is N x N,
//                 at most limits::kMaxVectorSize entries); period: 0
//                 (continuous) or finite > 0 (discrete, updates at k*period)
//   equations:    normalized by a_0 and num padded with leading zeros to N+1
//                 entries b_0..b_N:
//                   H = (b_0 s^N + ... + b_N) / (s^N + a_1 s^(N-1) + ... + a_N)
//                     = D + (c_1 s^(N-1) + ... + c_N) / den,
//                   D = b_0 (the caller's leading num coefficient over a_0
//                   when deg num = deg den; 0 when strictly proper),
//                   c_i = b_i - b_0 a_i;
//                 realized in controllable canonical form (MATLAB's tf2ss):
//                   A = [-a_1 -a_2 ... -a_N; 1 0 ... 0; 0 1 ... 0; ...; 0 ... 1 0]
//                   B = [1; 0; ...; 0],  C = [c_1 ... c_N],  D = b_0
//                 and then exactly a LinearSystem (zero initial state): the
//                 step response of 1/(s+1) is 1 - e^-t; a discrete one
//                 follows the difference equation y[k] = -a_1 y[k-1] - ... -
//                 a_N y[k-N] + b_0 u[k] + ... + b_N u[k-N] sample by sample.
//   throws:       empty num or den, a NaN or infinite coefficient, a_0 = 0,
//                 deg num > deg den (improper), N > 1024, a bad period
#pragma once

#include <blockwork/blocks/linear/affine_system.h>

#include <string>

namespace blockwork {

/// y = H u for H = num/den in s (continuous) or z (discrete) (ports, realization and equations above).
class TransferFunction final : public internal::AffineSystemBase {
 public:
  /// The largest denominator degree N (the realization's A is N x N).
  static constexpr int kMaxOrder = 1024;

  /// num / den, coefficients in descending powers, continuous (period = 0) or
  /// discrete (period > 0). Throws blockwork::Error for the values listed in
  /// transfer_function.h.
  TransferFunction(const Vector& num, const Vector& den, double period = 0.0,
                   std::string name = "transfer_function");

  /// The numerator b_0..b_N, normalized by a_0 and padded with leading zeros
  /// to the size of den() (N + 1).
  const Vector& num() const { return num_; }
  /// The denominator 1, a_1, ..., a_N, normalized by a_0.
  const Vector& den() const { return den_; }

 private:
  struct Coefficients {
    Vector num, den;
  };
  static Coefficients Normalize(const std::string& name, const Vector& num, const Vector& den);
  static AffineMatrices Realize(const Coefficients& c);
  TransferFunction(Coefficients c, double period, std::string name);

  Vector num_, den_;
};

}  // namespace blockwork
