#include <blockwork/blocks/product.h>

#include <blockwork/blocks/block_checks.h>

namespace blockwork {

Product::Product(int size, std::string name) : LeafSystem(std::move(name)), size_(size) {
  block_checks::CheckSize("Product", this->name(), "size", size_);
  u0_ = DeclareInputPort("u0", size_);
  u1_ = DeclareInputPort("u1", size_);
  y_ = DeclareVectorOutputPort("y", size_, Feedthrough::All(), &Product::CalcY);
}

void Product::CalcY(const Context& context, VectorRef y) const {
  y = context.input(u0_).cwiseProduct(context.input(u1_));
}

}  // namespace blockwork
