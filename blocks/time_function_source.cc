#include <blockwork/blocks/time_function_source.h>

#include <blockwork/blocks/block_checks.h>

#include <cmath>

namespace blockwork {

TimeFunctionSource::TimeFunctionSource(int size, ReturningFunction f, std::string name,
                                       std::vector<double> breakpoints)
    : LeafSystem(std::move(name)), size_(size), returning_(std::move(f)) {
  if (!returning_) block_checks::Throw("TimeFunctionSource", this->name(), "f", "empty", "a callable");
  Init(std::move(breakpoints));
}

TimeFunctionSource::TimeFunctionSource(int size, WritingFunction f, std::string name,
                                       std::vector<double> breakpoints)
    : LeafSystem(std::move(name)), size_(size), writing_(std::move(f)) {
  if (!writing_) block_checks::Throw("TimeFunctionSource", this->name(), "f", "empty", "a callable");
  Init(std::move(breakpoints));
}

void TimeFunctionSource::Init(std::vector<double> breakpoints) {
  block_checks::CheckSize("TimeFunctionSource", name(), "size", size_);
  for (double t : breakpoints) {
    if (!std::isfinite(t)) {
      block_checks::Throw("TimeFunctionSource", name(), "breakpoints", block_checks::FormatDouble(t),
                          "finite times");
    }
  }
  if (returning_) {
    y_ = DeclareVectorOutputPort("y", size_, Feedthrough::None(), &TimeFunctionSource::CalcReturning);
  } else {
    y_ = DeclareVectorOutputPort("y", size_, Feedthrough::None(), &TimeFunctionSource::CalcWriting);
  }
  if (!breakpoints.empty()) DeclareTimeBreakpoints(std::move(breakpoints));
}

void TimeFunctionSource::CalcReturning(const Context& context, VectorRef y) const {
  const double t = context.time();
  const Vector value = returning_(t);
  if (value.size() != size_) ThrowWrongSize(t, static_cast<long>(value.size()));
  y = value;
}

void TimeFunctionSource::CalcWriting(const Context& context, VectorRef y) const {
  writing_(context.time(), y);
}

void TimeFunctionSource::ThrowWrongSize(double t, long returned) const {
  throw Error("TimeFunctionSource '" + name() + "': the function returned a vector of size " +
              std::to_string(returned) + " at t = " + block_checks::FormatDouble(t) +
              " for output port '" + get_output_port(y_).qualified_name() + "' of size " +
              std::to_string(size_));
}

}  // namespace blockwork
