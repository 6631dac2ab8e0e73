#include <blockwork/blocks/nonlinear/min_max.h>

#include <blockwork/blocks/block_checks.h>
#include <blockwork/framework/limits.h>

#include <string>

namespace blockwork {

std::string to_string(MinMaxFunction function) { return function == MinMaxFunction::kMin ? "min" : "max"; }

MinMaxFunction MinMaxFunctionFromString(const std::string& function, const std::string& name) {
  if (function == "min") return MinMaxFunction::kMin;
  if (function == "max") return MinMaxFunction::kMax;
  block_checks::Throw("MinMax", name, "function", "'" + function + "'", "one of 'min', 'max'");
}

MinMax::MinMax(MinMaxFunction function, int size, int num_inputs, std::string name, bool zero_crossings)
    : LeafSystem(std::move(name)), function_(function), sign_(function == MinMaxFunction::kMax ? 1.0 : -1.0),
      size_(size), zero_crossings_(zero_crossings) {
  const std::string kind = "MinMax";
  block_checks::CheckSize(kind, this->name(), "size", size);
  block_checks::CheckSize(kind, this->name(), "num_inputs", num_inputs);
  for (int k = 0; k < num_inputs; ++k) inputs_.push_back(DeclareInputPort("u" + std::to_string(k), size));
  const int out = num_inputs == 1 ? 1 : size;
  y_ = DeclareVectorOutputPort("y", out, Feedthrough::On(inputs_), &MinMax::CalcY);
  if (!zero_crossings_ || num_candidates() < 2) return;
  DeclareDiscreteState(Vector::Zero(out));
  for (int i = 0; i < out; ++i) {
    DeclareWitnessFunction(
        "y" + std::to_string(i) + "_leader", CrossingDirection::kFalling, Feedthrough::On(inputs_),
        [this, i](const Context& c) { return LeadGuard(c, i); },
        [this, i](Context& c) {
          // The candidate that just caught up with the leader takes the lead.
          double v = 0.0;
          const int rival = Best(c, i, static_cast<int>(c.discrete_state()(i)), &v);
          c.get_mutable_discrete_state()(i) = rival;
          return EventStatus::Succeeded();
        });
  }
  DeclarePerStepPublish([this](Context& c) { return ReanchorLeaders(c); });
}

int MinMax::num_candidates() const { return inputs_.size() == 1 ? size_ : static_cast<int>(inputs_.size()); }

double MinMax::Candidate(const Context& context, int i, int k) const {
  return inputs_.size() == 1 ? sign_ * context.input(inputs_[0])(k) : sign_ * context.input(inputs_[k])(i);
}

int MinMax::Best(const Context& context, int i, int skip, double* value) const {
  int best = -1;
  for (int k = 0; k < num_candidates(); ++k) {
    if (k == skip) continue;
    const double v = Candidate(context, i, k);
    if (best < 0 || v > *value) {
      best = k;
      *value = v;
    }
  }
  return best;
}

double MinMax::LeadGuard(const Context& context, int i) const {
  const int leader = static_cast<int>(context.discrete_state()(i));
  double other = 0.0;
  Best(context, i, leader, &other);
  return Candidate(context, i, leader) - other;
}

EventStatus MinMax::ReanchorLeaders(Context& context) const {
  bool changed = false;
  for (int i = 0; i < context.num_discrete_states(); ++i) {
    if (LeadGuard(context, i) >= 0.0) continue;
    double v = 0.0;
    context.get_mutable_discrete_state()(i) = Best(context, i, -1, &v);
    changed = true;
  }
  return changed ? EventStatus::Succeeded() : EventStatus::DidNothing();
}

void MinMax::CalcY(const Context& context, VectorRef y) const {
  for (int i = 0; i < y.size(); ++i) {
    double v = 0.0;
    Best(context, i, -1, &v);
    y(i) = sign_ * v;
  }
}

}  // namespace blockwork
