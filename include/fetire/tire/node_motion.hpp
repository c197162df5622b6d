#pragma once
/// \file
/// Motion of one shell node from the tire's coordinates (33.2.2): the node's coordinates
/// relative to the rigid rim (Delta r in rim components, 3-1-2 angles Delta pi of its frame
/// relative to the rim frame) and the rim's own six (r_w inertial, 3-1-2 angles pi_w), to
/// the node's absolute coordinates (r, pi) that the element works in (33.3), with their
/// velocities, accelerations and first derivatives.
///
///     r     = r_w + A_0w (r_i0 + Delta r),          A_0i = A_0w A_wi(Delta pi),
///     v     = v_w + omega_w x s + A_0w Delta r_dot,  s = A_0w (r_i0 + Delta r),
///     omega = omega_w + A_0w G(Delta pi) Delta pi_dot,     pi_dot = G(pi)^-1 omega,
///
/// (the velocity relations of 33.2.2; omega in inertial components, G =
/// angular_velocity_matrix_fixed). The accelerations follow by one more time derivative;
/// their velocity-quadratic part carries the centrifugal and Coriolis effects of a spinning
/// wheel (element-pitfalls.md item 7).
///
/// With x = (Delta r, Delta pi, r_w, pi_w) the node's 12 coordinates and z = (r, pi) its 6
/// absolute ones: z_dot = J(x) x_dot with J = dz/dx, and z_ddot = J x_ddot + (J_dot x_dot).
/// A bead node is fixed to the rim: its Delta r and Delta pi are zero and only the rim
/// columns of J matter.

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "fetire/core/dual.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/core/rotation.hpp"

namespace fetire::tire {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector12 = Eigen::Matrix<double, 12, 1>;
using Matrix6x12 = Eigen::Matrix<double, 6, 12>;
using Matrix12 = Eigen::Matrix<double, 12, 12>;

/// Absolute position, velocity and acceleration of a node, and J = dz/dx, in scalar S.
template <typename S>
struct NodeMotionT {
  Eigen::Matrix<S, 6, 1> position;      ///< z = (r m, pi rad)
  Eigen::Matrix<S, 6, 1> velocity;      ///< z_dot = J x_dot
  Eigen::Matrix<S, 6, 1> acceleration;  ///< z_ddot = J x_ddot + J_dot x_dot
  Eigen::Matrix<S, 6, 12> jacobian;     ///< J = dz/dx = dz_dot/dx_dot
};

/// 3-1-2 angles of a rotation matrix by the formula of angles_312 without its checks, so
/// that it runs on dual numbers; the caller checks the matrix in double.
template <typename S>
Eigen::Matrix<S, 3, 1> angles_312_of(const Eigen::Matrix<S, 3, 3>& a) {
  using std::atan2;
  using std::sqrt;
  return {atan2(a(2, 1), sqrt(a(0, 1) * a(0, 1) + a(1, 1) * a(1, 1))), atan2(-a(2, 0), a(2, 2)),
          atan2(-a(0, 1), a(1, 1))};
}

/// The node's absolute motion from its relative coordinates and the rim's (file comment).
/// \param reference_position r_i0, the undeformed node position in the rim frame, m
/// \param x (Delta r m, Delta pi rad, r_w m, pi_w rad); \param x_dot, x_ddot their rates
template <typename S>
NodeMotionT<S> node_motion(const Vector3& reference_position, const Eigen::Matrix<S, 12, 1>& x,
                           const Eigen::Matrix<S, 12, 1>& x_dot, const Eigen::Matrix<S, 12, 1>& x_ddot) {
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  using Mat3 = Eigen::Matrix<S, 3, 3>;
  const Vec3 dr = x.template segment<3>(0), dpi = x.template segment<3>(3);
  const Vec3 r_w = x.template segment<3>(6), pi_w = x.template segment<3>(9);
  const Vec3 dr_dot = x_dot.template segment<3>(0), dpi_dot = x_dot.template segment<3>(3);
  const Vec3 r_w_dot = x_dot.template segment<3>(6), pi_w_dot = x_dot.template segment<3>(9);
  const Vec3 dr_ddot = x_ddot.template segment<3>(0), dpi_ddot = x_ddot.template segment<3>(3);
  const Vec3 r_w_ddot = x_ddot.template segment<3>(6), pi_w_ddot = x_ddot.template segment<3>(9);

  const Mat3 rim = rotation_312(pi_w);
  const Mat3 absolute = rim * rotation_312(dpi);  // A_0i = A_0w A_wi
  const Vec3 s = rim * (reference_position.cast<S>() + dr);
  const Vec3 angles = angles_312_of(absolute);

  const Mat3 g_rim = angular_velocity_matrix_fixed(pi_w);
  const Mat3 g_relative = angular_velocity_matrix_fixed(dpi);
  const Mat3 g_inverse = angular_velocity_matrix_fixed_inverse(angles);
  const Vec3 omega_rim = g_rim * pi_w_dot;
  const Vec3 omega_relative = rim * (g_relative * dpi_dot);  // inertial components
  const Vec3 omega = omega_rim + omega_relative;
  const Vec3 dr_dot_inertial = rim * dr_dot;

  NodeMotionT<S> out;
  out.position.template head<3>() = r_w + s;
  out.position.template tail<3>() = angles;
  out.jacobian.setZero();
  out.jacobian.template block<3, 3>(0, 0) = rim;
  out.jacobian.template block<3, 3>(0, 6) = Mat3::Identity();
  out.jacobian.template block<3, 3>(0, 9) = -skew(s) * g_rim;  // delta s = delta phi_w x s
  out.jacobian.template block<3, 3>(3, 3) = g_inverse * rim * g_relative;
  out.jacobian.template block<3, 3>(3, 9) = g_inverse * g_rim;

  const Vec3 s_dot = omega_rim.cross(s) + dr_dot_inertial;
  const Vec3 angle_rates = g_inverse * omega;
  out.velocity.template head<3>() = r_w_dot + s_dot;
  out.velocity.template tail<3>() = angle_rates;

  // One more time derivative: d/dt (A_0w a) = omega_w x (A_0w a) + A_0w a_dot.
  const Vec3 alpha_rim = g_rim * pi_w_ddot + angular_velocity_matrix_fixed_derivative(pi_w, pi_w_dot) * pi_w_dot;
  out.acceleration.template head<3>() = r_w_ddot + alpha_rim.cross(s) + omega_rim.cross(s_dot) +
                                        omega_rim.cross(dr_dot_inertial) + rim * dr_ddot;
  const Vec3 omega_dot =
      alpha_rim + omega_rim.cross(omega_relative) +
      rim * (g_relative * dpi_ddot + angular_velocity_matrix_fixed_derivative(dpi, dpi_dot) * dpi_dot);
  // omega = G(pi) pi_dot  =>  pi_ddot = G^-1 (omega_dot - G_dot pi_dot)
  out.acceleration.template tail<3>() =
      g_inverse * (omega_dot - angular_velocity_matrix_fixed_derivative(angles, angle_rates) * angle_rates);
  return out;
}

/// A node's motion with the first derivatives the tire's Jacobians need (double precision).
struct NodeMotion {
  Vector6 position, velocity, acceleration;
  Matrix6x12 jacobian;                ///< J = dz/dx
  Matrix6x12 velocity_q;              ///< d z_dot / dx
  Matrix6x12 acceleration_q;          ///< d z_ddot / dx (at the given x_ddot)
  Matrix6x12 acceleration_qdot;       ///< d z_ddot / dx_dot
  std::array<Matrix6x12, 12> jacobian_q;  ///< dJ/dx_n, n = 0..11 (for d(J^T g)/dx at fixed g)
};

/// Value of a node's motion only (no derivatives).
template <typename = void>  // compiled only where it is used (docs/architecture.md)
NodeMotionT<double> node_motion_value(const Vector3& reference_position, const Vector12& x,
                                     const Vector12& x_dot, const Vector12& x_ddot) {
  return node_motion<double>(reference_position, x, x_dot, x_ddot);
}

/// A node's motion and its derivatives, by one forward pass in dual numbers over (x, x_dot)
/// (24 directions; the kernel is a few hundred operations).
template <typename = void>  // compiled only where it is used (docs/architecture.md)
NodeMotion node_motion_with_derivatives(const Vector3& reference_position, const Vector12& x,
                                        const Vector12& x_dot, const Vector12& x_ddot) {
  using AD = Dual<24>;
  Eigen::Matrix<AD, 12, 1> x_ad, x_dot_ad, x_ddot_ad;
  for (int k = 0; k < 12; ++k) {
    x_ad[k] = AD::variable(x[k], k);
    x_dot_ad[k] = AD::variable(x_dot[k], 12 + k);
    x_ddot_ad[k] = AD(x_ddot[k]);
  }
  const NodeMotionT<AD> m = node_motion<AD>(reference_position, x_ad, x_dot_ad, x_ddot_ad);
  NodeMotion out;
  for (int row = 0; row < 6; ++row) {
    out.position[row] = m.position[row].value;
    out.velocity[row] = m.velocity[row].value;
    out.acceleration[row] = m.acceleration[row].value;
    for (int n = 0; n < 12; ++n) {
      out.velocity_q(row, n) = m.velocity[row].derivative[n];
      out.acceleration_q(row, n) = m.acceleration[row].derivative[n];
      out.acceleration_qdot(row, n) = m.acceleration[row].derivative[12 + n];
    }
    for (int column = 0; column < 12; ++column) {
      out.jacobian(row, column) = m.jacobian(row, column).value;
      for (int n = 0; n < 12; ++n) out.jacobian_q[n](row, column) = m.jacobian(row, column).derivative[n];
    }
  }
  return out;
}

/// d(J^T g)/dx at fixed g: the geometric part of the derivative of the generalised force
/// J^T g of an absolute nodal force g (12 x 12, row = generalised coordinate, column = x_n).
template <typename = void>  // compiled only where it is used (docs/architecture.md)
Matrix12 generalized_force_derivative(const NodeMotion& motion, const Vector6& g) {
  Matrix12 out;
  for (int n = 0; n < 12; ++n) out.col(n) = motion.jacobian_q[n].transpose() * g;
  return out;
}

} // namespace fetire::tire
