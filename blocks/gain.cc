#include <blockwork/blocks/gain.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

Gain::Gain(const Matrix& K, std::string name)
    : LeafSystem(std::move(name)), scalar_(false),
      rows_(static_cast<int>(K.rows())), cols_(static_cast<int>(K.cols())) {
  if (rows_ == 0 || cols_ == 0) {
    block_checks::Throw("Gain", this->name(), "K",
                        std::to_string(rows_) + " x " + std::to_string(cols_),
                        "a matrix with at least one row and one column");
  }
  const Vector flat = Eigen::Map<const Vector>(K.data(), K.size());
  block_checks::CheckFinite("Gain", this->name(), "K", flat);
  gain_ = DeclareNumericParameter("gain", flat);
  u_ = DeclareInputPort("u", cols_);
  y_ = DeclareVectorOutputPort("y", rows_, Feedthrough::On({u_}), &Gain::CalcY);
}

Gain::Gain(double k, int size, std::string name)
    : LeafSystem(std::move(name)), scalar_(true), rows_(size), cols_(size) {
  block_checks::CheckSize("Gain", this->name(), "size", size);
  block_checks::CheckFinite("Gain", this->name(), "k", Vector::Constant(1, k));
  gain_ = DeclareNumericParameter("gain", Vector::Constant(1, k));
  u_ = DeclareInputPort("u", size);
  y_ = DeclareVectorOutputPort("y", size, Feedthrough::On({u_}), &Gain::CalcY);
}

void Gain::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap k = context.numeric_parameter(gain_);
  const ConstVectorMap u = context.input(u_);
  if (scalar_) {
    y = k[0] * u;
  } else {
    // noalias: y never overlaps u (separate buffers), so Eigen writes the
    // product straight into y with no temporary.
    y.noalias() = Eigen::Map<const Matrix>(k.data(), rows_, cols_) * u;
  }
}

Matrix Gain::GetGain(const Context& context) const {
  const ConstVectorMap k = block_checks::OwnContext(*this, context).numeric_parameter(gain_);
  if (scalar_) return k[0] * Matrix::Identity(rows_, cols_);
  return Eigen::Map<const Matrix>(k.data(), rows_, cols_);
}

void Gain::SetGain(Context& context, const Matrix& K) const {
  const int want_rows = scalar_ ? 1 : rows_;
  const int want_cols = scalar_ ? 1 : cols_;
  if (K.rows() != want_rows || K.cols() != want_cols) {
    block_checks::Throw("Gain", name(), "gain",
                        "a " + std::to_string(K.rows()) + " x " + std::to_string(K.cols()) + " matrix",
                        "a " + std::to_string(want_rows) + " x " + std::to_string(want_cols) +
                            " matrix" + (scalar_ ? " (the scalar form stores one number)" : ""));
  }
  const Vector flat = Eigen::Map<const Vector>(K.data(), K.size());
  block_checks::CheckFinite("Gain", name(), "gain", flat);  // as the constructors check it
  block_checks::OwnContext(*this, context).get_mutable_numeric_parameter(gain_) = flat;
}

}  // namespace blockwork
