#pragma once
/// \file
/// KluSolver: an RAII owner of SuiteSparse KLU [Davis and Palamadai Natarajan, Algorithm 907,
/// ACM TOMS 37(3), 2010] for square sparse systems A x = b whose pattern is analysed once
/// and whose values change, as the Newton matrices of an integrator do:
///
/// | call | KLU | cost |
/// |---|---|---|
/// | `analyze(pattern)` | `klu_analyze`: BTF (block triangular form), then a fill-reducing order of each block: AMD, or METIS nested dissection (below) | once per pattern |
/// | `factorize(values)`, the first time or after a fallback | `klu_factor`: partial pivoting (diagonal preferred), row scaling by the largest entry | full |
/// | `factorize(values)` afterwards | `klu_refactor`: the same pivot order, new values | no pivot search: 0.65 of `klu_factor` on the tire's pattern |
/// | `solve(b)` | `klu_solve`, in place | two triangular solves |
///
/// A refactorisation keeps the pivot order of the last full factorisation, which may not
/// suit the new values. It is checked, and replaced by a fresh `klu_factor` (with new
/// pivots, `full_factorizations()` counts it), when KLU reports a zero pivot, when the
/// crude reciprocal condition number `klu_rcond` (min |U_kk| / max |U_kk|) falls below
/// `min_rcond`, or when the reciprocal pivot growth `klu_rgrowth` (the largest entry of
/// the scaled matrix over the largest entry of U, column by column, the smallest ratio)
/// falls below `min_reciprocal_pivot_growth` (the checks cost O(nnz(A) + nnz(U)): 40 % of
/// a tridiagonal refactorisation, 4 % on the tire's pattern). SUNDIALS' SUNLinSol_KLU checks the
/// condition number only, and reports a failure where klu_refactor meets a zero pivot.
///
/// **Ordering.** KLU orders each block by AMD unless told otherwise. On the tire's Newton
/// matrices (a shell mesh closed around the wheel, thousands of coordinates) METIS nested
/// dissection of the pattern of A + A^T leaves fewer entries in the factors: on the bundled
/// tire's 8282-coordinate matrix 1.12 million against 1.21 million per factor, 4.3e8 against
/// 5.8e8 flops, a refactorisation of 0.17 s against 0.22 s. `KluOrdering::automatic` (the
/// default) takes METIS from `metis_min_size` coordinates on and AMD below, where the orders
/// hardly differ and METIS' own cost would show. METIS is called through CHOLMOD
/// (cholmod_metis on the symmetrised pattern), handed to KLU as its user ordering.
///
/// `factorize` returns false, with the reason in `last_error()`, for a matrix that KLU
/// finds singular (an exactly zero pivot even with fresh pivoting) or that has a non-finite
/// entry; the caller decides (an integrator shortens its step). The symbolic analysis is
/// kept; the next `factorize` starts afresh.
///
/// Not included by fetire/core.hpp: it needs SuiteSparse (libklu, linked into fetire::fetire
/// through SUNDIALS' KLU target, cmake/fetireDependencies.cmake). Used by
/// integrate/generalized_alpha.hpp, and for its ordering (`use_automatic_ordering`) by the
/// SUNDIALS solvers' KLU (integrate/sundials_common.hpp, solve/kinsol.hpp);
/// docs/theory/integrators.md compares it with Eigen's SparseLU on the tire's pattern.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <suitesparse/amd.h>
#include <suitesparse/cholmod.h>
#include <suitesparse/klu.h>

#include "fetire/core/error.hpp"
#include "fetire/core/sparse.hpp"

namespace fetire {

namespace detail {

/// METIS nested dissection (through CHOLMOD) of the pattern of B + B^T for a square block B
/// of order n (columns `column_starts`, rows `row_indices`), written to `permutation`
/// (permutation[k]: the k-th pivot's column). False when CHOLMOD fails.
inline bool metis_order(int n, const int* column_starts, const int* row_indices, int* permutation) {
  cholmod_common common;
  cholmod_start(&common);
  common.print = 0;
  cholmod_sparse* block = cholmod_allocate_sparse(n, n, column_starts[n], 1, 1, 0, CHOLMOD_PATTERN, &common);
  int ok = 0;
  if (block != nullptr) {
    std::copy(column_starts, column_starts + n + 1, static_cast<int*>(block->p));
    std::copy(row_indices, row_indices + column_starts[n], static_cast<int*>(block->i));
    cholmod_sparse* transposed = cholmod_transpose(block, 0, &common);
    cholmod_sparse* symmetric =
        transposed == nullptr ? nullptr : cholmod_add(block, transposed, nullptr, nullptr, 0, 0, &common);
    if (symmetric != nullptr) {
      symmetric->stype = 1;  // symmetric, upper part: cholmod_metis orders the graph of B + B^T
      ok = cholmod_metis(symmetric, nullptr, 0, 1, permutation, &common);
    }
    cholmod_free_sparse(&symmetric, &common);
    cholmod_free_sparse(&transposed, &common);
  }
  cholmod_free_sparse(&block, &common);
  cholmod_finish(&common);
  return ok != 0;
}

/// AMD of the pattern of B + B^T (amd_order symmetrises itself), as metis_order. False when
/// AMD fails (out of memory or an invalid pattern).
inline bool amd_order_of(int n, const int* column_starts, const int* row_indices, int* permutation) {
  const int status = amd_order(n, column_starts, row_indices, permutation, nullptr, nullptr);
  return status == AMD_OK || status == AMD_OK_BUT_JUMBLED;
}

/// METIS, or AMD where METIS fails (CHOLMOD out of memory, or a METIS error): the order
/// KluSolver and the SUNDIALS solvers' KLU use for large patterns.
inline bool fill_reducing_order(int n, const int* column_starts, const int* row_indices, int* permutation) {
  return metis_order(n, column_starts, row_indices, permutation) ||
         amd_order_of(n, column_starts, row_indices, permutation);
}

/// fill_reducing_order for KLU's 64-bit interface (klu_l_*, which SUNDIALS' SUNLinSol_KLU
/// uses with 64-bit indices): the pattern is copied to 32-bit indices (a KLU block of the
/// tire has far fewer than 2^31 entries). Returns 1 on success, 0 on failure, as KLU wants.
inline SuiteSparse_long fill_reducing_order_long(SuiteSparse_long n, SuiteSparse_long* column_starts,
                                                 SuiteSparse_long* row_indices, SuiteSparse_long* permutation,
                                                 klu_l_common*) {
  if (n < 0 || column_starts[n] > static_cast<SuiteSparse_long>(std::numeric_limits<int>::max())) return 0;
  const std::vector<int> starts(column_starts, column_starts + n + 1);
  const std::vector<int> rows(row_indices, row_indices + column_starts[n]);
  std::vector<int> order(static_cast<std::size_t>(n));
  if (!fill_reducing_order(static_cast<int>(n), starts.data(), rows.data(), order.data())) return 0;
  std::copy(order.begin(), order.end(), permutation);
  return 1;
}

} // namespace detail

/// The fill-reducing order of KluSolver (file comment, "Ordering").
enum class KluOrdering {
  automatic,  ///< METIS from KluSolver::metis_min_size coordinates on, AMD below
  amd,        ///< approximate minimum degree (KLU's default)
  metis,      ///< METIS nested dissection of the pattern of A + A^T
};

/// Sparse LU by KLU on a fixed pattern (see the file comment). Move-only.
class KluSolver {
public:

  /// A refactorisation whose crude reciprocal condition number (klu_rcond) is below this is
  /// redone with fresh pivots.
  static constexpr double min_rcond = 1e-14;
  /// A refactorisation whose reciprocal pivot growth (klu_rgrowth) is below this is redone
  /// with fresh pivots: the old pivot order would cost about -log10 of it in digits.
  static constexpr double min_reciprocal_pivot_growth = 1e-8;

  /// Patterns of at least this order are ordered by METIS under KluOrdering::automatic.
  static constexpr int metis_min_size = 2000;

  /// KLU's default controls (klu_defaults: BTF on, pivot tolerance 0.001, row scaling by the
  /// largest entry, stop at the first zero pivot) with the given fill-reducing order.
  explicit KluSolver(KluOrdering ordering = KluOrdering::automatic) noexcept : ordering_(ordering) {
    klu_defaults(&common_);
  }

  KluSolver(const KluSolver&) = delete;
  KluSolver& operator=(const KluSolver&) = delete;
  KluSolver(KluSolver&& other) noexcept : KluSolver() { swap(other); }  // other: as new
  KluSolver& operator=(KluSolver&& other) noexcept {
    if (this != &other) {
      KluSolver gone(std::move(other));  // other's state comes here, ours is freed with `gone`
      swap(gone);
    }
    return *this;
  }
  ~KluSolver() { release(); }

  /// Orders `pattern` (klu_analyze) and keeps a copy of it; the values are not used. Forgets
  /// any factorisation.
  /// \param pattern square, compressed (Eigen's makeCompressed), at most 2^31 - 1 entries
  /// \throws ArgumentError for a matrix that is not square or not compressed;
  ///         std::bad_alloc when KLU runs out of memory; Error for another KLU failure.
  void analyze(const SparseMatrix& pattern) {
    require_argument(pattern.rows() == pattern.cols(), "KluSolver::analyze: pattern.rows()", pattern.rows(),
                     "a square matrix (" + std::to_string(pattern.cols()) + " columns)");
    require_argument(pattern.isCompressed(), "KluSolver::analyze: pattern.isCompressed()", false,
                     "a compressed matrix (call makeCompressed())");
    release();
    n_ = static_cast<int>(pattern.cols());
    const int nonzeros = static_cast<int>(pattern.nonZeros());
    column_starts_.assign(pattern.outerIndexPtr(), pattern.outerIndexPtr() + n_ + 1);
    row_indices_.assign(pattern.innerIndexPtr(), pattern.innerIndexPtr() + nonzeros);
    analyzed_ = true;
    if (n_ == 0) return;  // nothing to order; factorize and solve are trivial
    metis_ordered_ = ordering_ == KluOrdering::metis || (ordering_ == KluOrdering::automatic && n_ >= metis_min_size);
    common_.ordering = metis_ordered_ ? 3 : 0;  // 3: the user ordering, 0: AMD
    common_.user_order = metis_ordered_ ? &metis_order : nullptr;
    symbolic_ = klu_analyze(n_, column_starts_.data(), row_indices_.data(), &common_);
    if (symbolic_ == nullptr) {
      analyzed_ = false;
      check_status("klu_analyze");
      throw Error("KluSolver::analyze: klu_analyze failed (" + status_name(common_.status) + ")");
    }
  }

  /// Analyses the same pattern as `analysed` with its ordering (klu_analyze_given with its
  /// final permutations P and Q: no fill-reducing ordering is computed again), so that several
  /// solvers for matrices of one pattern order it once. Forgets any factorisation.
  /// \throws ArgumentError when `analysed` has not been analysed; as analyze otherwise.
  void analyze_like(const KluSolver& analysed) {
    require_argument(analysed.analyzed_, "KluSolver::analyze_like: analysed.analyzed()", false,
                     "a solver that has analysed its pattern");
    release();
    n_ = analysed.n_;
    column_starts_ = analysed.column_starts_;
    row_indices_ = analysed.row_indices_;
    ordering_ = analysed.ordering_;
    metis_ordered_ = analysed.metis_ordered_;
    analyzed_ = true;
    if (n_ == 0) return;
    symbolic_ = klu_analyze_given(n_, column_starts_.data(), row_indices_.data(), analysed.symbolic_->P,
                                  analysed.symbolic_->Q, &common_);
    if (symbolic_ == nullptr) {
      analyzed_ = false;
      check_status("klu_analyze_given");
      throw Error("KluSolver::analyze_like: klu_analyze_given failed (" + status_name(common_.status) + ")");
    }
  }

  /// Factorises `values` (klu_factor the first time, klu_refactor with the same pivot order
  /// later, with the checks and the fallback of the file comment).
  /// \param values the analysed pattern exactly (same size, column starts and row indices)
  /// \return true when a factorisation is ready for solve(); false for a singular matrix or
  ///         a non-finite entry, with the reason in last_error() (no factorisation is kept)
  /// \throws ArgumentError before analyze() or for another pattern; std::bad_alloc when KLU
  ///         runs out of memory; Error for another KLU failure.
  bool factorize(const SparseMatrix& values) {
    check_values(values);
    error_.clear();
    factorized_ = false;
    if (n_ == 0) return factorized_ = true;
    double* x = const_cast<double*>(values.valuePtr());  // KLU's interface is not const; it reads only
    for (int k = 0; k < static_cast<int>(row_indices_.size()); ++k)
      if (!std::isfinite(x[k])) {
        const int column = static_cast<int>(
            std::upper_bound(column_starts_.begin(), column_starts_.end(), k) - column_starts_.begin() - 1);
        error_ = "non-finite entry " + std::to_string(x[k]) + " at row " + std::to_string(row_indices_[k]) +
                 ", column " + std::to_string(column);
        free_numeric();
        return false;
      }
    if (numeric_ != nullptr) {
      const bool refactored = klu_refactor(column_starts_.data(), row_indices_.data(), x, symbolic_, numeric_,
                                           &common_) != 0;
      if (!refactored) check_status("klu_refactor");  // throws unless a zero pivot (KLU_SINGULAR)
      if (refactored && good_pivots(x)) {
        ++refactorizations_;
        return factorized_ = true;
      }
      free_numeric();  // the old pivot order does not suit these values: pivot afresh
    }
    numeric_ = klu_factor(column_starts_.data(), row_indices_.data(), x, symbolic_, &common_);
    ++full_factorizations_;
    if (numeric_ == nullptr) {
      check_status("klu_factor");
      error_ = "KLU: singular, zero pivot in column " + std::to_string(common_.singular_col) + " of " +
               std::to_string(n_);
      return false;
    }
    klu_rcond(symbolic_, numeric_, &common_);
    klu_rgrowth(column_starts_.data(), row_indices_.data(), x, symbolic_, numeric_, &common_);
    return factorized_ = true;
  }

  /// Solves A x = b in place with the last factorisation (klu_solve).
  /// \param b_in_x_out n entries: b on entry, x on return
  /// \throws ArgumentError for a wrong size or without a factorisation (factorize() false
  ///         or not called); Error when KLU fails.
  void solve(Eigen::Ref<Eigen::VectorXd> b_in_x_out) {
    if (!factorized_)  // the message only on failure: solve() is called in every Newton iteration
      require_argument(false, "KluSolver::solve: factorized()", factorized_,
                       "a successful factorize() before solve()" + (error_.empty() ? "" : " (last: " + error_ + ")"));
    if (b_in_x_out.size() != n_)
      require_argument(false, "KluSolver::solve: b.size()", b_in_x_out.size(), std::to_string(n_));
    if (n_ == 0) return;
    if (klu_solve(symbolic_, numeric_, n_, 1, b_in_x_out.data(), &common_) == 0)
      throw Error("KluSolver::solve: klu_solve failed (" + status_name(common_.status) + ")");
  }

  /// True when the last analyze() ordered by METIS, false for AMD.
  bool metis_ordered() const { return metis_ordered_; }
  /// Why the last factorize() returned false (empty after a success).
  std::string last_error() const { return error_; }
  bool analyzed() const { return analyzed_; }
  /// True when solve() may be called: the last factorize() succeeded.
  bool factorized() const { return factorized_; }
  /// The order n of the analysed pattern.
  Eigen::Index size() const { return n_; }
  /// klu_factor calls (the first factorisation and every fallback from a refactorisation).
  long long full_factorizations() const { return full_factorizations_; }
  /// Accepted klu_refactor calls (the same pivot order as the last klu_factor).
  long long refactorizations() const { return refactorizations_; }
  /// Entries of the factors of the last factorisation: L and U with their diagonals, and
  /// the off-diagonal blocks of the block triangular form; 0 without a factorisation.
  long long factor_nonzeros() const {
    if (numeric_ == nullptr) return 0;
    return static_cast<long long>(numeric_->lnz) + numeric_->unz + numeric_->nzoff;
  }
  /// min |U_kk| / max |U_kk| of the last factorisation (klu_rcond), 1 for n = 0.
  double rcond() const { return n_ == 0 ? 1.0 : common_.rcond; }
  /// Reciprocal pivot growth of the last factorisation (klu_rgrowth), 1 for n = 0.
  double reciprocal_pivot_growth() const { return n_ == 0 ? 1.0 : common_.rgrowth; }

private:
  void check_values(const SparseMatrix& values) const {
    require_argument(analyzed_, "KluSolver::factorize: analyzed()", analyzed_, "analyze() before factorize()");
    const auto equal = [](const int* a, const std::vector<int>& b) {
      return b.empty() || std::memcmp(a, b.data(), sizeof(int) * b.size()) == 0;
    };
    const bool same = values.rows() == n_ && values.cols() == n_ && values.isCompressed() &&
                      values.nonZeros() == static_cast<Eigen::Index>(row_indices_.size()) &&
                      equal(values.outerIndexPtr(), column_starts_) && equal(values.innerIndexPtr(), row_indices_);
    if (!same)
      throw ArgumentError("KluSolver::factorize: values (" + std::to_string(values.rows()) + " x " +
                          std::to_string(values.cols()) + ", " + std::to_string(values.nonZeros()) +
                          " entries): expected the compressed pattern given to analyze() (" + std::to_string(n_) +
                          " x " + std::to_string(n_) + ", " + std::to_string(row_indices_.size()) + " entries)");
  }

  /// The refactorisation's checks: condition estimate and pivot growth (file comment).
  bool good_pivots(double* x) {
    if (klu_rcond(symbolic_, numeric_, &common_) == 0 || !(common_.rcond >= min_rcond)) return false;
    if (klu_rgrowth(column_starts_.data(), row_indices_.data(), x, symbolic_, numeric_, &common_) == 0) return false;
    return common_.rgrowth >= min_reciprocal_pivot_growth;
  }

  /// KLU's user ordering (detail::fill_reducing_order): 1 on success, 0 when both METIS and
  /// AMD fail (KLU then fails the analysis). KLU needs a non-zero value only, and sizes its
  /// factors from `initmem` itself.
  static int metis_order(int n, int* column_starts, int* row_indices, int* permutation, klu_common*) {
    return detail::fill_reducing_order(n, column_starts, row_indices, permutation) ? 1 : 0;
  }

  /// Throws for KLU's errors (negative status); returns for KLU_OK and KLU_SINGULAR.
  void check_status(const char* call) const {
    if (common_.status == KLU_OUT_OF_MEMORY) throw std::bad_alloc();
    if (common_.status < 0)
      throw Error(std::string("KluSolver: ") + call + " failed (" + status_name(common_.status) + ") on a " +
                  std::to_string(n_) + " x " + std::to_string(n_) + " matrix with " +
                  std::to_string(row_indices_.size()) + " entries");
  }

  static std::string status_name(int status) {
    switch (status) {
      case KLU_OK: return "KLU_OK";
      case KLU_SINGULAR: return "KLU_SINGULAR";
      case KLU_OUT_OF_MEMORY: return "KLU_OUT_OF_MEMORY";
      case KLU_INVALID: return "KLU_INVALID: the pattern is not a valid compressed column matrix";
      case KLU_TOO_LARGE: return "KLU_TOO_LARGE: integer overflow";
      default: return "status " + std::to_string(status);
    }
  }

  void free_numeric() {
    if (numeric_ != nullptr) klu_free_numeric(&numeric_, &common_);
    factorized_ = false;
  }

  void release() {
    free_numeric();
    if (symbolic_ != nullptr) klu_free_symbolic(&symbolic_, &common_);
    analyzed_ = false;
  }

  void swap(KluSolver& other) noexcept {
    std::swap(common_, other.common_);
    std::swap(symbolic_, other.symbolic_);
    std::swap(numeric_, other.numeric_);
    column_starts_.swap(other.column_starts_);
    row_indices_.swap(other.row_indices_);
    std::swap(n_, other.n_);
    std::swap(analyzed_, other.analyzed_);
    std::swap(factorized_, other.factorized_);
    std::swap(ordering_, other.ordering_);
    std::swap(metis_ordered_, other.metis_ordered_);
    std::swap(full_factorizations_, other.full_factorizations_);
    std::swap(refactorizations_, other.refactorizations_);
    error_.swap(other.error_);
  }

  klu_common common_{};
  klu_symbolic* symbolic_ = nullptr;
  klu_numeric* numeric_ = nullptr;
  std::vector<int> column_starts_, row_indices_;  // the analysed pattern (KLU takes non-const int*)
  int n_ = 0;
  bool analyzed_ = false, factorized_ = false;
  KluOrdering ordering_ = KluOrdering::automatic;
  bool metis_ordered_ = false;
  long long full_factorizations_ = 0, refactorizations_ = 0;
  std::string error_;
};

/// Makes a KLU of the 64-bit interface order as KluSolver does under KluOrdering::automatic:
/// METIS (AMD where METIS fails) from KluSolver::metis_min_size coordinates on, AMD below.
/// For SUNDIALS' SUNLinSol_KLU (its klu_l_common from SUNLinSol_KLUGetCommon), before its
/// first factorisation: SUNLinSol_KLUSetOrdering offers AMD, COLAMD and the natural order only.
inline void use_automatic_ordering(klu_l_common& common, SuiteSparse_long n) {
  const bool metis = n >= KluSolver::metis_min_size;
  common.ordering = metis ? 3 : 0;  // 3: the user ordering, 0: AMD
  common.user_order = metis ? &detail::fill_reducing_order_long : nullptr;
}

} // namespace fetire
