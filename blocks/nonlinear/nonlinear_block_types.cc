// Registry entries of the blocks in blocks/nonlinear/.
#include <blockwork/blocks/block_library.h>
#include <blockwork/blocks/nonlinear/abs.h>
#include <blockwork/blocks/nonlinear/backlash.h>
#include <blockwork/blocks/nonlinear/dead_zone.h>
#include <blockwork/blocks/nonlinear/min_max.h>
#include <blockwork/blocks/nonlinear/quantizer.h>
#include <blockwork/blocks/nonlinear/rate_limiter.h>
#include <blockwork/blocks/nonlinear/relay.h>
#include <blockwork/blocks/nonlinear/sign.h>
#include <blockwork/blocks/nonlinear/switch.h>
#include <blockwork/blocks/nonlinear/wrap_to_range.h>

#include <memory>
#include <string>

namespace blockwork::internal {

namespace {

using Spec = BlockParameterSpec;

std::unique_ptr<System> MakeDeadZone(const BlockArguments& a) {
  const int n = a.vector_size({"lower", "upper"});
  return std::make_unique<DeadZone>(a.vector("lower", n), a.vector("upper", n), a.name(),
                                    a.flag("zero_crossings", true));
}

std::unique_ptr<System> MakeRateLimiter(const BlockArguments& a) {
  const int n = a.vector_size({"rising_rate", "falling_rate", "tau", "initial_value"});
  RateLimiter::Options options;
  if (a.has("initial_value")) options.initial_value = a.vector("initial_value", n);
  options.zero_crossings = a.flag("zero_crossings", true);
  return std::make_unique<RateLimiter>(a.vector("rising_rate", n), a.vector("falling_rate", n), a.vector("tau", n),
                                       a.name(), options);
}

std::unique_ptr<System> MakeRelay(const BlockArguments& a) {
  const int n = a.vector_size({"switch_on_point", "switch_off_point", "on_value", "off_value"});
  Relay::Options options;
  options.initial_on = a.flag("initial_on", false);
  options.zero_crossings = a.flag("zero_crossings", true);
  return std::make_unique<Relay>(a.vector("switch_on_point", n), a.vector("switch_off_point", n),
                                 a.vector("on_value", n), a.vector("off_value", n), a.name(), options);
}

std::unique_ptr<System> MakeQuantizer(const BlockArguments& a) {
  const int n = a.vector_size({"interval"});
  return std::make_unique<Quantizer>(a.vector("interval", n), a.name(), a.flag("zero_crossings", true));
}

std::unique_ptr<System> MakeBacklash(const BlockArguments& a) {
  const int n = a.vector_size({"width", "initial_output"});
  const Vector y0 = a.has("initial_output") ? a.vector("initial_output", n) : Vector::Zero(n);
  return std::make_unique<Backlash>(a.vector("width", n), y0, a.name(), a.flag("zero_crossings", true));
}

std::unique_ptr<System> MakeSwitch(const BlockArguments& a) {
  Switch::Options options;
  if (a.has("criterion")) options.criterion = SwitchCriterionFromString(a.string("criterion"), a.name());
  options.threshold = a.scalar("threshold", 0.0);
  options.control_size = a.integer("control_size", 1);
  options.zero_crossings = a.flag("zero_crossings", true);
  return std::make_unique<Switch>(a.integer("size"), a.name(), options);
}

std::unique_ptr<System> MakeMinMax(const BlockArguments& a) {
  return std::make_unique<MinMax>(MinMaxFunctionFromString(a.string("function"), a.name()), a.integer("size"),
                                  a.integer("num_inputs", 2), a.name(), a.flag("zero_crossings", true));
}

std::unique_ptr<System> MakeWrap(const BlockArguments& a) {
  const int n = a.vector_size({"low", "high"});
  return std::make_unique<WrapToRange>(a.vector("low", n), a.vector("high", n), a.name(),
                                       a.flag("zero_crossings", true));
}

// ---- their savers: every parameter the factory reads back, explicitly

double Flag(bool on) { return on ? 1.0 : 0.0; }

// "size" and "zero_crossings", which every nonlinear block has.
template <class Block>
void SaveSizeAndWitnesses(const Block& b, int size, BlockRecipe& r) {
  r.numbers["size"] = {double(size)};
  r.numbers["zero_crossings"] = {Flag(b.zero_crossings())};
}

// A block whose only parameters are those two (Abs, Sign).
template <class Block>
void SaveSized(const Block& b, BlockRecipe& r) {
  SaveSizeAndWitnesses(b, b.size(), r);
}

void SaveDeadZone(const DeadZone& b, BlockRecipe& r) {
  r.numbers["lower"] = VectorParameter(b.lower());
  r.numbers["upper"] = VectorParameter(b.upper());
  SaveSizeAndWitnesses(b, int(b.lower().size()), r);
}

void SaveRateLimiter(const RateLimiter& b, BlockRecipe& r) {
  r.numbers["rising_rate"] = VectorParameter(b.rising_rate());
  r.numbers["falling_rate"] = VectorParameter(b.falling_rate());
  r.numbers["tau"] = VectorParameter(b.tau());
  r.numbers["initial_value"] = VectorParameter(b.initial_value());
  SaveSizeAndWitnesses(b, int(b.tau().size()), r);
}

void SaveRelay(const Relay& b, BlockRecipe& r) {
  r.numbers["switch_on_point"] = VectorParameter(b.switch_on_point());
  r.numbers["switch_off_point"] = VectorParameter(b.switch_off_point());
  r.numbers["on_value"] = VectorParameter(b.on_value());
  r.numbers["off_value"] = VectorParameter(b.off_value());
  r.numbers["initial_on"] = {Flag(b.initial_on())};
  SaveSizeAndWitnesses(b, int(b.on_value().size()), r);
}

void SaveQuantizer(const Quantizer& b, BlockRecipe& r) {
  r.numbers["interval"] = VectorParameter(b.interval());
  SaveSizeAndWitnesses(b, int(b.interval().size()), r);
}

void SaveBacklash(const Backlash& b, BlockRecipe& r) {
  r.numbers["width"] = VectorParameter(b.width());
  r.numbers["initial_output"] = VectorParameter(b.initial_output());
  SaveSizeAndWitnesses(b, int(b.width().size()), r);
}

void SaveSwitch(const Switch& b, BlockRecipe& r) {
  r.strings["criterion"] = to_string(b.criterion());
  r.numbers["threshold"] = {b.threshold()};
  r.numbers["control_size"] = {double(b.control_size())};
  SaveSizeAndWitnesses(b, b.size(), r);
}

void SaveMinMax(const MinMax& b, BlockRecipe& r) {
  r.strings["function"] = to_string(b.function());
  r.numbers["num_inputs"] = {double(b.num_inputs())};
  SaveSizeAndWitnesses(b, b.size(), r);
}

void SaveWrap(const WrapToRange& b, BlockRecipe& r) {
  r.numbers["low"] = VectorParameter(b.low());
  r.numbers["high"] = VectorParameter(b.high());
  SaveSizeAndWitnesses(b, int(b.low().size()), r);
}

}  // namespace

void RegisterNonlinearBlocks(BlockRegistry& registry) {
  const Spec size = Spec::Optional("size", "size, when the vector parameters are single numbers");
  registry.Register(
      "dead_zone",
      BlockType::SavedAs<DeadZone>(
          {"y = u - upper above the zone, u - lower below it, 0 inside [lower, upper]",
           {Spec::Required("lower", "lower edges of the zone (-inf: none)"),
            Spec::Required("upper", "upper edges of the zone (inf: none), >= lower"), size,
            Spec::ZeroCrossings("at the finite edges")},
           MakeDeadZone,
           {{"lower", {-1}}, {"upper", {1}}}},
          SaveDeadZone));
  registry.Register(
      "rate_limiter",
      BlockType::SavedAs<RateLimiter>(
          {"dy/dt = clamp((u - y)/tau, -falling_rate, rising_rate), y the state",
           {Spec::Required("rising_rate", "largest rate of rise > 0"),
            Spec::Required("falling_rate", "largest rate of fall > 0 (a positive number)"),
            Spec::Required("tau", "time constant > 0 of the approach once the rate does not bind"), size,
            Spec::Optional("initial_value", "y(t0) (default zeros)"),
            Spec::ZeroCrossings("where the rate limits start or stop binding")},
           MakeRateLimiter,
           {{"rising_rate", {1}}, {"falling_rate", {1}}, {"tau", {0.01}}}},
          SaveRateLimiter));
  registry.Register(
      "relay",
      BlockType::SavedAs<Relay>(
          {"on_value once u rises above switch_on_point, off_value once it falls below "
           "switch_off_point, the mode held in between",
           {Spec::Required("switch_on_point", "where the relay turns on"),
            Spec::Required("switch_off_point", "where it turns off, <= switch_on_point"),
            Spec::Required("on_value", "output when on"),
            Spec::Required("off_value", "output when off"), size,
            Spec::Optional("initial_on", "1: on at t0 when u(t0) is inside the band (default 0)"),
            Spec::ZeroCrossings("at the switching points")},
           MakeRelay,
           {{"switch_on_point", {1}}, {"switch_off_point", {-1}}, {"on_value", {1}},
            {"off_value", {0}}}},
          SaveRelay));
  registry.Register(
      "quantizer",
      BlockType::SavedAs<Quantizer>(
          {"y = interval * round(u / interval), halves away from zero",
           {Spec::Required("interval", "quantization interval > 0"), size,
            Spec::ZeroCrossings("at the mid-points where y jumps")},
           MakeQuantizer,
           {{"interval", {0.5}}}},
          SaveQuantizer));
  registry.Register(
      "backlash",
      BlockType::SavedAs<Backlash>(
          {"play operator: y follows u -/+ width/2 when pushed, holds in between",
           {Spec::Required("width", "deadband width >= 0"),
            Spec::Optional("initial_output", "y(t0) before u pushes it (default zeros)"), size,
            Spec::ZeroCrossings("where the input engages")},
           MakeBacklash,
           {{"width", {1}}}},
          SaveBacklash));
  registry.Register(
      "switch",
      BlockType::SavedAs<Switch>(
          {"y = u0 where the control meets the criterion, else u1",
           {Spec::Required("size", "size of u0, u1 and y"),
            Spec::OptionalString("criterion", "'u2 >= threshold' (default), 'u2 > threshold' or "
                                              "'u2 != 0' (u2: the control)"),
            Spec::Optional("threshold", "threshold of the criterion (default 0)"),
            Spec::Optional("control_size", "1 (default) or size: one choice per entry"),
            Spec::ZeroCrossings("where the control crosses the threshold")},
           MakeSwitch,
           {{"size", {1}}}},
          SaveSwitch));
  registry.Register(
      "min_max",
      BlockType::SavedAs<MinMax>(
          {"y = entrywise min or max of the inputs (of one input's entries: a scalar)",
           {Spec::RequiredString("function", "'min' or 'max'"),
            Spec::Required("size", "size of each input"),
            Spec::Optional("num_inputs", "number of inputs >= 1 (default 2)"),
            Spec::ZeroCrossings("where another candidate takes the lead")},
           MakeMinMax,
           {{"size", {1}}},
           {{"function", "max"}}},
          SaveMinMax));
  registry.Register(
      "abs",
      BlockType::SavedAs<Abs>(
          {"y = |u|",
           {Spec::Required("size", "size"), Spec::ZeroCrossings("at u = 0")},
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             return std::make_unique<Abs>(a.integer("size"), a.name(),
                                          a.flag("zero_crossings", true));
           },
           {{"size", {1}}}},
          SaveSized<Abs>));
  registry.Register(
      "sign",
      BlockType::SavedAs<Sign>(
          {"y = sign(u) in {-1, 0, 1}",
           {Spec::Required("size", "size"), Spec::ZeroCrossings("at u = 0")},
           [](const BlockArguments& a) -> std::unique_ptr<System> {
             return std::make_unique<Sign>(a.integer("size"), a.name(),
                                           a.flag("zero_crossings", true));
           },
           {{"size", {1}}}},
          SaveSized<Sign>));
  registry.Register(
      "wrap_to_range",
      BlockType::SavedAs<WrapToRange>(
          {"y = u wrapped into [low, high)",
           {Spec::Required("low", "lower ends of the ranges (included)"),
            Spec::Required("high", "upper ends (excluded), > low"), size,
            Spec::ZeroCrossings("where y jumps")},
           MakeWrap,
           {{"low", {-M_PI}}, {"high", {M_PI}}}},
          SaveWrap));
}

}  // namespace blockwork::internal
