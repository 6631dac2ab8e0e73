// The ARKODE back-end: explicit Dormand-Prince 5(4), or ESDIRK 5(4) with
// Newton and a direct linear solver.
#include <blockwork/framework/sundials/sundials_integrator.h>

#include <arkode/arkode_arkstep.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

namespace blockwork::internal {

namespace {

// ESDIRK's Newton settings when SimulatorConfig leaves them at 0 (ARKODE's
// own are 3 and 0.1; docs/simulator.md, "Newton settings").
constexpr int kEsdirkMaxNonlinearIterations = 10;
constexpr double kEsdirkNonlinearConvergenceCoefficient = 0.3;

class ArkodeIntegrator final : public SundialsIntegrator {
 public:
  ArkodeIntegrator(const IntegratorSetup& setup, OdeProblem& problem, double t0, const double* x0)
      : SundialsIntegrator(setup, problem, t0, x0, setup.config->integrator == IntegratorKind::kArkodeEsdirk) {
    try {
      Create(t0);
    } catch (...) {
      if (mem_) ARKStepFree(&mem_);
      throw;
    }
  }
  ~ArkodeIntegrator() override {
    if (mem_) ARKStepFree(&mem_);
  }

  int Restart(double t, const double* x) override {
    Bank();  // ARKStepReInit restarts ARKODE's counters
    Load(x);
    const int flag = implicit() ? ARKStepReInit(mem_, nullptr, &SundialsIntegrator::Rhs, t, y_)
                                : ARKStepReInit(mem_, &SundialsIntegrator::Rhs, nullptr, t, y_);
    if (flag >= 0 && !root_directions_.empty())
      ARKStepSetRootDirection(mem_, const_cast<int*>(root_directions_.data()));
    return flag;
  }

  int Step(double t_stop, double* t, double* x, StepEnd* end) override {
    ARKStepSetStopTime(mem_, t_stop);
    const int flag = ARKStepEvolve(mem_, t_stop, y_, t, ARK_ONE_STEP);
    if (flag < 0) return flag;
    const double* yd = N_VGetArrayPointer(y_);
    std::copy(yd, yd + n_, x);
    *end = flag == ARK_TSTOP_RETURN ? StepEnd::kStopTime : flag == ARK_ROOT_RETURN ? StepEnd::kRoot : StepEnd::kStep;
    return flag;
  }

  int DenseOutput(double t, double* x) override {
    const int flag = ARKStepGetDky(mem_, t, 0, dky_);
    if (flag >= 0) std::copy(N_VGetArrayPointer(dky_), N_VGetArrayPointer(dky_) + n_, x);
    return flag;
  }

  void RootsFound(int* found) override { ARKStepGetRootInfo(mem_, found); }

  double last_step_size() const override {
    double h = 0.0;
    ARKStepGetLastStep(mem_, &h);
    return h;
  }

  double current_time() const override {
    double t = 0.0;
    ARKStepGetCurrentTime(mem_, &t);
    return t;
  }

 private:
  bool implicit() const { return config_.integrator == IntegratorKind::kArkodeEsdirk; }

  void Create(double t0) {
    mem_ = implicit() ? ARKStepCreate(nullptr, &SundialsIntegrator::Rhs, t0, y_, sunctx_)
                      : ARKStepCreate(&SundialsIntegrator::Rhs, nullptr, t0, y_, sunctx_);
    if (mem_ == nullptr) throw Error("Simulator: ARKStepCreate failed");
    Check(ARKStepSetErrHandlerFn(mem_, &SundialsIntegrator::ErrorHandler, this), "ARKStepSetErrHandlerFn");
    Check(ARKStepSetUserData(mem_, this), "ARKStepSetUserData");
    // ESDIRK5(4)7L[2]SA2 rather than ...SA: both are L-stable and stiffly
    // accurate, but SA has a stage at c = 1.04, past the stop time (across
    // a breakpoint); SA2 has every c in [0, 1].
    if (implicit())
      Check(ARKStepSetTableNum(mem_, ARKODE_ESDIRK547L2SA2_7_4_5, ARKODE_ERK_NONE), "ARKStepSetTableNum");
    else
      Check(ARKStepSetTableNum(mem_, ARKODE_DIRK_NONE, ARKODE_DORMAND_PRINCE_7_4_5), "ARKStepSetTableNum");
    if (abstol_) Check(ARKStepSVtolerances(mem_, config_.rtol, abstol_), "ARKStepSVtolerances");
    else Check(ARKStepSStolerances(mem_, config_.rtol, config_.atol), "ARKStepSStolerances");
    if (implicit()) {
      Check(ARKStepSetLinearSolver(mem_, linear_solver_->LS, linear_solver_->A), "ARKStepSetLinearSolver");
      // I - gamma J is refreshed at every step (the Jacobian itself is
      // reused): on a stale matrix the Newton iteration passes its test
      // early and the error exceeds the tolerance (docs/simulator.md).
      Check(ARKStepSetLSetupFrequency(mem_, 1), "ARKStepSetLSetupFrequency");
      if (linear_solver_->jacobian) Check(ARKStepSetJacFn(mem_, &SundialsIntegrator::Jacobian), "ARKStepSetJacFn");
      Check(ARKStepSetMaxNonlinIters(mem_, config_.max_nonlinear_iterations > 0 ? config_.max_nonlinear_iterations
                                                                                : kEsdirkMaxNonlinearIterations),
            "ARKStepSetMaxNonlinIters");
      Check(ARKStepSetNonlinConvCoef(mem_, config_.nonlinear_convergence_coefficient > 0
                                               ? config_.nonlinear_convergence_coefficient
                                               : kEsdirkNonlinearConvergenceCoefficient),
            "ARKStepSetNonlinConvCoef");
    }
    if (config_.max_step > 0 && std::isfinite(config_.max_step))
      Check(ARKStepSetMaxStep(mem_, config_.max_step), "ARKStepSetMaxStep");
    if (config_.initial_step > 0) Check(ARKStepSetInitStep(mem_, config_.initial_step), "ARKStepSetInitStep");
    Check(ARKStepSetMaxNumSteps(mem_, config_.max_steps), "ARKStepSetMaxNumSteps");
    Check(ARKStepSetMaxHnilWarns(mem_, -1), "ARKStepSetMaxHnilWarns");
    const int nroots = static_cast<int>(root_directions_.size());
    if (nroots > 0) {
      Check(ARKStepRootInit(mem_, nroots, &SundialsIntegrator::Roots), "ARKStepRootInit");
      Check(ARKStepSetRootDirection(mem_, const_cast<int*>(root_directions_.data())), "ARKStepSetRootDirection");
      Check(ARKStepSetNoInactiveRootWarn(mem_), "ARKStepSetNoInactiveRootWarn");
    }
  }

  IntegratorCounters Segment() const override {
    IntegratorCounters c;
    if (mem_ == nullptr) return c;
    long v = 0, fe = 0, fi = 0;
    if (ARKStepGetNumSteps(mem_, &v) == 0) c.steps = v;
    if (ARKStepGetNumRhsEvals(mem_, &fe, &fi) == 0) c.rhs = fe + fi;
    if (implicit()) {
      if (ARKStepGetNumLinRhsEvals(mem_, &v) == 0) c.rhs += v;
      if (ARKStepGetNumJacEvals(mem_, &v) == 0) c.jacobians = v;
      if (ARKStepGetNumNonlinSolvIters(mem_, &v) == 0) c.nonlinear_iterations = v;
      if (ARKStepGetNumNonlinSolvConvFails(mem_, &v) == 0) c.convergence_failures = v;
    }
    if (ARKStepGetNumErrTestFails(mem_, &v) == 0) c.error_test_failures = v;
    if (!root_directions_.empty() && ARKStepGetNumGEvals(mem_, &v) == 0) c.root_evals = v;
    return c;
  }

  std::string FlagName(int flag) const override {
    char* name = ARKStepGetReturnFlagName(flag);
    std::string text = name ? name : std::to_string(flag);
    std::free(name);
    return text;
  }

  void ErrorWeights(N_Vector w) const override { ARKStepGetErrWeights(mem_, w); }

  void* mem_{nullptr};
};

}  // namespace

std::unique_ptr<Integrator> CreateArkodeIntegrator(const IntegratorSetup& setup, OdeProblem& problem, double t0,
                                                   const double* x0) {
  return std::make_unique<ArkodeIntegrator>(setup, problem, t0, x0);
}

}  // namespace blockwork::internal
