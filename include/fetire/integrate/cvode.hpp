#pragma once
/// \file
/// Cvode<System>: SUNDIALS CVODE 6.4 (variable-order BDF with Newton's method) on the
/// first-order ODE form of a SecondOrderSystem, y = (q, v):
///
///     y_dot = f(t, y) = (v, a),   M(q) a = -F(t, q, v, 0)
///
/// (F is linear in q_ddot with slope M). Each right-hand side solves with the sparse M (a
/// simplicial LDLT whose symbolic analysis is done once). CVODE's Newton matrix
/// I - gamma J, J = [[0, I], [-M^-1 dF/dq, -M^-1 dF/dq_dot]], is dense if formed; it is never
/// formed. A custom linear solver eliminates the first block and factorizes the sparse
///
///     N = M + gamma dF/dq_dot + gamma^2 dF/dq     (the system's pattern, n x n)
///
/// with KLU (detail::EliminationSolver, shared with Ida), solving N x2 = M b2 - gamma dF/dq b1,
/// x1 = b1 + gamma x2. CVODE fills N through CVodeSetLinSysFn and decides when to renew it
/// (CVodeSetLSetupFrequency, CVodeSetJacEvalFrequency): "keep decomposition" (33.3.8).
/// Derivation and citations: docs/theory/integrators-sundials.md.
///
/// Links SUNDIALS::cvode_shared, SUNDIALS::nvecserial_shared, SUNDIALS::sunmatrixsparse_shared
/// and SUNDIALS::sunlinsolklu_shared (all in fetire::fetire).

#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>

#include "fetire/core/error.hpp"
#include "fetire/core/sundials_callback.hpp"
#include "fetire/integrate/integrator.hpp"
#include "fetire/integrate/second_order_system.hpp"
#include "fetire/integrate/sundials_common.hpp"
#include "fetire/integrate/sundials_shell.hpp"

namespace fetire::integrate {

/// Settings of Cvode: those of SundialsOptions and CVODE's own.
struct CvodeOptions : SundialsOptions {
  /// CVodeSetJacEvalFrequency: at most this many steps between evaluations of the system's
  /// Jacobians (dF/dq, dF/dq_dot, M); 0: the same as the factorization limit
  /// (keep_decomposition_steps, or 1 without keep_decomposition).
  int jacobian_evaluation_steps = 0;
  /// CVodeSetDeltaGammaMaxLSetup: CVODE renews the factorization when gamma = h l_0 has
  /// changed by more than this ratio since the last one; 0: CVODE's default 0.3.
  double delta_gamma_setup = 0.0;
  /// true: M does not depend on q or t, so it is factorized once (at the start and at each
  /// reset) and each right-hand side evaluates the system without Jacobians; false (safe):
  /// each right-hand side evaluates with Jacobians to get M(q) and refactorizes it.
  bool constant_mass = false;
};

namespace detail {

/// Everything the CVODE callbacks reach through user_data (see IntegratorCallbackData).
template <SecondOrderSystem S>
struct CvodeData : IntegratorCallbackData<S> {
  bool constant_mass;
  Eigen::VectorXd a, zero;                          ///< workspaces (the system takes VectorXd)
  Eigen::SimplicialLDLT<SparseMatrix> mass_solver;  ///< of M; symbolic analysis once

  CvodeData(S& s, const FixedPattern& p, bool constant)
      : IntegratorCallbackData<S>(s, p), constant_mass(constant), a(p.n), zero(Eigen::VectorXd::Zero(p.n)) {
    mass_solver.analyzePattern(s.mass());
  }

  /// Factorizes the system's current mass() into mass_solver; throws NumericalError if singular.
  void factorize_mass(double t) {
    mass_solver.factorize(this->system.mass());
    if (mass_solver.info() != Eigen::Success)
      throw NumericalError("Cvode: the mass matrix at t = " + std::to_string(t) +
                           " s is singular (the ODE form needs inertia on every coordinate)");
  }

  /// a = M^-1 (-F(t, q, v, 0)) at the state in q, v.
  void acceleration(double t) {
    S& system = this->system;
    if constexpr (requires { system.evaluate_with_mass(t, this->q, this->v, zero); }) {
      // the optional cheaper evaluation: residual and M without the other Jacobians
      if (!constant_mass) {
        system.evaluate_with_mass(t, this->q, this->v, zero);
        ++this->residual_evaluations;
        factorize_mass(t);
        a = mass_solver.solve(-system.residual());
        return;
      }
    }
    system.evaluate(t, this->q, this->v, zero, !constant_mass);
    if (!constant_mass) {
      ++this->jacobian_evaluations;
      this->pattern.check(system, "Cvode");
      factorize_mass(t);
    } else {
      ++this->residual_evaluations;
    }
    a = mass_solver.solve(-system.residual());
  }
};

/// CVODE right-hand side f(t, y) = (v, a).
template <SecondOrderSystem S>
int cvode_rhs(sunrealtype t, N_Vector y, N_Vector y_dot, void* user_data) {
  auto& d = *static_cast<CvodeData<S>*>(user_data);
  return fetire::detail::guarded_callback(d, [&] {
    const double* yv = N_VGetArrayPointer(y);
    d.q = Eigen::Map<const Eigen::VectorXd>(yv, d.n);
    d.v = Eigen::Map<const Eigen::VectorXd>(yv + d.n, d.n);
    d.acceleration(t);
    if (!d.a.allFinite()) {
      d.recoverable = "the acceleration is not finite at t = " + std::to_string(t) + " s";
      return 1;
    }
    double* f = N_VGetArrayPointer(y_dot);
    Eigen::Map<Eigen::VectorXd>(f, d.n) = d.v;
    Eigen::Map<Eigen::VectorXd>(f + d.n, d.n) = d.a;
    return 0;
  });
}

/// CVODE linear-system function: instead of I - gamma J it fills the reduced Newton matrix
/// N = M + gamma dF/dq_dot + gamma^2 dF/dq into A (n x n, the system's pattern), evaluating
/// the Jacobians at (q, v, a) = (y, f(y)) unless CVODE says the saved ones will do (jok).
template <SecondOrderSystem S>
int cvode_linear_system(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix A, sunbooleantype jok,
                        sunbooleantype* jcur, sunrealtype gamma, void* user_data, N_Vector, N_Vector, N_Vector) {
  auto& d = *static_cast<CvodeData<S>*>(user_data);
  return fetire::detail::guarded_callback(d, [&] {
    EliminationSolver& newton = *d.newton;
    if (!jok || !newton.have_jacobians) {
      const double* yv = N_VGetArrayPointer(y);
      d.q = Eigen::Map<const Eigen::VectorXd>(yv, d.n);
      d.v = Eigen::Map<const Eigen::VectorXd>(yv + d.n, d.n);
      d.a = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(fy) + d.n, d.n);
      ++d.jacobian_evaluations;
      d.system.evaluate(t, d.q, d.v, d.a, true);  // at q_ddot = a: dF/dq includes (dM/dq) a
      d.pattern.check(d.system, "Cvode");
      newton.save_jacobians(d.system);
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    if (!newton.fill(A, gamma)) {
      d.recoverable = "the Newton matrix is not finite at t = " + std::to_string(t) + " s";
      return 1;
    }
    return 0;
  });
}

template <SecondOrderSystem S>
void cvode_error_handler(int code, const char* module, const char* function, char* message, void* user_data) {
  if (code == CV_WARNING) return;
  fetire::detail::keep_solver_message(*static_cast<CvodeData<S>*>(user_data), module, function, message, "CVODE");
}

} // namespace detail

/// The SUNDIALS CVODE integrator (BDF, Newton, KLU through block elimination) over a
/// SecondOrderSystem (models Integrator, see integrate/integrator.hpp); step, reset, the state
/// and the statistics are those of detail::SundialsShell. Needs a mass matrix that is
/// nonsingular at every state (every coordinate has inertia).
///
/// q_ddot() is the derivative of CVODE's interpolant of v at the new time (no extra
/// evaluation). In statistics(), residual_evaluations and jacobian_evaluations count this
/// integrator's system.evaluate calls without / with Jacobians (with constant_mass = false
/// every right-hand side is one with Jacobians); factorizations are those of N
/// (CVodeGetNumLinSolvSetups), not of M.
template <SecondOrderSystem S>
class Cvode : public detail::SundialsShell<Cvode<S>, S, CvodeOptions, detail::CvodeData<S>> {
  using Shell = detail::SundialsShell<Cvode<S>, S, CvodeOptions, detail::CvodeData<S>>;
  friend Shell;

public:
  using Options = CvodeOptions;
  using System = S;
  static constexpr const char* name = "CVODE";

  /// Starts at t0 from (q0, q_dot0); keeps a reference to `system`.
  /// \param system the system (held by reference)
  /// \param options tolerances and controls (SundialsOptions, CvodeOptions)
  /// \param t0 initial time, s
  /// \param q0 coordinates, n entries (m, rad)
  /// \param q_dot0 rates, n entries (m/s, rad/s)
  /// \throws ArgumentError on bad options or sizes; NumericalError when the mass matrix is singular
  Cvode(S& system, const Options& options, double t0, const Eigen::VectorXd& q0, const Eigen::VectorXd& q_dot0)
      : Shell(system, options) {
    require_argument(options.jacobian_evaluation_steps >= 0, "Cvode::Options.jacobian_evaluation_steps",
                     options.jacobian_evaluation_steps, ">= 0 (0: the factorization limit)");
    require_argument(options.delta_gamma_setup >= 0.0 && std::isfinite(options.delta_gamma_setup),
                     "Cvode::Options.delta_gamma_setup", options.delta_gamma_setup, ">= 0 (0: CVODE's default 0.3)");
    this->start(detail::NewtonForm::ode, t0, q0, q_dot0, options.constant_mass);
    create(t0);
  }

  Cvode(const Cvode&) = delete;
  Cvode& operator=(const Cvode&) = delete;
  Cvode(Cvode&&) noexcept = default;  ///< the callbacks' data stays where it is (on the heap)

  /// CVODE's memory, for settings this class does not wrap (use with care).
  void* cvode_memory() const { return this->memory_.get(); }

private:
  static constexpr detail::SundialsCalls calls{
      .shell = "Cvode",
      .flag_name = CVodeGetReturnFlagName,
      .free_memory = CVodeFree,
      .stop_time = {CVodeSetStopTime, "CVodeSetStopTime"},
      .initial_step = {CVodeSetInitStep, "CVodeSetInitStep"},
      .max_step = {CVodeSetMaxStep, "CVodeSetMaxStep"},
      .min_step = {CVodeSetMinStep, "CVodeSetMinStep"},
      .max_order = {CVodeSetMaxOrd, "CVodeSetMaxOrd"},
      .max_nonlinear_iterations = {CVodeSetMaxNonlinIters, "CVodeSetMaxNonlinIters"},
      .max_error_test_failures = {CVodeSetMaxErrTestFails, "CVodeSetMaxErrTestFails"},
      .max_convergence_failures = {CVodeSetMaxConvFails, "CVodeSetMaxConvFails"},
      .current_step = CVodeGetCurrentStep,
      .last_linear_flag = CVodeGetLastLinFlag,
      .linear_setup_failed = CV_LSETUP_FAIL,
      .linear_solve_failed = CV_LSOLVE_FAIL,
      .stop_time_returned = CV_TSTOP_RETURN,
      .counters = {CVodeGetNumSteps, CVodeGetNumErrTestFails, CVodeGetNumNonlinSolvConvFails,
                   CVodeGetNumLinSolvSetups, CVodeGetNumNonlinSolvIters, CVodeGetLastStep},
  };

  /// CVode in CV_ONE_STEP mode (CVODE itself keeps the decomposition: CVodeSetLSetupFrequency).
  int solve_step(double t_stop, sunrealtype& t_return) {
    return CVode(this->memory_.get(), t_stop, this->y_.get(), &t_return, CV_ONE_STEP);
  }

  /// The derivative of CVODE's interpolating polynomial at t_return into y_dot_.
  bool read_derivative(double t_return) {
    return CVodeGetDky(this->memory_.get(), t_return, 1, this->y_dot_.get()) == CV_SUCCESS;
  }

  /// a = M^-1 (-F(t, q, q_dot, 0)), always with M here: it is also the factorization used by
  /// constant_mass.
  Eigen::VectorXd initial_acceleration(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) {
    auto& d = *this->data_;
    d.q = q;
    d.v = q_dot;
    this->system_.evaluate(t, d.q, d.v, d.zero, true);
    ++d.jacobian_evaluations;
    d.pattern.check(this->system_, "Cvode");
    d.factorize_mass(t);
    d.a = d.mass_solver.solve(-this->system_.residual());
    if (!d.a.allFinite())
      throw NumericalError("Cvode: the initial acceleration at t = " + std::to_string(t) + " s is not finite");
    return d.a;
  }

  /// CVodeReInit at the state set, without the saved Jacobians.
  void restart(double t) {
    this->data_->newton->have_jacobians = false;
    this->check(CVodeReInit(this->memory_.get(), t, this->y_.get()), "CVodeReInit");
  }

  /// After start(): CVODE's memory and its settings.
  void create(double t0) {
    const Options& o = this->options_;
    this->memory_.reset(detail::sundials_check_pointer(CVodeCreate(CV_BDF, this->context_.get()), "CVODE", "CVodeCreate"));
    void* mem = this->memory_.get();
    auto* data = this->data_.get();
    this->check(CVodeSetErrHandlerFn(mem, detail::cvode_error_handler<S>, data), "CVodeSetErrHandlerFn");
    this->check(CVodeInit(mem, detail::cvode_rhs<S>, t0, this->y_.get()), "CVodeInit");
    this->check(CVodeSVtolerances(mem, o.relative_tolerance, this->atol_vector_.get()), "CVodeSVtolerances");
    this->check(CVodeSetUserData(mem, data), "CVodeSetUserData");
    this->check(CVodeSetLinearSolver(mem, this->linear_solver_.get(), data->newton->matrix.get()),
                "CVodeSetLinearSolver");
    this->check(CVodeSetLinSysFn(mem, detail::cvode_linear_system<S>), "CVodeSetLinSysFn");  // after the solver
    const int kept = detail::kept_steps_limit(o);
    this->check(CVodeSetLSetupFrequency(mem, kept), "CVodeSetLSetupFrequency");
    this->check(CVodeSetJacEvalFrequency(mem, o.jacobian_evaluation_steps > 0 ? o.jacobian_evaluation_steps : kept),
                "CVodeSetJacEvalFrequency");
    if (o.delta_gamma_setup > 0.0)
      this->check(CVodeSetDeltaGammaMaxLSetup(mem, o.delta_gamma_setup), "CVodeSetDeltaGammaMaxLSetup");
    this->set_common_controls();
    this->check(CVodeSetMaxHnilWarns(mem, -1), "CVodeSetMaxHnilWarns");  // no "t + h = t" prints
  }
};

/// Cvode's settings from generalized-alpha's (options_for, integrate/generalized_alpha_options.hpp).
inline CvodeOptions integrator_options(std::type_identity<CvodeOptions>, const GeneralizedAlphaOptions& options) {
  CvodeOptions out;
  detail::set_from_generalized_alpha(out, options);
  return out;
}

} // namespace fetire::integrate
