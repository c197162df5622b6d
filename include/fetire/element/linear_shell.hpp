#pragma once
/// \file
/// The linear kernel of fetire's flat 4-node shell element, 6 DOF per node: the stiffness and
/// consistent mass matrices in the element's local frame, and the free-free modal
/// decomposition (6 rigid-body and 18 elastic modes) on which the Craig-Bampton
/// floating-frame element of the specification (33.2.1, (33.1)-(33.3)) is built.
///
/// Formulation (derivation and sources: docs/theory/element.md, "Linear kernel"):
/// - membrane: bilinear Q4 with Wilson's incompatible modes and Taylor's correction (QM6),
///   the incompatible modes condensed out of the full membrane + coupling + bending system;
/// - plate bending: DKQ (Batoz & Ben Tahar 1982), thin plate; the laminate's transverse-shear
///   stiffness is not used;
/// - membrane-bending coupling through [[A, B], [B, D]], 2x2 Gauss;
/// - drilling rotation: a one-point Hughes-Brezzi penalty on theta_z - omega plus a spring on
///   the relative drilling rotations tuned to the "drilling DOF fictitious frequency" (33.3.4);
/// - consistent mass of bilinear u, v, w, theta_x, theta_y with the laminate's mass moments,
///   plus a fictitious drilling inertia that leaves the rigid-body inertia exact.
///
/// DOF order: node k (0..3) owns entries 6k..6k+5 = (u_x, u_y, u_z, theta_x, theta_y,
/// theta_z) in the local frame (z the normal), theta small rotation-vector components
/// (right-hand rule): for the plate theta_x = dw/dy, theta_y = -dw/dx.

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/material/laminate.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

namespace fetire::element {

/// Drilling DOF parameters (33.3.4): the manual's "drilling DOF stiffness factor" and
/// "drilling DOF fictitious frequency".
struct DrillingParameters {
  /// Penalty factor [-], > 0: gamma = stiffness_factor * A(2,2) [N/m] weighs (theta_z - omega)^2.
  double stiffness_factor = 0.01;
  /// Frequency [Hz], > 0, of the three relative drilling modes (theta_z,i - mean theta_z).
  double fictitious_frequency = 1000.0;
};

/// A 24x24 element matrix in the DOF order of the file comment.
using Matrix24 = Eigen::Matrix<double, 24, 24>;

namespace detail {
/// A node position that no quadrilateral check accepts.
inline Vector2 unset_node() { return Vector2::Constant(std::numeric_limits<double>::quiet_NaN()); }
} // namespace detail

/// Stiffness and mass of one element in its local frame.
struct LinearShellMatrices {
  /// K [N/m, N/rad, N m/rad by DOF pair], symmetric positive semi-definite, exactly the six
  /// rigid-body motions in its null space.
  Matrix24 stiffness;
  /// M [kg, kg m, kg m^2 by DOF pair], symmetric positive definite.
  Matrix24 mass;
  /// The node coordinates (x, y) the matrices were built on [m]. element_modes() needs them
  /// to build the rigid-body modes analytically; filled by linear_shell_matrices(), NaN
  /// (refused by element_modes()) when the struct is built otherwise.
  std::array<Vector2, 4> local_nodes{detail::unset_node(), detail::unset_node(),
                                     detail::unset_node(), detail::unset_node()};
};

/// Free-free modal decomposition of the element: 6 rigid-body modes and 18 elastic modes.
struct ElementModes {
  /// Elastic modes, mass-normalised: H^T M H = I, H^T K H = diag(omega_squared). The modal
  /// coordinates dq are in sqrt(kg) m, so H is in 1/sqrt(kg) on translations and
  /// 1/(sqrt(kg) m) on rotations.
  Eigen::Matrix<double, 24, 18> H;
  /// Squared natural frequencies Omega^2 of the elastic modes [rad^2/s^2], ascending, > 0.
  Eigen::Matrix<double, 18, 1> omega_squared;
  /// Rigid-body modes, M-orthonormal (rigid^T M rigid = I) and M-orthogonal to H. Columns
  /// 0-2 are the translations along x, y, z; columns 3-5 the rotations about x, y, z through
  /// the centroid, Gram-Schmidt-corrected in the M inner product (so they may pick up
  /// translations when the mass centre is off the reference surface).
  Eigen::Matrix<double, 24, 6> rigid;
};

namespace detail {

using Vector24 = Eigen::Matrix<double, 24, 1>;

/// Index of DOF `component` (0..5 = u_x, u_y, u_z, theta_x, theta_y, theta_z) of `node`.
constexpr int shell_dof(int node, int component) { return 6 * node + component; }

/// Natural coordinates of the corner nodes, counter-clockwise from (-1, -1).
inline constexpr std::array<double, 4> corner_xi{-1.0, 1.0, 1.0, -1.0};
inline constexpr std::array<double, 4> corner_eta{-1.0, -1.0, 1.0, 1.0};

/// 2x2 Gauss abscissa 1/sqrt(3); the weights are 1.
inline constexpr double gauss_2 = 0.57735026918962576450914878050195746;

/// Bilinear shape functions N_k(xi, eta) = (1 + xi xi_k)(1 + eta eta_k)/4.
inline Eigen::Vector4d bilinear_shape(double xi, double eta) {
  Eigen::Vector4d n;
  for (int k = 0; k < 4; ++k) n(k) = 0.25 * (1.0 + xi * corner_xi[k]) * (1.0 + eta * corner_eta[k]);
  return n;
}

/// Derivatives of the bilinear shape functions: row 0 d/dxi, row 1 d/deta.
inline Eigen::Matrix<double, 2, 4> bilinear_shape_derivatives(double xi, double eta) {
  Eigen::Matrix<double, 2, 4> d;
  for (int k = 0; k < 4; ++k) {
    d(0, k) = 0.25 * corner_xi[k] * (1.0 + eta * corner_eta[k]);
    d(1, k) = 0.25 * corner_eta[k] * (1.0 + xi * corner_xi[k]);
  }
  return d;
}

/// Derivatives (row 0 d/dxi, row 1 d/deta) of the 8-node serendipity functions: corners
/// 0-3, then the midside nodes 4 + e of the edges e = (e, e+1 mod 4).
inline Eigen::Matrix<double, 2, 8> serendipity_shape_derivatives(double xi, double eta) {
  Eigen::Matrix<double, 2, 8> d;
  for (int k = 0; k < 4; ++k) {
    const double a = corner_xi[k], b = corner_eta[k];
    d(0, k) = 0.25 * a * (1.0 + eta * b) * (2.0 * xi * a + eta * b);
    d(1, k) = 0.25 * b * (1.0 + xi * a) * (xi * a + 2.0 * eta * b);
  }
  // midsides: 4 at eta = -1, 5 at xi = +1, 6 at eta = +1, 7 at xi = -1
  for (int e = 0; e < 4; ++e) {
    const double a = 0.5 * (corner_xi[e] + corner_xi[(e + 1) % 4]);
    const double b = 0.5 * (corner_eta[e] + corner_eta[(e + 1) % 4]);
    if (a == 0.0) { // N = (1 - xi^2)(1 + eta b)/2
      d(0, 4 + e) = -xi * (1.0 + eta * b);
      d(1, 4 + e) = 0.5 * (1.0 - xi * xi) * b;
    } else { // N = (1 + xi a)(1 - eta^2)/2
      d(0, 4 + e) = 0.5 * a * (1.0 - eta * eta);
      d(1, 4 + e) = -eta * (1.0 + xi * a);
    }
  }
  return d;
}

/// Inverse and determinant of the Jacobian J = [[x_xi, y_xi], [x_eta, y_eta]] of the
/// bilinear map: [d/dx; d/dy] = J^-1 [d/dxi; d/deta], dA = det dxi deta.
struct QuadJacobian {
  Matrix2 inverse;
  double det;
};

inline QuadJacobian quad_jacobian(const std::array<Vector2, 4>& nodes, double xi, double eta) {
  const Eigen::Matrix<double, 2, 4> d = bilinear_shape_derivatives(xi, eta);
  Matrix2 j = Matrix2::Zero();
  for (int k = 0; k < 4; ++k) j += d.col(k) * nodes[k].transpose();
  return {j.inverse(), j.determinant()};
}

/// "(x0, y0), (x1, y1), (x2, y2), (x3, y3)" for error messages.
inline std::string format_nodes(const std::array<Vector2, 4>& nodes) {
  std::ostringstream out;
  out.precision(10);
  for (int k = 0; k < 4; ++k)
    out << (k ? ", " : "") << "(" << nodes[k].x() << ", " << nodes[k].y() << ")";
  return out.str();
}

/// Throws ArgumentError, naming the coordinates, unless the nodes form a convex,
/// counter-clockwise, non-degenerate quadrilateral: every turn k-1 -> k -> k+1 to the left
/// with |sin(interior angle)| above 1e-8 (so no two nodes coincide and no three adjacent
/// ones are collinear).
inline void require_convex_quadrilateral(const std::array<Vector2, 4>& nodes,
                                         const std::string& name) {
  const std::string expected =
      "a convex, counter-clockwise, non-degenerate quadrilateral (every turn to the left, "
      "no interior angle near 0 or 180 degrees)";
  for (const Vector2& p : nodes)
    require_argument(p.allFinite(), name, format_nodes(nodes), "finite coordinates [m]");
  for (int k = 0; k < 4; ++k) {
    const Vector2 in = nodes[k] - nodes[(k + 3) % 4];
    const Vector2 out = nodes[(k + 1) % 4] - nodes[k];
    const double turn = in.x() * out.y() - in.y() * out.x();
    require_argument(turn > 1e-8 * in.norm() * out.norm(), name, format_nodes(nodes),
                     expected + "; fails at node " + std::to_string(k));
  }
}

// A template so that it is compiled where the linear shell is (an LLT of 6 x 6), not in every
// unit that includes this header.
template <typename = void>
void require_section(const material::Laminate& s, const std::string& function) {
  Eigen::Matrix<double, 6, 6> abd;
  abd << s.A, s.B, s.B.transpose(), s.D;
  require_argument(abd.allFinite(), function + ": section A, B, D", "non-finite entries",
                   "finite stiffness matrices");
  require_argument((abd - abd.transpose()).norm() <= 1e-10 * abd.norm(),
                   function + ": section [[A, B], [B, D]]", "unsymmetric",
                   "symmetric A, B, D");
  require_argument(Eigen::LLT<MatrixX>(MatrixX(abd)).info() == Eigen::Success,
                   function + ": section [[A, B], [B, D]]", "not positive definite",
                   "a positive definite membrane-bending stiffness");
  require_argument(std::isfinite(s.mass_per_area) && s.mass_per_area > 0.0,
                   function + ": section mass_per_area [kg/m^2]", s.mass_per_area, "> 0");
  require_argument(std::isfinite(s.rotary_inertia_per_area) && s.rotary_inertia_per_area > 0.0,
                   function + ": section rotary_inertia_per_area [kg]",
                   s.rotary_inertia_per_area, "> 0");
  const double m0 = s.mass_per_area, m1 = s.first_mass_moment_per_area,
               m2 = s.rotary_inertia_per_area;
  require_argument(std::isfinite(m1) && m0 * m2 - m1 * m1 > 1e-12 * m0 * m2,
                   function + ": section first_mass_moment_per_area [kg/m]", m1,
                   "first_mass_moment^2 < mass_per_area * rotary_inertia_per_area (a mass "
                   "spread through the thickness)");
}

inline void require_drilling(const DrillingParameters& p, const std::string& function) {
  require_argument(std::isfinite(p.stiffness_factor) && p.stiffness_factor > 0.0,
                   function + ": drilling.stiffness_factor [-]", p.stiffness_factor, "> 0");
  require_argument(std::isfinite(p.fictitious_frequency) && p.fictitious_frequency > 0.0,
                   function + ": drilling.fictitious_frequency [Hz]", p.fictitious_frequency,
                   "> 0 Hz");
}

/// DKQ (Batoz & Ben Tahar 1982): the rotations (beta_x, beta_y) of the normal at the 8
/// serendipity nodes (rows 2a, 2a+1) as linear functions of the 12 bending DOFs
/// (w, theta_x, theta_y) of the corners (columns 3k, 3k+1, 3k+2). beta_x = theta_y and
/// beta_y = -theta_x at the corners (thin plate: beta = -grad w); at the midside m of edge
/// i -> j (length L, tangent s, normal n)
///   beta_s,m = -3/(2L) (w_j - w_i) - (beta_s,i + beta_s,j)/4   (no shear at m, cubic w),
///   beta_n,m = (beta_n,i + beta_n,j)/2                          (linear normal rotation).
inline Eigen::Matrix<double, 16, 12> dkq_rotation_map(const std::array<Vector2, 4>& nodes) {
  Eigen::Matrix<double, 16, 12> t = Eigen::Matrix<double, 16, 12>::Zero();
  for (int k = 0; k < 4; ++k) {
    t(2 * k, 3 * k + 2) = 1.0;      // beta_x = theta_y
    t(2 * k + 1, 3 * k + 1) = -1.0; // beta_y = -theta_x
  }
  for (int e = 0; e < 4; ++e) {
    const int i = e, j = (e + 1) % 4;
    const Vector2 edge = nodes[j] - nodes[i];
    const double length = edge.norm();
    const Vector2 s = edge / length;
    const Vector2 n(s.y(), -s.x());
    const Matrix2 corner_weight = -0.25 * s * s.transpose() + 0.5 * n * n.transpose();
    Eigen::Matrix<double, 2, 12> mid =
        corner_weight * (t.middleRows<2>(2 * i) + t.middleRows<2>(2 * j));
    mid.col(3 * j) -= 1.5 / length * s;
    mid.col(3 * i) += 1.5 / length * s;
    t.middleRows<2>(8 + 2 * e) = mid;
  }
  return t;
}

/// Area centroid of the quadrilateral [m] (2x2 Gauss is exact for x det J).
inline Vector2 quad_centroid(const std::array<Vector2, 4>& nodes) {
  Vector2 first = Vector2::Zero();
  double area = 0.0;
  for (double eta : {-gauss_2, gauss_2})
    for (double xi : {-gauss_2, gauss_2}) {
      const double det = quad_jacobian(nodes, xi, eta).det;
      const Eigen::Vector4d n = bilinear_shape(xi, eta);
      for (int k = 0; k < 4; ++k) first += det * n(k) * nodes[k];
      area += det;
    }
  return first / area;
}

} // namespace detail

/// Stiffness and consistent mass of the flat 4-node shell element in its local frame.
///
/// Strain energy 1/2 integral [eps; kappa]^T [[A, B], [B, D]] [eps; kappa] dA (2x2 Gauss)
/// with the QM6 membrane strains (incompatible modes condensed statically out of the whole
/// membrane + coupling + bending system) and the DKQ curvatures kappa = (beta_x,x, beta_y,y,
/// beta_x,y + beta_y,x) (so eps(z) = eps + z kappa, the laminate's convention); plus the
/// drilling terms 1/2 gamma A_e (theta_z,c - omega_c)^2 (gamma = stiffness_factor * A(2,2),
/// A_e the area, c the centre, omega = (dv/dx - du/dy)/2) and 1/2 k_d sum_i (theta_z,i -
/// mean theta_z)^2 with k_d = J_d (2 pi fictitious_frequency)^2. Mass: kinetic energy of
/// u(z) = u + z theta_y, v(z) = v - z theta_x, w with bilinear u, v, w, theta_x, theta_y
/// (2x2 Gauss), plus the drilling inertia 1/2 J_d [sum_i (theta_z,i - mean)^2 +
/// 4 (theta_z,c - omega_c)^2], J_d = A_e/4 (rotary_inertia_per_area + mass_per_area A_e/12),
/// which vanishes in rigid motion. See docs/theory/element.md, "Linear kernel".
///
/// \param local_nodes the 4 node coordinates (x, y) in the element plane [m],
///        counter-clockwise; any flat convex quadrilateral (the tire uses isosceles
///        trapezoids).
/// \param section the laminate about the element plane z = 0 (its transverse_shear is not
///        used: DKQ is a thin-plate element; thickness is not used either).
/// \param drilling the drilling parameters (33.3.4).
/// \return K and M by value, with the nodes (for element_modes()).
/// \throws ArgumentError on a concave, clockwise, degenerate or non-finite quadrilateral
///         (naming the coordinates), on a section whose [[A, B], [B, D]] is not symmetric
///         positive definite or whose mass moments are not positive definite, and on
///         non-positive drilling parameters.
template <typename = void>  // compiled only where it is used (docs/architecture.md)
LinearShellMatrices linear_shell_matrices(const std::array<Vector2, 4>& local_nodes,
                                          const material::Laminate& section,
                                          const DrillingParameters& drilling) {
  using detail::shell_dof;
  const std::string function = "linear_shell_matrices";
  detail::require_convex_quadrilateral(local_nodes, function + ": local_nodes [m]");
  detail::require_section(section, function);
  detail::require_drilling(drilling, function);

  Eigen::Matrix<double, 6, 6> abd;
  abd << section.A, section.B, section.B.transpose(), section.D;
  abd = (0.5 * (abd + abd.transpose())).eval();

  const detail::QuadJacobian centre = detail::quad_jacobian(local_nodes, 0.0, 0.0);
  const Eigen::Matrix<double, 16, 12> beta_map = detail::dkq_rotation_map(local_nodes);

  // [eps; kappa] = b [d; alpha]: the 24 nodal DOFs d, then the 4 incompatible-mode
  // amplitudes alpha; one 28x28 system, condensed afterwards. The factorisations here and
  // in element_modes() use dynamic-size matrices: one set of template instantiations instead
  // of one per fixed size keeps the compile time down.
  using Matrix28 = Eigen::Matrix<double, 28, 28>;
  Matrix28 k_full = Matrix28::Zero();
  Eigen::Matrix4d shape_products = Eigen::Matrix4d::Zero(); // integral N_i N_j dA
  for (double eta : {-detail::gauss_2, detail::gauss_2})
    for (double xi : {-detail::gauss_2, detail::gauss_2}) {
      const detail::QuadJacobian jac = detail::quad_jacobian(local_nodes, xi, eta);
      const double weight = jac.det; // Gauss weights 1
      Eigen::Matrix<double, 6, 28> b = Eigen::Matrix<double, 6, 28>::Zero();

      const Eigen::Matrix<double, 2, 4> dn =
          jac.inverse * detail::bilinear_shape_derivatives(xi, eta);
      for (int k = 0; k < 4; ++k) {
        b(0, shell_dof(k, 0)) = dn(0, k);
        b(1, shell_dof(k, 1)) = dn(1, k);
        b(2, shell_dof(k, 0)) = dn(1, k);
        b(2, shell_dof(k, 1)) = dn(0, k);
      }
      // Wilson's modes 1 - xi^2, 1 - eta^2 in u (alpha 0, 1) and v (alpha 2, 3), with
      // Taylor's correction: derivatives through the centre Jacobian, scaled by
      // det J0 / det J, so that their strains integrate to zero (the patch test).
      Matrix2 natural;
      natural << -2.0 * xi, 0.0, 0.0, -2.0 * eta;
      const Matrix2 g = (centre.det / jac.det) * centre.inverse * natural; // g(.,m) = grad P_m
      b(0, 24) = g(0, 0);
      b(0, 25) = g(0, 1);
      b(1, 26) = g(1, 0);
      b(1, 27) = g(1, 1);
      b(2, 24) = g(1, 0);
      b(2, 25) = g(1, 1);
      b(2, 26) = g(0, 0);
      b(2, 27) = g(0, 1);

      // DKQ curvatures from the serendipity interpolation of beta
      const Eigen::Matrix<double, 2, 8> ds =
          jac.inverse * detail::serendipity_shape_derivatives(xi, eta);
      for (int a = 0; a < 8; ++a)
        for (int k = 0; k < 4; ++k)
          for (int c = 0; c < 3; ++c) {
            const double bx = beta_map(2 * a, 3 * k + c), by = beta_map(2 * a + 1, 3 * k + c);
            const int dof = shell_dof(k, 2 + c);
            b(3, dof) += ds(0, a) * bx;
            b(4, dof) += ds(1, a) * by;
            b(5, dof) += ds(1, a) * bx + ds(0, a) * by;
          }

      k_full.noalias() += weight * (b.transpose() * (abd * b));
      const Eigen::Vector4d n = detail::bilinear_shape(xi, eta);
      shape_products.noalias() += weight * (n * n.transpose());
    }

  LinearShellMatrices out;
  out.local_nodes = local_nodes;
  // static condensation of the incompatible modes (k_aa = integral G^T A G, positive definite)
  const MatrixX k_da = k_full.topRightCorner<24, 4>();
  const MatrixX k_aa = k_full.bottomRightCorner<4, 4>();
  out.stiffness = k_full.topLeftCorner<24, 24>();
  out.stiffness -= k_da * Eigen::LLT<MatrixX>(k_aa).solve(k_da.transpose());

  // drilling: delta = theta_z,c - omega_c at the centre, as a row on the 24 DOFs
  const double area = 4.0 * centre.det; // det J is linear in (xi, eta)
  const Eigen::Matrix<double, 2, 4> dn0 =
      centre.inverse * detail::bilinear_shape_derivatives(0.0, 0.0);
  detail::Vector24 delta = detail::Vector24::Zero();
  for (int k = 0; k < 4; ++k) {
    delta(shell_dof(k, 5)) = 0.25;
    delta(shell_dof(k, 0)) = 0.5 * dn0(1, k);  // - (-du/dy)/2
    delta(shell_dof(k, 1)) = -0.5 * dn0(0, k); // - (dv/dx)/2
  }
  const double gamma = drilling.stiffness_factor * section.A(2, 2);
  const double drilling_inertia =
      0.25 * area * (section.rotary_inertia_per_area + section.mass_per_area * area / 12.0);
  const double omega_f = 2.0 * pi * drilling.fictitious_frequency;
  const double drilling_spring = drilling_inertia * omega_f * omega_f;
  out.stiffness.noalias() += gamma * area * (delta * delta.transpose());
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      out.stiffness(shell_dof(i, 5), shell_dof(j, 5)) +=
          drilling_spring * ((i == j ? 1.0 : 0.0) - 0.25);
  out.stiffness = (0.5 * (out.stiffness + out.stiffness.transpose())).eval();

  // consistent mass: T = 1/2 integral m0 (u'^2 + v'^2 + w'^2) + 2 m1 (u' theta_y' - v' theta_x')
  //                              + m2 (theta_x'^2 + theta_y'^2) dA
  const double m0 = section.mass_per_area, m1 = section.first_mass_moment_per_area,
               m2 = section.rotary_inertia_per_area;
  Eigen::Matrix<double, 6, 6> density = Eigen::Matrix<double, 6, 6>::Zero();
  density(0, 0) = density(1, 1) = density(2, 2) = m0;
  density(3, 3) = density(4, 4) = m2;
  density(0, 4) = density(4, 0) = m1;
  density(1, 3) = density(3, 1) = -m1;
  out.mass.setZero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      out.mass.block<6, 6>(6 * i, 6 * j) = shape_products(i, j) * density;
  // drilling inertia: J_d on the relative drilling rotations and 4 J_d on delta, so that the
  // theta_z-only block is J_d I and rigid motions (delta = 0, equal theta_z) carry none
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      out.mass(shell_dof(i, 5), shell_dof(j, 5)) +=
          drilling_inertia * ((i == j ? 1.0 : 0.0) - 0.25);
  out.mass.noalias() += 4.0 * drilling_inertia * (delta * delta.transpose());
  out.mass = (0.5 * (out.mass + out.mass.transpose())).eval();
  return out;
}

/// Free-free modal decomposition of the element: 6 rigid-body modes and 18 elastic modes.
///
/// The rigid modes are built analytically (translations; small rotations theta about the
/// centroid: node displacement theta x r_k, node rotation theta) and M-orthonormalised
/// (Cholesky of R^T M R). The elastic modes solve K h = omega^2 M h in the M-orthogonal
/// complement of the rigid modes (a basis Z of the null space of (M R)^T, then the 18x18
/// generalised problem Z^T K Z, Z^T M Z), so there are exactly 18 of them whatever K does
/// on the rigid motions (element-pitfalls.md, item 2).
///
/// \param matrices K, M and the nodes, as returned by linear_shell_matrices().
/// \return H (H^T M H = I, H^T K H = diag(omega_squared), ascending), omega_squared
///         [rad^2/s^2] and the rigid modes (rigid^T M rigid = I, H^T M rigid = 0), by value.
/// \throws ArgumentError when matrices.local_nodes is not a valid quadrilateral (e.g. left
///         at its default) or K, M are not finite and symmetric.
/// \throws NumericalError when M is not positive definite on the rigid modes or in their
///         complement, or an elastic eigenvalue is below 1e-8 times the largest: a spurious
///         zero-energy mode.
template <typename = void>  // compiled only where it is used (docs/architecture.md)
ElementModes element_modes(const LinearShellMatrices& matrices) {
  const std::string function = "element_modes";
  detail::require_convex_quadrilateral(matrices.local_nodes,
                                       function + ": matrices.local_nodes [m]");
  // dynamic-size copies: every product and factorisation below then shares one set of
  // template instantiations (compile time), at no cost that matters for 24x24
  const MatrixX k = matrices.stiffness;
  const MatrixX m = matrices.mass;
  require_argument(k.allFinite() && m.allFinite(), function + ": matrices",
                   "non-finite entries", "finite K and M");
  require_argument((k - k.transpose()).norm() <= 1e-10 * k.norm(), function + ": stiffness",
                   "unsymmetric", "a symmetric K");
  require_argument((m - m.transpose()).norm() <= 1e-10 * m.norm(), function + ": mass",
                   "unsymmetric", "a symmetric M");

  // (33.2): rho_i + u_i relative to the floating frame; rigid motions about the centroid
  const Vector2 c = detail::quad_centroid(matrices.local_nodes);
  MatrixX r = MatrixX::Zero(24, 6);
  for (int node = 0; node < 4; ++node) {
    const Vector3 rk(matrices.local_nodes[node].x() - c.x(),
                     matrices.local_nodes[node].y() - c.y(), 0.0);
    for (int axis = 0; axis < 3; ++axis) {
      r(detail::shell_dof(node, axis), axis) = 1.0;
      const Vector3 displacement = Vector3::Unit(axis).cross(rk);
      for (int i = 0; i < 3; ++i) r(detail::shell_dof(node, i), 3 + axis) = displacement(i);
      r(detail::shell_dof(node, 3 + axis), 3 + axis) = 1.0;
    }
  }
  const MatrixX rigid_mass = r.transpose() * m * r;
  const Eigen::LLT<MatrixX> rigid_llt(rigid_mass);
  if (rigid_llt.info() != Eigen::Success)
    throw NumericalError(function + ": the mass matrix is not positive definite on the "
                                    "rigid-body motions");
  const MatrixX rigid = rigid_llt.matrixL().solve(MatrixX(r.transpose())).transpose(); // R L^-T

  // The elastic problem is solved in Jacobi-scaled coordinates x = D y, D = diag(M)^-1/2: the
  // mass of a rotation is t^2/12 times that of a translation, and the modes' M-orthonormality
  // is only as good as eps cond(M) (cond(M) = 2.7e7 for a 2 mm steel trapezoid, 9.6 for
  // D M D; H^T M H - I was 2e-10 with FMA arithmetic before the scaling).
  if (!(m.diagonal().minCoeff() > 0.0))
    throw NumericalError(function + ": the mass matrix has a diagonal entry <= 0 (not positive definite)");
  const VectorX scale = m.diagonal().cwiseSqrt().cwiseInverse();
  const MatrixX k_scaled = scale.asDiagonal() * k * scale.asDiagonal();
  const MatrixX m_scaled = scale.asDiagonal() * m * scale.asDiagonal();
  // Z: orthonormal basis of the scaled vectors y with rigid^T M D y = 0
  const MatrixX rigid_scaled = scale.cwiseInverse().asDiagonal() * rigid;  // D^-1 rigid
  const Eigen::HouseholderQR<MatrixX> qr(MatrixX(m_scaled * rigid_scaled));
  const MatrixX q = qr.householderQ();
  const MatrixX z = q.rightCols(18);
  MatrixX kz = z.transpose() * k_scaled * z;
  MatrixX mz = z.transpose() * m_scaled * z;
  kz = (0.5 * (kz + kz.transpose())).eval();
  mz = (0.5 * (mz + mz.transpose())).eval();
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixX> solver(kz, mz);
  if (solver.info() != Eigen::Success)
    throw NumericalError(function + ": the generalised eigenproblem of the elastic modes "
                                    "failed (mass not positive definite?)");
  const VectorX lambda = solver.eigenvalues();
  const double largest = lambda(17);
  if (!(largest > 0.0) || !(lambda(0) >= 1e-8 * largest)) {
    std::ostringstream message;
    message << function << ": smallest elastic eigenvalue omega^2 = " << lambda(0)
            << " rad^2/s^2 against the largest " << largest
            << ": expected > 1e-8 * largest; the stiffness has a spurious zero-energy mode "
               "(element-pitfalls.md, item 2)";
    throw NumericalError(message.str());
  }
  ElementModes out;
  out.rigid = rigid;
  out.omega_squared = lambda;
  out.H = scale.asDiagonal() * (z * solver.eigenvectors());
  return out;
}

} // namespace fetire::element
