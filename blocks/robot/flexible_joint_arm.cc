#include <blockwork/blocks/robot/flexible_joint_arm.h>

#include <blockwork/blocks/block_checks.h>

#include <Eigen/LU>

#include <cmath>

namespace blockwork::robot {

namespace {
constexpr const char* kKind = "FlexibleJointArm";

// State layout [q, q̇, θ, θ̇].
Vec2 Q(const Context& c) { return c.continuous_state().segment<2>(0); }
Vec2 Qd(const Context& c) { return c.continuous_state().segment<2>(2); }
Vec2 Theta(const Context& c) { return c.continuous_state().segment<2>(4); }
Vec2 Thetad(const Context& c) { return c.continuous_state().segment<2>(6); }
}  // namespace

void FlexibleJointArmParams::Validate(const std::string& name) const {
  geometry.Validate(kKind, name);
  block_checks::CheckPositive(kKind, name, "Hm", Hm);
  block_checks::CheckPositive(kKind, name, "Kj", Kj);
  block_checks::CheckFinite(kKind, name, "q0", q0);
  block_checks::CheckFinite(kKind, name, "qd0", qd0);
  block_checks::CheckFinite(kKind, name, "theta0", theta0);
  block_checks::CheckFinite(kKind, name, "thetad0", thetad0);
}

FlexibleJointArmParams FlexibleJointArm::SpecInitialCondition(FlexibleJointArmParams base,
                                                              const Vec2& x_tool) {
  base.q0 = InverseKinematicsElbowUp(base.geometry, x_tool);
  base.qd0.setZero();
  base.theta0 = base.q0 + Gravity(base.geometry, base.q0).cwiseQuotient(base.Kj);
  base.thetad0.setZero();
  return base;
}

FlexibleJointArm::FlexibleJointArm(FlexibleJointArmParams params, std::string name)
    : LeafSystem(name), params_(std::move(params)) {
  params_.Validate(name);
  u_ = DeclareInputPort("u", 2);
  F_s_ = DeclareInputPort("F_s", 2);
  Vector x0(8);
  x0 << params_.q0, params_.qd0, params_.theta0, params_.thetad0;
  DeclareContinuousState(x0, {"q1", "q2", "qd1", "qd2", "theta1", "theta2", "thetad1", "thetad2"});
  kinematics_ = DeclareCacheEntry<ArmKinematics>("kinematics", Feedthrough::None(), &FlexibleJointArm::CalcKinematics);
  DeclareStateOutputPort("q", 0, 2);
  DeclareStateOutputPort("qd", 2, 2);
  acceleration_ = DeclareCacheEntry<ArmAcceleration>("acceleration", Feedthrough::On({F_s_}),
                                                     &FlexibleJointArm::CalcAcceleration, {kinematics_});
  DeclareCacheOutputPort("qdd", acceleration_, &ArmAcceleration::qdd);
  DeclareStateOutputPort("theta", 4, 2);
  DeclareStateOutputPort("thetad", 6, 2);
  DeclareCacheOutputPort("tau_j", kinematics_, &ArmKinematics::tau_j);
  DeclareCacheOutputPort("x", kinematics_, &ArmKinematics::x);  // views of the cache entry
  DeclareCacheOutputPort("xd", kinematics_, &ArmKinematics::xd);
  DeclareCacheOutputPort("xdd", acceleration_, &ArmAcceleration::xdd);
  DeclareVectorOutputPort("tau_j_dot", 2, Feedthrough::None(), &FlexibleJointArm::CalcTauJDot);
}

void FlexibleJointArm::CalcTauJDot(const Context& c, VectorRef out) const {
  // τ̇_j = K_j (θ̇ − q̇), entry by entry as the paper run's trace computes it.
  const auto x = c.continuous_state();
  out(0) = params_.Kj(0) * (x(6) - x(2));
  out(1) = params_.Kj(1) * (x(7) - x(3));
}

double FlexibleJointArm::Energy(const Eigen::Ref<const Vector>& x) const {
  const ArmGeometry& g = params_.geometry;
  const Vec2 q = x.segment<2>(0), qd = x.segment<2>(2);
  const Vec2 th = x.segment<2>(4), thd = x.segment<2>(6);
  const Vec2 spring = th - q;
  // Gravity potential of the two point masses (heights of the link ends).
  const double y1 = g.l1 * std::sin(q(0));
  const double y2 = ForwardKinematics(g, q)(1);
  return 0.5 * qd.dot(MassMatrix(g, q) * qd) + 0.5 * thd.dot(params_.Hm.cwiseProduct(thd)) +
         0.5 * spring.dot(params_.Kj.cwiseProduct(spring)) + g.g0 * (g.m1 * y1 + g.m2 * y2);
}

void FlexibleJointArm::CalcKinematics(const Context& c, ArmKinematics& k) const {
  const ArmGeometry& g = params_.geometry;
  const Vec2 q = Q(c), qd = Qd(c);
  const ArmTrig t(q);  // once for all six kernels
  k.x = ForwardKinematics(g, t);
  k.J = Jacobian(g, t);
  k.xd = k.J * qd;
  k.Jdot_qd = JacobianDot(g, t, qd) * qd;
  // M is symmetric positive definite for every q (det = m2 l1² l2² (m1 + m2 s2²) > 0);
  // Eigen's fixed-size 2×2 inverse is closed form and does not allocate.
  k.M_inv = MassMatrix(g, t).inverse();
  k.tau_j = params_.Kj.cwiseProduct(Theta(c) - q);
  k.rhs_free = k.tau_j - CoriolisMatrix(g, t, qd) * qd - Gravity(g, t);
}

void FlexibleJointArm::CalcAcceleration(const Context& c, ArmAcceleration& a) const {
  const ArmKinematics& k = c.cache<ArmKinematics>(kinematics_);
  a.qdd = k.M_inv * (k.rhs_free - k.J.transpose() * Vec2(c.input(F_s_)));
  a.xdd = k.J * a.qdd + k.Jdot_qd;
}

void FlexibleJointArm::DoCalcTimeDerivatives(const Context& c, VectorRef xdot) const {
  const Vec2& tau_j = c.cache<ArmKinematics>(kinematics_).tau_j;
  const Vec2 u = c.input(u_);
  xdot.segment<2>(0) = Qd(c);
  xdot.segment<2>(2) = c.cache<ArmAcceleration>(acceleration_).qdd;
  xdot.segment<2>(4) = Thetad(c);
  xdot.segment<2>(6) = (u - tau_j).cwiseQuotient(params_.Hm);
}

}  // namespace blockwork::robot
