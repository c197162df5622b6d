#pragma once
/// \file
/// The given-stiffness material of a zone: the section properties about the shell's reference
/// surface written out (measured, or homogenised elsewhere) instead of built from layers. It
/// is checked as physics demands (symmetric A, B, D and transverse shear; a positive definite
/// [[A, B], [B, D]] and transverse shear; positive thickness, mass and rotary inertia; a mass
/// spread through the thickness) and then handed to the shell unchanged.
///
/// Conventions are those of the Laminate (material/laminate.hpp, docs/theory/material.md):
/// Voigt order (xx, yy, xy) with engineering shear strain, x circumferential, z the outward
/// normal measured from the reference surface.

#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/material/concepts.hpp"
#include "fetire/material/laminate.hpp"

namespace fetire::material {

/// Section properties given directly (the tire file's `section_stiffness`). The fields are
/// those of Laminate, with the same meaning and units.
struct GivenStiffness {
  Matrix3 A = Matrix3::Zero();                 ///< extensional stiffness [N/m]
  Matrix3 B = Matrix3::Zero();                 ///< membrane-bending coupling [N]
  Matrix3 D = Matrix3::Zero();                 ///< bending stiffness [N m]
  Matrix2 transverse_shear = Matrix2::Zero();  ///< for (gamma_xz, gamma_yz), shear correction included [N/m]
  double thickness = 0.0;                      ///< total thickness h [m], > 0
  double mass_per_area = 0.0;                  ///< integral of rho dz [kg/m^2], > 0
  double first_mass_moment_per_area = 0.0;     ///< integral of rho z dz about the reference surface [kg/m]
  double rotary_inertia_per_area = 0.0;        ///< integral of rho z^2 dz about the reference surface [kg], > 0
};

namespace detail {

/// Relative asymmetry a matrix entry may have: round-off of a product such as T^T Q T (the
/// same tolerance as the element's check of its section, element/linear_shell.hpp).
inline constexpr double symmetry_tolerance = 1e-10;

/// The scale against which the asymmetry of A, D and the transverse shear is measured: the
/// largest entry of the matrix.
template <typename Derived>
double largest_entry(const Eigen::MatrixBase<Derived>& m) {
  return m.cwiseAbs().maxCoeff();
}

/// The scale of B: sqrt(max|A| max|D|), which bounds B in a positive definite section (B = 0
/// of a mid-plane symmetric stack holds round-off only, so its own size is no scale).
inline double coupling_scale(const Matrix3& A, const Matrix3& D) {
  return std::sqrt(largest_entry(A) * largest_entry(D));
}

/// True if entries (i, j) and (j, i) agree within symmetry_tolerance of `scale`.
inline bool symmetric_pair(double a_ij, double a_ji, double scale) {
  return std::abs(a_ij - a_ji) <= symmetry_tolerance * scale;
}

/// [[A, B], [B, D]], the membrane-bending section stiffness [N/m, N; N, N m].
inline Matrix6 section_matrix(const Matrix3& A, const Matrix3& B, const Matrix3& D) {
  Matrix6 abd;
  abd << A, B, B.transpose(), D;
  return abd;
}

/// Smallest eigenvalue [-] of a symmetric matrix scaled to unit diagonal,
/// S^-1/2 M S^-1/2 with S = diag(M): > 0 exactly when M is positive definite, and free of the
/// units that make A and D differ by ten orders of magnitude. The diagonal must be > 0.
template <int N>
double scaled_smallest_eigenvalue(const Eigen::Matrix<double, N, N>& m) {
  const Eigen::Matrix<double, N, 1> s = m.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::Matrix<double, N, N> scaled = s.asDiagonal() * m * s.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>>(scaled, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

/// True if the mass m0, first moment m1 and rotary inertia m2 per area come from a mass spread
/// through the thickness: m0 m2 > m1^2 (Cauchy-Schwarz), with the element's margin of 1e-12.
inline bool mass_spread_through_thickness(double m0, double m1, double m2) {
  return std::isfinite(m1) && m0 * m2 - m1 * m1 > 1e-12 * m0 * m2;
}

inline std::string entry_name(const char* matrix, int i, int j) {
  std::ostringstream out;
  out << "given stiffness: " << matrix << " entry (" << i << ", " << j << ")";
  return out.str();
}

inline std::string number_text(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

template <int N>
void require_finite_symmetric(const Eigen::Matrix<double, N, N>& m, const char* name, double scale) {
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j)
      require_argument(std::isfinite(m(i, j)), entry_name(name, i, j), m(i, j), "a finite number");
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j)
      require_argument(symmetric_pair(m(i, j), m(j, i), scale), entry_name(name, i, j), number_text(m(i, j)),
                       "entry (" + std::to_string(j) + ", " + std::to_string(i) + ") = " + number_text(m(j, i)) +
                           " within " + number_text(symmetry_tolerance) + " x " + number_text(scale) +
                           " (a symmetric matrix)");
}

} // namespace detail

/// Checks a given stiffness: finite, symmetric A, B, D and transverse shear; a positive
/// definite [[A, B], [B, D]] (every membrane-bending strain stores energy) and transverse
/// shear; thickness, mass per area and rotary inertia per area > 0 and
/// first_mass_moment^2 < mass_per_area * rotary_inertia (a mass spread through the thickness).
/// \throws ArgumentError naming the field (and the entry), its value and what was expected.
/// A template only so that a unit which includes this header without calling it does not
/// compile the two eigenvalue solvers (about 4 s each unit at -O0); fetire's own build
/// compiles it once (FETIRE_MATERIAL_INSTANCES, instances/material.cpp).
template <typename = void>
void validate(const GivenStiffness& s) {
  using namespace detail;
  const double a_scale = largest_entry(s.A), d_scale = largest_entry(s.D);
  require_finite_symmetric(s.A, "A [N/m]", a_scale);
  require_finite_symmetric(s.D, "D [N m]", d_scale);
  require_finite_symmetric(s.B, "B [N]", coupling_scale(s.A, s.D));
  require_finite_symmetric(s.transverse_shear, "transverse_shear [N/m]", largest_entry(s.transverse_shear));
  const Matrix6 abd = section_matrix(s.A, s.B, s.D);
  for (int k = 0; k < 6; ++k)
    require_argument(abd(k, k) > 0.0, entry_name(k < 3 ? "A [N/m]" : "D [N m]", k % 3, k % 3), abd(k, k),
                     "> 0 (the diagonal of a positive definite [[A, B], [B, D]])");
  const double abd_eigenvalue = scaled_smallest_eigenvalue(abd);
  require_argument(abd_eigenvalue > 0.0, "given stiffness: smallest eigenvalue of [[A, B], [B, D]] scaled to unit diagonal",
                   abd_eigenvalue, "> 0 (a positive definite membrane-bending stiffness)");
  for (int k = 0; k < 2; ++k)
    require_argument(s.transverse_shear(k, k) > 0.0, entry_name("transverse_shear [N/m]", k, k),
                     s.transverse_shear(k, k), "> 0 (the diagonal of a positive definite transverse shear)");
  const double shear_eigenvalue = scaled_smallest_eigenvalue(Matrix2(s.transverse_shear));
  require_argument(shear_eigenvalue > 0.0, "given stiffness: smallest eigenvalue of transverse_shear scaled to unit diagonal",
                   shear_eigenvalue, "> 0 (a positive definite transverse-shear stiffness)");
  require_argument(std::isfinite(s.thickness) && s.thickness > 0.0, "given stiffness: thickness [m]", s.thickness, "> 0");
  require_argument(std::isfinite(s.mass_per_area) && s.mass_per_area > 0.0, "given stiffness: mass_per_area [kg/m^2]",
                   s.mass_per_area, "> 0");
  require_argument(std::isfinite(s.rotary_inertia_per_area) && s.rotary_inertia_per_area > 0.0,
                   "given stiffness: rotary_inertia_per_area [kg]", s.rotary_inertia_per_area, "> 0");
  require_argument(mass_spread_through_thickness(s.mass_per_area, s.first_mass_moment_per_area, s.rotary_inertia_per_area),
                   "given stiffness: first_mass_moment_per_area [kg/m]", s.first_mass_moment_per_area,
                   "first_mass_moment^2 < mass_per_area * rotary_inertia_per_area = " +
                       number_text(s.mass_per_area * s.rotary_inertia_per_area) + " kg^2/m^2 (a mass spread through the thickness)");
}

/// The section properties of a given stiffness: its numbers, unchanged, after validate().
/// \return the Laminate the shell reads, by value.
/// \throws ArgumentError as validate() does.
inline Laminate section_properties(const GivenStiffness& s) {
  validate(s);
  Laminate out;
  out.A = s.A;
  out.B = s.B;
  out.D = s.D;
  out.transverse_shear = s.transverse_shear;
  out.thickness = s.thickness;
  out.mass_per_area = s.mass_per_area;
  out.first_mass_moment_per_area = s.first_mass_moment_per_area;
  out.rotary_inertia_per_area = s.rotary_inertia_per_area;
  return out;
}

/// A laminate's section properties as a given stiffness (to write a zone out as
/// `section_stiffness`, or to compare the two models).
inline GivenStiffness given_stiffness(const Laminate& l) {
  GivenStiffness out;
  out.A = l.A;
  out.B = l.B;
  out.D = l.D;
  out.transverse_shear = l.transverse_shear;
  out.thickness = l.thickness;
  out.mass_per_area = l.mass_per_area;
  out.first_mass_moment_per_area = l.first_mass_moment_per_area;
  out.rotary_inertia_per_area = l.rotary_inertia_per_area;
  return out;
}

static_assert(ZoneMaterial<GivenStiffness>);

} // namespace fetire::material

/// validate() compiled once: `FETIRE_MATERIAL_INSTANCES(extern)` declares it,
/// `FETIRE_MATERIAL_INSTANCES()` defines it (docs/architecture.md, "Build time").
#define FETIRE_MATERIAL_INSTANCES(kind) \
  kind template void fetire::material::validate<>(const fetire::material::GivenStiffness&);

#ifdef FETIRE_EXTERN_TEMPLATES
FETIRE_MATERIAL_INSTANCES(extern)
#endif
