#pragma once
// Small second-order systems with known answers for the integrator tests
// (integrate/second_order_system.hpp): a fixed-free chain of masses and springs with
// stiffness-proportional damping D = beta K, a pendulum (nonlinear, one angle), a chain that
// fails from some time on, a small system with unsymmetric random matrices for checks of
// the linear algebra, and a chain under a moving stiff patch (the rolling tire's trouble in
// miniature, with and without its local Jacobian change); and the helpers the integrator tests share (tolerances, the error
// against the chain's exact free vibration, the measured period of an oscillation).

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <catch2/catch.hpp>

#include "fetire/core/error.hpp"
#include "fetire/integrate/second_order_system.hpp"

namespace fetire::test {

using integrate::SparseMatrix;

/// An n x n compressed sparse matrix of the triplets (entries at one place summed).
inline SparseMatrix sparse_from_triplets(int n, const std::vector<Eigen::Triplet<double, int>>& triplets) {
  SparseMatrix a(n, n);
  a.setFromTriplets(triplets.begin(), triplets.end());
  a.makeCompressed();
  return a;
}

/// n equal masses m joined by springs k, the first spring to a wall; damping beta K.
/// Natural frequencies omega_j = 2 sqrt(k/m) sin((2j - 1) pi / (2 (2n + 1))), j = 1..n.
class SpringChain {
public:
  SpringChain(int n, double mass, double stiffness, double beta = 0.0)
      : n_(n), mass_value_(mass), beta_(beta), residual_(Eigen::VectorXd::Zero(n)) {
    std::vector<Eigen::Triplet<double, int>> k, m, pattern;
    for (int i = 0; i < n; ++i) {
      k.emplace_back(i, i, (i + 1 < n ? 2.0 : 1.0) * stiffness);
      if (i + 1 < n) {
        k.emplace_back(i, i + 1, -stiffness);
        k.emplace_back(i + 1, i, -stiffness);
      }
      m.emplace_back(i, i, mass);
      for (int j = std::max(0, i - 1); j <= std::min(n - 1, i + 1); ++j) pattern.emplace_back(i, j, 0.0);
    }
    // One pattern (tridiagonal) for all three matrices, as the concept asks.
    const SparseMatrix zero = sparse_from_triplets(n, pattern);
    stiffness_ = zero + sparse_from_triplets(n, k);
    mass_ = zero + sparse_from_triplets(n, m);
    damping_ = beta * stiffness_;
    stiffness_.makeCompressed();
    mass_.makeCompressed();
    damping_.makeCompressed();
  }

  Eigen::Index size() const { return n_; }
  void evaluate(double, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, const Eigen::VectorXd& q_ddot, bool) {
    residual_ = mass_ * q_ddot + damping_ * q_dot + stiffness_ * q;
    ++evaluations;
  }
  const Eigen::VectorXd& residual() const { return residual_; }
  const SparseMatrix& jacobian_q() const { return stiffness_; }
  const SparseMatrix& jacobian_qdot() const { return damping_; }
  const SparseMatrix& mass() const { return mass_; }
  void accept_step(double, const Eigen::VectorXd&, const Eigen::VectorXd&) { ++accepted_steps; }
  bool coordinate_is_angle(Eigen::Index) const { return false; }

  double natural_frequency(int j) const {  // rad/s, j = 1..n
    const double k = stiffness_.coeff(n_ - 1, n_ - 1);
    return 2.0 * std::sqrt(k / mass_value_) * std::sin((2.0 * j - 1.0) * M_PI / (2.0 * (2.0 * n_ + 1.0)));
  }
  /// Mode j (unnormalised): component i = sin((2j - 1) (i + 1) pi / (2n + 1)).
  Eigen::VectorXd mode(int j) const {
    Eigen::VectorXd v(n_);
    for (int i = 0; i < n_; ++i) v[i] = std::sin((2.0 * j - 1.0) * (i + 1) * M_PI / (2.0 * n_ + 1.0));
    return v;
  }
  double energy(const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) const {
    return 0.5 * q_dot.dot(mass_ * q_dot) + 0.5 * q.dot(stiffness_ * q);
  }
  double beta() const { return beta_; }

  long long evaluations = 0, accepted_steps = 0;

private:
  int n_;
  double mass_value_, beta_;
  SparseMatrix stiffness_, damping_, mass_;
  Eigen::VectorXd residual_;
};

/// A pendulum of length L (m) in gravity g: m L^2 q_ddot + m g L sin q = 0, q the angle (rad).
/// Its period for amplitude a is 4 sqrt(L/g) K(sin(a/2)) (complete elliptic integral K).
class Pendulum {
public:
  Pendulum(double mass, double length, double gravity)
      : mass_value_(mass), length_(length), gravity_(gravity), residual_(1) {
    for (SparseMatrix* m : {&stiffness_, &damping_, &mass_}) {
      m->resize(1, 1);
      m->insert(0, 0) = 0.0;
      m->makeCompressed();
    }
    mass_.coeffRef(0, 0) = mass * length * length;
  }
  Eigen::Index size() const { return 1; }
  void evaluate(double, const Eigen::VectorXd& q, const Eigen::VectorXd&, const Eigen::VectorXd& q_ddot, bool) {
    residual_[0] = mass_value_ * length_ * length_ * q_ddot[0] + mass_value_ * gravity_ * length_ * std::sin(q[0]);
    stiffness_.coeffRef(0, 0) = mass_value_ * gravity_ * length_ * std::cos(q[0]);
  }
  const Eigen::VectorXd& residual() const { return residual_; }
  const SparseMatrix& jacobian_q() const { return stiffness_; }
  const SparseMatrix& jacobian_qdot() const { return damping_; }
  const SparseMatrix& mass() const { return mass_; }
  void accept_step(double, const Eigen::VectorXd&, const Eigen::VectorXd&) {}
  bool coordinate_is_angle(Eigen::Index) const { return true; }

  /// Period for amplitude a (rad), by the arithmetic-geometric mean: K(k) = pi / (2 AGM(1, sqrt(1 - k^2))).
  double period(double amplitude) const {
    const double k = std::sin(0.5 * amplitude);
    double a = 1.0, b = std::sqrt(1.0 - k * k);
    for (int i = 0; i < 30; ++i) {
      const double next = 0.5 * (a + b);
      b = std::sqrt(a * b);
      a = next;
    }
    return 4.0 * std::sqrt(length_ / gravity_) * (M_PI / (2.0 * a));
  }
  double energy(const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) const {
    return 0.5 * mass_value_ * length_ * length_ * q_dot[0] * q_dot[0] +
           mass_value_ * gravity_ * length_ * (1.0 - std::cos(q[0]));
  }

private:
  double mass_value_, length_, gravity_;
  SparseMatrix stiffness_, damping_, mass_;
  Eigen::VectorXd residual_;
};

/// A spring chain (4 masses of 1 kg, 100 N/m) that cannot be evaluated from `fail_time` on
/// (e.g. an element frame that does not converge: NumericalError), or that throws a foreign
/// exception (std::logic_error) there.
class FailingChain : public SpringChain {
public:
  FailingChain(double fail_time, bool foreign) : SpringChain(4, 1.0, 100.0), fail_time_(fail_time), foreign_(foreign) {}
  void evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, const Eigen::VectorXd& q_ddot,
                bool jacobians) {
    if (t > fail_time_) {
      if (foreign_) throw std::logic_error("foreign failure");
      throw fetire::NumericalError("element frame did not converge");
    }
    SpringChain::evaluate(t, q, q_dot, q_ddot, jacobians);
  }

private:
  double fail_time_;
  bool foreign_;
};

/// F = M q_ddot + C q_dot + K q + q.^3 / 3 with random matrices on one random pattern (the
/// diagonal and about a third of the off-diagonal pairs): K and C unsymmetric, M symmetric
/// and diagonally dominant (positive definite). dF/dq = K + diag(q.^2) depends on the state.
/// For checks of the integrators' linear algebra against dense solves, not for physics.
class RandomSystem {
public:
  RandomSystem(int n, unsigned seed) : n_(n), residual_(Eigen::VectorXd::Zero(n)) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    std::vector<Eigen::Triplet<double, int>> k, c, m, pattern;
    for (int i = 0; i < n; ++i) {
      pattern.emplace_back(i, i, 0.0);
      k.emplace_back(i, i, 10.0 + uniform(random));
      c.emplace_back(i, i, 0.5 + 0.1 * uniform(random));
      m.emplace_back(i, i, 2.0 + 0.5 * uniform(random));
      for (int j = 0; j < i; ++j) {
        if (uniform(random) < 0.33) continue;  // (i, j) and (j, i) in the pattern
        pattern.emplace_back(i, j, 0.0);
        pattern.emplace_back(j, i, 0.0);
        k.emplace_back(i, j, uniform(random));
        k.emplace_back(j, i, uniform(random));
        c.emplace_back(i, j, 0.1 * uniform(random));
        c.emplace_back(j, i, 0.1 * uniform(random));
        const double mij = 0.1 * uniform(random);
        m.emplace_back(i, j, mij);
        m.emplace_back(j, i, mij);
      }
    }
    const SparseMatrix zero = sparse_from_triplets(n, pattern);
    stiffness_ = zero + sparse_from_triplets(n, k);
    damping_ = zero + sparse_from_triplets(n, c);
    mass_ = zero + sparse_from_triplets(n, m);
    for (SparseMatrix* a : {&stiffness_, &damping_, &mass_}) a->makeCompressed();
    jacobian_q_ = stiffness_;
  }

  Eigen::Index size() const { return n_; }
  void evaluate(double, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, const Eigen::VectorXd& q_ddot, bool) {
    residual_ = mass_ * q_ddot + damping_ * q_dot + stiffness_ * q + q.array().cube().matrix() / 3.0;
    jacobian_q_ = stiffness_;
    for (int i = 0; i < n_; ++i) jacobian_q_.coeffRef(i, i) += q[i] * q[i];
  }
  const Eigen::VectorXd& residual() const { return residual_; }
  const SparseMatrix& jacobian_q() const { return jacobian_q_; }
  const SparseMatrix& jacobian_qdot() const { return damping_; }
  const SparseMatrix& mass() const { return mass_; }
  void accept_step(double, const Eigen::VectorXd&, const Eigen::VectorXd&) {}
  bool coordinate_is_angle(Eigen::Index) const { return false; }

private:
  int n_;
  SparseMatrix stiffness_, damping_, mass_, jacobian_q_;
  Eigen::VectorXd residual_;
};

static_assert(integrate::SecondOrderSystem<SpringChain>);
static_assert(integrate::SecondOrderSystem<Pendulum>);
static_assert(integrate::SecondOrderSystem<FailingChain>);
static_assert(integrate::SecondOrderSystem<RandomSystem>);

/// Options (IdaOptions, CvodeOptions) with relative tolerance `tol` and absolute tolerances
/// 1e-2 tol for the coordinates and the rates.
template <class Options>
Options tolerances(double tol) {
  Options o;
  o.relative_tolerance = tol;
  o.absolute_tolerance = 1e-2 * tol;
  o.rate_absolute_tolerance = 1e-2 * tol;
  return o;
}

/// The exact free vibration of mode j of the chain from rest at unit amplitude: the factor
/// of chain.mode(j) at time t, s (damping ratio zeta_j = beta omega_j / 2 of D = beta K).
inline double mode_amplitude(const SpringChain& chain, int j, double t) {
  const double omega = chain.natural_frequency(j);
  const double zeta = 0.5 * chain.beta() * omega;
  const double omega_d = omega * std::sqrt(1.0 - zeta * zeta);
  return std::exp(-zeta * omega * t) *
         (std::cos(omega_d * t) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(omega_d * t));
}

/// The exact free vibration of the chain from (q0, 0) at time t, s, by modal superposition
/// (M = m I, so the modes are orthogonal): sum_j (mode_j . q0 / mode_j . mode_j) g_j(t) mode_j.
inline Eigen::VectorXd free_vibration(const SpringChain& chain, const Eigen::VectorXd& q0, double t) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(q0.size());
  for (int j = 1; j <= static_cast<int>(q0.size()); ++j) {
    const Eigen::VectorXd mode = chain.mode(j);
    q += (mode.dot(q0) / mode.squaredNorm()) * mode_amplitude(chain, j, t) * mode;
  }
  return q;
}

/// Largest error |q - q_exact|_inf over the accepted steps of Integrator<SpringChain> (Ida,
/// Cvode) up to t_end, the chain started at rest in mode 1 with unit amplitude.
template <template <class> class Integrator>
double mode_one_error(SpringChain& chain, const typename Integrator<SpringChain>::Options& options, double t_end,
                      long long* steps = nullptr) {
  const Eigen::VectorXd mode = chain.mode(1);
  Integrator<SpringChain> integrator(chain, options, 0.0, mode, Eigen::VectorXd::Zero(chain.size()));
  double error = 0.0;
  while (integrator.time() < t_end) {
    const double t = integrator.step(t_end);
    const Eigen::VectorXd exact = mode_amplitude(chain, 1, t) * mode;
    error = std::max(error, (integrator.q() - exact).template lpNorm<Eigen::Infinity>());
  }
  if (steps) *steps = integrator.statistics().steps;
  return error;
}

/// The root in [t0, t1] of the cubic Hermite interpolant of q (values and slopes at both ends).
inline double hermite_root(double t0, double q0, double d0, double t1, double q1, double d1) {
  const double h = t1 - t0;
  auto value = [&](double s) {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * q0 + (s3 - 2 * s2 + s) * h * d0 + (-2 * s3 + 3 * s2) * q1 + (s3 - s2) * h * d1;
  };
  double a = 0.0, b = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double m = 0.5 * (a + b);
    if ((value(a) > 0.0) == (value(m) > 0.0)) a = m; else b = m;
  }
  return t0 + 0.5 * (a + b) * h;
}

/// Mean period from the downward zero crossings of the first coordinate over t_end, the
/// integrator stepping freely (each step's crossing located on the Hermite interpolant).
template <typename I>
double measured_period(I& integrator, double t_end) {
  std::vector<double> crossings;
  double t0 = integrator.time(), q0 = integrator.q()[0], d0 = integrator.q_dot()[0];
  while (integrator.time() < t_end) {
    integrator.step(t_end);
    const double t1 = integrator.time(), q1 = integrator.q()[0], d1 = integrator.q_dot()[0];
    if (q0 > 0.0 && q1 <= 0.0) crossings.push_back(hermite_root(t0, q0, d0, t1, q1, d1));
    t0 = t1, q0 = q1, d0 = d1;
  }
  REQUIRE(crossings.size() >= 2);
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

/// A miniature of the rolling tire's trouble: a chain of 60 unit masses between fixed ends
/// (springs 1e4 N/m) over a stiff one-sided foundation (1e6 N/m per mass) that pushes them up
/// where a parabolic bump, 5 masses wide and 10 mm high, is above them; the bump moves along
/// the chain at 200 masses per second, so masses enter and leave the "patch" every step.
///     F_i = q_ddot_i + k (2 q_i - q_{i-1} - q_{i+1}) - k_c max(0, w(i - c(t)) - q_i)
class MovingPatchChain {
public:
  MovingPatchChain() : residual_(Eigen::VectorXd::Zero(n_)), foundation_(Eigen::VectorXd::Zero(n_)) {
    std::vector<Eigen::Triplet<double, int>> pattern;
    for (int i = 0; i < n_; ++i)
      for (int j = std::max(0, i - 1); j <= std::min(n_ - 1, i + 1); ++j) pattern.emplace_back(i, j, 0.0);
    SparseMatrix zero(n_, n_);
    zero.setFromTriplets(pattern.begin(), pattern.end());
    zero.makeCompressed();
    mass_ = damping_ = jacobian_q_ = zero;
    for (int i = 0; i < n_; ++i) mass_.coeffRef(i, i) = 1.0;
  }
  Eigen::Index size() const { return n_; }
  void evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd&, const Eigen::VectorXd& q_ddot,
                bool jacobians) {
    for (int i = 0; i < n_; ++i) {
      const double left = i > 0 ? q[i - 1] : 0.0, right = i + 1 < n_ ? q[i + 1] : 0.0;
      const double penetration = bump(t, i) - q[i];
      residual_[i] = q_ddot[i] + k_ * (2.0 * q[i] - left - right) - (penetration > 0.0 ? k_contact_ * penetration : 0.0);
      if (!jacobians) continue;
      foundation_[i] = penetration > 0.0 ? k_contact_ : 0.0;
      jacobian_q_.coeffRef(i, i) = 2.0 * k_ + foundation_[i];
      if (i > 0) jacobian_q_.coeffRef(i, i - 1) = -k_;
      if (i + 1 < n_) jacobian_q_.coeffRef(i, i + 1) = -k_;
    }
  }
  const Eigen::VectorXd& residual() const { return residual_; }
  const SparseMatrix& jacobian_q() const { return jacobian_q_; }
  const SparseMatrix& jacobian_qdot() const { return damping_; }
  const SparseMatrix& mass() const { return mass_; }
  void accept_step(double, const Eigen::VectorXd&, const Eigen::VectorXd&) {}
  bool coordinate_is_angle(Eigen::Index) const { return false; }

protected:
  double bump(double t, int i) const {
    const double s = (i - (10.0 + 200.0 * t)) / 5.0;
    return std::abs(s) < 1.0 ? 0.01 * (1.0 - s * s) : -1.0;
  }
  static constexpr int n_ = 60;
  double k_ = 1e4, k_contact_ = 1e6;
  SparseMatrix mass_, damping_, jacobian_q_;
  Eigen::VectorXd residual_;
  Eigen::VectorXd foundation_;  ///< the foundation's stiffness per mass at the last evaluation with Jacobians
};

/// MovingPatchChain as an integrate::LocalJacobianSystem: its local change is the
/// foundation's, on the diagonal (the springs are linear), since the last evaluation with
/// Jacobians; only the masses the bump enters or leaves have one.
class LocalMovingPatchChain : public MovingPatchChain {
public:
  LocalMovingPatchChain() : zero_(mass_), change_(mass_) { zero_.coeffs().setZero(); }
  void evaluate_local_change(double t, const Eigen::VectorXd& q, const Eigen::VectorXd&, const Eigen::VectorXd&) {
    change_.coeffs().setZero();
    for (int i = 0; i < n_; ++i)
      change_.coeffRef(i, i) = (bump(t, i) - q[i] > 0.0 ? k_contact_ : 0.0) - foundation_[i];
    ++local_evaluations;
  }
  const SparseMatrix& local_mass_change() const { return zero_; }
  const SparseMatrix& local_jacobian_qdot_change() const { return zero_; }
  const SparseMatrix& local_jacobian_q_change() const { return change_; }
  int local_evaluations = 0;

private:
  SparseMatrix zero_, change_;
};

} // namespace fetire::test
