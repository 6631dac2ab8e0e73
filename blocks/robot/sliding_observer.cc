// Sliding observer of τ_j and τ̇_j (docs/model.md §7). See sliding_observer.h.
#include <blockwork/blocks/robot/sliding_observer.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/blocks/robot/switching.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace blockwork::robot {

namespace {

constexpr const char* kKind = "SlidingObserver";

}  // namespace

void SlidingObserverParams::Validate(const std::string& who) const {
  using block_checks::CheckNonNegative;
  using block_checks::CheckPositive;
  CheckPositive(kKind, who, "gamma_1", gamma_1);
  CheckNonNegative(kKind, who, "lambda_0", lambda_0);
  CheckPositive(kKind, who, "delta_gain", delta_gain);
  CheckNonNegative(kKind, who, "k1", k1);
  CheckPositive(kKind, who, "k2", k2);
  CheckPositive(kKind, who, "delta", delta);
  block_checks::CheckAtLeast(kKind, who, "phi", phi, 1.0);
  CheckNonNegative(kKind, who, "eps_o", eps_o);                // 0: the exact sign
  block_checks::CheckNonNegativeOrInf(kKind, who, "c_u", c_u);  // inf: no cap
  CheckPositive(kKind, who, "h_m_hat", h_m_hat);
  CheckPositive(kKind, who, "a_hat", a_hat);
  CheckNonNegative(kKind, who, "d_h", d_h);
  CheckNonNegative(kKind, who, "d_a", d_a);
  // The box must hold only positive inertias and compliances, or A⁻¹ is unbounded.
  auto check_box = [&](int i, const char* d_name, const Vec2& d, const char* estimate_name, const Vec2& estimate,
                       const char* what) {
    if (!(d(i) < estimate(i)))
      block_checks::Throw(kKind, who, d_name, block_checks::FormatVector(d),
                          std::string("every entry < ") + estimate_name + " = " + block_checks::FormatVector(estimate) +
                              " (entry " + std::to_string(i) + " is not; " + what + " must stay positive)");
  };
  for (int i = 0; i < 2; ++i) {
    check_box(i, "d_a", d_a, "a_hat", a_hat, "A");
    check_box(i, "d_h", d_h, "h_m_hat", h_m_hat, "H_m");
  }
}

ObserverBounds DeriveObserverBounds(const Vec2& h_m_hat, const Vec2& a_hat, const Vec2& d_h,
                                    const Vec2& d_a) {
  ObserverBounds b;
  for (int i = 0; i < 2; ++i) {
    const double a_lo = a_hat(i) - d_a(i), a_hi = a_hat(i) + d_a(i);
    const double h_lo = h_m_hat(i) - d_h(i), h_hi = h_m_hat(i) + d_h(i);
    const double inv_hat = 1.0 / a_hat(i);
    // 1/A is monotone in A, so the extremes are at the box ends.
    b.d_ainv(i) = std::max(std::abs(1.0 / a_lo - inv_hat), std::abs(1.0 / a_hi - inv_hat));
    // K = H/A is monotone in each argument: extremes at the corners.
    const double k_hat = h_m_hat(i) * inv_hat;
    b.d_k(i) = std::max(std::abs(h_hi / a_lo - k_hat), std::abs(h_lo / a_hi - k_hat));
  }
  return b;
}

SlidingObserver::SlidingObserver(SlidingObserverParams params, std::string name)
    : LeafSystem(name), params_(params) {
  params_.Validate(name);
  bounds_ = DeriveObserverBounds(params_.h_m_hat, params_.a_hat, params_.d_h, params_.d_a);
  a_hat_inv_ = params_.a_hat.cwiseInverse();
  k_j_hat_ = a_hat_inv_.cwiseProduct(params_.h_m_hat);

  tau_j_ = DeclareInputPort("tau_j", 2);
  u_ = DeclareInputPort("u", 2);
  qdd_ = DeclareInputPort("qdd", 2);
  DeclareContinuousState(Vector::Zero(4), {"x1_hat0", "x1_hat1", "x2_hat0", "x2_hat1"});
  x1_out_ = DeclareStateOutputPort("x1_hat", 0, 2);  // views of the state
  x2_out_ = DeclareStateOutputPort("x2_hat", 2, 2);
  DeclareInitializationEvent([this](Context& c) { StartOnMeasurement(c); });
}

Vec2 SlidingObserver::Lambda1(double t) const {
  return params_.lambda_0 * std::exp(-params_.k1 * t) + Vec2::Constant(params_.k2);
}

Vec2 SlidingObserver::Lambda2(double t, const Vec2& u_minus_x1, const Vec2& qdd) const {
  return Lambda2Of(Lambda1(t), u_minus_x1, qdd);
}

Vec2 SlidingObserver::Lambda2Of(const Vec2& l1, const Vec2& u_minus_x1, const Vec2& qdd) const {
  Vec2 l2;
  for (int i = 0; i < 2; ++i) {
    const double du = std::min(std::abs(u_minus_x1(i)), params_.c_u);
    l2(i) = params_.phi * l1(i) *
            (params_.delta_gain(i) +
             (bounds_.d_ainv(i) * du + bounds_.d_k(i) * std::abs(qdd(i))) / params_.delta);
  }
  return l2;
}

void SlidingObserver::StartOnMeasurement(Context& c) const {
  VectorMap x = c.get_mutable_continuous_state();
  x.head(2) = c.input(tau_j_);
  x.tail(2).setZero();
}

void SlidingObserver::DoCalcTimeDerivatives(const Context& c, VectorRef derivatives) const {
  const ConstVectorMap x = c.continuous_state();
  const Vec2 x1 = c.input(tau_j_);
  const Vec2 qdd = c.input(qdd_);
  const Vec2 u_minus_x1 = Vec2(c.input(u_)) - x1;
  const Vec2 l1 = Lambda1(c.time());
  const Vec2 l2 = Lambda2Of(l1, u_minus_x1, qdd);  // one exp per evaluation, not two
  for (int i = 0; i < 2; ++i) {
    const double x1_err = x(i) - x1(i);
    const double sw = Saturate(x1_err, params_.eps_o);
    const double gamma_2 = l2(i) / l1(i) * params_.gamma_1(i);
    derivatives(i) = -params_.gamma_1(i) * x1_err - l1(i) * sw + x(2 + i);
    derivatives(2 + i) = -gamma_2 * x1_err - l2(i) * sw + a_hat_inv_(i) * u_minus_x1(i) -
                         k_j_hat_(i) * qdd(i);
  }
}

}  // namespace blockwork::robot
