#include <blockwork/blocks/first_order_lag.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

namespace {
Vector BroadcastTau(const std::string& name, double tau, int size) {
  block_checks::CheckSize("FirstOrderLag", name, "size", size);
  block_checks::CheckPositive("FirstOrderLag", name, "tau", tau);
  return Vector::Constant(size, tau);
}
}  // namespace

FirstOrderLag::FirstOrderLag(const Vector& tau, std::string name, Options options)
    : LeafSystem(std::move(name)), size_(static_cast<int>(tau.size())),
      start_at_rest_(options.start_at_rest) {
  const std::string kind = "FirstOrderLag";
  if (size_ == 0) block_checks::Throw(kind, this->name(), "tau", "empty", "at least one entry");
  block_checks::CheckPositive(kind, this->name(), "tau", tau);
  Vector x0 = options.initial_value.size() == 0 ? Vector::Zero(size_) : options.initial_value;
  block_checks::CheckVectorSize(kind, this->name(), "initial_value", x0, size_);
  block_checks::CheckFinite(kind, this->name(), "initial_value", x0);

  tau_ = DeclareNumericParameter("tau", tau);
  DeclareContinuousState(x0);
  u_ = DeclareInputPort("u", size_);
  y_ = DeclareStateOutputPort("y", 0, size_);  // a view of the state: nothing computes or copies y
  if (start_at_rest_) {
    const InputPortIndex u = u_;
    DeclareInitializationEvent([u](Context& c) { c.get_mutable_continuous_state() = c.input(u); });
  }
}

FirstOrderLag::FirstOrderLag(double tau, int size, std::string name, Options options)
    : FirstOrderLag(BroadcastTau(name, tau, size), name, std::move(options)) {}

void FirstOrderLag::DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const {
  derivatives = (context.input(u_) - context.continuous_state())
                    .cwiseQuotient(context.numeric_parameter(tau_));
}

}  // namespace blockwork
