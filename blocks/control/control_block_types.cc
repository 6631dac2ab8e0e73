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

// kp, ki, kd, size, lower, upper and initial_integral: what both PIDs save alike.
template <class Pid>
void SavePidCommon(const Pid& b, BlockRecipe& r) {
  r.numbers["kp"] = VectorParameter(b.kp());
  r.numbers["ki"] = VectorParameter(b.ki());
  r.numbers["kd"] = VectorParameter(b.kd());
  r.numbers["size"] = {double(b.size())};
  r.numbers["lower"] = VectorParameter(b.lower());
  r.numbers["upper"] = VectorParameter(b.upper());
  r.numbers["initial_integral"] = VectorParameter(b.initial_integral());
}

void SavePid(const PidController& b, BlockRecipe& r) {
  SavePidCommon(b, r);
  r.numbers["filter_coefficient"] = VectorParameter(b.filter_coefficient());
  r.numbers["kb"] = VectorParameter(b.kb());
  r.numbers["derivative_at_rest"] = {b.derivative_at_rest() ? 1.0 : 0.0};
  r.numbers["zero_crossings"] = {b.zero_crossings() ? 1.0 : 0.0};
}

void SaveDiscretePid(const DiscretePid& b, BlockRecipe& r) {
  SavePidCommon(b, r);
  r.numbers["period"] = {b.period()};
  r.numbers["offset"] = {b.offset()};
  r.strings["method"] = to_string(b.method());
  r.strings["anti_windup"] = to_string(b.anti_windup());
  // Absent is a setting of its own here: no filter; kb only with back_calculation.
  if (b.filter_coefficient().size() > 0) r.numbers["filter_coefficient"] = VectorParameter(b.filter_coefficient());
  if (b.anti_windup() == DiscretePidAntiWindup::kBackCalculation) r.numbers["kb"] = VectorParameter(b.kb());
}

}  // namespace

void RegisterControlBlocks(BlockRegistry& registry) {
  registry.Register(
      "pid_controller",
      BlockType::SavedAs<PidController>(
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
           {{"kp", {1}}, {"ki", {1}}}},
          SavePid));
  registry.Register(
      "discrete_pid",
      BlockType::SavedAs<DiscretePid>(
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
           {{"period", {0.1}}, {"kp", {1}}}},
          SaveDiscretePid));
}

}  // namespace blockwork::internal
