#pragma once
/// \file
/// The seam of the nonlinear solvers (namespace fetire::solve): a square system of
/// equations F(x) = 0 with an analytic sparse Jacobian of fixed pattern, the options every
/// back end reads, the result every back end returns, and the error thrown when a solve
/// does not converge. The back ends sit in their own headers because they pull in heavy
/// libraries: solve/kinsol.hpp (SUNDIALS KINSOL, Newton with line search, KLU) and
/// solve/ipopt.hpp (Ipopt, F(x) = 0 as equality constraints). Theory and citations:
/// docs/theory/solvers.md. The solvers know nothing about tires.
///
/// | expression (`s` a `S&`, `x` a `const Eigen::VectorXd&`) | meaning |
/// |---|---|
/// | `s.size()` | number n >= 1 of unknowns and of equations (convertible to `Eigen::Index`) |
/// | `s.residual(x, r)` | writes F(x) into `r` (an `Eigen::VectorXd&` that arrives sized n); units of each equation (N, N m, ...) |
/// | `s.jacobian(x, J)` | writes dF/dx at x into `J` (a `SparseJacobian&`, n x n, compressed, column-major, int indices), with **the same sparsity pattern at every call**; J(i, j) = dF_i/dx_j |
///
/// The system is held by reference and may change its own state in both calls (a tire
/// keeps its Data there). Either call may throw: a `fetire::NumericalError` means "cannot
/// evaluate at this x" (for example a degenerate element) and is recoverable (the solver
/// shortens the step or reports failure); any other exception stops the solve and is
/// rethrown by it unchanged. The first Jacobian, evaluated at the start to learn the pattern
/// before the back end is created, is outside the back end: its exceptions propagate as they are.
///
/// **Scaling.** The unknowns of a tire mix metres and radians and its equations mix N and
/// N m. Options::x_scale[i] is a typical magnitude of x_i and Options::f_scale[i] one of
/// F_i, both in the units of that entry; the solvers work with x_i / x_scale[i] and
/// F_i / f_scale[i], and every tolerance below is on these scaled quantities.
///
/// **Convergence** means, for every back end alike, max_i |F_i(x)| / f_scale[i] <=
/// residual_tolerance at the returned x, evaluated once more by the wrapper after the
/// back end stops (so the system's last residual() call is at the returned x).

#include <cmath>
#include <concepts>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fetire/core/error.hpp"
#include "fetire/core/sparse.hpp"

namespace fetire::solve {

/// The Jacobian type of a SquareSystem: fetire's sparse matrix (core/sparse.hpp), the layout
/// KLU, Ipopt's triplets and Spectra are fed from.
using SparseJacobian = SparseMatrix;

/// A square nonlinear system F(x) = 0 with a sparse Jacobian of fixed pattern (see the
/// table in this file's documentation).
template <typename S>
concept SquareSystem = requires(S& s, const Eigen::VectorXd& x, Eigen::VectorXd& r, SparseJacobian& J) {
  { s.size() } -> std::convertible_to<Eigen::Index>;
  s.residual(x, r);
  s.jacobian(x, J);
};

/// How Ipopt forms the Hessian of the Lagrangian (docs/theory/solvers.md, "Hessian").
enum class IpoptHessian {
  /// W = 0 (declared with no non-zeros). For a square system with a non-singular Jacobian
  /// the primal step is fixed by J dx = -F alone, so W only changes the multipliers: the
  /// iterates are Newton's, at no cost. The default.
  zero,
  /// Ipopt's limited-memory quasi-Newton approximation (`hessian_approximation =
  /// limited-memory`), for comparison.
  limited_memory
};

/// Options of the square nonlinear solvers (solve_with_kinsol, solve_with_ipopt).
struct NonlinearSolveOptions {
  /// Convergence: max_i |F_i(x)| / f_scale[i] <= residual_tolerance (dimensionless, > 0).
  double residual_tolerance = 1e-10;
  /// Stop on stagnation when the scaled step is below this (dimensionless, > 0). KINSOL:
  /// `KINSetScaledStepTol` (max_i |dx_i| / (|x_i| + x_scale[i])); Ipopt: its own tiny-step
  /// test. A stop on the step is a failure unless the residual test also holds.
  double step_tolerance = 1e-13;
  /// Maximum nonlinear iterations (>= 1).
  int max_iterations = 100;
  /// Typical magnitude of each unknown, in its unit (m, rad, ...); empty = all 1; else n
  /// positive finite values.
  Eigen::VectorXd x_scale;
  /// Typical magnitude of each equation, in its unit (N, N m, ...); empty = all 1; else n
  /// positive finite values.
  Eigen::VectorXd f_scale;
  /// Lower and upper bounds on x (Ipopt only; KINSOL rejects them). Empty = none; else n
  /// values, -inf / +inf (or beyond -+1e19) for "no bound", lower <= upper.
  Eigen::VectorXd lower_bounds, upper_bounds;

  /// KINSOL only: nonlinear iterations between Jacobian evaluations (`KINSetMaxSetupCalls`).
  /// 1 = exact Newton (the default); > 1 = modified Newton, for expensive Jacobians.
  int jacobian_reuse = 1;
  /// KINSOL only: largest scaled Newton step (`KINSetMaxNewtonStep`); 0 = KINSOL's default
  /// (1000 max(||D_x x0||_2, 1)).
  double max_step = 0.0;

  /// Ipopt only: the Hessian of the Lagrangian.
  IpoptHessian hessian = IpoptHessian::zero;
  /// Ipopt only: its sparse symmetric indefinite solver (`linear_solver`); Debian's Ipopt
  /// 3.11 has MUMPS.
  std::string ipopt_linear_solver = "mumps";
};

/// Result of a square nonlinear solve; every norm is evaluated at the returned x.
struct NonlinearSolveResult {
  bool converged = false;             ///< the residual test held at the returned x
  int iterations = 0;                 ///< nonlinear iterations the back end took
  double scaled_residual_max_norm = 0.0;  ///< max_i |F_i| / f_scale[i], what the tolerance is compared with
  double scaled_residual_two_norm = 0.0;  ///< sqrt(sum_i (F_i / f_scale[i])^2)
  double residual_max_norm = 0.0;     ///< max_i |F_i|, unscaled (mixed units)
  long function_evaluations = 0;      ///< residual() calls, including the wrapper's final one
  long jacobian_evaluations = 0;      ///< jacobian() calls
  std::string solver;                 ///< "KINSOL" or "Ipopt"
  int status = 0;                     ///< the back end's own flag (KINSOL flag, Ipopt ApplicationReturnStatus)
  std::string status_name;            ///< its name (e.g. KIN_LINESEARCH_NONCONV, Infeasible_Problem_Detected)
  std::string message;                ///< one line: what happened, with the numbers
};

/// A square nonlinear solve that did not converge; `result()` holds its numbers and the
/// solver's x holds the last iterate.
class NonlinearSolveError : public NumericalError {
public:
  explicit NonlinearSolveError(NonlinearSolveResult result)
      : NumericalError(result.message), result_(std::move(result)) {}
  /// The result of the failed solve.
  const NonlinearSolveResult& result() const noexcept { return result_; }

private:
  NonlinearSolveResult result_;
};

namespace detail {

/// Checks the options against the system size n and the start x (ArgumentError otherwise).
inline void check_nonlinear_options(const NonlinearSolveOptions& o, Eigen::Index n, const Eigen::VectorXd& x,
                                    const std::string& solver) {
  const std::string where = solver + ": ";
  require_argument(n >= 1, where + "system.size()", n, ">= 1");
  require_argument(x.size() == n, where + "x.size()", x.size(), "system.size() = " + std::to_string(n));
  require_argument(x.allFinite(), where + "x (start)", "non-finite entries", "finite values");
  require_argument(std::isfinite(o.residual_tolerance) && o.residual_tolerance > 0.0,
                   where + "NonlinearSolveOptions.residual_tolerance", o.residual_tolerance, "a finite number > 0");
  require_argument(std::isfinite(o.step_tolerance) && o.step_tolerance > 0.0,
                   where + "NonlinearSolveOptions.step_tolerance", o.step_tolerance, "a finite number > 0");
  require_argument(o.max_iterations >= 1, where + "NonlinearSolveOptions.max_iterations", o.max_iterations, ">= 1");
  for (const auto& [vector, name] : {std::pair{&o.x_scale, "x_scale"}, std::pair{&o.f_scale, "f_scale"}}) {
    const std::string full = where + "NonlinearSolveOptions." + name;
    require_argument(vector->size() == 0 || vector->size() == n, full + ".size()", vector->size(),
                     "0 (all 1) or system.size() = " + std::to_string(n));
    for (Eigen::Index i = 0; i < vector->size(); ++i)
      require_argument(std::isfinite((*vector)[i]) && (*vector)[i] > 0.0, full + "[" + std::to_string(i) + "]",
                       (*vector)[i], "a finite number > 0");
  }
  for (const auto& [vector, name] :
       {std::pair{&o.lower_bounds, "lower_bounds"}, std::pair{&o.upper_bounds, "upper_bounds"}}) {
    const std::string full = where + "NonlinearSolveOptions." + name;
    require_argument(vector->size() == 0 || vector->size() == n, full + ".size()", vector->size(),
                     "0 (no bounds) or system.size() = " + std::to_string(n));
    for (Eigen::Index i = 0; i < vector->size(); ++i)
      require_argument(!std::isnan((*vector)[i]), full + "[" + std::to_string(i) + "]", (*vector)[i],
                       "a number or an infinity");
  }
  if (o.lower_bounds.size() == n && o.upper_bounds.size() == n)
    for (Eigen::Index i = 0; i < n; ++i)
      require_argument(o.lower_bounds[i] <= o.upper_bounds[i],
                       where + "NonlinearSolveOptions.lower_bounds[" + std::to_string(i) + "]", o.lower_bounds[i],
                       "<= upper_bounds[" + std::to_string(i) + "] = " + std::to_string(o.upper_bounds[i]));
  require_argument(o.jacobian_reuse >= 1, where + "NonlinearSolveOptions.jacobian_reuse", o.jacobian_reuse, ">= 1");
  require_argument(std::isfinite(o.max_step) && o.max_step >= 0.0, where + "NonlinearSolveOptions.max_step",
                   o.max_step, "a finite number >= 0 (0 = the solver's default)");
}

/// The scale vector, or ones when empty.
inline Eigen::VectorXd scale_or_ones(const Eigen::VectorXd& scale, Eigen::Index n) {
  return scale.size() == 0 ? Eigen::VectorXd::Ones(n) : scale;
}

/// Fills the norms of `result` from the residual r and the residual scale.
inline void set_residual_norms(NonlinearSolveResult& result, const Eigen::VectorXd& r, const Eigen::VectorXd& f_scale) {
  const Eigen::VectorXd scaled = r.cwiseQuotient(f_scale);
  result.scaled_residual_max_norm = scaled.size() ? scaled.cwiseAbs().maxCoeff() : 0.0;
  result.scaled_residual_two_norm = scaled.norm();
  result.residual_max_norm = r.size() ? r.cwiseAbs().maxCoeff() : 0.0;
  if (!r.allFinite()) {  // a NaN must not pass the tolerance test
    result.scaled_residual_max_norm = result.scaled_residual_two_norm = result.residual_max_norm =
        std::numeric_limits<double>::infinity();
  }
}

/// The one-line message of a result: solver, outcome, iterations, norms, status.
inline std::string compose_message(const NonlinearSolveResult& r, double tolerance, const std::string& detail) {
  std::ostringstream out;
  out.precision(3);
  out << r.solver << (r.converged ? ": converged" : ": did not converge") << " after " << r.iterations
      << " iterations: scaled residual max-norm " << std::scientific << r.scaled_residual_max_norm
      << (r.converged ? " <= " : " > ") << "tolerance " << tolerance << " (scaled 2-norm "
      << r.scaled_residual_two_norm << ", unscaled max-norm " << r.residual_max_norm << "); "
      << r.function_evaluations << " residual and " << r.jacobian_evaluations << " Jacobian evaluations; "
      << r.solver << " status " << r.status << " (" << r.status_name << ")";
  if (!detail.empty()) out << ": " << detail;
  return out.str();
}

/// Checks a Jacobian returned by the system: size, compressed, and the pattern of the first
/// call (outer and inner index arrays). Throws ArgumentError (fatal to the solve).
inline void check_jacobian_pattern(const SparseJacobian& J, Eigen::Index n, const SparseJacobian* reference,
                                   const std::string& solver) {
  require_argument(J.rows() == n && J.cols() == n, solver + ": jacobian() size",
                   std::to_string(J.rows()) + " x " + std::to_string(J.cols()),
                   std::to_string(n) + " x " + std::to_string(n));
  require_argument(J.isCompressed(), solver + ": jacobian()", "an uncompressed matrix",
                   "a compressed matrix (call makeCompressed())");
  if (!reference) return;
  bool same = J.nonZeros() == reference->nonZeros();
  for (Eigen::Index j = 0; same && j <= n; ++j) same = J.outerIndexPtr()[j] == reference->outerIndexPtr()[j];
  for (Eigen::Index k = 0; same && k < J.nonZeros(); ++k) same = J.innerIndexPtr()[k] == reference->innerIndexPtr()[k];
  require_argument(same, solver + ": jacobian() sparsity pattern",
                   std::to_string(J.nonZeros()) + " non-zeros in another pattern",
                   "the pattern of the first call (" + std::to_string(reference->nonZeros()) + " non-zeros)");
}

} // namespace detail
} // namespace fetire::solve
