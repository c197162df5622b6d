#pragma once
/// \file
/// GeneralizedAlpha<System>: the Chung-Hulbert generalized-alpha method for a
/// SecondOrderSystem (integrate/second_order_system.hpp), with HHT-alpha as the special
/// case alpha_m = 0, in the form of Arnold and Bruls (2007): the residual form
/// F(t, q, q_dot, q_ddot) = 0 holds exactly at t_{n+1}, and the Newmark formulas advance
/// q and q_dot with pseudo-accelerations a. For linear systems this is the original
/// method; for nonlinear ones (a mass matrix M(q) included) it stays second order and
/// its Newton matrix is the exact derivative of the step's residual.
///
/// Each step solves for q_ddot_{n+1} by Newton with the Newton matrix
///     S = M + h gamma' dF/dq_dot + h^2 beta' dF/dq,  beta' = beta (1 - alpha_f)/(1 - alpha_m),
///                                                   gamma' = gamma (1 - alpha_f)/(1 - alpha_m),
/// factorised by KLU (core/klu_solver.hpp: the pattern analysed once, later matrices
/// refactorised with the same pivot order) and kept for up to `keep_decomposition_steps`
/// steps; a stale factorisation is renewed when Newton converges slowly. Fixed step, or
/// adaptive step from the local error estimate
///     e = (beta - (alpha_f - alpha_m)/2 - 1/6) h^2 (q_ddot_{n+1} - q_ddot_n).
/// Derivations, options and citations: docs/theory/integrators.md.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>
// Not used here since KLU replaced SparseLU; tests/integrate/test_simulation.cpp still takes
// Eigen::SparseLU from this header. Remove once it includes <Eigen/SparseLU> itself.
#include <Eigen/SparseLU>

#include "fetire/core/error.hpp"
#include "fetire/core/klu_solver.hpp"
#include "fetire/integrate/anderson_acceleration.hpp"
#include "fetire/integrate/integrator.hpp"
#include "fetire/integrate/second_order_system.hpp"

namespace fetire::integrate {

namespace detail {
/// Adds the wall time from its construction to its destruction to `total` (s).
class PhaseTimer {
public:
  explicit PhaseTimer(double& total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  ~PhaseTimer() { total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

private:
  double& total_;
  std::chrono::steady_clock::time_point start_;
};
} // namespace detail

/// Which member of the alpha family.
enum class AlphaScheme {
  generalized_alpha,  ///< Chung-Hulbert: alpha_m = (2 rho - 1)/(rho + 1), alpha_f = rho/(rho + 1), rho in [0, 1]
  hht,                ///< Hilber-Hughes-Taylor: alpha_m = 0, alpha_f = (1 - rho)/(1 + rho), rho in [1/2, 1]
};

/// The four parameters of an alpha scheme (Chung and Hulbert's sign convention: the
/// equation of motion is weighted at t_{n+1-alpha_m} and t_{n+1-alpha_f}).
struct AlphaParameters {
  double alpha_m = 0.5, alpha_f = 0.5, gamma = 0.5, beta = 0.25;
};

/// Parameters from the spectral radius at infinite step, second order and unconditionally
/// stable for linear systems: gamma = 1/2 - alpha_m + alpha_f, beta = (1 - alpha_m + alpha_f)^2 / 4.
/// \param rho_infinity spectral radius for h omega -> infinity, in [0, 1] ([1/2, 1] for HHT)
/// \throws ArgumentError for rho_infinity out of range.
inline AlphaParameters alpha_parameters(AlphaScheme scheme, double rho_infinity) {
  AlphaParameters p;
  if (scheme == AlphaScheme::hht) {
    require_argument(rho_infinity >= 0.5 && rho_infinity <= 1.0, "rho_infinity (HHT)", rho_infinity,
                     "a value in [0.5, 1] (HHT-alpha cannot damp more; use the generalized-alpha scheme)");
    p.alpha_m = 0.0;
    p.alpha_f = (1.0 - rho_infinity) / (1.0 + rho_infinity);
  } else {
    require_argument(rho_infinity >= 0.0 && rho_infinity <= 1.0, "rho_infinity", rho_infinity,
                     "a value in [0, 1]");
    p.alpha_m = (2.0 * rho_infinity - 1.0) / (rho_infinity + 1.0);
    p.alpha_f = rho_infinity / (rho_infinity + 1.0);
  }
  p.gamma = 0.5 - p.alpha_m + p.alpha_f;
  const double s = 1.0 - p.alpha_m + p.alpha_f;
  p.beta = 0.25 * s * s;
  return p;
}

/// Settings of GeneralizedAlpha. A default-constructed one works (fixed step 1 ms).
struct GeneralizedAlphaOptions {
  AlphaScheme scheme = AlphaScheme::generalized_alpha;
  double rho_infinity = 0.8;         ///< spectral radius at infinite step, [0, 1] ([0.5, 1] for HHT)
  double step = 1e-3;                ///< the fixed step, or the first step when adaptive, s
  bool adaptive = false;             ///< control the step by the local error estimate
  double min_step = 1e-10;           ///< below this a failing step is an IntegrationError, s
  double max_step = std::numeric_limits<double>::infinity();  ///< adaptive steps stay below, s
  double relative_tolerance = 1e-4;  ///< per coordinate, of |q_k|
  double absolute_tolerance = 1e-6;  ///< per coordinate, in the coordinate's unit (m or rad)
  /// Weight of rotational coordinates (system.coordinate_is_angle) in the error and Newton
  /// norms, [0.01, 1]: the manual's "accuracy weight for rotational DOFs" (33.3.4); below 1
  /// angles may carry a larger error (tolerance / weight).
  double rotational_accuracy_weight = 1.0;
  /// Newton stops when the estimated remaining error of q (weighted norm) is below this
  /// fraction of the tolerance; with a fixed step the tolerances only serve Newton.
  double newton_tolerance = 0.1;
  int max_newton_iterations = 10;
  /// A factorised Newton matrix is kept for up to this many steps (0: full Newton, a new
  /// Jacobian and factorisation at every iteration; 1: one per step).
  int keep_decomposition_steps = 1;
  /// A kept factorisation is renewed when Newton contracts slower than this rate, or when
  /// the step changed by more than `refactor_step_change` (relative) since it was made.
  double refactor_convergence_rate = 0.3;
  double refactor_step_change = 0.25;
  /// Anderson acceleration of the iteration with a kept matrix: each correction is combined
  /// with up to this many earlier ones (0: off, plain chord/Newton iteration). It removes the
  /// few slow error components a stale matrix leaves (a contact patch that moved) at no extra
  /// residual; docs/theory/integrators.md "Anderson acceleration".
  int anderson_depth = 0;
  /// Local correction of a kept Newton matrix, for a LocalJacobianSystem (0: off). At each
  /// step with a kept matrix S the system's local change of its Jacobians since S was made (the
  /// tire's: its elements near the road) is evaluated at the predictor; the coordinates B of the
  /// entries where it changed S by more than this fraction of sqrt(|S_ii S_jj|) get a second
  /// solve with the updated matrix restricted to B after each solve with S;
  /// docs/theory/integrators.md "Local correction".
  double local_correction_threshold = 0.0;
  /// Newton matrices kept by symmetry phase, for a SymmetricSystem (0: off; not with the local
  /// correction). Up to this many factorised matrices are kept with the phase p_f at which they
  /// were made; a step at phase p uses the one with p - p_f nearest an integer k, within
  /// `symmetry_phase_tolerance`, carried over by the system's maps (solved as
  /// DPhi_k S^-1 Psi_k^-1: the system's symmetry_map_correction and symmetry_map_residual). On a tire rolling steadily (its Newton matrix changing only as the patch
  /// moves through the mesh) a few matrices then serve every section; a matrix is renewed only
  /// when Newton converges slowly with it or the step changed (keep_decomposition_steps does not
  /// apply); docs/theory/integrators.md "Newton matrices by symmetry phase".
  int symmetry_cache_size = 0;
  double symmetry_phase_tolerance = 0.1;  ///< in periods of the symmetry, (0, 0.5]
  double safety = 0.9;               ///< adaptive: new step = safety * h * error^(-1/3)
  double max_step_growth = 2.0;      ///< adaptive: largest growth factor after a step
  double min_step_growth = 1.2;      ///< adaptive: smaller growth is not taken (keeps the factorisation valid)
  double min_step_shrink = 0.2;      ///< adaptive: smallest factor after a rejected step
};

/// The generalized-alpha integrator (see the file comment). Satisfies Integrator.
template <SecondOrderSystem System>
class GeneralizedAlpha {
public:
  using Options = GeneralizedAlphaOptions;
  static constexpr const char* name = "generalized-alpha";

  /// Starts at (t0, q0, q_dot0) with consistent accelerations q_ddot0 = -M^-1 F(t0, q0, q_dot0, 0).
  /// \param system held by reference; must outlive the integrator
  /// \param t0 s; \param q0, q_dot0 n entries (m, rad; m/s, rad/s)
  /// \throws ArgumentError for bad options or sizes; IntegrationError when the initial
  ///         accelerations cannot be computed (evaluate throws, M singular).
  GeneralizedAlpha(System& system, const Options& options, double t0, const Eigen::VectorXd& q0,
                   const Eigen::VectorXd& q_dot0)
      : system_(system), options_(options), n_(static_cast<Eigen::Index>(system.size())),
        anderson_(options.anderson_depth) {
    check_options();
    p_ = alpha_parameters(options_.scheme, options_.rho_infinity);
    beta_prime_ = p_.beta * (1.0 - p_.alpha_f) / (1.0 - p_.alpha_m);
    gamma_prime_ = p_.gamma * (1.0 - p_.alpha_f) / (1.0 - p_.alpha_m);
    // (Arnold-Bruls) local error of q: h^3 q''' (1/6 - beta - (alpha_m - alpha_f)/2)
    error_constant_ = std::abs(p_.beta + 0.5 * (p_.alpha_m - p_.alpha_f) - 1.0 / 6.0);
    angle_weight_.setOnes(n_);
    for (Eigen::Index k = 0; k < n_; ++k)
      if (system_.coordinate_is_angle(k)) angle_weight_[k] = options_.rotational_accuracy_weight;
    for (Eigen::VectorXd* v : {&q_new_, &v_new_, &a_new_, &q_hat_, &v_hat_, &delta_, &weight_})
      v->setZero(n_);
    reset(t0, q0, q_dot0);
  }

  /// Takes one accepted step, never beyond t_stop (> time()), calls system.accept_step
  /// after it and returns the new time (s). A failed attempt (Newton, error test, a
  /// NumericalError from evaluate) is retried with a shorter step.
  /// \throws IntegrationError when the step would fall below min_step; the state stays at
  ///         the last accepted step.
  double step(double t_stop) {
    require_argument(t_stop > t_, "t_stop", t_stop, "a time after the current time " + std::to_string(t_));
    for (;;) {
      const double remaining = t_stop - t_;
      double h = h_;
      bool to_stop = false;
      if (remaining <= h * (1.0 + 1e-9)) {
        h = remaining;
        to_stop = true;
      } else if (options_.adaptive && remaining < 2.0 * h) {
        h = 0.5 * remaining;  // two even steps instead of a full one and a sliver
      }
      std::string cause;
      if (!attempt(h, cause)) {
        ++statistics_.failed_steps;
        fail_or_shrink(h, 0.5 * h, cause);
        continue;
      }
      double growth = options_.max_step_growth;
      const double error = error_norm(h);
      if (options_.adaptive) {
        const double factor = error > 0.0 ? options_.safety * std::pow(error, -1.0 / 3.0) : options_.max_step_growth;
        if (error > 1.0) {
          ++statistics_.failed_steps;
          fail_or_shrink(h, h * std::max(options_.min_step_shrink, factor),
                         "local error estimate " + std::to_string(error) + " times the tolerance");
          continue;
        }
        growth = std::min(options_.max_step_growth, factor);
      }
      accept(h, to_stop ? t_stop : t_ + h);
      last_error_norm_ = error;
      if (options_.adaptive) {
        if (growth < 1.0) h_ = std::max(h * growth, options_.min_step);
        else if (growth >= options_.min_step_growth && h >= h_ * (1.0 - 1e-12))
          h_ = std::min(h * growth, options_.max_step);
      } else {
        h_ = std::min(options_.step, 2.0 * h_);  // back towards the fixed step after a halving
      }
      return t_;
    }
  }

  /// Restarts from (t, q, q_dot): new consistent accelerations, pseudo-accelerations equal
  /// to them, the first step `options.step`, no kept factorisation. Keeps the statistics.
  /// \throws ArgumentError for wrong sizes; IntegrationError as the constructor.
  void reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) {
    require_argument(q.size() == n_, "q.size()", q.size(), std::to_string(n_) + " (system.size())");
    require_argument(q_dot.size() == n_, "q_dot.size()", q_dot.size(), std::to_string(n_) + " (system.size())");
    require_argument(std::isfinite(t) && q.allFinite() && q_dot.allFinite(), "state", t,
                     "finite time, coordinates and rates");
    t_ = t;
    q_ = q;
    v_ = q_dot;
    h_ = options_.step;
    factorization_valid_ = false;
    rate_factor_ = 20.0;
    cache_.clear();
    current_ = -1;
    initial_accelerations();
    a_ = q_ddot_;
  }

  double time() const { return t_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& q_dot() const { return v_; }
  const Eigen::VectorXd& q_ddot() const { return q_ddot_; }
  /// The pseudo-accelerations a_n of the Newmark formulas (history of the scheme), m/s^2, rad/s^2.
  const Eigen::VectorXd& pseudo_acceleration() const { return a_; }
  const IntegratorStatistics& statistics() const { return statistics_; }
  const Options& options() const { return options_; }
  const AlphaParameters& parameters() const { return p_; }
  /// The step the next call to step() will try (before the t_stop limit), s.
  double next_step() const { return h_; }
  /// The local error estimate of the last accepted step in the weighted RMS norm (1 = the
  /// tolerance), computed with fixed steps too.
  double last_error_norm() const { return last_error_norm_; }

private:
  void check_options() const {
    const Options& o = options_;
    require_argument(o.step > 0.0 && std::isfinite(o.step), "step", o.step, "a positive step (s)");
    require_argument(o.min_step > 0.0 && o.min_step <= o.step, "min_step", o.min_step, "in (0, step]");
    require_argument(o.max_step >= o.step, "max_step", o.max_step, ">= step");
    require_argument(o.relative_tolerance >= 0.0, "relative_tolerance", o.relative_tolerance, ">= 0");
    require_argument(o.absolute_tolerance > 0.0, "absolute_tolerance", o.absolute_tolerance, "> 0");
    require_argument(o.rotational_accuracy_weight >= 0.01 && o.rotational_accuracy_weight <= 1.0,
                     "rotational_accuracy_weight", o.rotational_accuracy_weight, "a value in [0.01, 1] (33.3.4)");
    require_argument(o.newton_tolerance > 0.0, "newton_tolerance", o.newton_tolerance, "> 0");
    require_argument(o.max_newton_iterations >= 1, "max_newton_iterations", o.max_newton_iterations, ">= 1");
    require_argument(o.keep_decomposition_steps >= 0, "keep_decomposition_steps", o.keep_decomposition_steps, ">= 0");
    require_argument(o.refactor_convergence_rate > 0.0 && o.refactor_convergence_rate < 1.0,
                     "refactor_convergence_rate", o.refactor_convergence_rate, "in (0, 1)");
    require_argument(o.anderson_depth >= 0 && o.anderson_depth <= 20, "anderson_depth", o.anderson_depth,
                     "in [0, 20]");
    require_argument(o.local_correction_threshold >= 0.0 && std::isfinite(o.local_correction_threshold),
                     "local_correction_threshold", o.local_correction_threshold, ">= 0 (0: off)");
    require_argument(o.symmetry_cache_size >= 0 && o.symmetry_cache_size <= 64, "symmetry_cache_size",
                     o.symmetry_cache_size, "in [0, 64] (0: off)");
    require_argument(o.symmetry_phase_tolerance > 0.0 && o.symmetry_phase_tolerance <= 0.5,
                     "symmetry_phase_tolerance", o.symmetry_phase_tolerance, "in (0, 0.5] periods");
    require_argument(o.symmetry_cache_size == 0 || o.local_correction_threshold == 0.0, "symmetry_cache_size",
                     o.symmetry_cache_size, "0 with the local correction (local_correction_threshold > 0)");
    require_argument(o.symmetry_cache_size == 0 || o.keep_decomposition_steps > 0, "symmetry_cache_size",
                     o.symmetry_cache_size, "0 with full Newton (keep_decomposition_steps = 0)");
    if constexpr (!SymmetricSystem<System>)
      require_argument(o.symmetry_cache_size == 0, "symmetry_cache_size", o.symmetry_cache_size,
                       "0: the system has no symmetry (integrate/second_order_system.hpp, SymmetricSystem)");
    if constexpr (!LocalJacobianSystem<System>)
      require_argument(o.local_correction_threshold == 0.0, "local_correction_threshold", o.local_correction_threshold,
                       "0: the system has no local Jacobians (integrate/second_order_system.hpp, LocalJacobianSystem)");
    require_argument(o.safety > 0.0 && o.safety <= 1.0, "safety", o.safety, "in (0, 1]");
    require_argument(o.max_step_growth >= o.min_step_growth && o.min_step_growth >= 1.0, "min_step_growth",
                     o.min_step_growth, "in [1, max_step_growth]");
    require_argument(o.min_step_shrink > 0.0 && o.min_step_shrink < 1.0, "min_step_shrink", o.min_step_shrink,
                     "in (0, 1)");
  }

  std::string full_name() const {
    return options_.scheme == AlphaScheme::hht ? std::string(name) + " (HHT)" : std::string(name);
  }

  [[noreturn]] void fail(double h, const std::string& cause) const {
    std::ostringstream where;  // IntegrationError prints t and h with 6 decimals only
    where << std::setprecision(17) << " [t = " << t_ << " s, step = " << std::setprecision(6) << h << " s]";
    throw IntegrationError(full_name(), t_, h, cause + where.str());
  }

  void fail_or_shrink(double h, double shorter, const std::string& cause) {
    if (shorter < options_.min_step)
      fail(h, cause + "; the step would fall below min_step = " + std::to_string(options_.min_step) + " s");
    h_ = shorter;
  }

  /// Weighted RMS norm: coordinate k counts as w_k x_k, w_k = angle weight / (atol + rtol |q_k|).
  double weighted_norm(const Eigen::VectorXd& x) const {
    if (n_ == 0) return 0.0;
    return std::sqrt((x.cwiseProduct(weight_)).squaredNorm() / static_cast<double>(n_));
  }

  void update_weights() {
    weight_ = angle_weight_.array() /
              (options_.absolute_tolerance + options_.relative_tolerance * q_.array().abs());
  }

  double error_norm(double h) const {
    return error_constant_ * h * h * weighted_norm(a_new_ - q_ddot_);
  }

  /// M q_ddot = -F(t, q, q_dot, 0): F is linear in q_ddot with slope M.
  void initial_accelerations() {
    q_ddot_.setZero(n_);
    try {
      system_.evaluate(t_, q_, v_, q_ddot_, true);
    } catch (const NumericalError& e) {
      fail(0.0, std::string("initial accelerations: ") + e.what());
    }
    ++statistics_.jacobian_evaluations;
    const SparseMatrix& mass = system_.mass();
    prepare_pattern(mass);
    check_pattern(mass, "mass()");
    std::copy(mass.valuePtr(), mass.valuePtr() + mass.nonZeros(), newton_.valuePtr());
    if (!Eigen::Map<const Eigen::VectorXd>(newton_.valuePtr(), newton_.nonZeros()).allFinite())
      fail(0.0, "initial accelerations: the mass matrix is not finite");
    const bool factorized = solver_.factorize(newton_);
    ++statistics_.factorizations;
    factorization_valid_ = false;  // the solver now holds M, not a Newton matrix
    if (!factorized) fail(0.0, "initial accelerations: the mass matrix is singular (" + solver_.last_error() + ")");
    const Eigen::VectorXd& residual = system_.residual();
    if (!residual.allFinite()) fail(0.0, "initial accelerations: the residual is not finite");
    q_ddot_ = residual;
    solver_.solve(q_ddot_);
    q_ddot_ = -q_ddot_;
    if (!q_ddot_.allFinite()) fail(0.0, "initial accelerations are not finite");
  }

  void prepare_pattern(const SparseMatrix& m) {
    if (pattern_ready_) return;
    require_argument(m.rows() == n_ && m.cols() == n_ && m.isCompressed(), "mass() shape", m.rows(),
                     std::to_string(n_) + " x " + std::to_string(n_) + ", compressed");
    newton_ = m;
    solver_.analyze(newton_);
    pattern_ready_ = true;
  }

  /// The concept promises one fixed pattern for the three matrices; the Newton matrix is
  /// summed value by value, so a different pattern would be silently wrong.
  void check_pattern(const SparseMatrix& m, const char* which) const {
    const bool same = m.rows() == n_ && m.cols() == n_ && m.isCompressed() && m.nonZeros() == newton_.nonZeros() &&
                      std::memcmp(m.outerIndexPtr(), newton_.outerIndexPtr(), sizeof(int) * (n_ + 1)) == 0 &&
                      std::memcmp(m.innerIndexPtr(), newton_.innerIndexPtr(), sizeof(int) * m.nonZeros()) == 0;
    if (!same)
      throw ArgumentError(std::string("system.") + which +
                          ": sparsity pattern differs from the first mass matrix (" + std::to_string(m.nonZeros()) +
                          " vs " + std::to_string(newton_.nonZeros()) +
                          " entries): expected the same compressed pattern for mass, jacobian_q and jacobian_qdot at "
                          "every call");
  }

  /// S = M + c_v dF/dq_dot + c_q dF/dq from the last Jacobians, factorised.
  bool factorize(double h, double c_v, double c_q, std::string& cause) {
    const SparseMatrix& mass = system_.mass();
    const SparseMatrix& damping = system_.jacobian_qdot();
    const SparseMatrix& stiffness = system_.jacobian_q();
    check_pattern(mass, "mass()");
    check_pattern(damping, "jacobian_qdot()");
    check_pattern(stiffness, "jacobian_q()");
    const double* m = mass.valuePtr();
    const double* d = damping.valuePtr();
    const double* k = stiffness.valuePtr();
    double* s = newton_.valuePtr();
    for (Eigen::Index i = 0; i < newton_.nonZeros(); ++i) s[i] = m[i] + c_v * d[i] + c_q * k[i];
    factorization_valid_ = false;
    local_ready_ = false;  // a block corrects the matrix it was made for
    if (!Eigen::Map<const Eigen::VectorXd>(s, newton_.nonZeros()).allFinite()) {
      cause = "the Jacobian is not finite";
      return false;
    }
    KluSolver& solver = cached_matrix_for_factorization();
    bool factorized = false;
    {
      detail::PhaseTimer timer(statistics_.factorization_seconds);
      factorized = solver.factorize(newton_);
    }
    ++statistics_.factorizations;
    if (!factorized) {
      cause = "the Newton matrix is singular (" + solver.last_error() + ")";
      return false;
    }
    factorization_valid_ = true;
    if (current_ >= 0 && options_.symmetry_cache_size > 0) {
      CachedMatrix& entry = cache_[static_cast<std::size_t>(current_)];
      entry.valid = true;
      entry.step = h;
    }
    if (options_.local_correction_threshold > 0.0) newton_diagonal_ = newton_.diagonal().cwiseAbs();
    factorization_step_ = h;
    steps_since_factorization_ = 0;
    rate_factor_ = 20.0;  // unknown rate for a new matrix (as IDA)
    rate_step_ = h;
    return true;
  }

  /// At the start of a step with the kept matrix S: the change E = dM + c_v dD + c_q dK of the
  /// Newton matrix since S was made (the system's local change, at the predictor); B, the
  /// coordinates of its entries above threshold * sqrt(|S_ii S_jj|); and (S + E) restricted to
  /// B, factorised.
  void prepare_local_correction(double t, double c_v, double c_q) {
    if constexpr (LocalJacobianSystem<System>) {
      if (options_.local_correction_threshold == 0.0 || !factorization_valid_) return;
      detail::PhaseTimer timer(statistics_.local_seconds);
      try {
        system_.evaluate_local_change(t, q_hat_, v_hat_, q_ddot_);
      } catch (const NumericalError&) {
        return;  // no correction: the step goes on with the kept matrix alone
      }
      const SparseMatrix& mass = system_.local_mass_change();
      const SparseMatrix& damping = system_.local_jacobian_qdot_change();
      const SparseMatrix& stiffness = system_.local_jacobian_q_change();
      check_pattern(mass, "local_mass_change()");
      check_pattern(damping, "local_jacobian_qdot_change()");
      check_pattern(stiffness, "local_jacobian_q_change()");
      const double tau = options_.local_correction_threshold;
      const int* column_starts = newton_.outerIndexPtr();
      const int* rows = newton_.innerIndexPtr();
      const double* m = mass.valuePtr();
      const double* d = damping.valuePtr();
      const double* k = stiffness.valuePtr();
      const auto change_at = [&](int at) { return m[at] + c_v * d[at] + c_q * k[at]; };
      // One pass over the pattern: which coordinates the change couples strongly, and which
      // columns it touches at all (the few near the road: the passes below visit only those).
      std::vector<char> in_block(static_cast<std::size_t>(n_), 0), changed(static_cast<std::size_t>(n_), 0);
      Eigen::Index change_count = 0;
      for (int column = 0; column < static_cast<int>(n_); ++column)
        for (int at = column_starts[column]; at < column_starts[column + 1]; ++at) {
          const double e = change_at(at);
          if (e == 0.0) continue;
          changed[static_cast<std::size_t>(column)] = 1;
          ++change_count;
          const int row = rows[at];
          if (std::abs(e) > tau * std::sqrt(newton_diagonal_[row] * newton_diagonal_[column]))
            in_block[static_cast<std::size_t>(row)] = in_block[static_cast<std::size_t>(column)] = 1;
        }
      local_coordinates_.clear();
      std::vector<int> block_index(static_cast<std::size_t>(n_), -1);
      for (int c = 0; c < static_cast<int>(n_); ++c)
        if (in_block[static_cast<std::size_t>(c)]) {
          block_index[static_cast<std::size_t>(c)] = static_cast<int>(local_coordinates_.size());
          local_coordinates_.push_back(c);
        }
      if (local_coordinates_.empty()) return;
      const auto size = static_cast<Eigen::Index>(local_coordinates_.size());
      // E's rows in B (all that correct_locally needs of it) and (S + E)_BB, both built column
      // by column in order: S's rows are sorted in each column and block_index keeps their order.
      local_change_.resize(size, n_);
      local_change_.reserve(change_count);
      for (int column = 0; column < static_cast<int>(n_); ++column) {
        local_change_.startVec(column);
        if (!changed[static_cast<std::size_t>(column)]) continue;
        for (int at = column_starts[column]; at < column_starts[column + 1]; ++at) {
          const int row = block_index[static_cast<std::size_t>(rows[at])];
          if (row < 0) continue;
          const double e = change_at(at);
          if (e != 0.0) local_change_.insertBack(row, column) = e;
        }
      }
      local_change_.finalize();
      SparseMatrix block_matrix(size, size);
      block_matrix.reserve(static_cast<Eigen::Index>(local_change_.nonZeros()));
      for (Eigen::Index b = 0; b < size; ++b) {
        const int column = local_coordinates_[static_cast<std::size_t>(b)];
        block_matrix.startVec(b);
        for (int at = column_starts[column]; at < column_starts[column + 1]; ++at) {
          const int row = block_index[static_cast<std::size_t>(rows[at])];
          if (row >= 0) block_matrix.insertBack(row, b) = newton_.valuePtr()[at] + change_at(at);
        }
      }
      block_matrix.finalize();
      block_matrix.makeCompressed();
      local_solver_ = KluSolver(KluOrdering::amd);
      local_solver_.analyze(block_matrix);
      local_ready_ = local_solver_.factorize(block_matrix);  // singular: no correction this step
      ++statistics_.local_factorizations;
      statistics_.local_coordinates += size;
    } else {
      (void)t, (void)c_v, (void)c_q;
    }
  }

  /// delta = S^-1 r is corrected on B towards (S + E)^-1 r: the remaining residual of the
  /// updated matrix, r - (S + E) delta = -E delta, solved with (S + E)_BB and added on B
  /// (a multiplicative two-level step).
  void correct_locally() {
    detail::PhaseTimer timer(statistics_.local_seconds);
    local_rhs_ = -(local_change_ * delta_);  // local_change_ holds E's rows in B
    local_solver_.solve(local_rhs_);
    for (std::size_t k = 0; k < local_coordinates_.size(); ++k)
      delta_[local_coordinates_[k]] += local_rhs_[static_cast<Eigen::Index>(k)];
  }

  /// The cached matrix for a step at `phase` (symmetry_cache_size > 0): the one made at the
  /// step h (within refactor_step_change) whose phase differs from it by nearly an integer k,
  /// the nearest; true, with it current and shifted by k, when it is within the tolerance.
  bool choose_cached_matrix(double phase, double h) {
    int best = -1;
    double best_distance = options_.symmetry_phase_tolerance;
    for (std::size_t i = 0; i < cache_.size(); ++i) {
      const CachedMatrix& entry = cache_[i];
      if (!entry.valid || std::abs(h / entry.step - 1.0) > options_.refactor_step_change) continue;
      const double offset = phase - entry.phase;
      const double distance = std::abs(offset - std::round(offset));
      if (distance <= best_distance) {
        best = static_cast<int>(i);
        best_distance = distance;
      }
    }
    if (best < 0) return false;
    CachedMatrix& entry = cache_[static_cast<std::size_t>(best)];
    current_ = attempt_entry_ = best;
    current_shift_ = static_cast<int>(std::lround(phase - entry.phase));
    entry.last_used = statistics_.steps;
    rate_factor_ = entry.rate_factor;
    rate_step_ = entry.rate_step;
    factorization_valid_ = true;
    if (current_shift_ != 0) ++statistics_.symmetric_reuses;
    return true;
  }

  /// Where the next factorisation goes: solver_ without the cache; with it, the matrix this
  /// attempt started with (it converged slowly), else a new entry, else the least recently used.
  KluSolver& cached_matrix_for_factorization() {
    if (options_.symmetry_cache_size == 0) return solver_;
    std::size_t slot = 0;
    if (attempt_entry_ >= 0) {
      slot = static_cast<std::size_t>(attempt_entry_);
    } else if (cache_.size() < static_cast<std::size_t>(options_.symmetry_cache_size)) {
      cache_.emplace_back();
      slot = cache_.size() - 1;
      // The pattern is the one solver_ analysed (prepare_pattern): its ordering serves all.
      cache_[slot].solver.analyze_like(solver_);
    } else {
      for (std::size_t i = 1; i < cache_.size(); ++i)
        if (cache_[i].last_used < cache_[slot].last_used) slot = i;
    }
    CachedMatrix& entry = cache_[slot];
    entry.valid = false;  // until the factorisation succeeds (factorize sets the rest)
    entry.phase = std::isfinite(pending_phase_) ? pending_phase_ : 0.0;
    entry.q = pending_q_;
    entry.last_used = statistics_.steps;
    current_ = attempt_entry_ = static_cast<int>(slot);
    current_shift_ = 0;
    return entry.solver;
  }

  /// x <- S^-1 x with the current Newton matrix: with the cache, DPhi_k S_f^-1 Psi_k^-1 x for
  /// the matrix S_f made k periods of the symmetry ago (at the coordinates it keeps).
  void solve_newton(Eigen::VectorXd& x) {
    if (options_.symmetry_cache_size == 0 || current_ < 0) {
      solver_.solve(x);
      return;
    }
    KluSolver& solver = cache_[static_cast<std::size_t>(current_)].solver;
    if (current_shift_ == 0) {
      solver.solve(x);
      return;
    }
    if constexpr (SymmetricSystem<System>) {
      const Eigen::VectorXd& reference = cache_[static_cast<std::size_t>(current_)].q;
      system_.symmetry_map_residual(current_shift_, reference, x, shifted_);
      solver.solve(shifted_);
      system_.symmetry_map_correction(current_shift_, reference, shifted_, x);
    }
  }

  /// One attempt at a step of size h; on success q_new_, v_new_, a_new_ hold the solution.
  bool attempt(double h, std::string& cause) {
    const AlphaParameters& p = p_;
    const double t_new = t_ + h;
    const double c_q = h * h * beta_prime_;
    const double c_v = h * gamma_prime_;
    update_weights();
    // Newmark predictors with q_ddot_{n+1} = q_ddot_n; the unknown is its correction delta_.
    const double one_minus_am = 1.0 - p.alpha_m;
    q_hat_ = q_ + h * v_ + (h * h * (0.5 - p.beta)) * a_ + (h * h * p.beta / one_minus_am) * (q_ddot_ - p.alpha_m * a_);
    v_hat_ = v_ + (h * (1.0 - p.gamma)) * a_ + (h * p.gamma / one_minus_am) * (q_ddot_ - p.alpha_m * a_);

    const bool keep = options_.keep_decomposition_steps > 0;
    bool refactor = !keep || !factorization_valid_ ||
                    steps_since_factorization_ >= options_.keep_decomposition_steps ||
                    std::abs(h / factorization_step_ - 1.0) > options_.refactor_step_change;
    if (h != rate_step_) rate_factor_ = 20.0;  // the last rate was measured at another step size
    attempt_entry_ = -1;
    if constexpr (SymmetricSystem<System>) {
      if (options_.symmetry_cache_size > 0) {
        const double phase = system_.symmetry_phase(t_new, q_hat_);
        if (std::isfinite(phase)) refactor = !choose_cached_matrix(phase, h);
      }
    }
    local_ready_ = false;
    if (!refactor) prepare_local_correction(t_new, c_v, c_q);
    for (bool restarted = false;; restarted = true) {  // once more from the predictor with a new matrix
      bool fresh = false;  // a factorisation was made in this attempt
      anderson_.clear();
      a_new_ = q_ddot_;
      q_new_ = q_hat_;
      v_new_ = v_hat_;
      double first_norm = 0.0;
      int m = 0;  // iterations with the current matrix
      std::string newton_cause =
          "Newton did not converge in " + std::to_string(options_.max_newton_iterations) + " iterations";
      bool converged = false;
      for (int k = 0; k < options_.max_newton_iterations; ++k, ++m) {
        const bool with_jacobians = refactor;
        try {
          detail::PhaseTimer timer(with_jacobians ? statistics_.jacobian_seconds : statistics_.residual_seconds);
          system_.evaluate(t_new, q_new_, v_new_, a_new_, with_jacobians);
        } catch (const NumericalError& e) {
          // A failed evaluation with Jacobians may have left the system's stored ones half new:
          // the kept matrix no longer matches them (the local correction's reference).
          if (with_jacobians) factorization_valid_ = false;
          cause = std::string("system evaluation failed: ") + e.what();
          return false;
        }
        ++(with_jacobians ? statistics_.jacobian_evaluations : statistics_.residual_evaluations);
        if (with_jacobians) {
          if constexpr (SymmetricSystem<System>) {
            if (options_.symmetry_cache_size > 0) {
              pending_phase_ = system_.symmetry_phase(t_new, q_new_);
              pending_q_ = q_new_;
            }
          }
          if (!factorize(h, c_v, c_q, cause)) return false;
          refactor = !keep;  // full Newton: a new matrix at every iteration
          fresh = true;
          anderson_.clear();  // the earlier corrections were made with another matrix
          if (keep) m = 0;  // full Newton measures its rate across the new matrices
        }
        const Eigen::VectorXd& residual = system_.residual();
        if (!residual.allFinite()) {
          cause = "the residual is not finite";
          return false;
        }
        delta_ = residual;
        {
          detail::PhaseTimer timer(statistics_.solve_seconds);
          solve_newton(delta_);
        }
        if (local_ready_) correct_locally();
        update_ = -delta_;
        if (options_.anderson_depth > 0) anderson_.accelerate(a_new_, weight_, update_);
        a_new_ += update_;
        q_new_ += c_q * update_;
        v_new_ += c_v * update_;
        ++statistics_.newton_iterations;
        const double norm = c_q * weighted_norm(delta_);
        if (!std::isfinite(norm)) {
          cause = "the Newton correction is not finite";
          return false;
        }
        // Stop on the estimated remaining error rate/(1 - rate) |correction| (IDA; Hairer-Wanner IV.8),
        // the rate carried over from the last step while the matrix is kept. A first correction
        // larger than the tolerance itself is never accepted on a carried rate: the kept matrix
        // may be staler now than when the rate was measured, and on the rolling tire accepting
        // such corrections left errors of several tolerances in the accelerations, which the
        // next predictor amplified (docs/benchmarks.md, "Tire on the road").
        if (m == 0) {
          first_norm = norm;
          if (norm <= 1e-4 * options_.newton_tolerance ||
              (norm <= 1.0 && rate_factor_ * norm <= options_.newton_tolerance)) {
            converged = true;
            break;
          }
          continue;
        }
        const double rate = std::pow(norm / first_norm, 1.0 / m);
        if (rate > 0.9) {
          newton_cause = "Newton diverges (contraction rate " + std::to_string(rate) + ")";
          break;
        }
        rate_factor_ = rate / (1.0 - rate);
        rate_step_ = h;
        if (rate_factor_ * norm <= options_.newton_tolerance) {
          converged = true;
          break;
        }
        // Slow with a kept matrix: renew. With acceleration its first correction (m = 1) is
        // the plain chord's, so the rate is judged from the second on.
        const bool judged = options_.anderson_depth == 0 || m >= 2;
        if (!fresh && judged && rate > options_.refactor_convergence_rate) refactor = true;
      }
      if (converged) {
        if (current_ >= 0) {
          cache_[static_cast<std::size_t>(current_)].rate_factor = rate_factor_;
          cache_[static_cast<std::size_t>(current_)].rate_step = rate_step_;
        }
        return true;
      }
      if (fresh || restarted) {
        cause = newton_cause;
        return false;
      }
      refactor = true;  // the kept matrix was stale: once more with a new one
    }
  }

  void accept(double h, double t_new) {
    const AlphaParameters& p = p_;
    // (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) q_ddot_{n+1} + alpha_f q_ddot_n
    a_ = ((1.0 - p.alpha_f) * a_new_ + p.alpha_f * q_ddot_ - p.alpha_m * a_) / (1.0 - p.alpha_m);
    q_.swap(q_new_);
    v_.swap(v_new_);
    q_ddot_.swap(a_new_);
    t_ = t_new;
    ++statistics_.steps;
    statistics_.last_step = h;
    ++steps_since_factorization_;
    system_.accept_step(t_, q_, v_);
  }

  System& system_;
  Options options_;
  Eigen::Index n_;
  AlphaParameters p_;
  double beta_prime_ = 0.0, gamma_prime_ = 0.0, error_constant_ = 0.0;
  Eigen::VectorXd angle_weight_, weight_;
  double t_ = 0.0, h_ = 0.0;
  Eigen::VectorXd q_, v_, q_ddot_, a_;                          // state after the last accepted step
  Eigen::VectorXd q_new_, v_new_, a_new_, q_hat_, v_hat_, delta_, update_;  // workspaces of a step
  AndersonAcceleration anderson_;
  SparseMatrix newton_;
  KluSolver solver_;  // M for the initial accelerations, then the Newton matrices
  // Local correction (prepare_local_correction): |diag S| of the factorised matrix, the change
  // E, the block B and its solver.
  Eigen::VectorXd newton_diagonal_, local_rhs_;
  SparseMatrix local_change_;  // E restricted to the rows in B
  std::vector<int> local_coordinates_;
  KluSolver local_solver_{KluOrdering::amd};
  bool local_ready_ = false;
  // Newton matrices by symmetry phase (symmetry_cache_size > 0).
  struct CachedMatrix {
    KluSolver solver;
    Eigen::VectorXd q;  // the coordinates it was made at
    bool valid = false;
    double phase = 0.0, step = 0.0, rate_factor = 20.0, rate_step = 0.0;
    long long last_used = 0;
  };
  std::vector<CachedMatrix> cache_;
  int current_ = -1, attempt_entry_ = -1, current_shift_ = 0;
  double pending_phase_ = 0.0;
  Eigen::VectorXd pending_q_, shifted_;
  bool pattern_ready_ = false, factorization_valid_ = false;
  double factorization_step_ = 0.0, rate_factor_ = 20.0, rate_step_ = 0.0, last_error_norm_ = 0.0;
  int steps_since_factorization_ = 0;
  IntegratorStatistics statistics_;
};

namespace detail {
/// The least SecondOrderSystem (declarations only), to check GeneralizedAlpha against the seam.
struct SecondOrderArchetype {
  Eigen::Index size() const;
  void evaluate(double, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&, bool);
  const Eigen::VectorXd& residual() const;
  const SparseMatrix& jacobian_q() const;
  const SparseMatrix& jacobian_qdot() const;
  const SparseMatrix& mass() const;
  void accept_step(double, const Eigen::VectorXd&, const Eigen::VectorXd&);
  bool coordinate_is_angle(Eigen::Index) const;
};
} // namespace detail

static_assert(Integrator<GeneralizedAlpha<detail::SecondOrderArchetype>>);

} // namespace fetire::integrate
