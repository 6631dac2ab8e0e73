// Registry entries of the blocks in blocks/sources/.
#include <blockwork/blocks/block_library.h>

#include <blockwork/blocks/sources/clock.h>
#include <blockwork/blocks/sources/pulse_generator.h>
#include <blockwork/blocks/sources/ramp.h>
#include <blockwork/blocks/sources/sine.h>
#include <blockwork/blocks/sources/step.h>
#include <blockwork/blocks/sources/trajectory_source.h>
#include <blockwork/framework/limits.h>

#include <initializer_list>
#include <string>

namespace blockwork::internal {

namespace {
using Spec = BlockParameterSpec;
using Interpolation = TrajectorySource::Interpolation;
using EndCondition = TrajectorySource::EndCondition;

Spec SizeSpec(const char* of) {
  return Spec::Optional("size", std::string("output size, when ") + of + " are single numbers (default: theirs)");
}

std::unique_ptr<System> MakeStep(const BlockArguments& a) {
  const int n = a.vector_size({"initial_value", "final_value"});
  return std::make_unique<Step>(a.scalar("step_time", 1.0), a.vector_or("initial_value", n, 0.0),
                                a.vector_or("final_value", n, 1.0), a.name());
}

std::unique_ptr<System> MakeRamp(const BlockArguments& a) {
  const int n = a.vector_size({"slope", "initial_output"});
  return std::make_unique<Ramp>(a.vector_or("slope", n, 1.0), a.scalar("start_time", 0.0),
                                a.vector_or("initial_output", n, 0.0), a.name());
}

std::unique_ptr<System> MakePulse(const BlockArguments& a) {
  const int n = a.vector_size({"amplitude", "period", "pulse_width", "phase_delay"});
  return std::make_unique<PulseGenerator>(a.vector_or("amplitude", n, 1.0), a.vector_or("period", n, 1.0),
                                          a.vector_or("pulse_width", n, 0.5), a.vector_or("phase_delay", n, 0.0),
                                          a.name());
}

std::unique_ptr<System> MakeSine(const BlockArguments& a) {
  const int n = a.vector_size({"amplitude", "frequency", "phase", "bias"});
  return std::make_unique<Sine>(a.vector_or("amplitude", n, 1.0), a.vector_or("frequency", n, 1.0),
                                a.vector_or("phase", n, 0.0), a.vector_or("bias", n, 0.0), a.name());
}

// The value of the string parameter `key` among `valid` (all the enum's values), or `fallback` when not given.
template <class E>
E EnumOr(const BlockArguments& a, const char* key, std::initializer_list<E> valid, E fallback) {
  if (!a.has(key)) return fallback;
  const std::string& text = a.string(key);
  std::string names;
  for (E e : valid) {
    if (text == TrajectorySource::to_string(e)) return e;
    names += std::string(names.empty() ? "" : ", ") + "'" + TrajectorySource::to_string(e) + "'";
  }
  a.Fail(key, "is '" + text + "'; expected one of " + names);
}

std::unique_ptr<System> MakeTrajectory(const BlockArguments& a) {
  TrajectorySource::Options options;
  options.interpolation = EnumOr(a, "interpolation", {Interpolation::kLinear, Interpolation::kCubic,
                                                      Interpolation::kPchip}, Interpolation::kLinear);
  options.end_condition = EnumOr(a, "end_condition", {EndCondition::kNotAKnot, EndCondition::kClamped,
                                                      EndCondition::kNatural}, EndCondition::kNotAKnot);
  const Matrix values = a.matrix("values");
  const int n = static_cast<int>(values.rows());
  if (a.has("start_slope")) options.start_slope = a.vector("start_slope", n);
  if (a.has("end_slope")) options.end_slope = a.vector("end_slope", n);
  return std::make_unique<TrajectorySource>(a.vector("knots"), values, std::move(options), a.name());
}
// ---- their savers: every parameter the factory reads back, explicitly

void SaveStep(const Step& b, BlockRecipe& r) {
  r.numbers["step_time"] = {b.step_time()};
  r.numbers["initial_value"] = VectorParameter(b.initial_value());
  r.numbers["final_value"] = VectorParameter(b.final_value());
  r.numbers["size"] = {double(b.size())};
}

void SaveRamp(const Ramp& b, BlockRecipe& r) {
  r.numbers["slope"] = VectorParameter(b.slope());
  r.numbers["start_time"] = {b.start_time()};
  r.numbers["initial_output"] = VectorParameter(b.initial_output());
  r.numbers["size"] = {double(b.size())};
}

void SavePulse(const PulseGenerator& b, BlockRecipe& r) {
  r.numbers["amplitude"] = VectorParameter(b.amplitude());
  r.numbers["period"] = VectorParameter(b.period());
  r.numbers["pulse_width"] = VectorParameter(b.pulse_width());
  r.numbers["phase_delay"] = VectorParameter(b.phase_delay());
  r.numbers["size"] = {double(b.size())};
}

void SaveSine(const Sine& b, BlockRecipe& r) {
  r.numbers["amplitude"] = VectorParameter(b.amplitude());
  r.numbers["frequency"] = VectorParameter(b.frequency());
  r.numbers["phase"] = VectorParameter(b.phase());
  r.numbers["bias"] = VectorParameter(b.bias());
  r.numbers["size"] = {double(b.size())};
}

// The clock type makes TimeFunctionSources, so it is the saver of that
// class: of a clock (nothing to write), and of no other, whose function of
// time no parameter can express.
void SaveClock(const TimeFunctionSource& b, BlockRecipe&) {
  if (IsClock(b)) return;
  throw Error("BlockRegistry::Save: block '" + b.path_name() +
              "' (TimeFunctionSource) cannot be saved: its output is a C++ function of time (std::function) that no "
              "parameter can express; only a clock (MakeClock) is saved, as type 'clock'");
}

void SaveTrajectory(const TrajectorySource& b, BlockRecipe& r) {
  r.numbers["knots"] = b.knots();
  r.numbers["values"] = MatrixParameter(b.values());
  r.strings["interpolation"] = TrajectorySource::to_string(b.interpolation());
  r.strings["end_condition"] = TrajectorySource::to_string(b.end_condition());
  // The slopes belong to the clamped cubic only (the factory rejects them otherwise).
  if (b.start_slope().size() > 0) r.numbers["start_slope"] = VectorParameter(b.start_slope());
  if (b.end_slope().size() > 0) r.numbers["end_slope"] = VectorParameter(b.end_slope());
}

}  // namespace

void RegisterSourceBlocks(BlockRegistry& registry) {
  registry.Register(
      "step",
      BlockType::SavedAs<Step>(
          {"y = initial_value for t < step_time, final_value from step_time on",
           {Spec::Optional("step_time", "switching time, a time breakpoint (default 1)"),
            Spec::Optional("initial_value", "output before step_time (default 0)"),
            Spec::Optional("final_value", "output from step_time on (default 1)"),
            SizeSpec("the values")},
           MakeStep},
          SaveStep));
  registry.Register(
      "ramp",
      BlockType::SavedAs<Ramp>(
          {"y = initial_output + slope * max(0, t - start_time)",
           {Spec::Optional("slope", "dy/dt after start_time (default 1)"),
            Spec::Optional("start_time", "time the ramp starts, a time breakpoint (default 0)"),
            Spec::Optional("initial_output", "output up to start_time (default 0)"),
            SizeSpec("slope and initial_output")},
           MakeRamp},
          SaveRamp));
  registry.Register(
      "pulse_generator",
      BlockType::SavedAs<PulseGenerator>(
          {"y = amplitude during the first pulse_width of each period from phase_delay on, else 0",
           {Spec::Optional("amplitude", "level of the pulse (default 1)"),
            Spec::Optional("period", "period > 0 [s] (default 1)"),
            Spec::Optional("pulse_width", "fraction of the period the pulse is high, in (0, 1) (default 0.5)"),
            Spec::Optional("phase_delay", "first rising edge >= 0 [s] (default 0)"),
            SizeSpec("the parameters")},
           MakePulse},
          SavePulse));
  registry.Register(
      "sine",
      BlockType::SavedAs<Sine>(
          {"y = amplitude sin(frequency t + phase) + bias, with ydot and yddot",
           {Spec::Optional("amplitude", "amplitude (default 1)"),
            Spec::Optional("frequency", "angular frequency [rad/s] (default 1)"),
            Spec::Optional("phase", "phase [rad] (default 0)"),
            Spec::Optional("bias", "offset added (default 0)"), SizeSpec("the parameters")},
           MakeSine},
          SaveSine));
  registry.Register(
      "clock",
      BlockType::SavedAs<TimeFunctionSource>(
          {"y = t (a time function source)",
           {},
           [](const BlockArguments& a) -> std::unique_ptr<System> { return MakeClock(a.name()); }},
          SaveClock));
  registry.Register(
      "trajectory_source",
      BlockType::SavedAs<TrajectorySource>(
          {"y(t) interpolating values at knots (linear, cubic or pchip), with ydot and yddot",
           {Spec::Required("knots", "knot times t_0 < ... < t_m, m + 1 >= 2, time breakpoints"),
            Spec::RequiredMatrix("values", "n x (m + 1) matrix, column j the value at t_j"),
            Spec::OptionalString("interpolation", "'linear' (default), 'cubic' or 'pchip'"),
            Spec::OptionalString("end_condition", "cubic only: 'not_a_knot' (default), 'clamped' or 'natural'"),
            Spec::Optional("start_slope", "clamped cubic only: dy/dt at t_0 (size n, or one number)"),
            Spec::Optional("end_slope", "clamped cubic only: dy/dt at t_m (size n, or one number)")},
           MakeTrajectory,
           {{"knots", {0, 1}}, {"values", {1, 2, 0, 1}}}},
          SaveTrajectory));
}

}  // namespace blockwork::internal
