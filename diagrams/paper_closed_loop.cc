#include <blockwork/diagrams/paper_closed_loop.h>

#include <blockwork/blocks/constant.h>
#include <blockwork/blocks/gain.h>
#include <blockwork/blocks/gaussian_noise_source.h>
#include <blockwork/blocks/mux.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>

namespace blockwork::diagrams {

using robot::Vec2;

std::string to_string(Ablation ablation) {
  switch (ablation) {
    case Ablation::kNominal: return "nominal";
    case Ablation::kNoFrictionComp: return "no_friction_comp";
    case Ablation::kMeasuredFriction: return "measured_friction";
    case Ablation::kNoObserver: return "no_observer";
    case Ablation::kNoObserverSlowFilter: return "no_observer_slow_filter";
    case Ablation::kRigidControlOnly: return "rigid_control_only";
    case Ablation::kNoAdaptation: return "no_adaptation";
    case Ablation::kTorqueSensorNoise: return "torque_sensor_noise";
    case Ablation::kTorqueSensorNoiseCapped: return "torque_sensor_noise_capped";
    case Ablation::kTorqueSensorNoiseNoObserver: return "torque_sensor_noise_no_observer";
    case Ablation::kExactLinkParameters: return "exact_link_parameters";
  }
  return "?";
}

std::vector<Ablation> AllAblations() {
  return {Ablation::kNominal,           Ablation::kNoFrictionComp,
          Ablation::kMeasuredFriction,  Ablation::kNoObserver,
          Ablation::kNoObserverSlowFilter, Ablation::kRigidControlOnly,
          Ablation::kNoAdaptation,      Ablation::kTorqueSensorNoise,
          Ablation::kTorqueSensorNoiseCapped, Ablation::kTorqueSensorNoiseNoObserver,
          Ablation::kExactLinkParameters};
}

// ---- options ------------------------------------------------------------------

ClosedLoopOptions ClosedLoopOptions::Defaults() {
  ClosedLoopOptions o;
  o.simulator.integrator = IntegratorKind::kCvodeBdf;
  o.simulator.rtol = 1e-7;
  o.simulator.atol = 1e-9;
  // The observer's states limit BDF's step (x̂₁ in N m, x̂₂ in N m/s; 1e-6 is
  // far below any torque that matters), and Newton failures at the boundary
  // layers cost fresh Jacobians, which more iterations per step avoid. The
  // measurements behind both: docs/performance.md §3, "Choosing the defaults".
  o.observer_atol = 1e-6;
  o.simulator.max_nonlinear_iterations = 10;
  // The loop is stiff and fast (ω_f = 1000 rad/s, observer gains ~1e4/s);
  // BDF takes many small steps, so the per-interval step cap is raised.
  o.simulator.max_steps = 5000000;
  return o;
}

void ClosedLoopOptions::SetFrictionSign(robot::SignMode mode, double eps_v) {
  friction.sign_mode = mode;
  friction.eps_v = eps_v;
  mrac.sign_mode = mode;
  mrac.eps_v = eps_v;
}

namespace {
[[noreturn]] void Inconsistent(const std::string& what) {
  throw Error("ClosedLoopOptions: " + what + " (set them together; see diagrams/paper_closed_loop.h)");
}
bool Same(const robot::ArmGeometry& a, const robot::ArmGeometry& b) {
  return a.m1 == b.m1 && a.m2 == b.m2 && a.l1 == b.l1 && a.l2 == b.l2 && a.g0 == b.g0;
}
}  // namespace

void ClosedLoopOptions::CheckConsistency() const {
  if (friction.sign_mode != mrac.sign_mode || friction.eps_v != mrac.eps_v)
    Inconsistent("friction.sign_mode/eps_v and mrac.sign_mode/eps_v differ (use SetFrictionSign)");
  if (contact.y_s != reference.y_s)
    Inconsistent("contact.y_s = " + std::to_string(contact.y_s) + " but reference.y_s = " +
                 std::to_string(reference.y_s));
  if (contact.K_s != reference.K_s || contact.K_s != rigid.k_s)
    Inconsistent("contact.K_s, reference.K_s and rigid.k_s differ");
  if (joint_torque.h_m_hat != observer.h_m_hat || joint_torque.a_hat != observer.a_hat ||
      joint_torque.d_h != observer.d_h || joint_torque.d_a != observer.d_a)
    Inconsistent("joint_torque and observer use different Ĥ_m, Â, D_H or D_A");
  if (!Same(arm.geometry, rigid.geometry))
    Inconsistent("arm.geometry and rigid.geometry differ (the controller's model uses the true kinematics)");
  if (!(log_period > 0.0)) throw Error("ClosedLoopOptions: log_period must be > 0, got " + std::to_string(log_period));
  if (variant.empty()) throw Error("ClosedLoopOptions: variant name is empty");
}

// ---- assembly: the nominal wiring -------------------------------------------

namespace {

// The system called `name` in `b` if it is an S, else nullptr. Called once
// per edit, not per evaluation, so dynamic_cast is fine here.
template <class S>
S* Find(const DiagramBuilder& b, const char* name) {
  return b.HasSystem(name) ? dynamic_cast<S*>(&b.GetSystemByName(name)) : nullptr;
}

void AddPlantSide(ClosedLoopAssembly& a) {
  DiagramBuilder& b = a.plant;
  const ClosedLoopOptions& o = a.options;
  auto* arm = b.AddSystem<robot::FlexibleJointArm>(o.arm, "arm");
  auto* contact = b.AddSystem<robot::ContactForceSensor>(o.contact, "contact");
  auto* friction = b.AddSystem<robot::StribeckFriction>(o.friction, "friction");
  auto* force_sum = b.AddSystem<Adder>("++", 2, "force_sum");
  auto* torque_sensor = b.AddSystem<Adder>("++", 2, "torque_sensor");
  b.AddSystem<Constant>(Vector::Zero(2), "torque_noise");

  b.Connect("arm.x", "contact.x");
  b.Connect("arm.xd", "friction.xd");
  b.Connect("contact.F_n", "friction.F_n");
  b.Connect("contact.F_n", "force_sum.u0");
  b.Connect("friction.F_t", "force_sum.u1");
  b.Connect("force_sum.y", "arm.F_s");  // the tool pushes the surface with F_s
  b.Connect("arm.tau_j", "torque_sensor.u0");
  b.Connect("torque_noise.y", "torque_sensor.u1");

  b.ExportInput(arm->get_input_port("u"), "u");
  for (const char* name : {"q", "qd", "qdd", "theta", "thetad", "tau_j", "x", "xd", "xdd", "tau_j_dot"})
    b.ExportOutput(arm->get_output_port(name), name);
  b.ExportOutput(contact->get_output_port("F_n"), "F_n");
  b.ExportOutput(contact->get_output_port("contact"), "contact");
  b.ExportOutput(friction->get_output_port("F_t"), "F_t");
  b.ExportOutput(friction->get_output_port("mu"), "mu");
  b.ExportOutput(force_sum->get_output_port("y"), "F_s");
  b.ExportOutput(torque_sensor->get_output_port("y"), "tau_j_meas");
}

void AddControllerSide(ClosedLoopAssembly& a) {
  DiagramBuilder& b = a.controller;
  const ClosedLoopOptions& o = a.options;
  auto* reference = b.AddSystem<robot::HybridReference>(o.reference, "reference");
  auto* rigid = b.AddSystem<robot::RigidSubsystemController>(o.rigid, "rigid_controller");
  b.AddSystem<robot::DerivativeFilter>(o.tau_md_filter, "tau_md_filter");
  auto* joint_torque = b.AddSystem<robot::JointTorqueController>(o.joint_torque, "joint_torque_controller");
  auto* observer = b.AddSystem<robot::SlidingObserver>(o.observer, "observer");
  auto* mrac = b.AddSystem<robot::FrictionMRAC>(o.mrac, "friction_mrac");

  for (const char* port : {"x_d", "xd_d", "xdd_d"})
    b.Connect(std::string("reference.") + port, std::string("rigid_controller.") + port);
  b.Connect("friction_mrac.Ft_hat", "rigid_controller.Ft_hat");
  b.Connect("rigid_controller.s_r_prime", "friction_mrac.s_r_prime");
  b.Connect("rigid_controller.tau_md", "tau_md_filter.u");
  b.Connect("rigid_controller.tau_md", "joint_torque_controller.tau_md");
  b.Connect("tau_md_filter.yd", "joint_torque_controller.tau_md_dot");
  b.Connect("tau_md_filter.ydd", "joint_torque_controller.tau_md_ddot");
  b.Connect("observer.x2_hat", "joint_torque_controller.tau_j_dot");
  b.Connect("joint_torque_controller.u", "observer.u");

  // Measurements, named as the plant's outputs.
  b.ExportInput(rigid->get_input_port("q"), "q");
  b.ExportInput(rigid->get_input_port("qd"), "qd");
  b.ExportInput(rigid->get_input_port("F_n"), "F_n");
  b.ExportInput(joint_torque->get_input_port("qdd"), "qdd");
  b.ExportInput(observer->get_input_port("qdd"), "qdd");
  b.ExportInput(joint_torque->get_input_port("tau_j"), "tau_j_meas");
  b.ExportInput(observer->get_input_port("tau_j"), "tau_j_meas");
  b.ExportInput(mrac->get_input_port("xd"), "xd");
  b.ExportInput(mrac->get_input_port("xdd"), "xdd");
  b.ExportInput(mrac->get_input_port("F_s"), "F_s");

  b.ExportOutput(joint_torque->get_output_port("u"), "u");
  b.ExportOutput(rigid->get_output_port("tau_md"), "tau_md");
  b.ExportOutput(rigid->get_output_port("s_r_prime"), "s_r_prime");
  b.ExportOutput(reference->get_output_port("x_d"), "x_d");
  b.ExportOutput(reference->get_output_port("F_d"), "F_d");
  b.ExportOutput(observer->get_output_port("x1_hat"), "x1_hat");
  b.ExportOutput(observer->get_output_port("x2_hat"), "x2_hat");
  b.ExportOutput(mrac->get_output_port("mu_hat"), "mu_hat");
  b.ExportOutput(mrac->get_output_port("Ft_hat"), "Ft_hat");
  b.ExportOutput(rigid->get_output_port("p_hat"), "p_hat");  // for the trace
}

}  // namespace

ClosedLoopAssembly::ClosedLoopAssembly(ClosedLoopOptions opts) : options(std::move(opts)) {
  AddPlantSide(*this);
  AddControllerSide(*this);
}

robot::FlexibleJointArm* ClosedLoopAssembly::arm() const { return Find<robot::FlexibleJointArm>(plant, "arm"); }
robot::ContactForceSensor* ClosedLoopAssembly::contact() const {
  return Find<robot::ContactForceSensor>(plant, "contact");
}
robot::StribeckFriction* ClosedLoopAssembly::friction() const {
  return Find<robot::StribeckFriction>(plant, "friction");
}
Adder* ClosedLoopAssembly::force_sum() const { return Find<Adder>(plant, "force_sum"); }
Adder* ClosedLoopAssembly::torque_sensor() const { return Find<Adder>(plant, "torque_sensor"); }
System* ClosedLoopAssembly::torque_noise() const { return Find<System>(plant, "torque_noise"); }
robot::HybridReference* ClosedLoopAssembly::reference() const {
  return Find<robot::HybridReference>(controller, "reference");
}
robot::RigidSubsystemController* ClosedLoopAssembly::rigid() const {
  return Find<robot::RigidSubsystemController>(controller, "rigid_controller");
}
robot::DerivativeFilter* ClosedLoopAssembly::tau_md_filter() const {
  return Find<robot::DerivativeFilter>(controller, "tau_md_filter");
}
robot::JointTorqueController* ClosedLoopAssembly::joint_torque() const {
  return Find<robot::JointTorqueController>(controller, "joint_torque_controller");
}
robot::SlidingObserver* ClosedLoopAssembly::observer() const {
  return Find<robot::SlidingObserver>(controller, "observer");
}
robot::FrictionMRAC* ClosedLoopAssembly::mrac() const { return Find<robot::FrictionMRAC>(controller, "friction_mrac"); }
robot::DerivativeFilter* ClosedLoopAssembly::tau_j_filter() const {
  return Find<robot::DerivativeFilter>(controller, "tau_j_filter");
}

const Diagram* TopLevelAssembly::plant() const { return Find<Diagram>(top, "robot_environment"); }
const Diagram* TopLevelAssembly::controller() const { return Find<Diagram>(top, "controller"); }

// ---- rewiring steps ---------------------------------------------------------------

void DisconnectFrictionEstimate(ClosedLoopAssembly& a) {
  if (a.mrac() == nullptr || a.rigid() == nullptr)
    throw Error("DisconnectFrictionEstimate: the assembly has no friction_mrac or rigid_controller");
  a.controller.Disconnect("friction_mrac.Ft_hat", "rigid_controller.Ft_hat");
}

void ReplaceObserverByDerivativeFilter(ClosedLoopAssembly& a) {
  if (a.observer() == nullptr || a.joint_torque() == nullptr)
    throw Error("ReplaceObserverByDerivativeFilter: the assembly has no observer or joint_torque_controller");
  DiagramBuilder& b = a.controller;
  b.RemoveSystem("observer");  // also drops its connections and exports
  auto* filter = b.AddSystem<robot::DerivativeFilter>(a.options.tau_j_filter, "tau_j_filter");
  b.ExportInput(filter->get_input_port("u"), "tau_j_meas");
  b.Connect(filter->get_output_port("yd"), a.joint_torque()->get_input_port("tau_j_dot"));
  // The trace's "estimate" columns hold what the torque loop actually uses.
  b.ExportOutput(filter->get_output_port("y"), "x1_hat");
  b.ExportOutput(filter->get_output_port("yd"), "x2_hat");
}

void AddTorqueSensorNoise(ClosedLoopAssembly& a) {
  if (a.torque_noise() == nullptr || a.torque_sensor() == nullptr)
    throw Error("AddTorqueSensorNoise: the assembly has no zero torque_noise to replace");
  DiagramBuilder& b = a.plant;
  b.RemoveSystem("torque_noise");
  const ClosedLoopOptions& o = a.options;
  // i.i.d. Gaussian samples at 1 kHz, held in between (the source is its own ZOH).
  auto* noise = b.AddSystem<GaussianNoiseSource>(o.torque_noise_std, 2, o.torque_noise_period,
                                                 o.torque_noise_seed, "torque_noise");
  b.Connect(noise->get_output_port("y"), a.torque_sensor()->get_input_port("u1"));
}

// ---- registry -------------------------------------------------------------------

VariantRegistry VariantRegistry::BuiltIn() {
  VariantRegistry r;
  r.Register({to_string(Ablation::kNominal), "the paper's closed loop (docs/model.md §1–§9)", {}, {}, false});
  r.Register({to_string(Ablation::kNoFrictionComp), "F̂_t := 0 (MRAC out of the loop, still estimating)", {},
              [](ClosedLoopAssembly& a) {
                DisconnectFrictionEstimate(a);
                a.controller.AddSystem<Constant>(Vector::Zero(2), "Ft_hat_zero");
                a.controller.Connect("Ft_hat_zero.y", "rigid_controller.Ft_hat");
              },
              false});
  r.Register({to_string(Ablation::kMeasuredFriction), "F̂_t := measured tangential force [F_s,x, 0]", {},
              [](ClosedLoopAssembly& a) {
                DisconnectFrictionEstimate(a);
                Matrix tangential = Matrix::Zero(2, 2);
                tangential(0, 0) = 1.0;
                auto* g = a.controller.AddSystem<Gain>(tangential, "tangential_part");
                a.controller.ExportInput(g->get_input_port("u"), "F_s");
                a.controller.Connect(g->get_output_port("y"), a.rigid()->get_input_port("Ft_hat"));
              },
              false});
  r.Register({to_string(Ablation::kNoObserver),
              "τ̇_j from a DerivativeFilter (ω_f = 5e4 rad/s) on the measured τ_j", {},
              ReplaceObserverByDerivativeFilter, false});
  r.Register({to_string(Ablation::kNoObserverSlowFilter),
              "no_observer with ω_f = 1000 rad/s (below the ≈2.4e4 stability limit of docs/model.md §11)",
              [](ClosedLoopOptions& o) { o.tau_j_filter.omega_f = 1000.0; }, ReplaceObserverByDerivativeFilter,
              true});
  r.Register({to_string(Ablation::kRigidControlOnly), "u := τ_md (no joint torque loop, no observer)", {},
              [](ClosedLoopAssembly& a) {
                DiagramBuilder& b = a.controller;
                b.RemoveSystem("joint_torque_controller");
                b.RemoveSystem("observer");
                b.RemoveSystem("tau_md_filter");
                b.ExportOutput(b.GetOutputPortByName("rigid_controller.tau_md"), "u");
              },
              true});
  r.Register({to_string(Ablation::kNoAdaptation), "Γ_r = 0 (p̂ frozen at 0.8 p)",
              [](ClosedLoopOptions& o) { o.rigid.gamma_r.setZero(); }, {}, false});
  r.Register({to_string(Ablation::kTorqueSensorNoise),
              "Gaussian noise (0.05 N m, 1 kHz, held) on the measured τ_j, observer uncapped (c_u = ∞)",
              [](ClosedLoopOptions& o) { o.observer.c_u = std::numeric_limits<double>::infinity(); },
              AddTorqueSensorNoise, true});
  r.Register({to_string(Ablation::kTorqueSensorNoiseCapped),
              "torque_sensor_noise with the observer's |u − x_1| capped at c_u = T_m = 10 N m",
              [](ClosedLoopOptions& o) { o.observer.c_u = o.joint_torque.t_m.maxCoeff(); }, AddTorqueSensorNoise,
              false});
  r.Register({to_string(Ablation::kTorqueSensorNoiseNoObserver),
              "torque_sensor_noise with no_observer (DerivativeFilter, ω_f = 5e4)", {},
              [](ClosedLoopAssembly& a) {
                AddTorqueSensorNoise(a);
                ReplaceObserverByDerivativeFilter(a);
              },
              false});
  // A diagnostic beyond docs/model.md §11: how much of the error is the 20 % link-parameter error.
  r.Register({to_string(Ablation::kExactLinkParameters),
              "diagnostic (not in docs/model.md §11): p̂(0) = p, the rigid controller's model exact",
              [](ClosedLoopOptions& o) { o.rigid.p_hat0_scale = 1.0; }, {}, false});
  return r;
}

void VariantRegistry::Register(ClosedLoopVariant variant) {
  if (variant.name.empty()) throw Error("VariantRegistry::Register: empty variant name");
  if (Has(variant.name)) throw Error("VariantRegistry::Register: a variant named '" + variant.name + "' exists");
  variants_.push_back(std::move(variant));
}

bool VariantRegistry::Has(const std::string& name) const {
  return std::any_of(variants_.begin(), variants_.end(), [&](const auto& v) { return v.name == name; });
}

const ClosedLoopVariant& VariantRegistry::Get(const std::string& name) const {
  for (const auto& v : variants_)
    if (v.name == name) return v;
  throw Error("VariantRegistry: unknown variant '" + name + "'; known: " + QuoteList(names()));
}

std::vector<std::string> VariantRegistry::names() const {
  std::vector<std::string> n;
  for (const auto& v : variants_) n.push_back(v.name);
  return n;
}

// ---- build ----------------------------------------------------------------------

namespace {

// The system at `path` below `root` ("controller/observer") if there is one
// and it is an S, else nullptr. Once per handle after Build, so
// dynamic_cast is fine here.
template <class S>
const S* FindByPath(const Diagram& root, const std::string& path) {
  return dynamic_cast<const S*>(root.FindSystemByPath(path));
}

constexpr const char* kObserverPath = "controller/observer";

}  // namespace

ClosedLoop BuildClosedLoop(const ClosedLoopOptions& options, const VariantRegistry& registry) {
  const ClosedLoopVariant& variant = registry.Get(options.variant);
  ClosedLoopOptions effective = options;
  if (variant.configure) variant.configure(effective);
  effective.CheckConsistency();
  if (effective.observer_atol < 0.0 || !std::isfinite(effective.observer_atol))  // before building anything
    throw Error("BuildClosedLoop: observer_atol must be a finite number >= 0 (0: use simulator.atol), got " +
                std::to_string(effective.observer_atol));

  ClosedLoopAssembly a(effective);
  if (variant.rewire) variant.rewire(a);

  std::unique_ptr<Diagram> plant = a.plant.Build();
  std::unique_ptr<Diagram> controller = a.controller.Build();

  ClosedLoop loop;
  loop.options = a.options;

  TopLevelAssembly t(loop.options);
  DiagramBuilder& top = t.top;
  {
    const Diagram* p = top.AddSystem(std::move(plant));
    const Diagram* c = top.AddSystem(std::move(controller));
    // Every measurement the controller still takes comes from the plant output of the same name.
    for (int i = 0; i < c->num_input_ports(); ++i) {
      const InputPort& in = c->get_input_port(InputPortIndex(i));
      if (!p->HasOutputPort(in.name()))
        throw Error("BuildClosedLoop: the controller takes '" + in.name() +
                    "', which robot_environment does not output");
      top.Connect(p->get_output_port(in.name()), in);
    }
    top.Connect(c->get_output_port("u"), p->get_input_port("u"));
  }
  if (variant.rewire_top) variant.rewire_top(t);  // may remove or replace either sub-diagram

  if (loop.options.log) {
    // Trace: every signal the figures and metrics use that this variant has.
    const Diagram* p = t.plant();
    const Diagram* c = t.controller();
    const std::vector<std::pair<const Diagram*, const char*>> wanted = {
        {p, "q"},      {p, "qd"},     {p, "theta"},  {p, "thetad"}, {p, "tau_j"},  {p, "tau_j_meas"},
        {p, "x"},      {p, "xd"},     {p, "F_n"},    {p, "F_t"},    {p, "mu"},     {p, "contact"},
        {c, "x_d"},    {c, "F_d"},    {c, "x1_hat"}, {c, "x2_hat"}, {c, "u"},      {c, "tau_md"},
        {c, "mu_hat"}, {c, "p_hat"}};
    std::vector<int> sizes;
    std::vector<const OutputPort*> sources;
    int offset = 0;
    for (const auto& [sys, name] : wanted) {
      if (sys == nullptr || !sys->HasOutputPort(name)) continue;
      const OutputPort& port = sys->get_output_port(name);
      loop.trace_signals.push_back({name, offset, port.size()});
      offset += port.size();
      sizes.push_back(port.size());
      sources.push_back(&port);
    }
    auto* mux = top.AddSystem<Mux>(sizes, "trace_mux");
    for (size_t k = 0; k < sources.size(); ++k)
      top.Connect(*sources[k], mux->get_input_port(InputPortIndex(static_cast<int>(k))));
    auto* logger = top.AddSystem<SignalLogger>(offset, loop.options.log_period, 0.0, "trace_logger");
    top.Connect(mux->get_output_port("y"), logger->get_input_port("u"));
  }
  loop.diagram = top.Build();

  // The handles, from what was built: a variant may have removed or replaced any block.
  const Diagram& d = *loop.diagram;
  loop.plant = FindByPath<Diagram>(d, "robot_environment");
  loop.controller = FindByPath<Diagram>(d, "controller");
  loop.arm = FindByPath<robot::FlexibleJointArm>(d, "robot_environment/arm");
  loop.friction = FindByPath<robot::StribeckFriction>(d, "robot_environment/friction");
  loop.rigid = FindByPath<robot::RigidSubsystemController>(d, "controller/rigid_controller");
  loop.joint_torque = FindByPath<robot::JointTorqueController>(d, "controller/joint_torque_controller");
  loop.observer = FindByPath<robot::SlidingObserver>(d, kObserverPath);
  loop.mrac = FindByPath<robot::FrictionMRAC>(d, "controller/friction_mrac");
  loop.logger = loop.options.log ? FindByPath<SignalLogger>(d, "trace_logger") : nullptr;

  // The observer's own absolute tolerance, by path (first, so the caller's
  // own atol_by_system entries override it).
  SimulatorConfig& sim = loop.options.simulator;
  if (loop.observer != nullptr && loop.options.observer_atol > 0.0 && sim.atol_per_state.size() == 0)
    sim.atol_by_system.insert(sim.atol_by_system.begin(), {kObserverPath, loop.options.observer_atol});
  return loop;
}

}  // namespace blockwork::diagrams
