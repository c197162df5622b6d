#pragma once
/// \file
/// The rig's hub and its coupling to the wheel (33.3.1.3): a rigid hub body moved by the hub
/// joint, and the "Hub coupling" force element of bushing type between the hub and the rim.
/// Without it the joint acts on the rim's own coordinates (tire::RimSupport); with it the
/// joint acts on the hub and the rim is free, held by the bushing:
///
///     d = A_h^T (r_w - r_h),    v = A_h^T (v_w - v_h),             (hub-frame components)
///     theta = vee(R - R^T) / 2, R = A_h^T A_w,    w = A_h^T (omega_w - omega_h),
///     force on the rim  F = -A_h (K_t d + D_t v),   torque on the rim  T = -A_h (K_r theta + D_r w),
///
/// and -F, -T on the hub (a linear bushing: the relative rotation is small, theta is its
/// rotation vector to first order; the moment of F about the hub's centre, second order in
/// the deflection, is left out as in a linear bushing). They enter the equations as the
/// generalised forces [F; G(pi)^T T] of each body's coordinates (r, pi), G the inertial
/// angular-velocity matrix of the 3-1-2 angles (omega = G pi_dot).
///
/// The hub is a rigid body of mass m_h and central principal inertia J_h (tire/rim_body.hpp's
/// equations); its joint is a tire::RimSupport acting on the hub's coordinates (held, moving,
/// or free with spring, damper and loads, as on the rim without a coupling).
///
/// HubCoupledSystem<E, Law> is a SecondOrderSystem: all the wheel's coordinates (the rim free)
/// followed by the hub's free coordinates. Its Jacobian blocks of the bushing come from dual
/// numbers over the 24 coordinates and rates of the two bodies.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "fetire/contact/road_contact.hpp"
#include "fetire/core/dual.hpp"
#include "fetire/core/error.hpp"
#include "fetire/core/rotation.hpp"
#include "fetire/rig/options.hpp"
#include "fetire/tire/rim_body.hpp"
#include "fetire/tire/tire_model.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

// HubCoupling (the hub body and the bushing between hub and rim) is plain data: rig/options.hpp.

/// The bushing's generalised forces on the rim's and the hub's coordinates (12: rim, then
/// hub), from the two bodies' coordinates x = (r_w, pi_w, r_h, pi_h) and their rates, in
/// scalar S (see the file comment).
template <typename S>
Eigen::Matrix<S, 12, 1> bushing_forces(const HubCoupling& c, const Eigen::Matrix<S, 12, 1>& x,
                                       const Eigen::Matrix<S, 12, 1>& x_dot) {
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  using Mat3 = Eigen::Matrix<S, 3, 3>;
  const Vec3 pi_w = x.template segment<3>(3), pi_h = x.template segment<3>(9);
  const Mat3 a_w = rotation_312(pi_w), a_h = rotation_312(pi_h);
  const Mat3 g_w = angular_velocity_matrix_fixed(pi_w), g_h = angular_velocity_matrix_fixed(pi_h);
  const Vec3 d = a_h.transpose() * Vec3(x.template segment<3>(0) - x.template segment<3>(6));
  const Vec3 v = a_h.transpose() * Vec3(x_dot.template segment<3>(0) - x_dot.template segment<3>(6));
  const Mat3 r = a_h.transpose() * a_w;
  const Vec3 theta(S(0.5) * (r(2, 1) - r(1, 2)), S(0.5) * (r(0, 2) - r(2, 0)), S(0.5) * (r(1, 0) - r(0, 1)));
  const Vec3 w = a_h.transpose() * Vec3(g_w * Vec3(x_dot.template segment<3>(3)) - g_h * Vec3(x_dot.template segment<3>(9)));
  Vec3 f_local, t_local;
  for (int i = 0; i < 3; ++i) {
    f_local[i] = S(c.translational_stiffness[i]) * d[i] + S(c.translational_damping[i]) * v[i];
    t_local[i] = S(c.rotational_stiffness[i]) * theta[i] + S(c.rotational_damping[i]) * w[i];
  }
  const Vec3 force = -(a_h * f_local), torque = -(a_h * t_local);  // on the rim
  Eigen::Matrix<S, 12, 1> q;
  q.template segment<3>(0) = force;
  q.template segment<3>(3) = g_w.transpose() * torque;
  q.template segment<3>(6) = -force;
  q.template segment<3>(9) = -(g_h.transpose() * torque);
  return q;
}

/// A wheel on the rig's hub through the bushing, as a SecondOrderSystem (see the file comment).
/// Holds references to the model, data, contact model and data, and ground: they must outlive it.
template <element::ElementFormulation E, typename Law>
class HubCoupledSystem {
public:
  using Wheel = tire::TireSystem<E, Law>;

  /// \param hub_joint the hub joint on the hub's coordinates (RimSupport's meaning)
  /// \throws ArgumentError for bad coupling parameters or joint settings
  HubCoupledSystem(const tire::TireModel<E>& model, tire::TireData<E>& data, const tire::RimSupport& hub_joint,
                   const HubCoupling& coupling, const contact::ContactModel<Law>& contact_model,
                   contact::ContactData& contact_data, const road::Ground& ground)
      : model_(model), wheel_(model, data, tire::RimSupport::free(), contact_model, contact_data, ground),
        joint_(hub_joint), coupling_(coupling) {
    coupling_.validate();
    for (std::size_t k = 0; k < 6; ++k)
      require_argument(joint_.held[k] || !joint_.motion[k], "hub joint motion[" + std::to_string(k) + "]", "set",
                       "empty for a free coordinate (a prescribed motion needs held[k])");
    wheel_size_ = wheel_.size();
    for (int k = 0; k < 6; ++k)
      if (!joint_.held[static_cast<std::size_t>(k)]) hub_free_.push_back(k);
    hub_q_ = joint_.pose;
    hub_q_dot_.setZero();
    hub_q_ddot_.setZero();
    build_pattern();
  }
  HubCoupledSystem(const HubCoupledSystem&) = delete;
  HubCoupledSystem& operator=(const HubCoupledSystem&) = delete;

  Eigen::Index size() const { return wheel_size_ + static_cast<Eigen::Index>(hub_free_.size()); }

  void evaluate(double t, const VectorX& q, const VectorX& q_dot, const VectorX& q_ddot, bool jacobians) {
    wheel_.evaluate(t, q.head(wheel_size_), q_dot.head(wheel_size_), q_ddot.head(wheel_size_), jacobians);
    set_hub(t, q, q_dot, q_ddot);
    const int rim = model_.rim_first();
    using AD = Dual<24>;
    Eigen::Matrix<AD, 12, 1> x, x_dot;
    for (int k = 0; k < 6; ++k) {
      x[k] = AD::variable(q[rim + k], k);
      x[6 + k] = AD::variable(hub_q_[k], 6 + k);
      x_dot[k] = AD::variable(q_dot[rim + k], 12 + k);
      x_dot[6 + k] = AD::variable(hub_q_dot_[k], 18 + k);
    }
    const Eigen::Matrix<AD, 12, 1> bushing = bushing_forces<AD>(coupling_, x, x_dot);
    const tire::RimInertia hub = tire::rim_inertia(coupling_.hub_mass, coupling_.hub_inertia, hub_q_, hub_q_dot_,
                                                   hub_q_ddot_);

    // F = M q_ddot + k - Q: the bushing's Q on the rim rows, the hub's inertia minus the
    // joint's and the bushing's Q on the hub rows.
    residual_.resize(size());
    residual_.head(wheel_size_) = wheel_.residual();
    for (int k = 0; k < 6; ++k) residual_[rim + k] -= bushing[k].value;
    for (std::size_t j = 0; j < hub_free_.size(); ++j) {
      const int k = hub_free_[j];
      residual_[wheel_size_ + static_cast<Eigen::Index>(j)] =
          hub.force[k] - joint_force(static_cast<std::size_t>(k), t) - bushing[6 + k].value;
    }
    if (!jacobians) return;
    copy_wheel(wheel_.jacobian_q(), jacobian_q_);
    copy_wheel(wheel_.jacobian_qdot(), jacobian_qdot_);
    copy_wheel(wheel_.mass(), mass_);
    // Rows and columns of the 12 body coordinates: rim (system rows rim..rim+5), then hub.
    for (int a = 0; a < 12; ++a)
      for (int b = 0; b < 12; ++b) {
        const int at = block_entry_[a][b];
        if (at < 0) continue;
        jacobian_q_.valuePtr()[at] -= bushing[a].derivative[b];
        jacobian_qdot_.valuePtr()[at] -= bushing[a].derivative[12 + b];
        if (a >= 6 && b >= 6) {
          jacobian_q_.valuePtr()[at] += hub.force_q(a - 6, b - 6);
          jacobian_qdot_.valuePtr()[at] += hub.force_qdot(a - 6, b - 6);
          mass_.valuePtr()[at] += hub.mass(a - 6, b - 6);
          if (a == b) {
            jacobian_q_.valuePtr()[at] += joint_.stiffness[a - 6];
            jacobian_qdot_.valuePtr()[at] += joint_.damping[a - 6];
          }
        }
      }
  }
  /// The wheel's local change of its Jacobians (tire::TireSystem::evaluate_local_change) in
  /// the system's pattern; the bushing's and the hub's rows change by nothing there (they are
  /// renewed with the full Jacobians).
  void evaluate_local_change(double t, const VectorX& q, const VectorX& q_dot, const VectorX& q_ddot) {
    wheel_.evaluate_local_change(t, q.head(wheel_size_), q_dot.head(wheel_size_), q_ddot.head(wheel_size_));
    if (local_mass_change_.nonZeros() != mass_.nonZeros()) {
      local_mass_change_ = mass_;
      local_jacobian_qdot_change_ = mass_;
      local_jacobian_q_change_ = mass_;
    }
    copy_wheel(wheel_.local_mass_change(), local_mass_change_);
    copy_wheel(wheel_.local_jacobian_qdot_change(), local_jacobian_qdot_change_);
    copy_wheel(wheel_.local_jacobian_q_change(), local_jacobian_q_change_);
  }
  const SparseMatrix& local_mass_change() const { return local_mass_change_; }
  const SparseMatrix& local_jacobian_qdot_change() const { return local_jacobian_qdot_change_; }
  const SparseMatrix& local_jacobian_q_change() const { return local_jacobian_q_change_; }
  const VectorX& residual() const { return residual_; }
  const SparseMatrix& jacobian_q() const { return jacobian_q_; }
  const SparseMatrix& jacobian_qdot() const { return jacobian_qdot_; }
  const SparseMatrix& mass() const { return mass_; }

  void accept_step(double t, const VectorX& q, const VectorX& q_dot) {
    wheel_.accept_step(t, q.head(wheel_size_), q_dot.head(wheel_size_));
  }
  bool coordinate_is_angle(Eigen::Index k) const {
    return k < wheel_size_ ? wheel_.coordinate_is_angle(k) : hub_free_[static_cast<std::size_t>(k - wheel_size_)] >= 3;
  }

  /// All wheel coordinates (the rim free: the system's first ones).
  VectorX wheel_coordinates(const VectorX& q) const { return q.head(wheel_size_); }
  /// The system's coordinates from the wheel's and the hub's six.
  VectorX system_coordinates(const VectorX& wheel_q, const Eigen::Matrix<double, 6, 1>& hub_q) const {
    VectorX q(size());
    q.head(wheel_size_) = wheel_q;
    for (std::size_t j = 0; j < hub_free_.size(); ++j) q[wheel_size_ + static_cast<Eigen::Index>(j)] = hub_q[hub_free_[j]];
    return q;
  }
  /// The hub's six coordinates: the free ones from the system's q, the held ones as the joint
  /// set them at the last evaluation (its pose before any).
  Eigen::Matrix<double, 6, 1> hub_pose(const VectorX& q) const {
    Eigen::Matrix<double, 6, 1> pose = hub_q_;
    for (std::size_t j = 0; j < hub_free_.size(); ++j) pose[hub_free_[j]] = q[wheel_size_ + static_cast<Eigen::Index>(j)];
    return pose;
  }
  /// The system index of free hub coordinate k (0..5), or -1 if it is held.
  Eigen::Index hub_index(int k) const {
    for (std::size_t j = 0; j < hub_free_.size(); ++j)
      if (hub_free_[j] == k) return wheel_size_ + static_cast<Eigen::Index>(j);
    return -1;
  }
  const Wheel& wheel() const { return wheel_; }
  /// The ground the tire stands on.
  const road::Ground* ground() const { return wheel_.ground(); }

private:
  /// The hub's coordinates, rates and accelerations at time t: free ones from the system's,
  /// held ones at rest at the pose or following their motion.
  void set_hub(double t, const VectorX& q, const VectorX& q_dot, const VectorX& q_ddot) {
    for (std::size_t k = 0; k < 6; ++k) {
      const auto e = static_cast<Eigen::Index>(k);
      if (joint_.held[k]) {
        const tire::PrescribedValue m = joint_.motion[k] ? joint_.motion[k](t) : tire::PrescribedValue{joint_.pose[e]};
        hub_q_[e] = m.value;
        hub_q_dot_[e] = m.rate;
        hub_q_ddot_[e] = m.acceleration;
      }
    }
    for (std::size_t j = 0; j < hub_free_.size(); ++j) {
      const Eigen::Index i = wheel_size_ + static_cast<Eigen::Index>(j);
      hub_q_[hub_free_[j]] = q[i];
      hub_q_dot_[hub_free_[j]] = q_dot[i];
      hub_q_ddot_[hub_free_[j]] = q_ddot[i];
    }
  }

  /// The joint's generalised force on free hub coordinate k (RimSupport's meaning).
  double joint_force(std::size_t k, double t) const {
    const auto e = static_cast<Eigen::Index>(k);
    double force = joint_.applied[e];
    if (joint_.load[k]) force += joint_.load[k](t).value;
    if (joint_.stiffness[e] != 0.0 || joint_.damping[e] != 0.0) {
      const tire::PrescribedValue target = joint_.target[k] ? joint_.target[k](t) : tire::PrescribedValue{joint_.pose[e]};
      force -= joint_.stiffness[e] * (hub_q_[e] - target.value) + joint_.damping[e] * (hub_q_dot_[e] - target.rate);
    }
    return force;
  }

  /// The wheel's pattern with the rim's and the hub's free coordinates coupled densely.
  void build_pattern() {
    const SparseMatrix& pattern = wheel_.jacobian_q();
    const int rim = model_.rim_first();
    std::vector<int> body(12);  // system index of each body coordinate, -1 for held hub ones
    for (int k = 0; k < 6; ++k) {
      body[k] = rim + k;
      body[6 + k] = static_cast<int>(hub_index(k));
    }
    std::vector<Eigen::Triplet<double, int>> triplets;
    for (int column = 0; column < pattern.outerSize(); ++column)
      for (SparseMatrix::InnerIterator it(pattern, column); it; ++it) triplets.emplace_back(it.row(), column, 0.0);
    for (int a = 0; a < 12; ++a)
      for (int b = 0; b < 12; ++b)
        if (body[a] >= 0 && body[b] >= 0) triplets.emplace_back(body[a], body[b], 0.0);
    const auto n = static_cast<int>(size());
    jacobian_q_.resize(n, n);
    jacobian_q_.setFromTriplets(triplets.begin(), triplets.end());
    jacobian_q_.makeCompressed();
    wheel_entry_.clear();
    for (int column = 0; column < pattern.outerSize(); ++column)
      for (SparseMatrix::InnerIterator it(pattern, column); it; ++it)
        wheel_entry_.push_back(static_cast<int>(tire::detail::entry_index(jacobian_q_, static_cast<int>(it.row()), column)));
    for (int a = 0; a < 12; ++a)
      for (int b = 0; b < 12; ++b)
        block_entry_[a][b] = body[a] >= 0 && body[b] >= 0
                                 ? static_cast<int>(tire::detail::entry_index(jacobian_q_, body[a], body[b]))
                                 : -1;
    jacobian_qdot_ = jacobian_q_;
    mass_ = jacobian_q_;
  }

  /// The wheel's matrix values into the system's (the rest zero, to be added to).
  void copy_wheel(const SparseMatrix& from, SparseMatrix& to) const {
    std::fill(to.valuePtr(), to.valuePtr() + to.nonZeros(), 0.0);
    for (std::size_t at = 0; at < wheel_entry_.size(); ++at) to.valuePtr()[wheel_entry_[at]] = from.valuePtr()[at];
  }

  const tire::TireModel<E>& model_;
  Wheel wheel_;
  tire::RimSupport joint_;
  HubCoupling coupling_;
  Eigen::Index wheel_size_ = 0;
  std::vector<int> hub_free_;
  Eigen::Matrix<double, 6, 1> hub_q_, hub_q_dot_, hub_q_ddot_;
  VectorX residual_;
  SparseMatrix jacobian_q_, jacobian_qdot_, mass_;
  SparseMatrix local_mass_change_, local_jacobian_qdot_change_, local_jacobian_q_change_;  ///< evaluate_local_change
  std::vector<int> wheel_entry_;            ///< value index in the system's pattern of each wheel entry
  std::array<std::array<int, 12>, 12> block_entry_{};  ///< value index of each body-coordinate pair, -1 if held
};

} // namespace fetire::rig
