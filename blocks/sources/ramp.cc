#include <blockwork/blocks/sources/ramp.h>

#include <blockwork/blocks/block_checks.h>

#include <algorithm>

namespace blockwork {

Ramp::Ramp(const Vector& slope, double start_time, const Vector& initial_output, std::string name)
    : LeafSystem(std::move(name)), slope_(slope), start_time_(start_time), initial_output_(initial_output) {
  const std::string kind = "Ramp";
  if (slope_.size() == 0) block_checks::Throw(kind, this->name(), "slope", "empty", "at least one entry");
  block_checks::CheckSize(kind, this->name(), "slope", static_cast<int>(slope_.size()));
  const int n = size();
  block_checks::CheckVectorSize(kind, this->name(), "initial_output", initial_output_, n);
  block_checks::CheckFinite(kind, this->name(), "slope", slope_);
  block_checks::CheckFinite(kind, this->name(), "initial_output", initial_output_);
  block_checks::CheckFinite(kind, this->name(), "start_time", start_time_);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::None(), &Ramp::CalcY);
  DeclareTimeBreakpoints({start_time_});
}

Ramp::Ramp(double slope, double start_time, double initial_output, int size, std::string name)
    : Ramp(block_checks::Repeated("Ramp", name, slope, size), start_time,
           block_checks::Repeated("Ramp", name, initial_output, size), name) {}

void Ramp::CalcY(const Context& context, VectorRef y) const {
  y = initial_output_ + std::max(0.0, context.time() - start_time_) * slope_;
}

}  // namespace blockwork
