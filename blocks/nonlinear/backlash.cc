#include <blockwork/blocks/nonlinear/backlash.h>

#include <blockwork/blocks/block_checks.h>

#include <algorithm>
#include <string>

namespace blockwork {

Backlash::Backlash(const Vector& width, const Vector& initial_output, std::string name, bool zero_crossings)
    : LeafSystem(std::move(name)), width_(width), zero_crossings_(zero_crossings) {
  const std::string kind = "Backlash";
  const int n = static_cast<int>(width_.size());
  if (n == 0) block_checks::Throw(kind, this->name(), "width", "empty", "at least one entry");
  block_checks::CheckSize(kind, this->name(), "size", n);
  block_checks::CheckNonNegative(kind, this->name(), "width", width_);
  const Vector y0 = initial_output.size() == 0 ? Vector::Zero(n) : initial_output;
  block_checks::CheckVectorSize(kind, this->name(), "initial_output", y0, n);
  block_checks::CheckFinite(kind, this->name(), "initial_output", y0);

  DeclareDiscreteState(y0);
  u_ = DeclareInputPort("u", n);
  y_ = DeclareVectorOutputPort("y", n, Feedthrough::On({u_}), &Backlash::CalcY);
  DeclarePerStepPublish([this](Context& c) { return Reanchor(c); });
  if (!zero_crossings_) return;
  const InputPortIndex u = u_;
  for (int i = 0; i < n; ++i) {
    const double half = 0.5 * width_[i];
    if (half == 0.0) continue;  // y = u: nothing to locate
    DeclareSwitchWitness("u" + std::to_string(i) + "_up", CrossingDirection::kRising, Feedthrough::On({u}),
                         [u, i, half](const Context& c) { return c.input(u)(i) - half - c.discrete_state()(i); });
    DeclareSwitchWitness("u" + std::to_string(i) + "_down", CrossingDirection::kFalling, Feedthrough::On({u}),
                         [u, i, half](const Context& c) { return c.input(u)(i) + half - c.discrete_state()(i); });
  }
}

Backlash::Backlash(double width, double initial_output, int size, std::string name, bool zero_crossings)
    : Backlash(block_checks::Repeated("Backlash", name, width, size),
               block_checks::Repeated("Backlash", name, initial_output, size), name, zero_crossings) {}

void Backlash::CalcY(const Context& context, VectorRef y) const {
  const ConstVectorMap u = context.input(u_);
  const ConstVectorMap hold = context.discrete_state();
  for (int i = 0; i < u.size(); ++i) {
    const double half = 0.5 * width_[i];
    y(i) = std::min(std::max(hold(i), u(i) - half), u(i) + half);
  }
}

EventStatus Backlash::Reanchor(Context& context) const {
  const ConstVectorMap u = context.input(u_);
  VectorMap hold = context.get_mutable_discrete_state();
  bool changed = false;
  for (int i = 0; i < u.size(); ++i) {
    const double half = 0.5 * width_[i];
    const double y = std::min(std::max(hold(i), u(i) - half), u(i) + half);
    changed = changed || y != hold(i);
    hold(i) = y;
  }
  return changed ? EventStatus::Succeeded() : EventStatus::DidNothing();
}

}  // namespace blockwork
