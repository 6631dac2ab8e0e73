#include <blockwork/blocks/robot/stribeck_friction.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>

namespace blockwork::robot {

namespace {
constexpr const char* kKind = "StribeckFriction";
}

void StribeckFrictionParams::Validate(const std::string& name) const {
  block_checks::CheckNonNegative(kKind, name, "mu_c", mu_c);
  block_checks::CheckNonNegative(kKind, name, "mu_s", mu_s);
  if (mu_s < mu_c) {
    block_checks::Throw(kKind, name, "mu_s", block_checks::FormatDouble(mu_s),
                        ">= mu_c = " + block_checks::FormatDouble(mu_c) +
                            " (static friction is not below Coulomb friction)");
  }
  block_checks::CheckNonNegative(kKind, name, "rho", rho);
  block_checks::CheckPositive(kKind, name, "k", k);
  block_checks::CheckPositive(kKind, name, "eps_v", eps_v);
  if (sign_mode != SignMode::kExact && sign_mode != SignMode::kTanh) {
    block_checks::Throw(kKind, name, "sign_mode",
                        std::to_string(static_cast<int>(sign_mode)), "kExact or kTanh");
  }
}

double FrictionCoefficient(const StribeckFrictionParams& p, double s) {
  return p.mu_c + (p.rho / p.k) * s + (p.mu_s - p.mu_c) * std::exp(-p.k * s);
}

StribeckFriction::StribeckFriction(StribeckFrictionParams params, std::string name)
    : LeafSystem(name), params_(params) {
  params_.Validate(name);
  xd_ = DeclareInputPort("xd", 2);
  F_n_ = DeclareInputPort("F_n", 2);
  DeclareVectorOutputPort("F_t", 2, Feedthrough::On({xd_, F_n_}), &StribeckFriction::CalcFt);
  DeclareVectorOutputPort("mu", 1, Feedthrough::On({xd_}), &StribeckFriction::CalcMu);
  if (params_.sign_mode == SignMode::kExact) {
    DeclareWitnessFunction(
        "sliding_velocity", CrossingDirection::kBoth, Feedthrough::On({xd_}),
        [this](const Context& c) { return c.input(xd_)(0); },
        [](Context&) {});  // the stop at the reversal is the point
  }
}

void StribeckFriction::CalcFt(const Context& c, VectorRef y) const {
  const double nu = c.input(xd_)(0);
  const double w = std::abs(c.input(F_n_)(1));
  y(0) = FrictionCoefficient(params_, std::abs(nu)) * w *
         SignFunction(params_.sign_mode, nu, params_.eps_v);
  y(1) = 0.0;
}

void StribeckFriction::CalcMu(const Context& c, VectorRef y) const {
  y(0) = FrictionCoefficient(params_, std::abs(c.input(xd_)(0)));
}

}  // namespace blockwork::robot
