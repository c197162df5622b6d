#pragma once
/// \file
/// The rigid rim (33.2.4): a rigid body with mass m and central principal moments of inertia
/// J = diag(Ixx, Iyy, Izz) in the rim frame, coordinates (r_w, pi_w) (position of the wheel
/// centre, 3-1-2 angles). Its kinetic energy T = 1/2 m |r_w_dot|^2 + 1/2 Omega^T J Omega with
/// Omega = G'(pi_w) pi_w_dot (rim-frame components, G' = angular_velocity_matrix_body) gives
/// the generalised inertia forces
///
///     m r_w_ddot,        G'^T (J Omega_dot + Omega x J Omega),   Omega_dot = G' pi_ddot + G'_dot pi_dot,
///
/// Euler's equations carried to the angle coordinates by virtual work (delta phi' = G' delta pi).

#include <Eigen/Core>

#include "fetire/core/dual.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/core/rotation.hpp"

namespace fetire::tire {

/// Generalised inertia force of the rim in scalar S (6: force on r_w, then on pi_w).
template <typename S>
Eigen::Matrix<S, 6, 1> rim_inertia_force(double mass, const Vector3& inertia, const Eigen::Matrix<S, 6, 1>& x,
                                         const Eigen::Matrix<S, 6, 1>& x_dot, const Eigen::Matrix<S, 6, 1>& x_ddot) {
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  const Vec3 angles = x.template tail<3>(), rates = x_dot.template tail<3>();
  const Eigen::Matrix<S, 3, 3> g_body = angular_velocity_matrix_body(angles);
  const Vec3 omega = g_body * rates;
  const Vec3 omega_dot = g_body * Vec3(x_ddot.template tail<3>()) + angular_velocity_matrix_body_derivative(angles, rates) * rates;
  const Vec3 momentum = inertia.cast<S>().cwiseProduct(omega);
  Eigen::Matrix<S, 6, 1> out;
  out.template head<3>() = S(mass) * x_ddot.template head<3>();
  out.template tail<3>() = g_body.transpose() * (inertia.cast<S>().cwiseProduct(omega_dot) + omega.cross(momentum));
  return out;
}

/// The rim's generalised inertia force with its derivatives (double).
struct RimInertia {
  Eigen::Matrix<double, 6, 1> force;
  Eigen::Matrix<double, 6, 6> force_q;      ///< d force / dx
  Eigen::Matrix<double, 6, 6> force_qdot;   ///< d force / dx_dot
  Eigen::Matrix<double, 6, 6> mass;         ///< d force / dx_ddot: blockdiag(m I, G'^T J G')
};

template <typename = void>  // compiled only where it is used (docs/architecture.md)
RimInertia rim_inertia(double mass, const Vector3& inertia, const Eigen::Matrix<double, 6, 1>& x,
                       const Eigen::Matrix<double, 6, 1>& x_dot, const Eigen::Matrix<double, 6, 1>& x_ddot) {
  using AD = Dual<12>;
  Eigen::Matrix<AD, 6, 1> x_ad, x_dot_ad, x_ddot_ad;
  for (int k = 0; k < 6; ++k) {
    x_ad[k] = AD::variable(x[k], k);
    x_dot_ad[k] = AD::variable(x_dot[k], 6 + k);
    x_ddot_ad[k] = AD(x_ddot[k]);
  }
  const Eigen::Matrix<AD, 6, 1> f = rim_inertia_force<AD>(mass, inertia, x_ad, x_dot_ad, x_ddot_ad);
  RimInertia out;
  for (int row = 0; row < 6; ++row) {
    out.force[row] = f[row].value;
    for (int k = 0; k < 6; ++k) {
      out.force_q(row, k) = f[row].derivative[k];
      out.force_qdot(row, k) = f[row].derivative[6 + k];
    }
  }
  const Matrix3 g_body = angular_velocity_matrix_body(Vector3(x.tail<3>()));
  out.mass.setZero();
  out.mass.topLeftCorner<3, 3>() = mass * Matrix3::Identity();
  out.mass.bottomRightCorner<3, 3>() = g_body.transpose() * inertia.asDiagonal() * g_body;
  return out;
}

} // namespace fetire::tire
