// DerivativeFilter: critically damped second-order state-variable filter that
// gives a filtered copy of a vector input and its first two derivatives.
// docs/model.md §6 (τ̇_md, τ̈_md for the joint torque controller; also the
// no_observer ablation, whose stability limit on ω_f is in docs/model.md §11).
// Not in the paper: the model adds it (docs/model.md §6).
//
//   ż1 = z2
//   ż2 = ω_f² (u − z1) − 2 ω_f z2          (per component)
//   Y(s)/U(s) = ω_f² / (s + ω_f)²,  Yd = s·Y,  Ydd = s²·Y
//
// Input:  u (n).
// Outputs: y = z1, yd = z2 (n each; views of the state, no feedthrough),
//          ydd = ż2 (n, reads u directly).
// State: z1 (n), z2 (n), stored [z1; z2]. An initialization event starts the
//   filter at rest on its input: z1 = u(t0), z2 = 0.
// Params: size n ≥ 1, omega_f > 0 (default 1000 rad/s).
#pragma once

#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork::robot {

/// Parameters of DerivativeFilter (docs/model.md §6).
struct DerivativeFilterParams {
  int size{2};              ///< n, the width of u and of each output, ≥ 1.
  double omega_f{1000.0};   ///< ω_f, natural frequency of the double pole [rad/s], finite and > 0.
  /// Throws blockwork::Error naming `who` and the offending parameter if
  /// size < 1 or omega_f is not finite and > 0.
  void Validate(const std::string& who) const;
};

/// Critically damped second-order filter: a smoothed copy of its input and
/// estimates of the input's first two derivatives (docs/model.md §6).
class DerivativeFilter final : public LeafSystem {
 public:
  /// Declares input u, outputs y, yd, ydd, the state [z1; z2] and the
  /// start-at-rest initialization event; throws blockwork::Error naming the
  /// block if `params` fail Validate or `name` is not a valid system name.
  explicit DerivativeFilter(DerivativeFilterParams params = {},
                            std::string name = "derivative_filter");

  /// The parameters the block was built with.
  const DerivativeFilterParams& params() const { return params_; }
  /// n, the width of the input and of each output.
  int size() const { return params_.size; }
  /// Input u (n): the signal to smooth and differentiate.
  InputPortIndex u_port() const { return u_; }
  /// Output y = z1 (n): u filtered by ω_f²/(s + ω_f)²; a view of the state.
  OutputPortIndex y_port() const { return y_out_; }
  /// Output yd = z2 (n): the estimate of u̇; a view of the state.
  OutputPortIndex yd_port() const { return yd_out_; }
  /// Output ydd = ż2 (n): the estimate of ü; reads u.
  OutputPortIndex ydd_port() const { return ydd_out_; }

 private:
  void CalcYdd(const Context& context, VectorRef out) const;
  void StartAtRest(Context& context) const;
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;

  DerivativeFilterParams params_;
  InputPortIndex u_;
  OutputPortIndex y_out_, yd_out_, ydd_out_;
};

}  // namespace blockwork::robot
