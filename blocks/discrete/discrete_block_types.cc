// Registry entries of the blocks in blocks/discrete/.
#include <blockwork/blocks/block_library.h>

#include <blockwork/blocks/block_checks.h>

#include <blockwork/blocks/discrete/discrete_derivative.h>
#include <blockwork/blocks/discrete/discrete_integrator.h>
#include <blockwork/blocks/discrete/discrete_time_delay.h>
#include <blockwork/blocks/discrete/unit_delay.h>

#include <memory>

namespace blockwork::internal {

namespace {

using Spec = BlockParameterSpec;

std::unique_ptr<System> MakeUnitDelay(const BlockArguments& a) {
  const double period = a.scalar("period");
  const double offset = a.scalar("offset", 0.0);
  if (a.has("initial_value"))
    return std::make_unique<UnitDelay>(a.vector("initial_value", a.vector_size({"initial_value"})), period,
                                       offset, a.name());
  return std::make_unique<UnitDelay>(a.integer("size", 1), period, offset, a.name());
}

std::unique_ptr<System> MakeTimeDelay(const BlockArguments& a) {
  Vector history;
  if (a.has("initial_history")) history = a.vector("initial_history");
  return std::make_unique<DiscreteTimeDelay>(a.integer("size", 1), a.scalar("period"), a.integer("delay_steps"),
                                             history, a.scalar("offset", 0.0), a.name());
}

std::unique_ptr<System> MakeDerivative(const BlockArguments& a) {
  return std::make_unique<DiscreteDerivative>(a.integer("size", 1), a.scalar("period"),
                                              a.flag("suppress_initial_transient", true), a.scalar("offset", 0.0),
                                              a.name());
}

std::unique_ptr<System> MakeDiscreteIntegrator(const BlockArguments& a) {
  const int n = a.vector_size({"gain", "initial_value", "lower", "upper"});
  DiscreteIntegrator::Options options;
  options.offset = a.scalar("offset", 0.0);
  if (a.has("method"))
    options.method = ParseDiscreteIntegrationMethod("DiscreteIntegrator", a.name(), a.string("method"));
  if (a.has("initial_value")) options.initial_value = a.vector("initial_value", n);
  if (a.has("lower")) options.lower = a.vector("lower", n);
  if (a.has("upper")) options.upper = a.vector("upper", n);
  const Vector gain = a.has("gain") ? a.vector("gain", n) : Vector(Vector::Ones(n));
  return std::make_unique<DiscreteIntegrator>(gain, a.scalar("period"), a.name(), options);
}

// ---- their savers: every parameter the factory reads back, explicitly

// "period", "offset" and "size" of a sampled block.
template <class Block>
void SaveTiming(const Block& b, BlockRecipe& r) {
  r.numbers["period"] = {b.period()};
  r.numbers["offset"] = {b.offset()};
  r.numbers["size"] = {double(b.size())};
}

void SaveUnitDelay(const UnitDelay& b, BlockRecipe& r) {
  SaveTiming(b, r);
  r.numbers["initial_value"] = VectorParameter(b.initial_value());
}

void SaveTimeDelay(const DiscreteTimeDelay& b, BlockRecipe& r) {
  SaveTiming(b, r);
  r.numbers["delay_steps"] = {double(b.delay_steps())};
  r.numbers["initial_history"] = VectorParameter(b.initial_history());  // every past sample
}

void SaveDerivative(const DiscreteDerivative& b, BlockRecipe& r) {
  SaveTiming(b, r);
  r.numbers["suppress_initial_transient"] = {b.suppress_initial_transient() ? 1.0 : 0.0};
}

void SaveDiscreteIntegrator(const DiscreteIntegrator& b, BlockRecipe& r) {
  SaveTiming(b, r);
  r.numbers["gain"] = VectorParameter(b.gain());
  r.strings["method"] = to_string(b.method());
  r.numbers["initial_value"] = VectorParameter(b.initial_value());
  r.numbers["lower"] = VectorParameter(b.lower());
  r.numbers["upper"] = VectorParameter(b.upper());
}

}  // namespace

void RegisterDiscreteBlocks(BlockRegistry& registry) {
  registry.Register(
      "unit_delay",
      BlockType::SavedAs<UnitDelay>(
          {"y = u one period ago: u(t_{k-1}) on [t_k, t_{k+1})",
           {Spec::Required("period", "sample period > 0"),
            Spec::Optional("offset", "first tick (default 0)"),
            Spec::Optional("size", "size (default 1, or that of 'initial_value')"),
            Spec::Optional("initial_value", "output until the second tick (default zeros)")},
           MakeUnitDelay,
           {{"period", {0.1}}}},
          SaveUnitDelay));
  registry.Register(
      "discrete_time_delay",
      BlockType::SavedAs<DiscreteTimeDelay>(
          {"y = u N periods ago: u(t_{k-N}) on [t_k, t_{k+1})",
           {Spec::Required("period", "sample period > 0"),
            Spec::Required("delay_steps", "delay N in periods, an integer >= 1"),
            Spec::Optional("size", "size (default 1)"), Spec::Optional("offset", "first tick (default 0)"),
            Spec::Optional("initial_history",
                           "past samples: size entries (every one) or size*N, oldest first (default zeros)")},
           MakeTimeDelay,
           {{"period", {0.1}}, {"delay_steps", {3}}}},
          SaveTimeDelay));
  registry.Register(
      "discrete_derivative",
      BlockType::SavedAs<DiscreteDerivative>(
          {"y = (u(t_k) - u(t_{k-1}))/period, held on [t_k, t_{k+1})",
           {Spec::Required("period", "sample period > 0"), Spec::Optional("size", "size (default 1)"),
            Spec::Optional("offset", "first tick (default 0)"),
            Spec::Optional("suppress_initial_transient", "1 (default): y = 0 until u is sampled twice")},
           MakeDerivative,
           {{"period", {0.1}}}},
          SaveDerivative));
  registry.Register(
      "discrete_integrator",
      BlockType::SavedAs<DiscreteIntegrator>(
          {"y_k = sat(y_{k-1} + gain*period*u by forward_euler, backward_euler or trapezoidal), held",
           {Spec::Required("period", "sample period > 0"), Spec::Optional("gain", "gains K (default 1)"),
            Spec::Optional("size", "size, when the vectors are single numbers"),
            Spec::Optional("offset", "first tick (default 0)"),
            Spec::OptionalString("method", "forward_euler (default), backward_euler or trapezoidal"),
            Spec::Optional("initial_value", "y before and at the first tick (default zeros)"),
            Spec::Optional("lower", "lower output limits (default none)"),
            Spec::Optional("upper", "upper output limits (default none)")},
           MakeDiscreteIntegrator,
           {{"period", {0.1}}}},
          SaveDiscreteIntegrator));
}

}  // namespace blockwork::internal
