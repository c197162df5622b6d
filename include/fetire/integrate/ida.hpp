#pragma once
/// \file
/// Ida<System>: SUNDIALS IDA 6.4 (variable-order, variable-step BDF for implicit DAEs) on the
/// first-order residual form of a SecondOrderSystem, with y = (q, v):
///
///     G1 = q_dot - v          = 0   (n rows, m/s)
///     G2 = F(t, q, v, v_dot)  = 0   (n rows, N)
///
/// IDA's Newton matrix dG/dy + cj dG/dy_dot = [[cj I, -I], [dF/dq, dF/dq_dot + cj M]] (2n x 2n)
/// is never formed: the linear solver (detail::EliminationSolver, shared with Cvode)
/// eliminates the first block row and factorizes the n x n
///
///     N = M + gamma dF/dq_dot + gamma^2 dF/dq,   gamma = 1/cj   (the system's pattern)
///
/// with KLU (symbolic analysis once, numeric refactorization afterwards), solving
/// N x2 = gamma (b2 - gamma dF/dq b1), x1 = gamma (b1 + x2). IDA's Jacobian function writes N.
/// Tolerances, the accuracy weight for rotational DOFs (33.3.4) and "keep decomposition"
/// (33.3.8) follow SundialsOptions; derivation and citations: docs/theory/integrators-sundials.md.
///
/// Links SUNDIALS::ida_shared, SUNDIALS::nvecserial_shared, SUNDIALS::sunmatrixsparse_shared
/// and SUNDIALS::sunlinsolklu_shared (all in fetire::fetire).

#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <ida/ida.h>
#include <ida/ida_ls.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include "fetire/core/error.hpp"
#include "fetire/core/sundials_callback.hpp"
#include "fetire/integrate/integrator.hpp"
#include "fetire/integrate/second_order_system.hpp"
#include "fetire/integrate/sundials_common.hpp"
#include "fetire/integrate/sundials_shell.hpp"

namespace fetire::integrate {

/// Settings of Ida: those of SundialsOptions and one of IDA's own.
struct IdaOptions : SundialsOptions {
  /// IDASetDeltaCjLSetup: IDA renews the Newton matrix when cj = alpha/h has changed by more
  /// than this ratio since the last factorization, 0 < value < 1 (0: IDA's default 0.25).
  /// Larger keeps the decomposition longer (IDA rescales the Newton correction for the stale
  /// cj: IDASetLinearSolutionScaling, on by default).
  double delta_cj_setup = 0.0;
};

namespace detail {

/// Everything the IDA callbacks reach through user_data (see IntegratorCallbackData).
template <SecondOrderSystem S>
struct IdaData : IntegratorCallbackData<S> {
  Eigen::VectorXd v_dot;  ///< copy of the v-part of IDA's y_dot

  IdaData(S& s, const FixedPattern& p) : IntegratorCallbackData<S>(s, p), v_dot(p.n) {}
  void load(const double* y, const double* yp) {
    const Eigen::Index n = this->n;
    this->q = Eigen::Map<const Eigen::VectorXd>(y, n);
    this->v = Eigen::Map<const Eigen::VectorXd>(y + n, n);
    v_dot = Eigen::Map<const Eigen::VectorXd>(yp + n, n);
  }
};

/// IDA residual: G(t, y, y_dot) with y = (q, v).
template <SecondOrderSystem S>
int ida_residual(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* user_data) {
  auto& d = *static_cast<IdaData<S>*>(user_data);
  return fetire::detail::guarded_callback(d, [&] {
    const double* y = N_VGetArrayPointer(yy);
    const double* y_dot = N_VGetArrayPointer(yp);
    d.load(y, y_dot);
    ++d.residual_evaluations;
    d.system.evaluate(t, d.q, d.v, d.v_dot, false);
    const Eigen::VectorXd& F = d.system.residual();
    if (!F.allFinite()) {
      d.recoverable = "the residual F is not finite at t = " + std::to_string(t) + " s";
      return 1;
    }
    double* r = N_VGetArrayPointer(rr);
    Eigen::Map<Eigen::VectorXd>(r, d.n) =
        Eigen::Map<const Eigen::VectorXd>(y_dot, d.n) - Eigen::Map<const Eigen::VectorXd>(y + d.n, d.n);  // G1
    Eigen::Map<Eigen::VectorXd>(r + d.n, d.n) = F;                                                        // G2
    return 0;
  });
}

/// IDA Jacobian function: IDA asks for dG/dy + cj dG/dy_dot at (y, y_dot); it receives the
/// reduced N = M + gamma dF/dq_dot + gamma^2 dF/dq with gamma = 1/cj instead (A is n x n),
/// which the EliminationSolver factorizes next (docs/theory/integrators-sundials.md, (3c)).
template <SecondOrderSystem S>
int ida_jacobian(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector, SUNMatrix A, void* user_data,
                 N_Vector, N_Vector, N_Vector) {
  auto& d = *static_cast<IdaData<S>*>(user_data);
  return fetire::detail::guarded_callback(d, [&] {
    d.load(N_VGetArrayPointer(yy), N_VGetArrayPointer(yp));
    ++d.jacobian_evaluations;
    d.system.evaluate(t, d.q, d.v, d.v_dot, true);
    d.pattern.check(d.system, "Ida");
    d.newton->save_jacobians(d.system);
    if (!d.newton->fill(A, 1.0 / cj)) {
      d.recoverable = "the Jacobian is not finite at t = " + std::to_string(t) + " s";
      return 1;
    }
    return 0;
  });
}

template <SecondOrderSystem S>
void ida_error_handler(int code, const char* module, const char* function, char* message, void* user_data) {
  if (code == IDA_WARNING) return;
  fetire::detail::keep_solver_message(*static_cast<IdaData<S>*>(user_data), module, function, message, "IDA");
}

/// Accelerations consistent with (q, v) at t: M(q) a = -F(t, q, v, 0); evaluates the system
/// with Jacobians once (for M). Throws NumericalError when M is singular.
template <SecondOrderSystem S>
Eigen::VectorXd consistent_acceleration(S& system, const FixedPattern& pattern, double t, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& v, const char* who) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
  system.evaluate(t, q, v, zero, true);
  pattern.check(system, who);
  Eigen::SimplicialLDLT<SparseMatrix> ldlt(system.mass());
  Eigen::VectorXd a;
  if (ldlt.info() == Eigen::Success) a = ldlt.solve(-system.residual());
  if (ldlt.info() != Eigen::Success || !a.allFinite())
    throw NumericalError(std::string(who) + ": the mass matrix at t = " + std::to_string(t) +
                         " s is singular: no consistent initial accelerations (every coordinate needs inertia)");
  return a;
}

} // namespace detail

/// The SUNDIALS IDA integrator over a SecondOrderSystem (models Integrator, see
/// integrate/integrator.hpp); step, reset, the state and the statistics are those of
/// detail::SundialsShell.
///
/// Initial conditions: IDA needs y_dot(t0) = (v0, a0) consistent with G = 0. G1 gives q_dot0 =
/// v0; G2 is linear in v_dot with slope M, so a0 = M(q0)^-1 (-F(t0, q0, v0, 0)) is computed
/// directly (one evaluation with Jacobians, one sparse LDLT of M) instead of by IDACalcIC,
/// which would iterate Newton on the same linear equation with the full 2n Newton matrix.
/// q_ddot() is the v-part of IDA's BDF derivative y_dot. In statistics(),
/// residual_evaluations and jacobian_evaluations count IDA's residual and Jacobian calls plus
/// the evaluations for consistent accelerations.
template <SecondOrderSystem S>
class Ida : public detail::SundialsShell<Ida<S>, S, IdaOptions, detail::IdaData<S>> {
  using Shell = detail::SundialsShell<Ida<S>, S, IdaOptions, detail::IdaData<S>>;
  friend Shell;

public:
  using Options = IdaOptions;
  using System = S;
  static constexpr const char* name = "IDA";

  /// Starts at t0 from (q0, q_dot0); keeps a reference to `system`.
  /// \param system the system (held by reference)
  /// \param options tolerances and controls (SundialsOptions, IdaOptions)
  /// \param t0 initial time, s
  /// \param q0 coordinates, n entries (m, rad)
  /// \param q_dot0 rates, n entries (m/s, rad/s)
  /// \throws ArgumentError on bad options or sizes; NumericalError when the mass matrix is singular
  Ida(S& system, const Options& options, double t0, const Eigen::VectorXd& q0, const Eigen::VectorXd& q_dot0)
      : Shell(system, options) {
    require_argument(options.delta_cj_setup >= 0.0 && options.delta_cj_setup < 1.0, "Ida::Options.delta_cj_setup",
                     options.delta_cj_setup, "in [0, 1) (0: IDA's default 0.25)");
    this->start(detail::NewtonForm::residual, t0, q0, q_dot0);
    create(t0);
  }

  Ida(const Ida&) = delete;
  Ida& operator=(const Ida&) = delete;
  Ida(Ida&&) noexcept = default;  ///< the callbacks' data stays where it is (on the heap)

  /// IDA's memory, for settings this class does not wrap (use with care).
  void* ida_memory() const { return this->memory_.get(); }

private:
  static constexpr detail::SundialsCalls calls{
      .shell = "Ida",
      .flag_name = IDAGetReturnFlagName,
      .free_memory = IDAFree,
      .stop_time = {IDASetStopTime, "IDASetStopTime"},
      .initial_step = {IDASetInitStep, "IDASetInitStep"},
      .max_step = {IDASetMaxStep, "IDASetMaxStep"},
      .min_step = {IDASetMinStep, "IDASetMinStep"},
      .max_order = {IDASetMaxOrd, "IDASetMaxOrd"},
      .max_nonlinear_iterations = {IDASetMaxNonlinIters, "IDASetMaxNonlinIters"},
      .max_error_test_failures = {IDASetMaxErrTestFails, "IDASetMaxErrTestFails"},
      .max_convergence_failures = {IDASetMaxConvFails, "IDASetMaxConvFails"},
      .current_step = IDAGetCurrentStep,
      .last_linear_flag = IDAGetLastLinFlag,
      .linear_setup_failed = IDA_LSETUP_FAIL,
      .linear_solve_failed = IDA_LSOLVE_FAIL,
      .stop_time_returned = IDA_TSTOP_RETURN,
      .counters = {IDAGetNumSteps, IDAGetNumErrTestFails, IDAGetNumNonlinSolvConvFails, IDAGetNumLinSolvSetups,
                   IDAGetNumNonlinSolvIters, IDAGetLastStep},
  };

  /// IDASolve in IDA_ONE_STEP mode. "Keep decomposition" (33.3.8): the ForcedSetupNewton
  /// renews N when the factorization has served keep_decomposition_steps accepted steps.
  int solve_step(double t_stop, sunrealtype& t_return) {
    auto& nls = detail::ForcedSetupNewton::of(this->nonlinear_solver_.get());
    nls.force_setup = steps_on_factorization_ >= detail::kept_steps_limit(this->options_);
    const long setups_before = this->counter(IDAGetNumLinSolvSetups);
    const int flag = IDASolve(this->memory_.get(), t_stop, &t_return, this->y_.get(), this->y_dot_.get(), IDA_ONE_STEP);
    if (flag >= 0) {
      if (this->counter(IDAGetNumLinSolvSetups) > setups_before) steps_on_factorization_ = 0;
      ++steps_on_factorization_;
    }
    return flag;
  }

  /// IDASolve has written y_dot at the new state.
  bool read_derivative(double) { return true; }

  /// Consistent accelerations at (t, q, q_dot) and IDA's y_dot = (q_dot, a) there.
  Eigen::VectorXd initial_acceleration(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) {
    Eigen::VectorXd a = detail::consistent_acceleration(this->system_, this->data_->pattern, t, q, q_dot, "Ida");
    ++this->data_->jacobian_evaluations;
    const Eigen::Index n = this->n_;
    double* yp = N_VGetArrayPointer(this->y_dot_.get());
    Eigen::Map<Eigen::VectorXd>(yp, n) = q_dot;  // G1: q_dot = v
    Eigen::Map<Eigen::VectorXd>(yp + n, n) = a;
    return a;
  }

  /// IDAReInit at the state set; the factorization's count of steps starts again.
  void restart(double t) {
    this->check(IDAReInit(this->memory_.get(), t, this->y_.get(), this->y_dot_.get()), "IDAReInit");
    steps_on_factorization_ = 0;
  }

  /// After start(): IDA's nonlinear solver (SUNDIALS' Newton inside a ForcedSetupNewton), its
  /// memory and its settings.
  void create(double t0) {
    using detail::sundials_check_pointer;
    SUNContext context = this->context_.get();
    this->nonlinear_solver_.reset(sundials_check_pointer(
        detail::ForcedSetupNewton::create(
            sundials_check_pointer(SUNNonlinSol_Newton(this->y_.get(), context), "IDA", "SUNNonlinSol_Newton"),
            context),
        "IDA", "SUNNonlinSolNewEmpty"));
    this->memory_.reset(sundials_check_pointer(IDACreate(context), "IDA", "IDACreate"));
    void* mem = this->memory_.get();
    auto* data = this->data_.get();
    this->check(IDASetErrHandlerFn(mem, detail::ida_error_handler<S>, data), "IDASetErrHandlerFn");
    this->check(IDAInit(mem, detail::ida_residual<S>, t0, this->y_.get(), this->y_dot_.get()), "IDAInit");
    this->check(IDASVtolerances(mem, this->options_.relative_tolerance, this->atol_vector_.get()), "IDASVtolerances");
    this->check(IDASetUserData(mem, data), "IDASetUserData");
    this->check(IDASetNonlinearSolver(mem, this->nonlinear_solver_.get()), "IDASetNonlinearSolver");
    this->check(IDASetLinearSolver(mem, this->linear_solver_.get(), data->newton->matrix.get()), "IDASetLinearSolver");
    this->check(IDASetJacFn(mem, detail::ida_jacobian<S>), "IDASetJacFn");  // after the linear solver
    this->set_common_controls();
    if (this->options_.delta_cj_setup > 0.0)
      this->check(IDASetDeltaCjLSetup(mem, this->options_.delta_cj_setup), "IDASetDeltaCjLSetup");
  }

  int steps_on_factorization_ = 0;  ///< accepted steps taken with the current factorization
};

/// Ida's settings from generalized-alpha's (options_for, integrate/generalized_alpha_options.hpp).
inline IdaOptions integrator_options(std::type_identity<IdaOptions>, const GeneralizedAlphaOptions& options) {
  IdaOptions out;
  detail::set_from_generalized_alpha(out, options);
  return out;
}

} // namespace fetire::integrate
