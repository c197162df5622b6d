#pragma once
/// \file
/// solve_least_squares_with_ipopt(): bounded nonlinear least squares by Ipopt 3.11,
///
///     min_p  0.5 sum_i (w_i r_i(p))^2   subject to   lower <= p <= upper,
///
/// with m residuals r(p) of n parameters p (m >= 1, n >= 1) and a dense Jacobian J = dr/dp,
/// given by the caller or, when the problem has none, by finite differences (central, of
/// second order; one-sided of second order where a bound is closer than the step, so that
/// the residual is only ever evaluated inside the bounds). The gradient J^T W^2 r is exact
/// for the Jacobian used.
///
/// Hessian: the Gauss-Newton matrix J^T W^2 J is handed to Ipopt as its "exact" Hessian
/// (`hessian_approximation = exact`). It is positive semidefinite, so Ipopt's inertia
/// correction only has to regularise parameters that the data do not determine (a zero
/// column of J), and it is the true Hessian at a zero residual, where the iteration then
/// converges quadratically. The neglected term sum w_i^2 r_i grad^2 r_i only slows the
/// convergence (to linear) when the residual is large at the solution; limited-memory BFGS
/// would pick that term up, but converges slowly on the few-parameter, ill-conditioned
/// problems of curve fitting, and needs many iterations to learn what J^T J gives at once.
/// Needing no second derivatives of r is what makes finite differences sufficient.
///
/// Ipopt is an interior-point method: with `bound_relax_factor = 0` every iterate lies
/// strictly inside the bounds, so a residual need only be defined there, and
/// `honor_original_bounds = yes` keeps the returned point inside them. Ipopt writes nothing
/// (the application is created without its console journal). Theory: Wächter & Biegler,
/// Math. Program. 106 (2006) 25-57; docs/theory/solvers.md for the square-system wrapper
/// (ipopt.hpp), whose conventions this one follows. Links PkgConfig::IPOPT (in fetire::fetire).

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include <Eigen/Core>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "fetire/core/error.hpp"
#include "fetire/solve/ipopt.hpp"  // detail::ipopt_status_name

namespace fetire::solve {

/// r(p): writes the m residuals at the parameters p (r arrives sized m). Throw
/// NumericalError where the model is not defined at p: Ipopt then shortens its step. Any
/// other exception stops the solve and is rethrown by solve_least_squares_with_ipopt().
using LeastSquaresResidual = std::function<void(const Eigen::VectorXd& p, Eigen::VectorXd& r)>;

/// J(p) = dr/dp: writes the m x n Jacobian (J arrives sized m x n). Exceptions as for the
/// residual.
using LeastSquaresJacobian = std::function<void(const Eigen::VectorXd& p, Eigen::MatrixXd& J)>;

/// A bounded least-squares problem: the residuals, optionally their Jacobian, the bounds and
/// the weights.
struct BoundedLeastSquaresProblem {
  Eigen::Index residual_count = 0;   ///< m >= 1
  LeastSquaresResidual residual;     ///< r(p), required
  LeastSquaresJacobian jacobian;     ///< dr/dp; empty: finite differences (see the file's comment)
  Eigen::VectorXd lower_bounds;      ///< n entries; -infinity for none
  Eigen::VectorXd upper_bounds;      ///< n entries; +infinity for none; lower <= upper
  Eigen::VectorXd weights;           ///< w_i >= 0, m entries; empty: all 1
};

/// Options of solve_least_squares_with_ipopt().
struct LeastSquaresOptions {
  /// Ipopt's `tol`: the largest error of the scaled problem's optimality conditions (chiefly
  /// the gradient of the cost with respect to p_j / parameter_scale_j, bound multipliers
  /// taken off), in units of the cost.
  double tolerance = 1e-9;
  int max_iterations = 300;                 ///< Ipopt's `max_iter`
  /// Typical magnitude of each parameter (n entries > 0): Ipopt iterates on p_j / scale_j.
  /// Empty: max(abs(start_j), 1e-8) where the start is not zero, else 1.
  Eigen::VectorXd parameter_scale;
  /// Relative step of the finite differences, h_j = step max(abs(p_j), scale_j); 0 selects
  /// eps^(1/3) ~ 6e-6, the step that balances truncation and rounding for central differences.
  double finite_difference_step = 0.0;
  std::string linear_solver = "mumps";      ///< Ipopt's `linear_solver`
};

/// What solve_least_squares_with_ipopt() returns.
struct LeastSquaresResult {
  Eigen::VectorXd parameters;   ///< p at the end (inside the bounds)
  Eigen::VectorXd residuals;    ///< r(p) at `parameters`, unweighted
  double cost = 0.0;            ///< 0.5 sum (w_i r_i)^2 at `parameters`
  int iterations = 0;           ///< Ipopt's iteration count
  int status = 0;               ///< Ipopt's ApplicationReturnStatus
  std::string status_name;      ///< its name ("Solve_Succeeded", ...)
  /// Ipopt reports Solve_Succeeded or Solved_To_Acceptable_Level: a local minimiser (a
  /// stationary point of the cost on the box) within the tolerance.
  bool converged = false;
  long residual_evaluations = 0;  ///< calls of problem.residual, finite differences included
  long jacobian_evaluations = 0;  ///< Jacobians formed (analytic or by differences)
  /// The last NumericalError of the callbacks (a point where the residual is not defined and
  /// Ipopt shortened its step), empty if none.
  std::string last_evaluation_failure;
};

namespace detail {

/// "name[i]" (through a stream: GCC 12 warns falsely, -Wrestrict, on "[" + std::string).
inline std::string least_squares_indexed(const std::string& name, Eigen::Index i) {
  std::ostringstream out;
  out << name << '[' << i << ']';
  return out.str();
}

inline void check_least_squares_problem(const BoundedLeastSquaresProblem& problem, const Eigen::VectorXd& start,
                                        const LeastSquaresOptions& options) {
  const Eigen::Index n = start.size();
  const std::string at = "least squares (Ipopt): ";
  require_argument(static_cast<bool>(problem.residual), at + "BoundedLeastSquaresProblem.residual", "(empty)",
                   "a residual function");
  require_argument(problem.residual_count >= 1, at + "BoundedLeastSquaresProblem.residual_count",
                   problem.residual_count, ">= 1");
  require_argument(n >= 1, at + "number of parameters (start.size())", n, ">= 1");
  require_argument(problem.lower_bounds.size() == n, at + "BoundedLeastSquaresProblem.lower_bounds.size()",
                   problem.lower_bounds.size(), std::to_string(n) + " (one per parameter)");
  require_argument(problem.upper_bounds.size() == n, at + "BoundedLeastSquaresProblem.upper_bounds.size()",
                   problem.upper_bounds.size(), std::to_string(n) + " (one per parameter)");
  for (Eigen::Index j = 0; j < n; ++j) {
    const double lo = problem.lower_bounds[j], hi = problem.upper_bounds[j];
    if (!std::isnan(lo) && !std::isnan(hi) && lo <= hi && lo < std::numeric_limits<double>::infinity() &&
        hi > -std::numeric_limits<double>::infinity() && std::isfinite(start[j]) && start[j] >= lo && start[j] <= hi)
      continue;  // the messages are composed only when a check fails
    require_argument(!std::isnan(lo) && lo < std::numeric_limits<double>::infinity(),
                     at + least_squares_indexed("lower_bounds", j), lo, "a number or -infinity");
    require_argument(!std::isnan(hi) && hi > -std::numeric_limits<double>::infinity(),
                     at + least_squares_indexed("upper_bounds", j), hi, "a number or +infinity");
    require_argument(lo <= hi, at + least_squares_indexed("upper_bounds", j), hi,
                     ">= " + least_squares_indexed("lower_bounds", j) + " = " + std::to_string(lo));
    std::ostringstream range;
    range << "finite and inside the bounds [" << lo << ", " << hi << "]";
    require_argument(false, at + least_squares_indexed("start", j), start[j], range.str());
  }
  if (problem.weights.size() != 0) {
    require_argument(problem.weights.size() == problem.residual_count, at + "BoundedLeastSquaresProblem.weights.size()",
                     problem.weights.size(), std::to_string(problem.residual_count) + " (one per residual) or 0");
    for (Eigen::Index i = 0; i < problem.weights.size(); ++i)
      require_argument(std::isfinite(problem.weights[i]) && problem.weights[i] >= 0.0,
                       at + least_squares_indexed("weights", i), problem.weights[i], "finite and >= 0");
  }
  if (options.parameter_scale.size() != 0) {
    require_argument(options.parameter_scale.size() == n, at + "LeastSquaresOptions.parameter_scale.size()",
                     options.parameter_scale.size(), std::to_string(n) + " (one per parameter) or 0");
    for (Eigen::Index j = 0; j < n; ++j)
      require_argument(std::isfinite(options.parameter_scale[j]) && options.parameter_scale[j] > 0.0,
                       at + least_squares_indexed("parameter_scale", j), options.parameter_scale[j],
                       "finite and > 0");
  }
  require_argument(std::isfinite(options.tolerance) && options.tolerance > 0.0, at + "LeastSquaresOptions.tolerance",
                   options.tolerance, "> 0");
  require_argument(options.max_iterations >= 0, at + "LeastSquaresOptions.max_iterations", options.max_iterations,
                   ">= 0");
  require_argument(std::isfinite(options.finite_difference_step) && options.finite_difference_step >= 0.0 &&
                       options.finite_difference_step < 1.0,
                   at + "LeastSquaresOptions.finite_difference_step", options.finite_difference_step,
                   "in [0, 1) (0: eps^(1/3))");
  require_argument(!options.linear_solver.empty(), at + "LeastSquaresOptions.linear_solver", "\"\"",
                   "a linear solver Ipopt was built with (mumps)");
}

/// Evaluates the problem with counting, size checks and the caches Ipopt's callbacks share.
class LeastSquaresEvaluator {
public:
  LeastSquaresEvaluator(const BoundedLeastSquaresProblem& problem, Eigen::VectorXd scale, double step)
      : problem_(problem), scale_(std::move(scale)), step_(step), m_(problem.residual_count),
        weights_(problem.weights.size() ? problem.weights : Eigen::VectorXd::Ones(problem.residual_count)) {}

  /// r(p) into `r`; throws what the residual throws, ArgumentError for a wrong size,
  /// NumericalError for a value that is not finite.
  void residual(const Eigen::VectorXd& p, Eigen::VectorXd& r) {
    r.setZero(m_);
    ++residual_evaluations;
    problem_.residual(p, r);
    if (r.size() != m_)
      throw ArgumentError(fetire::detail::argument_message("least squares (Ipopt): residual() output size", r.size(),
                                                           std::to_string(m_) + " (residual_count)"));
    if (!r.allFinite()) throw NumericalError("least squares (Ipopt): the residual is not finite");
  }

  /// J(p) into `J`, analytic or by finite differences inside the bounds.
  void jacobian(const Eigen::VectorXd& p, Eigen::MatrixXd& J) {
    const Eigen::Index n = p.size();
    ++jacobian_evaluations;
    J.setZero(m_, n);
    if (problem_.jacobian) {
      problem_.jacobian(p, J);
      if (J.rows() != m_ || J.cols() != n)
        throw ArgumentError("least squares (Ipopt): jacobian() output is " + std::to_string(J.rows()) + " x " +
                            std::to_string(J.cols()) + ": expected " + std::to_string(m_) + " x " + std::to_string(n));
      if (!J.allFinite()) throw NumericalError("least squares (Ipopt): the Jacobian is not finite");
      return;
    }
    Eigen::VectorXd q = p, r1(m_), r2(m_), r0(m_);
    bool have_r0 = false;
    const auto at_p = [&]() -> const Eigen::VectorXd& {
      if (!have_r0) residual(p, r0);
      have_r0 = true;
      return r0;
    };
    const auto evaluate = [&](Eigen::Index j, double value, Eigen::VectorXd& r) {
      q[j] = value;
      try {
        residual(q, r);
      } catch (const NumericalError&) {
        q[j] = p[j];
        return false;
      }
      q[j] = p[j];
      return true;
    };
    for (Eigen::Index j = 0; j < n; ++j) {
      const double lo = problem_.lower_bounds[j], hi = problem_.upper_bounds[j];
      const double h = step_ * std::max(std::abs(p[j]), scale_[j]);
      const double room_up = hi - p[j], room_down = p[j] - lo;
      // Central differences where both neighbours are inside the bounds (and defined).
      if (room_up >= h && room_down >= h && evaluate(j, p[j] + h, r1) && evaluate(j, p[j] - h, r2)) {
        J.col(j) = (r1 - r2) / ((p[j] + h) - (p[j] - h));
        continue;
      }
      // Otherwise one-sided of second order, (-3 r0 + 4 r(h) - r(2h)) / (2h), towards the roomier
      // side first, then the other (a bound or an undefined neighbour on one side), else of
      // first order.
      bool done = false;
      for (const double direction : {room_up >= room_down ? 1.0 : -1.0, room_up >= room_down ? -1.0 : 1.0}) {
        const double hs = std::min(h, 0.5 * (direction > 0.0 ? room_up : room_down));
        if (hs <= 0.0) continue;
        if (evaluate(j, p[j] + direction * hs, r1)) {
          if (evaluate(j, p[j] + 2.0 * direction * hs, r2))
            J.col(j) = (4.0 * r1 - r2 - 3.0 * at_p()) / (2.0 * direction * hs);
          else
            J.col(j) = (r1 - at_p()) / (direction * hs);
          done = true;
          break;
        }
      }
      if (!done && room_up + room_down > 0.0)
        throw NumericalError("least squares (Ipopt): the residual is not defined next to the point, parameter " +
                             std::to_string(j));
      // lower == upper: a fixed parameter, its column stays 0
    }
  }

  const Eigen::VectorXd& weights() const { return weights_; }
  long residual_evaluations = 0, jacobian_evaluations = 0;

private:
  const BoundedLeastSquaresProblem& problem_;
  Eigen::VectorXd scale_;
  double step_;
  Eigen::Index m_;
  Eigen::VectorXd weights_;
};

/// The TNLP: objective 0.5 |W r|^2, no constraints, Hessian J^T W^2 J (lower triangle, dense).
/// r and J are cached with the point they belong to. Exceptions never enter Ipopt: a
/// NumericalError makes the callback return false (Ipopt shortens the step), any other is
/// kept, stops the solve and is rethrown by the wrapper.
class IpoptLeastSquaresProblem final : public Ipopt::TNLP {
public:
  using Index = Ipopt::Index;
  using Number = Ipopt::Number;

  IpoptLeastSquaresProblem(LeastSquaresEvaluator& evaluator, const BoundedLeastSquaresProblem& problem,
                           const Eigen::VectorXd& start, const Eigen::VectorXd& scale)
      : last_x(start), evaluator_(evaluator), problem_(problem), start_(start), scale_(scale), n_(start.size()) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = static_cast<Index>(n_);
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = static_cast<Index>(n_ * (n_ + 1) / 2);
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index, Number*, Number*) override {
    constexpr double none = 1e19;  // Ipopt's nlp_lower/upper_bound_inf
    for (Index j = 0; j < n; ++j) {
      x_l[j] = std::max(problem_.lower_bounds[j], -none);
      x_u[j] = std::min(problem_.upper_bounds[j], none);
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (init_z || init_lambda || !init_x) return false;
    for (Index j = 0; j < n; ++j) x[j] = start_[j];
    return true;
  }

  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index n, Number* x_scaling, bool& use_g_scaling,
                              Index, Number*) override {
    obj_scaling = 1.0;
    use_x_scaling = true;
    use_g_scaling = false;
    for (Index j = 0; j < n; ++j) x_scaling[j] = 1.0 / scale_[j];
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    return guarded([&] {
      residual_at(x);
      obj_value = 0.5 * evaluator_.weights().cwiseProduct(r_).squaredNorm();
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    return guarded([&] {
      residual_at(x);
      jacobian_at(x);
      Eigen::Map<Eigen::VectorXd>(grad_f, n) = J_.transpose() * evaluator_.weights().cwiseAbs2().cwiseProduct(r_);
    });
  }

  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }

  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override { return true; }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index, Index* iRow,
              Index* jCol, Number* values) override {
    if (!values) {  // the structure: the dense lower triangle, row by row
      Index k = 0;
      for (Index i = 0; i < static_cast<Index>(n_); ++i)
        for (Index j = 0; j <= i; ++j) {
          iRow[k] = i;
          jCol[k] = j;
          ++k;
        }
      return true;
    }
    return guarded([&] {
      jacobian_at(x);
      // Gauss-Newton: sigma J^T W^2 J
      const Eigen::MatrixXd WJ = evaluator_.weights().asDiagonal() * J_;
      const Eigen::MatrixXd H = obj_factor * (WJ.transpose() * WJ);
      Index k = 0;
      for (Eigen::Index i = 0; i < n_; ++i)
        for (Eigen::Index j = 0; j <= i; ++j) values[k++] = H(i, j);
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations = std::max<int>(iterations, iter);
    return !fatal;  // a fatal exception stops the solve (User_Requested_Stop)
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    finalized = true;
    last_x = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  // ---- what the wrapper reads after the solve ----
  int iterations = 0;
  bool finalized = false;
  Eigen::VectorXd last_x;  ///< finalize_solution's x, else the last point evaluated
  std::exception_ptr fatal;
  std::string recoverable;  ///< the last NumericalError of a callback

private:
  template <typename F>
  bool guarded(F&& f) {
    if (fatal) return false;
    try {
      f();
      return true;
    } catch (const NumericalError& error) {
      recoverable = error.what();
      return false;  // not defined here: Ipopt shortens the step
    } catch (...) {
      fatal = std::current_exception();
    }
    return false;
  }

  void residual_at(const Number* x) {
    const Eigen::Map<const Eigen::VectorXd> p(x, n_);
    if (have_r_ && p == r_at_) return;
    have_r_ = false;
    r_at_ = p;
    last_x = r_at_;
    evaluator_.residual(r_at_, r_);
    have_r_ = true;
  }

  void jacobian_at(const Number* x) {
    const Eigen::Map<const Eigen::VectorXd> p(x, n_);
    if (have_J_ && p == J_at_) return;
    have_J_ = false;
    J_at_ = p;
    evaluator_.jacobian(J_at_, J_);
    have_J_ = true;
  }

  LeastSquaresEvaluator& evaluator_;
  const BoundedLeastSquaresProblem& problem_;
  Eigen::VectorXd start_, scale_;
  Eigen::Index n_;
  Eigen::VectorXd r_at_, r_, J_at_;
  Eigen::MatrixXd J_;
  bool have_r_ = false, have_J_ = false;
};

} // namespace detail

/// Minimises 0.5 sum_i (w_i r_i(p))^2 over lower <= p <= upper with Ipopt, the Gauss-Newton
/// Hessian as its exact Hessian (see the file's comment).
///
/// Ipopt options set: `tol` = options.tolerance, `max_iter`, `acceptable_iter` beyond
/// max_iterations (no early "acceptable" stop: `converged` means Ipopt's own test passed),
/// `hessian_approximation = exact`, `nlp_scaling_method = user-scaling` (p_j scaled by
/// 1 / parameter_scale_j, the cost unscaled), `bound_relax_factor = 0` and
/// `honor_original_bounds = yes` (the residual is only evaluated inside the bounds, the result
/// lies inside them), `mu_strategy = adaptive` (the barrier parameter follows the progress,
/// which suits bounds that are mostly inactive), `linear_solver`, `print_level = 0`.
///
/// \param problem residuals (m), optional Jacobian, bounds (n), optional weights
/// \param start the start, n entries inside the bounds (Ipopt moves it strictly inside)
/// \param options tolerance, iterations, parameter scaling, finite-difference step, linear solver
/// \return the parameters, residuals and cost at the end, iterations, Ipopt's status; the
///   result is returned whether or not Ipopt converged (`converged` says)
/// \throws ArgumentError for bad sizes, bounds (lower > upper, NaN), a start outside the
///   bounds, bad weights, scales or options, a residual or Jacobian of the wrong size;
///   NumericalError when the residual at the start is not defined or an option is refused;
///   any other exception of the callbacks, unchanged
inline LeastSquaresResult solve_least_squares_with_ipopt(const BoundedLeastSquaresProblem& problem,
                                                         const Eigen::VectorXd& start,
                                                         const LeastSquaresOptions& options = {}) {
  detail::check_least_squares_problem(problem, start, options);
  const Eigen::Index n = start.size();
  Eigen::VectorXd scale = options.parameter_scale;
  if (scale.size() == 0) {
    scale.resize(n);
    for (Eigen::Index j = 0; j < n; ++j) scale[j] = start[j] != 0.0 ? std::max(std::abs(start[j]), 1e-8) : 1.0;
  }
  const double step = options.finite_difference_step > 0.0 ? options.finite_difference_step
                                                           : std::cbrt(std::numeric_limits<double>::epsilon());
  detail::LeastSquaresEvaluator evaluator(problem, scale, step);
  {
    // The start must be evaluable: Ipopt cannot recover from a failure at its first point.
    Eigen::VectorXd r;
    try {
      evaluator.residual(start, r);
    } catch (const NumericalError& error) {
      throw NumericalError(std::string("least squares (Ipopt): the residual at the start is not defined: ") +
                           error.what());
    }
  }

  auto* raw = new detail::IpoptLeastSquaresProblem(evaluator, problem, start, scale);
  Ipopt::SmartPtr<Ipopt::TNLP> tnlp = raw;  // reference-counted: never a stack object

  // No console journal: the library never prints.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false, false);
  Ipopt::SmartPtr<Ipopt::OptionsList> o = app->Options();
  bool ok = true;
  ok &= o->SetIntegerValue("print_level", 0);
  ok &= o->SetNumericValue("tol", options.tolerance);
  ok &= o->SetIntegerValue("max_iter", options.max_iterations);
  ok &= o->SetIntegerValue("acceptable_iter", options.max_iterations + 1);
  ok &= o->SetStringValue("hessian_approximation", "exact");
  ok &= o->SetStringValue("nlp_scaling_method", "user-scaling");
  ok &= o->SetNumericValue("bound_relax_factor", 0.0);
  ok &= o->SetStringValue("honor_original_bounds", "yes");
  ok &= o->SetStringValue("mu_strategy", "adaptive");
  const bool solver_ok = o->SetStringValue("linear_solver", options.linear_solver);
  require_argument(solver_ok, "least squares (Ipopt): LeastSquaresOptions.linear_solver", options.linear_solver,
                   "a linear solver Ipopt knows (mumps)");
  if (!ok) throw NumericalError("least squares (Ipopt): an option was refused (a different Ipopt version?)");

  Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(tnlp);
  if (raw->fatal) std::rethrow_exception(raw->fatal);

  LeastSquaresResult result;
  result.status = static_cast<int>(status);
  result.status_name = detail::ipopt_status_name(status);
  result.iterations = raw->iterations;
  if (Ipopt::IsValid(app->Statistics())) result.iterations = app->Statistics()->IterationCount();
  result.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  // The point Ipopt returns, kept inside the bounds (honor_original_bounds does it; the clamp
  // only removes the last rounding of Ipopt's unscaling).
  result.parameters = raw->last_x.cwiseMax(problem.lower_bounds).cwiseMin(problem.upper_bounds);
  evaluator.residual(result.parameters, result.residuals);
  result.cost = 0.5 * evaluator.weights().cwiseProduct(result.residuals).squaredNorm();
  result.last_evaluation_failure = raw->recoverable;
  result.residual_evaluations = evaluator.residual_evaluations;
  result.jacobian_evaluations = evaluator.jacobian_evaluations;
  return result;
}

} // namespace fetire::solve
