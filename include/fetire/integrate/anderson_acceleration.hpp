#pragma once
/// \file
/// AndersonAcceleration: Anderson mixing of a fixed-point iteration x_{k+1} = x_k + f_k, the
/// form a Newton iteration with a kept (stale) matrix takes (f_k = -S^-1 r(x_k)). With the
/// differences of the last m iterates and corrections,
///     dX = [x_k - x_{k-1}, ...],  dF = [f_k - f_{k-1}, ...],
///     gamma = argmin || W (f_k - dF gamma) ||,   x_{k+1} = x_k + f_k - (dX + dF) gamma
/// (Walker and Ni 2011, "Anderson acceleration for fixed-point iterations", SIAM J. Numer.
/// Anal. 49(4), with mixing parameter 1). For a linear residual it is essentially GMRES
/// preconditioned by S (shown there): the components of the error that a stale
/// matrix leaves to contract slowly are removed from the corrections already computed,
/// without any extra residual or solve. docs/theory/integrators.md "Anderson acceleration".

#include <algorithm>
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

namespace fetire::integrate {

class AndersonAcceleration {
public:
  /// \param depth the number m of earlier corrections combined (0: the plain iteration)
  explicit AndersonAcceleration(int depth) : depth_(std::max(depth, 0)) {}

  /// Forgets the history (a new matrix, a new step).
  void clear() {
    count_ = 0;
    next_ = 0;
    has_previous_ = false;
  }

  /// Replaces the plain correction `update` (f_k, taken at the iterate x) by the accelerated
  /// one x_{k+1} - x_k. `weight` scales each coordinate in the least-squares problem (the
  /// iteration's error norm).
  template <typename = void>  // compiled only where it is used (docs/architecture.md)
  void accelerate(const Eigen::VectorXd& x, const Eigen::VectorXd& weight, Eigen::VectorXd& update) {
    if (depth_ == 0) return;
    if (differences_x_.rows() != x.size()) size_workspaces(x.size());
    if (has_previous_) {
      differences_x_.col(next_) = x - previous_x_;
      differences_f_.col(next_) = update - previous_f_;
      next_ = (next_ + 1) % depth_;
      count_ = std::min(count_ + 1, depth_);
    }
    previous_x_ = x;
    previous_f_ = update;
    has_previous_ = true;
    if (count_ == 0) return;
    // gamma = argmin || W (f_k - dF gamma) || by column-pivoted Householder QR, one
    // decomposition per history length (sized once: no allocation in the step loop).
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr = decompositions_[static_cast<std::size_t>(count_ - 1)];
    qr.compute(weight.asDiagonal() * differences_f_.leftCols(count_));
    right_side_ = weight.cwiseProduct(update);
    // The least-squares solution as Eigen's ColPivHouseholderQR::solve computes it (Q^T b,
    // then R on its nonzero pivots, then the column permutation), written out so that it
    // needs no temporary. Eigen drops pivots below machine precision only
    // (nonzeroPivots()): nearly dependent differences of a stagnated iteration are kept.
    const Eigen::Index pivots = qr.nonzeroPivots();
    Eigen::VectorBlock<Eigen::VectorXd> gamma = solution_.head(count_);
    if (pivots == 0) {
      gamma.setZero();
    } else {
      // Q^T b: the reflectors H_0 .. H_{pivots-1} in turn (HouseholderSequence::applyThisOnTheLeft).
      for (Eigen::Index k = 0; k < pivots; ++k) {
        const Eigen::Index rows = x.size() - k;
        Eigen::Block<Eigen::VectorXd, Eigen::Dynamic, Eigen::Dynamic> part(right_side_, k, 0, rows, 1);
        const Eigen::Block<const Eigen::MatrixXd, Eigen::Dynamic, 1> essential(qr.matrixQR(), k + 1, k, rows - 1, 1);
        apply_reflector(part, essential, qr.hCoeffs().coeff(k));
      }
      qr.matrixQR().topLeftCorner(pivots, pivots).template triangularView<Eigen::Upper>().solveInPlace(
          right_side_.head(pivots));
      const auto& permutation = qr.colsPermutation().indices();
      for (Eigen::Index i = 0; i < pivots; ++i) gamma(permutation(i)) = right_side_(i);
      for (Eigen::Index i = pivots; i < count_; ++i) gamma(permutation(i)) = 0.0;
    }
    combined_.leftCols(count_) = differences_x_.leftCols(count_) + differences_f_.leftCols(count_);
    update.noalias() -= combined_.leftCols(count_) * gamma;
  }

private:
  int depth_;
  int count_ = 0, next_ = 0;
  bool has_previous_ = false;
  Eigen::VectorXd previous_x_, previous_f_, right_side_, solution_, scaled_essential_;
  Eigen::MatrixXd differences_x_, differences_f_, combined_;
  std::vector<Eigen::ColPivHouseholderQR<Eigen::MatrixXd>> decompositions_;  // [c - 1]: for c columns

  /// part <- (I - tau v v^T) part, v = (1, essential): MatrixBase::applyHouseholderOnTheLeft
  /// with the same operations in the same order (so the same rounding), but tau v kept in a
  /// workspace instead of a temporary.
  template <typename Part, typename Essential>
  void apply_reflector(Part& part, const Essential& essential, double tau) {
    if (part.rows() == 1) {
      part *= 1.0 - tau;
      return;
    }
    if (tau == 0.0) return;
    Eigen::Block<Part, Eigen::Dynamic, Eigen::Dynamic> bottom(part, 1, 0, part.rows() - 1, 1);
    double projection = (essential.adjoint() * bottom).value();  // v^T part, then + part_0
    projection += part(0, 0);
    part(0, 0) -= tau * projection;
    auto scaled = scaled_essential_.head(part.rows() - 1);
    scaled = tau * essential;
    bottom.noalias() -= projection * scaled;
  }

  void size_workspaces(Eigen::Index n) {
    differences_x_.resize(n, depth_);
    differences_f_.resize(n, depth_);
    combined_.resize(n, depth_);
    right_side_.resize(n);
    scaled_essential_.resize(n);
    solution_.resize(depth_);
    decompositions_.clear();
    decompositions_.reserve(static_cast<std::size_t>(depth_));
    for (int c = 1; c <= depth_; ++c) decompositions_.emplace_back(n, c);
  }
};

} // namespace fetire::integrate
