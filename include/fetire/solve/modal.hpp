#pragma once
/// \file
/// Eigen analysis of linearised structural equations M q'' + D q' + K q = 0 (namespace
/// fetire::solve), as the specification does it for the tire (Sect. 33.2.8 and 33.3.13.2):
///
/// 1. natural_modes(): the lowest natural frequencies and M-normalised modes Phi of
///    (K_s - omega^2 M) e = 0, K_s = (K + K^T) / 2 (a follower pressure makes K unsymmetric:
///    "the natural frequencies are calculated approximately due to the forced
///    symmetrization", 33.3.13.2.2), by Spectra's SymGEigsShiftSolver in shift-invert mode
///    (Lanczos on (K_s - sigma M)^-1 M), or a dense solve for small problems;
/// 2. reduced_eigenvalues(): "refined" eigenvalues of the equations reduced to those modes,
///    Phi^T M Phi, Phi^T D Phi, Phi^T K Phi with the unsymmetric K, in first-order companion
///    form, by a dense eigen solve; each eigenvalue lambda is reported with its frequency
///    |Im lambda| / (2 pi), damping ratio -Re lambda / |lambda| (33.13) and whether it is
///    real (overdamped, 33.11-33.12). With D = 0 these are the refined undamped frequencies.
///
/// The functions know nothing about tires. Theory and citations: docs/theory/solvers.md.
/// Links Spectra::Spectra (header-only, in fetire::fetire).

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SparseCore>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/core/sparse.hpp"

namespace fetire::solve {

using fetire::SparseMatrix;

/// How natural_modes() solves the generalised symmetric eigenproblem.
enum class EigenMethod {
  automatic,             ///< shift-invert Lanczos when count < n, dense when count = n (all modes)
  shift_invert_lanczos,  ///< Spectra's SymGEigsShiftSolver, GEigsMode::ShiftInvert (count < n)
  dense                  ///< Eigen's GeneralizedSelfAdjointEigenSolver on dense copies (small n only)
};

/// Options of natural_modes().
struct NaturalModeOptions {
  int count = 6;  ///< number of modes, 1 <= count <= n (count = n needs the dense method)
  /// Shift sigma [rad^2/s^2] of the shift-invert Lanczos; NaN (default) chooses
  /// -1e-6 min_i K_ii / M_ii: below the lowest eigenvalue (Rayleigh: lambda_1 <= K_ii / M_ii),
  /// so K_s - sigma M is non-singular even with rigid-body modes at 0 (see
  /// shell/structure.hpp, ModalOptions::shift, for the accuracy trade-off).
  double shift = std::numeric_limits<double>::quiet_NaN();
  int max_iterations = 1000;  ///< Spectra restarts
  double tolerance = 1e-10;   ///< Spectra's relative tolerance on the eigenvalues
  EigenMethod method = EigenMethod::automatic;
};

/// Result of natural_modes().
struct NaturalModes {
  Eigen::VectorXd eigenvalues;     ///< omega^2 [rad^2/s^2], ascending
  Eigen::VectorXd frequencies_hz;  ///< sign(omega^2) sqrt(|omega^2|) / (2 pi) [Hz]; negative only for a negative eigenvalue
  Eigen::MatrixXd shapes;          ///< Phi: n x count, columns M-normalised (Phi^T M Phi = I)
  double shift = 0.0;              ///< the sigma used [rad^2/s^2] (0 for the dense method)
  long long operations = 0;        ///< shift-invert solves Spectra took (0 for dense)
  double asymmetry = 0.0;          ///< ||K - K^T||_F / ||K||_F of the K given (0 for a symmetric K)
  EigenMethod method = EigenMethod::automatic;  ///< the method used (never automatic)
};

/// One eigenvalue of the reduced linearised equations.
struct DampedEigenvalue {
  std::complex<double> lambda;   ///< the eigenvalue [1/s]; of a complex pair only the one with Im > 0
  double frequency_hz = 0.0;     ///< damped frequency |Im lambda| / (2 pi) [Hz] (33.14)
  double undamped_frequency_hz = 0.0;  ///< |lambda| / (2 pi) [Hz]: omega_j for stiffness-proportional damping
  double damping_ratio = 0.0;    ///< -Re lambda / |lambda| (33.13); 1 for a negative real lambda, < 0 if unstable, 0 at lambda = 0
  bool real = false;             ///< lambda is real (|Im lambda| <= real_tolerance |lambda|)
  bool overdamped = false;       ///< real and Re lambda < 0: the motion does not oscillate (33.12)
};

/// Options of reduced_eigenvalues().
struct ReducedEigenOptions {
  /// An eigenvalue with |Im lambda| <= real_tolerance |lambda| counts as real.
  double real_tolerance = 1e-10;
};

/// Result of reduced_eigenvalues().
struct ReducedEigenvalues {
  /// Complex pairs (one entry each, Im > 0) by ascending |lambda| (undamped_frequency_hz:
  /// the mode order; the damped frequency_hz is not monotone near critical damping), then the
  /// real eigenvalues by ascending |lambda|. m modes give 2m eigenvalues, listed as
  /// (2m - r) / 2 pairs and r real ones.
  std::vector<DampedEigenvalue> eigenvalues;
  Eigen::MatrixXd reduced_mass;       ///< Phi^T M Phi
  Eigen::MatrixXd reduced_damping;    ///< Phi^T D Phi (zero without D)
  Eigen::MatrixXd reduced_stiffness;  ///< Phi^T K Phi (unsymmetric when K is)
};

namespace detail {

inline void check_square(const SparseMatrix& A, const std::string& name, Eigen::Index n) {
  require_argument(A.rows() == n && A.cols() == n, name + " size", std::to_string(A.rows()) + " x " + std::to_string(A.cols()),
                   std::to_string(n) + " x " + std::to_string(n));
  for (Eigen::Index k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it)
      require_argument(std::isfinite(it.value()), name + "(" + std::to_string(it.row()) + ", " + std::to_string(it.col()) + ")",
                       it.value(), "a finite number");
}

} // namespace detail

/// The lowest natural frequencies and M-normalised modes of (K_s - omega^2 M) e = 0 with
/// K_s = (K + K^T) / 2 (33.2.8; 33.3.13.2.2).
///
/// \param K stiffness (positional-force) matrix, n x n, N/m, N, N m per unit coordinate; may
///   be unsymmetric (its symmetric part is used, its asymmetry reported)
/// \param M mass matrix, n x n, symmetric positive definite (kg, kg m, kg m^2)
/// \param options count, shift, Spectra's iterations and tolerance, method
/// \return the modes, omega^2 ascending, shapes with Phi^T M Phi = I
/// \throws ArgumentError on a bad count, size or non-finite entry; NumericalError when
///   Spectra does not converge or K_s - sigma M cannot be factorised, or the dense solve fails
template <typename = void>  // compiled only where it is used (docs/architecture.md)
NaturalModes natural_modes(const SparseMatrix& K, const SparseMatrix& M, const NaturalModeOptions& options = {}) {
  const Eigen::Index n = K.rows();
  require_argument(n >= 1, "natural_modes: K rows", n, ">= 1");
  detail::check_square(K, "natural_modes: K", n);
  detail::check_square(M, "natural_modes: M", n);
  require_argument(options.count >= 1 && options.count <= n, "natural_modes: NaturalModeOptions.count", options.count,
                   "1 <= count <= n = " + std::to_string(n));
  require_argument(options.max_iterations >= 1, "natural_modes: NaturalModeOptions.max_iterations",
                   options.max_iterations, ">= 1");
  require_argument(std::isfinite(options.tolerance) && options.tolerance > 0.0,
                   "natural_modes: NaturalModeOptions.tolerance", options.tolerance, "a finite number > 0");
  EigenMethod method = options.method;
  if (method == EigenMethod::automatic) method = options.count < n ? EigenMethod::shift_invert_lanczos : EigenMethod::dense;
  require_argument(method != EigenMethod::shift_invert_lanczos || options.count < n,
                   "natural_modes: NaturalModeOptions.count", options.count,
                   "< n = " + std::to_string(n) + " for the shift-invert Lanczos method (use EigenMethod::dense for all modes)");

  SparseMatrix Ks = 0.5 * (K + SparseMatrix(K.transpose()));
  Ks.makeCompressed();
  SparseMatrix Ms = M;
  Ms.makeCompressed();
  NaturalModes out;
  out.method = method;
  const double k_norm = K.norm();
  out.asymmetry = k_norm > 0.0 ? SparseMatrix(K - SparseMatrix(K.transpose())).norm() / k_norm : 0.0;

  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  if (method == EigenMethod::dense) {
    const Eigen::MatrixXd Kd(Ks), Md(Ms);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(Kd, Md);
    if (solver.info() != Eigen::Success)
      throw NumericalError("natural_modes: the dense generalised eigen solve failed (M not positive definite?)");
    values = solver.eigenvalues().head(options.count);  // ascending
    vectors = solver.eigenvectors().leftCols(options.count);
  } else {
    double shift = options.shift;
    if (std::isnan(shift)) {
      double ratio = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < n; ++i)
        if (Ms.coeff(i, i) > 0.0) ratio = std::min(ratio, std::abs(Ks.coeff(i, i)) / Ms.coeff(i, i));
      shift = std::isfinite(ratio) && ratio > 0.0 ? -1e-6 * ratio : -1.0;
    }
    require_argument(std::isfinite(shift), "natural_modes: NaturalModeOptions.shift [rad^2/s^2]", shift,
                     "a finite number or NaN (automatic)");
    out.shift = shift;
    using ShiftInvert = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
    using MassProduct = Spectra::SparseSymMatProd<double>;
    const Eigen::Index ncv = std::min<Eigen::Index>(n, std::max<Eigen::Index>(2 * options.count + 1, options.count + 20));
    bool converged = false;
    try {  // Spectra throws std::invalid_argument when K_s - shift M cannot be factorised
      ShiftInvert op(Ks, Ms);
      MassProduct mass_product(Ms);
      Spectra::SymGEigsShiftSolver<ShiftInvert, MassProduct, Spectra::GEigsMode::ShiftInvert> eigs(
          op, mass_product, options.count, ncv, shift);
      eigs.init();
      eigs.compute(Spectra::SortRule::LargestMagn, options.max_iterations, options.tolerance);
      converged = eigs.info() == Spectra::CompInfo::Successful;
      out.operations = eigs.num_operations();
      if (converged) {
        values = eigs.eigenvalues();
        vectors = eigs.eigenvectors();
      }
    } catch (const std::invalid_argument& error) {
      throw NumericalError(std::string("natural_modes: Spectra failed: ") + error.what() +
                           " (K_s - shift M singular at shift = " + std::to_string(shift) +
                           " rad^2/s^2? choose another NaturalModeOptions.shift)");
    }
    if (!converged)
      throw NumericalError("natural_modes: Spectra's shift-invert Lanczos did not converge in " +
                           std::to_string(options.max_iterations) + " restarts to the tolerance " +
                           std::to_string(options.tolerance) + " (shift = " + std::to_string(shift) + " rad^2/s^2)");
    std::vector<Eigen::Index> order(static_cast<std::size_t>(values.size()));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return values[a] < values[b]; });
    Eigen::VectorXd sorted_values(values.size());
    Eigen::MatrixXd sorted_vectors(n, values.size());
    for (std::size_t j = 0; j < order.size(); ++j) {
      sorted_values[static_cast<Eigen::Index>(j)] = values[order[j]];
      sorted_vectors.col(static_cast<Eigen::Index>(j)) = vectors.col(order[j]);
    }
    values = std::move(sorted_values);
    vectors = std::move(sorted_vectors);
  }
  // M-normalise explicitly (Spectra's vectors are already, to its tolerance) and fix the sign
  // so that the largest entry is positive: reproducible shapes for files and comparisons.
  for (Eigen::Index j = 0; j < vectors.cols(); ++j) {
    const double modal_mass = vectors.col(j).dot(Ms * vectors.col(j));
    if (!(modal_mass > 0.0)) throw NumericalError("natural_modes: mode " + std::to_string(j) + " has modal mass " +
                                                  std::to_string(modal_mass) + " (M not positive definite?)");
    Eigen::Index largest = 0;
    vectors.col(j).cwiseAbs().maxCoeff(&largest);
    vectors.col(j) *= (vectors(largest, j) < 0.0 ? -1.0 : 1.0) / std::sqrt(modal_mass);
  }
  out.eigenvalues = values;
  out.frequencies_hz.resize(values.size());
  for (Eigen::Index j = 0; j < values.size(); ++j)
    out.frequencies_hz[j] = std::copysign(std::sqrt(std::abs(values[j])), values[j]) / (2.0 * pi);
  out.shapes = std::move(vectors);
  return out;
}

/// The eigenvalues of M q'' + D q' + K q = 0 reduced to the modes Phi (33.2.8,
/// 33.3.13.2.3): with M_r = Phi^T M Phi, D_r = Phi^T D Phi, K_r = Phi^T K Phi (K as given,
/// unsymmetric allowed), the companion form z' = A z, z = (q_r, q_r'),
///
///     A = [ 0             I            ]
///         [ -M_r^-1 K_r   -M_r^-1 D_r  ],
///
/// solved densely after the diagonal similarity z -> (Omega q_r, q_r'), Omega_jj =
/// sqrt(K_r,jj / M_r,jj), which balances the rows (eigenvalues unchanged). When Phi has n
/// independent columns the reduction is a change of basis and the eigenvalues are those of
/// the full equations.
///
/// \param M mass matrix n x n (kg, ...)
/// \param D damping matrix n x n (N s/m, ...), or an empty (0 x 0) matrix for D = 0 (refined
///   undamped frequencies)
/// \param K positional-force matrix n x n (N/m, ...), may be unsymmetric
/// \param Phi the modes, n x m (1 <= m <= n), e.g. natural_modes(K, M).shapes
/// \param options the tolerance that decides which eigenvalues are real
/// \return eigenvalues (complex pairs by |lambda|, then real ones) and the reduced matrices
/// \throws ArgumentError on sizes or non-finite entries; NumericalError when M_r is singular
///   or the dense eigen solve fails
template <typename = void>  // compiled only where it is used (docs/architecture.md)
ReducedEigenvalues reduced_eigenvalues(const SparseMatrix& M, const SparseMatrix& D, const SparseMatrix& K,
                                       const Eigen::MatrixXd& Phi, const ReducedEigenOptions& options = {}) {
  const Eigen::Index n = M.rows();
  require_argument(n >= 1, "reduced_eigenvalues: M rows", n, ">= 1");
  detail::check_square(M, "reduced_eigenvalues: M", n);
  detail::check_square(K, "reduced_eigenvalues: K", n);
  const bool damped = D.rows() != 0 || D.cols() != 0;
  if (damped) detail::check_square(D, "reduced_eigenvalues: D", n);
  require_argument(Phi.rows() == n && Phi.cols() >= 1 && Phi.cols() <= n, "reduced_eigenvalues: Phi size",
                   std::to_string(Phi.rows()) + " x " + std::to_string(Phi.cols()),
                   std::to_string(n) + " x m with 1 <= m <= " + std::to_string(n));
  require_argument(Phi.allFinite(), "reduced_eigenvalues: Phi", "non-finite entries", "finite values");
  require_argument(std::isfinite(options.real_tolerance) && options.real_tolerance >= 0.0,
                   "reduced_eigenvalues: ReducedEigenOptions.real_tolerance", options.real_tolerance, ">= 0");
  const Eigen::Index m = Phi.cols();
  ReducedEigenvalues out;
  out.reduced_mass = Phi.transpose() * (M * Phi);
  out.reduced_stiffness = Phi.transpose() * (K * Phi);
  out.reduced_damping = damped ? Eigen::MatrixXd(Phi.transpose() * (D * Phi)) : Eigen::MatrixXd::Zero(m, m);

  const Eigen::PartialPivLU<Eigen::MatrixXd> mass_lu(out.reduced_mass);
  const double mass_rcond = mass_lu.rcond();
  if (!(mass_rcond > 1e3 * std::numeric_limits<double>::epsilon()))
    throw NumericalError("reduced_eigenvalues: Phi^T M Phi is singular (reciprocal condition " + std::to_string(mass_rcond) +
                         "): are the columns of Phi independent and M positive definite?");
  const Eigen::MatrixXd mk = mass_lu.solve(out.reduced_stiffness);  // M_r^-1 K_r
  const Eigen::MatrixXd md = mass_lu.solve(out.reduced_damping);    // M_r^-1 D_r
  // Balancing scales Omega_jj ~ omega_j; a (near-)zero or negative stiffness keeps a floor.
  Eigen::VectorXd omega(m);
  for (Eigen::Index j = 0; j < m; ++j) omega[j] = std::sqrt(std::abs(mk(j, j)));
  const double floor = std::max(1e-6 * omega.maxCoeff(), std::numeric_limits<double>::min());
  for (Eigen::Index j = 0; j < m; ++j) omega[j] = std::max(omega[j], floor);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * m, 2 * m);
  A.topRightCorner(m, m) = omega.asDiagonal();                                // d(Omega q)/dt = Omega q'
  A.bottomLeftCorner(m, m) = -mk * omega.cwiseInverse().asDiagonal();        // q'' = -M^-1 K Omega^-1 (Omega q) - ...
  A.bottomRightCorner(m, m) = -md;
  Eigen::EigenSolver<Eigen::MatrixXd> solver(A, false);
  if (solver.info() != Eigen::Success) throw NumericalError("reduced_eigenvalues: the dense eigen solve did not converge");

  std::vector<DampedEigenvalue> pairs, reals;
  for (Eigen::Index i = 0; i < 2 * m; ++i) {
    const std::complex<double> lambda = solver.eigenvalues()[i];
    const double magnitude = std::abs(lambda);
    DampedEigenvalue e;
    e.lambda = lambda;
    e.real = std::abs(lambda.imag()) <= options.real_tolerance * magnitude;
    if (!e.real && lambda.imag() < 0.0) continue;  // the conjugate of a listed one
    if (e.real) e.lambda = {lambda.real(), 0.0};
    e.frequency_hz = std::abs(e.lambda.imag()) / (2.0 * pi);
    e.undamped_frequency_hz = magnitude / (2.0 * pi);
    e.damping_ratio = magnitude > 0.0 ? -lambda.real() / magnitude : 0.0;
    e.overdamped = e.real && lambda.real() < 0.0;
    (e.real ? reals : pairs).push_back(e);
  }
  // By |lambda| (the undamped frequency of a stiffness-proportionally damped mode): the mode
  // order, which the damped frequency loses near critical damping.
  std::sort(pairs.begin(), pairs.end(),
            [](const auto& a, const auto& b) { return a.undamped_frequency_hz < b.undamped_frequency_hz; });
  std::sort(reals.begin(), reals.end(), [](const auto& a, const auto& b) { return std::abs(a.lambda) < std::abs(b.lambda); });
  out.eigenvalues = std::move(pairs);
  out.eigenvalues.insert(out.eigenvalues.end(), reals.begin(), reals.end());
  return out;
}

/// The refined undamped eigenvalues: reduced_eigenvalues() with D = 0. For a symmetric K
/// the frequencies are those of natural_modes(); for an unsymmetric K they differ from them
/// by the effect of the skew part (33.3.13.2.2), and a complex lambda with Re > 0 marks a
/// flutter instability.
template <typename = void>  // compiled only where it is used (docs/architecture.md)
ReducedEigenvalues refined_frequencies(const SparseMatrix& M, const SparseMatrix& K, const Eigen::MatrixXd& Phi,
                                       const ReducedEigenOptions& options = {}) {
  return reduced_eigenvalues(M, SparseMatrix(), K, Phi, options);
}

} // namespace fetire::solve
