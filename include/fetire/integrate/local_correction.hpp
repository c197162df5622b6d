#pragma once
/// \file
/// LocalCorrection: the Newton-matrix strategy "kept factorisation with local correction"
/// (docs/theory/integrators.md, "Local correction"). A kept Newton matrix S goes stale where
/// the system's Jacobians change fast (the tire: its elements near the road). At a step with
/// S kept, the system's local change E = dM + c_v dD + c_q dK since S was made is split into
/// the coordinates B of its entries above tau sqrt(|S_ii S_jj|); after each solve with S the
/// correction is completed on B with (S + E)_BB (a multiplicative two-level step):
///     delta <- delta + (S + E)_BB^-1 (-E delta)_B.
/// Workspaces are sized once; the block's solver is analysed again only when B changes (KLU
/// allocates inside SuiteSparse then), otherwise refactorised with the same pivot order.

#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fetire/core/klu_solver.hpp"
#include "fetire/core/sparse.hpp"
#include "fetire/integrate/integrator.hpp"

namespace fetire::integrate {

class LocalCorrection {
public:
  /// Records |diag S| of a newly factorised S (the threshold's scale).
  void record_diagonal(const SparseMatrix& newton) { newton_diagonal_ = newton.diagonal().cwiseAbs(); }

  /// Selects B and factorises (S + E)_BB for the factorised S (`newton`, its values) and the
  /// system's local changes of M, dF/dq_dot and dF/dq (in S's pattern, checked by the caller).
  /// \return true when a correction is ready (B not empty, (S + E)_BB not singular).
  template <typename = void>  // compiled only where it is used (docs/architecture.md)
  bool prepare(const SparseMatrix& newton, const SparseMatrix& mass_change, const SparseMatrix& damping_change,
               const SparseMatrix& stiffness_change, double c_v, double c_q, double threshold,
               IntegratorStatistics& statistics) {
    ready_ = false;
    const auto n = static_cast<std::size_t>(newton.cols());
    if (in_block_.size() != n) {
      in_block_.assign(n, 0);
      changed_.assign(n, 0);
      block_index_.assign(n, -1);
      local_coordinates_.reserve(n);
      previous_coordinates_.reserve(n);
    }
    const int* column_starts = newton.outerIndexPtr();
    const int* rows = newton.innerIndexPtr();
    const double* m = mass_change.valuePtr();
    const double* d = damping_change.valuePtr();
    const double* k = stiffness_change.valuePtr();
    const auto change_at = [&](int at) { return m[at] + c_v * d[at] + c_q * k[at]; };
    // One pass over the pattern: which coordinates the change couples strongly, and which
    // columns it touches at all (the few near the road: the passes below visit only those).
    std::fill(in_block_.begin(), in_block_.end(), 0);
    std::fill(changed_.begin(), changed_.end(), 0);
    Eigen::Index change_count = 0;
    for (int column = 0; column < static_cast<int>(n); ++column)
      for (int at = column_starts[column]; at < column_starts[column + 1]; ++at) {
        const double e = change_at(at);
        if (e == 0.0) continue;
        changed_[static_cast<std::size_t>(column)] = 1;
        ++change_count;
        const int row = rows[at];
        if (std::abs(e) > threshold * std::sqrt(newton_diagonal_[row] * newton_diagonal_[column]))
          in_block_[static_cast<std::size_t>(row)] = in_block_[static_cast<std::size_t>(column)] = 1;
      }
    local_coordinates_.clear();
    std::fill(block_index_.begin(), block_index_.end(), -1);
    for (int c = 0; c < static_cast<int>(n); ++c)
      if (in_block_[static_cast<std::size_t>(c)]) {
        block_index_[static_cast<std::size_t>(c)] = static_cast<int>(local_coordinates_.size());
        local_coordinates_.push_back(c);
      }
    if (local_coordinates_.empty()) return false;
    const auto size = static_cast<Eigen::Index>(local_coordinates_.size());
    // E's rows in B (all that correct() needs of it) and (S + E)_BB, both built column by
    // column in order: S's rows are sorted in each column and block_index keeps their order.
    local_change_.resize(size, newton.cols());
    local_change_.reserve(change_count);
    for (int column = 0; column < static_cast<int>(n); ++column) {
      local_change_.startVec(column);
      if (!changed_[static_cast<std::size_t>(column)]) continue;
      for (int at = column_starts[column]; at < column_starts[column + 1]; ++at) {
        const int row = block_index_[static_cast<std::size_t>(rows[at])];
        if (row < 0) continue;
        const double e = change_at(at);
        if (e != 0.0) local_change_.insertBack(row, column) = e;
      }
    }
    local_change_.finalize();
    block_matrix_.resize(size, size);
    block_matrix_.reserve(static_cast<Eigen::Index>(local_change_.nonZeros()));
    for (Eigen::Index b = 0; b < size; ++b) {
      const int column = local_coordinates_[static_cast<std::size_t>(b)];
      block_matrix_.startVec(b);
      for (int at = column_starts[column]; at < column_starts[column + 1]; ++at) {
        const int row = block_index_[static_cast<std::size_t>(rows[at])];
        if (row >= 0) block_matrix_.insertBack(row, b) = newton.valuePtr()[at] + change_at(at);
      }
    }
    block_matrix_.finalize();
    block_matrix_.makeCompressed();
    // The block's pattern is S's restricted to B: the same B, the same pattern.
    if (!solver_.analyzed() || local_coordinates_ != previous_coordinates_) {
      solver_ = KluSolver(KluOrdering::amd);
      solver_.analyze(block_matrix_);
      previous_coordinates_ = local_coordinates_;
    }
    ready_ = solver_.factorize(block_matrix_);  // singular: no correction this step
    ++statistics.local_factorizations;
    statistics.local_coordinates += size;
    return ready_;
  }

  /// delta = S^-1 r corrected on B towards (S + E)^-1 r: the remaining residual of the
  /// updated matrix, r - (S + E) delta = -E delta, solved with (S + E)_BB and added on B.
  void correct(Eigen::VectorXd& delta) {
    local_rhs_.noalias() = local_change_ * delta;  // local_change_ holds E's rows in B
    local_rhs_ = -local_rhs_;
    solver_.solve(local_rhs_);
    for (std::size_t k = 0; k < local_coordinates_.size(); ++k)
      delta[local_coordinates_[k]] += local_rhs_[static_cast<Eigen::Index>(k)];
  }

  /// A correction is ready for the current matrix.
  bool ready() const { return ready_; }
  /// The matrix it was made for changed: no correction until the next prepare().
  void invalidate() { ready_ = false; }

private:
  Eigen::VectorXd newton_diagonal_, local_rhs_;
  SparseMatrix local_change_;  // E restricted to the rows in B
  SparseMatrix block_matrix_;  // (S + E)_BB
  std::vector<char> in_block_, changed_;
  std::vector<int> block_index_, local_coordinates_, previous_coordinates_;
  KluSolver solver_{KluOrdering::amd};
  bool ready_ = false;
};

} // namespace fetire::integrate
