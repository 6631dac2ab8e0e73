// Robot block types for the block registry. See robot_block_types.h.
#include <blockwork/blocks/robot/robot_block_types.h>

#include <blockwork/blocks/block_checks.h>

#include <blockwork/blocks/robot/contact_force_sensor.h>
#include <blockwork/blocks/robot/derivative_filter.h>
#include <blockwork/blocks/robot/flexible_joint_arm.h>
#include <blockwork/blocks/robot/friction_mrac.h>
#include <blockwork/blocks/robot/hybrid_reference.h>
#include <blockwork/blocks/robot/joint_torque_controller.h>
#include <blockwork/blocks/robot/rigid_subsystem_controller.h>
#include <blockwork/blocks/robot/sliding_observer.h>
#include <blockwork/blocks/robot/stribeck_friction.h>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace blockwork::robot {

namespace {

using Kind = BlockParameterSpec::Kind;

// ---- one field of a Params struct: its kind, its default as text, how to read
// it from the parameters and how to write it into a recipe (which reads back
// to the same value)

Kind KindOf(double) { return Kind::kNumbers; }
Kind KindOf(int) { return Kind::kNumbers; }
Kind KindOf(bool) { return Kind::kNumbers; }
Kind KindOf(const Vec2&) { return Kind::kNumbers; }
Kind KindOf(const Vec5&) { return Kind::kNumbers; }
Kind KindOf(SignMode) { return Kind::kString; }

std::string Text(double x) { return block_checks::FormatDouble(x); }
std::string Text(int x) { return std::to_string(x); }
std::string Text(bool x) { return x ? "1" : "0"; }
template <int N>
std::string Text(const Eigen::Matrix<double, N, 1>& v) {
  std::string out = "[";
  for (int i = 0; i < N; ++i) out += (i ? ", " : "") + Text(v[i]);
  return out + "]";
}
// The registry's name of a sign mode, as Read accepts it.
const char* Name(SignMode m) { return m == SignMode::kExact ? "exact" : "tanh"; }
std::string Text(SignMode m) { return std::string("\"") + Name(m) + "\""; }

// An absent key keeps the struct's default.
void Read(const BlockArguments& a, const std::string& key, double& x) { x = a.scalar(key, x); }
void Read(const BlockArguments& a, const std::string& key, int& x) { x = a.integer(key, x); }
void Read(const BlockArguments& a, const std::string& key, bool& x) { x = a.flag(key, x); }
void Read(const BlockArguments& a, const std::string& key, Vec2& v) {
  if (a.has(key)) v = a.vector(key, 2);
}
void Read(const BlockArguments& a, const std::string& key, Vec5& v) {
  if (a.has(key)) v = a.vector(key, 5);
}
void Read(const BlockArguments& a, const std::string& key, SignMode& m) {
  if (!a.has(key)) return;
  const std::string& s = a.string(key);
  if (s == Name(SignMode::kExact)) {
    m = SignMode::kExact;
  } else if (s == Name(SignMode::kTanh)) {
    m = SignMode::kTanh;
  } else {
    a.Fail(key, "is \"" + s + "\"; valid values: " + QuoteList({Name(SignMode::kExact), Name(SignMode::kTanh)}));
  }
}

// Every number exactly: Read gives back the same bits.
void Write(BlockRecipe& r, const std::string& key, double x) { r.numbers[key] = {x}; }
void Write(BlockRecipe& r, const std::string& key, int x) { r.numbers[key] = {static_cast<double>(x)}; }
void Write(BlockRecipe& r, const std::string& key, bool x) { r.numbers[key] = {x ? 1.0 : 0.0}; }
template <int N>
void Write(BlockRecipe& r, const std::string& key, const Eigen::Matrix<double, N, 1>& v) {
  r.numbers[key] = VectorParameter(v);
}
void Write(BlockRecipe& r, const std::string& key, SignMode m) { r.strings[key] = Name(m); }

// The parameters of one Params struct P, each bound to its field, so the
// declared list, the defaults shown by Describe, what the factory reads and
// what the saver writes cannot drift apart.
template <class P>
class ParamsTable {
 public:
  using Reader = std::function<void(const BlockArguments&, P&)>;
  /// Writes a parameter from a block's params() so that its Reader gives it back.
  using Writer = std::function<void(const P&, BlockRecipe&)>;

  /// A field of P; the description gets " (default <value>)" appended.
  template <class T>
  ParamsTable& Add(const std::string& key, const std::string& description, T P::*field) {
    // Generic: reads a P& (the factory), writes from a const P& (the saver).
    return Bind(key, description, [field](auto& p) -> auto& { return p.*field; });
  }
  /// A field of P's ArmGeometry member.
  template <class T>
  ParamsTable& Add(const std::string& key, const std::string& description, ArmGeometry P::*geometry,
                   T ArmGeometry::*field) {
    return Bind(key, description, [geometry, field](auto& p) -> auto& { return (p.*geometry).*field; });
  }
  /// A parameter with its own reader, writer and description (no default appended).
  ParamsTable& AddCustom(BlockParameterSpec spec, Reader read, Writer write) {
    specs_.push_back(std::move(spec));
    readers_.push_back(std::move(read));
    writers_.push_back(std::move(write));
    return *this;
  }

  /// The type: P from its defaults and the given parameters, then Block(P,
  /// name); saved by every writer from the block's params().
  template <class Block>
  BlockType Type(std::string description) const {
    const std::vector<Reader> readers = readers_;
    const std::vector<Writer> writers = writers_;
    BlockType type = {std::move(description), specs_, [readers](const BlockArguments& a) -> std::unique_ptr<System> {
                        P p;
                        for (const Reader& read : readers) read(a, p);
                        return std::make_unique<Block>(std::move(p), a.name());
                      }};
    return BlockType::SavedAs<Block>(std::move(type), [writers](const Block& block, BlockRecipe& r) {
      for (const Writer& write : writers) write(block.params(), r);
    });
  }

 private:
  template <class Get>
  ParamsTable& Bind(const std::string& key, const std::string& description, Get get) {
    P defaults;
    const auto& value = get(defaults);
    specs_.push_back({key, KindOf(value), false, description + " (default " + Text(value) + ")"});
    readers_.push_back([key, get](const BlockArguments& a, P& p) { Read(a, key, get(p)); });
    writers_.push_back([key, get](const P& p, BlockRecipe& r) { Write(r, key, get(p)); });
    return *this;
  }

  std::vector<BlockParameterSpec> specs_;
  std::vector<Reader> readers_;
  std::vector<Writer> writers_;
};

// m1, m2, l1, l2, g0 of an ArmGeometry member; `whose` says which model it is.
template <class P>
void AddGeometry(ParamsTable<P>& t, ArmGeometry P::*geometry, const std::string& whose) {
  t.Add("m1", "point mass at the end of link 1" + whose + " [kg]", geometry, &ArmGeometry::m1)
      .Add("m2", "point mass at the end of link 2" + whose + " [kg]", geometry, &ArmGeometry::m2)
      .Add("l1", "length of link 1" + whose + " [m]", geometry, &ArmGeometry::l1)
      .Add("l2", "length of link 2" + whose + " [m]", geometry, &ArmGeometry::l2)
      .Add("g0", "gravitational acceleration" + whose + " [m/s^2]", geometry, &ArmGeometry::g0);
}

const char* const kSignModeText = "sgn(nu): \"exact\" (sign, 0 at 0) or \"tanh\" (tanh(nu/eps_v))";

BlockType ArmType() {
  using P = FlexibleJointArmParams;
  ParamsTable<P> t;
  AddGeometry(t, &P::geometry, "");
  t.Add("Hm", "diagonal of the motor inertia H_m [kg m^2]", &P::Hm)
      .Add("Kj", "diagonal of the joint stiffness K_j [N m/rad]", &P::Kj)
      .Add("q0", "initial link angles q(t0) [rad]", &P::q0)
      .Add("qd0", "initial link velocities [rad/s]", &P::qd0)
      .Add("theta0", "initial motor angles theta(t0) [rad]", &P::theta0)
      .Add("thetad0", "initial motor velocities [rad/s]", &P::thetad0);
  return t.Type<FlexibleJointArm>(
      "2-DOF planar arm with flexible joints; inputs u (motor torques), F_s (tool force); "
      "outputs q, qd, qdd, theta, thetad, tau_j, x, xd, xdd");
}

BlockType ContactType() {
  using P = ContactForceSensorParams;
  ParamsTable<P> t;
  t.Add("y_s", "surface height [m]", &P::y_s).Add("K_s", "sensor stiffness, normal direction [N/m]", &P::K_s);
  return t.Type<ContactForceSensor>(
      "contact with the surface y = y_s: F_n = [0, -K_s max(y_s - x_y, 0)], contact");
}

BlockType FrictionType() {
  using P = StribeckFrictionParams;
  ParamsTable<P> t;
  t.Add("mu_s", "static friction coefficient mu(0) [-]", &P::mu_s)
      .Add("mu_c", "Coulomb friction coefficient [-]", &P::mu_c)
      .Add("rho", "viscous slope parameter (mu grows as (rho/k) s) [s^2/m^2]", &P::rho)
      .Add("k", "decay rate of the Stribeck term [s/m]", &P::k)
      .Add("sign_mode", kSignModeText, &P::sign_mode)
      .Add("eps_v", "tanh regularization width [m/s]", &P::eps_v);
  return t.Type<StribeckFriction>(
      "Stribeck friction of the tool on the surface: F_t = [mu(|xd_x|) |f_n| sgn(xd_x), 0]");
}

BlockType ReferenceType() {
  using P = HybridReferenceParams;
  ParamsTable<P> t;
  t.Add("x0", "x_d(0), left end of the stroke [m]", &P::x0)
      .Add("A_x", "x amplitude [m]", &P::A_x)
      .Add("T_x", "x period [s]", &P::T_x)
      .Add("a_f", "force amplitude (< 0: pushing down) [N]", &P::a_f)
      .Add("T_f", "force period and end of the force profile [s]", &P::T_f)
      .Add("t1", "start of the force plateau, T_f/4 [s]", &P::t1)
      .Add("t2", "end of the force plateau, t1 + T_f/2 [s]", &P::t2)
      .Add("y_s", "surface height [m]", &P::y_s)
      .Add("K_s", "sensor stiffness [N/m]", &P::K_s)
      .Add("force_repeats", "runs of the force profile back to back (integer >= 1)", &P::force_repeats);
  return t.Type<HybridReference>(
      "tool reference x_d, xd_d, xdd_d and normal force F_d, Fd_d of time, in closed form");
}

BlockType RigidControllerType() {
  using P = RigidSubsystemControllerParams;
  ParamsTable<P> t;
  AddGeometry(t, &P::geometry, " (controller's model)");
  t.Add("sigma", "diagonal of the selection matrix Sigma, 0 or 1 (1: position-controlled)", &P::sigma)
      .Add("k_s", "sensor stiffness K_s, for s_r only [N/m]", &P::k_s)
      .Add("lambda_r", "diagonal of Lambda_r [1/s]", &P::lambda_r)
      .Add("r", "diagonal of R [N s/m]", &P::r)
      .Add("gamma_r", "diagonal of the adaptation gain Gamma_r, 1 or 5 numbers (0: no adaptation)",
           &P::gamma_r)
      .Add("p_hat0_scale", "p_hat(0) = p_hat0_scale * p unless p_hat0 is given [-]", &P::p_hat0_scale)
      .AddCustom({"p_hat0", Kind::kNumbers, false,
                  "explicit p_hat(0), 5 numbers [kg m^2, kg m^2, kg m^2, N m, N m] "
                  "(default: p_hat0_scale * p)"},
                 [](const BlockArguments& a, P& p) {
                   if (!a.has("p_hat0")) return;
                   const std::vector<double>& v = a.numbers("p_hat0");
                   // Five different quantities: a single number is not repeated.
                   if (v.size() != 5) {
                     a.Fail("p_hat0", "has " + std::to_string(v.size()) + " numbers; expected 5");
                   }
                   p.p_hat0 = Eigen::Map<const Vector>(v.data(), 5);
                 },
                 [](const P& p, BlockRecipe& r) {
                   // Written only when given: absent, p_hat(0) is p_hat0_scale * p, which the saved
                   // p_hat0_scale and geometry fix, so the rebuilt params() equal the saved ones.
                   if (p.p_hat0.size() != 0) r.numbers["p_hat0"] = VectorParameter(p.p_hat0);
                 });
  return t.Type<RigidSubsystemController>(
      "adaptive hybrid sliding controller of the links: tau_md from q, qd, the reference, F_n, Ft_hat; "
      "state p_hat (5)");
}

BlockType FilterType() {
  using P = DerivativeFilterParams;
  ParamsTable<P> t;
  t.Add("size", "input width n (integer >= 1)", &P::size)
      .Add("omega_f", "natural frequency omega_f [rad/s]", &P::omega_f);
  return t.Type<DerivativeFilter>("y, yd, ydd of u through omega_f^2/(s + omega_f)^2, starting at rest on u");
}

BlockType TorqueControllerType() {
  using P = JointTorqueControllerParams;
  ParamsTable<P> t;
  t.Add("h_m_hat", "estimated motor inertia H_m_hat, diagonal [kg m^2]", &P::h_m_hat)
      .Add("a_hat", "A_hat = H_m_hat K_j_hat^-1, diagonal [s^2]", &P::a_hat)
      .Add("d_h", "bound D_H >= |H_m_hat - H_m| [kg m^2]", &P::d_h)
      .Add("d_a", "bound D_A >= |A_hat - A| [s^2]", &P::d_a)
      .Add("p_j", "sliding gain P_J [s]", &P::p_j)
      .Add("lambda_j", "sliding surface slope Lambda_J [1/s]", &P::lambda_j)
      .Add("n_j", "switching margin N_J [N m]", &P::n_j)
      .Add("t_m", "constant T_m of the switching gain G_J [N m]", &P::t_m)
      .Add("phi_j", "boundary layer phi_J, 0: exact sign [N m/s]", &P::phi_j);
  return t.Type<JointTorqueController>(
      "sliding-mode joint torque controller: motor torque u making tau_j track tau_md");
}

BlockType ObserverType() {
  using P = SlidingObserverParams;
  ParamsTable<P> t;
  t.Add("gamma_1", "linear gain Gamma_1, diagonal [1/s]", &P::gamma_1)
      .Add("lambda_0", "initial extra switching gain Lambda_0, diagonal [N m/s]", &P::lambda_0)
      .Add("delta_gain", "convergence rate Delta of the tau_j derivative error, diagonal [1/s]",
           &P::delta_gain)
      .Add("k1", "decay rate of Lambda_1 [1/s]", &P::k1)
      .Add("k2", "floor of Lambda_1 [N m/s]", &P::k2)
      .Add("delta", "desired accuracy delta of the tau_j derivative [N m/s]", &P::delta)
      .Add("phi", "safety factor phi >= 1 of Lambda_2 [-]", &P::phi)
      .Add("eps_o", "boundary layer eps_o, 0: exact sign [N m]", &P::eps_o)
      .Add("c_u", "cap of |u - tau_j| in Lambda_2, inf: no cap [N m]", &P::c_u)
      .Add("h_m_hat", "estimated motor inertia H_m_hat, diagonal [kg m^2]", &P::h_m_hat)
      .Add("a_hat", "A_hat = H_m_hat K_j_hat^-1, diagonal [s^2]", &P::a_hat)
      .Add("d_h", "bound D_H of |H_m_hat - H_m|, < h_m_hat [kg m^2]", &P::d_h)
      .Add("d_a", "bound D_A of |A_hat - A|, < a_hat [s^2]", &P::d_a);
  return t.Type<SlidingObserver>("sliding-mode observer of the joint torque tau_j and its derivative");
}

BlockType MracType() {
  using P = FrictionMracParams;
  ParamsTable<P> t;
  t.Add("rho_f", "inverse adaptation gain rho_f of lambda_hat, rho_hat, k_hat (> 0)", &P::rho_f)
      .Add("eta", "gain of the mu error feedback [1/s]", &P::eta)
      .Add("f_min", "minimum normal load for adaptation [N]", &P::f_min)
      .Add("v_min", "minimum sliding speed for adaptation [m/s]", &P::v_min)
      .Add("mu_hat0", "initial mu_hat [-]", &P::mu_hat0)
      .Add("lambda_hat0", "initial lambda_hat [s/m]", &P::lambda_hat0)
      .Add("rho_hat0", "initial rho_hat [s^2/m^2]", &P::rho_hat0)
      .Add("k_hat0", "initial k_hat [s/m]", &P::k_hat0)
      .Add("sign_mode", std::string(kSignModeText) + ", as the plant's friction", &P::sign_mode)
      .Add("eps_v", "tanh regularization width, as the plant's friction [m/s]", &P::eps_v)
      .Add("locate_guard_switches", "1: the adaptation guards are witnesses (0 or 1)",
           &P::locate_guard_switches);
  return t.Type<FrictionMRAC>(
      "adaptive estimator of the friction coefficient mu and of lambda, rho, k; output Ft_hat");
}

}  // namespace

void RegisterRobotBlockTypes(BlockRegistry& registry) {
  const std::pair<const char*, BlockType (*)()> types[] = {
      {"flexible_joint_arm", ArmType},
      {"contact_force_sensor", ContactType},
      {"stribeck_friction", FrictionType},
      {"hybrid_reference", ReferenceType},
      {"rigid_subsystem_controller", RigidControllerType},
      {"derivative_filter", FilterType},
      {"joint_torque_controller", TorqueControllerType},
      {"sliding_observer", ObserverType},
      {"friction_mrac", MracType},
  };
  for (const auto& [type, make_type] : types) {
    if (!registry.Has(type)) registry.Register(type, make_type());
  }
}

}  // namespace blockwork::robot
