// The paper's closed loop (docs/model.md §1–§9) as a Diagram, and its
// ablation variants (docs/model.md §11; results in docs/results.md,
// "Ablations") as rewirings of the same blocks.
//
//   paper_closed_loop
//   ├── robot_environment   (plant side: sensors and surface included)
//   │     arm: FlexibleJointArm            u, F_s -> q, qd, qdd, theta, thetad, tau_j, x, xd, xdd
//   │     contact: ContactForceSensor      x -> F_n
//   │     friction: StribeckFriction       xd, F_n -> F_t, mu
//   │     force_sum: Adder(++)             F_s = F_n + F_t   (what the wrist sensor measures)
//   │     torque_sensor: Adder(++)         tau_j_meas = tau_j + n
//   │     torque_noise: Constant 0         n (swapped for a GaussianNoiseSource by the noise variants)
//   ├── controller
//   │     reference: HybridReference       x_d, xd_d, xdd_d, F_d, Fd_d
//   │     rigid_controller                 -> tau_md, s_r_prime
//   │     tau_md_filter: DerivativeFilter  tau_md -> tau_md_dot (yd), tau_md_ddot (ydd)
//   │     joint_torque_controller          -> u
//   │     observer: SlidingObserver        tau_j_meas, u, qdd -> x1_hat, x2_hat
//   │     friction_mrac: FrictionMRAC      xd, xdd, F_s, s_r_prime -> mu_hat, Ft_hat
//   └── trace_mux -> trace_logger (SignalLogger at options.log_period)
//
// The two sub-diagrams talk only through exported ports with matching names:
// every input the controller exports (q, qd, qdd, xd, xdd, F_n, F_s,
// tau_j_meas) is connected to the plant output of the same name, and the
// controller's "u" drives the plant's "u". A variant may therefore remove
// controller blocks freely; whatever the controller still needs is wired.
//
// Feedthrough: no algebraic loop, because every chain starts at a state:
// u reads qdd, tau_md, tau_md_ddot; qdd reads F_s only (not u); F_s reads
// x, xd (state); tau_md reads Ft_hat, which reads xd and F_s.
//
// Variants (ClosedLoopVariant), three hooks, each may be empty:
//   configure(ClosedLoopOptions&)   edits the options before the blocks are
//                                   made (a parameter change);
//   rewire(ClosedLoopAssembly&)     edits the two sub-diagram builders after
//                                   the nominal wiring, before their Build;
//   rewire_top(TopLevelAssembly&)   edits the top-level builder once the
//                                   sub-diagrams are in it and wired, before
//                                   the trace is added and it is built.
// The edits are DiagramBuilder's: AddSystem, Connect, RemoveSystem,
// Disconnect, Export*, Unexport*, DisconnectExportedInput,
// RepointExportedOutput, and its listings (GetConnections, exported_inputs,
// ...) show what the library wired. Blocks are found by name
// (ClosedLoopAssembly's accessors), never through a pointer a removal could
// leave dangling; ClosedLoop's handles are looked up in the built diagram.
// A seventh ablation is one VariantRegistry::Register call, in user code
// (docs/results.md, "Adding a seventh ablation").
#pragma once

#include <blockwork/blocks/adder.h>
#include <blockwork/blocks/signal_logger.h>
#include <blockwork/blocks/robot/contact_force_sensor.h>
#include <blockwork/blocks/robot/derivative_filter.h>
#include <blockwork/blocks/robot/flexible_joint_arm.h>
#include <blockwork/blocks/robot/friction_mrac.h>
#include <blockwork/blocks/robot/hybrid_reference.h>
#include <blockwork/blocks/robot/joint_torque_controller.h>
#include <blockwork/blocks/robot/rigid_subsystem_controller.h>
#include <blockwork/blocks/robot/sliding_observer.h>
#include <blockwork/blocks/robot/stribeck_friction.h>
#include <blockwork/framework/diagram.h>
#include <blockwork/framework/diagram_builder.h>
#include <blockwork/framework/simulator.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

/// The paper's closed loop and its ablations (docs/model.md): options,
/// variants and the builder of the diagram, and the run that traces it.
namespace blockwork::diagrams {

/// The built-in variants of docs/model.md §11 (their registry names by to_string).
enum class Ablation {
  kNominal,                     ///< "nominal"
  kNoFrictionComp,              ///< "no_friction_comp": F̂_t := 0
  kMeasuredFriction,            ///< "measured_friction": F̂_t := measured [f_t, 0]
  kNoObserver,                  ///< "no_observer": DerivativeFilter (ω_f = 5e4) on measured τ_j
  kNoObserverSlowFilter,        ///< "no_observer_slow_filter": the same with ω_f = 1000 (diverges)
  kRigidControlOnly,            ///< "rigid_control_only": u := τ_md (diverges)
  kNoAdaptation,                ///< "no_adaptation": Γ_r = 0
  kTorqueSensorNoise,           ///< "torque_sensor_noise": noise, observer uncapped (c_u = ∞)
  kTorqueSensorNoiseCapped,     ///< "torque_sensor_noise_capped": noise, c_u = T_m
  kTorqueSensorNoiseNoObserver, ///< "torque_sensor_noise_no_observer": noise + no_observer
  kExactLinkParameters          ///< "exact_link_parameters": diagnostic, p̂(0) = p (not in docs/model.md §11)
};
/// The registry name of `ablation`, such as "no_observer".
std::string to_string(Ablation ablation);
/// Every Ablation in declaration order, the order of VariantRegistry::BuiltIn().
std::vector<Ablation> AllAblations();

/// Everything the closed loop is made of, with docs/model.md's values as defaults.
struct ClosedLoopOptions {
  // ---- plant side -----------------------------------------------------------
  /// The arm (docs/model.md §1), started at the initial condition of §9.
  robot::FlexibleJointArmParams arm{robot::FlexibleJointArm::SpecInitialCondition()};
  robot::ContactForceSensorParams contact{};    ///< surface and force sensor (docs/model.md §2)
  robot::StribeckFrictionParams friction{};     ///< contact friction (docs/model.md §3; tanh sign, ε_v = 1e-3)
  // ---- controller side ------------------------------------------------------
  robot::HybridReferenceParams reference{};     ///< desired motion and force (docs/model.md §4)
  robot::RigidSubsystemControllerParams rigid{};  ///< rigid-subsystem controller (docs/model.md §5; Γ_r, p̂(0) = 0.8 p)
  robot::DerivativeFilterParams tau_md_filter{2, 1000.0};  ///< filter giving τ̇_md, τ̈_md (docs/model.md §6; ω_f)
  robot::JointTorqueControllerParams joint_torque{};  ///< joint torque controller (docs/model.md §6; φ_J = 1)
  robot::SlidingObserverParams observer{};      ///< sliding observer (docs/model.md §7; ε_o = 1e-3, c_u = ∞)
  robot::FrictionMracParams mrac{};             ///< friction estimator (docs/model.md §8)
  /// The filter that replaces the observer in the no_observer variants (docs/model.md §11).
  robot::DerivativeFilterParams tau_j_filter{2, 5e4};
  // ---- torque-sensor noise (docs/model.md §11; used by the noise variants) ---
  double torque_noise_std{0.05};      ///< standard deviation of the noise on each measured τ_j [N m]
  double torque_noise_period{1e-3};   ///< sample period [s] (1 kHz), held between samples
  std::uint64_t torque_noise_seed{20240611};  ///< the noise's seed: every run draws the same samples
  // ---- simulation -------------------------------------------------------------
  SimulatorConfig simulator{};        ///< integrator settings (CVODE BDF); tolerances set in Defaults()
  /// Absolute tolerance of the sliding observer's four states (x̂₁ [N m],
  /// x̂₂ [N m/s]); 0 means simulator.atol. When the built loop has the
  /// observer, BuildClosedLoop puts {"controller/observer", observer_atol}
  /// first in simulator.atol_by_system (so the caller's own entries, applied
  /// after it, win), unless simulator.atol_per_state is set. See
  /// docs/performance.md §3: these states limit BDF's step.
  double observer_atol{0.0};
  /// The observer's states' absolute tolerance in effect: observer_atol, or
  /// simulator.atol when it is 0.
  double effective_observer_atol() const { return observer_atol > 0.0 ? observer_atol : simulator.atol; }
  std::string variant{"nominal"};     ///< the variant BuildClosedLoop builds, by registry name
  double log_period{1e-3};            ///< trace rate [s] (1 kHz); must be > 0
  bool log{true};                     ///< add the trace logger

  /// The scenario of docs/model.md: the defaults above plus the simulator
  /// settings this reproduction uses (docs/results.md, chosen in
  /// docs/performance.md §3): BDF, rtol 1e-7, atol 1e-9, the observer's
  /// states at atol 1e-6, 10 Newton iterations per step.
  static ClosedLoopOptions Defaults();

  /// Sets the sign function of the plant's friction and of the MRAC together
  /// (they must agree, docs/model.md §8).
  void SetFrictionSign(robot::SignMode mode, double eps_v = 1e-3);
  /// Throws blockwork::Error when parameters that several blocks share
  /// disagree (sign mode / ε_v; y_s, K_s; Ĥ_m, Â, D_H, D_A; geometry), when
  /// log_period is not > 0, or when the variant name is empty.
  void CheckConsistency() const;
};

/// The two sub-diagram builders of a closed loop between the nominal wiring
/// and Build: what a variant's `rewire` edits. Blocks are reached by name
/// through the builders, so a block that a variant removed cannot be
/// reached: each accessor returns nullptr when its builder has no system of
/// that name, or one of another type (a variant replaced it). A pointer one
/// returns is valid until that block is removed: ask again after an edit
/// rather than keep it. The accessors work until Build.
struct ClosedLoopAssembly {
  /// Adds the nominal blocks of both sides, made from `opts`, and wires them.
  /// Throws blockwork::Error when a block rejects its parameters.
  explicit ClosedLoopAssembly(ClosedLoopOptions opts);
  ClosedLoopOptions options;  ///< the options the blocks were made from (after the variant's configure)
  DiagramBuilder plant{"robot_environment"};  ///< the plant side's builder
  DiagramBuilder controller{"controller"};    ///< the controller side's builder
  // plant side (in `plant`, by these names)
  /// `plant`'s "arm", or nullptr.
  robot::FlexibleJointArm* arm() const;
  /// `plant`'s "contact", or nullptr.
  robot::ContactForceSensor* contact() const;
  /// `plant`'s "friction", or nullptr.
  robot::StribeckFriction* friction() const;
  /// `plant`'s "force_sum" (F_s = F_n + F_t), or nullptr.
  Adder* force_sum() const;
  /// `plant`'s "torque_sensor" (τ_j plus noise), or nullptr.
  Adder* torque_sensor() const;
  /// `plant`'s "torque_noise" (a Constant 0 nominally), or nullptr.
  System* torque_noise() const;
  // controller side (in `controller`)
  /// `controller`'s "reference", or nullptr.
  robot::HybridReference* reference() const;
  /// `controller`'s "rigid_controller", or nullptr.
  robot::RigidSubsystemController* rigid() const;
  /// `controller`'s "tau_md_filter", or nullptr.
  robot::DerivativeFilter* tau_md_filter() const;
  /// `controller`'s "joint_torque_controller", or nullptr.
  robot::JointTorqueController* joint_torque() const;
  /// `controller`'s "observer", or nullptr.
  robot::SlidingObserver* observer() const;
  /// `controller`'s "friction_mrac", or nullptr.
  robot::FrictionMRAC* mrac() const;
  /// `controller`'s "tau_j_filter" (only in the no_observer variants), or nullptr.
  robot::DerivativeFilter* tau_j_filter() const;
};

/// The top-level builder of a closed loop: the two sub-diagrams built,
/// added and wired (each controller input from the plant output of the same
/// name, the controller's "u" to the plant's "u"), the trace not yet added.
/// What a variant's `rewire_top` edits. The trace (names "trace_mux" and
/// "trace_logger", added after it) logs the sub-diagrams' outputs by name.
struct TopLevelAssembly {
  /// Refers to `opts` (not copied): it must outlive this object.
  explicit TopLevelAssembly(const ClosedLoopOptions& opts) : options(opts) {}
  const ClosedLoopOptions& options;  ///< the effective options
  DiagramBuilder top{"paper_closed_loop"};  ///< the top-level builder
  /// `top`'s "robot_environment", nullptr when absent or not a Diagram.
  const Diagram* plant() const;
  /// `top`'s "controller", nullptr when absent or not a Diagram.
  const Diagram* controller() const;
};

/// One ablation: a name, what it shows, and the edits that make it. The
/// hooks run in the order configure, rewire, rewire_top (rewire_top is the
/// last member so that {name, description, configure, rewire} still makes one).
struct ClosedLoopVariant {
  std::string name;         ///< the registry name (options.variant); not empty
  std::string description;  ///< one line, printed by --help and into ablations.md
  std::function<void(ClosedLoopOptions&)> configure;   ///< edits the options; may be empty
  std::function<void(ClosedLoopAssembly&)> rewire;     ///< edits the sub-diagram builders; may be empty
  bool expected_to_diverge{false};  ///< a divergence is this variant's expected result, not a failure
  std::function<void(TopLevelAssembly&)> rewire_top{};  ///< edits the top-level builder; may be empty
};

/// Variants by name. BuiltIn() holds docs/model.md §11's ablations; Register adds more.
class VariantRegistry {
 public:
  /// The variants of Ablation, in its order (the ablations of docs/model.md
  /// §11 and the exact_link_parameters diagnostic).
  static VariantRegistry BuiltIn();
  /// Throws if the name is empty or taken.
  void Register(ClosedLoopVariant variant);
  /// Throws listing the known names.
  const ClosedLoopVariant& Get(const std::string& name) const;
  /// True if a variant called `name` is registered.
  bool Has(const std::string& name) const;
  /// The variant names, in registration order.
  std::vector<std::string> names() const;

 private:
  std::vector<ClosedLoopVariant> variants_;
};

// Rewiring steps the built-in variants are made of (reusable by new ones).
/// Disconnects the MRAC's F̂_t from the rigid controller (the caller then
/// feeds rigid_controller.Ft_hat from elsewhere). The MRAC keeps running,
/// out of the loop, so μ̂ is still traced. Throws blockwork::Error when the
/// assembly has no friction_mrac or rigid_controller.
void DisconnectFrictionEstimate(ClosedLoopAssembly& a);
/// Replaces the observer by a DerivativeFilter (options.tau_j_filter) on the
/// measured τ_j; its y, yd become the exported x1_hat, x2_hat. Throws
/// blockwork::Error when the assembly has no observer or joint_torque_controller.
void ReplaceObserverByDerivativeFilter(ClosedLoopAssembly& a);
/// Swaps the zero torque-sensor noise for a GaussianNoiseSource
/// (options.torque_noise_std, _period, _seed). Throws blockwork::Error when
/// the assembly has no torque_noise or torque_sensor.
void AddTorqueSensorNoise(ClosedLoopAssembly& a);

/// One column group of the trace logger's input.
struct TraceSignal {
  std::string name;   ///< exported port name, such as "q" (plant) or "x1_hat" (controller)
  int offset;         ///< first entry in the logged vector
  int size;           ///< number of entries, the port's size
};

/// A built closed loop: the diagram, its effective options, handles to its
/// blocks and the layout of its trace.
struct ClosedLoop {
  std::unique_ptr<Diagram> diagram;  ///< the built top-level diagram "paper_closed_loop"
  ClosedLoopOptions options;  ///< effective options (after the variant's configure and rewire)
  // Blocks, looked up by path in `diagram` once it is built ("controller",
  // "controller/observer", ...): nullptr when the variant removed the block
  // or put a system of another type under its name. Valid while `diagram` is.
  const Diagram* plant{nullptr};       ///< "robot_environment", or nullptr
  const Diagram* controller{nullptr};  ///< "controller", or nullptr
  const robot::FlexibleJointArm* arm{nullptr};  ///< "robot_environment/arm", or nullptr
  const robot::StribeckFriction* friction{nullptr};  ///< "robot_environment/friction", or nullptr
  const robot::RigidSubsystemController* rigid{nullptr};  ///< "controller/rigid_controller", or nullptr
  const robot::JointTorqueController* joint_torque{nullptr};  ///< "controller/joint_torque_controller", or nullptr
  const robot::SlidingObserver* observer{nullptr};  ///< "controller/observer", or nullptr
  const robot::FrictionMRAC* mrac{nullptr};  ///< "controller/friction_mrac", or nullptr
  const SignalLogger* logger{nullptr};  ///< "trace_logger"; nullptr when options.log is false
  /// What the logger's columns hold, in order.
  std::vector<TraceSignal> trace_signals;
};

/// Builds the closed loop of options.variant (looked up in `registry`).
/// Throws blockwork::Error for an unknown variant (listing the known ones),
/// options that fail CheckConsistency after the variant's configure, an
/// observer_atol < 0 or not finite, a controller input that the plant does
/// not output, or a failing edit or Build.
ClosedLoop BuildClosedLoop(const ClosedLoopOptions& options,
                           const VariantRegistry& registry = VariantRegistry::BuiltIn());

}  // namespace blockwork::diagrams
