// The paper's nominal closed loop described by type names, block names,
// parameter maps and "block.port" connections only (what a text-file diagram
// will hold), built as ONE flat diagram with MakeBlock, computes what
// BuildClosedLoop's nested robot_environment + controller computes: same
// leaves, wiring, states, derivatives and outputs bit for bit, and a
// simulation that agrees with the nested one.
#include <blockwork/blocks/block_registry.h>
#include <blockwork/blocks/robot/robot_block_types.h>
#include <blockwork/diagrams/paper_closed_loop.h>
#include <blockwork/framework/context.h>
#include <blockwork/framework/internal/access.h>
#include <blockwork/framework/simulator.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace blockwork::diagrams {
namespace {

using robot::Vec2;
using robot::Vec5;

// ---- the loop as names and maps ----------------------------------------------------

struct Parameters {
  ParameterMap numbers;
  StringParameterMap strings;
};
struct BlockSpec {
  std::string type, name;
  Parameters parameters;
};
struct LoopByName {
  std::vector<BlockSpec> blocks;
  std::vector<std::pair<std::string, std::string>> connections;  // "block.port" -> "block.port"
};

std::vector<double> N(double x) { return {x}; }
std::vector<double> N(const Vec2& v) { return {v[0], v[1]}; }
std::vector<double> N(const Vec5& v) { return {v[0], v[1], v[2], v[3], v[4]}; }
std::string S(robot::SignMode m) { return m == robot::SignMode::kExact ? "exact" : "tanh"; }

void AddGeometry(ParameterMap& m, const robot::ArmGeometry& g) {
  m["m1"] = N(g.m1), m["m2"] = N(g.m2), m["l1"] = N(g.l1), m["l2"] = N(g.l2), m["g0"] = N(g.g0);
}

// One function per Params struct, every field written out: applied to the
// options it is the description; applied to a built block's params() it
// shows what the block actually got.
Parameters Of(const robot::FlexibleJointArmParams& p) {
  Parameters r;
  AddGeometry(r.numbers, p.geometry);
  auto& m = r.numbers;
  m["Hm"] = N(p.Hm), m["Kj"] = N(p.Kj);
  // The docs/model.md §9 start is plain Params fields (SpecInitialCondition fills them).
  m["q0"] = N(p.q0), m["qd0"] = N(p.qd0), m["theta0"] = N(p.theta0), m["thetad0"] = N(p.thetad0);
  return r;
}
Parameters Of(const robot::ContactForceSensorParams& p) { return {{{"y_s", N(p.y_s)}, {"K_s", N(p.K_s)}}, {}}; }
Parameters Of(const robot::StribeckFrictionParams& p) {
  return {{{"mu_s", N(p.mu_s)}, {"mu_c", N(p.mu_c)}, {"rho", N(p.rho)}, {"k", N(p.k)}, {"eps_v", N(p.eps_v)}},
          {{"sign_mode", S(p.sign_mode)}}};
}
Parameters Of(const robot::HybridReferenceParams& p) {
  return {{{"x0", N(p.x0)},
           {"A_x", N(p.A_x)},
           {"T_x", N(p.T_x)},
           {"a_f", N(p.a_f)},
           {"T_f", N(p.T_f)},
           {"t1", N(p.t1)},
           {"t2", N(p.t2)},
           {"y_s", N(p.y_s)},
           {"K_s", N(p.K_s)},
           {"force_repeats", N(p.force_repeats)}},
          {}};
}
Parameters Of(const robot::RigidSubsystemControllerParams& p) {
  Parameters r;
  AddGeometry(r.numbers, p.geometry);
  auto& m = r.numbers;
  m["sigma"] = N(p.sigma), m["k_s"] = N(p.k_s), m["lambda_r"] = N(p.lambda_r), m["r"] = N(p.r);
  m["gamma_r"] = N(p.gamma_r), m["p_hat0_scale"] = N(p.p_hat0_scale);
  // Empty p_hat0 ("use p_hat0_scale") is spelled by leaving the key out: the
  // registry takes exactly 5 numbers or nothing.
  if (p.p_hat0.size() != 0) m["p_hat0"].assign(p.p_hat0.data(), p.p_hat0.data() + p.p_hat0.size());
  return r;
}
Parameters Of(const robot::DerivativeFilterParams& p) { return {{{"size", N(p.size)}, {"omega_f", N(p.omega_f)}}, {}}; }
Parameters Of(const robot::JointTorqueControllerParams& p) {
  return {{{"h_m_hat", N(p.h_m_hat)},
           {"a_hat", N(p.a_hat)},
           {"d_h", N(p.d_h)},
           {"d_a", N(p.d_a)},
           {"p_j", N(p.p_j)},
           {"lambda_j", N(p.lambda_j)},
           {"n_j", N(p.n_j)},
           {"t_m", N(p.t_m)},
           {"phi_j", N(p.phi_j)}},
          {}};
}
Parameters Of(const robot::SlidingObserverParams& p) {
  return {{{"gamma_1", N(p.gamma_1)},
           {"lambda_0", N(p.lambda_0)},
           {"delta_gain", N(p.delta_gain)},
           {"k1", N(p.k1)},
           {"k2", N(p.k2)},
           {"delta", N(p.delta)},
           {"phi", N(p.phi)},
           {"eps_o", N(p.eps_o)},
           {"c_u", N(p.c_u)},  // +inf nominally: a double, so the map holds it
           {"h_m_hat", N(p.h_m_hat)},
           {"a_hat", N(p.a_hat)},
           {"d_h", N(p.d_h)},
           {"d_a", N(p.d_a)}},
          {}};
}
Parameters Of(const robot::FrictionMracParams& p) {
  return {{{"rho_f", N(p.rho_f)},
           {"eta", N(p.eta)},
           {"f_min", N(p.f_min)},
           {"v_min", N(p.v_min)},
           {"mu_hat0", N(p.mu_hat0)},
           {"lambda_hat0", N(p.lambda_hat0)},
           {"rho_hat0", N(p.rho_hat0)},
           {"k_hat0", N(p.k_hat0)},
           {"eps_v", N(p.eps_v)},
           {"locate_guard_switches", N(p.locate_guard_switches ? 1.0 : 0.0)}},
          {{"sign_mode", S(p.sign_mode)}}};
}

// The nominal loop of `o` by name. Blocks are deliberately not in
// BuildClosedLoop's leaf order (plant first): a text file may list them in
// any order, so every comparison below must go by name, not by index.
LoopByName NominalLoopByName(const ClosedLoopOptions& o) {
  // A variant's rewire is C++ code, not data: only the nominal loop is a list.
  if (o.variant != "nominal" || o.log) throw Error("NominalLoopByName: needs variant \"nominal\" and log = false");
  LoopByName loop;
  loop.blocks = {
      {"hybrid_reference", "reference", Of(o.reference)},
      {"rigid_subsystem_controller", "rigid_controller", Of(o.rigid)},
      {"derivative_filter", "tau_md_filter", Of(o.tau_md_filter)},
      {"joint_torque_controller", "joint_torque_controller", Of(o.joint_torque)},
      {"sliding_observer", "observer", Of(o.observer)},
      {"friction_mrac", "friction_mrac", Of(o.mrac)},
      {"flexible_joint_arm", "arm", Of(o.arm)},
      {"contact_force_sensor", "contact", Of(o.contact)},
      {"stribeck_friction", "friction", Of(o.friction)},
      {"adder", "force_sum", {{{"size", {2}}}, {{"signs", "++"}}}},
      {"constant", "torque_noise", {{{"value", {0.0, 0.0}}}, {}}},
      {"adder", "torque_sensor", {{{"size", {2}}}, {{"signs", "++"}}}},
  };
  loop.connections = {
      // plant side (AddPlantSide)
      {"arm.x", "contact.x"},
      {"arm.xd", "friction.xd"},
      {"contact.F_n", "friction.F_n"},
      {"contact.F_n", "force_sum.u0"},
      {"friction.F_t", "force_sum.u1"},
      {"force_sum.y", "arm.F_s"},
      {"arm.tau_j", "torque_sensor.u0"},
      {"torque_noise.y", "torque_sensor.u1"},
      // controller side (AddControllerSide)
      {"reference.x_d", "rigid_controller.x_d"},
      {"reference.xd_d", "rigid_controller.xd_d"},
      {"reference.xdd_d", "rigid_controller.xdd_d"},
      {"friction_mrac.Ft_hat", "rigid_controller.Ft_hat"},
      {"rigid_controller.s_r_prime", "friction_mrac.s_r_prime"},
      {"rigid_controller.tau_md", "tau_md_filter.u"},
      {"rigid_controller.tau_md", "joint_torque_controller.tau_md"},
      {"tau_md_filter.yd", "joint_torque_controller.tau_md_dot"},
      {"tau_md_filter.ydd", "joint_torque_controller.tau_md_ddot"},
      {"observer.x2_hat", "joint_torque_controller.tau_j_dot"},
      {"joint_torque_controller.u", "observer.u"},
      // top level: each controller input from the plant output of its name, u back
      {"arm.q", "rigid_controller.q"},
      {"arm.qd", "rigid_controller.qd"},
      {"contact.F_n", "rigid_controller.F_n"},
      {"arm.qdd", "joint_torque_controller.qdd"},
      {"arm.qdd", "observer.qdd"},
      {"torque_sensor.y", "joint_torque_controller.tau_j"},  // tau_j_meas
      {"torque_sensor.y", "observer.tau_j"},
      {"arm.xd", "friction_mrac.xd"},
      {"arm.xdd", "friction_mrac.xdd"},
      {"force_sum.y", "friction_mrac.F_s"},
      {"joint_torque_controller.u", "arm.u"},
  };
  return loop;
}

std::unique_ptr<Diagram> BuildByName(const LoopByName& loop) {
  robot::RegisterRobotBlockTypes();
  DiagramBuilder b("paper_loop_by_name");
  for (const BlockSpec& s : loop.blocks)
    b.AddSystem(MakeBlock(s.type, s.name, s.parameters.numbers, s.parameters.strings));
  for (const auto& [from, to] : loop.connections) b.Connect(from, to);
  return b.Build();
}

// ---- comparison helpers ------------------------------------------------------------

std::map<std::string, const LeafSystem*> LeavesByName(const Diagram& d) {
  std::map<std::string, const LeafSystem*> m;
  for (const LeafSystem* leaf : d.leaves()) EXPECT_TRUE(m.emplace(leaf->name(), leaf).second) << leaf->name();
  return m;
}

using VectorView = Eigen::Ref<const Vector>;

std::string Values(const VectorView& v) {
  std::ostringstream s;
  char buf[32];
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "%.17g", v[i]);
    s << (i ? " " : "") << buf;
  }
  return s.str();
}

// Bit for bit (memcmp: also tells -0 from +0 and compares NaNs).
::testing::AssertionResult BitIdentical(const VectorView& nested, const VectorView& flat) {
  if (nested.size() == flat.size() &&
      std::memcmp(nested.data(), flat.data(), sizeof(double) * static_cast<size_t>(nested.size())) == 0)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "nested [" << Values(nested) << "] vs flat [" << Values(flat) << "]";
}

ConstVectorMap Segment(const Vector& v, int offset, int size) { return ConstVectorMap(v.data() + offset, size); }

// Per leaf: continuous state, time derivatives (root CalcTimeDerivatives,
// sliced by continuous_state_offset) and every output port, bit for bit.
// Returns the number of doubles compared.
int ExpectSameLeafNumbers(const Diagram& nested, const Context& nc, const Diagram& flat, const Context& fc,
                          const std::string& when) {
  Vector dn(nested.num_continuous_states()), df(flat.num_continuous_states());
  nested.CalcTimeDerivatives(nc, dn);
  flat.CalcTimeDerivatives(fc, df);
  const auto flat_leaves = LeavesByName(flat);
  int compared = 0;
  for (const LeafSystem* n : nested.leaves()) {
    const LeafSystem& f = *flat_leaves.at(n->name());
    const Context& nl = nc.GetSubsystemContext(*n);
    const Context& fl = fc.GetSubsystemContext(f);
    const std::string who = when + ", " + n->name();
    EXPECT_TRUE(BitIdentical(nl.continuous_state(), fl.continuous_state())) << who << " state";
    const int k = n->num_continuous_states();
    EXPECT_TRUE(BitIdentical(Segment(dn, nested.continuous_state_offset(*n), k),
                             Segment(df, flat.continuous_state_offset(f), k)))
        << who << " derivatives";
    compared += 2 * k;
    for (int j = 0; j < n->num_output_ports(); ++j) {
      const OutputPortIndex p(j);
      EXPECT_TRUE(BitIdentical(n->get_output_port(p).Eval(nl), f.get_output_port(p).Eval(fl)))
          << who << "." << n->get_output_port(p).name();
      compared += n->get_output_port(p).size();
    }
  }
  return compared;
}

// ---- the two loops, built and run once -----------------------------------------------

ClosedLoopOptions NominalOptions() {
  ClosedLoopOptions o = ClosedLoopOptions::Defaults();
  o.log = false;
  return o;
}

constexpr double kTFinal = 0.3;

class PaperLoopByName : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_ = new Shared;
    s_->by_name = NominalLoopByName(NominalOptions());
    s_->nested = BuildClosedLoop(NominalOptions());
    s_->flat = BuildByName(s_->by_name);
    // The nested run to kTFinal, shared by the tests that need its end.
    s_->nested_run = std::make_unique<Simulator>(*s_->nested.diagram, s_->nested.options.simulator);
    const SimulationResult r = s_->nested_run->AdvanceTo(kTFinal);
    if (r.stopped_early) throw Error("nested run stopped early: " + r.stop_reason);
  }
  static void TearDownTestSuite() {
    delete s_;
    s_ = nullptr;
  }
  struct Shared {
    LoopByName by_name;
    ClosedLoop nested;
    std::unique_ptr<Diagram> flat;
    std::unique_ptr<Simulator> nested_run;  // after `nested`: destroyed first
  };
  static Shared* s_;
  static const Diagram& nested() { return *s_->nested.diagram; }
  static const Diagram& flat() { return *s_->flat; }
  static const SimulatorConfig& nested_config() { return s_->nested.options.simulator; }
  static const Context& nested_end() { return s_->nested_run->get_context(); }
  // The nested run's absolute tolerance per state (BuildClosedLoop gives the
  // observer's by path, in atol_by_system).
  static const Vector& nested_atol() { return s_->nested_run->absolute_tolerances(); }

  // The nested config with its tolerances as atol_per_state, moved leaf by
  // leaf to d's order.
  static SimulatorConfig ConfigFor(const Diagram& d) {
    SimulatorConfig c = nested_config();
    c.atol_by_system.clear();
    const Vector& a = nested_atol();
    c.atol_per_state.setConstant(a.size(), std::nan(""));  // a segment left out shows up
    const auto leaves = LeavesByName(d);
    for (const LeafSystem* n : nested().leaves()) {
      const LeafSystem& f = *leaves.at(n->name());
      c.atol_per_state.segment(d.continuous_state_offset(f), n->num_continuous_states()) =
          a.segment(nested().continuous_state_offset(*n), n->num_continuous_states());
    }
    return c;
  }
};
PaperLoopByName::Shared* PaperLoopByName::s_ = nullptr;

// ---- the tests -----------------------------------------------------------------------

// Every parameter each type declares is written out, except p_hat0, whose
// nominal value (empty: p̂(0) = p_hat0_scale · p) has no spelling but absence.
TEST_F(PaperLoopByName, DescriptionWritesEveryDeclaredParameter) {
  robot::RegisterRobotBlockTypes();
  std::set<std::string> robot_types = {"flexible_joint_arm",         "contact_force_sensor", "stribeck_friction",
                                       "hybrid_reference",           "rigid_subsystem_controller",
                                       "derivative_filter",          "joint_torque_controller",
                                       "sliding_observer",           "friction_mrac"};
  std::set<std::string> seen_types;
  for (const BlockSpec& s : s_->by_name.blocks) {
    seen_types.insert(s.type);
    if (!robot_types.count(s.type)) continue;  // primitives: only the keys they need
    std::set<std::string> declared, written, omitted;
    for (const BlockParameterSpec& p : DefaultBlockRegistry().Get(s.type).parameters) declared.insert(p.key);
    for (const auto& e : s.parameters.numbers) written.insert(e.first);
    for (const auto& e : s.parameters.strings) written.insert(e.first);
    for (const std::string& key : written) EXPECT_TRUE(declared.count(key)) << s.name << ": " << key;
    for (const std::string& key : declared)
      if (!written.count(key)) omitted.insert(key);
    EXPECT_EQ(omitted, s.type == "rigid_subsystem_controller" ? std::set<std::string>{"p_hat0"}
                                                             : std::set<std::string>{})
        << s.name;
  }
  for (const std::string& t : robot_types) EXPECT_TRUE(seen_types.count(t)) << t;
  // An empty list is not a spelling of "empty p_hat0": it is rejected.
  EXPECT_THROW(MakeBlock("rigid_subsystem_controller", "r", {{"p_hat0", {}}}), Error);
}

// Options -> maps -> MakeBlock -> params() -> maps is the identity, and the
// nested loop's blocks got the same values: also catches fields that do not
// act within the 0.3 s compared below (force_repeats, locate_guard_switches).
TEST_F(PaperLoopByName, BlocksByNameGetTheOptionsValues) {
  const auto flat_leaves = LeavesByName(flat());
  const auto nested_leaves = LeavesByName(nested());
  int checked = 0;
  for (const BlockSpec& s : s_->by_name.blocks) {
    const LeafSystem* f = flat_leaves.at(s.name);
    const LeafSystem* n = nested_leaves.at(s.name);
    auto expect_same = [&](auto* flat_block, auto* nested_block) {
      ASSERT_NE(flat_block, nullptr) << s.name;
      ASSERT_NE(nested_block, nullptr) << s.name;
      const Parameters pf = Of(flat_block->params()), pn = Of(nested_block->params());
      EXPECT_EQ(pf.numbers, s.parameters.numbers) << s.name;
      EXPECT_EQ(pf.strings, s.parameters.strings) << s.name;
      EXPECT_EQ(pn.numbers, s.parameters.numbers) << s.name;
      EXPECT_EQ(pn.strings, s.parameters.strings) << s.name;
      ++checked;
    };
#define BLOCKWORK_SAME(Type) \
  expect_same(dynamic_cast<const robot::Type*>(f), dynamic_cast<const robot::Type*>(n))
    if (s.type == "flexible_joint_arm") BLOCKWORK_SAME(FlexibleJointArm);
    if (s.type == "contact_force_sensor") BLOCKWORK_SAME(ContactForceSensor);
    if (s.type == "stribeck_friction") BLOCKWORK_SAME(StribeckFriction);
    if (s.type == "hybrid_reference") BLOCKWORK_SAME(HybridReference);
    if (s.type == "rigid_subsystem_controller") BLOCKWORK_SAME(RigidSubsystemController);
    if (s.type == "derivative_filter") BLOCKWORK_SAME(DerivativeFilter);
    if (s.type == "joint_torque_controller") BLOCKWORK_SAME(JointTorqueController);
    if (s.type == "sliding_observer") BLOCKWORK_SAME(SlidingObserver);
    if (s.type == "friction_mrac") BLOCKWORK_SAME(FrictionMRAC);
#undef BLOCKWORK_SAME
    if (s.type == "adder") {
      const auto* fa = dynamic_cast<const Adder*>(f);
      const auto* na = dynamic_cast<const Adder*>(n);
      ASSERT_TRUE(fa && na) << s.name;
      EXPECT_EQ(fa->signs(), na->signs());
      EXPECT_EQ(fa->size(), na->size());
      ++checked;
    }
  }
  EXPECT_EQ(checked, 11);  // all but the Constant, whose value is compared as an output
  // The arm starts at the docs/model.md §9 pose, not at the Params default q0 = 0.
  const auto arm = std::find_if(s_->by_name.blocks.begin(), s_->by_name.blocks.end(),
                                [](const BlockSpec& b) { return b.name == "arm"; });
  ASSERT_NE(arm, s_->by_name.blocks.end());
  EXPECT_NEAR(arm->parameters.numbers.at("q0")[0], -1.5206548625, 1e-9);
}

TEST_F(PaperLoopByName, SameLeavesStatesAndWiring) {
  ASSERT_EQ(nested().leaves().size(), 12u);
  ASSERT_EQ(flat().leaves().size(), nested().leaves().size());
  EXPECT_EQ(flat().num_continuous_states(), 25);
  EXPECT_EQ(flat().num_continuous_states(), nested().num_continuous_states());
  EXPECT_EQ(flat().num_discrete_states(), 0);
  EXPECT_EQ(nested().num_discrete_states(), 0);  // so continuous state is all there is to copy
  EXPECT_EQ(flat().num_subsystems(), 12);        // flat: no nesting
  EXPECT_EQ(nested().num_subsystems(), 2);
  // The state order really differs, so the by-name mapping is exercised.
  const LeafSystem& flat_arm = *LeavesByName(flat()).at("arm");
  const LeafSystem& nested_arm = *LeavesByName(nested()).at("arm");
  EXPECT_EQ(nested().continuous_state_offset(nested_arm), 0);
  EXPECT_EQ(flat().continuous_state_offset(flat_arm), 5 + 4 + 4 + 4);  // after the controller
  // Every input of every leaf reads the same leaf's same port.
  const auto flat_leaves = LeavesByName(flat());
  int inputs = 0;
  for (const LeafSystem* n : nested().leaves()) {
    const LeafSystem& f = *flat_leaves.at(n->name());
    ASSERT_EQ(f.num_input_ports(), n->num_input_ports()) << n->name();
    ASSERT_EQ(f.num_output_ports(), n->num_output_ports()) << n->name();
    EXPECT_EQ(f.num_continuous_states(), n->num_continuous_states()) << n->name();
    for (int i = 0; i < n->num_input_ports(); ++i) {
      using internal::DiagramAccess;  // the flattened wiring is the framework's own view
      const auto& sn = DiagramAccess::flat_input_source(nested(), DiagramAccess::leaf_index(nested(), *n), i);
      const auto& sf = DiagramAccess::flat_input_source(flat(), DiagramAccess::leaf_index(flat(), f), i);
      ASSERT_GE(sn.leaf, 0);
      ASSERT_GE(sf.leaf, 0);
      const LeafSystem& from_n = *nested().leaves()[sn.leaf];
      const LeafSystem& from_f = *flat().leaves()[sf.leaf];
      EXPECT_EQ(from_f.name() + "." + from_f.get_output_port(OutputPortIndex(sf.port)).name(),
                from_n.name() + "." + from_n.get_output_port(OutputPortIndex(sn.port)).name())
          << "-> " << n->name() << "." << n->get_input_port(InputPortIndex(i)).name();
      ++inputs;
    }
  }
  EXPECT_EQ(inputs, 30);
  EXPECT_EQ(s_->by_name.connections.size(), 30u);  // one Connect per leaf input
}

TEST_F(PaperLoopByName, SameDefaultAndInitializedStateBitForBit) {
  auto nd = nested().CreateDefaultContext();
  auto fd = flat().CreateDefaultContext();
  const auto flat_leaves = LeavesByName(flat());
  for (const LeafSystem* n : nested().leaves())
    EXPECT_TRUE(BitIdentical(nd->GetSubsystemContext(*n).continuous_state(),
                             fd->GetSubsystemContext(*flat_leaves.at(n->name())).continuous_state()))
        << "default " << n->name();

  Simulator ns(nested(), nested_config());
  Simulator fs(flat(), ConfigFor(flat()));
  ns.Initialize();
  fs.Initialize();
  const Context& ni = ns.get_context();
  const Context& fi = fs.get_context();
  EXPECT_EQ(fi.time(), 0.0);
  for (const LeafSystem* n : nested().leaves())
    EXPECT_TRUE(BitIdentical(ni.GetSubsystemContext(*n).continuous_state(),
                             fi.GetSubsystemContext(*flat_leaves.at(n->name())).continuous_state()))
        << "initialized " << n->name();
  // The initialization events did act: the τ_md filter starts at rest on τ_md ≠ 0.
  const LeafSystem& filter = *flat_leaves.at("tau_md_filter");
  EXPECT_NE(fi.GetSubsystemContext(filter).continuous_state()[0], 0.0);
  EXPECT_EQ(fd->GetSubsystemContext(filter).continuous_state()[0], 0.0);
}

// (a) at the initialized state, t = 0; (b) at the nested loop's state at
// t = 0.3 s, copied leaf by leaf into the flat context.
TEST_F(PaperLoopByName, SameDerivativesAndOutputsBitForBit) {
  {
    Simulator ns(nested(), nested_config());
    Simulator fs(flat(), ConfigFor(flat()));
    ns.Initialize();
    fs.Initialize();
    auto nc = ns.get_context().Clone();
    auto fc = fs.get_context().Clone();
    // 25 states and their derivatives, and the 68 output entries of the 12 leaves (the arm's 10 ports).
    EXPECT_EQ(ExpectSameLeafNumbers(nested(), *nc, flat(), *fc, "t = 0"), 2 * 25 + 68);
  }
  ASSERT_EQ(nested_end().time(), kTFinal);
  auto fc = flat().CreateDefaultContext();
  fc->SetTime(nested_end().time());
  const auto flat_leaves = LeavesByName(flat());
  for (const LeafSystem* n : nested().leaves())
    fc->GetMutableSubsystemContext(*flat_leaves.at(n->name())).get_mutable_continuous_state() =
        nested_end().GetSubsystemContext(*n).continuous_state();
  auto nc = nested_end().Clone();
  ExpectSameLeafNumbers(nested(), *nc, flat(), *fc, "t = 0.3");
  // In contact by then (F_n,y < 0), so the contact, friction and MRAC terms are live.
  const LeafSystem& contact = *LeavesByName(nested()).at("contact");
  EXPECT_LT(contact.get_output_port("F_n").Eval(nc->GetSubsystemContext(contact))[1], -0.1);
}

// Listed in BuildClosedLoop's leaf order, the flat diagram has the nested
// one's state order, and its simulation is bit-identical: nesting itself
// changes no number.
TEST_F(PaperLoopByName, FlatSimulationInTheNestedLeafOrderIsBitIdentical) {
  LoopByName in_order = s_->by_name;
  std::map<std::string, BlockSpec> by_block;
  for (const BlockSpec& b : s_->by_name.blocks) by_block.emplace(b.name, b);
  in_order.blocks.clear();
  for (const LeafSystem* n : nested().leaves()) in_order.blocks.push_back(by_block.at(n->name()));
  const std::unique_ptr<Diagram> d = BuildByName(in_order);
  const SimulatorConfig config = ConfigFor(*d);
  EXPECT_TRUE(BitIdentical(config.atol_per_state, nested_atol()));  // same state order
  Simulator fs(*d, config);
  ASSERT_FALSE(fs.AdvanceTo(kTFinal).stopped_early);
  EXPECT_TRUE(BitIdentical(nested_end().continuous_state(), fs.get_context().continuous_state()));
  EXPECT_EQ(fs.stats().steps, s_->nested_run->stats().steps);
}

// BuildClosedLoop gives the observer's tolerance (1e-6) by block path
// (SimulatorConfig::atol_by_system), as a text file would: the same numbers
// as the positional vector, and the same in either state order.
TEST_F(PaperLoopByName, ToleranceByBlockNameIsTheNestedOneInEitherOrder) {
  const double observer_atol = NominalOptions().effective_observer_atol();
  ASSERT_EQ(nested_config().atol_by_system.size(), 1u);
  EXPECT_EQ(nested_config().atol_by_system[0].first, "controller/observer");
  SimulatorConfig c = nested_config();
  c.atol_by_system.clear();
  c.atol_per_state = Vector::Constant(25, c.atol);
  const LeafSystem& observer = *LeavesByName(nested()).at("observer");
  c.atol_per_state.segment(nested().continuous_state_offset(observer), 4).setConstant(observer_atol);
  EXPECT_TRUE(BitIdentical(Simulator(nested(), c).absolute_tolerances(), nested_atol()));
  c.atol_per_state.resize(0);
  c.atol_by_system = {{"observer", observer_atol}};  // the flat diagram has no "controller"
  EXPECT_TRUE(BitIdentical(Simulator(flat(), c).absolute_tolerances(), ConfigFor(flat()).atol_per_state));
}

// In the description's own order (controller first) the simulation differs
// by integration error only. Not bit-identical: the permuted state changes
// the order of sums in CVODE's norms, the Jacobian's column order (LU
// pivoting) and the witnesses' order, so the step sequence differs in the
// last bits and then takes its own course (here 4487 steps vs 5240).
TEST_F(PaperLoopByName, FlatSimulationInAnotherOrderAgreesWithinTheIntegrationError) {
  const SimulatorConfig fconf = ConfigFor(flat());
  ASSERT_EQ(nested_atol().size(), 25);
  ASSERT_TRUE(fconf.atol_per_state.allFinite());
  const auto flat_leaves = LeavesByName(flat());
  const LeafSystem& f_obs = *flat_leaves.at("observer");
  EXPECT_TRUE((fconf.atol_per_state.segment(flat().continuous_state_offset(f_obs), 4).array() ==
               1e-6)
                  .all());
  Simulator fs(flat(), fconf);
  ASSERT_FALSE(fs.AdvanceTo(kTFinal).stopped_early);
  EXPECT_EQ(fs.get_context().time(), kTFinal);
  // What the integration error is: a nested run 10^4 times tighter.
  SimulatorConfig tight = nested_config();
  tight.rtol = 1e-11;
  tight.atol_by_system.clear();
  tight.atol_per_state = Vector::Constant(25, 1e-13);
  Simulator ts(nested(), tight);
  ASSERT_FALSE(ts.AdvanceTo(kTFinal).stopped_early);

  // Errors in units of the per-step tolerance rtol |x| + atol_i.
  double flat_vs_nested = 0.0, nested_error = 0.0, flat_error = 0.0, max_relative = 0.0;
  std::string worst;
  for (const LeafSystem* n : nested().leaves()) {
    const ConstVectorMap xn = nested_end().GetSubsystemContext(*n).continuous_state();
    const ConstVectorMap xf = fs.get_context().GetSubsystemContext(*flat_leaves.at(n->name())).continuous_state();
    const ConstVectorMap xt = ts.get_context().GetSubsystemContext(*n).continuous_state();
    const int off = nested().continuous_state_offset(*n);
    for (Eigen::Index i = 0; i < xn.size(); ++i) {
      const double unit = nested_config().rtol * std::abs(xn[i]) + nested_atol()[off + i];
      const double d = std::abs(xf[i] - xn[i]) / unit;
      if (d > flat_vs_nested) flat_vs_nested = d, worst = n->name() + "[" + std::to_string(i) + "]";
      nested_error = std::max(nested_error, std::abs(xn[i] - xt[i]) / unit);
      flat_error = std::max(flat_error, std::abs(xf[i] - xt[i]) / unit);
      if (xn[i] != 0.0) max_relative = std::max(max_relative, std::abs(xf[i] - xn[i]) / std::abs(xn[i]));
    }
  }
  std::printf(
      "[ by name  ] t = %g: flat vs nested %.3g units (%s), relative %.2g; vs rtol 1e-11: nested %.3g, flat %.3g "
      "units; steps flat %ld, nested %ld\n",
      kTFinal, flat_vs_nested, worst.c_str(), max_relative, nested_error, flat_error, fs.stats().steps,
      s_->nested_run->stats().steps);
  // Measured here: flat vs nested 99 units (at τ̇_md; 3e-5 relative at x̂₂),
  // the nested run's own global error 22 units, the flat one's 120: the runs
  // differ by the size of either one's own error, not by a wrong model (that
  // the bit-for-bit tests above rule out). The bounds leave about 4x for
  // another compiler or libm. A 1e-6 relative bound would not hold: against
  // the tight run the fast states τ̇_md, x̂₂ are off by up to 7e-6 (nested)
  // and 2e-5 (flat) relative at rtol 1e-7.
  EXPECT_LT(nested_error, 500.0);
  EXPECT_LT(flat_error, 500.0);
  EXPECT_LT(flat_vs_nested, 500.0);
}

}  // namespace
}  // namespace blockwork::diagrams
