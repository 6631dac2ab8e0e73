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

// Plain loops: n is small (2 here) and known only at run time, where Eigen's
// size-generic expressions cost several times the arithmetic.
void DerivativeFilter::CalcYdd(const Context& c, VectorRef out) const {
  const int n = params_.size;
  const double w = params_.omega_f;
  const double* z = c.continuous_state().data();
  const double* u = c.input(u_).data();
  for (int i = 0; i < n; ++i) out[i] = w * w * (u[i] - z[i]) - 2.0 * w * z[n + i];
}

void DerivativeFilter::DoCalcTimeDerivatives(const Context& c, VectorRef derivatives) const {
  const int n = params_.size;
  const double w = params_.omega_f;
  const double* z = c.continuous_state().data();
  const double* u = c.input(u_).data();
  for (int i = 0; i < n; ++i) {
    derivatives[i] = z[n + i];
    derivatives[n + i] = w * w * (u[i] - z[i]) - 2.0 * w * z[n + i];
  }
}

}  // namespace blockwork::robot
