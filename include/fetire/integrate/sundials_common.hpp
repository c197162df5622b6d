#pragma once
/// \file
/// What the SUNDIALS integrators (integrate/ida.hpp, integrate/cvode.hpp) share: the options
/// common to both, RAII owners of SUNDIALS objects, the absolute-tolerance vector with the
/// accuracy weight for rotational DOFs (33.3.4), checks of the system's fixed sparse pattern,
/// the forced-setup Newton wrapper ("keep decomposition", 33.3.8), the linear solver both use
/// (EliminationSolver: the 2n x 2n Newton system eliminated to the n x n
/// N = M + gamma dF/dq_dot + gamma^2 dF/dq, factorized by KLU) and the callbacks' data. The
/// class both integrators derive from is in integrate/sundials_shell.hpp. Theory and
/// citations: docs/theory/integrators-sundials.md.
///
/// Links SUNDIALS::nvecserial_shared, SUNDIALS::sunmatrixsparse_shared and
/// SUNDIALS::sunlinsolklu_shared (all in fetire::fetire).

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "fetire/core/error.hpp"
#include "fetire/core/klu_solver.hpp"
#include "fetire/core/sundials_callback.hpp"
#include "fetire/integrate/generalized_alpha_options.hpp"
#include "fetire/integrate/second_order_system.hpp"

namespace fetire::integrate {

/// Settings shared by the SUNDIALS integrators (Ida, Cvode). SI units; a default-constructed
/// value works. The state integrated is y = (q, v), v = q_dot.
struct SundialsOptions {
  /// Relative tolerance (scalar, for every component of y), dimensionless.
  double relative_tolerance = 1e-6;
  /// Absolute tolerance of the coordinates q, in their units (m; rad before the weight).
  double absolute_tolerance = 1e-8;
  /// Absolute tolerance of the rates v = q_dot, in their units (m/s; rad/s before the weight).
  double rate_absolute_tolerance = 1e-6;
  /// Accuracy weight for rotational DOFs w in [0.01, 1] (33.3.4): the absolute tolerances of
  /// the angles (system.coordinate_is_angle(k)) and of their rates are the ones above divided
  /// by w. w = 1: an angle in rad is held as accurately as a position in m; w = 0.1: ten times
  /// looser, so the angles weigh less in the step-size control. The relative tolerance is
  /// not weighted (SUNDIALS takes one scalar); see docs/theory/integrators-sundials.md.
  double rotational_accuracy_weight = 1.0;
  /// "Keep system matrix decomposition" (33.3.8): when true, the Newton matrix and its KLU
  /// factorization are kept for up to keep_decomposition_steps accepted steps (the
  /// integrator renews them earlier when its own heuristics ask); when false they are renewed
  /// at every step.
  bool keep_decomposition = true;
  /// Maximum number of accepted steps a factorization is kept, >= 1 ("Keep decomposition",
  /// 33.3.8: about 100 for a tire at rest, 10-20 for a rolling tire).
  int keep_decomposition_steps = 20;
  /// Maximum BDF order, 1..5.
  int max_order = 5;
  /// First step, s; 0: the integrator's estimate.
  double initial_step = 0.0;
  /// Largest step, s; 0: unlimited.
  double max_step = 0.0;
  /// Smallest step, s, > 0: when a step attempt fails at this size, step() throws. Without
  /// it an evaluation that fails from some time on lets the integrator creep towards that
  /// time until t + h == t (SUNDIALS' own minimum is 0).
  double min_step = 1e-12;
  /// Newton iterations per step attempt; 0: the SUNDIALS default (IDA 4, CVODE 3).
  int max_nonlinear_iterations = 0;
  /// Failed attempts (error test or Newton) allowed in one step before step() throws;
  /// 0: the SUNDIALS defaults (10 of each).
  int max_failures = 0;
};

namespace detail {

/// The settings a SUNDIALS integrator shares with generalized-alpha's (integrator_options,
/// integrate/generalized_alpha_options.hpp): its tolerances, the accuracy weight for rotational
/// DOFs, the kept factorisation, Newton's iteration limit, the first step, and as the largest
/// step generalized-alpha's fixed step (or its max_step when adaptive), so that both resolve
/// the same time scales. The rates' absolute tolerance is the coordinates' over one step.
inline void set_from_generalized_alpha(SundialsOptions& s, const GeneralizedAlphaOptions& o) {
  s.relative_tolerance = o.relative_tolerance;
  s.absolute_tolerance = o.absolute_tolerance;
  s.rate_absolute_tolerance = o.absolute_tolerance / o.step;
  s.rotational_accuracy_weight = o.rotational_accuracy_weight;
  s.keep_decomposition = o.keep_decomposition_steps > 0;
  s.keep_decomposition_steps = std::max(1, o.keep_decomposition_steps);
  s.max_nonlinear_iterations = o.max_newton_iterations;
  s.initial_step = o.step;
  s.max_step = o.adaptive ? (std::isfinite(o.max_step) ? o.max_step : 0.0) : o.step;
  s.min_step = o.min_step;
}

/// Deleters of SUNDIALS objects for std::unique_ptr.
struct SunContextFree {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct SunVectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct SunMatrixFree {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SunLinearSolverFree {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct SunNonlinearSolverFree {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
using SunContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, SunContextFree>;
using SunVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, SunVectorFree>;
using SunMatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, SunMatrixFree>;
using SunLinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SunLinearSolverFree>;
using SunNonlinearSolverPtr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, SunNonlinearSolverFree>;

/// Throws NumericalError naming the call when a SUNDIALS set-up call returned a failure.
inline void sundials_check(int flag, const char* integrator, const char* call) {
  if (flag < 0)
    throw NumericalError(std::string(integrator) + ": " + call + " failed with flag " + std::to_string(flag));
}

template <typename P>
P sundials_check_pointer(P pointer, const char* integrator, const char* call) {
  if (!pointer) throw NumericalError(std::string(integrator) + ": " + call + " returned no object (out of memory?)");
  return pointer;
}

/// The name of a SUNLinearSolver flag (KLU returns these), with its usual cause.
inline std::string linear_solver_flag_name(long flag) {
  switch (flag) {
    case SUNLS_SUCCESS: return "SUNLS_SUCCESS";
    case SUNLS_MEM_NULL: return "SUNLS_MEM_NULL";
    case SUNLS_ILL_INPUT: return "SUNLS_ILL_INPUT";
    case SUNLS_MEM_FAIL: return "SUNLS_MEM_FAIL";
    case SUNLS_PACKAGE_FAIL_UNREC: return "SUNLS_PACKAGE_FAIL_UNREC (KLU failed, e.g. on a singular matrix)";
    case SUNLS_PACKAGE_FAIL_REC: return "SUNLS_PACKAGE_FAIL_REC (KLU failed recoverably)";
    case SUNLS_LUFACT_FAIL: return "SUNLS_LUFACT_FAIL (singular Newton matrix)";
    default: return "linear solver flag " + std::to_string(flag);
  }
}

/// Checks the options shared by Ida and Cvode; throws ArgumentError naming the option.
inline void check_sundials_options(const SundialsOptions& o, const std::string& who) {
  require_argument(std::isfinite(o.relative_tolerance) && o.relative_tolerance >= 0.0,
                   who + "::Options.relative_tolerance", o.relative_tolerance, ">= 0 and finite");
  require_argument(std::isfinite(o.absolute_tolerance) && o.absolute_tolerance > 0.0,
                   who + "::Options.absolute_tolerance", o.absolute_tolerance, "> 0 and finite");
  require_argument(std::isfinite(o.rate_absolute_tolerance) && o.rate_absolute_tolerance > 0.0,
                   who + "::Options.rate_absolute_tolerance", o.rate_absolute_tolerance, "> 0 and finite");
  require_argument(o.rotational_accuracy_weight >= 0.01 && o.rotational_accuracy_weight <= 1.0,
                   who + "::Options.rotational_accuracy_weight", o.rotational_accuracy_weight,
                   "in [0.01, 1] (33.3.4)");
  require_argument(o.keep_decomposition_steps >= 1, who + "::Options.keep_decomposition_steps",
                   o.keep_decomposition_steps, ">= 1");
  require_argument(o.max_order >= 1 && o.max_order <= 5, who + "::Options.max_order", o.max_order, "in 1..5");
  require_argument(std::isfinite(o.initial_step) && o.initial_step >= 0.0, who + "::Options.initial_step",
                   o.initial_step, ">= 0 s (0: estimated)");
  require_argument(std::isfinite(o.max_step) && o.max_step >= 0.0, who + "::Options.max_step", o.max_step,
                   ">= 0 s (0: unlimited)");
  require_argument(std::isfinite(o.min_step) && o.min_step > 0.0, who + "::Options.min_step", o.min_step, "> 0 s");
  require_argument(o.max_step == 0.0 || o.max_step >= o.min_step, who + "::Options.max_step", o.max_step,
                   "0 or >= min_step");
  require_argument(o.max_nonlinear_iterations >= 0, who + "::Options.max_nonlinear_iterations",
                   o.max_nonlinear_iterations, ">= 0 (0: default)");
  require_argument(o.max_failures >= 0, who + "::Options.max_failures", o.max_failures, ">= 0 (0: default)");
}

/// The number of accepted steps a factorization may be used for (1 without keeping).
inline int kept_steps_limit(const SundialsOptions& o) { return o.keep_decomposition ? o.keep_decomposition_steps : 1; }

/// The absolute tolerances of y = (q, v), 2n entries (33.3.4): absolute_tolerance for the
/// coordinates, rate_absolute_tolerance for the rates, both divided by
/// rotational_accuracy_weight where system.coordinate_is_angle(k).
template <SecondOrderSystem S>
Eigen::VectorXd absolute_tolerance_vector(const S& system, const SundialsOptions& o) {
  const Eigen::Index n = static_cast<Eigen::Index>(system.size());
  Eigen::VectorXd atol(2 * n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double scale = system.coordinate_is_angle(k) ? 1.0 / o.rotational_accuracy_weight : 1.0;
    atol[k] = o.absolute_tolerance * scale;
    atol[n + k] = o.rate_absolute_tolerance * scale;
  }
  return atol;
}

/// The fixed sparse pattern of a system: the pattern of its first mass(), which jacobian_q()
/// and jacobian_qdot() must share on every evaluation (integrate/second_order_system.hpp).
struct FixedPattern {
  Eigen::Index n = 0;
  Eigen::VectorXi outer, inner;  ///< compressed columns (outer n + 1, inner nnz)

  Eigen::Index nonzeros() const { return inner.size(); }

  static FixedPattern of(const SparseMatrix& m) {
    FixedPattern p;
    p.n = m.cols();
    p.outer = Eigen::Map<const Eigen::VectorXi>(m.outerIndexPtr(), m.cols() + 1);
    p.inner = Eigen::Map<const Eigen::VectorXi>(m.innerIndexPtr(), m.nonZeros());
    return p;
  }
  bool matches(const SparseMatrix& m) const {
    if (m.rows() != n || m.cols() != n || !m.isCompressed() || m.nonZeros() != inner.size()) return false;
    return Eigen::Map<const Eigen::VectorXi>(m.outerIndexPtr(), n + 1) == outer &&
           Eigen::Map<const Eigen::VectorXi>(m.innerIndexPtr(), m.nonZeros()) == inner;
  }
  /// Throws ArgumentError unless the system's three matrices have this pattern.
  template <SecondOrderSystem S>
  void check(const S& system, const std::string& who) const {
    require_argument(matches(system.mass()) && matches(system.jacobian_q()) && matches(system.jacobian_qdot()),
                     who + ": pattern of mass(), jacobian_q(), jacobian_qdot()", "different or changed",
                     "one compressed n x n pattern shared by the three and fixed on every evaluation "
                     "(integrate/second_order_system.hpp)");
  }
};

/// A nonlinear solver that is SUNDIALS' Newton solver with one addition: it can be told to
/// renew the Newton matrix (call the linear solver setup) at its next solve. IDA 6.4 has no
/// setting for "at most N steps between setups" (only IDASetDeltaCjLSetup), but it passes its
/// own decision `callLSetup` to SUNNonlinSolSolve; this wrapper ORs the request into it.
/// Every other operation forwards to the wrapped Newton solver.
struct ForcedSetupNewton {
  SUNNonlinearSolver inner = nullptr;  ///< owned; freed with the wrapper
  bool force_setup = false;            ///< renew the matrix at the next solve (cleared there)

  static ForcedSetupNewton& of(SUNNonlinearSolver s) { return *static_cast<ForcedSetupNewton*>(s->content); }

  static SUNNonlinearSolver_Type gettype(SUNNonlinearSolver s) { return SUNNonlinSolGetType(of(s).inner); }
  static int initialize(SUNNonlinearSolver s) { return SUNNonlinSolInitialize(of(s).inner); }
  static int setup(SUNNonlinearSolver s, N_Vector y, void* mem) { return SUNNonlinSolSetup(of(s).inner, y, mem); }
  static int solve(SUNNonlinearSolver s, N_Vector y0, N_Vector ycor, N_Vector w, sunrealtype tol,
                   sunbooleantype call_setup, void* mem) {
    auto& self = of(s);
    const sunbooleantype setup_now = (call_setup || self.force_setup) ? SUNTRUE : SUNFALSE;
    self.force_setup = false;
    return SUNNonlinSolSolve(self.inner, y0, ycor, w, tol, setup_now, mem);
  }
  static int free_solver(SUNNonlinearSolver s) {
    if (!s) return 0;
    auto* self = static_cast<ForcedSetupNewton*>(s->content);
    if (self) {
      SUNNonlinSolFree(self->inner);
      delete self;
    }
    s->content = nullptr;
    SUNNonlinSolFreeEmpty(s);
    return 0;
  }
  static int setsysfn(SUNNonlinearSolver s, SUNNonlinSolSysFn f) { return SUNNonlinSolSetSysFn(of(s).inner, f); }
  static int setlsetupfn(SUNNonlinearSolver s, SUNNonlinSolLSetupFn f) {
    return SUNNonlinSolSetLSetupFn(of(s).inner, f);
  }
  static int setlsolvefn(SUNNonlinearSolver s, SUNNonlinSolLSolveFn f) {
    return SUNNonlinSolSetLSolveFn(of(s).inner, f);
  }
  static int setctestfn(SUNNonlinearSolver s, SUNNonlinSolConvTestFn f, void* data) {
    return SUNNonlinSolSetConvTestFn(of(s).inner, f, data);
  }
  static int setmaxiters(SUNNonlinearSolver s, int m) { return SUNNonlinSolSetMaxIters(of(s).inner, m); }
  static int getnumiters(SUNNonlinearSolver s, long* n) { return SUNNonlinSolGetNumIters(of(s).inner, n); }
  static int getcuriter(SUNNonlinearSolver s, int* i) { return SUNNonlinSolGetCurIter(of(s).inner, i); }
  static int getnumconvfails(SUNNonlinearSolver s, long* n) { return SUNNonlinSolGetNumConvFails(of(s).inner, n); }

  /// Wraps `inner` (taking ownership); the result is freed by SUNNonlinSolFree.
  static SUNNonlinearSolver create(SUNNonlinearSolver inner, SUNContext context) {
    SUNNonlinearSolver s = SUNNonlinSolNewEmpty(context);
    if (!s) {
      SUNNonlinSolFree(inner);
      return nullptr;
    }
    s->content = new ForcedSetupNewton{inner, false};
    s->ops->gettype = gettype;
    s->ops->initialize = initialize;
    s->ops->setup = setup;
    s->ops->solve = solve;
    s->ops->free = free_solver;
    s->ops->setsysfn = setsysfn;
    s->ops->setlsetupfn = setlsetupfn;
    s->ops->setlsolvefn = setlsolvefn;
    s->ops->setctestfn = setctestfn;
    s->ops->setmaxiters = setmaxiters;
    s->ops->getnumiters = getnumiters;
    s->ops->getcuriter = getcuriter;
    s->ops->getnumconvfails = getnumconvfails;
    return s;
  }
};

/// Which first-order Newton system EliminationSolver solves. Both reduce to the same n x n
///     N = M + gamma C + gamma^2 K,   K = dF/dq, C = dF/dq_dot, M = dF/dq_ddot,
/// with x = (x1, x2) and b = (b1, b2) split into the q and v parts
/// (docs/theory/integrators-sundials.md, equations (3)-(3c) and (8)-(9)).
enum class NewtonForm {
  /// CVODE: (I - gamma J) x = b, J = [[0, I], [-M^-1 K, -M^-1 C]], gamma = h l_0:
  /// N x2 = M b2 - gamma K b1, x1 = b1 + gamma x2                                        (9)
  ode,
  /// IDA: (dG/dy + cj dG/dy_dot) x = [[cj I, -I], [K, C + cj M]] x = b, gamma = 1/cj:
  /// N x2 = gamma (b2 - gamma K b1), x1 = gamma (b1 + x2)                                (3c)
  residual,
};

/// The custom SUNLinearSolver of Ida and Cvode [SUNLinSol, "Implementing a custom
/// SUNLinearSolver"]: type SUNLINEARSOLVER_DIRECT (matrix-based, so the integrators keep their
/// setup heuristics, their counters and their scaling of the solution for a stale gamma or
/// cj), id SUNLINEARSOLVER_CUSTOM. It owns "the matrix" the integrator is given, N (an n x n
/// SUNSparseMatrix in CSC form on the system's fixed pattern P), and the SUNLinSol_KLU that
/// factorizes it.
///
/// The integrator's matrix callback (IDA's Jacobian function, CVODE's linear-system function)
/// evaluates the system, calls save_jacobians() and fill(A, gamma); SUNDIALS then calls
/// setup, which factorizes N (KLU analyses P at the first factorization and afterwards only
/// refactorizes numerically) and, on success only, adopts the K, M and gamma that solve uses.
/// So every solve inverts exactly the first-order Newton matrix of the current factorization,
/// which is what SUNDIALS' solution scaling for a stale gamma or cj assumes.
struct EliminationSolver {
  NewtonForm form = NewtonForm::ode;
  FixedPattern pattern;                     ///< P, with Eigen's int indices
  std::vector<sunindextype> columns, rows;  ///< P in SUNDIALS' index type, written into N at each fill
  Eigen::VectorXd K, C, M;                  ///< values over P of the last saved Jacobians
  bool have_jacobians = false;              ///< K, C, M hold an evaluation (cleared by a reset)
  double filled_gamma = 0.0;                ///< the gamma of the N last written by fill
  Eigen::VectorXd factored_K, factored_M;   ///< K and M of the current factorization (solve uses them)
  double gamma = 0.0;                       ///< the gamma of the current factorization
  SunMatrixPtr matrix;                      ///< N: SUNDIALS' "A"
  SunVectorPtr x2, rhs2;                    ///< n-vectors of the reduced solve
  SunLinearSolverPtr klu;                   ///< factorizes N

  static EliminationSolver& of(SUNLinearSolver s) { return *static_cast<EliminationSolver*>(s->content); }

  /// Saves the system's current jacobian_q(), jacobian_qdot() and mass() (whose pattern the
  /// caller has checked to be P). No allocation: the value vectors have their size already.
  template <SecondOrderSystem S>
  void save_jacobians(const S& system) {
    const Eigen::Index nnz = pattern.nonzeros();
    K = Eigen::Map<const Eigen::VectorXd>(system.jacobian_q().valuePtr(), nnz);
    C = Eigen::Map<const Eigen::VectorXd>(system.jacobian_qdot().valuePtr(), nnz);
    M = Eigen::Map<const Eigen::VectorXd>(system.mass().valuePtr(), nnz);
    have_jacobians = true;
  }

  /// Writes N = M + gamma C + gamma^2 K of the saved Jacobians into A, the index arrays too
  /// (IDA zeroes the whole sparse matrix, indices included, before its Jacobian call).
  /// \param new_gamma h l_0 for CVODE, 1/cj for IDA, s
  /// \return false when an entry of N is not finite
  bool fill(SUNMatrix A, double new_gamma) {
    std::copy(columns.begin(), columns.end(), SUNSparseMatrix_IndexPointers(A));
    std::copy(rows.begin(), rows.end(), SUNSparseMatrix_IndexValues(A));
    double* values = SUNSparseMatrix_Data(A);
    const Eigen::Index nnz = pattern.nonzeros();
    for (Eigen::Index k = 0; k < nnz; ++k) values[k] = M[k] + new_gamma * C[k] + new_gamma * new_gamma * K[k];
    filled_gamma = new_gamma;
    return Eigen::Map<const Eigen::VectorXd>(values, nnz).allFinite();
  }

  /// x = (first-order Newton matrix of the factorization)^-1 b by the elimination of `form`;
  /// x and b have 2n entries and may be the same vector.
  /// \return SUNLS_SUCCESS or KLU's flag (positive: recoverable)
  int solve(SUNMatrix A, N_Vector x, N_Vector b) {
    const Eigen::Index n = pattern.n, nnz = pattern.nonzeros();
    const Eigen::Map<const SparseMatrix> K_f(n, n, nnz, pattern.outer.data(), pattern.inner.data(), factored_K.data());
    const Eigen::Map<const Eigen::VectorXd> b1(N_VGetArrayPointer(b), n), b2(N_VGetArrayPointer(b) + n, n);
    Eigen::Map<Eigen::VectorXd> rhs(N_VGetArrayPointer(rhs2.get()), n);
    if (form == NewtonForm::ode) {
      const Eigen::Map<const SparseMatrix> M_f(n, n, nnz, pattern.outer.data(), pattern.inner.data(),
                                               factored_M.data());
      rhs.noalias() = M_f * b2;
      rhs.noalias() -= gamma * (K_f * b1);  // (9) N x2 = M b2 - gamma K b1
    } else {
      rhs.noalias() = K_f * b1;
      rhs = gamma * (b2 - gamma * rhs);  // (3c) N x2 = gamma (b2 - gamma K b1)
    }
    const int flag = SUNLinSolSolve(klu.get(), A, x2.get(), rhs2.get(), 0.0);
    if (flag != SUNLS_SUCCESS) return flag;
    const Eigen::Map<const Eigen::VectorXd> v2(N_VGetArrayPointer(x2.get()), n);
    Eigen::Map<Eigen::VectorXd> x1(N_VGetArrayPointer(x), n), x2_out(N_VGetArrayPointer(x) + n, n);
    if (form == NewtonForm::ode)
      x1 = b1 + gamma * v2;  // (9) x1 = b1 + gamma x2
    else
      x1 = gamma * (b1 + v2);  // (3c) x1 = gamma (b1 + x2)
    x2_out = v2;  // b2 is no longer needed when x aliases b
    return SUNLS_SUCCESS;
  }

  // The SUNLinearSolver operations.
  static SUNLinearSolver_Type gettype(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID getid(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
  static int initialize(SUNLinearSolver s) {
    // IDA and CVODE initialize their linear solver at the start and again after every
    // IDAReInit / CVodeReInit; SUNLinSol_KLU would then analyse P anew. P is fixed, so once a
    // factorization exists it is kept and KLU goes on refactorizing (KLU itself factorizes
    // afresh, with new pivots, when its condition estimate deteriorates).
    auto& self = of(s);
    if (SUNLinSol_KLUGetNumeric(self.klu.get()) != nullptr) return SUNLS_SUCCESS;
    return SUNLinSolInitialize(self.klu.get());
  }
  static int setup(SUNLinearSolver s, SUNMatrix A) {
    auto& self = of(s);
    const int flag = SUNLinSolSetup(self.klu.get(), A);  // factorizes N
    if (flag == SUNLS_SUCCESS) {  // same sizes: copies without allocation
      self.factored_K = self.K;
      self.factored_M = self.M;
      self.gamma = self.filled_gamma;
    }
    return flag;
  }
  static int solve_system(SUNLinearSolver s, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype) {
    return of(s).solve(A, x, b);
  }
  static sunindextype lastflag(SUNLinearSolver s) { return SUNLinSolLastFlag(of(s).klu.get()); }
  static int free_solver(SUNLinearSolver s) {
    if (!s) return 0;
    delete static_cast<EliminationSolver*>(s->content);  // N, the KLU and the vectors with it
    s->content = nullptr;
    SUNLinSolFreeEmpty(s);
    return 0;
  }

  /// Creates the solver, its matrix N (n x n on P) and its KLU; SUNLinSolFree frees them all
  /// (before the context). The integrator passes `matrix` to IDASetLinearSolver /
  /// CVodeSetLinearSolver.
  /// \param solver "IDA" or "CVODE", for error messages
  /// \throws NumericalError when SUNDIALS cannot create an object
  static SUNLinearSolver create(NewtonForm form, const FixedPattern& pattern, SUNContext context, const char* solver) {
    auto self = std::make_unique<EliminationSolver>();
    self->form = form;
    self->pattern = pattern;
    self->columns.assign(pattern.outer.begin(), pattern.outer.end());
    self->rows.assign(pattern.inner.begin(), pattern.inner.end());
    const Eigen::Index nnz = pattern.nonzeros();
    for (Eigen::VectorXd* values : {&self->K, &self->C, &self->M, &self->factored_K, &self->factored_M})
      values->setZero(nnz);
    const auto n = static_cast<sunindextype>(pattern.n);
    self->matrix.reset(sundials_check_pointer(
        SUNSparseMatrix(n, n, std::max<sunindextype>(static_cast<sunindextype>(nnz), 1), CSC_MAT, context), solver,
        "SUNSparseMatrix"));
    std::copy(self->columns.begin(), self->columns.end(), SUNSparseMatrix_IndexPointers(self->matrix.get()));
    std::copy(self->rows.begin(), self->rows.end(), SUNSparseMatrix_IndexValues(self->matrix.get()));
    self->x2.reset(sundials_check_pointer(N_VNew_Serial(n, context), solver, "N_VNew_Serial"));
    self->rhs2.reset(sundials_check_pointer(N_VNew_Serial(n, context), solver, "N_VNew_Serial"));
    self->klu.reset(
        sundials_check_pointer(SUNLinSol_KLU(self->x2.get(), self->matrix.get(), context), solver, "SUNLinSol_KLU"));
    // Not SUNDIALS' default COLAMD: on the tire's Newton matrix (8282 unknowns) AMD takes
    // 0.34 s per factorisation and 2.4 M factor entries against 1.05 s and 5.8 M, METIS 0.17 s
    // per refactorisation against AMD's 0.22 s (core/klu_solver.hpp): KluSolver's choice.
    if (SUNLinSol_KLUSetOrdering(self->klu.get(), 0) != SUNLS_SUCCESS)
      throw NumericalError(std::string(solver) + ": SUNLinSol_KLUSetOrdering(AMD) failed");
    static_assert(std::is_same_v<sun_klu_common, klu_l_common>, "SUNDIALS built with 64-bit indices");
    use_automatic_ordering(*SUNLinSol_KLUGetCommon(self->klu.get()), n);
    SUNLinearSolver s = sundials_check_pointer(SUNLinSolNewEmpty(context), solver, "SUNLinSolNewEmpty");
    s->content = self.release();
    s->ops->gettype = gettype;
    s->ops->getid = getid;
    s->ops->initialize = initialize;
    s->ops->setup = setup;
    s->ops->solve = solve_system;
    s->ops->lastflag = lastflag;
    s->ops->free = free_solver;
    return s;
  }
};

/// What the callbacks of Ida and Cvode reach through user_data; their data structs derive
/// from it. It lives on the heap so that the integrator stays movable while SUNDIALS holds its
/// address.
template <SecondOrderSystem S>
struct IntegratorCallbackData : fetire::detail::CallbackFailures {
  S& system;
  Eigen::Index n;
  FixedPattern pattern;
  Eigen::VectorXd q, v;                 ///< copies of the SUNDIALS state (the system takes VectorXd)
  EliminationSolver* newton = nullptr;  ///< the linear solver's content (owned by the SUNLinearSolver)
  long long residual_evaluations = 0, jacobian_evaluations = 0;

  IntegratorCallbackData(S& s, const FixedPattern& p) : system(s), n(p.n), pattern(p), q(p.n), v(p.n) {}
};

} // namespace detail
} // namespace fetire::integrate
