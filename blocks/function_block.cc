#include <blockwork/blocks/function_block.h>

#include <blockwork/blocks/block_checks.h>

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
  y_ = DeclareVectorOutputPort("y", output_size_, feedthrough, &FunctionBlock::CalcY);
}

void FunctionBlock::CalcY(const Context& context, VectorRef y) const {
  if (direct_feedthrough_ && input_size_ > 0) {
    f_(context.time(), context.input(u_), y);
  } else {
    f_(context.time(), ConstVectorMap(nullptr, 0), y);
  }
}

}  // namespace blockwork
