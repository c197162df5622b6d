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
    if (differences_x_.rows() != x.size()) {
      differences_x_.resize(x.size(), depth_);
      differences_f_.resize(x.size(), depth_);
      clear();
    }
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
    const Eigen::MatrixXd weighted = weight.asDiagonal() * differences_f_.leftCols(count_);
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(weighted);
    // Nearly dependent differences (an iteration that has stagnated) are dropped rather than
    // amplified: columns below 1e-8 of the largest pivot count as zero.
    qr.setThreshold(1e-8);
    const Eigen::VectorXd gamma = qr.solve(Eigen::VectorXd(weight.cwiseProduct(update)));
    update -= (differences_x_.leftCols(count_) + differences_f_.leftCols(count_)) * gamma;
  }

private:
  int depth_;
  int count_ = 0, next_ = 0;
  bool has_previous_ = false;
  Eigen::VectorXd previous_x_, previous_f_;
  Eigen::MatrixXd differences_x_, differences_f_;
};

} // namespace fetire::integrate
