// SlidingObserver: sliding-mode observer of the joint torque x_1 = τ_j and
// its time derivative x_2 = τ̇_j, robust to the uncertainty of H_m and A.
// docs/model.md §7, paper eqs. (36)–(51).
//
//   x̃_1 = x̂_1 − x_1
//   dx̂_1/dt = −Γ_1 x̃_1 − Λ_1(t) sat(x̃_1/ε_o) + x̂_2                    (eq. 36)
//   dx̂_2/dt = −Γ_2 x̃_1 − Λ_2 sat(x̃_1/ε_o) + Â⁻¹ (u − x_1) − K̂_j q̈    (eq. 36)
//   Λ_1(t) = Λ_0 e^(−k_1 t) + k_2 I                                      (eq. 51)
//   Λ_2,ii = φ Λ_1,ii [Δ_ii + (D_Ainv,ii min(|u_i − x_1,i|, c_u) + D_K,ii |q̈_i|) / δ]  (eq. 48)
//   Γ_2 = Λ_1⁻¹ Λ_2 Γ_1                                                  (eq. 48)
//   K̂_j = Â⁻¹ Ĥ_m,  sat(x̃_1/ε_o) = Saturate(x̃_1, ε_o) of switching.h (ε_o = 0: sign).
// The model is A τ̈_j = u − τ_j − H_m q̈ (A = H_m K_j⁻¹), i.e.
// τ̈_j = A⁻¹(u − τ_j) − K_j q̈; the uncertainty terms of eq. (37) are
// (Â⁻¹ − A⁻¹)(u − x_1) and −(K̂_j − K_j) q̈, bounded by
//   D_Ainv = max |Â⁻¹ − A⁻¹| over A ∈ [Â − D_A, Â + D_A]
//   D_K    = max |K̂_j − A⁻¹ H_m| over that box × H_m ∈ [Ĥ_m − D_H, Ĥ_m + D_H]
// (18.707 and 44.898 with the defaults), see DeriveObserverBounds.
//
// Inputs (size 2): tau_j (measured x_1), u (motor torque), qdd (link acceleration).
// Outputs: x1_hat (2), x2_hat (2); views of the state (no feedthrough).
// State: x̂_1 (2), x̂_2 (2), stored [x̂_1; x̂_2]. An initialization event sets
//   x̂_1 = τ_j(t0), x̂_2 = 0. Time enters Λ_1 (t is the context time).
#pragma once

#include <blockwork/blocks/robot/arm_model.h>
#include <blockwork/framework/leaf_system.h>

#include <limits>
#include <string>

namespace blockwork::robot {

/// Gains, model estimates and uncertainty box of SlidingObserver
/// (docs/model.md §7); every Vec2 is a diagonal.
struct SlidingObserverParams {
  Vec2 gamma_1{20.0, 20.0};      ///< Γ_1 [1/s], finite and > 0.
  Vec2 lambda_0{40.0, 40.0};     ///< Λ_0, initial extra switching gain [N m/s], finite and ≥ 0.
  Vec2 delta_gain{210.0, 210.0}; ///< Δ, x̃_2 convergence rate with φ [1/s], finite and > 0.
  double k1{2.0};                ///< k_1, decay rate of Λ_1 [1/s], finite and ≥ 0.
  double k2{100.0};              ///< k_2, floor of Λ_1 [N m/s], finite and > 0.
  double delta{0.1};             ///< δ, desired accuracy of x̃_2 [N m/s], finite and > 0.
  double phi{1.0};               ///< φ, factor of Λ_2, finite and ≥ 1.
  double eps_o{1e-3};            ///< Boundary layer ε_o of sat(x̃_1/ε_o) [N m], finite and ≥ 0;
                                 ///< 0: exact sign.
  double c_u{std::numeric_limits<double>::infinity()};  ///< c_u, cap of |u − x_1| in Λ_2 [N m],
                                                        ///< ≥ 0; +∞ (the default): no cap.
  Vec2 h_m_hat{1.2, 1.2};        ///< Ĥ_m, motor inertia estimate [kg m²], finite and > 0.
  Vec2 a_hat{0.012, 0.012};      ///< Â, estimate of A = H_m K_j⁻¹ [s²], finite and > 0.
  Vec2 d_h{0.22, 0.22};          ///< D_H, bound of |Ĥ_m − H_m| [kg m²], 0 ≤ D_H < Ĥ_m.
  Vec2 d_a{2.2e-3, 2.2e-3};      ///< D_A, bound of |Â − A| [s²], 0 ≤ D_A < Â.
  /// Throws blockwork::Error naming `who` and the offending parameter.
  void Validate(const std::string& who) const;
};

/// Bounds of the observer's two model-uncertainty terms (docs/model.md §7).
struct ObserverBounds {
  Vec2 d_ainv;  ///< D_Ainv, bound of |Â⁻¹ − A⁻¹| [1/s²].
  Vec2 d_k;     ///< D_K, bound of |K̂_j − K_j| [N m/rad].
};
/// The bounds of the uncertainty terms from the parameter box (see above).
/// Requires d_a < a_hat and d_h < h_m_hat entrywise (SlidingObserverParams::Validate
/// checks it; this function does not).
ObserverBounds DeriveObserverBounds(const Vec2& h_m_hat, const Vec2& a_hat, const Vec2& d_h,
                                    const Vec2& d_a);

/// Sliding-mode observer of the joint torque τ_j and its derivative τ̇_j
/// (docs/model.md §7).
class SlidingObserver final : public LeafSystem {
 public:
  /// Declares inputs tau_j, u, qdd, outputs x1_hat and x2_hat, the state
  /// [x̂_1; x̂_2] and the start-on-measurement initialization event, and
  /// derives bounds(); throws blockwork::Error naming the block if `params`
  /// fail Validate or `name` is not a valid system name.
  explicit SlidingObserver(SlidingObserverParams params = {}, std::string name = "observer");

  /// The parameters the block was built with.
  const SlidingObserverParams& params() const { return params_; }
  /// D_Ainv and D_K of the params' box (DeriveObserverBounds).
  const ObserverBounds& bounds() const { return bounds_; }
  /// K̂_j = Â⁻¹ Ĥ_m, diagonal [N m/rad].
  const Vec2& k_j_hat() const { return k_j_hat_; }
  /// Λ_1(t) = Λ_0 e^(−k_1 t) + k_2 I (eq. 51), diagonal.
  Vec2 Lambda1(double t) const;
  /// Λ_2 of eq. 48, diagonal, for time t, input u − x_1 (|u − x_1| capped
  /// at c_u) and q̈.
  Vec2 Lambda2(double t, const Vec2& u_minus_x1, const Vec2& qdd) const;

  /// Input tau_j (2): the measured joint torque x_1 [N m].
  InputPortIndex tau_j_port() const { return tau_j_; }
  /// Input u (2): the motor torque [N m].
  InputPortIndex u_port() const { return u_; }
  /// Input qdd (2): the link acceleration q̈ [rad/s²].
  InputPortIndex qdd_port() const { return qdd_; }
  /// Output x1_hat (2): x̂_1, the estimate of τ_j [N m]; a view of the state.
  OutputPortIndex x1_hat_port() const { return x1_out_; }
  /// Output x2_hat (2): x̂_2, the estimate of τ̇_j [N m/s]; a view of the state.
  OutputPortIndex x2_hat_port() const { return x2_out_; }

 private:
  void StartOnMeasurement(Context& context) const;
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;
  Vec2 Lambda2Of(const Vec2& l1, const Vec2& u_minus_x1, const Vec2& qdd) const;  // Λ₂ given Λ₁

  SlidingObserverParams params_;
  ObserverBounds bounds_;
  Vec2 k_j_hat_;
  Vec2 a_hat_inv_;
  InputPortIndex tau_j_, u_, qdd_;
  OutputPortIndex x1_out_, x2_out_;
};

}  // namespace blockwork::robot
