// Friction MRAC (docs/model.md §8). See friction_mrac.h.
#include <blockwork/blocks/robot/friction_mrac.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/blocks/robot/switching.h>

#include <cmath>

namespace blockwork::robot {

namespace {
constexpr const char* kKind = "FrictionMRAC";
}  // namespace

void FrictionMracParams::Validate(const std::string& who) const {
  using block_checks::CheckNonNegative;
  using block_checks::CheckPositive;
  CheckPositive(kKind, who, "rho_f", rho_f);
  CheckNonNegative(kKind, who, "eta", eta);
  CheckPositive(kKind, who, "f_min", f_min);
  CheckPositive(kKind, who, "v_min", v_min);
  block_checks::CheckFinite(kKind, who, "mu_hat0", mu_hat0);
  block_checks::CheckFinite(kKind, who, "lambda_hat0", lambda_hat0);
  block_checks::CheckFinite(kKind, who, "rho_hat0", rho_hat0);
  block_checks::CheckFinite(kKind, who, "k_hat0", k_hat0);
  CheckPositive(kKind, who, "eps_v", eps_v);
  // With the tanh sign, μ_m = μ |tanh(ν/ε_v)| reads low near ν = 0
  // (docs/model.md §8): below 3 ε_v the estimator would learn a wrong μ.
  if (sign_mode == SignMode::kTanh && v_min < 3.0 * eps_v) {
    block_checks::Throw(kKind, who, "v_min", block_checks::FormatDouble(v_min),
                        ">= 3 eps_v = " + block_checks::FormatDouble(3.0 * eps_v) +
                            " with the tanh sign");
  }
}

FrictionMRAC::FrictionMRAC(FrictionMracParams params, std::string name)
    : LeafSystem(name), params_(params) {
  params_.Validate(name);
  xd_ = DeclareInputPort("xd", 2);
  xdd_ = DeclareInputPort("xdd", 2);
  f_s_ = DeclareInputPort("F_s", 2);
  s_r_prime_ = DeclareInputPort("s_r_prime", 2);
  Vector x0(4);
  x0 << params_.mu_hat0, params_.lambda_hat0, params_.rho_hat0, params_.k_hat0;
  DeclareContinuousState(x0, {"mu_hat", "lambda_hat", "rho_hat", "k_hat"});
  mu_hat_out_ = DeclareStateOutputPort("mu_hat", 0, 1);  // a view of the state
  ft_hat_out_ = DeclareVectorOutputPort("Ft_hat", 2, Feedthrough::On({xd_, f_s_}),
                                        &FrictionMRAC::CalcFtHat);
  if (params_.locate_guard_switches) {
    // The handlers do nothing: stopping there restarts the integrator on the
    // other side of the switch.
    DeclareWitnessFunction(
        "adaptation_speed", CrossingDirection::kBoth, Feedthrough::On({xd_}),
        [this](const Context& c) { return std::abs(c.input(xd_)(0)) - params_.v_min; }, [](Context&) {});
    DeclareWitnessFunction(
        "adaptation_load", CrossingDirection::kBoth, Feedthrough::On({f_s_}),
        [this](const Context& c) { return std::abs(c.input(f_s_)(1)) - params_.f_min; }, [](Context&) {});
  }
}

bool FrictionMRAC::IsAdapting(const Context& c) const {
  const double w = std::abs(c.input(f_s_)(1));
  const double s = std::abs(c.input(xd_)(0));
  return w > params_.f_min && s > params_.v_min;
}

void FrictionMRAC::CalcFtHat(const Context& c, VectorRef out) const {
  const double nu = c.input(xd_)(0);
  const double w = std::abs(c.input(f_s_)(1));
  out(0) = c.continuous_state()(0) * w * SignFunction(params_.sign_mode, nu, params_.eps_v);
  out(1) = 0.0;
}

void FrictionMRAC::DoCalcTimeDerivatives(const Context& c, VectorRef derivatives) const {
  if (!IsAdapting(c)) {
    // Frozen: no division by a vanishing load, no learning from a reading
    // that the sign regularization distorts.
    derivatives.head<4>().setZero();  // fixed size: two stores, not a memset call
    return;
  }
  const ConstVectorMap x = c.continuous_state();
  const double mu_hat = x(0), lambda_hat = x(1), rho_hat = x(2), k_hat = x(3);
  const double nu = c.input(xd_)(0);
  const double nu_dot = c.input(xdd_)(0);
  const double s = std::abs(nu);
  const double s_dot = Sign(nu) * nu_dot;  // s > v_min > 0 here, so Sign(nu) is ±1
  const double f_t = c.input(f_s_)(0);
  const double w = std::abs(c.input(f_s_)(1));
  const double mu_m = std::abs(f_t) / w;
  const double mu_err = mu_hat - mu_m;
  const double sgn = SignFunction(params_.sign_mode, nu, params_.eps_v);
  const double coupling = w * sgn * c.input(s_r_prime_)(0);
  const double rf = params_.rho_f;
  derivatives(0) = s_dot * (lambda_hat + rho_hat * s - k_hat * mu_hat) -
                   (params_.eta + std::abs(k_hat * s_dot)) * mu_err - coupling;
  derivatives(1) = -s_dot * mu_err / rf;
  derivatives(2) = -s_dot * s * mu_err / rf;
  derivatives(3) = s_dot * mu_m * mu_err / rf;
}

}  // namespace blockwork::robot
