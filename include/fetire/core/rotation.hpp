#pragma once
/// \file
/// 3-1-2 rotations, skew matrices and the maps between angle rates and angular velocity.
///
/// **Convention.** The angle vector of a node or frame is stored *by axis*,
/// pi = (pi_x, pi_y, pi_z) [rad], and the rotations are applied in the sequence 3-1-2: first
/// about z by pi_z, then about the new x by pi_x, then about the new y by pi_y:
///
///     A(pi) = Rz(pi_z) * Rx(pi_x) * Ry(pi_y),
///
/// where A maps components in the rotated frame to components in the fixed frame
/// (A_0i in (33.2): r_0 = A_0i r_i). With this storage the small-angle form is
/// A ~ I + skew(pi). The configuration is singular (gimbal lock) when cos(pi_x) = 0. The spin
/// of a wheel about its axis Y is the last rotation, so it never meets the singularity, and
/// pi_y may grow without bound (see the continuity overload of angles_312).
///
/// Angular velocity: omega = G(pi) pi_dot in fixed-frame components, omega' = G'(pi) pi_dot in
/// rotated-frame components, G = A G'. In the node velocity relations after (33.2),
/// omega_i = omega_f + A_0f B_fi H_pi_i dq_dot, B_fi is G of the relative angles and
/// B_fi_dot its time derivative (element-pitfalls.md, item 3).
///
/// All functions are templates on the scalar so that kernels may later be differentiated
/// automatically; callers use double (Vector3, Matrix3 of fwd.hpp).

#include <array>
#include <cmath>
#include <sstream>
#include <type_traits>

#include <Eigen/Core>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"

namespace fetire {

/// |cos(pi_x)| below which the 3-1-2 angles are treated as singular.
inline constexpr double gimbal_lock_tolerance = 1e-10;

namespace detail {

/// Throws NumericalError if |cos(pi_x)| < gimbal_lock_tolerance; `where` names the caller.
template <typename Scalar>
void require_not_gimbal_lock(const Scalar& cos_pi_x, const Scalar& pi_x, const char* where) {
  using std::abs;
  if (abs(cos_pi_x) < Scalar(gimbal_lock_tolerance)) {
    std::ostringstream out;
    out << where << ": singular 3-1-2 configuration (gimbal lock): cos(pi_x) = " << cos_pi_x
        << " at pi_x = " << pi_x << " rad, |cos(pi_x)| < " << gimbal_lock_tolerance
        << "; pi_y and pi_z are not unique there (only pi_z + pi_y at pi_x = +pi/2, "
           "pi_z - pi_y at pi_x = -pi/2) and the angle rates are undefined";
    throw NumericalError(out.str());
  }
}

/// The multiple of 2 pi that brings `angle` nearest to `target`, added to `angle`.
template <typename Scalar>
Scalar unwrap_near(const Scalar& angle, const Scalar& target) {
  using std::round;
  const Scalar two_pi = Scalar(2 * pi);
  return angle + two_pi * round((target - angle) / two_pi);
}

} // namespace detail

/// Skew-symmetric matrix of a vector: skew(a) * b = a x b.
/// \param v vector, any unit
/// \return the 3x3 matrix [[0, -v_z, v_y], [v_z, 0, -v_x], [-v_y, v_x, 0]] (tilde in (33.1))
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> skew(const Eigen::Matrix<Scalar, 3, 1>& v) {
  Eigen::Matrix<Scalar, 3, 3> m;
  m << Scalar(0), -v.z(), v.y(),
       v.z(), Scalar(0), -v.x(),
       -v.y(), v.x(), Scalar(0);
  return m;
}

/// Axial vector of the skew-symmetric part of a matrix: unskew(skew(v)) = v.
/// \param m 3x3 matrix, any unit; its symmetric part is ignored
/// \return v with skew(v) = (m - m^T) / 2
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> unskew(const Eigen::Matrix<Scalar, 3, 3>& m) {
  return Eigen::Matrix<Scalar, 3, 1>(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) /
         Scalar(2);
}

/// Rotation about x: maps rotated-frame components to fixed-frame components.
/// \param angle rotation angle [rad], right-handed about x
/// \return Rx(angle); Rx(pi/2) e_y = e_z
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_x(const Scalar& angle) {
  static_assert(!std::is_integral_v<Scalar>, "rotation_x: pass the angle as a floating-point value");
  using std::cos;
  using std::sin;
  const Scalar c = cos(angle), s = sin(angle);
  Eigen::Matrix<Scalar, 3, 3> r;
  r << Scalar(1), Scalar(0), Scalar(0),
       Scalar(0), c, -s,
       Scalar(0), s, c;
  return r;
}

/// Rotation about y: maps rotated-frame components to fixed-frame components.
/// \param angle rotation angle [rad], right-handed about y
/// \return Ry(angle); Ry(pi/2) e_z = e_x
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_y(const Scalar& angle) {
  static_assert(!std::is_integral_v<Scalar>, "rotation_y: pass the angle as a floating-point value");
  using std::cos;
  using std::sin;
  const Scalar c = cos(angle), s = sin(angle);
  Eigen::Matrix<Scalar, 3, 3> r;
  r << c, Scalar(0), s,
       Scalar(0), Scalar(1), Scalar(0),
       -s, Scalar(0), c;
  return r;
}

/// Rotation about z: maps rotated-frame components to fixed-frame components.
/// \param angle rotation angle [rad], right-handed about z
/// \return Rz(angle); Rz(pi/2) e_x = e_y
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_z(const Scalar& angle) {
  static_assert(!std::is_integral_v<Scalar>, "rotation_z: pass the angle as a floating-point value");
  using std::cos;
  using std::sin;
  const Scalar c = cos(angle), s = sin(angle);
  Eigen::Matrix<Scalar, 3, 3> r;
  r << c, -s, Scalar(0),
       s, c, Scalar(0),
       Scalar(0), Scalar(0), Scalar(1);
  return r;
}

/// Direction-cosine matrix of the 3-1-2 angles, A_0i(pi_i) in (33.2).
/// \param angles pi = (pi_x, pi_y, pi_z) [rad], stored by axis
/// \return A(pi) = Rz(pi_z) Rx(pi_x) Ry(pi_y), rotated-frame to fixed-frame components
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_312(const Eigen::Matrix<Scalar, 3, 1>& angles) {
  using std::cos;
  using std::sin;
  const Scalar cx = cos(angles.x()), sx = sin(angles.x());
  const Scalar cy = cos(angles.y()), sy = sin(angles.y());
  const Scalar cz = cos(angles.z()), sz = sin(angles.z());
  // Rz Rx Ry multiplied out: one evaluation of the trigonometric functions, no products.
  Eigen::Matrix<Scalar, 3, 3> a;
  a << cz * cy - sz * sx * sy, -sz * cx, cz * sy + sz * sx * cy,
       sz * cy + cz * sx * sy, cz * cx, sz * sy - cz * sx * cy,
       -cx * sy, sx, cx * cy;
  return a;
}

/// Partial derivatives of A(pi) with respect to the three angles, for element tangents.
/// \param angles pi = (pi_x, pi_y, pi_z) [rad]
/// \return {dA/dpi_x, dA/dpi_y, dA/dpi_z} [1/rad]; dA/dpi_k = skew(G e_k) A
template <typename Scalar>
std::array<Eigen::Matrix<Scalar, 3, 3>, 3> rotation_312_partials(
    const Eigen::Matrix<Scalar, 3, 1>& angles) {
  using std::cos;
  using std::sin;
  const Scalar cx = cos(angles.x()), sx = sin(angles.x());
  const Scalar cy = cos(angles.y()), sy = sin(angles.y());
  const Scalar cz = cos(angles.z()), sz = sin(angles.z());
  std::array<Eigen::Matrix<Scalar, 3, 3>, 3> d;
  d[0] << -sz * cx * sy, sz * sx, sz * cx * cy,
          cz * cx * sy, -cz * sx, -cz * cx * cy,
          sx * sy, cx, -sx * cy;
  d[1] << -cz * sy - sz * sx * cy, Scalar(0), cz * cy - sz * sx * sy,
          -sz * sy + cz * sx * cy, Scalar(0), sz * cy + cz * sx * sy,
          -cx * cy, Scalar(0), -cx * sy;
  d[2] << -sz * cy - cz * sx * sy, -cz * cx, -sz * sy + cz * sx * cy,
          cz * cy - sz * sx * sy, -sz * cx, cz * sy + sz * sx * cy,
          Scalar(0), Scalar(0), Scalar(0);
  return d;
}

/// 3-1-2 angles of a rotation matrix, principal branch: pi_x in [-pi/2, pi/2],
/// pi_y and pi_z in [-pi, pi].
/// \param a rotation matrix (rotated-frame to fixed-frame components); products of rotations
///        with round-off drift are accepted, anything farther than 1e-6 from a rotation is not
/// \return pi = (pi_x, pi_y, pi_z) [rad] with rotation_312(pi) = a
/// \throws ArgumentError if `a` is not a rotation (|A^T A - I| > 1e-6 or det A < 0)
/// \throws NumericalError at gimbal lock, |cos(pi_x)| < 1e-10: pi_y, pi_z are not unique
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> angles_312(const Eigen::Matrix<Scalar, 3, 3>& a) {
  using std::atan2;
  using std::sqrt;
  const Scalar orthogonality_error =
      (a.transpose() * a - Eigen::Matrix<Scalar, 3, 3>::Identity()).cwiseAbs().maxCoeff();
  const Scalar det = a.col(0).dot(
      Eigen::Matrix<Scalar, 3, 1>(a(1, 1) * a(2, 2) - a(2, 1) * a(1, 2),
                                  a(2, 1) * a(0, 2) - a(0, 1) * a(2, 2),
                                  a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2)));
  // Written so that NaN fails too.
  if (!(orthogonality_error <= Scalar(1e-6) && det > Scalar(0))) {
    std::ostringstream value;
    value << "(max |A^T A - I| = " << orthogonality_error << ", det A = " << det << ")";
    throw ArgumentError(detail::argument_message(
        "angles_312: A", value.str(), "a rotation matrix: A^T A = I within 1e-6 and det A = +1"));
  }
  // Row 2 of A is (-cx sy, sx, cx cy), column 1 is (-sz cx, cz cx, sx).
  const Scalar cos_pi_x = sqrt(a(0, 1) * a(0, 1) + a(1, 1) * a(1, 1));
  const Scalar pi_x = atan2(a(2, 1), cos_pi_x);
  detail::require_not_gimbal_lock(cos_pi_x, pi_x, "angles_312");
  return Eigen::Matrix<Scalar, 3, 1>(pi_x, atan2(-a(2, 0), a(2, 2)), atan2(-a(0, 1), a(1, 1)));
}

/// 3-1-2 angles of a rotation matrix on the branch nearest to a previous angle vector:
/// pi_x in [-pi/2, pi/2], pi_y and pi_z shifted by multiples of 2 pi to lie within pi of
/// `previous`. Keeps the accumulated spin angle pi_y of a wheel continuous in time.
/// The other branch (pi - pi_x, pi_y + pi, pi_z + pi) is never chosen: reaching it
/// continuously would pass through gimbal lock.
/// \param a rotation matrix, as for angles_312(a)
/// \param previous angles [rad] of a nearby earlier configuration
/// \return pi [rad] with rotation_312(pi) = a
/// \throws ArgumentError, NumericalError as angles_312(a)
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> angles_312(const Eigen::Matrix<Scalar, 3, 3>& a,
                                       const Eigen::Matrix<Scalar, 3, 1>& previous) {
  Eigen::Matrix<Scalar, 3, 1> p = angles_312(a);
  p.y() = detail::unwrap_near(p.y(), previous.y());
  p.z() = detail::unwrap_near(p.z(), previous.z());
  return p;
}

/// Map from angle rates to angular velocity in fixed-frame components, omega = G(pi) pi_dot
/// (B in the velocity relations after (33.2)).
/// \param angles pi = (pi_x, pi_y, pi_z) [rad]
/// \return G [1]: [[cz, -sz cx, 0], [sz, cz cx, 0], [0, sx, 1]]; its columns are the axes of
///         the three rotations (z_0, rotated x, twice-rotated y) in the fixed frame
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> angular_velocity_matrix_fixed(const Eigen::Matrix<Scalar, 3, 1>& angles) {
  using std::cos;
  using std::sin;
  const Scalar cx = cos(angles.x()), sx = sin(angles.x());
  const Scalar cz = cos(angles.z()), sz = sin(angles.z());
  Eigen::Matrix<Scalar, 3, 3> g;
  g << cz, -sz * cx, Scalar(0),
       sz, cz * cx, Scalar(0),
       Scalar(0), sx, Scalar(1);
  return g;
}

/// G(pi) of the 3-1-2 angles pi of a rotation matrix, from its entries and without trig: A's
/// column 1 is (-sin pi_z cos pi_x, cos pi_z cos pi_x, sin pi_x), so cos pi_x = |(a_01, a_11)|
/// (pi_x on the principal branch, cos pi_x >= 0).
/// \param a rotation matrix A(pi) away from gimbal lock
/// \return G(pi) [1], as angular_velocity_matrix_fixed(angles_312(a))
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> angular_velocity_matrix_fixed_of_rotation(const Eigen::Matrix<Scalar, 3, 3>& a) {
  using std::sqrt;
  const Scalar cx = sqrt(a(0, 1) * a(0, 1) + a(1, 1) * a(1, 1)), sx = a(2, 1);
  const Scalar sz = -a(0, 1) / cx, cz = a(1, 1) / cx;
  Eigen::Matrix<Scalar, 3, 3> g;
  g << cz, -sz * cx, Scalar(0),
       sz, cz * cx, Scalar(0),
       Scalar(0), sx, Scalar(1);
  return g;
}

/// Map from angle rates to angular velocity in rotated-frame components,
/// omega' = G'(pi) pi_dot, with G = A G'.
/// \param angles pi = (pi_x, pi_y, pi_z) [rad]
/// \return G' [1]: [[cy, 0, -sy cx], [0, 1, sx], [sy, 0, cy cx]]
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> angular_velocity_matrix_body(const Eigen::Matrix<Scalar, 3, 1>& angles) {
  using std::cos;
  using std::sin;
  const Scalar cx = cos(angles.x()), sx = sin(angles.x());
  const Scalar cy = cos(angles.y()), sy = sin(angles.y());
  Eigen::Matrix<Scalar, 3, 3> g;
  g << cy, Scalar(0), -sy * cx,
       Scalar(0), Scalar(1), sx,
       sy, Scalar(0), cy * cx;
  return g;
}

/// Time derivative of G along a motion: it gives the velocity-quadratic term of the angular
/// acceleration, epsilon = G pi_ddot + G_dot pi_dot (B_fi_dot after (33.2)).
/// \param angles pi = (pi_x, pi_y, pi_z) [rad]
/// \param angle_rates pi_dot [rad/s]
/// \return dG/dt [1/s]
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> angular_velocity_matrix_fixed_derivative(
    const Eigen::Matrix<Scalar, 3, 1>& angles, const Eigen::Matrix<Scalar, 3, 1>& angle_rates) {
  using std::cos;
  using std::sin;
  const Scalar cx = cos(angles.x()), sx = sin(angles.x());
  const Scalar cz = cos(angles.z()), sz = sin(angles.z());
  const Scalar dx = angle_rates.x(), dz = angle_rates.z();
  Eigen::Matrix<Scalar, 3, 3> g;
  g << -sz * dz, -cz * cx * dz + sz * sx * dx, Scalar(0),
       cz * dz, -sz * cx * dz - cz * sx * dx, Scalar(0),
       Scalar(0), cx * dx, Scalar(0);
  return g;
}

/// Time derivative of G' along a motion: epsilon' = G' pi_ddot + G'_dot pi_dot.
/// \param angles pi = (pi_x, pi_y, pi_z) [rad]
/// \param angle_rates pi_dot [rad/s]
/// \return dG'/dt [1/s]
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> angular_velocity_matrix_body_derivative(
    const Eigen::Matrix<Scalar, 3, 1>& angles, const Eigen::Matrix<Scalar, 3, 1>& angle_rates) {
  using std::cos;
  using std::sin;
  const Scalar cx = cos(angles.x()), sx = sin(angles.x());
  const Scalar cy = cos(angles.y()), sy = sin(angles.y());
  const Scalar dx = angle_rates.x(), dy = angle_rates.y();
  Eigen::Matrix<Scalar, 3, 3> g;
  g << -sy * dy, Scalar(0), -cy * cx * dy + sy * sx * dx,
       Scalar(0), Scalar(0), cx * dx,
       cy * dy, Scalar(0), -sy * cx * dy - cy * sx * dx;
  return g;
}

/// Angle rates from the angular velocity in fixed-frame components, pi_dot = G^-1 omega.
/// \param angles pi = (pi_x, pi_y, pi_z) [rad]
/// \param omega angular velocity, fixed-frame components [rad/s]
/// \return pi_dot [rad/s]
/// \throws NumericalError at gimbal lock, |cos(pi_x)| < 1e-10 (G is singular, det G = cos pi_x)
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> angle_rates_from_angular_velocity_fixed(
    const Eigen::Matrix<Scalar, 3, 1>& angles, const Eigen::Matrix<Scalar, 3, 1>& omega) {
  using std::cos;
  using std::sin;
  const Scalar cx = cos(angles.x()), sx = sin(angles.x());
  const Scalar cz = cos(angles.z()), sz = sin(angles.z());
  detail::require_not_gimbal_lock(cx, angles.x(), "angle_rates_from_angular_velocity_fixed");
  const Scalar rate_y = (-sz * omega.x() + cz * omega.y()) / cx;
  return Eigen::Matrix<Scalar, 3, 1>(cz * omega.x() + sz * omega.y(), rate_y,
                                     omega.z() - sx * rate_y);
}

/// The inverse of G: pi_dot = G^-1(pi) omega (fixed-frame components).
/// \param angles pi = (pi_x, pi_y, pi_z) [rad]
/// \return G^-1 [1]: [[cz, sz, 0], [-sz/cx, cz/cx, 0], [sx sz/cx, -sx cz/cx, 1]]
/// \throws NumericalError at gimbal lock (checked for arithmetic scalars; an automatic-
///         differentiation scalar is only ever used at a point already checked in double)
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> angular_velocity_matrix_fixed_inverse(const Eigen::Matrix<Scalar, 3, 1>& angles) {
  using std::cos;
  using std::sin;
  const Scalar cx = cos(angles.x()), sx = sin(angles.x());
  const Scalar cz = cos(angles.z()), sz = sin(angles.z());
  if constexpr (std::is_arithmetic_v<Scalar>)
    detail::require_not_gimbal_lock(cx, angles.x(), "angular_velocity_matrix_fixed_inverse");
  Eigen::Matrix<Scalar, 3, 3> g;
  g << cz, sz, Scalar(0),
       -sz / cx, cz / cx, Scalar(0),
       sx * sz / cx, -sx * cz / cx, Scalar(1);
  return g;
}

/// Angle rates from the angular velocity in rotated-frame components, pi_dot = G'^-1 omega'.
/// \param angles pi = (pi_x, pi_y, pi_z) [rad]
/// \param omega_body angular velocity, rotated-frame components [rad/s]
/// \return pi_dot [rad/s]
/// \throws NumericalError at gimbal lock, |cos(pi_x)| < 1e-10 (det G' = cos pi_x)
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> angle_rates_from_angular_velocity_body(
    const Eigen::Matrix<Scalar, 3, 1>& angles, const Eigen::Matrix<Scalar, 3, 1>& omega_body) {
  using std::cos;
  using std::sin;
  const Scalar cx = cos(angles.x()), sx = sin(angles.x());
  const Scalar cy = cos(angles.y()), sy = sin(angles.y());
  detail::require_not_gimbal_lock(cx, angles.x(), "angle_rates_from_angular_velocity_body");
  const Scalar rate_z = (-sy * omega_body.x() + cy * omega_body.z()) / cx;
  return Eigen::Matrix<Scalar, 3, 1>(cy * omega_body.x() + sy * omega_body.z(),
                                     omega_body.y() - sx * rate_z, rate_z);
}

/// Small-angle form of A, first order in |pi|: the relative node rotations A_fi(H_pi dq) of
/// (33.2) in a linear kernel. The error is O(|pi|^2).
/// \param angles pi [rad], |pi| << 1
/// \return I + skew(pi)
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> rotation_312_small(const Eigen::Matrix<Scalar, 3, 1>& angles) {
  return Eigen::Matrix<Scalar, 3, 3>::Identity() + skew(angles);
}

} // namespace fetire
