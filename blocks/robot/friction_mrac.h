// FrictionMRAC: model-reference adaptive estimator of the friction
// coefficient μ and of the parameters (λ, ρ, k) of its differential form.
// docs/model.md §8, paper eq. (14) made consistent with docs/model.md §3 and
// with the Lyapunov function V = ½ s'ᵀ H_r s' + ½ p̃ᵀ Γ_r⁻¹ p̃ + ½ μ̃² + ½ ρ_f (k̃² + λ̃² + ρ̃²).
//
//   ν = ẋ_x,  s = |ν|,  ν̇ = ẍ_x,  ṡ = sgn(ν) ν̇ (exact sign)
//   f_n = F_s,y,  w = |f_n|,  f_t = F_s,x,  μ_m = |f_t| / w
//   active while w > f_min and s > v_min; otherwise all derivatives are 0
//   μ̃ = μ̂ − μ_m
//   dμ̂/dt = ṡ (λ̂ + ρ̂ s − k̂ μ̂) − (η + |k̂ ṡ|) μ̃ − w sgn(ν) s'_r,x
//   dλ̂/dt = −ṡ μ̃ / ρ_f
//   dρ̂/dt = −ṡ s μ̃ / ρ_f
//   dk̂/dt = +ṡ μ_m μ̃ / ρ_f
//   F̂_t = [μ̂ w sgn(ν), 0]   (sgn as the plant's friction: exact or tanh)
//
// Inputs:  xd (2, ẋ), xdd (2, ẍ), F_s (2, measured sensor force F_n + F_t),
//          s_r_prime (2, s'_r from RigidSubsystemController).
// Outputs: mu_hat (1, a view of the state), Ft_hat (2, reads xd and F_s).
// State:   [μ̂, λ̂, ρ̂, k̂], initially [0.1, 1.0, 0.5, 5].
// Events:  witnesses "adaptation_speed" = s − v_min (reads xd) and
//          "adaptation_load" = w − f_min (reads F_s; both directions, no-op
//          handlers), unless
//          locate_guard_switches is false: the guard is a jump of the
//          right-hand side, and a multistep integrator that steps across it
//          lets the frozen estimates drift (measured in docs/model.md §8).
#pragma once

#include <blockwork/blocks/robot/stribeck_friction.h>
#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork::robot {

/// Gains, adaptation thresholds and initial estimates of FrictionMRAC
/// (docs/model.md §8).
struct FrictionMracParams {
  double rho_f{50.0};      ///< ρ_f, inverse adaptation gain of (λ, ρ, k), finite and > 0.
  double eta{100.0};       ///< η, gain of the μ̃ feedback [1/s], finite and ≥ 0.
  double f_min{0.05};      ///< f_min, minimum normal load w for adaptation [N], finite and > 0.
  double v_min{5e-3};      ///< v_min, minimum sliding speed s for adaptation [m/s], finite and > 0;
                           ///< with the tanh sign also ≥ 3 eps_v.
  double mu_hat0{0.1};     ///< μ̂(0), initial estimate of μ, finite.
  double lambda_hat0{1.0}; ///< λ̂(0), initial estimate of λ [s/m], finite.
  double rho_hat0{0.5};    ///< ρ̂(0), initial estimate of ρ [s²/m²], finite.
  double k_hat0{5.0};      ///< k̂(0), initial estimate of k [s/m], finite.
  SignMode sign_mode{SignMode::kTanh};  ///< sgn(ν) of F̂_t; set as the plant's StribeckFriction.
  double eps_v{1e-3};                   ///< ε_v of the tanh sign [m/s], finite and > 0; set as the
                                        ///< plant's StribeckFriction.
  bool locate_guard_switches{true};     ///< Declare the guard's edges s = v_min and w = f_min as
                                        ///< witness functions (docs/model.md §8).
  /// Throws blockwork::Error naming `who` and the offending parameter.
  void Validate(const std::string& who) const;
};

/// Adaptive estimator of the tool–surface friction coefficient μ and of the
/// friction force F̂_t it predicts (docs/model.md §8).
class FrictionMRAC final : public LeafSystem {
 public:
  /// Declares the four inputs, outputs mu_hat and Ft_hat, the state
  /// [μ̂, λ̂, ρ̂, k̂] started at the params' initial estimates and, with
  /// locate_guard_switches, the two guard witnesses; throws blockwork::Error
  /// naming the block if `params` fail Validate or `name` is not a valid
  /// system name.
  explicit FrictionMRAC(FrictionMracParams params = {}, std::string name = "friction_mrac");

  /// The parameters the block was built with.
  const FrictionMracParams& params() const { return params_; }
  /// Input xd (2): the tool velocity ẋ [m/s]; ν = ẋ_x.
  InputPortIndex xd_port() const { return xd_; }
  /// Input xdd (2): the tool acceleration ẍ [m/s²]; ν̇ = ẍ_x.
  InputPortIndex xdd_port() const { return xdd_; }
  /// Input F_s (2): the measured sensor force F_n + F_t [N]; w = |F_s,y|.
  InputPortIndex f_s_port() const { return f_s_; }
  /// Input s_r_prime (2): s'_r of RigidSubsystemController [m/s].
  InputPortIndex s_r_prime_port() const { return s_r_prime_; }
  /// Output mu_hat (1): μ̂, a view of the state.
  OutputPortIndex mu_hat_port() const { return mu_hat_out_; }
  /// Output Ft_hat (2): F̂_t = [μ̂ w sgn(ν), 0] [N]; reads xd and F_s.
  OutputPortIndex ft_hat_port() const { return ft_hat_out_; }

  /// True when the context's inputs allow adaptation (w > f_min, s > v_min).
  bool IsAdapting(const Context& context) const;

 private:
  void CalcFtHat(const Context& context, VectorRef out) const;
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;

  FrictionMracParams params_;
  InputPortIndex xd_, xdd_, f_s_, s_r_prime_;
  OutputPortIndex mu_hat_out_, ft_hat_out_;
};

}  // namespace blockwork::robot
