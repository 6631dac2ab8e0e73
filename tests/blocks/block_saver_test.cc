// Every registered block type can be saved (BlockRegistry::Save): for each
// type of BlockRegistry::WithPrimitiveBlocks and of RegisterRobotBlockTypes,
// built from its example and from non-default parameters, and for blocks
// built by their C++ constructors, Save writes a recipe that Make rebuilds
// into a block computing the same bits (outputs, derivatives, discrete
// updates, witnesses, events, at a fixed non-trivial input, state and time),
// and saving the rebuilt block gives the same recipe, bit for bit.
#include <blockwork/blocks/block_registry.h>

#include <blockwork/blocks/control/pid_controller.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/blocks/gaussian_noise_source.h>
#include <blockwork/blocks/linear/transfer_function.h>
#include <blockwork/blocks/robot/rigid_subsystem_controller.h>
#include <blockwork/blocks/robot/robot_block_types.h>
#include <blockwork/blocks/robot/stribeck_friction.h>
#include <blockwork/blocks/saturation.h>
#include <blockwork/blocks/sources/clock.h>
#include <blockwork/blocks/sources/trajectory_source.h>
#include <blockwork/blocks/time_function_source.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/leaf_system.h>

#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace blockwork {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Registered types that deliberately have no saver, and why. A type made
// here gets its recipe from the type that saves its class.
const std::map<std::string, std::string> kWithoutSaver = {
    {"matrix_gain", "an alias of gain (same class): a Gain is saved as 'gain'"},
};

// Declared parameters a saver may leave out, because giving them would be
// another setting (or is refused) for the block it saves.
const std::map<std::string, std::set<std::string>> kMayOmit = {
    {"gain", {"k", "size", "matrix"}},           // the scalar form (k, size) or the matrix form
    {"matrix_gain", {"k", "size", "matrix"}},
    {"adder", {"num_inputs"}},                   // "signs" says it, and excludes it
    {"signal_logger", {"period", "offset"}},     // absent: every step
    {"linear_system", {"A", "B", "C", "x0"}},    // a static map (no state) has only D
    {"affine_system", {"A", "B", "C", "x0", "f0"}},
    {"discrete_pid", {"filter_coefficient", "kb"}},  // absent: no filter; kb only with back_calculation
    {"trajectory_source", {"start_slope", "end_slope"}},  // the clamped cubic's only
    {"rigid_subsystem_controller", {"p_hat0"}},  // absent: p_hat0_scale * p
};

BlockRegistry AllTypes() {
  BlockRegistry registry = BlockRegistry::WithPrimitiveBlocks();
  robot::RegisterRobotBlockTypes(registry);
  return registry;
}

const BlockRegistry& Registry() {
  static const BlockRegistry registry = AllTypes();
  return registry;
}

std::uint64_t Bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// x with every digit that tells doubles apart.
std::string Exact(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

// "" when `a` and `b` hold the same keys with bit-identical numbers, else the first difference.
std::string BitDifference(const ParameterMap& a, const ParameterMap& b) {
  for (const auto& [key, v] : a) {
    auto it = b.find(key);
    if (it == b.end()) return "'" + key + "' only in the first";
    if (it->second.size() != v.size()) return "'" + key + "' has another count";
    for (std::size_t i = 0; i < v.size(); ++i)
      if (Bits(v[i]) != Bits(it->second[i])) return "'" + key + "'[" + std::to_string(i) + "] differs";
  }
  for (const auto& entry : b)
    if (!a.count(entry.first)) return "'" + entry.first + "' only in the second";
  return "";
}

// What a block computes, labelled, for a bitwise comparison of two blocks.
using Snapshot = std::vector<std::pair<std::string, std::vector<double>>>;

std::vector<double> Numbers(const Eigen::Ref<const Vector>& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Snapshot Take(const System& block) {
  const auto& leaf = dynamic_cast<const LeafSystem&>(block);
  Snapshot s;
  auto add = [&s](std::string label, std::vector<double> v) { s.emplace_back(std::move(label), std::move(v)); };
  auto status = [&add](const std::string& label, const EventStatus& e) {
    add(label + " " + to_string(e.severity()) + ": " + e.message(), {});
  };
  // The structure: ports, events and witnesses.
  for (int i = 0; i < block.num_input_ports(); ++i) {
    const InputPort& u = block.get_input_port(InputPortIndex(i));
    add("input " + u.name(), {double(u.size())});
  }
  for (int i = 0; i < block.num_output_ports(); ++i) {
    const OutputPort& y = block.get_output_port(OutputPortIndex(i));
    std::vector<double> reads = {double(y.size())};
    for (InputPortIndex u : y.feedthrough()) reads.push_back(double(int(u)));
    add("output " + y.name(), reads);
  }
  for (const auto& t : leaf.periodic_discrete_updates()) add("update timing", {t.period, t.offset});
  for (const auto& t : leaf.publish_events()) add("publish timing", {t.period, t.offset});
  for (const auto& w : leaf.witness_functions()) add("witness " + w.name, {double(int(w.direction))});
  add("breakpoints", leaf.time_breakpoints());
  add("initialization events", {double(leaf.num_initialization_events())});

  // The defaults: state and parameters.
  auto context = block.CreateDefaultContext();
  add("default xc", Numbers(context->continuous_state()));
  add("default xd", Numbers(context->discrete_state()));
  for (int p = 0; p < leaf.num_numeric_parameters(); ++p)
    add("parameter " + leaf.numeric_parameter_name(ParameterIndex(p)),
        Numbers(context->numeric_parameter(ParameterIndex(p))));

  // A fixed, non-trivial point: time, inputs, then (after the initialization
  // events) a continuous state moved off its default.
  context->SetTime(1.37);
  for (int i = 0; i < block.num_input_ports(); ++i) {
    const int n = block.get_input_port(InputPortIndex(i)).size();
    Vector u(n);
    for (int j = 0; j < n; ++j) u[j] = 0.3 + 0.17 * i - 0.11 * j + (j % 2 ? 0.05 : -0.02);
    context->FixInputPortValue(InputPortIndex(i), u);
  }
  status("initialization", leaf.RunInitializationEvents(*context));
  add("xc after initialization", Numbers(context->continuous_state()));
  VectorMap xc = context->get_mutable_continuous_state();
  for (Eigen::Index k = 0; k < xc.size(); ++k) xc[k] += 0.013 * double(k + 1) * (k % 2 ? -1.0 : 1.0);

  for (int i = 0; i < block.num_output_ports(); ++i) {
    Vector y(block.get_output_port(OutputPortIndex(i)).size());
    block.CalcOutput(*context, OutputPortIndex(i), y);
    add("y" + std::to_string(i), Numbers(y));
  }
  if (block.num_continuous_states() > 0) {
    Vector xdot(block.num_continuous_states());
    block.CalcTimeDerivatives(*context, xdot);
    add("derivatives", Numbers(xdot));
  }
  if (block.num_discrete_states() > 0) {
    Vector next(block.num_discrete_states());
    status("discrete update", leaf.CalcDiscreteUpdate(*context, next));
    add("next xd", Numbers(next));
  }
  for (int w = 0; w < int(leaf.witness_functions().size()); ++w)
    add("witness value " + std::to_string(w), {leaf.CalcWitnessValue(*context, w)});
  status("publish", leaf.Publish(*context));
  add("xd after publish", Numbers(context->discrete_state()));
  return s;
}

// "" when both snapshots are equal bit for bit, else the first difference.
std::string BitDifference(const Snapshot& a, const Snapshot& b) {
  if (a.size() != b.size()) return "another number of entries";
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].first != b[i].first) return "'" + a[i].first + "' vs '" + b[i].first + "'";
    if (a[i].second.size() != b[i].second.size()) return "'" + a[i].first + "' has another size";
    for (std::size_t j = 0; j < a[i].second.size(); ++j)
      if (Bits(a[i].second[j]) != Bits(b[i].second[j]))
        return "'" + a[i].first + "'[" + std::to_string(j) + "]: " + Exact(a[i].second[j]) + " vs " +
               Exact(b[i].second[j]);
  }
  return "";
}

// Save -> Make -> Save: the same recipe, and a rebuilt block computing the same bits.
void ExpectRoundTrip(const System& block, const std::string& what) {
  SCOPED_TRACE(what);
  const BlockRegistry& registry = Registry();
  ASSERT_TRUE(registry.CanSave(block));
  const BlockRecipe recipe = registry.Save(block);
  for (const BlockParameterSpec& p : registry.Get(recipe.type).parameters) {
    const bool written = p.kind == BlockParameterSpec::Kind::kString ? recipe.strings.count(p.key) != 0
                                                                      : recipe.numbers.count(p.key) != 0;
    auto omit = kMayOmit.find(recipe.type);
    EXPECT_TRUE(written || (omit != kMayOmit.end() && omit->second.count(p.key)))
        << "the saver of '" << recipe.type << "' leaves out parameter '" << p.key << "'";
  }
  std::unique_ptr<System> rebuilt;
  ASSERT_NO_THROW(rebuilt = registry.Make(recipe.type, block.name(), recipe.numbers, recipe.strings));
  EXPECT_EQ(typeid(*rebuilt), typeid(block));
  const BlockRecipe again = registry.Save(*rebuilt);
  EXPECT_EQ(again.type, recipe.type);
  EXPECT_EQ(BitDifference(recipe.numbers, again.numbers), "");
  EXPECT_EQ(again.strings, recipe.strings);
  EXPECT_EQ(BitDifference(Take(block), Take(*rebuilt)), "");
}

TEST(BlockSaver, EveryRegisteredTypeHasASaverUnlessListed) {
  const BlockRegistry& registry = Registry();
  for (const std::string& type : registry.type_names()) {
    const BlockType& spec = registry.Get(type);
    if (kWithoutSaver.count(type)) {
      EXPECT_FALSE(spec.save) << type << " is listed as without a saver";
      continue;
    }
    EXPECT_TRUE(spec.save && spec.block_class != nullptr) << "registered type '" << type << "' has no saver";
  }
  for (const auto& entry : kWithoutSaver) EXPECT_TRUE(registry.Has(entry.first)) << entry.first;
  EXPECT_GE(registry.type_names().size(), 50u);
}

TEST(BlockSaver, EveryTypeRoundTripsFromItsExample) {
  const BlockRegistry& registry = Registry();
  for (const std::string& type : registry.type_names()) {
    const BlockType& spec = registry.Get(type);
    const std::unique_ptr<System> block = registry.Make(type, "b", spec.example_numbers, spec.example_strings);
    ExpectRoundTrip(*block, type + " from its example");
  }
}

TEST(BlockSaver, AnAliasSavesAsItsCanonicalType) {
  const std::unique_ptr<System> k = Registry().Make("matrix_gain", "k", {{"matrix", {1, 2, 3, 4}}});
  EXPECT_EQ(Registry().Save(*k).type, "gain");
}

struct Variant {
  std::string type;
  ParameterMap numbers;
  StringParameterMap strings{};
};

// Non-default parameters: every group, and every optional parameter that
// changes what a block computes for the types below.
const std::vector<Variant>& Variants() {
  static const std::vector<Variant> variants = {
      // primitives
      {"constant", {{"value", {0.1, -2.5, 1e-300}}}},
      {"gain", {{"k", {-2.5}}, {"size", {3}}}},
      {"gain", {{"matrix", {2, 3, 1, -2, 3.5, 0.25, -1e-3, 7}}}},
      {"adder", {{"size", {2}}, {"num_inputs", {3}}}},
      {"adder", {{"size", {1}}}, {{"signs", "-+-"}}},
      {"integrator", {{"initial_value", {0.1, -0.2, 0.3}}}},
      {"mux", {{"input_sizes", {3, 1, 2}}}},
      {"demux", {{"output_sizes", {2, 1}}, {"input_size", {3}}}},
      {"saturation", {{"lower", {-1, -kInf}}, {"upper", {0.5, 2}}, {"zero_crossings", {0}}}},
      {"range_stop", {{"lower", {-kInf, -2}}, {"upper", {kInf, 2}}}},
      {"zero_order_hold", {{"period", {0.05}}, {"offset", {0.01}}, {"initial_value", {1, -1}}}},
      {"gaussian_noise", {{"std", {0.5, 2}}, {"period", {0.01}}, {"seed", {12345}}, {"offset", {0.005}}}},
      {"gaussian_noise", {{"std", {1}}, {"period", {0.1}}, {"seed", {9007199254740992.0}}}},  // 2^53
      {"first_order_lag", {{"tau", {0.5, 2}}, {"initial_value", {1, -1}}, {"start_at_rest", {1}}}},
      {"product", {{"size", {3}}}},
      {"signal_logger", {{"size", {2}}, {"period", {0.1}}, {"offset", {0.05}}}},
      // linear
      {"linear_system",
       {{"A", {2, 2, 0.9, 0.1, -0.2, 0.8}}, {"B", {2, 1, 1, 0.5}}, {"C", {1, 2, 1, -1}}, {"D", {1, 1, 0.25}},
        {"x0", {0.3, -0.4}}, {"period", {0.1}}}},
      {"linear_system", {{"D", {2, 1, 1.5, -0.5}}}},
      {"affine_system",
       {{"A", {1, 1, -2}}, {"B", {1, 2, 1, 3}}, {"C", {2, 1, 1, 0.5}}, {"D", {2, 2, 0, 1, 0, 0}},
        {"f0", {0.7}}, {"y0", {-1, 2}}, {"x0", {0.2}}}},
      {"affine_system", {{"D", {1, 1, 2}}, {"y0", {0.5}}, {"period", {0.2}}}},
      {"transfer_function", {{"num", {0, 2, 1}}, {"den", {2, 3, 1}}, {"period", {0.01}}}},
      {"transfer_function", {{"num", {3, 1, 0.1}}, {"den", {0.5, 1, 1}}}},
      // control
      {"pid_controller",
       {{"kp", {2, 1}}, {"ki", {0.5, 0.1}}, {"kd", {0.1, 0}}, {"filter_coefficient", {50, 20}},
        {"lower", {-1, -kInf}}, {"upper", {1, 0.2}}, {"kb", {3, 0}}, {"initial_integral", {0.1, -0.1}},
        {"derivative_at_rest", {0}}, {"zero_crossings", {0}}}},
      {"discrete_pid",
       {{"period", {0.01}}, {"kp", {2}}, {"ki", {0.5}}, {"kd", {0.1}}, {"offset", {0.005}},
        {"filter_coefficient", {50}}, {"lower", {-1}}, {"upper", {1}}, {"kb", {3}}, {"initial_integral", {0.2}}},
       {{"method", "trapezoidal"}, {"anti_windup", "back_calculation"}}},
      {"discrete_pid", {{"period", {0.1}}, {"kp", {1, 2}}, {"ki", {3, 4}}, {"lower", {-0.5}}, {"upper", {0.5}}},
       {{"method", "backward_euler"}, {"anti_windup", "clamping"}}},
      // discrete
      {"unit_delay", {{"period", {0.2}}, {"offset", {0.1}}, {"initial_value", {1, -2}}}},
      {"discrete_time_delay",
       {{"period", {0.1}}, {"delay_steps", {2}}, {"size", {2}}, {"offset", {0.05}},
        {"initial_history", {1, 2, 3, 4}}}},
      {"discrete_time_delay", {{"period", {0.1}}, {"delay_steps", {3}}, {"size", {2}}, {"initial_history", {5, 6}}}},
      {"discrete_derivative", {{"period", {0.05}}, {"size", {2}}, {"offset", {0.01}}, {"suppress_initial_transient", {0}}}},
      {"discrete_integrator",
       {{"period", {0.1}}, {"gain", {2, -1}}, {"offset", {0.02}}, {"initial_value", {0.5, 0}}, {"lower", {-1, -2}},
        {"upper", {1, 2}}},
       {{"method", "backward_euler"}}},
      // nonlinear
      {"dead_zone", {{"lower", {-0.5, -kInf}}, {"upper", {0.25, 1}}, {"zero_crossings", {0}}}},
      {"rate_limiter",
       {{"rising_rate", {2, 1}}, {"falling_rate", {1, 3}}, {"tau", {0.01, 0.02}}, {"initial_value", {0.2, -0.3}},
        {"zero_crossings", {0}}}},
      {"relay",
       {{"switch_on_point", {0.5, 0.2}}, {"switch_off_point", {-0.5, 0.1}}, {"on_value", {2, 1}},
        {"off_value", {-1, 0}}, {"initial_on", {1}}}},
      {"quantizer", {{"interval", {0.25, 0.1}}, {"zero_crossings", {0}}}},
      {"backlash", {{"width", {0.2, 0.5}}, {"initial_output", {0.3, -0.1}}}},
      {"switch", {{"size", {2}}, {"threshold", {0.4}}, {"control_size", {2}}, {"zero_crossings", {0}}},
       {{"criterion", "u2 > threshold"}}},
      {"min_max", {{"size", {2}}, {"num_inputs", {3}}}, {{"function", "min"}}},
      {"abs", {{"size", {3}}, {"zero_crossings", {0}}}},
      {"sign", {{"size", {2}}}},
      {"wrap_to_range", {{"low", {0, -1}}, {"high", {1, 1}}, {"zero_crossings", {0}}}},
      // sources
      {"step", {{"step_time", {0.5}}, {"initial_value", {1, 2}}, {"final_value", {-1, 3}}}},
      {"ramp", {{"slope", {-2}}, {"start_time", {0.25}}, {"initial_output", {1}}, {"size", {2}}}},
      {"pulse_generator", {{"amplitude", {2, 3}}, {"period", {0.5, 2}}, {"pulse_width", {0.25, 0.75}},
                           {"phase_delay", {0.1, 0}}}},
      {"sine", {{"amplitude", {2}}, {"frequency", {3, 4}}, {"phase", {0.5}}, {"bias", {-1}}}},
      {"trajectory_source", {{"knots", {0, 1, 2, 3}}, {"values", {2, 4, 0, 1, 0, 2, 1, 1, 2, 0}},
                             {"start_slope", {1, 0}}, {"end_slope", {-1}}},
       {{"interpolation", "cubic"}, {"end_condition", "clamped"}}},
      {"trajectory_source", {{"knots", {0, 1, 3}}, {"values", {1, 3, 0, 1, 0.5}}}, {{"interpolation", "pchip"}}},
      // lookup
      {"lookup_table_1d", {{"breakpoints", {0, 1, 2}}, {"values", {1, -1, 4}}, {"size", {2}}, {"zero_crossings", {0}}},
       {{"out_of_range", "extrapolate"}}},
      {"lookup_table_2d", {{"breakpoints0", {0, 0.5, 1}}, {"breakpoints1", {0, 2}}, {"table", {3, 2, 0, 1, 2, 3, 4, 6}}},
       {{"out_of_range", "extrapolate"}}},
      // robot
      {"flexible_joint_arm", {{"m1", {20}}, {"Kj", {150, 120}}, {"q0", {0.1, 0.2}}, {"thetad0", {0.3}}}},
      {"contact_force_sensor", {{"y_s", {-0.3}}, {"K_s", {250}}}},
      {"stribeck_friction", {{"mu_s", {0.3}}, {"k", {5}}}, {{"sign_mode", "exact"}}},
      {"hybrid_reference", {{"A_x", {0.02}}, {"force_repeats", {2}}}},
      {"rigid_subsystem_controller",
       {{"l2", {0.4}}, {"sigma", {0, 1}}, {"gamma_r", {0, 0.1, 0.2, 0.3, 0.4}}, {"p_hat0", {1, 2, 3, 4, 5}}}},
      {"rigid_subsystem_controller", {{"p_hat0_scale", {0.5}}}},
      {"derivative_filter", {{"size", {3}}, {"omega_f", {300}}}},
      {"joint_torque_controller", {{"phi_j", {0}}, {"p_j", {100, 200}}}},
      {"sliding_observer", {{"c_u", {5}}, {"eps_o", {0}}}},
      {"friction_mrac", {{"locate_guard_switches", {0}}, {"mu_hat0", {0.3}}}, {{"sign_mode", "exact"}}},
  };
  return variants;
}

TEST(BlockSaver, NonDefaultParametersRoundTrip) {
  std::set<std::string> types;
  for (const Variant& v : Variants()) {
    std::unique_ptr<System> block;
    ASSERT_NO_THROW(block = Registry().Make(v.type, "b", v.numbers, v.strings)) << v.type;
    ExpectRoundTrip(*block, v.type + " with non-default parameters");
    types.insert(v.type);
  }
  // Every type with a saver has a variant here, but the parameterless clock.
  for (const std::string& type : Registry().type_names()) {
    if (kWithoutSaver.count(type) || type == "clock") continue;
    EXPECT_TRUE(types.count(type)) << "no variant of " << type;
  }
}

TEST(BlockSaver, TheRecipeHoldsTheNormalizedOrFilledInParameters) {
  // Defaults are written out: a first-order lag's initial value and flag.
  const BlockRecipe lag = Registry().Save(*Registry().Make("first_order_lag", "lag", {{"tau", {2}}}));
  EXPECT_EQ(lag.numbers.at("initial_value"), std::vector<double>{0.0});
  EXPECT_EQ(lag.numbers.at("start_at_rest"), std::vector<double>{0.0});
  // A transfer function is saved normalized: den[0] = 1, num padded to den's size.
  const BlockRecipe tf =
      Registry().Save(*Registry().Make("transfer_function", "tf", {{"num", {4}}, {"den", {2, 1}}}));
  EXPECT_EQ(tf.numbers.at("num"), (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(tf.numbers.at("den"), (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(tf.numbers.at("period"), std::vector<double>{0.0});
  // A discrete time delay's history is written in full: every past sample.
  const BlockRecipe delay = Registry().Save(*Registry().Make(
      "discrete_time_delay", "d", {{"period", {0.1}}, {"delay_steps", {3}}, {"initial_history", {7}}}));
  EXPECT_EQ(delay.numbers.at("initial_history"), (std::vector<double>{7, 7, 7}));
  // A robot block writes every field of its Params.
  const BlockRecipe friction = Registry().Save(*Registry().Make("stribeck_friction", "f", {}));
  EXPECT_EQ(friction.numbers.at("mu_s"), std::vector<double>{robot::StribeckFrictionParams{}.mu_s});
  EXPECT_EQ(friction.strings.at("sign_mode"), "tanh");
  EXPECT_EQ(friction.numbers.size() + friction.strings.size(), Registry().Get("stribeck_friction").parameters.size());
}

TEST(BlockSaver, BlocksBuiltByTheirConstructorsRoundTrip) {
  std::vector<std::unique_ptr<System>> blocks;
  blocks.push_back(std::make_unique<Gain>(0.1, 4, "k"));
  blocks.push_back(std::make_unique<Gain>(Matrix::Constant(1, 1, 3.0), "k1x1"));
  blocks.push_back(std::make_unique<Saturation>(-0.1, 0.3, 3, "sat", false));
  PidController::Options options;
  options.upper = Vector::Constant(2, 1.0 / 3.0);
  options.kb = Vector::Constant(2, 0.7);
  blocks.push_back(std::make_unique<PidController>(1.1, 0.3, 0.01, 77.0, 2, "pid", options));
  blocks.push_back(std::make_unique<TransferFunction>(Vector::Constant(1, 3.0), Vector::LinSpaced(3, 0.7, 2.1), 0.0,
                                                     "tf"));
  TrajectorySource::Options cubic;
  cubic.interpolation = TrajectorySource::Interpolation::kCubic;
  cubic.end_condition = TrajectorySource::EndCondition::kNatural;
  blocks.push_back(std::make_unique<TrajectorySource>(Vector::LinSpaced(4, 0.0, 1.0), Matrix::Random(2, 4), cubic,
                                                      "traj"));
  blocks.push_back(MakeClock("clock"));
  robot::RigidSubsystemControllerParams rigid;
  rigid.geometry.m2 = 12.5;
  rigid.p_hat0_scale = 1.0 / 3.0;
  blocks.push_back(std::make_unique<robot::RigidSubsystemController>(rigid, "rigid"));
  for (const auto& block : blocks) ExpectRoundTrip(*block, block->name() + " built by its constructor");

  // The rigid controller's params come back as they were (p_hat0 stays unset).
  const auto rebuilt = Registry().Make("rigid_subsystem_controller", "r", Registry().Save(*blocks.back()).numbers,
                                       Registry().Save(*blocks.back()).strings);
  const auto& r = static_cast<const robot::RigidSubsystemController&>(*rebuilt);
  EXPECT_EQ(r.params().p_hat0.size(), 0);
  EXPECT_EQ(r.params().p_hat0_scale, 1.0 / 3.0);
  EXPECT_EQ(r.params().geometry.m2, 12.5);
}

// A block class no registered type makes.
class Unregistered final : public LeafSystem {
 public:
  Unregistered() : LeafSystem("mystery") {
    DeclareVectorOutputPort("y", 1, Feedthrough::None(), [](const Context&, VectorRef y) { y[0] = 1.0; });
  }
};

TEST(BlockSaver, WhatCannotBeSavedIsANamedError) {
  const BlockRegistry& registry = Registry();
  DiagramBuilder builder("outer");
  auto* mystery = builder.AddSystem(std::make_unique<Unregistered>());
  const std::unique_ptr<Diagram> diagram = builder.Build();
  EXPECT_FALSE(registry.CanSave(*mystery));
  const std::string unregistered = ErrorOf([&] { registry.Save(*mystery); });
  EXPECT_THAT(unregistered, HasSubstr("'outer/mystery'"));
  EXPECT_THAT(unregistered, HasSubstr("Unregistered"));
  EXPECT_THAT(unregistered, HasSubstr("cannot be saved"));

  // A TimeFunctionSource other than a clock holds a function no parameter expresses.
  TimeFunctionSource source(1, TimeFunctionSource::WritingFunction([](double t, VectorRef y) { y[0] = 2 * t; }),
                            "ramp2");
  EXPECT_TRUE(registry.CanSave(source));  // the clock's saver is called, and refuses
  const std::string function = ErrorOf([&] { registry.Save(source); });
  EXPECT_THAT(function, HasSubstr("'ramp2'"));
  EXPECT_THAT(function, HasSubstr("cannot be saved"));
  EXPECT_THAT(function, HasSubstr("std::function"));
  EXPECT_FALSE(IsClock(source));
  EXPECT_TRUE(IsClock(*MakeClock()));

  // A seed beyond 2^53 has no exact double.
  const GaussianNoiseSource noise(Vector::Ones(1), 0.1, (std::uint64_t(1) << 53) + 1, "noise");
  const std::string seed = ErrorOf([&] { registry.Save(noise); });
  EXPECT_THAT(seed, HasSubstr("'noise'"));
  EXPECT_THAT(seed, HasSubstr("cannot be saved"));
  EXPECT_THAT(seed, HasSubstr("seed"));
}

}  // namespace
}  // namespace blockwork
