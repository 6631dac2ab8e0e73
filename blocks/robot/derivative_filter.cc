// Second-order state-variable derivative filter (docs/model.md §6). See derivative_filter.h.
#include <blockwork/blocks/robot/derivative_filter.h>

#include <blockwork/blocks/block_checks.h>

#include <string>
#include <utility>
#include <vector>

namespace blockwork::robot {

namespace {
constexpr const char* kKind = "DerivativeFilter";
}  // namespace

void DerivativeFilterParams::Validate(const std::string& who) const {
  block_checks::CheckSize(kKind, who, "size", size);
  block_checks::CheckPositive(kKind, who, "omega_f", omega_f);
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

namespace {
// ẏ's and ÿ's arithmetic on views of size N: N = 2 (the paper's loop) is
// unrolled; any other n runs Eigen's size-generic code.
template <int N>
struct FilterMath {
  using V = Eigen::Matrix<double, N, 1>;
  using In = Eigen::Map<const V>;
  using Out = Eigen::Map<V>;
  static void Ydd(double w, int n, const double* z, const double* u, double* out) {
    Out(out, n) = w * w * (In(u, n) - In(z, n)) - 2.0 * w * In(z + n, n);
  }
  static void Derivatives(double w, int n, const double* z, const double* u, double* d) {
    Out(d, n) = In(z + n, n);
    Ydd(w, n, z, u, d + n);
  }
};
}  // namespace

void DerivativeFilter::CalcYdd(const Context& c, VectorRef out) const {
  const int n = params_.size;
  const double* z = c.continuous_state().data();
  const double* u = c.input(u_).data();
  if (n == 2) FilterMath<2>::Ydd(params_.omega_f, n, z, u, out.data());
  else FilterMath<Eigen::Dynamic>::Ydd(params_.omega_f, n, z, u, out.data());
}

void DerivativeFilter::DoCalcTimeDerivatives(const Context& c, VectorRef derivatives) const {
  const int n = params_.size;
  const double* z = c.continuous_state().data();
  const double* u = c.input(u_).data();
  if (n == 2) FilterMath<2>::Derivatives(params_.omega_f, n, z, u, derivatives.data());
  else FilterMath<Eigen::Dynamic>::Derivatives(params_.omega_f, n, z, u, derivatives.data());
}

}  // namespace blockwork::robot
