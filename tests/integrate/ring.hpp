#pragma once
// A ring of masses under a stiff patch, for the tests of generalized-alpha's Newton-matrix
// strategies (test_symmetry_cache.cpp, allocations/test_generalized_alpha_allocations.cpp): a
// miniature of the rolling tire, whose contact patch moves through the mesh.
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fetire/core/sparse.hpp"
#include "fetire/integrate/second_order_system.hpp"

namespace fetire::test {

/// 40 unit masses on a ring (springs 1e4 N/m to both neighbours, 1e2 N/m and a damper of
/// 50 N s/m to the ground, so that the motion settles to a travelling wave) over a stiff
/// one-sided foundation (1e6 N/m per mass) that pushes them up where a parabolic bump, 5
/// masses wide and 10 mm high, is above them:
///     F_i = q_ddot_i + d q_dot_i + k (2 q_i - q_{i-1} - q_{i+1}) + k_g q_i + k_h,i q_i^3
///           - k_c max(0, w(i - c(t)) - q_i).
/// `moving` (the default): the bump travels round at 200 masses per second, so masses enter
/// and leave the "patch" every step, as on the rolling tire; its symmetry: the state at c + k
/// is the state at c moved on by k masses (the phase is c in masses; NaN when `symmetric` is
/// false). Not moving: the bump stays at mass 10 and pulses (height times
/// 1 + 0.5 sin(2 pi 30 t)). `hardening` k_h (N/m^3) acts on masses 8-12 (0 by default: with
/// it the ring has no symmetry). The local change (a LocalJacobianSystem) is the hardening
/// springs' stiffness since the last evaluation with Jacobians, on their fixed masses.
/// Everything is written in place (no allocation after construction).
class RingUnderPatch {
public:
  RingUnderPatch() : residual_(Eigen::VectorXd::Zero(n_)), hard_at_jacobians_(Eigen::VectorXd::Zero(n_)) {
    std::vector<Eigen::Triplet<double, int>> pattern;
    for (int i = 0; i < n_; ++i)
      for (const int j : {(i + n_ - 1) % n_, i, (i + 1) % n_}) pattern.emplace_back(i, j, 0.0);
    SparseMatrix zero(n_, n_);
    zero.setFromTriplets(pattern.begin(), pattern.end());
    zero.makeCompressed();
    mass_ = damping_ = jacobian_q_ = zero_ = change_ = zero;
    for (int i = 0; i < n_; ++i) {
      mass_.coeffRef(i, i) = 1.0;
      damping_.coeffRef(i, i) = d_;
    }
  }
  Eigen::Index size() const { return n_; }
  void evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, const Eigen::VectorXd& q_ddot,
                bool jacobians) {
    ++evaluations;
    for (int i = 0; i < n_; ++i) {
      const double left = q[wrap(i - 1)], right = q[wrap(i + 1)];
      const double penetration = bump(t, i) - q[i];
      const double hard = hardening_at(i);
      residual_[i] = q_ddot[i] + d_ * q_dot[i] + k_ * (2.0 * q[i] - left - right) + k_ground_ * q[i] -
                     (penetration > 0.0 ? k_contact_ * penetration : 0.0);
      if (hard != 0.0) residual_[i] += hard * q[i] * q[i] * q[i];
      if (!jacobians) continue;
      hard_at_jacobians_[i] = 3.0 * hard * q[i] * q[i];
      jacobian_q_.coeffRef(i, i) = 2.0 * k_ + k_ground_ + (penetration > 0.0 ? k_contact_ : 0.0);
      if (hard != 0.0) jacobian_q_.coeffRef(i, i) += hard_at_jacobians_[i];
      jacobian_q_.coeffRef(i, wrap(i - 1)) = -k_;
      jacobian_q_.coeffRef(i, wrap(i + 1)) = -k_;
    }
  }
  const Eigen::VectorXd& residual() const { return residual_; }
  const SparseMatrix& jacobian_q() const { return jacobian_q_; }
  const SparseMatrix& jacobian_qdot() const { return damping_; }
  const SparseMatrix& mass() const { return mass_; }
  void accept_step(double, const Eigen::VectorXd&, const Eigen::VectorXd&) {}
  bool coordinate_is_angle(Eigen::Index) const { return false; }

  // The symmetry: moved on by k, mass i holds what mass i - k held (residuals alike).
  double symmetry_phase(double t, const Eigen::VectorXd&) const {
    return symmetric && moving ? centre(t) : std::nan("");
  }
  void symmetry_map_residual(int k, const Eigen::VectorXd&, const Eigen::VectorXd& in, Eigen::VectorXd& out) const {
    out.resize(n_);
    for (int i = 0; i < n_; ++i) out[wrap(i - k)] = in[i];
  }
  void symmetry_map_correction(int k, const Eigen::VectorXd&, const Eigen::VectorXd& in, Eigen::VectorXd& out) const {
    out.resize(n_);
    for (int i = 0; i < n_; ++i) out[i] = in[wrap(i - k)];
  }

  void evaluate_local_change(double, const Eigen::VectorXd& q, const Eigen::VectorXd&, const Eigen::VectorXd&) {
    for (int i = 0; i < n_; ++i) change_.coeffRef(i, i) = 3.0 * hardening_at(i) * q[i] * q[i] - hard_at_jacobians_[i];
  }
  const SparseMatrix& local_mass_change() const { return zero_; }
  const SparseMatrix& local_jacobian_qdot_change() const { return zero_; }
  const SparseMatrix& local_jacobian_q_change() const { return change_; }

  bool moving = true;
  bool symmetric = true;
  double hardening = 0.0;  ///< k_h on masses 8-12, N/m^3
  int evaluations = 0;

private:
  static int wrap(int i) { return ((i % n_) + n_) % n_; }
  double hardening_at(int i) const { return i >= 8 && i <= 12 ? hardening : 0.0; }
  double centre(double t) const { return moving ? 10.0 + 200.0 * t : 10.0; }
  double bump(double t, int i) const {
    // The distance round the ring from the bump's centre, in masses.
    const double s = std::remainder(i - centre(t), static_cast<double>(n_)) / 5.0;
    const double height = moving ? 0.01 : 0.01 * (1.0 + 0.5 * std::sin(2.0 * M_PI * 30.0 * t));
    return std::abs(s) < 1.0 ? height * (1.0 - s * s) : -1.0;
  }
  static constexpr int n_ = 40;
  double k_ = 1e4, k_ground_ = 1e2, k_contact_ = 1e6, d_ = 50.0;
  SparseMatrix mass_, damping_, jacobian_q_, zero_, change_;
  Eigen::VectorXd residual_, hard_at_jacobians_;
};

static_assert(integrate::SymmetricSystem<RingUnderPatch>);
static_assert(integrate::LocalJacobianSystem<RingUnderPatch>);

} // namespace fetire::test
