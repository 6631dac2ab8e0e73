#include <blockwork/blocks/discrete/discrete_integrator.h>

#include <blockwork/blocks/block_checks.h>

#include <limits>

namespace blockwork {

namespace {
constexpr const char* kKind = "DiscreteIntegrator";
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

const char* to_string(DiscreteIntegrationMethod method) {
  switch (method) {
    case DiscreteIntegrationMethod::kForwardEuler: return "forward_euler";
    case DiscreteIntegrationMethod::kBackwardEuler: return "backward_euler";
    case DiscreteIntegrationMethod::kTrapezoidal: return "trapezoidal";
  }
  return "unknown";
}

DiscreteIntegrationMethod ParseDiscreteIntegrationMethod(const std::string& kind, const std::string& name,
                                                         const std::string& text) {
  for (auto m : {DiscreteIntegrationMethod::kForwardEuler, DiscreteIntegrationMethod::kBackwardEuler,
                 DiscreteIntegrationMethod::kTrapezoidal}) {
    if (text == to_string(m)) return m;
  }
  block_checks::Throw(kind, name, "method", "'" + text + "'", "one of forward_euler, backward_euler, trapezoidal");
}

DiscreteIntegrator::DiscreteIntegrator(const Vector& gain, double period, std::string name, Options options)
    : LeafSystem(std::move(name)), gain_(gain), period_(period), offset_(options.offset),
      method_(options.method), size_(static_cast<int>(gain.size())) {
  const std::string& me = this->name();
  if (size_ == 0) block_checks::Throw(kKind, me, "gain", "empty", "at least one entry");
  block_checks::CheckSize(kKind, me, "gain", size_);
  block_checks::CheckFinite(kKind, me, "gain", gain_);
  block_checks::CheckPositive(kKind, me, "period", period_);
  block_checks::CheckNonNegative(kKind, me, "offset", offset_);
  if (to_string(method_) == std::string("unknown"))
    block_checks::Throw(kKind, me, "method", std::to_string(static_cast<int>(method_)),
                        "one of forward_euler, backward_euler, trapezoidal");
  Vector y0 = options.initial_value.size() == 0 ? Vector(Vector::Zero(size_)) : options.initial_value;
  block_checks::CheckVectorSize(kKind, me, "initial_value", y0, size_);
  block_checks::CheckFinite(kKind, me, "initial_value", y0);
  block_checks::CheckVectorSizeOrEmpty(kKind, me, "lower", options.lower, size_);
  block_checks::CheckVectorSizeOrEmpty(kKind, me, "upper", options.upper, size_);
  lower_ = options.lower.size() == 0 ? Vector(Vector::Constant(size_, -kInf)) : options.lower;
  upper_ = options.upper.size() == 0 ? Vector(Vector::Constant(size_, kInf)) : options.upper;
  block_checks::CheckLimits(kKind, me, lower_, upper_);
  for (int i = 0; i < size_; ++i) {
    if (!(y0[i] >= lower_[i] && y0[i] <= upper_[i]))
      block_checks::Throw(kKind, me, "initial_value", block_checks::FormatVector(y0),
                          "lower <= initial_value <= upper entrywise");
  }
  Vector x0 = Vector::Zero(2 * size_ + 1);
  x0.head(size_) = y0;
  DeclareDiscreteState(x0);
  u_ = DeclareInputPort("u", size_);
  y_ = DeclareVectorOutputPort("y", size_, Feedthrough::None(), &DiscreteIntegrator::CalcY);
  DeclarePeriodicDiscreteUpdate(period_, offset_, &DiscreteIntegrator::Update);
}

DiscreteIntegrator::DiscreteIntegrator(double gain, int size, double period, std::string name, Options options)
    : DiscreteIntegrator(block_checks::Repeated(kKind, name, gain, size), period, name, std::move(options)) {}

void DiscreteIntegrator::CalcY(const Context& context, VectorRef y) const {
  y = context.discrete_state().head(size_);
}

void DiscreteIntegrator::Update(const Context& context, VectorRef next) const {
  const ConstVectorMap x = context.discrete_state();
  const ConstVectorMap u = context.input(u_);
  const int n = size_;
  if (x[2 * n] != 0.0) {  // k >= 1: one step of the method from y_{k-1}
    const auto u_prev = x.segment(n, n);
    const auto y_prev = x.head(n);
    switch (method_) {
      case DiscreteIntegrationMethod::kForwardEuler:
        next.head(n) = y_prev + period_ * gain_.cwiseProduct(u_prev);
        break;
      case DiscreteIntegrationMethod::kBackwardEuler:
        next.head(n) = y_prev + period_ * gain_.cwiseProduct(u);
        break;
      case DiscreteIntegrationMethod::kTrapezoidal:
        next.head(n) = y_prev + (0.5 * period_) * gain_.cwiseProduct(u + u_prev);
        break;
    }
    next.head(n) = next.head(n).cwiseMax(lower_).cwiseMin(upper_);
  }
  next.segment(n, n) = u;
  next[2 * n] = 1.0;
}

}  // namespace blockwork
