// The CVODE back-end: BDF with Newton and a direct linear solver, or Adams
// with fixed-point iteration.
#include <blockwork/framework/sundials/sundials_integrator.h>

#include <cvode/cvode.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>

namespace blockwork::internal {

namespace {

class CvodeIntegrator final : public SundialsIntegrator {
 public:
  CvodeIntegrator(const IntegratorSetup& setup, OdeProblem& problem, double t0, const double* x0)
      : SundialsIntegrator(setup, problem, t0, x0, setup.config->integrator == IntegratorKind::kCvodeBdf) {
    try {
      Create(t0);
    } catch (...) {
      if (mem_) CVodeFree(&mem_);
      throw;
    }
  }
  ~CvodeIntegrator() override {
    if (mem_) CVodeFree(&mem_);
  }

  int Restart(double t, const double* x) override {
    Bank();  // CVodeReInit restarts CVODE's counters
    Load(x);
    const int flag = CVodeReInit(mem_, t, y_);
    if (flag >= 0 && !root_directions_.empty()) CVodeSetRootDirection(mem_, const_cast<int*>(root_directions_.data()));
    return flag;
  }

  int Step(double t_stop, double* t, double* x, StepEnd* end) override {
    CVodeSetStopTime(mem_, t_stop);
    const int flag = CVode(mem_, t_stop, y_, t, CV_ONE_STEP);
    if (flag < 0) return flag;
    const double* yd = N_VGetArrayPointer(y_);
    std::copy(yd, yd + n_, x);
    *end = flag == CV_TSTOP_RETURN ? StepEnd::kStopTime : flag == CV_ROOT_RETURN ? StepEnd::kRoot : StepEnd::kStep;
    return flag;
  }

  int DenseOutput(double t, double* x) override {
    const int flag = CVodeGetDky(mem_, t, 0, dky_);
    if (flag >= 0) std::copy(N_VGetArrayPointer(dky_), N_VGetArrayPointer(dky_) + n_, x);
    return flag;
  }

  void RootsFound(int* found) override { CVodeGetRootInfo(mem_, found); }

  double last_step_size() const override {
    double h = 0.0;
    CVodeGetLastStep(mem_, &h);
    return h;
  }

  double current_time() const override {
    double t = 0.0;
    CVodeGetCurrentTime(mem_, &t);
    return t;
  }

 private:
  void Create(double t0) {
    const bool bdf = config_.integrator == IntegratorKind::kCvodeBdf;
    mem_ = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, sunctx_);
    if (mem_ == nullptr) throw Error("Simulator: CVodeCreate failed");
    Check(CVodeSetErrHandlerFn(mem_, &SundialsIntegrator::ErrorHandler, this), "CVodeSetErrHandlerFn");
    Check(CVodeInit(mem_, &SundialsIntegrator::Rhs, t0, y_), "CVodeInit");
    Check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    if (abstol_) Check(CVodeSVtolerances(mem_, config_.rtol, abstol_), "CVodeSVtolerances");
    else Check(CVodeSStolerances(mem_, config_.rtol, config_.atol), "CVodeSStolerances");
    if (bdf) {
      Check(CVodeSetLinearSolver(mem_, linear_solver_->LS, linear_solver_->A), "CVodeSetLinearSolver");
      if (linear_solver_->jacobian) Check(CVodeSetJacFn(mem_, &SundialsIntegrator::Jacobian), "CVodeSetJacFn");
      Check(CVodeSetMaxOrd(mem_, config_.max_bdf_order), "CVodeSetMaxOrd");
    } else {
      nls_ = SUNNonlinSol_FixedPoint(y_, 0, sunctx_);
      Check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    }
    // Set once the nonlinear solver is attached, so that the limit reaches
    // it. 0 keeps CVODE's defaults (3 iterations, 0.1).
    if (config_.max_nonlinear_iterations > 0)
      Check(CVodeSetMaxNonlinIters(mem_, config_.max_nonlinear_iterations), "CVodeSetMaxNonlinIters");
    if (config_.nonlinear_convergence_coefficient > 0)
      Check(CVodeSetNonlinConvCoef(mem_, config_.nonlinear_convergence_coefficient), "CVodeSetNonlinConvCoef");
    if (config_.max_step > 0 && std::isfinite(config_.max_step))
      Check(CVodeSetMaxStep(mem_, config_.max_step), "CVodeSetMaxStep");
    if (config_.initial_step > 0) Check(CVodeSetInitStep(mem_, config_.initial_step), "CVodeSetInitStep");
    Check(CVodeSetMaxNumSteps(mem_, config_.max_steps), "CVodeSetMaxNumSteps");
    Check(CVodeSetMaxHnilWarns(mem_, -1), "CVodeSetMaxHnilWarns");
    const int nroots = static_cast<int>(root_directions_.size());
    if (nroots > 0) {
      Check(CVodeRootInit(mem_, nroots, &SundialsIntegrator::Roots), "CVodeRootInit");
      Check(CVodeSetRootDirection(mem_, const_cast<int*>(root_directions_.data())), "CVodeSetRootDirection");
      Check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
    }
  }

  IntegratorCounters Segment() const override {
    IntegratorCounters c;
    if (mem_ == nullptr) return c;
    long v = 0;
    if (CVodeGetNumSteps(mem_, &v) == 0) c.steps = v;
    if (CVodeGetNumRhsEvals(mem_, &v) == 0) c.rhs = v;
    if (config_.integrator == IntegratorKind::kCvodeBdf) {
      if (CVodeGetNumLinRhsEvals(mem_, &v) == 0) c.rhs += v;
      if (CVodeGetNumJacEvals(mem_, &v) == 0) c.jacobians = v;
    }
    if (CVodeGetNumNonlinSolvIters(mem_, &v) == 0) c.nonlinear_iterations = v;
    if (CVodeGetNumNonlinSolvConvFails(mem_, &v) == 0) c.convergence_failures = v;
    if (CVodeGetNumErrTestFails(mem_, &v) == 0) c.error_test_failures = v;
    if (!root_directions_.empty() && CVodeGetNumGEvals(mem_, &v) == 0) c.root_evals = v;
    return c;
  }

  std::string FlagName(int flag) const override {
    char* name = CVodeGetReturnFlagName(flag);
    std::string text = name ? name : std::to_string(flag);
    std::free(name);
    return text;
  }

  void ErrorWeights(N_Vector w) const override { CVodeGetErrWeights(mem_, w); }

  void* mem_{nullptr};
};

}  // namespace

std::unique_ptr<Integrator> CreateCvodeIntegrator(const IntegratorSetup& setup, OdeProblem& problem, double t0,
                                                  const double* x0) {
  return std::make_unique<CvodeIntegrator>(setup, problem, t0, x0);
}

}  // namespace blockwork::internal
