// Second-order state-variable derivative filter (spec §6). See derivative_filter.h.
#include "blocks/robot/derivative_filter.h"

#include <cmath>
#include <sstream>

namespace blockwork::robot {

void DerivativeFilterParams::Validate(const std::string& who) const {
  if (size < 1) {
    throw Error("DerivativeFilter '" + who + "': parameter 'size' is " + std::to_string(size) +
                "; expected >= 1");
  }
  if (!std::isfinite(omega_f) || !(omega_f > 0.0)) {
    std::ostringstream os;
    os << "DerivativeFilter '" << who << "': parameter 'omega_f' is " << omega_f
       << "; expected a finite number > 0";
    throw Error(os.str());
  }
}

DerivativeFilter::DerivativeFilter(DerivativeFilterParams params, std::string name)
    : LeafSystem(name), params_(params) {
  params_.Validate(name);
  const int n = params_.size;
  u_ = DeclareInputPort("u", n);
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("z1_" + std::to_string(i));
  for (int i = 0; i < n; ++i) names.push_back("z2_" + std::to_string(i));
  DeclareContinuousState(Vector::Zero(2 * n), std::move(names));
  y_out_ = DeclareStateOutputPort("y", 0, n);  // y = z1, ẏ = z2: views of the state
  yd_out_ = DeclareStateOutputPort("yd", n, n);
  ydd_out_ = DeclareVectorOutputPort("ydd", n, Feedthrough::On({u_}), &DerivativeFilter::CalcYdd);
  DeclareInitializationEvent([this](Context& c) { StartAtRest(c); });
}

void DerivativeFilter::StartAtRest(Context& c) const {
  const int n = params_.size;
  VectorMap z = c.get_mutable_continuous_state();
  z.head(n) = c.input(u_);
  z.tail(n).setZero();
}

void DerivativeFilter::CalcYdd(const Context& c, VectorRef out) const {
  const int n = params_.size;
  const double w = params_.omega_f;
  const ConstVectorMap z = c.continuous_state();
  out = w * w * (c.input(u_) - z.head(n)) - 2.0 * w * z.tail(n);
}

void DerivativeFilter::DoCalcTimeDerivatives(const Context& c, VectorRef derivatives) const {
  const int n = params_.size;
  const double w = params_.omega_f;
  const ConstVectorMap z = c.continuous_state();
  derivatives.head(n) = z.tail(n);
  derivatives.tail(n) = w * w * (c.input(u_) - z.head(n)) - 2.0 * w * z.tail(n);
}

}  // namespace blockwork::robot
