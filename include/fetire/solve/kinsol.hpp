#pragma once
/// \file
/// solve_with_kinsol(): a SquareSystem solved by SUNDIALS KINSOL 6.4, Newton's method
/// with a backtracking line search (KIN_LINESEARCH), each Newton system solved by the sparse
/// direct solver KLU (SUNLinSol_KLU on a SUNSparseMatrix in CSC form) fed by the system's
/// analytic Jacobian. KLU analyses the fixed pattern at its first factorisation and only
/// refactorises the values afterwards. Theory, options and citations: docs/theory/solvers.md.
///
/// Links SUNDIALS::kinsol_shared, SUNDIALS::nvecserial_shared,
/// SUNDIALS::sunmatrixsparse_shared and SUNDIALS::sunlinsolklu_shared (all in fetire::fetire).

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "fetire/core/error.hpp"
#include "fetire/core/klu_solver.hpp"
#include "fetire/core/sundials_callback.hpp"
#include "fetire/solve/nonlinear_system.hpp"

namespace fetire::solve {

namespace detail {

/// RAII owners of the SUNDIALS objects of one KINSOL solve; members are destroyed in the
/// reverse order of their declaration, so the context goes last.
struct KinsolObjects {
  struct ContextFree {
    void operator()(SUNContext c) const { SUNContext_Free(&c); }
  };
  struct VectorFree {
    void operator()(N_Vector v) const { N_VDestroy(v); }
  };
  struct MatrixFree {
    void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
  };
  struct SolverFree {
    void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
  };
  struct MemoryFree {
    void operator()(void* m) const { KINFree(&m); }
  };
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree> context;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree> x, x_scale, f_scale;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixFree> matrix;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverFree> linear_solver;
  std::unique_ptr<void, MemoryFree> memory;

  /// Frees everything, the solver memory first and the context last.
  void release() {
    memory.reset();
    linear_solver.reset();
    matrix.reset();
    f_scale.reset();
    x_scale.reset();
    x.reset();
    context.reset();
  }
  ~KinsolObjects() { release(); }
};

/// The user data of the KINSOL callbacks: the system, workspaces, counters, and (from
/// CallbackFailures) the first exception a callback caught (rethrown after KINSol returns),
/// the last NumericalError message and the last text of KINSOL's error handler.
template <SquareSystem S>
struct KinsolUserData : fetire::detail::CallbackFailures {
  KinsolUserData(S& s, Eigen::Index size, const Eigen::VectorXd& start)
      : system(s), n(size), x(start), r(Eigen::VectorXd::Zero(size)), pattern_x(start) {}

  S& system;
  Eigen::Index n;
  Eigen::VectorXd x, r;        ///< copies of KINSOL's u and F (the system takes VectorXd)
  SparseJacobian jacobian;     ///< the system's last Jacobian
  SparseJacobian pattern;      ///< the first Jacobian: its pattern is the fixed one
  Eigen::VectorXd pattern_x;   ///< where `pattern` was evaluated (its values are reused there once)
  bool pattern_values_fresh = true;
  long function_evaluations = 0, jacobian_evaluations = 0;
};

template <SquareSystem S>
int kinsol_residual(N_Vector u, N_Vector f, void* user_data) {
  auto& d = *static_cast<KinsolUserData<S>*>(user_data);
  return fetire::detail::guarded_callback(d, [&] {
    d.x = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(u), d.n);
    ++d.function_evaluations;
    d.system.residual(d.x, d.r);
    if (d.r.size() != d.n) throw ArgumentError(fetire::detail::argument_message(
        "KINSOL: residual() output size", d.r.size(), "system.size() = " + std::to_string(d.n)));
    if (!d.r.allFinite()) {
      d.recoverable = "the residual is not finite";
      return 1;  // recoverable: KINSOL backs off the step
    }
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(f), d.n) = d.r;
    return 0;
  });
}

template <SquareSystem S>
int kinsol_jacobian(N_Vector u, N_Vector, SUNMatrix J, void* user_data, N_Vector, N_Vector) {
  auto& d = *static_cast<KinsolUserData<S>*>(user_data);
  return fetire::detail::guarded_callback(d, [&] {
    const Eigen::Map<const Eigen::VectorXd> u_map(N_VGetArrayPointer(u), d.n);
    const SparseJacobian* source = &d.jacobian;
    if (d.pattern_values_fresh && u_map == d.pattern_x) {
      source = &d.pattern;  // KINSOL's first Jacobian is at the start: reuse the one evaluated there
    } else {
      d.x = u_map;
      ++d.jacobian_evaluations;
      d.system.jacobian(d.x, d.jacobian);
      check_jacobian_pattern(d.jacobian, d.n, &d.pattern, "KINSOL");
      if (!Eigen::Map<const Eigen::VectorXd>(d.jacobian.valuePtr(), d.jacobian.nonZeros()).allFinite()) {
        d.recoverable = "the Jacobian is not finite";
        return 1;
      }
    }
    d.pattern_values_fresh = false;
    sunindextype* columns = SUNSparseMatrix_IndexPointers(J);
    sunindextype* rows = SUNSparseMatrix_IndexValues(J);
    double* values = SUNSparseMatrix_Data(J);
    for (Eigen::Index j = 0; j <= d.n; ++j) columns[j] = source->outerIndexPtr()[j];
    for (Eigen::Index k = 0; k < source->nonZeros(); ++k) {
      rows[k] = source->innerIndexPtr()[k];
      values[k] = source->valuePtr()[k];
    }
    return 0;
  });
}

template <SquareSystem S>
void kinsol_error_handler(int, const char* module, const char* function, char* message, void* user_data) {
  // KINSOL would print to stderr; keep the text for the exception instead (warnings too).
  fetire::detail::keep_solver_message(*static_cast<KinsolUserData<S>*>(user_data), module, function, message,
                                      "KINSOL");
}

/// The name of a SUNLinearSolver flag (the KLU module returns these), with its usual cause.
inline std::string sunls_flag_name(long flag) {
  switch (flag) {
    case SUNLS_SUCCESS: return "SUNLS_SUCCESS";
    case SUNLS_MEM_NULL: return "SUNLS_MEM_NULL";
    case SUNLS_ILL_INPUT: return "SUNLS_ILL_INPUT";
    case SUNLS_MEM_FAIL: return "SUNLS_MEM_FAIL";
    case SUNLS_PACKAGE_FAIL_UNREC: return "SUNLS_PACKAGE_FAIL_UNREC: KLU failed, e.g. on a singular Jacobian";
    case SUNLS_PACKAGE_FAIL_REC: return "SUNLS_PACKAGE_FAIL_REC: KLU failed recoverably";
    case SUNLS_LUFACT_FAIL: return "SUNLS_LUFACT_FAIL: singular Jacobian";
    default: return "SUNLS flag";
  }
}

/// Throws NumericalError when a SUNDIALS set-up call failed (a bug or an exhausted memory).
inline void kinsol_check(int flag, const char* call) {
  if (flag < 0) {
    char* name = KINGetReturnFlagName(flag);
    const std::string text = name ? name : "?";
    std::free(name);
    throw NumericalError(std::string("KINSOL: ") + call + " failed with flag " + std::to_string(flag) + " (" +
                         text + ")");
  }
}

template <typename P>
P kinsol_check_pointer(P pointer, const char* call) {
  if (!pointer) throw NumericalError(std::string("KINSOL: ") + call + " returned no object (out of memory?)");
  return pointer;
}

} // namespace detail

/// Solves F(x) = 0 by KINSOL's Newton method with line search and the KLU sparse direct
/// solver on the analytic Jacobian.
///
/// \param system the square system (held by reference; its residual() and jacobian() are
///   called with x in the units of its unknowns)
/// \param x in: the start, n entries (units of the unknowns); out: the solution, or on
///   failure the last iterate. Its storage is KINSOL's iterate vector.
/// \param options tolerances (on the scaled residual and step), iterations, scales
///   (x_scale, f_scale: KINSOL's D_u = 1/x_scale, D_F = 1/f_scale), jacobian_reuse,
///   max_step; bounds must be empty
/// \return the result (converged, iterations, norms at x, evaluations, KINSOL flag). On
///   return the system's last residual() call was at x.
/// \throws ArgumentError on bad options (with the option's name), a size mismatch or a
///   Jacobian whose pattern changes; NonlinearSolveError (a NumericalError) when the solve
///   does not converge, naming the iterations, the residual norm and the KINSOL flag; any
///   non-fetire exception of the system, unchanged.
template <SquareSystem S>
NonlinearSolveResult solve_with_kinsol(S& system, Eigen::VectorXd& x, const NonlinearSolveOptions& options = {}) {
  const Eigen::Index n = static_cast<Eigen::Index>(system.size());
  detail::check_nonlinear_options(options, n, x, "KINSOL");
  require_argument(options.lower_bounds.size() == 0 && options.upper_bounds.size() == 0,
                   "KINSOL: NonlinearSolveOptions.lower_bounds/upper_bounds", "given",
                   "empty (KINSOL has only sign constraints; use solve_with_ipopt for bounds)");
  const Eigen::VectorXd x_scale = detail::scale_or_ones(options.x_scale, n);
  const Eigen::VectorXd f_scale = detail::scale_or_ones(options.f_scale, n);

  detail::KinsolUserData<S> data(system, n, x);
  // The pattern, needed before the matrix is allocated; its values serve KINSOL's first setup.
  ++data.jacobian_evaluations;
  system.jacobian(data.x, data.pattern);
  detail::check_jacobian_pattern(data.pattern, n, nullptr, "KINSOL");

  detail::KinsolObjects k;
  SUNContext context = nullptr;
  detail::kinsol_check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
  k.context.reset(context);
  k.x.reset(detail::kinsol_check_pointer(N_VMake_Serial(n, x.data(), context), "N_VMake_Serial"));
  k.x_scale.reset(detail::kinsol_check_pointer(N_VNew_Serial(n, context), "N_VNew_Serial"));
  k.f_scale.reset(detail::kinsol_check_pointer(N_VNew_Serial(n, context), "N_VNew_Serial"));
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(k.x_scale.get()), n) = x_scale.cwiseInverse();
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(k.f_scale.get()), n) = f_scale.cwiseInverse();
  k.matrix.reset(detail::kinsol_check_pointer(
      SUNSparseMatrix(n, n, std::max<sunindextype>(data.pattern.nonZeros(), 1), CSC_MAT, context), "SUNSparseMatrix"));
  k.linear_solver.reset(
      detail::kinsol_check_pointer(SUNLinSol_KLU(k.x.get(), k.matrix.get(), context), "SUNLinSol_KLU"));
  // Not SUNDIALS' default COLAMD (AMD is about three times faster on the tire's Jacobian):
  // KluSolver's choice, METIS from KluSolver::metis_min_size unknowns on, AMD below.
  if (SUNLinSol_KLUSetOrdering(k.linear_solver.get(), 0) != SUNLS_SUCCESS)
    throw NumericalError("KINSOL: SUNLinSol_KLUSetOrdering(AMD) failed");
  static_assert(std::is_same_v<sun_klu_common, klu_l_common>, "SUNDIALS built with 64-bit indices");
  use_automatic_ordering(*SUNLinSol_KLUGetCommon(k.linear_solver.get()), n);
  k.memory.reset(detail::kinsol_check_pointer(KINCreate(context), "KINCreate"));
  void* mem = k.memory.get();
  detail::kinsol_check(KINSetErrHandlerFn(mem, detail::kinsol_error_handler<S>, &data), "KINSetErrHandlerFn");
  detail::kinsol_check(KINInit(mem, detail::kinsol_residual<S>, k.x.get()), "KINInit");
  detail::kinsol_check(KINSetUserData(mem, &data), "KINSetUserData");
  detail::kinsol_check(KINSetLinearSolver(mem, k.linear_solver.get(), k.matrix.get()), "KINSetLinearSolver");
  detail::kinsol_check(KINSetJacFn(mem, detail::kinsol_jacobian<S>), "KINSetJacFn");  // after the linear solver
  detail::kinsol_check(KINSetFuncNormTol(mem, options.residual_tolerance), "KINSetFuncNormTol");
  detail::kinsol_check(KINSetScaledStepTol(mem, options.step_tolerance), "KINSetScaledStepTol");
  detail::kinsol_check(KINSetNumMaxIters(mem, options.max_iterations), "KINSetNumMaxIters");
  detail::kinsol_check(KINSetMaxSetupCalls(mem, options.jacobian_reuse), "KINSetMaxSetupCalls");
  if (options.max_step > 0.0) detail::kinsol_check(KINSetMaxNewtonStep(mem, options.max_step), "KINSetMaxNewtonStep");

  const int flag = KINSol(mem, k.x.get(), KIN_LINESEARCH, k.x_scale.get(), k.f_scale.get());

  NonlinearSolveResult result;
  result.solver = "KINSOL";
  result.status = flag;
  {
    char* name = KINGetReturnFlagName(flag);
    result.status_name = name ? name : "?";
    std::free(name);
  }
  long iterations = 0;
  KINGetNumNonlinSolvIters(mem, &iterations);
  result.iterations = static_cast<int>(iterations);
  std::string detail_text = data.solver_message;
  if (flag == KIN_LSETUP_FAIL || flag == KIN_LSOLVE_FAIL || flag == KIN_LINSOLV_NO_RECOVERY) {
    long linear_flag = 0;
    KINGetLastLinFlag(mem, &linear_flag);
    detail_text += std::string(detail_text.empty() ? "" : "; ") + "linear solver flag " + std::to_string(linear_flag) +
                   " (" + detail::sunls_flag_name(linear_flag) + ")";
  }
  if (!data.recoverable.empty())
    detail_text += std::string(detail_text.empty() ? "" : "; ") + "last evaluation failure: " + data.recoverable;
  k.release();  // free SUNDIALS before calling the system again
  fetire::detail::rethrow_callback_failure(data);

  // x holds KINSOL's last iterate; evaluate there so the result (and the system's state) belong to x.
  ++data.function_evaluations;
  data.x = x;
  try {
    system.residual(data.x, data.r);
  } catch (const NumericalError& error) {
    data.r.setConstant(n, std::numeric_limits<double>::infinity());
    detail_text += std::string(detail_text.empty() ? "" : "; ") + "residual at the last iterate: " + error.what();
  }
  detail::set_residual_norms(result, data.r, f_scale);
  result.function_evaluations = data.function_evaluations;
  result.jacobian_evaluations = data.jacobian_evaluations;
  result.converged = flag >= 0 && result.scaled_residual_max_norm <= options.residual_tolerance;
  result.message = detail::compose_message(result, options.residual_tolerance, result.converged ? "" : detail_text);
  if (!result.converged) throw NonlinearSolveError(result);
  return result;
}

} // namespace fetire::solve
