#include <blockwork/blocks/function_block.h>

#include <blockwork/blocks/block_checks.h>

#include <limits>

namespace blockwork {

FunctionBlock::FunctionBlock(int input_size, int output_size, Function f, bool direct_feedthrough,
                             std::string name)
    : LeafSystem(std::move(name)), input_size_(input_size), output_size_(output_size),
      f_(std::move(f)), direct_feedthrough_(direct_feedthrough) {
  const std::string kind = "FunctionBlock";
  if (input_size_ < 0) {
    block_checks::Throw(kind, this->name(), "input_size", std::to_string(input_size_),
                        "a size >= 0 (0: no input port)");
  }
  block_checks::CheckSize(kind, this->name(), "output_size", output_size_);
  if (!f_) block_checks::Throw(kind, this->name(), "f", "empty", "a callable");
  if (input_size_ > 0) u_ = DeclareInputPort("u", input_size_);
  const Feedthrough feedthrough =
      (direct_feedthrough_ && input_size_ > 0) ? Feedthrough::On({u_}) : Feedthrough::None();
  // The model is copied into every context: each one owns a Vector of size
  // p, so a right-sized write allocates nothing. The port inherits the
  // entry's feedthrough.
  value_ = DeclareCacheEntry<Vector>("value", feedthrough, &FunctionBlock::CalcValue, {},
                                     Vector(Vector::Zero(output_size_)));
  y_ = DeclareVectorOutputPort("y", output_size_, Feedthrough::None(), &FunctionBlock::CalcY, {value_});
}

void FunctionBlock::CalcValue(const Context& context, Vector& y) const {
  if (direct_feedthrough_ && input_size_ > 0) {
    f_(context.time(), context.input(u_), y);
  } else {
    f_(context.time(), ConstVectorMap(nullptr, 0), y);
  }
  if (y.size() != output_size_) ThrowWrongSize(context.time(), y);
}

void FunctionBlock::CalcY(const Context& context, VectorRef y) const { y = context.cache<Vector>(value_); }

void FunctionBlock::ThrowWrongSize(double t, Vector& y) const {
  const long written = static_cast<long>(y.size());
  // Leave the context consistent for whoever reads it next: size p, no value.
  y = Vector::Constant(output_size_, std::numeric_limits<double>::quiet_NaN());
  throw Error("FunctionBlock '" + name() + "': the function wrote an output of size " + std::to_string(written) +
              "; expected " + std::to_string(output_size_) + " (at t = " + block_checks::FormatDouble(t) + ")");
}

}  // namespace blockwork
