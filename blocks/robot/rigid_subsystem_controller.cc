// Rigid-subsystem controller (docs/model.md §5). See rigid_subsystem_controller.h.
#include <blockwork/blocks/robot/rigid_subsystem_controller.h>

#include <blockwork/blocks/block_checks.h>

#include <Eigen/LU>

#include <utility>

namespace blockwork::robot {

namespace {
constexpr const char* kKind = "RigidSubsystemController";
}  // namespace

void RigidSubsystemControllerParams::Validate(const std::string& who) const {
  using block_checks::CheckNonNegative;
  using block_checks::CheckPositive;
  geometry.Validate(kKind, who);
  block_checks::CheckZeroOrOne(kKind, who, "sigma", sigma);  // a selection matrix
  CheckPositive(kKind, who, "k_s", k_s);
  CheckPositive(kKind, who, "lambda_r", lambda_r);
  CheckNonNegative(kKind, who, "r", r);
  CheckNonNegative(kKind, who, "gamma_r", gamma_r);
  block_checks::CheckVectorSizeOrEmpty(kKind, who, "p_hat0", p_hat0, 5);
  if (p_hat0.size() != 0) {
    block_checks::CheckFinite(kKind, who, "p_hat0", p_hat0);
  } else {
    block_checks::CheckFinite(kKind, who, "p_hat0_scale", p_hat0_scale);  // used only without p_hat0
  }
}

RigidSubsystemController::RigidSubsystemController(RigidSubsystemControllerParams params,
                                                   std::string name)
    : LeafSystem(name), params_(std::move(params)) {
  params_.Validate(name);
  p_true_ = LinkParameters(params_.geometry);
  p_hat0_ = params_.p_hat0.size() == 5 ? Vec5(params_.p_hat0) : Vec5(params_.p_hat0_scale * p_true_);

  q_ = DeclareInputPort("q", 2);
  qd_ = DeclareInputPort("qd", 2);
  x_d_ = DeclareInputPort("x_d", 2);
  xd_d_ = DeclareInputPort("xd_d", 2);
  xdd_d_ = DeclareInputPort("xdd_d", 2);
  f_n_ = DeclareInputPort("F_n", 2);
  ft_hat_ = DeclareInputPort("Ft_hat", 2);

  errors_ = DeclareCacheEntry<Errors>("errors", Feedthrough::On({q_, qd_, x_d_, xd_d_}),
                                      &RigidSubsystemController::CalcErrors);
  regressor_ = DeclareCacheEntry<RegressorValue>("regressor", Feedthrough::On({xdd_d_}),
                                                 &RigidSubsystemController::CalcRegressor, {errors_});
  tau_md_out_ = DeclareVectorOutputPort("tau_md", 2, Feedthrough::On({f_n_, ft_hat_}),
                                        &RigidSubsystemController::CalcTauMd, {errors_, regressor_});
  s_r_prime_out_ = DeclareCacheOutputPort("s_r_prime", errors_, &Errors::s_prime);  // a view
  s_r_out_ = DeclareVectorOutputPort("s_r", 2, Feedthrough::None(), &RigidSubsystemController::CalcSHybrid,
                                     {errors_});

  DeclareContinuousState(Vector(p_hat0_), {"p_hat0", "p_hat1", "p_hat2", "p_hat3", "p_hat4"});
  p_hat_out_ = DeclareStateOutputPort("p_hat", 0, 5);  // a view of the state
}

void RigidSubsystemController::CalcErrors(const Context& c, Errors& err) const {
  const Vec2 q = c.input(q_);
  const Vec2 qd = c.input(qd_);
  const ArmGeometry& g = params_.geometry;
  err.trig = ArmTrig(q);
  err.J = Jacobian(g, err.trig);
  err.e = ForwardKinematics(g, err.trig) - Vec2(c.input(x_d_));
  err.ed = err.J * qd - Vec2(c.input(xd_d_));
  err.s_prime = err.ed + params_.lambda_r.cwiseProduct(err.e);
}

void RigidSubsystemController::CalcRegressor(const Context& c, RegressorValue& r) const {
  const Errors& err = c.cache<Errors>(errors_);
  const Vec2 qd = c.input(qd_);
  const Mat2 J_inv = err.J.inverse();  // closed-form 2×2 inverse, no allocation
  const Vec2 v_r = Vec2(c.input(xd_d_)) - params_.lambda_r.cwiseProduct(err.e);
  const Vec2 vd_r = Vec2(c.input(xdd_d_)) - params_.lambda_r.cwiseProduct(err.ed);
  r.qd_r = J_inv * v_r;
  const Vec2 qdd_r = J_inv * (vd_r - JacobianDot(params_.geometry, err.trig, qd) * r.qd_r);
  r.Y = Regressor(err.trig, qd, r.qd_r, qdd_r);
}

Vec2 RigidSubsystemController::CalcReferenceJointVelocity(const Context& c) const {
  Errors err;  // computed here: callers need not have evaluated the outputs
  CalcErrors(c, err);
  const Vec2 v_r = Vec2(c.input(xd_d_)) - params_.lambda_r.cwiseProduct(err.e);
  return err.J.inverse() * v_r;
}

void RigidSubsystemController::CalcTauMd(const Context& c, VectorRef out) const {
  const Errors& err = c.cache<Errors>(errors_);
  const RegressorValue& r = c.cache<RegressorValue>(regressor_);
  const Vec5 p_hat = c.continuous_state();
  const Vec2 f_task = -params_.r.cwiseProduct(err.s_prime) + Vec2(c.input(f_n_)) +
                      Vec2(c.input(ft_hat_));
  out.head<2>() = r.Y * p_hat + err.J.transpose() * f_task;  // fixed size: unrolled
}

void RigidSubsystemController::CalcSHybrid(const Context& c, VectorRef out) const {
  const Vec2 s_prime = c.cache<Errors>(errors_).s_prime;
  // Σ + T K_s with T = I − Σ.
  const Vec2 w = params_.sigma + (Vec2::Ones() - params_.sigma) * params_.k_s;
  out = w.cwiseProduct(s_prime);
}

void RigidSubsystemController::DoCalcTimeDerivatives(const Context& c, VectorRef derivatives) const {
  const RegressorValue& r = c.cache<RegressorValue>(regressor_);
  // J⁻¹ s'_r = q̇ − q̇_r exactly (s'_r = J q̇ − v_r); use the difference directly.
  const Vec2 sigma_q = Vec2(c.input(qd_)) - r.qd_r;
  derivatives.head<5>() = -params_.gamma_r.cwiseProduct(r.Y.transpose() * sigma_q);
}

}  // namespace blockwork::robot
