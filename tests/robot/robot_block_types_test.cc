// Tests of the robot block types (robot_block_types.h): every robot block
// built by name has its Params, ports and numbers of the block built by its
// constructor, and bad parameters are errors naming type, block and parameter.
#include <blockwork/blocks/robot/robot_block_types.h>

#include <blockwork/blocks/robot/contact_force_sensor.h>
#include <blockwork/blocks/robot/derivative_filter.h>
#include <blockwork/blocks/robot/flexible_joint_arm.h>
#include <blockwork/blocks/robot/friction_mrac.h>
#include <blockwork/blocks/robot/hybrid_reference.h>
#include <blockwork/blocks/robot/joint_torque_controller.h>
#include <blockwork/blocks/robot/rigid_subsystem_controller.h>
#include <blockwork/blocks/robot/sliding_observer.h>
#include <blockwork/blocks/robot/stribeck_friction.h>
#include <blockwork/framework/context.h>

#include "support/error_of.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <type_traits>

namespace blockwork::robot {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

Vector Vec(std::initializer_list<double> values) {
  Vector v(static_cast<Eigen::Index>(values.size()));
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

// ---- field-by-field comparison of the Params structs ----------------------------

// Collects the names of the fields that differ (== on every entry).
class FieldDiff {
 public:
  void operator()(const char* name, double a, double b) { Note(name, a == b); }
  void operator()(const char* name, int a, int b) { Note(name, a == b); }
  void operator()(const char* name, bool a, bool b) { Note(name, a == b); }
  void operator()(const char* name, SignMode a, SignMode b) { Note(name, a == b); }
  void operator()(const char* name, const Vector& a, const Vector& b) {
    Note(name, a.size() == b.size() && (a.array() == b.array()).all());
  }
  void Geometry(const ArmGeometry& a, const ArmGeometry& b) {
    (*this)("m1", a.m1, b.m1);
    (*this)("m2", a.m2, b.m2);
    (*this)("l1", a.l1, b.l1);
    (*this)("l2", a.l2, b.l2);
    (*this)("g0", a.g0, b.g0);
  }
  const std::vector<std::string>& names() const { return names_; }

 private:
  void Note(const char* name, bool same) {
    if (!same) names_.push_back(name);
  }
  std::vector<std::string> names_;
};

// Each lists every field of its struct, in declaration order (the order of
// the registered parameters).
std::vector<std::string> Diff(const FlexibleJointArmParams& a, const FlexibleJointArmParams& b) {
  FieldDiff d;
  d.Geometry(a.geometry, b.geometry);
  d("Hm", a.Hm, b.Hm);
  d("Kj", a.Kj, b.Kj);
  d("q0", a.q0, b.q0);
  d("qd0", a.qd0, b.qd0);
  d("theta0", a.theta0, b.theta0);
  d("thetad0", a.thetad0, b.thetad0);
  return d.names();
}

std::vector<std::string> Diff(const ContactForceSensorParams& a, const ContactForceSensorParams& b) {
  FieldDiff d;
  d("y_s", a.y_s, b.y_s);
  d("K_s", a.K_s, b.K_s);
  return d.names();
}

std::vector<std::string> Diff(const StribeckFrictionParams& a, const StribeckFrictionParams& b) {
  FieldDiff d;
  d("mu_s", a.mu_s, b.mu_s);
  d("mu_c", a.mu_c, b.mu_c);
  d("rho", a.rho, b.rho);
  d("k", a.k, b.k);
  d("sign_mode", a.sign_mode, b.sign_mode);
  d("eps_v", a.eps_v, b.eps_v);
  return d.names();
}

std::vector<std::string> Diff(const HybridReferenceParams& a, const HybridReferenceParams& b) {
  FieldDiff d;
  d("x0", a.x0, b.x0);
  d("A_x", a.A_x, b.A_x);
  d("T_x", a.T_x, b.T_x);
  d("a_f", a.a_f, b.a_f);
  d("T_f", a.T_f, b.T_f);
  d("t1", a.t1, b.t1);
  d("t2", a.t2, b.t2);
  d("y_s", a.y_s, b.y_s);
  d("K_s", a.K_s, b.K_s);
  d("force_repeats", a.force_repeats, b.force_repeats);
  return d.names();
}

std::vector<std::string> Diff(const RigidSubsystemControllerParams& a,
                              const RigidSubsystemControllerParams& b) {
  FieldDiff d;
  d.Geometry(a.geometry, b.geometry);
  d("sigma", a.sigma, b.sigma);
  d("k_s", a.k_s, b.k_s);
  d("lambda_r", a.lambda_r, b.lambda_r);
  d("r", a.r, b.r);
  d("gamma_r", a.gamma_r, b.gamma_r);
  d("p_hat0_scale", a.p_hat0_scale, b.p_hat0_scale);
  d("p_hat0", a.p_hat0, b.p_hat0);
  return d.names();
}

std::vector<std::string> Diff(const DerivativeFilterParams& a, const DerivativeFilterParams& b) {
  FieldDiff d;
  d("size", a.size, b.size);
  d("omega_f", a.omega_f, b.omega_f);
  return d.names();
}

std::vector<std::string> Diff(const JointTorqueControllerParams& a, const JointTorqueControllerParams& b) {
  FieldDiff d;
  d("h_m_hat", a.h_m_hat, b.h_m_hat);
  d("a_hat", a.a_hat, b.a_hat);
  d("d_h", a.d_h, b.d_h);
  d("d_a", a.d_a, b.d_a);
  d("p_j", a.p_j, b.p_j);
  d("lambda_j", a.lambda_j, b.lambda_j);
  d("n_j", a.n_j, b.n_j);
  d("t_m", a.t_m, b.t_m);
  d("phi_j", a.phi_j, b.phi_j);
  return d.names();
}

std::vector<std::string> Diff(const SlidingObserverParams& a, const SlidingObserverParams& b) {
  FieldDiff d;
  d("gamma_1", a.gamma_1, b.gamma_1);
  d("lambda_0", a.lambda_0, b.lambda_0);
  d("delta_gain", a.delta_gain, b.delta_gain);
  d("k1", a.k1, b.k1);
  d("k2", a.k2, b.k2);
  d("delta", a.delta, b.delta);
  d("phi", a.phi, b.phi);
  d("eps_o", a.eps_o, b.eps_o);
  d("c_u", a.c_u, b.c_u);
  d("h_m_hat", a.h_m_hat, b.h_m_hat);
  d("a_hat", a.a_hat, b.a_hat);
  d("d_h", a.d_h, b.d_h);
  d("d_a", a.d_a, b.d_a);
  return d.names();
}

std::vector<std::string> Diff(const FrictionMracParams& a, const FrictionMracParams& b) {
  FieldDiff d;
  d("rho_f", a.rho_f, b.rho_f);
  d("eta", a.eta, b.eta);
  d("f_min", a.f_min, b.f_min);
  d("v_min", a.v_min, b.v_min);
  d("mu_hat0", a.mu_hat0, b.mu_hat0);
  d("lambda_hat0", a.lambda_hat0, b.lambda_hat0);
  d("rho_hat0", a.rho_hat0, b.rho_hat0);
  d("k_hat0", a.k_hat0, b.k_hat0);
  d("sign_mode", a.sign_mode, b.sign_mode);
  d("eps_v", a.eps_v, b.eps_v);
  d("locate_guard_switches", a.locate_guard_switches, b.locate_guard_switches);
  return d.names();
}

// ---- one case per type ------------------------------------------------------------

// An error case: parameters and a substring of the message.
struct BadCase {
  ParameterMap numbers;
  StringParameterMap strings;
  std::string message;
};

template <class B>
struct TypeCase {
  using Block = B;
  using Params = std::decay_t<decltype(std::declval<const Block&>().params())>;
  std::string type;
  std::vector<std::string> keys;  // every field, in declaration order
  // Every parameter set to a valid value other than its default, and what it gives.
  ParameterMap numbers;
  StringParameterMap strings;
  Params expected;
  // Nonzero inputs (by port name), state and time for comparing the numbers.
  std::map<std::string, Vector> inputs;
  Vector state;
  double time{0.0};
  BadCase wrong_length;  // a vector (or scalar) of the wrong length; message after "MakeBlock(...): "
  BadCase out_of_range;  // rejected by Params::Validate
};

TypeCase<FlexibleJointArm> ArmCase() {
  TypeCase<FlexibleJointArm> c;
  c.type = "flexible_joint_arm";
  c.keys = {"m1", "m2", "l1", "l2", "g0", "Hm", "Kj", "q0", "qd0", "theta0", "thetad0"};
  c.numbers = {{"m1", {20.0}},       {"m2", {12.0}},      {"l1", {0.5}},        {"l2", {0.3}},
               {"g0", {9.7}},        {"Hm", {1.5, 2.5}},  {"Kj", {150, 250}},   {"q0", {0.3, 0.9}},
               {"qd0", {0.1, -0.2}}, {"theta0", {0.35, 0.95}}, {"thetad0", {0.05, -0.1}}};
  auto& p = c.expected;
  p.geometry = {20.0, 12.0, 0.5, 0.3, 9.7};
  p.Hm = Vec2(1.5, 2.5);
  p.Kj = Vec2(150, 250);
  p.q0 = Vec2(0.3, 0.9);
  p.qd0 = Vec2(0.1, -0.2);
  p.theta0 = Vec2(0.35, 0.95);
  p.thetad0 = Vec2(0.05, -0.1);
  c.inputs = {{"u", Vec({3.0, -1.0})}, {"F_s", Vec({0.5, -2.0})}};
  c.state = Vec({0.25, 0.8, 0.3, -0.4, 0.3, 0.85, 0.2, -0.1});
  c.wrong_length = {{{"Hm", {1, 2, 3}}}, {}, "parameter 'Hm' has 3 numbers; expected 1 or 2"};
  c.out_of_range = {{{"Kj", {100, -100}}}, {}, "FlexibleJointArm 'bad': parameter 'Kj'"};
  return c;
}

TypeCase<ContactForceSensor> ContactCase() {
  TypeCase<ContactForceSensor> c;
  c.type = "contact_force_sensor";
  c.keys = {"y_s", "K_s"};
  c.numbers = {{"y_s", {-0.3}}, {"K_s", {250.0}}};
  c.expected.y_s = -0.3;
  c.expected.K_s = 250.0;
  c.inputs = {{"x", Vec({0.4, -0.42})}};  // in contact
  c.wrong_length = {{{"K_s", {1, 2}}}, {}, "parameter 'K_s' has 2 numbers; expected exactly one"};
  c.out_of_range = {{{"K_s", {-1}}}, {}, "ContactForceSensor 'bad': parameter 'K_s' is -1"};
  return c;
}

TypeCase<StribeckFriction> FrictionCase() {
  TypeCase<StribeckFriction> c;
  c.type = "stribeck_friction";
  c.keys = {"mu_s", "mu_c", "rho", "k", "sign_mode", "eps_v"};
  c.numbers = {{"mu_s", {0.3}}, {"mu_c", {0.1}}, {"rho", {2.0}}, {"k", {20.0}}, {"eps_v", {2e-3}}};
  c.strings = {{"sign_mode", "exact"}};
  auto& p = c.expected;
  p.mu_s = 0.3;
  p.mu_c = 0.1;
  p.rho = 2.0;
  p.k = 20.0;
  p.sign_mode = SignMode::kExact;
  p.eps_v = 2e-3;
  c.inputs = {{"xd", Vec({-0.02, 0.01})}, {"F_n", Vec({0.0, -1.5})}};
  c.wrong_length = {{{"mu_s", {0.3, 0.3}}}, {}, "parameter 'mu_s' has 2 numbers; expected exactly one"};
  c.out_of_range = {{{"k", {-1}}}, {}, "StribeckFriction 'bad': parameter 'k' is -1"};
  return c;
}

TypeCase<HybridReference> ReferenceCase() {
  TypeCase<HybridReference> c;
  c.type = "hybrid_reference";
  c.keys = {"x0", "A_x", "T_x", "a_f", "T_f", "t1", "t2", "y_s", "K_s", "force_repeats"};
  c.numbers = {{"x0", {0.35}}, {"A_x", {0.08}}, {"T_x", {2.0}},   {"a_f", {-3.0}}, {"T_f", {8.0}},
               {"t1", {2.0}},  {"t2", {6.0}},   {"y_s", {-0.35}}, {"K_s", {120.0}}, {"force_repeats", {3}}};
  auto& p = c.expected;
  p.x0 = 0.35;
  p.A_x = 0.08;
  p.T_x = 2.0;
  p.a_f = -3.0;
  p.T_f = 8.0;
  p.t1 = 2.0;
  p.t2 = 6.0;
  p.y_s = -0.35;
  p.K_s = 120.0;
  p.force_repeats = 3;
  c.time = 9.3;  // on the rising sine of the second force profile
  c.wrong_length = {{{"T_x", {}}}, {}, "parameter 'T_x' has 0 numbers; expected exactly one"};
  c.out_of_range = {{{"K_s", {-1}}}, {}, "HybridReference 'bad': parameter 'K_s' is -1"};
  return c;
}

TypeCase<RigidSubsystemController> RigidControllerCase() {
  TypeCase<RigidSubsystemController> c;
  c.type = "rigid_subsystem_controller";
  c.keys = {"m1", "m2", "l1", "l2", "g0", "sigma", "k_s", "lambda_r", "r", "gamma_r", "p_hat0_scale", "p_hat0"};
  c.numbers = {{"m1", {24.0}},
               {"m2", {13.0}},
               {"l1", {0.45}},
               {"l2", {0.36}},
               {"g0", {9.8}},
               {"sigma", {0, 1}},
               {"k_s", {80.0}},
               {"lambda_r", {200, 300}},
               {"r", {40, 60}},
               {"gamma_r", {0.2, 0.3, 0.4, 0.5, 0.6}},
               {"p_hat0_scale", {0.9}},
               {"p_hat0", {7.0, 2.0, 2.5, 150.0, 50.0}}};
  auto& p = c.expected;
  p.geometry = {24.0, 13.0, 0.45, 0.36, 9.8};
  p.sigma = Vec2(0, 1);
  p.k_s = 80.0;
  p.lambda_r = Vec2(200, 300);
  p.r = Vec2(40, 60);
  p.gamma_r << 0.2, 0.3, 0.4, 0.5, 0.6;
  p.p_hat0_scale = 0.9;
  p.p_hat0 = Vec({7.0, 2.0, 2.5, 150.0, 50.0});
  c.inputs = {{"q", Vec({0.3, 0.9})},         {"qd", Vec({0.1, -0.2})},   {"x_d", Vec({0.41, -0.39})},
              {"xd_d", Vec({0.02, -0.01})},   {"xdd_d", Vec({0.3, 0.1})}, {"F_n", Vec({0.0, -1.8})},
              {"Ft_hat", Vec({-0.25, 0.0})}};
  c.state = Vec({6.5, 2.2, 2.4, 140.0, 55.0});
  c.wrong_length = {{{"gamma_r", {0.1, 0.2}}}, {}, "parameter 'gamma_r' has 2 numbers; expected 1 or 5"};
  c.out_of_range = {{{"k_s", {-100}}}, {}, "RigidSubsystemController 'bad': parameter 'k_s'"};
  return c;
}

TypeCase<DerivativeFilter> FilterCase() {
  TypeCase<DerivativeFilter> c;
  c.type = "derivative_filter";
  c.keys = {"size", "omega_f"};
  c.numbers = {{"size", {3}}, {"omega_f", {500.0}}};
  c.expected.size = 3;
  c.expected.omega_f = 500.0;
  c.inputs = {{"u", Vec({1.0, -2.0, 0.5})}};
  c.state = Vec({0.9, -1.8, 0.4, 3.0, -2.0, 1.0});
  c.wrong_length = {{{"omega_f", {500, 600}}}, {}, "parameter 'omega_f' has 2 numbers; expected exactly one"};
  c.out_of_range = {{{"omega_f", {-1}}}, {}, "DerivativeFilter 'bad': parameter 'omega_f' is -1"};
  return c;
}

TypeCase<JointTorqueController> TorqueControllerCase() {
  TypeCase<JointTorqueController> c;
  c.type = "joint_torque_controller";
  c.keys = {"h_m_hat", "a_hat", "d_h", "d_a", "p_j", "lambda_j", "n_j", "t_m", "phi_j"};
  c.numbers = {{"h_m_hat", {1.1, 1.3}}, {"a_hat", {0.011, 0.013}}, {"d_h", {0.2, 0.25}},
               {"d_a", {2e-3, 2.5e-3}}, {"p_j", {240, 260}},       {"lambda_j", {190, 210}},
               {"n_j", {180, 220}},     {"t_m", {9, 11}},          {"phi_j", {0.5}}};
  auto& p = c.expected;
  p.h_m_hat = Vec2(1.1, 1.3);
  p.a_hat = Vec2(0.011, 0.013);
  p.d_h = Vec2(0.2, 0.25);
  p.d_a = Vec2(2e-3, 2.5e-3);
  p.p_j = Vec2(240, 260);
  p.lambda_j = Vec2(190, 210);
  p.n_j = Vec2(180, 220);
  p.t_m = Vec2(9, 11);
  p.phi_j = 0.5;
  c.inputs = {{"tau_j", Vec({30.0, -8.0})},    {"tau_j_dot", Vec({1.5, 0.7})},  {"tau_md", Vec({30.2, -8.1})},
              {"tau_md_dot", Vec({1.2, 0.9})}, {"tau_md_ddot", Vec({5.0, -3.0})}, {"qdd", Vec({0.8, -0.6})}};
  c.wrong_length = {{{"p_j", {}}}, {}, "parameter 'p_j' is empty"};
  c.out_of_range = {{{"lambda_j", {-200}}}, {}, "JointTorqueController 'bad': parameter 'lambda_j'"};
  return c;
}

TypeCase<SlidingObserver> ObserverCase() {
  TypeCase<SlidingObserver> c;
  c.type = "sliding_observer";
  c.keys = {"gamma_1", "lambda_0", "delta_gain", "k1", "k2", "delta", "phi",
            "eps_o",   "c_u",      "h_m_hat",    "a_hat", "d_h", "d_a"};
  c.numbers = {{"gamma_1", {18, 22}},   {"lambda_0", {35, 45}},      {"delta_gain", {200, 220}},
               {"k1", {1.5}},           {"k2", {90.0}},              {"delta", {0.2}},
               {"phi", {1.5}},          {"eps_o", {2e-3}},           {"c_u", {50.0}},
               {"h_m_hat", {1.1, 1.3}}, {"a_hat", {0.011, 0.013}},   {"d_h", {0.2, 0.25}},
               {"d_a", {2e-3, 2.5e-3}}};
  auto& p = c.expected;
  p.gamma_1 = Vec2(18, 22);
  p.lambda_0 = Vec2(35, 45);
  p.delta_gain = Vec2(200, 220);
  p.k1 = 1.5;
  p.k2 = 90.0;
  p.delta = 0.2;
  p.phi = 1.5;
  p.eps_o = 2e-3;
  p.c_u = 50.0;
  p.h_m_hat = Vec2(1.1, 1.3);
  p.a_hat = Vec2(0.011, 0.013);
  p.d_h = Vec2(0.2, 0.25);
  p.d_a = Vec2(2e-3, 2.5e-3);
  c.inputs = {{"tau_j", Vec({30.0, -8.0})}, {"u", Vec({95.0, -20.0})}, {"qdd", Vec({1.5, -0.5})}};
  c.state = Vec({30.001, -8.01, 1.0, -0.5});  // x1 error: one entry inside the boundary layer, one saturated
  c.time = 0.7;
  c.wrong_length = {{{"a_hat", {0.01, 0.01, 0.01}}}, {}, "parameter 'a_hat' has 3 numbers; expected 1 or 2"};
  c.out_of_range = {{{"c_u", {-1}}}, {}, "SlidingObserver 'bad': parameter 'c_u' is -1"};
  return c;
}

TypeCase<FrictionMRAC> MracCase() {
  TypeCase<FrictionMRAC> c;
  c.type = "friction_mrac";
  c.keys = {"rho_f",  "eta",    "f_min",     "v_min", "mu_hat0",
            "lambda_hat0", "rho_hat0", "k_hat0", "sign_mode", "eps_v", "locate_guard_switches"};
  c.numbers = {{"rho_f", {40.0}},      {"eta", {80.0}},     {"f_min", {0.1}},  {"v_min", {0.01}},
               {"mu_hat0", {0.12}},    {"lambda_hat0", {1.2}}, {"rho_hat0", {0.6}}, {"k_hat0", {6.0}},
               {"eps_v", {2e-3}},      {"locate_guard_switches", {0}}};
  c.strings = {{"sign_mode", "exact"}};
  auto& p = c.expected;
  p.rho_f = 40.0;
  p.eta = 80.0;
  p.f_min = 0.1;
  p.v_min = 0.01;
  p.mu_hat0 = 0.12;
  p.lambda_hat0 = 1.2;
  p.rho_hat0 = 0.6;
  p.k_hat0 = 6.0;
  p.sign_mode = SignMode::kExact;
  p.eps_v = 2e-3;
  p.locate_guard_switches = false;
  // Adapting: load 1.5 N > f_min, speed 0.2 m/s > v_min.
  c.inputs = {{"xd", Vec({0.2, 0.05})}, {"xdd", Vec({0.5, -0.3})}, {"F_s", Vec({0.3, -1.5})},
              {"s_r_prime", Vec({0.01, -0.02})}};
  c.state = Vec({0.18, 1.1, 0.7, 5.5});
  c.wrong_length = {{{"eta", {1, 2, 3}}}, {}, "parameter 'eta' has 3 numbers; expected exactly one"};
  c.out_of_range = {{{"rho_f", {-1}}}, {}, "FrictionMRAC 'bad': parameter 'rho_f' is -1"};
  return c;
}

template <class F>
void ForEachType(F f) {
  f(ArmCase());
  f(ContactCase());
  f(FrictionCase());
  f(ReferenceCase());
  f(RigidControllerCase());
  f(FilterCase());
  f(TorqueControllerCase());
  f(ObserverCase());
  f(MracCase());
}

// ---- helpers ------------------------------------------------------------------------

// The block made by name, checked to be a `Block`.
template <class Block>
std::unique_ptr<Block> MakeAs(const std::string& type, const std::string& name, const ParameterMap& numbers,
                              const StringParameterMap& strings = {}) {
  std::unique_ptr<System> made = MakeBlock(type, name, numbers, strings);
  auto* block = dynamic_cast<Block*>(made.get());
  if (block == nullptr) throw Error("MakeBlock('" + type + "') did not make the expected class");
  made.release();
  return std::unique_ptr<Block>(block);
}

std::vector<int> Ints(const std::vector<InputPortIndex>& v) { return {v.begin(), v.end()}; }

void ExpectSameShape(const System& a, const System& b) {
  ASSERT_EQ(a.num_input_ports(), b.num_input_ports());
  for (int i = 0; i < a.num_input_ports(); ++i) {
    EXPECT_EQ(a.get_input_port(InputPortIndex(i)).name(), b.get_input_port(InputPortIndex(i)).name());
    EXPECT_EQ(a.get_input_port(InputPortIndex(i)).size(), b.get_input_port(InputPortIndex(i)).size());
  }
  ASSERT_EQ(a.num_output_ports(), b.num_output_ports());
  for (int i = 0; i < a.num_output_ports(); ++i) {
    const OutputPort& pa = a.get_output_port(OutputPortIndex(i));
    const OutputPort& pb = b.get_output_port(OutputPortIndex(i));
    EXPECT_EQ(pa.name(), pb.name());
    EXPECT_EQ(pa.size(), pb.size()) << pa.name();
    EXPECT_EQ(Ints(pa.feedthrough()), Ints(pb.feedthrough())) << pa.name();
  }
  EXPECT_EQ(a.num_continuous_states(), b.num_continuous_states());
  EXPECT_EQ(a.num_discrete_states(), b.num_discrete_states());
}

bool SameShape(const System& a, const System& b) {
  if (a.num_input_ports() != b.num_input_ports() || a.num_output_ports() != b.num_output_ports() ||
      a.num_continuous_states() != b.num_continuous_states()) {
    return false;
  }
  for (int i = 0; i < a.num_input_ports(); ++i) {
    if (a.get_input_port(InputPortIndex(i)).size() != b.get_input_port(InputPortIndex(i)).size()) return false;
  }
  return true;
}

std::string Text(const Vector& v) {
  std::ostringstream os;
  os.precision(17);
  os << v.transpose();
  return "[" + os.str() + "]";
}

::testing::AssertionResult BitsEqual(const Vector& a, const Vector& b) {
  if (a.size() != b.size()) {
    return ::testing::AssertionFailure() << "sizes " << a.size() << " and " << b.size();
  }
  if (a.size() > 0 && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) != 0) {
    return ::testing::AssertionFailure() << Text(a) << " vs " << Text(b);
  }
  return ::testing::AssertionSuccess();
}

// Every output port's value, then the time derivatives, in one vector, on a
// context with the case's inputs, state and time.
template <class Block>
Vector Numbers(const System& block, const TypeCase<Block>& c) {
  auto ctx = block.CreateDefaultContext();
  ctx->SetTime(c.time);
  for (int i = 0; i < block.num_input_ports(); ++i) {
    const std::string& port = block.get_input_port(InputPortIndex(i)).name();
    if (!c.inputs.count(port)) throw Error(c.type + ": the test case has no value for input '" + port + "'");
    ctx->FixInputPortValue(port, c.inputs.at(port));
  }
  if (block.num_continuous_states() > 0) ctx->get_mutable_continuous_state() = c.state;
  std::vector<double> all;
  for (int i = 0; i < block.num_output_ports(); ++i) {
    const Vector y = block.get_output_port(OutputPortIndex(i)).Eval(*ctx);
    all.insert(all.end(), y.data(), y.data() + y.size());
  }
  Vector xdot = Vector::Zero(block.num_continuous_states());
  if (xdot.size() > 0) block.CalcTimeDerivatives(*ctx, xdot);
  all.insert(all.end(), xdot.data(), xdot.data() + xdot.size());
  return Eigen::Map<const Vector>(all.data(), static_cast<Eigen::Index>(all.size()));
}

std::vector<std::string> DeclaredKeys(const std::string& type) {
  std::vector<std::string> keys;
  for (const BlockParameterSpec& p : DefaultBlockRegistry().Get(type).parameters) keys.push_back(p.key);
  return keys;
}

template <class Block>
std::vector<std::string> GivenKeys(const TypeCase<Block>& c) {
  std::vector<std::string> keys;
  for (const auto& entry : c.numbers) keys.push_back(entry.first);
  for (const auto& entry : c.strings) keys.push_back(entry.first);
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::vector<std::string> Sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

class RobotBlockTypes : public ::testing::Test {
 protected:
  void SetUp() override { RegisterRobotBlockTypes(); }
};

// ---- the tests --------------------------------------------------------------------

TEST_F(RobotBlockTypes, EveryFieldIsADeclaredOptionalParameter) {
  ForEachType([](const auto& c) {
    SCOPED_TRACE(c.type);
    EXPECT_EQ(DeclaredKeys(c.type), c.keys);
    for (const BlockParameterSpec& p : DefaultBlockRegistry().Get(c.type).parameters) {
      EXPECT_FALSE(p.required) << p.key;
      const bool is_string = p.key == "sign_mode";
      EXPECT_EQ(p.kind, is_string ? BlockParameterSpec::Kind::kString : BlockParameterSpec::Kind::kNumbers)
          << p.key;
      EXPECT_THAT(p.description, HasSubstr(p.key == "p_hat0" ? "(default: p_hat0_scale * p)" : "(default "))
          << p.key;
    }
    EXPECT_FALSE(DefaultBlockRegistry().Get(c.type).description.empty());
  });
  // Defaults in the descriptions come from the structs.
  const std::string arm = DefaultBlockRegistry().Describe("flexible_joint_arm");
  EXPECT_THAT(arm,
              HasSubstr("  m1 (numbers, optional): point mass at the end of link 1 [kg] (default 26.3)\n"));
  EXPECT_THAT(arm, HasSubstr("  Kj (numbers, optional): diagonal of the joint stiffness K_j [N m/rad] "
                             "(default [100, 100])\n"));
  EXPECT_THAT(DefaultBlockRegistry().Describe("sliding_observer"), HasSubstr("[N m] (default inf)"));
  EXPECT_THAT(DefaultBlockRegistry().Describe("stribeck_friction"),
              HasSubstr("  sign_mode (string, optional): sgn(nu): \"exact\""));
  EXPECT_THAT(DefaultBlockRegistry().Describe("friction_mrac"), HasSubstr("(default \"tanh\")"));
  EXPECT_THAT(DefaultBlockRegistry().Describe("friction_mrac"),
              HasSubstr("locate_guard_switches (numbers, optional): 1: the adaptation guards are witnesses "
                        "(0 or 1) (default 1)"));
}

// (a) No parameters: the defaults of the Params struct, and the ports and
// states of the block built by its constructor.
TEST_F(RobotBlockTypes, NoParametersGiveTheDefaults) {
  ForEachType([](const auto& c) {
    using Case = std::decay_t<decltype(c)>;
    SCOPED_TRACE(c.type);
    const auto made = MakeAs<typename Case::Block>(c.type, "b", {});
    EXPECT_EQ(made->name(), "b");
    EXPECT_THAT(Diff(made->params(), typename Case::Params{}), IsEmpty());
    const typename Case::Block direct(typename Case::Params{}, "b");
    ExpectSameShape(*made, direct);
    EXPECT_TRUE(BitsEqual(made->CreateDefaultContext()->continuous_state(),
                          direct.CreateDefaultContext()->continuous_state()));
  });
}

// (b) Every parameter set to a non-default value reaches its field.
TEST_F(RobotBlockTypes, EveryParameterReachesItsField) {
  ForEachType([](const auto& c) {
    using Case = std::decay_t<decltype(c)>;
    SCOPED_TRACE(c.type);
    // The case sets every declared parameter, each to a value other than its
    // default, so a parameter the factory ignored would show up below.
    EXPECT_EQ(GivenKeys(c), Sorted(c.keys));
    EXPECT_EQ(Diff(c.expected, typename Case::Params{}), c.keys);
    const auto made = MakeAs<typename Case::Block>(c.type, "b", c.numbers, c.strings);
    EXPECT_THAT(Diff(made->params(), c.expected), IsEmpty());
  });
}

// (c) By name and by constructor with the same Params: the same ports and
// bit-identical outputs and derivatives.
TEST_F(RobotBlockTypes, ByNameAndByConstructorComputeTheSameNumbers) {
  ForEachType([](const auto& c) {
    using Case = std::decay_t<decltype(c)>;
    SCOPED_TRACE(c.type);
    const auto made = MakeAs<typename Case::Block>(c.type, "b", c.numbers, c.strings);
    const typename Case::Block direct(c.expected, "b");
    ExpectSameShape(*made, direct);
    // The initial state comes from the parameters (q0, ..., p_hat0, mu_hat0, ...).
    EXPECT_TRUE(BitsEqual(made->CreateDefaultContext()->continuous_state(),
                          direct.CreateDefaultContext()->continuous_state()));
    const Vector by_name = Numbers(*made, c);
    EXPECT_TRUE(BitsEqual(by_name, Numbers(direct, c)));
    EXPECT_GT(by_name.size(), 0);
    EXPECT_TRUE(by_name.allFinite()) << Text(by_name);
    // The inputs exercise the parameters: the default block computes other numbers.
    const typename Case::Block defaults(typename Case::Params{}, "b");
    if (SameShape(defaults, direct)) {
      EXPECT_FALSE(BitsEqual(Numbers(defaults, c), by_name));
    } else {
      EXPECT_EQ(c.type, "derivative_filter");  // size 3 against the default 2
    }
  });
}

// (d) Unknown, wrongly typed and wrong-length parameters name the type, the
// block and the parameter.
TEST_F(RobotBlockTypes, BadParametersNameTypeBlockAndParameter) {
  ForEachType([](const auto& c) {
    SCOPED_TRACE(c.type);
    const std::string where = "MakeBlock('" + c.type + "', 'bad'): ";
    EXPECT_THAT(ErrorOf([&] { MakeBlock(c.type, "bad", {{"no_such", {1.0}}}); }),
                HasSubstr(where + "unknown parameter 'no_such'; valid parameters: '" + c.keys[0] + "'"));
    EXPECT_THAT(ErrorOf([&] { MakeBlock(c.type, "bad", {}, {{c.keys[0], "1"}}); }),
                HasSubstr(where + "parameter '" + c.keys[0] + "' must be a list of numbers"));
    EXPECT_THAT(ErrorOf([&] { MakeBlock(c.type, "bad", c.wrong_length.numbers, c.wrong_length.strings); }),
                HasSubstr(where + c.wrong_length.message));
  });
  // The kinds that only some types have.
  EXPECT_THAT(ErrorOf([] { MakeBlock("stribeck_friction", "f", {}, {{"sign_mode", "sgn"}}); }),
              HasSubstr("MakeBlock('stribeck_friction', 'f'): parameter 'sign_mode' is \"sgn\"; "
                        "valid values: 'exact', 'tanh'"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("friction_mrac", "m", {}, {{"sign_mode", "Exact"}}); }),
              HasSubstr("MakeBlock('friction_mrac', 'm'): parameter 'sign_mode' is \"Exact\"; "
                        "valid values: 'exact', 'tanh'"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("friction_mrac", "m", {{"sign_mode", {0}}}); }),
              HasSubstr("MakeBlock('friction_mrac', 'm'): parameter 'sign_mode' must be a string"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("friction_mrac", "m", {{"locate_guard_switches", {2}}}); }),
              HasSubstr("MakeBlock('friction_mrac', 'm'): parameter 'locate_guard_switches' is 2; "
                        "expected 0 or 1"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("derivative_filter", "d", {{"size", {2.5}}}); }),
              HasSubstr("MakeBlock('derivative_filter', 'd'): parameter 'size' is 2.5; expected an integer"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("hybrid_reference", "r", {{"force_repeats", {1, 2}}}); }),
              HasSubstr("MakeBlock('hybrid_reference', 'r'): parameter 'force_repeats' has 2 numbers; "
                        "expected exactly one"));
  // p_hat0 holds five different quantities: one number is not repeated.
  EXPECT_THAT(ErrorOf([] { MakeBlock("rigid_subsystem_controller", "c", {{"p_hat0", {1.0}}}); }),
              HasSubstr("MakeBlock('rigid_subsystem_controller', 'c'): parameter 'p_hat0' has 1 numbers; "
                        "expected 5"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("rigid_subsystem_controller", "c", {{"p_hat0", {1, 2, 3, 4, 5, 6}}}); }),
              HasSubstr("parameter 'p_hat0' has 6 numbers; expected 5"));
}

// (e) Range checks stay in Params::Validate, whose errors name the block.
TEST_F(RobotBlockTypes, ValidateErrorsNameTheBlock) {
  ForEachType([](const auto& c) {
    SCOPED_TRACE(c.type);
    EXPECT_THAT(ErrorOf([&] { MakeBlock(c.type, "bad", c.out_of_range.numbers, c.out_of_range.strings); }),
                HasSubstr(c.out_of_range.message));
  });
  EXPECT_THAT(ErrorOf([] { MakeBlock("flexible_joint_arm", "arm", {{"m2", {0.0}}}); }),
              HasSubstr("FlexibleJointArm 'arm': parameter 'm2' is 0; expected a finite value > 0"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("rigid_subsystem_controller", "c", {{"sigma", {0.5}}}); }),
              HasSubstr("RigidSubsystemController 'c': parameter 'sigma' is [0.5, 0.5]; expected every entry 0 or 1"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("hybrid_reference", "r", {{"T_f", {8.0}}}); }),
              HasSubstr("HybridReference 'r': parameter 't1' is 2.5; expected T_f/4 = 2"));
  EXPECT_THAT(ErrorOf([] { MakeBlock("friction_mrac", "m", {{"v_min", {2e-3}}}); }),
              HasSubstr("FrictionMRAC 'm': parameter 'v_min' is 0.002; expected >= 3 eps_v"));
  // ... which the exact sign does not need.
  EXPECT_EQ(ErrorOf([] { MakeBlock("friction_mrac", "m", {{"v_min", {2e-3}}}, {{"sign_mode", "exact"}}); }),
            "(no error)");
}

TEST_F(RobotBlockTypes, OneNumberFillsAVector) {
  const auto arm = MakeAs<FlexibleJointArm>("flexible_joint_arm", "arm", {{"Kj", {150.0}}, {"q0", {0.2}}});
  EXPECT_EQ(arm->params().Kj, Vec2(150.0, 150.0));
  EXPECT_EQ(arm->params().q0, Vec2(0.2, 0.2));
  const auto ctrl = MakeAs<RigidSubsystemController>("rigid_subsystem_controller", "c", {{"gamma_r", {0.0}}});
  EXPECT_EQ(ctrl->params().gamma_r, Vec5::Zero());
}

TEST_F(RobotBlockTypes, RigidControllerInitialEstimate) {
  // Without p_hat0: p_hat(0) = p_hat0_scale * p of the controller's geometry.
  const auto scaled = MakeAs<RigidSubsystemController>("rigid_subsystem_controller", "c",
                                                       {{"p_hat0_scale", {0.5}}, {"m2", {10.0}}});
  EXPECT_EQ(scaled->params().p_hat0.size(), 0);
  ArmGeometry g;
  g.m2 = 10.0;
  EXPECT_EQ(scaled->true_parameters(), LinkParameters(g));
  EXPECT_EQ(scaled->initial_estimate(), Vec5(0.5 * LinkParameters(g)));
  EXPECT_EQ(Vector(scaled->CreateDefaultContext()->continuous_state()), Vector(0.5 * LinkParameters(g)));
  // With it: p_hat0 as given.
  const auto explicit_p = MakeAs<RigidSubsystemController>("rigid_subsystem_controller", "c",
                                                           {{"p_hat0", {7.0, 2.0, 2.5, 150.0, 50.0}}});
  EXPECT_EQ(Vector(explicit_p->initial_estimate()), Vec({7.0, 2.0, 2.5, 150.0, 50.0}));
}

TEST_F(RobotBlockTypes, SignModesAndInfiniteCap) {
  auto friction_with = [](const std::string& mode) {
    return MakeAs<StribeckFriction>("stribeck_friction", "f", {}, {{"sign_mode", mode}})->params().sign_mode;
  };
  EXPECT_EQ(friction_with("exact"), SignMode::kExact);
  EXPECT_EQ(friction_with("tanh"), SignMode::kTanh);
  EXPECT_EQ(MakeAs<FrictionMRAC>("friction_mrac", "m", {}, {{"sign_mode", "exact"}})->params().sign_mode,
            SignMode::kExact);
  // c_u = inf (no cap) is a valid value, not rejected as non-finite; a finite cap is read too.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(MakeAs<SlidingObserver>("sliding_observer", "o", {{"c_u", {10.0}}})->params().c_u, 10.0);
  EXPECT_EQ(MakeAs<SlidingObserver>("sliding_observer", "o", {{"c_u", {inf}}})->params().c_u, inf);
}

// Describe lists the ports of the default-built block: the arm's x does not
// read F_s although xdd does.
TEST_F(RobotBlockTypes, DescribeListsThePorts) {
  EXPECT_THAT(DefaultBlockRegistry().Describe("flexible_joint_arm"),
              HasSubstr("  ports, as built with the defaults:\n"
                        "    input u (size 2)\n"
                        "    input F_s (size 2)\n"
                        "    output q (size 2) reads no input\n"
                        "    output qd (size 2) reads no input\n"
                        "    output qdd (size 2) reads F_s\n"
                        "    output theta (size 2) reads no input\n"
                        "    output thetad (size 2) reads no input\n"
                        "    output tau_j (size 2) reads no input\n"
                        "    output x (size 2) reads no input\n"
                        "    output xd (size 2) reads no input\n"
                        "    output xdd (size 2) reads F_s\n"));
  EXPECT_THAT(DefaultBlockRegistry().Describe("contact_force_sensor"),
              HasSubstr("  ports, as built with the defaults:\n"
                        "    input x (size 2)\n"
                        "    output F_n (size 2) reads x\n"
                        "    output contact (size 1) reads x\n"));
  ForEachType([](const auto& c) {
    EXPECT_THAT(DefaultBlockRegistry().Describe(c.type), HasSubstr("  ports, as built with the defaults:\n"))
        << c.type;
  });
}

// (f) Registering twice is fine; types already present are left alone.
TEST(RobotBlockTypesRegistration, IsIdempotent) {
  const std::vector<std::string> robot_types = {
      "contact_force_sensor", "derivative_filter",  "flexible_joint_arm",         "friction_mrac",
      "hybrid_reference",     "joint_torque_controller", "rigid_subsystem_controller", "sliding_observer",
      "stribeck_friction"};
  BlockRegistry registry;
  RegisterRobotBlockTypes(registry);
  EXPECT_EQ(registry.type_names(), robot_types);
  EXPECT_EQ(ErrorOf([&] { RegisterRobotBlockTypes(registry); }), "(no error)");
  EXPECT_EQ(registry.type_names(), robot_types);
  EXPECT_EQ(registry.Make("derivative_filter", "d", {{"size", {4}}})->num_continuous_states(), 8);

  BlockRegistry custom;
  auto five_wide = [](const BlockArguments& a) -> std::unique_ptr<System> {
    return std::make_unique<DerivativeFilter>(DerivativeFilterParams{5, 10.0}, a.name());
  };
  custom.Register("derivative_filter", {"my own filter", {}, five_wide});
  RegisterRobotBlockTypes(custom);
  EXPECT_EQ(custom.type_names(), robot_types);
  EXPECT_EQ(custom.Get("derivative_filter").description, "my own filter");
  EXPECT_EQ(custom.Make("derivative_filter", "d", {})->num_continuous_states(), 10);

  // The default registry keeps its primitives.
  RegisterRobotBlockTypes();
  RegisterRobotBlockTypes();
  for (const std::string& type : robot_types) EXPECT_TRUE(DefaultBlockRegistry().Has(type)) << type;
  EXPECT_TRUE(DefaultBlockRegistry().Has("gain"));
}

}  // namespace
}  // namespace blockwork::robot
