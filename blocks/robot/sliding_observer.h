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

struct SlidingObserverParams {
  Vec2 gamma_1{20.0, 20.0};      // Γ_1
  Vec2 lambda_0{40.0, 40.0};     // Λ_0 (initial extra switching gain)
  Vec2 delta_gain{210.0, 210.0}; // Δ (x̃_2 convergence rate, with φ)
  double k1{2.0};                // decay rate of Λ_1 [1/s]
  double k2{100.0};              // floor of Λ_1
  double delta{0.1};             // desired accuracy δ of x̃_2 [N m/s]
  double phi{1.0};               // φ ≥ 1
  double eps_o{1e-3};            // boundary layer ε_o of sat(x̃_1/ε_o) [N m]; 0: exact sign
  double c_u{std::numeric_limits<double>::infinity()};  // cap of |u − x_1| in Λ_2
  Vec2 h_m_hat{1.2, 1.2};        // Ĥ_m
  Vec2 a_hat{0.012, 0.012};      // Â
  Vec2 d_h{0.22, 0.22};          // D_H
  Vec2 d_a{2.2e-3, 2.2e-3};      // D_A (< Â)
  /// Throws blockwork::Error naming `who` and the offending parameter.
  void Validate(const std::string& who) const;
};

struct ObserverBounds {
  Vec2 d_ainv;  // bound of |Â⁻¹ − A⁻¹|
  Vec2 d_k;     // bound of |K̂_j − K_j|
};
/// The bounds of the uncertainty terms from the parameter box (see above).
ObserverBounds DeriveObserverBounds(const Vec2& h_m_hat, const Vec2& a_hat, const Vec2& d_h,
                                    const Vec2& d_a);

class SlidingObserver final : public LeafSystem {
 public:
  explicit SlidingObserver(SlidingObserverParams params = {}, std::string name = "observer");

  const SlidingObserverParams& params() const { return params_; }
  const ObserverBounds& bounds() const { return bounds_; }
  const Vec2& k_j_hat() const { return k_j_hat_; }
  /// Λ_1(t) diagonal.
  Vec2 Lambda1(double t) const;
  /// Λ_2 diagonal for time t, input u − x_1 and q̈.
  Vec2 Lambda2(double t, const Vec2& u_minus_x1, const Vec2& qdd) const;

  InputPortIndex tau_j_port() const { return tau_j_; }
  InputPortIndex u_port() const { return u_; }
  InputPortIndex qdd_port() const { return qdd_; }
  OutputPortIndex x1_hat_port() const { return x1_out_; }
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
