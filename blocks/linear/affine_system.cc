#include <blockwork/blocks/linear/affine_system.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/framework/limits.h>

#include <cmath>

namespace blockwork {
namespace internal {

namespace {

std::string Shape(const Matrix& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

// The matrix `param` must be rows x cols (`why` says where the sizes come from).
void CheckShape(const std::string& kind, const std::string& name, const std::string& param, const Matrix& m,
                Eigen::Index rows, Eigen::Index cols, const std::string& why) {
  if (m.rows() != rows || m.cols() != cols) {
    block_checks::Throw(kind, name, param, "of shape " + Shape(m),
                        "shape " + std::to_string(rows) + "x" + std::to_string(cols) + " (" + why + ")");
  }
}

void CheckFiniteMatrix(const std::string& kind, const std::string& name, const std::string& param,
                       const Matrix& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (!std::isfinite(m(i, j))) {
        block_checks::Throw(kind, name, param,
                            "a " + Shape(m) + " matrix with " + param + "(" + std::to_string(i) + ", " +
                                std::to_string(j) + ") = " + block_checks::FormatDouble(m(i, j)),
                            "every entry finite");
      }
    }
  }
}

void CheckDimension(const std::string& kind, const std::string& name, const std::string& param,
                    Eigen::Index size, const std::string& what) {
  if (size > limits::kMaxVectorSize) {
    block_checks::Throw(kind, name, param, "of " + std::to_string(size) + " " + what,
                        "at most " + std::to_string(limits::kMaxVectorSize) + " (limits::kMaxVectorSize)");
  }
}

}  // namespace

AffineSystemBase::AffineSystemBase(const std::string& kind, AffineMatrices m, double period, std::string name,
                                   const Vector& x0)
    : LeafSystem(std::move(name)), A_(std::move(m.A)), B_(std::move(m.B)), C_(std::move(m.C)),
      D_(std::move(m.D)), f0_(std::move(m.f0)), y0_(std::move(m.y0)), x0_(x0), period_(period) {
  const std::string& self = this->name();
  if (A_.rows() != A_.cols()) block_checks::Throw(kind, self, "A", "of shape " + Shape(A_), "a square matrix");
  CheckDimension(kind, self, "A", A_.rows(), "rows");
  if (D_.rows() == 0 || D_.cols() == 0) {
    block_checks::Throw(kind, self, "D", "of shape " + Shape(D_),
                        "at least one row (outputs p) and one column (inputs m)");
  }
  CheckDimension(kind, self, "D", D_.rows(), "rows");
  CheckDimension(kind, self, "D", D_.cols(), "columns");
  const Eigen::Index n = A_.rows(), mu = D_.cols(), p = D_.rows();
  CheckShape(kind, self, "B", B_, n, mu, "n = rows of A by m = columns of D");
  CheckShape(kind, self, "C", C_, p, n, "p = rows of D by n = rows of A");
  if (f0_.size() == 0) f0_ = Vector::Zero(n);
  if (y0_.size() == 0) y0_ = Vector::Zero(p);
  if (x0_.size() == 0) x0_ = Vector::Zero(n);
  block_checks::CheckVectorSize(kind, self, "f0", f0_, static_cast<int>(n));
  block_checks::CheckVectorSize(kind, self, "y0", y0_, static_cast<int>(p));
  block_checks::CheckVectorSize(kind, self, "x0", x0_, static_cast<int>(n));
  CheckFiniteMatrix(kind, self, "A", A_);
  CheckFiniteMatrix(kind, self, "B", B_);
  CheckFiniteMatrix(kind, self, "C", C_);
  CheckFiniteMatrix(kind, self, "D", D_);
  block_checks::CheckFinite(kind, self, "f0", f0_);
  block_checks::CheckFinite(kind, self, "y0", y0_);
  block_checks::CheckFinite(kind, self, "x0", x0_);
  if (!(period_ == 0.0 || (period_ > 0.0 && std::isfinite(period_)))) {
    block_checks::Throw(kind, self, "period", block_checks::FormatDouble(period_),
                        "0 (continuous) or a finite value > 0 (discrete)");
  }
  feedthrough_ = (D_.array() != 0.0).any();

  u_ = DeclareInputPort("u", static_cast<int>(mu));
  y_ = DeclareVectorOutputPort("y", static_cast<int>(p), feedthrough_ ? Feedthrough::On({u_}) : Feedthrough::None(),
                               &AffineSystemBase::CalcY);
  if (n == 0) return;  // a static map y = D u + y0
  if (is_discrete()) {
    Vector xd(2 * n);
    xd << x0_, x0_;
    DeclareDiscreteState(xd);
    DeclarePeriodicDiscreteUpdate(period_, 0.0, &AffineSystemBase::Update);
  } else {
    DeclareContinuousState(x0_);
  }
}

void AffineSystemBase::CalcY(const Context& context, VectorRef y) const {
  y = y0_;
  const Eigen::Index n = A_.rows();
  if (n > 0) {
    // The current state x (continuous), or x[k], the first half of the discrete state.
    const ConstVectorMap x(is_discrete() ? context.discrete_state().data() : context.continuous_state().data(), n);
    y.noalias() += C_ * x;
  }
  if (feedthrough_) y.noalias() += D_ * context.input(u_);
}

void AffineSystemBase::DoCalcTimeDerivatives(const Context& context, VectorRef derivatives) const {
  derivatives = f0_;
  derivatives.noalias() += A_ * context.continuous_state();
  derivatives.noalias() += B_ * context.input(u_);
}

void AffineSystemBase::Update(const Context& context, VectorRef next) const {
  // [x[k]; x[k+1]] -> [x[k+1]; A x[k+1] + B u(t_{k+1}) + f0].
  const Eigen::Index n = A_.rows();
  const ConstVectorMap x_next(context.discrete_state().data() + n, n);
  next.head(n) = x_next;
  next.tail(n) = f0_;
  next.tail(n).noalias() += A_ * x_next;
  next.tail(n).noalias() += B_ * context.input(u_);
}

}  // namespace internal

AffineSystem::AffineSystem(const Matrix& A, const Matrix& B, const Vector& f0, const Matrix& C, const Matrix& D,
                           const Vector& y0, double period, std::string name, const Vector& x0)
    : AffineSystemBase("AffineSystem", AffineMatrices{A, B, f0, C, D, y0}, period, std::move(name), x0) {}

}  // namespace blockwork
