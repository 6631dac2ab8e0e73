#include <blockwork/blocks/control/pid_controller.h>

#include <blockwork/blocks/block_checks.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace blockwork {

namespace {
constexpr const char* kKind = "PidController";
constexpr double kInf = std::numeric_limits<double>::infinity();

Vector OrConstant(const Vector& v, int n, double value) {
  return v.size() == 0 ? Vector(Vector::Constant(n, value)) : v;
}
}  // namespace

PidController::PidController(const Vector& kp, const Vector& ki, const Vector& kd, const Vector& filter_coefficient,
                             std::string name, Options options)
    : LeafSystem(std::move(name)), size_(static_cast<int>(kp.size())), kp_(kp), ki_(ki), kd_(kd),
      n_(filter_coefficient), at_rest_(options.derivative_at_rest), zero_crossings_(options.zero_crossings) {
  const std::string& me = this->name();
  if (size_ == 0) block_checks::Throw(kKind, me, "kp", "empty", "at least one entry");
  block_checks::CheckSize(kKind, me, "kp", size_);
  const int n = size_;
  block_checks::CheckFinite(kKind, me, "kp", kp_);
  block_checks::CheckVectorSize(kKind, me, "ki", ki_, n);
  block_checks::CheckFinite(kKind, me, "ki", ki_);
  block_checks::CheckVectorSize(kKind, me, "kd", kd_, n);
  block_checks::CheckFinite(kKind, me, "kd", kd_);
  block_checks::CheckVectorSize(kKind, me, "filter_coefficient", n_, n);
  block_checks::CheckPositive(kKind, me, "filter_coefficient", n_);
  block_checks::CheckVectorSizeOrEmpty(kKind, me, "kb", options.kb, n);
  kb_ = OrConstant(options.kb, n, 0.0);
  block_checks::CheckNonNegative(kKind, me, "kb", kb_);
  block_checks::CheckVectorSizeOrEmpty(kKind, me, "lower", options.lower, n);
  block_checks::CheckVectorSizeOrEmpty(kKind, me, "upper", options.upper, n);
  lower_ = OrConstant(options.lower, n, -kInf);
  upper_ = OrConstant(options.upper, n, kInf);
  block_checks::CheckLimits(kKind, me, lower_, upper_);
  block_checks::CheckVectorSizeOrEmpty(kKind, me, "initial_integral", options.initial_integral, n);
  const Vector i0 = OrConstant(options.initial_integral, n, 0.0);
  block_checks::CheckFinite(kKind, me, "initial_integral", i0);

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
