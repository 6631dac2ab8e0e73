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

}  // namespace

void RegisterNonlinearBlocks(BlockRegistry& registry) {
  const Spec size = Spec::Optional("size", "size, when the vector parameters are single numbers");
  registry.Register("dead_zone", {"y = u - upper above the zone, u - lower below it, 0 inside [lower, upper]",
                                  {Spec::Required("lower", "lower edges of the zone (-inf: none)"),
                                   Spec::Required("upper", "upper edges of the zone (inf: none), >= lower"), size,
                                   Spec::ZeroCrossings("at the finite edges")},
                                  MakeDeadZone,
                                  {{"lower", {-1}}, {"upper", {1}}}});
  registry.Register("rate_limiter",
                    {"dy/dt = clamp((u - y)/tau, -falling_rate, rising_rate), y the state",
                     {Spec::Required("rising_rate", "largest rate of rise > 0"),
                      Spec::Required("falling_rate", "largest rate of fall > 0 (a positive number)"),
                      Spec::Required("tau", "time constant > 0 of the approach once the rate does not bind"), size,
                      Spec::Optional("initial_value", "y(t0) (default zeros)"),
                      Spec::ZeroCrossings("where the rate limits start or stop binding")},
                     MakeRateLimiter,
                     {{"rising_rate", {1}}, {"falling_rate", {1}}, {"tau", {0.01}}}});
  registry.Register("relay", {"on_value once u rises above switch_on_point, off_value once it falls below "
                              "switch_off_point, the mode held in between",
                              {Spec::Required("switch_on_point", "where the relay turns on"),
                               Spec::Required("switch_off_point", "where it turns off, <= switch_on_point"),
                               Spec::Required("on_value", "output when on"),
                               Spec::Required("off_value", "output when off"), size,
                               Spec::Optional("initial_on", "1: on at t0 when u(t0) is inside the band (default 0)"),
                               Spec::ZeroCrossings("at the switching points")},
                              MakeRelay,
                              {{"switch_on_point", {1}}, {"switch_off_point", {-1}}, {"on_value", {1}},
                               {"off_value", {0}}}});
  registry.Register("quantizer", {"y = interval * round(u / interval), halves away from zero",
                                  {Spec::Required("interval", "quantization interval > 0"), size,
                                   Spec::ZeroCrossings("at the mid-points where y jumps")},
                                  MakeQuantizer,
                                  {{"interval", {0.5}}}});
  registry.Register("backlash", {"play operator: y follows u -/+ width/2 when pushed, holds in between",
                                 {Spec::Required("width", "deadband width >= 0"),
                                  Spec::Optional("initial_output", "y(t0) before u pushes it (default zeros)"), size,
                                  Spec::ZeroCrossings("where the input engages")},
                                 MakeBacklash,
                                 {{"width", {1}}}});
  registry.Register("switch", {"y = u0 where the control meets the criterion, else u1",
                               {Spec::Required("size", "size of u0, u1 and y"),
                                Spec::OptionalString("criterion", "'u2 >= threshold' (default), 'u2 > threshold' or "
                                                                  "'u2 != 0' (u2: the control)"),
                                Spec::Optional("threshold", "threshold of the criterion (default 0)"),
                                Spec::Optional("control_size", "1 (default) or size: one choice per entry"),
                                Spec::ZeroCrossings("where the control crosses the threshold")},
                               MakeSwitch,
                               {{"size", {1}}}});
  registry.Register("min_max", {"y = entrywise min or max of the inputs (of one input's entries: a scalar)",
                                {Spec::RequiredString("function", "'min' or 'max'"),
                                 Spec::Required("size", "size of each input"),
                                 Spec::Optional("num_inputs", "number of inputs >= 1 (default 2)"),
                                 Spec::ZeroCrossings("where another candidate takes the lead")},
                                MakeMinMax,
                                {{"size", {1}}},
                                {{"function", "max"}}});
  registry.Register("abs", {"y = |u|",
                            {Spec::Required("size", "size"), Spec::ZeroCrossings("at u = 0")},
                            [](const BlockArguments& a) -> std::unique_ptr<System> {
                              return std::make_unique<Abs>(a.integer("size"), a.name(),
                                                           a.flag("zero_crossings", true));
                            },
                            {{"size", {1}}}});
  registry.Register("sign", {"y = sign(u) in {-1, 0, 1}",
                             {Spec::Required("size", "size"), Spec::ZeroCrossings("at u = 0")},
                             [](const BlockArguments& a) -> std::unique_ptr<System> {
                               return std::make_unique<Sign>(a.integer("size"), a.name(),
                                                             a.flag("zero_crossings", true));
                             },
                             {{"size", {1}}}});
  registry.Register("wrap_to_range", {"y = u wrapped into [low, high)",
                                      {Spec::Required("low", "lower ends of the ranges (included)"),
                                       Spec::Required("high", "upper ends (excluded), > low"), size,
                                       Spec::ZeroCrossings("where y jumps")},
                                      MakeWrap,
                                      {{"low", {-M_PI}}, {"high", {M_PI}}}});
}

}  // namespace blockwork::internal
