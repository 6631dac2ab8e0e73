// The simulator's private state and steps, shared by the two files that
// implement it: framework/simulator.cc (construction, the integrator, the
// OdeProblem callbacks, Initialize, AdvanceTo) and framework/simulator_events.cc
// (the events of an instant, publishing, the checks between steps).
// Not installed; docs/simulator.md is the specification.
#pragma once

#include <blockwork/framework/diagram.h>
#include <blockwork/framework/internal/event_schedule.h>
#include <blockwork/framework/internal/diagnostics.h>
#include <blockwork/framework/internal/zeno_guard.h>
#include <blockwork/framework/simulator.h>
#include <blockwork/framework/sundials/integrator.h>

#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace blockwork {


class Simulator::Impl final : public internal::OdeProblem {
 public:
  // SUNDIALS cannot step an interval this short: its products of the interval
  // and the step underflow (measured: every integrator fails below 1.6e-162).
  static constexpr double kMinInterval = 1e-150;
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr double kEps = std::numeric_limits<double>::epsilon();

  /// Marks the simulator busy for one Initialize or AdvanceTo call; a second
  /// call while it is (another thread, or a handler calling back) throws.
  class Busy {
   public:
    Busy(Impl& impl, const char* caller) : impl_(impl) {
      if (impl_.busy_.exchange(true, std::memory_order_acquire))
        throw Error(std::string("Simulator::") + caller +
                    ": the simulator is already running Initialize or AdvanceTo (in another thread, or a handler "
                    "or monitor called back into it); use one thread at a time per Simulator and its Context");
    }
    ~Busy() { impl_.busy_.store(false, std::memory_order_release); }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;

   private:
    Impl& impl_;
  };

  Impl(const System& system, Context& context, const SimulatorConfig& config);

  void Initialize();
  SimulationResult AdvanceTo(double t_final);
  const SimulatorStats& stats();
  std::optional<LinearSolverKind> linear_solver() const {
    return integrator_ ? integrator_->linear_solver() : std::nullopt;
  }
  const Vector& absolute_tolerances() const { return atol_; }
  void set_monitor(Monitor monitor) { monitor_ = std::move(monitor); }

  // OdeProblem: the system on the context.
  int Derivatives(double t, const double* x, double* xdot, bool probe) override;
  int Witnesses(double t, const double* x, double* g) override;
  [[noreturn]] void RethrowError() override;

 private:
  using Update = internal::EventSchedule::Update;
  using Publish = internal::EventSchedule::Publish;
  using Witness = internal::EventSchedule::Witness;

  void StartIntegrator();
  void RestartIntegrator();
  double DensePublishes(double t_prev, double t_cur);
  bool ProcessEventsAt(double t, bool root_found, bool at_final);
  // A sample is due at t if it is not after t or, at AdvanceTo's final time,
  // if offset + k * period rounded to within 4 eps |t| above it.
  bool Due(double sample, double t) const {
    return sample <= t || (at_final_ && sample - t <= 4 * kEps * std::abs(t));
  }
  void CheckWitnessEvents(double t);
  bool GuardChangeAtRoot(std::size_t j, double t, double interval, double* change, double* d);
  void RunInitializationEvents();
  void RunPublishesAt(double t);
  void Report(const EventStatus& status, int leaf, const char* event, double t);
  void RememberReturnState();
  void DetectExternalChanges();
  void CheckOutputsFinite(double t, bool evaluated);
  [[noreturn]] void ThrowStepFailure(int flag, double t_from, double t_stop);
  [[noreturn]] void ThrowIntervalTooShort(double t, double t_stop, double t_final) const;

  const System& system_;
  Context& context_;
  const SimulatorConfig& config_;
  const Diagram* diagram_;  // null when the simulated system is a single leaf
  Monitor monitor_;
  const int nx_;            // continuous states of the system
  int nint_{0};             // size of the integrated vector (nx, or 1 for a dummy state)
  Vector atol_;             // per state: atol, atol_per_state, atol_by_system
  std::vector<internal::ScannedView> views_;  // views the finite check scans too

  std::vector<int> xd_offset_;  // each leaf's discrete state in the whole
  internal::EventSchedule schedule_;
  std::vector<Update>& updates_;
  std::vector<Publish>& publishes_;
  const std::vector<Witness>& witnesses_;
  std::vector<int> roots_found_;
  internal::ZenoGuard zeno_;

  std::unique_ptr<internal::Integrator> integrator_;
  SimulatorStats counts_;  // the counters the simulator keeps itself; stats() adds the integrator's
  SimulatorStats stats_;
  long own_rhs_evals_{0}, own_root_evals_{0};  // the Zeno direction check's

  // Preallocated: the loop does not allocate.
  Vector x_step_;      // the integrator's state after its last step or restart
  Vector x_dense_;     // dense output at a publish time
  Vector x_accepted_;  // continuous state before the current step
  Vector xd_scratch_;  // next discrete state
  Vector xd_last_;     // discrete state when the last AdvanceTo returned
  Vector params_last_;               // numeric parameters, likewise
  std::vector<Vector> fixed_last_;   // fixed input values, likewise
  Vector zeno_x_, zeno_xdot_;
  double t_init_{0.0}, t_last_{0.0};
  bool initialized_{false};
  bool need_reinit_{false};
  bool at_final_{false};  // ProcessEventsAt runs at AdvanceTo's final time
  long steps_since_event_{0};
  bool saw_non_finite_{false};  // a derivative was NaN/Inf since the last event (check_finite off)
  std::exception_ptr pending_;  // an evaluation's error, to rethrow outside SUNDIALS
  std::atomic<bool> busy_{false};
  // The first EventStatus::ReachedTermination not yet returned by AdvanceTo.
  bool termination_pending_{false};
  std::string termination_reason_, termination_block_;
};

}  // namespace blockwork
