// StribeckFriction: friction between the tool and the surface (docs/model.md §3;
// paper eq. 5, read with ṡ = d|ν|/dt in place of ν·dν/dt).
//
//   ν = ẋ_x (sliding velocity),  s = |ν|,  w = |f_n| (normal load)
//   dμ/dt = ṡ (λ + ρ s − k μ),  μ(0) = μ_s,   λ = k μ_c + ρ/k
//   closed form: μ(s) = μ_c + (ρ/k) s + (μ_s − μ_c) e^(−k s)
//   f_t = μ(s) w sgn(ν),  F_t = [f_t, 0]   (force of the tool on the
//   surface; the surface pushes the tool with −F_t, against the motion)
//   sgn: exact sign, or tanh(ν/ε_v) (SignMode).
//
// Inputs:  xd (2, tool velocity), F_n (2, normal force [0, f_n]).
// Outputs: F_t (2, reads xd and F_n), mu (1, the true μ(s), reads xd).
// State:   none (the closed form holds).
// Events:  in SignMode::kExact, witness "sliding_velocity" = ν (reads xd;
//          both directions, no-op handler): velocity reversal is a jump of f_t.
// Params:  StribeckFrictionParams {μ_s 0.2, μ_c 0.15, ρ 1, k 10, sign kTanh,
//          ε_v 1e-3 m/s}.
#pragma once

#include <blockwork/blocks/robot/switching.h>
#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork::robot {

/// Parameters of StribeckFriction and FrictionCoefficient (docs/model.md §3).
struct StribeckFrictionParams {
  double mu_s{0.2};    ///< μ_s = μ(0), static coefficient, ≥ μ_c.
  double mu_c{0.15};   ///< μ_c, Coulomb coefficient, ≥ 0.
  double rho{1.0};     ///< ρ, viscous slope parameter (μ grows as (ρ/k) s) [s²/m²], ≥ 0.
  double k{10.0};      ///< k, decay rate of the Stribeck term [s/m], > 0.
  SignMode sign_mode{SignMode::kTanh};  ///< sgn(ν) of f_t: the exact sign or tanh(ν/ε_v).
  double eps_v{1e-3};  ///< ε_v, tanh regularization width [m/s], > 0.
  /// λ = k μ_c + ρ/k (derived, docs/model.md §3).
  double lambda() const { return k * mu_c + rho / k; }
  /// Requires 0 ≤ μ_c ≤ μ_s, ρ ≥ 0, k > 0, ε_v > 0, all finite; throws
  /// blockwork::Error naming the block `name` and the parameter otherwise.
  void Validate(const std::string& name) const;
};

/// μ(s) = μ_c + (ρ/k) s + (μ_s − μ_c) e^(−k s), for sliding speed s ≥ 0.
/// (sgn(ν) is SignFunction of switching.h, shared with FrictionMRAC.)
double FrictionCoefficient(const StribeckFrictionParams& p, double s);

/// Stribeck friction between the tool and the surface, as a static function
/// of the sliding velocity and the normal load (docs/model.md §3).
class StribeckFriction final : public LeafSystem {
 public:
  /// Declares inputs xd, F_n, outputs F_t and mu and, in SignMode::kExact,
  /// the "sliding_velocity" witness; throws blockwork::Error naming the block
  /// if `params` fail Validate or `name` is not a valid system name.
  explicit StribeckFriction(StribeckFrictionParams params = {}, std::string name = "friction");

  /// The parameters the block was built with.
  const StribeckFrictionParams& params() const { return params_; }
  /// Input xd (2): the tool velocity [m/s]; ν = ẋ_x.
  InputPortIndex xd_port() const { return xd_; }
  /// Input F_n (2): the normal force [0, f_n] [N]; w = |f_n|.
  InputPortIndex F_n_port() const { return F_n_; }

 private:
  void CalcFt(const Context& c, VectorRef y) const;
  void CalcMu(const Context& c, VectorRef y) const;

  StribeckFrictionParams params_;
  InputPortIndex xd_;
  InputPortIndex F_n_;
};

}  // namespace blockwork::robot
