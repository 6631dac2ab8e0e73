#include <blockwork/blocks/control/pid_controller.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/blocks/control/pid_parameters.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace blockwork {

namespace {
constexpr const char* kKind = "PidController";
}  // namespace

PidController::PidController(const Vector& kp, const Vector& ki, const Vector& kd, const Vector& filter_coefficient,
                             std::string name, Options options)
    : LeafSystem(std::move(name)), size_(static_cast<int>(kp.size())), kp_(kp), ki_(ki), kd_(kd),
      n_(filter_coefficient), at_rest_(options.derivative_at_rest), zero_crossings_(options.zero_crossings) {
  const std::string& me = this->name();
  internal::CheckPidGains(kKind, me, kp_, ki_, kd_);
  const int n = size_;
  block_checks::CheckVectorSize(kKind, me, "filter_coefficient", n_, n);
  block_checks::CheckPositive(kKind, me, "filter_coefficient", n_);
  internal::PidLimits checked =
      internal::CheckPidLimits(kKind, me, n, options.kb, options.lower, options.upper, options.initial_integral);
  kb_ = std::move(checked.kb);
  lower_ = std::move(checked.lower);
  upper_ = std::move(checked.upper);
  const Vector& i0 = checked.initial_integral;

  Vector x0 = Vector::Zero(2 * n);
  x0.head(n) = i0;
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("integral" + std::to_string(i));
  for (int i = 0; i < n; ++i) names.push_back("filter" + std::to_string(i));
  DeclareContinuousState(x0, std::move(names));
  e_ = DeclareInputPort("e", n);
  const bool feeds = (kp_.array() != 0.0).any() || (kd_.array() != 0.0).any();
  y_ = DeclareVectorOutputPort("y", n, feeds ? Feedthrough::On({e_}) : Feedthrough::None(), &PidController::CalcY);
  if (at_rest_) {
    DeclareInitializationEvent([this](Context& c) { c.get_mutable_continuous_state().tail(size_) = c.input(e_); });
  }
  if (zero_crossings_) {
    for (int i = 0; i < n; ++i) {
      const auto declare = [&](const char* suffix, double limit) {
        if (!std::isfinite(limit)) return;
        DeclareSwitchWitness("u" + std::to_string(i) + suffix, CrossingDirection::kBoth, Feedthrough::On({e_}),
                             [this, i, limit](const Context& c) { return Unsaturated(c, i) - limit; });
      };
      declare("_upper", upper_[i]);
      declare("_lower", lower_[i]);
    }
  }
}

PidController::PidController(double kp, double ki, double kd, double filter_coefficient, int size,
                             std::string name, Options options)
    : PidController(block_checks::Repeated(kKind, name, kp, size), Vector::Constant(std::max(size, 0), ki),
                    Vector::Constant(std::max(size, 0), kd), Vector::Constant(std::max(size, 0), filter_coefficient),
                    name, std::move(options)) {}

double PidController::unsaturated(const Context& context, int i) const {
  if (i < 0 || i >= size_)
    block_checks::Throw(kKind, name(), "entry", std::to_string(i), "0 <= entry < " + std::to_string(size_));
  return Unsaturated(block_checks::OwnContext(*this, context), i);
}

double PidController::Unsaturated(const Context& own, int i) const {
  const double e = own.input(e_)[i];
  const ConstVectorMap x = own.continuous_state();
  return kp_[i] * e + x[i] + kd_[i] * n_[i] * (e - x[size_ + i]);
}

void PidController::CalcY(const Context& context, VectorRef y) const {
  for (int i = 0; i < size_; ++i) y[i] = std::min(std::max(Unsaturated(context, i), lower_[i]), upper_[i]);
}

void PidController::DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const {
  const ConstVectorMap e = context.input(e_);
  const ConstVectorMap x = context.continuous_state();
  for (int i = 0; i < size_; ++i) {
    const double u = Unsaturated(context, i);
    const double y = std::min(std::max(u, lower_[i]), upper_[i]);
    derivatives[i] = ki_[i] * e[i] + kb_[i] * (y - u);
    derivatives[size_ + i] = n_[i] * (e[i] - x[size_ + i]);
  }
}

}  // namespace blockwork
