#include <blockwork/blocks/linear/transfer_function.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

namespace {

constexpr const char* kKind = "TransferFunction";

}  // namespace

// The normalized coefficients: den / a_0, and num / a_0 without its leading
// zeros, padded in front to den's size.
TransferFunction::Coefficients TransferFunction::Normalize(const std::string& name, const Vector& num, const Vector& den) {
  if (num.size() == 0) block_checks::Throw(kKind, name, "num", "empty", "at least one coefficient");
  if (den.size() == 0) block_checks::Throw(kKind, name, "den", "empty", "at least one coefficient");
  block_checks::CheckFinite(kKind, name, "num", num);
  block_checks::CheckFinite(kKind, name, "den", den);
  if (den[0] == 0.0) {
    block_checks::Throw(kKind, name, "den", block_checks::FormatVector(den),
                        "a non-zero leading coefficient (descending powers)");
  }
  if (den.size() - 1 > kMaxOrder) {
    block_checks::Throw(kKind, name, "den", "of degree " + std::to_string(den.size() - 1),
                        "degree <= " + std::to_string(kMaxOrder));
  }
  Eigen::Index lead = 0;  // the first non-zero coefficient of num (or its last one)
  while (lead + 1 < num.size() && num[lead] == 0.0) ++lead;
  const Eigen::Index num_degree = num.size() - 1 - lead;
  if (num_degree > den.size() - 1) {
    block_checks::Throw(kKind, name, "num", block_checks::FormatVector(num) + " (degree " +
                                                std::to_string(num_degree) + ")",
                        "degree <= " + std::to_string(den.size() - 1) + ", the degree of den (a proper function)");
  }
  Coefficients c{Vector::Zero(den.size()), den / den[0]};
  c.num.tail(num_degree + 1) = num.tail(num_degree + 1) / den[0];
  c.den[0] = 1.0;
  return c;
}

// The controllable canonical form of transfer_function.h.
AffineMatrices TransferFunction::Realize(const Coefficients& c) {
  const Eigen::Index n = c.den.size() - 1;
  AffineMatrices m{Matrix::Zero(n, n), Matrix::Zero(n, 1), Vector(), Matrix(1, n), Matrix(1, 1), Vector()};
  const double d = c.num[0];
  for (Eigen::Index i = 0; i < n; ++i) {
    m.A(0, i) = -c.den[i + 1];
    m.C(0, i) = c.num[i + 1] - d * c.den[i + 1];
  }
  for (Eigen::Index i = 1; i < n; ++i) m.A(i, i - 1) = 1.0;
  if (n > 0) m.B(0, 0) = 1.0;
  m.D(0, 0) = d;
  return m;
}

TransferFunction::TransferFunction(const Vector& num, const Vector& den, double period, std::string name)
    : TransferFunction(Normalize(name, num, den), period, name) {}

TransferFunction::TransferFunction(Coefficients c, double period, std::string name)
    : AffineSystemBase(kKind, Realize(c), period, std::move(name), Vector()), num_(std::move(c.num)),
      den_(std::move(c.den)) {}

}  // namespace blockwork
