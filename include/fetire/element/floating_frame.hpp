#pragma once
/// \file
/// The machinery shared by fetire's floating-frame elements (the Craig-Bampton element of
/// the specification and the corotational element): the element's reference data, the
/// local deformation of the nodes relative to a floating frame (33.2), the Newton solve for
/// the frame, and the forces and mass in absolute nodal coordinates (33.3) with exact
/// tangents. Derivation: docs/theory/floating-frame.md (the tangents: its "Tangents" section).
///
/// Notation (33.2): a node i has absolute position r_i and 3-1-2 angles pi_i (A_0i); the
/// floating frame has origin r_f and orientation A_0f; rho_i is the node's reference
/// position in the frame, C_i the constant offset of the node frame from the element frame
/// in the reference state (element-pitfalls.md item 1). The local deformation is
///     u_i = A_0f^T (r_i - r_f) - rho_i,      A(theta_i) = A_0f^T A_0i C_i^T,
/// d = (u_1, theta_1, ..., u_4, theta_4). The frame is fixed by six conditions W d = 0:
/// W = R^T M (the rigid modes, mass-weighted) makes d exactly a combination of the 18
/// elastic modes, d = H dq, dq = H^T M d (the Craig-Bampton element); other W give other
/// corotational frames.

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "fetire/core/dual.hpp"
#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/core/rotation.hpp"
#include "fetire/element/concepts.hpp"
#include "fetire/element/linear_shell.hpp"
#include "fetire/material/laminate.hpp"

namespace fetire::element {

/// Internal damping of the elements (33.1): (delta Omega + beta Omega^2) dq_dot.
struct ElementDamping {
  double beta = 0.0;   ///< stiffness-proportional factor, s
  double delta = 0.0;  ///< modal factor delta of (33.1) (a mode's damping ratio is (delta + beta omega) / 2)
};

/// Reference data of one element shape: the same for every element of a ring of the tire,
/// so it is computed once per profile segment and shared.
struct ElementReference {
  std::array<Vector2, 4> local_nodes;                 ///< node coordinates in the element plane, m
  LinearShellMatrices linear;                         ///< linear K and consistent M, local frame
  ElementModes modes;                                 ///< free-free modes: H (24x18), Omega^2, rigid modes
  Eigen::Matrix<double, 18, 1> omega;                 ///< elastic natural frequencies Omega, rad/s
  Eigen::Matrix<double, 18, 24> modes_transpose_mass; ///< H^T M: dq = H^T M d
  Eigen::Matrix<double, 6, 24> rigid_transpose_mass;  ///< R^T M: the Craig-Bampton frame conditions
  Matrix24 damping_matrix;                            ///< M H diag(delta Omega + beta Omega^2) H^T M
  Eigen::Matrix<double, 6, 24> geometric_frame_weights; ///< best fit of the node positions: sum u_i = 0, sum rho_i x u_i = 0
  ElementDamping damping;
  double size = 0.0;                                  ///< longest diagonal, m (scales the frame tolerance)
};

/// Builds the reference data of an element shape.
/// \param local_nodes the four nodes in the element plane, counter-clockwise, m
/// \param section laminate about the element plane
/// \param drilling drilling DOF parameters (33.3.4)
/// \param damping internal damping (33.1)
template <typename = void>  // compiled only where it is used (docs/architecture.md)
std::shared_ptr<const ElementReference> make_element_reference(const std::array<Vector2, 4>& local_nodes,
                                                               const material::Laminate& section,
                                                               const DrillingParameters& drilling,
                                                               const ElementDamping& damping) {
  require_argument(damping.beta >= 0.0, "beta", damping.beta, ">= 0 s");
  require_argument(damping.delta >= 0.0, "delta", damping.delta, ">= 0");
  auto reference = std::make_shared<ElementReference>();
  reference->local_nodes = local_nodes;
  reference->linear = linear_shell_matrices(local_nodes, section, drilling);
  reference->modes = element_modes(reference->linear);
  reference->omega = reference->modes.omega_squared.cwiseSqrt();
  const Matrix24& M = reference->linear.mass;
  reference->modes_transpose_mass = reference->modes.H.transpose() * M;
  reference->rigid_transpose_mass = reference->modes.rigid.transpose() * M;
  const Eigen::Matrix<double, 18, 1> modal_damping =
      damping.delta * reference->omega + damping.beta * reference->modes.omega_squared;
  reference->damping_matrix =
      reference->modes_transpose_mass.transpose() * modal_damping.asDiagonal() * reference->modes_transpose_mass;
  reference->damping = damping;
  reference->geometric_frame_weights.setZero();
  for (int i = 0; i < 4; ++i) {
    const Vector3 rho(local_nodes[i].x(), local_nodes[i].y(), 0.0);
    reference->geometric_frame_weights.block<3, 3>(0, 6 * i) = Matrix3::Identity();
    reference->geometric_frame_weights.block<3, 3>(3, 6 * i) = skew(rho);
  }
  reference->size = std::max((local_nodes[2] - local_nodes[0]).norm(), (local_nodes[3] - local_nodes[1]).norm());
  return reference;
}

/// Where one element sits in the reference state: its frame and the offsets of its node frames.
struct ElementPlacement {
  Matrix3 frame = Matrix3::Identity();     ///< A_0f in the reference state (columns e1, e2, e3 = normal)
  Vector3 origin = Vector3::Zero();        ///< r_f in the reference state (the nodes' mean), m
  std::array<Matrix3, 4> node_offset{Matrix3::Identity(), Matrix3::Identity(), Matrix3::Identity(), Matrix3::Identity()};
  ///< C_i = A_0f^T A_0i in the reference state

  /// Placement of an element whose node frames are all parallel to the inertial frame in the
  /// reference state (zero angles): C_i = frame^T.
  static ElementPlacement with_aligned_nodes(const Matrix3& frame, const Vector3& origin) {
    ElementPlacement placement;
    placement.frame = frame;
    placement.origin = origin;
    placement.node_offset.fill(frame.transpose());
    return placement;
  }
};

/// Counters of the element's frame solve (for benchmarks and diagnostics).
struct FrameSolveStatistics {
  int last_iterations = 0;
  long long total_iterations = 0;
  long long evaluations = 0;
  long long restarts = 0;  ///< solves that restarted from the geometric estimate (the warm start failed)
};

namespace detail {

template <typename S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <typename S> using Mat3 = Eigen::Matrix<S, 3, 3>;
template <typename S> using Vec24 = Eigen::Matrix<S, 24, 1>;
template <typename S> using Mat24 = Eigen::Matrix<S, 24, 24>;

/// a * b for a constant double matrix a and a matrix b of scalar S (an AD scalar needs the
/// coefficient-wise product: Eigen's blocked kernels do not mix scalar types).
template <typename S, int R, int K, int C>
Eigen::Matrix<S, R, C> times(const Eigen::Matrix<double, R, K>& a, const Eigen::Matrix<S, K, C>& b) {
  if constexpr (std::is_same_v<S, double>) return a * b;
  else return a.lazyProduct(b);
}

/// 3-1-2 angles of a rotation near the identity (the elastic rotation of a node relative to
/// its frame), without the checks of angles_312 so that it also runs on AD scalars.
template <typename S>
Vec3<S> small_rotation_angles(const Mat3<S>& a) {
  using std::atan2;
  using std::sqrt;
  return Vec3<S>(atan2(a(2, 1), sqrt(a(0, 1) * a(0, 1) + a(1, 1) * a(1, 1))), atan2(-a(2, 0), a(2, 2)),
                 atan2(-a(0, 1), a(1, 1)));
}

/// N(pi, v): the matrix whose column k is dG/dpi_k v, i.e. d(G(pi) v)/dpi at fixed v (G the
/// rate matrix of the 3-1-2 angles, which does not depend on pi_y); one evaluation of the
/// trigonometric functions.
template <typename S>
Mat3<S> rate_matrix_partials_times(const Vec3<S>& angles, const Vec3<S>& v) {
  using std::cos;
  using std::sin;
  const S cx = cos(angles.x()), sx = sin(angles.x());
  const S cz = cos(angles.z()), sz = sin(angles.z());
  Mat3<S> n;
  n << sz * sx * v.y(), S(0), -sz * v.x() - cz * cx * v.y(),
       -cz * sx * v.y(), S(0), cz * v.x() - sz * cx * v.y(),
       cx * v.y(), S(0), S(0);
  return n;
}

/// Local deformation d of the nodes relative to the frame (r_f, A_0f), and its partial
/// derivatives: dd_dx with respect to the frame increment x = (delta r_f [inertial
/// components], delta phi [frame components], A_0f <- A_0f A(delta phi)), and the blocks of
/// the block-diagonal dd/dq.
template <typename S>
struct LocalDeformation {
  Vec24<S> d;
  Eigen::Matrix<S, 24, 6> dd_dx;
  std::array<Mat3<S>, 4> dtheta_dpi;        ///< d theta_i / d pi_i = G(theta_i)^-1 A_0f^T G(pi_i)
  std::array<Mat3<S>, 4> node_rate_matrix;  ///< G(pi_i): omega_i = G(pi_i) pi_dot_i
};

template <typename S>
void local_deformation(const ElementReference& reference, const ElementPlacement& placement, const Vec24<S>& q,
                       const Vec3<S>& r_f, const Mat3<S>& A_0f, LocalDeformation<S>& out) {
  const Mat3<S> A_f0 = A_0f.transpose();
  out.dd_dx.setZero();
  for (int i = 0; i < 4; ++i) {
    const Vec3<S> r_i = q.template segment<3>(6 * i);
    const Vec3<S> pi_i = q.template segment<3>(6 * i + 3);
    const Vec3<S> rho_i(S(reference.local_nodes[i].x()), S(reference.local_nodes[i].y()), S(0));
    // (33.2) r_i = r_f + A_0f (rho_i + u_i)
    const Vec3<S> position = A_f0 * (r_i - r_f);
    const Vec3<S> u_i = position - rho_i;
    // (33.2) A_0i = A_0f A_fi(theta_i) C_i
    const Mat3<S> relative = A_f0 * rotation_312(pi_i) * placement.node_offset[i].transpose().template cast<S>();
    const Vec3<S> theta_i = small_rotation_angles(relative);
    out.d.template segment<3>(6 * i) = u_i;
    out.d.template segment<3>(6 * i + 3) = theta_i;
    const Mat3<S> g_theta_inverse = angular_velocity_matrix_fixed_inverse(theta_i);
    out.node_rate_matrix[i] = angular_velocity_matrix_fixed(pi_i);
    out.dtheta_dpi[i] = g_theta_inverse * A_f0 * out.node_rate_matrix[i];
    out.dd_dx.template block<3, 3>(6 * i, 0) = -A_f0;
    out.dd_dx.template block<3, 3>(6 * i, 3) = skew(position);
    out.dd_dx.template block<3, 3>(6 * i + 3, 3) = -g_theta_inverse;
  }
}

/// Outputs of one evaluation of a floating-frame element in scalar S, with the
/// intermediate quantities that the analytic tangents (frame_element_tangents) reuse.
template <typename S>
struct FrameElementState {
  Vec24<S> d;                          ///< local deformation
  Vec24<S> d_dot;                      ///< its rate
  Vec24<S> force;                      ///< k_k = elastic + damping + velocity-dependent inertia forces
  Vec3<S> omega_frame;                 ///< angular velocity of the frame, frame components, rad/s
  Vec3<S> velocity_frame;              ///< velocity of the frame origin, inertial components, m/s
  S elastic_energy = S(0);
  S kinetic_energy = S(0);
  LocalDeformation<S> local;           ///< d and its partial derivatives at the frame
  Eigen::Matrix<S, 6, 6> frame_jacobian;  ///< W dd_dx
  Eigen::Matrix<S, 6, 24> dx_dq;       ///< X = dx/dq = -(W dd_dx)^-1 W dd/dq
  Vec24<S> local_force;                ///< f = K d + C d_dot (local components)
  Vec24<S> velocity_local;             ///< w: nodal velocities in frame components
  Vec24<S> momentum;                   ///< M w
  Vec24<S> momentum_rate;              ///< M w_dot at q_ddot = 0
  std::array<Mat3<S>, 4> rate_matrix_dot;  ///< G_dot(pi_i, pi_dot_i)
  Vec3<S> frame_torque;                ///< dT/d(phi) = sum_i p_i x w_i
};

/// Forces, mass and energies of the element at (q, q_dot) with the frame (r_f, A_0f) that
/// satisfies W d = 0; explicit in (q, q_dot, r_f, A_0f), so that automatic differentiation
/// with a frame that carries its first derivatives gives exact tangents
/// (element-pitfalls.md item 4).
template <typename S>
void frame_element_state(const ElementReference& reference, const ElementPlacement& placement,
                         const Eigen::Matrix<double, 6, 24>& frame_weights, const Vec24<S>& q, const Vec24<S>& q_dot,
                         const Vec3<S>& r_f, const Mat3<S>& A_0f, FrameElementState<S>& out,
                         Matrix24* mass = nullptr) {
  LocalDeformation<S>& local = out.local;
  local_deformation(reference, placement, q, r_f, A_0f, local);
  const Mat3<S> A_f0 = A_0f.transpose();

  // Implicit function theorem: W d(q, x(q)) = 0 gives dx/dq = -(W dd_dx)^-1 W dd/dq.
  out.frame_jacobian = times(frame_weights, local.dd_dx);
  const Eigen::Matrix<S, 6, 6>& frame_jacobian = out.frame_jacobian;
  Eigen::Matrix<S, 6, 24> weighted_dd_dq;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Matrix<double, 6, 3> w_t = frame_weights.template block<6, 3>(0, 6 * i);
    const Eigen::Matrix<double, 6, 3> w_r = frame_weights.template block<6, 3>(0, 6 * i + 3);
    weighted_dd_dq.template block<6, 3>(0, 6 * i) = times(w_t, A_f0);
    weighted_dd_dq.template block<6, 3>(0, 6 * i + 3) = times(w_r, local.dtheta_dpi[i]);
  }
  out.dx_dq = -frame_jacobian.partialPivLu().solve(weighted_dd_dq);
  const Eigen::Matrix<S, 6, 24>& dx_dq = out.dx_dq;

  // Total derivative of the deformation D = dd/dq + dd_dx dx/dq, applied without forming it:
  // D v = blocks(v) + dd_dx (dx_dq v), D^T f = blocks^T f + dx_dq^T (dd_dx^T f).
  auto apply_D = [&](const Vec24<S>& v) {
    Vec24<S> out_v = local.dd_dx * (dx_dq * v);
    for (int i = 0; i < 4; ++i) {
      out_v.template segment<3>(6 * i) += A_f0 * v.template segment<3>(6 * i);
      out_v.template segment<3>(6 * i + 3) += local.dtheta_dpi[i] * v.template segment<3>(6 * i + 3);
    }
    return out_v;
  };
  auto apply_D_transpose = [&](const Vec24<S>& f) {
    Vec24<S> out_f = dx_dq.transpose() * (local.dd_dx.transpose() * f);
    for (int i = 0; i < 4; ++i) {
      out_f.template segment<3>(6 * i) += A_0f * f.template segment<3>(6 * i);
      out_f.template segment<3>(6 * i + 3) += local.dtheta_dpi[i].transpose() * f.template segment<3>(6 * i + 3);
    }
    return out_f;
  };
  out.d = local.d;
  out.d_dot = apply_D(q_dot);

  // Elastic and damping forces: (33.1) Omega^2 dq and (delta Omega + beta Omega^2) dq_dot
  // carried to the nodes by virtual work, k = D^T K d + D^T C d_dot (K = M H Omega^2 H^T M).
  const Vec24<S> elastic_local = times(reference.linear.stiffness, local.d);
  out.local_force = elastic_local + times(reference.damping_matrix, out.d_dot);
  out.force = apply_D_transpose(out.local_force);
  out.elastic_energy = S(0.5) * local.d.dot(elastic_local);

  // Inertia: T = 1/2 w^T M w with w the nodal velocities in frame components,
  // w_i = (A_0f^T r_dot_i, A_0f^T G(pi_i) pi_dot_i); k_inertia = d/dt(dT/dq_dot) - dT/dq at q_ddot = 0.
  out.omega_frame = dx_dq.template bottomRows<3>() * q_dot;
  out.velocity_frame = dx_dq.template topRows<3>() * q_dot;
  const Vec3<S>& omega_b = out.omega_frame;
  Vec24<S>& w = out.velocity_local;
  Vec24<S> w_dot;  // dw/dt at q_ddot = 0
  std::array<Mat3<S>, 4>& rate_matrix_dot = out.rate_matrix_dot;
  for (int i = 0; i < 4; ++i) {
    const Vec3<S> pi_i = q.template segment<3>(6 * i + 3);
    const Vec3<S> pi_dot_i = q_dot.template segment<3>(6 * i + 3);
    const Vec3<S> w_t = A_f0 * q_dot.template segment<3>(6 * i);
    const Vec3<S> w_r = A_f0 * (local.node_rate_matrix[i] * pi_dot_i);
    rate_matrix_dot[i] = angular_velocity_matrix_fixed_derivative(pi_i, pi_dot_i);
    w.template segment<3>(6 * i) = w_t;
    w.template segment<3>(6 * i + 3) = w_r;
    w_dot.template segment<3>(6 * i) = w_t.cross(omega_b);
    w_dot.template segment<3>(6 * i + 3) = w_r.cross(omega_b) + A_f0 * (rate_matrix_dot[i] * pi_dot_i);
  }
  out.momentum = times(reference.linear.mass, w);  // in frame components
  out.momentum_rate = times(reference.linear.mass, w_dot);
  const Vec24<S>& momentum = out.momentum;
  const Vec24<S>& momentum_rate = out.momentum_rate;
  out.kinetic_energy = S(0.5) * w.dot(momentum);
  Vec3<S>& frame_torque = out.frame_torque;  // sum_i (p_i x w_i): dT/d(phi)
  frame_torque.setZero();
  for (int i = 0; i < 4; ++i) {
    const Vec3<S> p_t = momentum.template segment<3>(6 * i), p_r = momentum.template segment<3>(6 * i + 3);
    const Vec3<S> w_t = w.template segment<3>(6 * i), w_r = w.template segment<3>(6 * i + 3);
    frame_torque += p_t.cross(w_t) + p_r.cross(w_r);
    // d/dt of the generalised momentum (A_0f p_t, G(pi_i)^T A_0f p_r)
    const Vec3<S> rate_t = A_0f * (omega_b.cross(p_t) + momentum_rate.template segment<3>(6 * i));
    const Vec3<S> inertial_p_r = A_0f * p_r;
    const Vec3<S> rate_r = rate_matrix_dot[i].transpose() * inertial_p_r +
                           local.node_rate_matrix[i].transpose() *
                               (A_0f * (omega_b.cross(p_r) + momentum_rate.template segment<3>(6 * i + 3)));
    // dT/dpi_i through G(pi_i): column k of d(G pi_dot)/dpi is Gdot(pi, e_k) pi_dot.
    const Vec3<S> pi_i = q.template segment<3>(6 * i + 3);
    const Vec3<S> pi_dot_i = q_dot.template segment<3>(6 * i + 3);
    const Vec3<S> dT_dpi = rate_matrix_partials_times(pi_i, pi_dot_i).transpose() * inertial_p_r;
    out.force.template segment<3>(6 * i) += rate_t;
    out.force.template segment<3>(6 * i + 3) += rate_r - dT_dpi;
  }
  // dT/dq through the frame: w_i depends on the frame rotation, dw_i/dphi = skew(w_i).
  out.force -= dx_dq.template bottomRows<3>().transpose() * frame_torque;

  if constexpr (std::is_same_v<S, double>) {
    if (mass == nullptr) return;
    // M_k = Gamma^T R M R^T Gamma: 3x3 blocks T_a^T M_ab T_b with T = A_0f^T or A_0f^T G(pi_i).
    std::array<Mat3<S>, 8> to_frame;
    for (int i = 0; i < 4; ++i) {
      to_frame[2 * i] = A_f0;
      to_frame[2 * i + 1] = A_f0 * local.node_rate_matrix[i];
    }
    for (int a = 0; a < 8; ++a)
      for (int b = 0; b < 8; ++b)
        mass->template block<3, 3>(3 * a, 3 * b) =
            to_frame[a].transpose() * reference.linear.mass.template block<3, 3>(3 * a, 3 * b) * to_frame[b];
  }
}

// ---- Analytic tangents (docs/theory/floating-frame.md, "Tangents") ------------------------
//
// The forces above are explicit in (q, q_dot, x, X) with x = (r_f, A_0f) and X = dx/dq; the
// tangents below differentiate them by hand in double precision. Every per-node object
// depends only on the node's six coordinates and the frame, so its derivatives are 3x3
// blocks; the frame's first derivative is X, its second enters through
// dX = -(W E)^-1 W (dE X + dB) (E = dd_dx, B = dd/dq), and D = B + E X is never formed.

/// dG/dpi_k (k = x, y, z) of the rate matrix G(pi) of the 3-1-2 angles (omega = G pi_dot);
/// G does not depend on pi_y.
inline std::array<Matrix3, 3> rate_matrix_partials(const Vector3& angles) {
  const double cx = std::cos(angles.x()), sx = std::sin(angles.x());
  const double cz = std::cos(angles.z()), sz = std::sin(angles.z());
  std::array<Matrix3, 3> d;
  d[0] << 0.0, sz * sx, 0.0,
          0.0, -cz * sx, 0.0,
          0.0, cx, 0.0;
  d[1].setZero();
  d[2] << -sz, -cz * cx, 0.0,
          cz, -sz * cx, 0.0,
          0.0, 0.0, 0.0;
  return d;
}

/// d^2 G / dpi_j dpi_k of the rate matrix (symmetric in j, k; zero where y is involved).
inline std::array<std::array<Matrix3, 3>, 3> rate_matrix_second_partials(const Vector3& angles) {
  const double cx = std::cos(angles.x()), sx = std::sin(angles.x());
  const double cz = std::cos(angles.z()), sz = std::sin(angles.z());
  std::array<std::array<Matrix3, 3>, 3> d;
  for (auto& row : d)
    for (auto& m : row) m.setZero();
  d[0][0] << 0.0, sz * cx, 0.0,
             0.0, -cz * cx, 0.0,
             0.0, -sx, 0.0;
  d[0][2] << 0.0, cz * sx, 0.0,
             0.0, sz * sx, 0.0,
             0.0, 0.0, 0.0;
  d[2][0] = d[0][2];
  d[2][2] << -cz, sz * cx, 0.0,
             -sz, -cz * cx, 0.0,
             0.0, 0.0, 0.0;
  return d;
}

/// The matrix whose column k is partials[k] v: d(G v)/dpi at fixed v.
inline Matrix3 partials_times(const std::array<Matrix3, 3>& partials, const Vector3& v) {
  Matrix3 m;
  for (int k = 0; k < 3; ++k) m.col(k) = partials[k] * v;
  return m;
}

/// The matrix whose column k is partials[k]^T n: d(G^T n)/dpi at fixed n.
inline Matrix3 transposed_partials_times(const std::array<Matrix3, 3>& partials, const Vector3& n) {
  Matrix3 m;
  for (int k = 0; k < 3; ++k) m.col(k) = partials[k].transpose() * n;
  return m;
}

/// dk/dq and dk/dq_dot of the forces of frame_element_state, exact, from its double-precision
/// state `s` at (q, q_dot) and the frame orientation A_0f. The same matrices as the forward
/// pass in dual numbers (floating_frame_tangents_by_dual_numbers) at about 1 % of its cost.
/// Derivation: docs/theory/floating-frame.md, "Tangents" (the equation tags T1-T9 below).
/// A template only so that it compiles in the translation units that evaluate elements.
template <typename = void>
void frame_element_tangents(const ElementReference& reference, const Eigen::Matrix<double, 6, 24>& W,
                            const Vector24& q, const Vector24& q_dot, const Matrix3& A_0f,
                            const FrameElementState<double>& s, Matrix24& force_q, Matrix24& force_qdot) {
  // Products whose inner dimension is 3 or 6 are written lazyProduct: Eigen would send them
  // to its blocked GEMM, whose packing costs more than the arithmetic at these sizes. The few
  // with inner dimension 12 to 18 and 24 x 24 results go to the GEMM: its register blocking
  // (independent accumulators) beats the lazy product's one dependent chain per coefficient.
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  const LocalDeformation<double>& local = s.local;
  const Matrix3& A = A_0f;
  const Matrix3 A_t = A.transpose();
  const Eigen::Matrix<double, 24, 6>& E = local.dd_dx;
  const Eigen::Matrix<double, 6, 24>& X = s.dx_dq;
  const Eigen::Matrix<double, 24, 6> X_t = X.transpose();
  const Matrix6 frame_jacobian_inverse = s.frame_jacobian.inverse();
  const Vector3& b_t = s.velocity_frame;  // v_x = X q_dot = (v_f, omega_f)
  const Vector3& omega = s.omega_frame;
  const Matrix3 skew_omega = skew(omega);

  // (T5) Weights of the geometric stiffness: the variation of D^T f - X_phi^T tau at fixed f
  // and tau is dB^T g + X^T dE^T g with g = f - W^T (W E)^-T (E^T f - (0, tau)).
  Vector6 frame_load = E.transpose() * s.local_force;
  frame_load.tail<3>() -= s.frame_torque;
  const Vector24 g = s.local_force - W.transpose() * (frame_jacobian_inverse.transpose() * frame_load);

  // Per-node partial derivatives at fixed q_dot, v_x and g (T3, T6):
  //   Z1 = d(d_dot)/dq with d_dot = B q_dot + E v_x,  Z2 = d(B^T g)/dq + X^T d(E^T g)/dq,
  // each as (block diagonal in the node) + (d/dx) X.
  std::array<Matrix6, 4> z1_node, z2_node;
  Eigen::Matrix<double, 24, 12> frame_partials = Eigen::Matrix<double, 24, 12>::Zero();  // (d(d_dot)/dx, E)
  Eigen::Matrix<double, 24, 15> left = Eigen::Matrix<double, 24, 15>::Zero();  // the factors of (T9)
  Eigen::Matrix<double, 6, 24> eg_node = Eigen::Matrix<double, 6, 24>::Zero();  // d(E^T g)/dq_i
  Matrix6 eg_frame = Matrix6::Zero();                                          // d(E^T g)/dx
  frame_partials.rightCols<6>() = E;

  // (T7) Inertia: partial derivatives of k_inertia (X_phi held fixed) with respect to pi_i, q_dot,
  // the frame rotation phi and the frame angular velocity omega_f, chained to q and q_dot at the
  // end (T8). w and w_dot are block-sparse in pi_i and q_dot (3x3 blocks on the node's rows),
  // dense in phi and omega. k_inertia = T1 p + T2 p_dot + (local terms) - X_phi^T tau with
  // block-diagonal T1, T2 and tau = S p + (p x w), so that its variation is
  //   U1 dw + U2 dw_dot + (local terms),  U1 = T1 M - X_phi^T (S M + P),  U2 = T2 M.
  std::array<Matrix3, 4> dw_pi, dw_dot_pi;      // rows r_i, columns pi_i
  std::array<Matrix3, 8> dw_qdot, dw_dot_qdot;  // rows and columns of the 3-block b of q_dot
  Eigen::Matrix<double, 24, 3> dw_phi, dw_dot_phi, dw_dot_omega;
  std::array<Matrix3, 4> local_pi, local_qdot;  // local terms in the columns pi_i, pi_dot_i (rows r_i)
  Eigen::Matrix<double, 24, 3> dk_phi, dk_omega;  // dk_inertia/dphi, dk_inertia/domega_f
  const Matrix24& M = reference.linear.mass;
  Matrix24 U1, U2;
  Eigen::Matrix<double, 3, 24> torque_rows, torque_local;  // S and P: tau = S p + P w
  std::array<Matrix3, 4> n_pi_rate;  // d(G(pi_i) pi_dot_i)/dpi_i

  for (int i = 0; i < 4; ++i) {
    const int t = 6 * i, r = 6 * i + 3;
    const Vector3 rho(reference.local_nodes[i].x(), reference.local_nodes[i].y(), 0.0);
    const Vector3 position = s.d.segment<3>(t) + rho;  // A_0f^T (r_i - r_f)
    const Vector3 theta = s.d.segment<3>(r);
    const Vector3 pi_i = q.segment<3>(r);
    const Vector3 r_dot = q_dot.segment<3>(t), pi_dot = q_dot.segment<3>(r);
    const Matrix3 g_theta_inverse = -E.block<3, 3>(r, 3);
    const Matrix3& g_pi = local.node_rate_matrix[i];
    const Matrix3& dtheta_dpi = local.dtheta_dpi[i];
    const std::array<Matrix3, 3> dg_theta = rate_matrix_partials(theta);
    const std::array<Matrix3, 3> dg_pi = rate_matrix_partials(pi_i);
    n_pi_rate[i] = rate_matrix_partials_times(pi_i, pi_dot);

    // (T3) d_dot_i = (A^T (r_dot_i - v_f) + position x omega_f, G(theta)^-1 (A^T G(pi) pi_dot - omega_f));
    // theta moves with dtheta/dpi_i = dtheta_dpi and dtheta/dphi = -G(theta)^-1, and
    // d(G^-1 c) = -G^-1 dG G^-1 c.
    const Vector3 theta_rate = s.d_dot.segment<3>(r);
    const Matrix3 n_theta_rate = partials_times(dg_theta, theta_rate);
    z1_node[i].setZero();
    z1_node[i].block<3, 3>(0, 0) = -skew_omega * A_t;
    z1_node[i].block<3, 3>(3, 3) = g_theta_inverse * (A_t * n_pi_rate[i] - n_theta_rate * dtheta_dpi);
    frame_partials.block<3, 3>(t, 0) = skew_omega * A_t;
    frame_partials.block<3, 3>(t, 3) = skew(Vector3(A_t * (r_dot - b_t))) - skew_omega * skew(position);
    frame_partials.block<3, 3>(r, 3) =
        g_theta_inverse * (n_theta_rate * g_theta_inverse + skew(Vector3(A_t * (g_pi * pi_dot))));

    // (T6) B_i^T g_i = (A g_t, G(pi)^T A m), E_i^T g_i = (-A g_t, g_t x position - m), m = G(theta)^-T g_r.
    const Vector3 g_t = g.segment<3>(t), g_r = g.segment<3>(r);
    const Vector3 m = g_theta_inverse.transpose() * g_r;
    const Matrix3 dm_dtheta = -g_theta_inverse.transpose() * transposed_partials_times(dg_theta, m);
    const Matrix3 skew_g_t = skew(g_t);
    const Matrix3 g_pi_t_A = g_pi.transpose() * A;
    z2_node[i].setZero();
    z2_node[i].block<3, 3>(3, 3) =
        transposed_partials_times(dg_pi, Vector3(A * m)) + g_pi_t_A * dm_dtheta * dtheta_dpi;
    left.block<3, 3>(t, 3) = -A * skew_g_t;  // d(B^T g)/dphi
    left.block<3, 3>(r, 3) = g_pi_t_A * (-skew(m) - dm_dtheta * g_theta_inverse);
    eg_node.block<3, 3>(3, t) = skew_g_t * A_t;
    eg_node.block<3, 3>(3, r) = -dm_dtheta * dtheta_dpi;
    eg_frame.block<3, 3>(0, 3) += A * skew_g_t;
    eg_frame.block<3, 3>(3, 0) -= skew_g_t * A_t;
    eg_frame.block<3, 3>(3, 3) += skew_g_t * skew(position) + dm_dtheta * g_theta_inverse;

    // (T7) w_i = (A^T r_dot_i, A^T G(pi_i) pi_dot_i); dw/dphi = skew(w) (A <- A (I + skew(dphi))).
    const Vector3 w_t = s.velocity_local.segment<3>(t), w_r = s.velocity_local.segment<3>(r);
    dw_qdot[2 * i] = A_t;
    dw_qdot[2 * i + 1] = A_t * g_pi;
    dw_pi[i] = A_t * n_pi_rate[i];
    dw_phi.middleRows<3>(t) = skew(w_t);
    dw_phi.middleRows<3>(r) = skew(w_r);
    // w_dot_i = (w_t x omega, w_r x omega + A^T h), h = G_dot(pi, pi_dot) pi_dot.
    const Matrix3& g_pi_dot = s.rate_matrix_dot[i];
    const Vector3 h = g_pi_dot * pi_dot;
    const std::array<std::array<Matrix3, 3>, 3> d2g = rate_matrix_second_partials(pi_i);
    std::array<Matrix3, 3> dg_dot;  // dG_dot/dpi_k = sum_j pi_dot_j d2G/dpi_j dpi_k
    Matrix3 dh_dpi;                 // column k: dG_dot/dpi_k pi_dot
    for (int k = 0; k < 3; ++k) {
      dg_dot[k] = pi_dot.x() * d2g[0][k] + pi_dot.y() * d2g[1][k] + pi_dot.z() * d2g[2][k];
      dh_dpi.col(k) = dg_dot[k] * pi_dot;
    }
    dw_dot_qdot[2 * i] = -skew_omega * A_t;
    dw_dot_qdot[2 * i + 1] = A_t * (g_pi_dot + n_pi_rate[i]) - skew_omega * dw_qdot[2 * i + 1];
    dw_dot_pi[i] = A_t * dh_dpi - skew_omega * dw_pi[i];
    dw_dot_phi.middleRows<3>(t) = -skew_omega * skew(w_t);
    dw_dot_phi.middleRows<3>(r) = -skew_omega * skew(w_r) + skew(Vector3(A_t * h));
    dw_dot_omega.middleRows<3>(t) = skew(w_t);
    dw_dot_omega.middleRows<3>(r) = skew(w_r);

    // k_t = A s_t with s = omega x p + p_dot; k_r = G^T A s_r + (G_dot - N(pi_dot))^T A p_r, the
    // last term -dT/dpi; tau = sum_b p_b x w_b.
    const Vector3 p_t = s.momentum.segment<3>(t), p_r = s.momentum.segment<3>(r);
    const Vector3 s_t = omega.cross(p_t) + s.momentum_rate.segment<3>(t);
    const Vector3 s_r = omega.cross(p_r) + s.momentum_rate.segment<3>(r);
    const Vector3 n = A * p_r;
    const Matrix3 rate_term = (g_pi_dot - n_pi_rate[i]).transpose() * A;
    U1.middleRows<3>(t).noalias() = (A * skew_omega) * M.middleRows<3>(t);
    U1.middleRows<3>(r).noalias() = (g_pi_t_A * skew_omega + rate_term) * M.middleRows<3>(r);
    U2.middleRows<3>(t).noalias() = A * M.middleRows<3>(t);
    U2.middleRows<3>(r).noalias() = g_pi_t_A * M.middleRows<3>(r);
    torque_rows.middleCols<3>(t) = -skew(w_t);
    torque_rows.middleCols<3>(r) = -skew(w_r);
    torque_local.middleCols<3>(t) = skew(p_t);
    torque_local.middleCols<3>(r) = skew(p_r);
    dk_phi.middleRows<3>(t) = -A * skew(s_t);
    dk_phi.middleRows<3>(r) = -g_pi_t_A * skew(s_r) - rate_term * skew(p_r);
    dk_omega.middleRows<3>(t) = -A * skew(p_t);
    dk_omega.middleRows<3>(r) = -g_pi_t_A * skew(p_r);
    // pi_i through G^T, G_dot^T and N(pi_dot)^T at fixed n = A p_r and A s_r; pi_dot_i through
    // G_dot^T and N(pi_dot)^T.
    Matrix3 second;
    for (int k = 0; k < 3; ++k) {
      second.col(k) = dg_dot[k].transpose() * n;
      for (int l = 0; l < 3; ++l) second(l, k) -= n.dot(d2g[l][k] * pi_dot);
    }
    const Matrix3 t_pi_n = transposed_partials_times(dg_pi, n);
    local_pi[i] = transposed_partials_times(dg_pi, Vector3(A * s_r)) + second;
    local_qdot[i] = t_pi_n - t_pi_n.transpose();
  }

  // (T4) Xi = d(v_x)/dq = -(W E)^-1 W Z1, the frame's own velocity varied; d(D q_dot)/dq = Z1 + E Xi.
  Eigen::Matrix<double, 6, 24> w_z1 = (W * frame_partials.leftCols<6>()).lazyProduct(X);
  for (int i = 0; i < 4; ++i) w_z1.middleCols<6>(6 * i).noalias() += W.middleCols<6>(6 * i) * z1_node[i];
  const Eigen::Matrix<double, 6, 24> xi = -frame_jacobian_inverse * w_z1;

  // (T2) K = M H Omega^2 H^T M and C = M H diag(c) H^T M: with Y = H^T M D (the modal
  // projection of D) and Y_rate = H^T M d(D q_dot)/dq,
  //   d(D^T f)/dq at fixed D = Y^T (Omega^2 Y + c Y_rate),   dk/dq_dot (elastic) = Y^T c Y.
  const Eigen::Matrix<double, 18, 24>& modes_t_mass = reference.modes_transpose_mass;
  const Eigen::Matrix<double, 18, 12> modal_frame = modes_t_mass * frame_partials;
  Eigen::Matrix<double, 12, 24> frame_rates;
  frame_rates << X, xi;
  Eigen::Matrix<double, 18, 24> y_rate;
  y_rate.noalias() = modal_frame * frame_rates;  // GEMM
  Eigen::Matrix<double, 18, 24> y = modal_frame.rightCols<6>().lazyProduct(X);
  for (int i = 0; i < 4; ++i) {
    y_rate.middleCols<6>(6 * i).noalias() += modes_t_mass.middleCols<6>(6 * i) * z1_node[i];
    y.middleCols<3>(6 * i).noalias() += modes_t_mass.middleCols<3>(6 * i) * A_t;
    y.middleCols<3>(6 * i + 3).noalias() += modes_t_mass.middleCols<3>(6 * i + 3) * local.dtheta_dpi[i];
  }
  const Eigen::Matrix<double, 18, 1>& omega_squared = reference.modes.omega_squared;
  const Eigen::Matrix<double, 18, 1> modal_damping =
      reference.damping.delta * reference.omega + reference.damping.beta * omega_squared;
  const Eigen::Matrix<double, 18, 24> modal_forces =
      omega_squared.asDiagonal() * y + modal_damping.asDiagonal() * y_rate;
  force_q.noalias() = y.transpose() * modal_forces;  // GEMM
  // Y^T c Y is symmetric: its lower triangle by dot products of Y's columns, mirrored (half
  // the arithmetic of the full product).
  const Eigen::Matrix<double, 18, 24> damped = modal_damping.asDiagonal() * y;
  for (int j = 0; j < 24; ++j)
    for (int i = j; i < 24; ++i) force_qdot(i, j) = force_qdot(j, i) = y.col(i).dot(damped.col(j));

  // (T7) Inertia, continued.
  const Eigen::Matrix<double, 3, 24> x_phi = X.bottomRows<3>();
  torque_local.noalias() += torque_rows * M;
  U1.noalias() -= x_phi.transpose().lazyProduct(torque_local);
  dk_phi.noalias() += U1 * dw_phi + U2 * dw_dot_phi;
  dk_omega.noalias() += U2 * dw_dot_omega;
  for (int i = 0; i < 4; ++i) {
    const int r = 6 * i + 3;
    force_q.middleCols<3>(r).noalias() += U1.middleCols<3>(r) * dw_pi[i] + U2.middleCols<3>(r) * dw_dot_pi[i];
    force_q.block<3, 3>(r, r) += local_pi[i];
    force_qdot.block<3, 3>(r, r) += local_qdot[i];
  }
  for (int b = 0; b < 8; ++b)
    force_qdot.middleCols<3>(3 * b).noalias() +=
        U1.middleCols<3>(3 * b) * dw_qdot[b] + U2.middleCols<3>(3 * b) * dw_dot_qdot[b];

  // (T8, T9) Chain rule and assembly: phi = X_phi q, omega_f = X_phi q_dot (d omega_f/dq =
  // Xi_phi), and the geometric stiffness Z2 = blocks + d(B^T g)/dx X + X^T d(E^T g)/dq.
  left.middleCols<3>(3) += dk_phi;
  left.middleCols<3>(6) = dk_omega;
  left.rightCols<6>() = X_t;
  Eigen::Matrix<double, 15, 24> right;
  right << X, xi.bottomRows<3>(), eg_node + eg_frame.lazyProduct(X);
  force_q.noalias() += left * right;  // GEMM
  force_qdot.noalias() += dk_omega.lazyProduct(x_phi);
  for (int i = 0; i < 4; ++i) force_q.block<6, 6>(6 * i, 6 * i) += z2_node[i];
}

} // namespace detail

/// Immutable data of one floating-frame element (either policy).
struct FloatingFrameModel {
  std::shared_ptr<const ElementReference> reference;  ///< shared by all elements of the same shape
  ElementPlacement placement;
  double tolerance = 1e-10;  ///< the manual's "error tolerance" of the frame solve (33.2)
  int max_iterations = 30;
};

/// An element formulation that the structures (the shell of shell/structure.hpp, the tire of
/// tire/tire_model.hpp) can place: its Model is made from a FloatingFrameModel, the linear
/// kernel's reference of the element's shape (shared by every element of that shape) and the
/// element's placement. CraigBamptonTrapezoid and CorotationalTrapezoid use it as it is; a new
/// element family takes what it needs from it in its Model's constructor.
template <typename E>
concept PlaceableElement = ElementFormulation<E> && std::constructible_from<typename E::Model, const FloatingFrameModel&>;

/// State and results of one floating-frame element (either policy).
struct FloatingFrameData {
  /// Starts the frame at its reference placement; zero results.
  explicit FloatingFrameData(const FloatingFrameModel& model)
      : frame_origin(model.placement.origin), frame_orientation(model.placement.frame), mass(Matrix24::Zero()),
        force(Vector24::Zero()), force_q(Matrix24::Zero()), force_qdot(Matrix24::Zero()),
        dq(Eigen::Matrix<double, 18, 1>::Zero()), dq_dot(Eigen::Matrix<double, 18, 1>::Zero()),
        omega_frame(Vector3::Zero()) {}

  Vector3 frame_origin;                ///< r_f of the last solve (warm start), m
  Matrix3 frame_orientation;           ///< A_0f of the last solve (warm start)
  Matrix24 mass;                       ///< M_k, kg / kg m / kg m^2
  Vector24 force;                      ///< k_k(q, q_dot), N / N m
  Matrix24 force_q;                    ///< dk_k/dq
  Matrix24 force_qdot;                 ///< dk_k/dq_dot
  Eigen::Matrix<double, 18, 1> dq;     ///< modal coordinates H^T M d
  Eigen::Matrix<double, 18, 1> dq_dot; ///< their rates
  Vector3 omega_frame;                 ///< frame angular velocity, frame components, rad/s
  double elastic_energy = 0.0;         ///< J
  double kinetic_energy = 0.0;         ///< J
  FrameSolveStatistics statistics;
};

namespace detail {

/// A geometric estimate of the frame at the coordinates q: the rotation that best carries
/// the reference nodes (frame components, in the element plane) onto the nodes' current
/// positions about their centroids (Kabsch: the SVD of the 3 x 3 covariance, its sign fixed so
/// that it is a rotation), and the origin that puts the reference centroid on the current
/// one. Independent of any earlier solve: the frame Newton restarts from it when its warm start
/// is too far from the solution to converge (after a rolling test has turned the wheel by
/// radians, say).
template <typename = void>  // compiled only where it is used (docs/architecture.md)
void geometric_frame_estimate(const ElementReference& reference, const Vector24& q, Vector3& origin,
                              Matrix3& orientation) {
  std::array<Vector3, 4> local, current;
  Vector3 local_centroid = Vector3::Zero(), centroid = Vector3::Zero();
  for (int i = 0; i < 4; ++i) {
    local[i] = Vector3(reference.local_nodes[i].x(), reference.local_nodes[i].y(), 0.0);
    current[i] = q.segment<3>(6 * i);
    local_centroid += 0.25 * local[i];
    centroid += 0.25 * current[i];
  }
  Matrix3 covariance = Matrix3::Zero();
  for (int i = 0; i < 4; ++i) covariance += (current[i] - centroid) * (local[i] - local_centroid).transpose();
  const Eigen::JacobiSVD<Matrix3> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 sign = Matrix3::Identity();
  sign(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
  orientation = svd.matrixU() * sign * svd.matrixV().transpose();
  origin = centroid - orientation * local_centroid;
}

/// Newton for the frame: W d(q, r_f, A_0f) = 0, warm-started from data; the increment of the
/// origin is measured against tolerance x element size, that of the rotation against tolerance.
/// When the warm start does not converge (or meets a singular Newton matrix), Newton starts
/// once more from geometric_frame_estimate (counted in data.statistics.restarts).
/// Leaves the converged frame in data.frame_origin and data.frame_orientation.
/// \throws NumericalError when neither start converges
template <typename = void>  // compiled only where it is used (docs/architecture.md)
void solve_frame(const ElementReference& reference, const ElementPlacement& placement,
                 const Eigen::Matrix<double, 6, 24>& frame_weights, const Vector24& q, double tolerance,
                 int max_iterations, FloatingFrameData& data) {
  // d and dd_dx as in local_deformation, with the node rotations A_0i C_i^T computed once:
  // they do not change while the frame iterates.
  std::array<Matrix3, 4> node_rotation;
  for (int i = 0; i < 4; ++i)
    node_rotation[i] = rotation_312(Vector3(q.segment<3>(6 * i + 3))) * placement.node_offset[i].transpose();
  Vector24 d;
  Eigen::Matrix<double, 24, 6> dd_dx = Eigen::Matrix<double, 24, 6>::Zero();
  // Newton from the frame in data: its iterations on convergence, 0 when it does not converge.
  const auto newton = [&]() -> int {
    for (int iteration = 1; iteration <= max_iterations; ++iteration) {
      const Matrix3 A_f0 = data.frame_orientation.transpose();
      for (int i = 0; i < 4; ++i) {
        const Vector3 position = A_f0 * (Vector3(q.segment<3>(6 * i)) - data.frame_origin);
        const Vector3 theta = small_rotation_angles(Matrix3(A_f0 * node_rotation[i]));
        d.segment<3>(6 * i) = position - Vector3(reference.local_nodes[i].x(), reference.local_nodes[i].y(), 0.0);
        d.segment<3>(6 * i + 3) = theta;
        dd_dx.block<3, 3>(6 * i, 0) = -A_f0;
        dd_dx.block<3, 3>(6 * i, 3) = skew(position);
        dd_dx.block<3, 3>(6 * i + 3, 3) = -angular_velocity_matrix_fixed_inverse(theta);
      }
      const Eigen::Matrix<double, 6, 6> jacobian = frame_weights * dd_dx;
      const Eigen::Matrix<double, 6, 1> step = -jacobian.partialPivLu().solve(frame_weights * d);
      if (!step.allFinite()) return 0;  // singular Newton matrix
      data.frame_origin += step.head<3>();
      data.frame_orientation = data.frame_orientation * rotation_312(Vector3(step.tail<3>()));
      if (step.head<3>().norm() <= tolerance * reference.size && step.tail<3>().norm() <= tolerance) return iteration;
    }
    return 0;
  };
  int iterations = newton();
  if (iterations == 0) {
    ++data.statistics.restarts;
    geometric_frame_estimate(reference, q, data.frame_origin, data.frame_orientation);
    iterations = newton();
  }
  if (iterations == 0)
    throw NumericalError("floating-frame element: the frame solve (33.2) did not converge in " +
                         std::to_string(max_iterations) + " Newton iterations to the error tolerance " +
                         std::to_string(tolerance) + ", neither from the last frame nor from the nodes' geometry " +
                         "(element distorted beyond use?)");
  data.statistics.last_iterations = iterations;
  data.statistics.total_iterations += iterations;
  ++data.statistics.evaluations;
}

/// One evaluation of a floating-frame element with frame conditions W d = 0: the frame
/// solve, forces, mass and, when `tangents`, the analytic tangents (frame_element_tangents).
/// A template only so that it compiles in the translation units that evaluate elements, not
/// in every one that includes an element header.
template <typename = void>
void evaluate_floating_frame(const ElementReference& reference, const ElementPlacement& placement,
                             const Eigen::Matrix<double, 6, 24>& frame_weights, double tolerance, int max_iterations,
                             FloatingFrameData& data, const Vector24& q, const Vector24& q_dot, bool tangents) {
  solve_frame(reference, placement, frame_weights, q, tolerance, max_iterations, data);
  FrameElementState<double> state;
  frame_element_state<double>(reference, placement, frame_weights, q, q_dot, data.frame_origin,
                              data.frame_orientation, state, &data.mass);
  data.force = state.force;
  data.dq = reference.modes_transpose_mass * state.d;
  data.dq_dot = reference.modes_transpose_mass * state.d_dot;
  data.omega_frame = state.omega_frame;
  data.elastic_energy = state.elastic_energy;
  data.kinetic_energy = state.kinetic_energy;
  if (tangents)
    frame_element_tangents(reference, frame_weights, q, q_dot, data.frame_orientation, state, data.force_q,
                           data.force_qdot);
}

/// The tangents dk/dq and dk/dq_dot by one forward pass in dual numbers (AD = Dual<48>: the 24
/// q and the 24 q_dot), the reference against which the analytic tangents are tested; about
/// a millisecond per element, and a minute of compilation for the translation unit that
/// instantiates it. The frame (frame_origin, frame_orientation) must be the converged one
/// for q (as left in FloatingFrameData by an evaluation); it gets its exact first
/// derivatives from one Newton step taken in dual numbers from there: the value does not
/// move (the residual is zero) and the derivative is -(W dd_dx)^-1 W dd/dq, the implicit
/// function theorem (never through the iterations, element-pitfalls.md 4).
template <typename AD = Dual<48>>
void floating_frame_tangents_by_dual_numbers(const ElementReference& reference, const ElementPlacement& placement,
                                             const Eigen::Matrix<double, 6, 24>& frame_weights, const Vector24& q,
                                             const Vector24& q_dot, const Vector3& frame_origin,
                                             const Matrix3& frame_orientation, Matrix24& force_q,
                                             Matrix24& force_qdot) {
  static_assert(std::is_same_v<AD, Dual<48>>, "tangents differentiate in the 24 q and the 24 q_dot");
  LocalDeformation<double> at_frame;
  local_deformation(reference, placement, q, frame_origin, frame_orientation, at_frame);
  const Eigen::Matrix<double, 6, 6> jacobian_inverse = (frame_weights * at_frame.dd_dx).inverse();
  Vec24<AD> q_ad, q_dot_ad;
  for (int k = 0; k < 24; ++k) {
    q_ad[k] = AD::variable(q[k], k);
    q_dot_ad[k] = AD::variable(q_dot[k], 24 + k);
  }
  const Vec3<AD> origin = frame_origin.cast<AD>();
  const Mat3<AD> orientation = frame_orientation.cast<AD>();
  LocalDeformation<AD> local;
  local_deformation(reference, placement, q_ad, origin, orientation, local);
  const Eigen::Matrix<AD, 6, 1> weighted = times(frame_weights, local.d);
  const Eigen::Matrix<AD, 6, 1> step = -times(jacobian_inverse, weighted);
  const Vec3<AD> origin_ad = origin + step.template head<3>();
  const Mat3<AD> orientation_ad = orientation * rotation_312(Vec3<AD>(step.template tail<3>()));
  FrameElementState<AD> state_ad;
  frame_element_state<AD>(reference, placement, frame_weights, q_ad, q_dot_ad, origin_ad, orientation_ad, state_ad);
  for (int row = 0; row < 24; ++row)
    for (int k = 0; k < 24; ++k) {
      force_q(row, k) = state_ad.force[row].derivative[k];
      force_qdot(row, k) = state_ad.force[row].derivative[24 + k];
    }
}

} // namespace detail

} // namespace fetire::element

/// The element's templates that fetire's own programs compile once, in the instances library,
/// instead of in every translation unit that evaluates an element: its reference (the linear
/// shell, its modes, the Craig-Bampton reduction; instances/element_reference.cpp) and its
/// evaluation (frame, state, tangents; instances/element.cpp), two units that compile in
/// parallel. `FETIRE_ELEMENT_INSTANCES(extern)` declares both halves; each unit defines its
/// half with `FETIRE_ELEMENT_..._INSTANCES()`. FETIRE_EXTERN_TEMPLATES is set by fetire's own
/// build only; a program that embeds fetire header-only instantiates them where it uses them
/// (docs/architecture.md, "Build time").
#define FETIRE_ELEMENT_REFERENCE_INSTANCES(kind)                                                                      \
  namespace fetire::element {                                                                                         \
  kind template LinearShellMatrices linear_shell_matrices<>(const std::array<Vector2, 4>&, const material::Laminate&, \
                                                            const DrillingParameters&);                               \
  kind template ElementModes element_modes<>(const LinearShellMatrices&);                                             \
  kind template std::shared_ptr<const ElementReference> make_element_reference<>(                                     \
      const std::array<Vector2, 4>&, const material::Laminate&, const DrillingParameters&, const ElementDamping&);    \
  }
#define FETIRE_ELEMENT_EVALUATION_INSTANCES(kind)                                                                    \
  namespace fetire::element::detail {                                                                                \
  kind template void geometric_frame_estimate<>(const ElementReference&, const Vector24&, Vector3&, Matrix3&);       \
  kind template void solve_frame<>(const ElementReference&, const ElementPlacement&,                                 \
                                   const Eigen::Matrix<double, 6, 24>&, const Vector24&, double, int,                \
                                   FloatingFrameData&);                                                              \
  kind template void frame_element_state<double>(const ElementReference&, const ElementPlacement&,                   \
                                                 const Eigen::Matrix<double, 6, 24>&, const Vector24&,               \
                                                 const Vector24&, const Vector3&, const Matrix3&,                    \
                                                 FrameElementState<double>&, Matrix24*);                             \
  kind template void frame_element_tangents<>(const ElementReference&, const Eigen::Matrix<double, 6, 24>&,          \
                                              const Vector24&, const Vector24&, const Matrix3&,                      \
                                              const FrameElementState<double>&, Matrix24&, Matrix24&);               \
  kind template void evaluate_floating_frame<>(const ElementReference&, const ElementPlacement&,                     \
                                               const Eigen::Matrix<double, 6, 24>&, double, int,                     \
                                               FloatingFrameData&, const Vector24&, const Vector24&, bool);          \
  }
#define FETIRE_ELEMENT_INSTANCES(kind)   \
  FETIRE_ELEMENT_REFERENCE_INSTANCES(kind) \
  FETIRE_ELEMENT_EVALUATION_INSTANCES(kind)
/// The tangents by dual numbers, the reference of the tests (a minute of compilation alone).
#define FETIRE_ELEMENT_DUAL_TANGENT_INSTANCES(kind)                                                                 \
  kind template void fetire::element::detail::floating_frame_tangents_by_dual_numbers<fetire::Dual<48>>(           \
      const fetire::element::ElementReference&, const fetire::element::ElementPlacement&,                           \
      const Eigen::Matrix<double, 6, 24>&, const fetire::element::Vector24&, const fetire::element::Vector24&,      \
      const fetire::Vector3&, const fetire::Matrix3&, fetire::element::Matrix24&, fetire::element::Matrix24&);

#ifdef FETIRE_EXTERN_TEMPLATES
FETIRE_ELEMENT_INSTANCES(extern)
FETIRE_ELEMENT_DUAL_TANGENT_INSTANCES(extern)
#endif
