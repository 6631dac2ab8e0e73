// Registry entries of the blocks in blocks/control/.
#include <blockwork/blocks/block_library.h>

#include <blockwork/blocks/block_checks.h>

#include <blockwork/blocks/control/discrete_pid.h>
#include <blockwork/blocks/control/pid_controller.h>

#include <memory>

namespace blockwork::internal {

namespace {

using Spec = BlockParameterSpec;

std::unique_ptr<System> MakePid(const BlockArguments& a) {
  const int n = a.vector_size({"kp", "ki", "kd", "filter_coefficient", "kb", "lower", "upper", "initial_integral"});
  PidController::Options options;
  if (a.has("lower")) options.lower = a.vector("lower", n);
  if (a.has("upper")) options.upper = a.vector("upper", n);
  if (a.has("kb")) options.kb = a.vector("kb", n);
  if (a.has("initial_integral")) options.initial_integral = a.vector("initial_integral", n);
  options.derivative_at_rest = a.flag("derivative_at_rest", true);
  options.zero_crossings = a.flag("zero_crossings", true);
  return std::make_unique<PidController>(a.vector_or("kp", n, 0.0), a.vector_or("ki", n, 0.0),
                                         a.vector_or("kd", n, 0.0), a.vector_or("filter_coefficient", n, 100.0),
                                         a.name(), options);
}

std::unique_ptr<System> MakeDiscretePid(const BlockArguments& a) {
  const int n =
      a.vector_size({"kp", "ki", "kd", "filter_coefficient", "kb", "lower", "upper", "initial_integral"});
  DiscretePid::Options options;
  options.offset = a.scalar("offset", 0.0);
  if (a.has("method")) options.method = ParseDiscreteIntegrationMethod("DiscretePid", a.name(), a.string("method"));
  if (a.has("anti_windup"))
    options.anti_windup = ParseDiscretePidAntiWindup("DiscretePid", a.name(), a.string("anti_windup"));
  if (a.has("filter_coefficient")) options.filter_coefficient = a.vector("filter_coefficient", n);
  if (a.has("lower")) options.lower = a.vector("lower", n);
  if (a.has("upper")) options.upper = a.vector("upper", n);
  if (a.has("kb")) options.kb = a.vector("kb", n);
  if (a.has("initial_integral")) options.initial_integral = a.vector("initial_integral", n);
  return std::make_unique<DiscretePid>(a.vector_or("kp", n, 0.0), a.vector_or("ki", n, 0.0),
                                       a.vector_or("kd", n, 0.0), a.scalar("period"), a.name(), options);
}

}  // namespace

void RegisterControlBlocks(BlockRegistry& registry) {
  registry.Register(
      "pid_controller",
      {"y = sat(kp e + I + kd N s/(s+N) e), dI/dt = ki e + kb (y - u) (continuous, parallel form)",
       {Spec::Optional("kp", "proportional gains (default 0)"), Spec::Optional("ki", "integral gains (default 0)"),
        Spec::Optional("kd", "derivative gains (default 0)"),
        Spec::Optional("filter_coefficient", "derivative filter coefficient N > 0 [1/s] (default 100)"),
        Spec::Optional("size", "size, when the vectors are single numbers"),
        Spec::Optional("lower", "lower output limits (default none)"),
        Spec::Optional("upper", "upper output limits (default none)"),
        Spec::Optional("kb", "back-calculation anti-windup gains >= 0 (default 0)"),
        Spec::Optional("initial_integral", "I(t0) (default zeros)"),
        Spec::Optional("derivative_at_rest", "1 (default): the filter starts at e(t0), no derivative kick"),
        Spec::Optional("zero_crossings", "1 (default): witnesses on the output limits")},
       MakePid,
       {{"kp", {1}}, {"ki", {1}}}});
  registry.Register(
      "discrete_pid",
      {"sampled PID, held output: forward_euler, backward_euler or trapezoidal integral and filter, anti-windup",
       {Spec::Required("period", "sample period > 0"), Spec::Optional("kp", "proportional gains (default 0)"),
        Spec::Optional("ki", "integral gains (default 0)"), Spec::Optional("kd", "derivative gains (default 0)"),
        Spec::Optional("size", "size, when the vectors are single numbers"),
        Spec::Optional("offset", "first tick (default 0)"),
        Spec::OptionalString("method", "forward_euler (default), backward_euler or trapezoidal"),
        Spec::Optional("filter_coefficient", "derivative filter coefficient N > 0 (default: no filter)"),
        Spec::Optional("lower", "lower output limits (default none)"),
        Spec::Optional("upper", "upper output limits (default none)"),
        Spec::OptionalString("anti_windup", "none (default), clamping or back_calculation"),
        Spec::Optional("kb", "back-calculation gains >= 0 (with back_calculation)"),
        Spec::Optional("initial_integral", "I_0 (default zeros)")},
       MakeDiscretePid,
       {{"period", {0.1}}, {"kp", {1}}}});
}

}  // namespace blockwork::internal
