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

struct DerivativeFilterParams {
  int size{2};              // n, the input width
  double omega_f{1000.0};   // natural frequency ω_f [rad/s]
  /// Throws blockwork::Error naming `who` and the offending parameter.
  void Validate(const std::string& who) const;
};

class DerivativeFilter final : public LeafSystem {
 public:
  explicit DerivativeFilter(DerivativeFilterParams params = {},
                            std::string name = "derivative_filter");

  const DerivativeFilterParams& params() const { return params_; }
  int size() const { return params_.size; }
  InputPortIndex u_port() const { return u_; }
  OutputPortIndex y_port() const { return y_out_; }
  OutputPortIndex yd_port() const { return yd_out_; }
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
