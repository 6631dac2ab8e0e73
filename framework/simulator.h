// Simulator: integrates a System's continuous state with SUNDIALS and runs
// its discrete, zero-crossing, breakpoint and publish events.
//
// Hybrid semantics (docs/simulator.md has the exact pseudocode):
//   Initialize(): run initialization events (upstream blocks first, outputs
//     re-evaluated before each), then the events due at t0 (discrete
//     updates, publishes), then start the integrator.
//   AdvanceTo(t_final): while t < t_final:
//     t_stop = min(next periodic update time, next breakpoint, t_final)
//     take one integrator step (stop time t_stop) with root finding on all
//       witness functions; periodic publishes inside the step run on the
//       dense-output state (no forced stop);
//     at the step's end time t, in this order: handlers of the triggered
//       witnesses (leaf order, then declaration order); every discrete
//       update due at t (all read the same context, committed together);
//       breakpoint bookkeeping; publishes due at t and per-step publishes
//       (leaf order, then declaration order); any of the first three
//       restarts the integrator; then the monitor.
//   A diagram without continuous state (and without witnesses) uses no
//   integrator: time jumps from one event time to the next.
#pragma once

#include <blockwork/framework/context.h>
#include <blockwork/framework/event_status.h>
#include <blockwork/framework/simulator_config.h>
#include <blockwork/framework/system.h>

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace blockwork {

/// What a monitor returns after each step.
struct MonitorStatus {
  bool stop{false};    ///< end AdvanceTo here
  std::string reason;  ///< why (SimulationResult::stop_reason)
  /// Go on.
  static MonitorStatus Continue() { return {}; }
  /// End AdvanceTo at the current time.
  static MonitorStatus Stop(std::string why) { return {true, std::move(why)}; }
};
/// Called after every step with the context (outputs valid).
using Monitor = std::function<MonitorStatus(const Context&)>;

/// What AdvanceTo returns.
struct SimulationResult {
  /// Why the run ended.
  enum class Reason {
    kReachedFinalTime,   ///< t_final was reached
    kMonitor,            ///< the monitor returned MonitorStatus::Stop
    kReachedTermination  ///< an event handler returned EventStatus::ReachedTermination
  };
  double t_final{0.0};        ///< time reached
  bool stopped_early{false};  ///< true unless the reason is kReachedFinalTime
  Reason reason{Reason::kReachedFinalTime};  ///< why the run ended
  std::string stop_reason;    ///< why, in words; empty when t_final was reached
  std::string stopped_by;     ///< path of the block that reached termination, else empty
};

/// Integrates a system and runs its events on a context it owns (see the
/// file comment and docs/simulator.md).
///
/// Threads and lifetimes: one thread at a time per Simulator and its
/// Context (a second Initialize or AdvanceTo while one runs throws). Several
/// simulators may share one Diagram in parallel threads: a built diagram is
/// immutable, and everything that changes is in each simulator's context.
/// The system must outlive the simulator and its context.
class Simulator {
 public:
  /// Creates a default context for `system`. The simulator keeps a
  /// reference to `system`, which must outlive it. Throws if `config` is
  /// invalid (naming the field).
  explicit Simulator(const System& system, SimulatorConfig config = {});
  /// Takes `context`, a root context of `system`.
  Simulator(const System& system, std::unique_ptr<Context> context, SimulatorConfig config = {});
  ~Simulator();

  /// The context the simulation advances.
  Context& get_mutable_context() { return *context_; }
  /// The context the simulation advances.
  const Context& get_context() const { return *context_; }
  /// The settings, as given.
  const SimulatorConfig& config() const { return config_; }
  /// What the simulation counted since the last Initialize, up to date at
  /// any time (after a throw too).
  const SimulatorStats& stats() const;
  /// The Newton linear solver in use, with kAuto resolved: set when the
  /// integrator is created (Initialize or the first AdvanceTo); empty before,
  /// and for integrators or systems without one (Adams, ERK, no state).
  std::optional<LinearSolverKind> linear_solver() const;
  /// The absolute tolerance of each continuous state, as the integrator gets
  /// it (atol, atol_per_state and atol_by_system resolved).
  const Vector& absolute_tolerances() const;

  /// Called after every integrator step (after the events at its end time)
  /// with the current context, whose output buffers are then valid.
  void set_monitor(Monitor monitor);

  /// Runs initialization events and the events due at the initial time
  /// (the context's time), then (re)starts the integrator and resets the
  /// statistics. Called by the first AdvanceTo if not called before; call it
  /// again after changing the context's time.
  void Initialize();
  /// Simulates up to t_final (>= the current time), processing the events
  /// at t_final too. May be called repeatedly; changes made to the context's
  /// state between calls are picked up (the integrator restarts).
  ///
  /// An event handler that returns EventStatus::ReachedTermination ends the
  /// call at the time of its event, after the other events of that instant
  /// (result.reason kReachedTermination, the block in stopped_by); the
  /// context then holds that instant's state with valid outputs, and a later
  /// AdvanceTo continues from there. A handler that returns
  /// EventStatus::Failed makes AdvanceTo throw a blockwork::Error naming the
  /// block, the event and the message.
  SimulationResult AdvanceTo(double t_final);

 private:
  class Impl;
  std::unique_ptr<Context> context_;
  SimulatorConfig config_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace blockwork
