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
/// The pieces, each in its header:
/// - the settings and the one check of their combinations: integrate/generalized_alpha_options.hpp;
/// - the Newton matrix and its KLU factorisation: integrate/newton_matrix.hpp;
/// - how it is reused, the NewtonMatrixStrategy the options choose: kept for up to
///   `keep_decomposition_steps` steps and renewed when Newton converges slowly (here),
///   corrected locally (integrate/local_correction.hpp), or kept by symmetry phase
///   (integrate/symmetry_cache.hpp); Anderson acceleration of the iteration with a kept
///   matrix (integrate/anderson_acceleration.hpp);
/// - the step sizes, fixed or from the local error estimate
///     e = (beta - (alpha_f - alpha_m)/2 - 1/6) h^2 (q_ddot_{n+1} - q_ddot_n):
///   integrate/step_size_controller.hpp.
/// Workspaces are sized at the first steps; the step loop allocates nothing after them
/// (tests/integrate/test_generalized_alpha_allocations.cpp counts). Derivations, options and
/// citations: docs/theory/integrators.md.
///
/// The member functions are defined below the class, so that `extern template class`
/// (FETIRE_GENERALIZED_ALPHA_INSTANCES) keeps a program's units from compiling them again.

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fetire/core/error.hpp"
#include "fetire/core/klu_solver.hpp"
#include "fetire/integrate/anderson_acceleration.hpp"
#include "fetire/integrate/generalized_alpha_options.hpp"
#include "fetire/integrate/integrator.hpp"
#include "fetire/integrate/local_correction.hpp"
#include "fetire/integrate/newton_matrix.hpp"
#include "fetire/integrate/second_order_system.hpp"
#include "fetire/integrate/step_size_controller.hpp"
#include "fetire/integrate/symmetry_cache.hpp"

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

/// The generalized-alpha integrator (see the file comment). Satisfies Integrator.
template <SecondOrderSystem System>
class GeneralizedAlpha {
public:
  using Options = GeneralizedAlphaOptions;
  static constexpr const char* name = "generalized-alpha";

  /// Starts at (t0, q0, q_dot0) with consistent accelerations q_ddot0 = -M^-1 F(t0, q0, q_dot0, 0).
  /// \param system held by reference; must outlive the integrator
  /// \param t0 s; \param q0, q_dot0 n entries (m, rad; m/s, rad/s)
  /// \throws ArgumentError for bad options (newton_matrix_strategy) or sizes; IntegrationError
  ///         when the initial accelerations cannot be computed (evaluate throws, M singular).
  GeneralizedAlpha(System& system, const Options& options, double t0, const Eigen::VectorXd& q0,
                   const Eigen::VectorXd& q_dot0);

  /// Takes one accepted step, never beyond t_stop (> time()), calls system.accept_step
  /// after it and returns the new time (s). A failed attempt (Newton, error test, a
  /// NumericalError from evaluate) is retried with a shorter step.
  /// \throws IntegrationError when the step would fall below min_step; the state stays at
  ///         the last accepted step.
  double step(double t_stop);

  /// Restarts from (t, q, q_dot): new consistent accelerations, pseudo-accelerations equal
  /// to them, the first step `options.step`, no kept factorisation. Keeps the statistics.
  /// \throws ArgumentError for wrong sizes; IntegrationError as the constructor.
  void reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot);

  double time() const { return t_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& q_dot() const { return v_; }
  const Eigen::VectorXd& q_ddot() const { return q_ddot_; }
  /// The pseudo-accelerations a_n of the Newmark formulas (history of the scheme), m/s^2, rad/s^2.
  const Eigen::VectorXd& pseudo_acceleration() const { return a_; }
  const IntegratorStatistics& statistics() const { return statistics_; }
  const Options& options() const { return options_; }
  const AlphaParameters& parameters() const { return p_; }
  /// How Newton matrices are made and reused, as the options chose.
  NewtonMatrixStrategy strategy() const { return strategy_; }
  /// The step the next call to step() will try (before the t_stop limit), s.
  double next_step() const { return controller_.step(); }
  /// The local error estimate of the last accepted step in the weighted RMS norm (1 = the
  /// tolerance), computed with fixed steps too.
  double last_error_norm() const { return last_error_norm_; }

private:
  /// Why an attempt failed, with what the message needs (the text is made only on failure).
  enum class Failure { none, evaluation, residual_not_finite, correction_not_finite, not_converged, diverged, matrix };

  std::string full_name() const;
  [[noreturn]] void fail(double h, const std::string& cause) const;
  template <typename Vector>
  double weighted_norm(const Vector& x) const;
  void update_weights();
  void initial_accelerations();
  bool factorize(double t_new, double h, double c_v, double c_q);
  void solve_newton(Eigen::VectorXd& x);
  bool attempt(double h);
  std::string failure_text() const;
  void accept(double h, double t_new);

  System& system_;
  Options options_;
  NewtonMatrixStrategy strategy_;
  Eigen::Index n_;
  AlphaParameters p_;
  double beta_prime_ = 0.0, gamma_prime_ = 0.0, error_constant_ = 0.0;
  Eigen::VectorXd angle_weight_, weight_;
  double t_ = 0.0;
  Eigen::VectorXd q_, v_, q_ddot_, a_;                                      // state after the last accepted step
  Eigen::VectorXd q_new_, v_new_, a_new_, q_hat_, v_hat_, delta_, update_;  // workspaces of a step
  Eigen::VectorXd shifted_;                                                 // the symmetry maps' workspace
  StepSizeController controller_;
  NewtonMatrix newton_;
  LocalCorrection local_;
  SymmetryCache cache_;
  AndersonAcceleration anderson_;
  double rate_factor_ = 20.0, rate_step_ = 0.0, last_error_norm_ = 0.0;
  // The last failed attempt: its kind, the contraction rate or evaluation's message.
  Failure failure_ = Failure::none;
  double failure_rate_ = 0.0;
  std::string failure_message_;
  IntegratorStatistics statistics_;
};

template <SecondOrderSystem System>
GeneralizedAlpha<System>::GeneralizedAlpha(System& system, const Options& options, double t0,
                                           const Eigen::VectorXd& q0, const Eigen::VectorXd& q_dot0)
    : system_(system), options_(options),
      strategy_(newton_matrix_strategy(options, SymmetricSystem<System>, LocalJacobianSystem<System>)),
      n_(static_cast<Eigen::Index>(system.size())), controller_(options),
      cache_(options.symmetry_cache_size, options.symmetry_phase_tolerance, options.refactor_step_change),
      anderson_(options.anderson_depth) {
  p_ = alpha_parameters(options_.scheme, options_.rho_infinity);
  beta_prime_ = p_.beta * (1.0 - p_.alpha_f) / (1.0 - p_.alpha_m);
  gamma_prime_ = p_.gamma * (1.0 - p_.alpha_f) / (1.0 - p_.alpha_m);
  // (Arnold-Bruls) local error of q: h^3 q''' (1/6 - beta - (alpha_m - alpha_f)/2)
  error_constant_ = std::abs(p_.beta + 0.5 * (p_.alpha_m - p_.alpha_f) - 1.0 / 6.0);
  angle_weight_.setOnes(n_);
  for (Eigen::Index k = 0; k < n_; ++k)
    if (system_.coordinate_is_angle(k)) angle_weight_[k] = options_.rotational_accuracy_weight;
  for (Eigen::VectorXd* v : {&q_new_, &v_new_, &a_new_, &q_hat_, &v_hat_, &delta_, &update_, &weight_})
    v->setZero(n_);
  failure_message_.reserve(256);
  reset(t0, q0, q_dot0);
}

template <SecondOrderSystem System>
double GeneralizedAlpha<System>::step(double t_stop) {
  if (!(t_stop > t_))
    require_argument(false, "t_stop", t_stop, "a time after the current time " + std::to_string(t_));
  for (;;) {
    const StepSizeController::Trial trial = controller_.trial(t_, t_stop);
    const double h = trial.step;
    if (!attempt(h)) {
      ++statistics_.failed_steps;
      if (!controller_.shrink(0.5 * h))
        fail(h, failure_text() + "; the step would fall below min_step = " + std::to_string(options_.min_step) + " s");
      continue;
    }
    const double error = weighted_norm(a_new_ - q_ddot_) * (error_constant_ * h * h);
    const StepSizeController::Verdict verdict = controller_.judge(error);
    if (!verdict.accepted) {
      ++statistics_.failed_steps;
      if (!controller_.shrink(h * verdict.factor))  // the message only when the run stops
        fail(h, "local error estimate " + std::to_string(error) +
                    " times the tolerance; the step would fall below min_step = " + std::to_string(options_.min_step) +
                    " s");
      continue;
    }
    accept(h, trial.to_stop ? t_stop : t_ + h);
    last_error_norm_ = error;
    controller_.accepted(h, verdict.factor);
    return t_;
  }
}

template <SecondOrderSystem System>
void GeneralizedAlpha<System>::reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) {
  require_argument(q.size() == n_, "q.size()", q.size(), std::to_string(n_) + " (system.size())");
  require_argument(q_dot.size() == n_, "q_dot.size()", q_dot.size(), std::to_string(n_) + " (system.size())");
  require_argument(std::isfinite(t) && q.allFinite() && q_dot.allFinite(), "state", t,
                   "finite time, coordinates and rates");
  t_ = t;
  q_ = q;
  v_ = q_dot;
  controller_.reset();
  newton_.valid = false;
  rate_factor_ = 20.0;
  cache_.clear();
  initial_accelerations();
  a_ = q_ddot_;
}

template <SecondOrderSystem System>
std::string GeneralizedAlpha<System>::full_name() const {
  return options_.scheme == AlphaScheme::hht ? std::string(name) + " (HHT)" : std::string(name);
}

template <SecondOrderSystem System>
void GeneralizedAlpha<System>::fail(double h, const std::string& cause) const {
  std::ostringstream where;  // IntegrationError prints t and h with 6 decimals only
  where << std::setprecision(17) << " [t = " << t_ << " s, step = " << std::setprecision(6) << h << " s]";
  throw IntegrationError(full_name(), t_, h, cause + where.str());
}

/// Weighted RMS norm: coordinate k counts as w_k x_k, w_k = angle weight / (atol + rtol |q_k|).
template <SecondOrderSystem System>
template <typename Vector>
double GeneralizedAlpha<System>::weighted_norm(const Vector& x) const {
  if (n_ == 0) return 0.0;
  return std::sqrt((x.cwiseProduct(weight_)).squaredNorm() / static_cast<double>(n_));
}

template <SecondOrderSystem System>
void GeneralizedAlpha<System>::update_weights() {
  weight_ = angle_weight_.array() / (options_.absolute_tolerance + options_.relative_tolerance * q_.array().abs());
}

/// M q_ddot = -F(t, q, q_dot, 0): F is linear in q_ddot with slope M.
template <SecondOrderSystem System>
void GeneralizedAlpha<System>::initial_accelerations() {
  q_ddot_.setZero(n_);
  try {
    system_.evaluate(t_, q_, v_, q_ddot_, true);
  } catch (const NumericalError& e) {
    fail(0.0, std::string("initial accelerations: ") + e.what());
  }
  ++statistics_.jacobian_evaluations;
  newton_.prepare_pattern(system_.mass(), n_);
  if (!newton_.assemble_mass(system_.mass())) fail(0.0, "initial accelerations: the mass matrix is not finite");
  const bool factorized = newton_.solver().factorize(newton_.matrix());
  ++statistics_.factorizations;
  newton_.valid = false;  // the solver now holds M, not a Newton matrix
  if (!factorized)
    fail(0.0, "initial accelerations: the mass matrix is singular (" + newton_.solver().last_error() + ")");
  const Eigen::VectorXd& residual = system_.residual();
  if (!residual.allFinite()) fail(0.0, "initial accelerations: the residual is not finite");
  q_ddot_ = residual;
  newton_.solver().solve(q_ddot_);
  q_ddot_ = -q_ddot_;
  if (!q_ddot_.allFinite()) fail(0.0, "initial accelerations are not finite");
}

/// S = M + c_v dF/dq_dot + c_q dF/dq from the Jacobians just evaluated at (t_new, q_new_),
/// factorised where the strategy keeps it.
template <SecondOrderSystem System>
bool GeneralizedAlpha<System>::factorize(double t_new, double h, double c_v, double c_q) {
  const bool finite = newton_.assemble(system_.mass(), system_.jacobian_qdot(), system_.jacobian_q(), c_v, c_q);
  local_.invalidate();  // a block corrects the matrix it was made for
  if (!finite) {
    failure_ = Failure::matrix;
    failure_message_ = "the Jacobian is not finite";
    return false;
  }
  KluSolver* solver = &newton_.solver();
  SymmetryCache::Entry* entry = nullptr;
  if constexpr (SymmetricSystem<System>) {
    if (strategy_ == NewtonMatrixStrategy::symmetry_cache) {
      entry = &cache_.slot_for_factorization(newton_.solver(), system_.symmetry_phase(t_new, q_new_), q_new_,
                                             statistics_.steps);
      solver = &entry->solver;
    }
  }
  bool factorized = false;
  {
    detail::PhaseTimer timer(statistics_.factorization_seconds);
    factorized = solver->factorize(newton_.matrix());
  }
  ++statistics_.factorizations;
  if (!factorized) {
    failure_ = Failure::matrix;
    failure_message_ = "the Newton matrix is singular (" + solver->last_error() + ")";
    return false;
  }
  newton_.made(h);
  if (entry != nullptr) {
    entry->valid = true;
    entry->step = h;
  }
  if (strategy_ == NewtonMatrixStrategy::local_correction) local_.record_diagonal(newton_.matrix());
  rate_factor_ = 20.0;  // unknown rate for a new matrix (as IDA)
  rate_step_ = h;
  return true;
}

/// x <- S^-1 x with the current Newton matrix (with the symmetry cache, the chosen one carried
/// over by the system's maps), then the local correction where one is ready.
template <SecondOrderSystem System>
void GeneralizedAlpha<System>::solve_newton(Eigen::VectorXd& x) {
  {
    detail::PhaseTimer timer(statistics_.solve_seconds);
    bool solved = false;
    if constexpr (SymmetricSystem<System>) {
      if (strategy_ == NewtonMatrixStrategy::symmetry_cache && cache_.current() != nullptr) {
        cache_.solve(system_, x, shifted_);
        solved = true;
      }
    }
    if (!solved) newton_.solver().solve(x);
  }
  if (local_.ready()) {
    detail::PhaseTimer timer(statistics_.local_seconds);
    local_.correct(x);
  }
}

/// One attempt at a step of size h; on success q_new_, v_new_, a_new_ hold the solution, on
/// failure failure_ says why.
template <SecondOrderSystem System>
bool GeneralizedAlpha<System>::attempt(double h) {
  const AlphaParameters& p = p_;
  const double t_new = t_ + h;
  const double c_q = h * h * beta_prime_;
  const double c_v = h * gamma_prime_;
  failure_ = Failure::none;
  update_weights();
  // Newmark predictors with q_ddot_{n+1} = q_ddot_n; the unknown is its correction delta_.
  const double one_minus_am = 1.0 - p.alpha_m;
  q_hat_ = q_ + h * v_ + (h * h * (0.5 - p.beta)) * a_ + (h * h * p.beta / one_minus_am) * (q_ddot_ - p.alpha_m * a_);
  v_hat_ = v_ + (h * (1.0 - p.gamma)) * a_ + (h * p.gamma / one_minus_am) * (q_ddot_ - p.alpha_m * a_);

  const bool keep = strategy_ != NewtonMatrixStrategy::full_newton;
  bool refactor = newton_.needs_renewal(h, options_.keep_decomposition_steps, options_.refactor_step_change);
  if (h != rate_step_) rate_factor_ = 20.0;  // the last rate was measured at another step size
  cache_.begin_attempt();
  if constexpr (SymmetricSystem<System>) {
    if (strategy_ == NewtonMatrixStrategy::symmetry_cache) {
      const double phase = system_.symmetry_phase(t_new, q_hat_);
      if (std::isfinite(phase)) {
        const SymmetryCache::Entry* entry = cache_.choose(phase, h, statistics_.steps, statistics_);
        refactor = entry == nullptr;
        if (entry != nullptr) {
          rate_factor_ = entry->rate_factor;
          rate_step_ = entry->rate_step;
          newton_.valid = true;
        }
      }
    }
  }
  local_.invalidate();
  if constexpr (LocalJacobianSystem<System>) {
    if (!refactor && strategy_ == NewtonMatrixStrategy::local_correction && newton_.valid) {
      detail::PhaseTimer timer(statistics_.local_seconds);
      bool evaluated = true;
      try {
        system_.evaluate_local_change(t_new, q_hat_, v_hat_, q_ddot_);
      } catch (const NumericalError&) {
        evaluated = false;  // no correction: the step goes on with the kept matrix alone
      }
      if (evaluated) {
        newton_.check_pattern(system_.local_mass_change(), "local_mass_change()");
        newton_.check_pattern(system_.local_jacobian_qdot_change(), "local_jacobian_qdot_change()");
        newton_.check_pattern(system_.local_jacobian_q_change(), "local_jacobian_q_change()");
        local_.prepare(newton_.matrix(), system_.local_mass_change(), system_.local_jacobian_qdot_change(),
                       system_.local_jacobian_q_change(), c_v, c_q, options_.local_correction_threshold, statistics_);
      }
    }
  }
  for (bool restarted = false;; restarted = true) {  // once more from the predictor with a new matrix
    bool fresh = false;  // a factorisation was made in this attempt
    anderson_.clear();
    a_new_ = q_ddot_;
    q_new_ = q_hat_;
    v_new_ = v_hat_;
    double first_norm = 0.0;
    int m = 0;  // iterations with the current matrix
    failure_ = Failure::not_converged;
    bool converged = false;
    for (int k = 0; k < options_.max_newton_iterations; ++k, ++m) {
      const bool with_jacobians = refactor;
      try {
        detail::PhaseTimer timer(with_jacobians ? statistics_.jacobian_seconds : statistics_.residual_seconds);
        system_.evaluate(t_new, q_new_, v_new_, a_new_, with_jacobians);
      } catch (const NumericalError& e) {
        // A failed evaluation with Jacobians may have left the system's stored ones half new:
        // the kept matrix no longer matches them (the local correction's reference).
        if (with_jacobians) newton_.valid = false;
        failure_ = Failure::evaluation;
        failure_message_ = e.what();
        return false;
      }
      ++(with_jacobians ? statistics_.jacobian_evaluations : statistics_.residual_evaluations);
      if (with_jacobians) {
        if (!factorize(t_new, h, c_v, c_q)) return false;
        refactor = !keep;  // full Newton: a new matrix at every iteration
        fresh = true;
        anderson_.clear();  // the earlier corrections were made with another matrix
        if (keep) m = 0;    // full Newton measures its rate across the new matrices
      }
      const Eigen::VectorXd& residual = system_.residual();
      if (!residual.allFinite()) {
        failure_ = Failure::residual_not_finite;
        return false;
      }
      delta_ = residual;
      solve_newton(delta_);
      update_ = -delta_;
      if (options_.anderson_depth > 0) anderson_.accelerate(a_new_, weight_, update_);
      a_new_ += update_;
      q_new_ += c_q * update_;
      v_new_ += c_v * update_;
      ++statistics_.newton_iterations;
      const double norm = c_q * weighted_norm(delta_);
      if (!std::isfinite(norm)) {
        failure_ = Failure::correction_not_finite;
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
        failure_ = Failure::diverged;
        failure_rate_ = rate;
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
      failure_ = Failure::none;
      if (SymmetryCache::Entry* entry = cache_.current()) {
        entry->rate_factor = rate_factor_;
        entry->rate_step = rate_step_;
      }
      return true;
    }
    if (fresh || restarted) return false;
    refactor = true;  // the kept matrix was stale: once more with a new one
  }
}

template <SecondOrderSystem System>
std::string GeneralizedAlpha<System>::failure_text() const {
  switch (failure_) {
  case Failure::evaluation: return "system evaluation failed: " + failure_message_;
  case Failure::residual_not_finite: return "the residual is not finite";
  case Failure::correction_not_finite: return "the Newton correction is not finite";
  case Failure::diverged: return "Newton diverges (contraction rate " + std::to_string(failure_rate_) + ")";
  case Failure::matrix: return failure_message_;
  case Failure::not_converged:
  case Failure::none: break;
  }
  return "Newton did not converge in " + std::to_string(options_.max_newton_iterations) + " iterations";
}

template <SecondOrderSystem System>
void GeneralizedAlpha<System>::accept(double h, double t_new) {
  const AlphaParameters& p = p_;
  // (1 - alpha_m) a_{n+1} + alpha_m a_n = (1 - alpha_f) q_ddot_{n+1} + alpha_f q_ddot_n
  a_ = ((1.0 - p.alpha_f) * a_new_ + p.alpha_f * q_ddot_ - p.alpha_m * a_) / (1.0 - p.alpha_m);
  q_.swap(q_new_);
  v_.swap(v_new_);
  q_ddot_.swap(a_new_);
  t_ = t_new;
  ++statistics_.steps;
  statistics_.last_step = h;
  ++newton_.steps_since;
  system_.accept_step(t_, q_, v_);
}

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

/// Explicit instantiation (kind empty) or its extern declaration (kind `extern`) of the
/// integrator on a system (instances/, docs/architecture.md "Build time").
/// The system may hold commas (a template with several arguments).
#define FETIRE_GENERALIZED_ALPHA_INSTANCES(kind, ...) kind template class fetire::integrate::GeneralizedAlpha<__VA_ARGS__>;
