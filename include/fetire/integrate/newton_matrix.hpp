#pragma once
/// \file
/// NewtonMatrix: the Newton matrix of an implicit step,
///     S = M + c_v dF/dq_dot + c_q dF/dq,
/// summed value by value in the one sparsity pattern a SecondOrderSystem promises for its
/// three matrices, and its KLU factorisation (core/klu_solver.hpp: the pattern analysed once,
/// later matrices refactorised with the same pivot order), with what a strategy needs to
/// decide when to renew it: whether it is valid, the step it was made for and the steps
/// since. The strategies that reuse it (integrate/generalized_alpha_options.hpp,
/// NewtonMatrixStrategy) live in integrate/local_correction.hpp and
/// integrate/symmetry_cache.hpp; generalized-alpha composes them.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fetire/core/error.hpp"
#include "fetire/core/klu_solver.hpp"
#include "fetire/core/sparse.hpp"

namespace fetire::integrate {

class NewtonMatrix {
public:
  /// Takes the pattern of the system's first mass matrix (compressed, n x n) and analyses it;
  /// later calls do nothing.
  /// \throws ArgumentError for another shape or an uncompressed matrix.
  void prepare_pattern(const SparseMatrix& first, Eigen::Index n) {
    if (pattern_ready_) return;
    require_argument(first.rows() == n && first.cols() == n && first.isCompressed(), "mass() shape", first.rows(),
                     std::to_string(n) + " x " + std::to_string(n) + ", compressed");
    matrix_ = first;
    solver_.analyze(matrix_);
    pattern_ready_ = true;
  }

  /// The concept promises one fixed pattern for the three matrices; S is summed value by
  /// value, so a different pattern would be silently wrong.
  /// \throws ArgumentError naming the system's function `which`.
  void check_pattern(const SparseMatrix& m, const char* which) const {
    const Eigen::Index n = matrix_.cols();
    const bool same = m.rows() == n && m.cols() == n && m.isCompressed() && m.nonZeros() == matrix_.nonZeros() &&
                      std::memcmp(m.outerIndexPtr(), matrix_.outerIndexPtr(), sizeof(int) * (n + 1)) == 0 &&
                      std::memcmp(m.innerIndexPtr(), matrix_.innerIndexPtr(), sizeof(int) * m.nonZeros()) == 0;
    if (!same)
      throw ArgumentError(std::string("system.") + which + ": sparsity pattern differs from the first mass matrix (" +
                          std::to_string(m.nonZeros()) + " vs " + std::to_string(matrix_.nonZeros()) +
                          " entries): expected the same compressed pattern for mass, jacobian_q and jacobian_qdot at "
                          "every call");
  }

  /// S's values = mass (c_v = c_q = 0 gives M itself) + c_v damping + c_q stiffness, all in
  /// the pattern (checked). Forgets the factorisation. False when an entry is not finite.
  bool assemble(const SparseMatrix& mass, const SparseMatrix& damping, const SparseMatrix& stiffness, double c_v,
                double c_q) {
    check_pattern(mass, "mass()");
    check_pattern(damping, "jacobian_qdot()");
    check_pattern(stiffness, "jacobian_q()");
    const double* m = mass.valuePtr();
    const double* d = damping.valuePtr();
    const double* k = stiffness.valuePtr();
    double* s = matrix_.valuePtr();
    for (Eigen::Index i = 0; i < matrix_.nonZeros(); ++i) s[i] = m[i] + c_v * d[i] + c_q * k[i];
    valid = false;
    return values_finite();
  }

  /// S's values = the mass matrix's (for the initial accelerations). Forgets the factorisation.
  bool assemble_mass(const SparseMatrix& mass) {
    check_pattern(mass, "mass()");
    std::copy(mass.valuePtr(), mass.valuePtr() + mass.nonZeros(), matrix_.valuePtr());
    valid = false;
    return values_finite();
  }

  /// The summed matrix (its pattern is the system's).
  const SparseMatrix& matrix() const { return matrix_; }
  /// The solver of the kept factorisation (the symmetry cache keeps its own as well).
  KluSolver& solver() { return solver_; }
  const KluSolver& solver() const { return solver_; }

  /// The factorisation in use matches the system's current Jacobians and may be reused.
  bool valid = false;
  /// The step S was made for (its c_v and c_q), s, and the accepted steps since.
  double step = 0.0;
  int steps_since = 0;

  /// A new matrix is made for step h: always with full Newton (keep_steps = 0), else when the
  /// kept one is invalid, was kept keep_steps steps, or was made for a step differing by
  /// more than step_change (relative).
  bool needs_renewal(double h, int keep_steps, double step_change) const {
    return keep_steps == 0 || !valid || steps_since >= keep_steps || std::abs(h / step - 1.0) > step_change;
  }

  /// Records a factorisation for step h that succeeded.
  void made(double h) {
    valid = true;
    step = h;
    steps_since = 0;
  }

private:
  bool values_finite() const {
    return Eigen::Map<const Eigen::VectorXd>(matrix_.valuePtr(), matrix_.nonZeros()).allFinite();
  }

  SparseMatrix matrix_;
  KluSolver solver_;  // M for the initial accelerations, then the kept Newton matrices
  bool pattern_ready_ = false;
};

} // namespace fetire::integrate
