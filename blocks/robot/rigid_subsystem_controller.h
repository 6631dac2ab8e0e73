// RigidSubsystemController: adaptive hybrid sliding controller of the rigid
// (link) subsystem. docs/model.md §5, paper eqs. (8)–(13).
//
//   e = x − x_dh,  ė = ẋ − ẋ_dh          (x = FK(q), ẋ = J q̇)
//   s'_r = ė + Λ_r e                      position-form sliding error (eq. 9)
//   s_r  = (Σ + T K_s) s'_r               hybrid sliding error (eq. 8), T = I − Σ
//   v_r = ẋ_dh − Λ_r e,  v̇_r = ẍ_dh − Λ_r ė                        (eq. 10)
//   q̇_r = J⁻¹ v_r,  q̈_r = J⁻¹ (v̇_r − J̇ q̇_r)
//   τ_md = Y(q, q̇, q̇_r, q̈_r) p̂ + Jᵀ [ −R s'_r + F_n + F̂_t ]         (eq. 11/12)
//   dp̂/dt = −Γ_r Yᵀ J⁻¹ s'_r   (J⁻¹ s'_r = q̇ − q̇_r)                (eq. 13)
//
// Inputs (all size 2):  q, qd (measured link angles/velocities), x_d, xd_d,
//   xdd_d (x_dh and its derivatives, from HybridReference), F_n (measured
//   normal contact force, the force the tool applies), Ft_hat (estimated
//   tangential friction force, from FrictionMRAC).
// Outputs:
//   tau_md (2)     desired joint torque; reads every input.
//   s_r_prime (2)  s'_r; reads q, qd, x_d, xd_d only (not xdd_d, F_n, Ft_hat).
//   s_r (2)        hybrid s_r = (Σ + T K_s) s'_r, for plots; same feedthrough.
//   p_hat (5)      p̂, a view of the state (no feedthrough), for plots.
// Caches: "errors" (e, ė, s'_r, J and the sines and cosines of q; reads q,
//   qd, x_d, xd_d) and "regressor" (Y, q̇_r; also reads xdd_d), computed
//   once per evaluation for the three
//   ports and dp̂/dt.
// State: p̂ (5), the link-parameter estimate; p̂(0) = p_hat0_scale · p (or
//   p_hat0 if given), p = LinkParameters(geometry).
// With Γ_r = 0 the controller is non-adaptive (the no_adaptation ablation,
// docs/model.md §11).
#pragma once

#include <blockwork/blocks/robot/arm_model.h>
#include <blockwork/framework/leaf_system.h>

#include <string>

namespace blockwork::robot {

/// Model, gains and initial estimate of RigidSubsystemController
/// (docs/model.md §5); every Vec2 and Vec5 is a diagonal, every entry finite.
struct RigidSubsystemControllerParams {
  ArmGeometry geometry{};                     ///< Controller's model of the arm (docs/model.md §1).
  Vec2 sigma{1.0, 0.0};                       ///< Diagonal of Σ, each 0 or 1
                                              ///< (1: position-controlled, 0: force-controlled).
  double k_s{100.0};                          ///< Sensor stiffness K_s [N/m], > 0 (for s_r only).
  Vec2 lambda_r{250.0, 250.0};                ///< Diagonal of Λ_r [1/s], > 0.
  Vec2 r{50.0, 50.0};                         ///< Diagonal of R [N s/m], ≥ 0.
  Vec5 gamma_r{Vec5::Constant(0.1)};          ///< Diagonal of Γ_r, ≥ 0 (0: no adaptation).
  double p_hat0_scale{0.8};                   ///< p̂(0) = p_hat0_scale · p unless p_hat0 is set.
  Vector p_hat0{};                            ///< Explicit p̂(0) (size 5), or empty (the default).
  /// Throws blockwork::Error naming `who` and the offending parameter.
  void Validate(const std::string& who) const;
};

/// Adaptive hybrid sliding controller of the link subsystem: the desired
/// joint torque τ_md from the task-space errors (docs/model.md §5).
class RigidSubsystemController final : public LeafSystem {
 public:
  /// Declares the seven inputs, the four outputs, the two cache entries and
  /// the state p̂ started at initial_estimate(); throws blockwork::Error
  /// naming the block if `params` fail Validate or `name` is not a valid
  /// system name.
  explicit RigidSubsystemController(RigidSubsystemControllerParams params = {},
                                    std::string name = "rigid_controller");

  /// The parameters the block was built with.
  const RigidSubsystemControllerParams& params() const { return params_; }
  /// The true link parameters p of params().geometry.
  const Vec5& true_parameters() const { return p_true_; }
  /// p̂(0): params().p_hat0 if given, else p_hat0_scale · true_parameters().
  const Vec5& initial_estimate() const { return p_hat0_; }

  /// Input q (2): the measured link angles [rad].
  InputPortIndex q_port() const { return q_; }
  /// Input qd (2): the measured link velocities [rad/s].
  InputPortIndex qd_port() const { return qd_; }
  /// Input x_d (2): x_dh, from HybridReference [m].
  InputPortIndex x_d_port() const { return x_d_; }
  /// Input xd_d (2): ẋ_dh [m/s].
  InputPortIndex xd_d_port() const { return xd_d_; }
  /// Input xdd_d (2): ẍ_dh [m/s²].
  InputPortIndex xdd_d_port() const { return xdd_d_; }
  /// Input F_n (2): the measured normal contact force, the force the tool applies [N].
  InputPortIndex f_n_port() const { return f_n_; }
  /// Input Ft_hat (2): the estimated tangential friction force F̂_t, from FrictionMRAC [N].
  InputPortIndex ft_hat_port() const { return ft_hat_; }
  /// Output tau_md (2): the desired joint torque τ_md [N m]; reads every input.
  OutputPortIndex tau_md_port() const { return tau_md_out_; }
  /// Output s_r_prime (2): s'_r = ė + Λ_r e [m/s]; reads q, qd, x_d and xd_d.
  OutputPortIndex s_r_prime_port() const { return s_r_prime_out_; }
  /// Output s_r (2): the hybrid s_r = (Σ + T K_s) s'_r, for plots; reads q,
  /// qd, x_d and xd_d.
  OutputPortIndex s_r_port() const { return s_r_out_; }
  /// Output p_hat (5): p̂, a view of the state.
  OutputPortIndex p_hat_port() const { return p_hat_out_; }

  /// The joint-space reference q̇_r = J⁻¹ v_r of the current context (tests, plots).
  Vec2 CalcReferenceJointVelocity(const Context& context) const;

 private:
  struct Errors {
    ArmTrig trig{Vec2::Zero()};  // of q, reused by the regressor entry
    Vec2 e{Vec2::Zero()}, ed{Vec2::Zero()}, s_prime{Vec2::Zero()};
    Mat2 J{Mat2::Zero()};
  };
  /// Y(q, q̇, q̇_r, q̈_r) and q̇_r, shared by τ_md and dp̂/dt.
  struct RegressorValue {
    Mat25 Y{Mat25::Zero()};
    Vec2 qd_r{Vec2::Zero()};
  };
  void CalcErrors(const Context& context, Errors& err) const;
  void CalcRegressor(const Context& context, RegressorValue& r) const;
  void CalcTauMd(const Context& context, VectorRef out) const;
  void CalcSHybrid(const Context& context, VectorRef out) const;
  void DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const override;

  RigidSubsystemControllerParams params_;
  Vec5 p_true_;
  Vec5 p_hat0_;
  InputPortIndex q_, qd_, x_d_, xd_d_, xdd_d_, f_n_, ft_hat_;
  OutputPortIndex tau_md_out_, s_r_prime_out_, s_r_out_, p_hat_out_;
  CacheIndex errors_, regressor_;
};

}  // namespace blockwork::robot
