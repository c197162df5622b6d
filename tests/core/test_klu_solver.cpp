// The KLU wrapper (core/klu_solver.hpp): solves against dense LU, refactorisation on the same
// pattern and its fallback to fresh pivots, singular and non-finite matrices, misuse.
#include "fetire/core/klu_solver.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "../support/require_argument_error.hpp"
#include "fetire/core/error.hpp"

namespace {

using fetire::KluSolver;
using fetire::SparseMatrix;

static_assert(!std::is_copy_constructible_v<KluSolver> && !std::is_copy_assignable_v<KluSolver>);
static_assert(std::is_nothrow_move_constructible_v<KluSolver> && std::is_nothrow_move_assignable_v<KluSolver>);

/// A random unsymmetric pattern (the diagonal, a band, and about 5 % of the other entries,
/// (i, j) without (j, i) as often as not); values uniform in [-1, 1] with a diagonal that
/// is not dominant, so pivoting matters.
SparseMatrix random_pattern(int n, std::mt19937& random) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Eigen::Triplet<double, int>> entries;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i == j || j == i + 1 || uniform(random) > 0.9) entries.emplace_back(i, j, 0.0);
  SparseMatrix a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  a.makeCompressed();
  return a;
}

/// New values on a's pattern.
void randomise(SparseMatrix& a, std::mt19937& random) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int k = 0; k < a.nonZeros(); ++k) a.valuePtr()[k] = uniform(random);
}

/// The 2 x 2 matrix [[a, b], [c, d]] with all four entries in the pattern.
SparseMatrix two_by_two(double a, double b, double c, double d) {
  Eigen::Matrix2d m;
  m << a, b, c, d;
  SparseMatrix s = m.sparseView(0.0, 0.0);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) s.coeffRef(i, j) = m(i, j);  // keep explicit zeros
  s.makeCompressed();
  return s;
}

/// KLU's solution of a x = b (a factorised), b random.
double relative_error_against_dense(KluSolver& solver, const SparseMatrix& a, std::mt19937& random) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd b(a.rows());
  for (auto& x : b) x = uniform(random);
  const Eigen::VectorXd dense = Eigen::MatrixXd(a).partialPivLu().solve(b);
  Eigen::VectorXd x = b;
  solver.solve(x);
  return (x - dense).norm() / dense.norm();
}

} // namespace

TEST_CASE("KLU solves random sparse unsymmetric systems as a dense LU does, and refactorises new values on the same "
          "pattern",
          "[core][fast]") {
  std::mt19937 random(11);
  const int n = GENERATE(1, 7, 120);
  SparseMatrix a = random_pattern(n, random);
  KluSolver solver;
  solver.analyze(a);
  CHECK(solver.analyzed());
  CHECK_FALSE(solver.factorized());
  CHECK(solver.size() == n);
  const SparseMatrix base = [&] {
    SparseMatrix b = a;
    randomise(b, random);
    return b;
  }();
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int round = 0; round < 8; ++round) {
    // Rounds 0-3: values near the first ones (the pivot order suits them); 4-7: new values.
    if (round < 4)
      for (int k = 0; k < a.nonZeros(); ++k) a.valuePtr()[k] = base.valuePtr()[k] * (1.0 + 0.1 * uniform(random));
    else
      randomise(a, random);
    const double cond = 1.0 / Eigen::MatrixXd(a).partialPivLu().rcond();
    REQUIRE(solver.factorize(a));
    CHECK(solver.factorized());
    CHECK(solver.last_error().empty());
    const double error = relative_error_against_dense(solver, a, random);
    INFO("n = " << n << ", round " << round << ": condition ~" << cond << ", relative difference " << error
                << ", rcond " << solver.rcond() << ", reciprocal pivot growth " << solver.reciprocal_pivot_growth());
    CHECK(error < 1e-13 * cond);
    CHECK(solver.rcond() > 0.0);
    CHECK(solver.factor_nonzeros() >= a.nonZeros());  // no entry of a is dropped from its factors
    if (round == 3) CHECK(solver.full_factorizations() == 1);  // three refactorisations with its pivots
  }
  CHECK(solver.full_factorizations() + solver.refactorizations() == 8);
}

TEST_CASE("a solver analysed like another (analyze_like) takes its ordering: the same factors and solutions",
          "[core][fast]") {
  std::mt19937 random(5);
  // 120 random (AMD) and a 50 x 50 grid's five-point pattern (METIS, from
  // KluSolver::metis_min_size on), diagonally dominant there.
  for (const int n : {120, 2500}) {
    SparseMatrix a;
    if (n < KluSolver::metis_min_size) {
      a = random_pattern(n, random);
      randomise(a, random);
    } else {
      std::vector<Eigen::Triplet<double, int>> entries;
      std::uniform_real_distribution<double> uniform(-1.0, 1.0);
      for (int i = 0; i < 50; ++i)
        for (int j = 0; j < 50; ++j) {
          const int k = 50 * i + j;
          entries.emplace_back(k, k, 5.0);
          if (i > 0) entries.emplace_back(k, k - 50, uniform(random));
          if (i < 49) entries.emplace_back(k, k + 50, uniform(random));
          if (j > 0) entries.emplace_back(k, k - 1, uniform(random));
          if (j < 49) entries.emplace_back(k, k + 1, uniform(random));
        }
      a.resize(n, n);
      a.setFromTriplets(entries.begin(), entries.end());
      a.makeCompressed();
    }
    KluSolver first;
    first.analyze(a);
    REQUIRE(first.factorize(a));
    KluSolver second;
    second.analyze_like(first);
    CHECK(second.analyzed());
    CHECK(second.metis_ordered() == (n >= KluSolver::metis_min_size));
    CHECK(first.metis_ordered() == second.metis_ordered());
    REQUIRE(second.factorize(a));
    CHECK(second.factor_nonzeros() == first.factor_nonzeros());
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    Eigen::VectorXd b(n);
    for (auto& x : b) x = uniform(random);
    Eigen::VectorXd x_first = b, x_second = b;
    first.solve(x_first);
    second.solve(x_second);
    CHECK((x_first - x_second).cwiseAbs().maxCoeff() == 0.0);
  }
  KluSolver fresh, other;
  fetire::test::require_argument_error([&] { other.analyze_like(fresh); }, {"analyze_like", "analysed"});
}

TEST_CASE("a refactorisation whose pivot order does not suit the new values is redone with fresh pivots",
          "[core][fast]") {
  std::mt19937 random(5);
  KluSolver solver;
  solver.analyze(two_by_two(1.0, 0.0, 0.0, 1.0));
  REQUIRE(solver.factorize(two_by_two(2.0, 0.5, 0.5, 2.0)));  // diagonal pivots
  REQUIRE(solver.factorize(two_by_two(3.0, 1.0, -1.0, 2.0)));  // they still suit
  CHECK(solver.full_factorizations() == 1);
  CHECK(solver.refactorizations() == 1);
  // A zero first pivot in the old order (klu_refactor reports KLU_SINGULAR): fresh pivots.
  const SparseMatrix swap = two_by_two(0.0, 1.0, 1.0, 0.0);
  REQUIRE(solver.factorize(swap));
  CHECK(solver.full_factorizations() == 2);
  CHECK(relative_error_against_dense(solver, swap, random) < 1e-15);
  // After that, the order of the swap: a tiny pivot there would grow the factors by 1e20.
  const SparseMatrix tiny = two_by_two(1.0, 1.0, 1.0, 1e-20);
  REQUIRE(solver.factorize(tiny));
  CHECK(solver.full_factorizations() == 2);  // the swap's order suits this one
  const SparseMatrix grow = two_by_two(1.0, 1.0, 1e-20, 1.0);
  REQUIRE(solver.factorize(grow));
  CHECK(solver.full_factorizations() == 3);
  CHECK(solver.reciprocal_pivot_growth() > 0.1);
  CHECK(relative_error_against_dense(solver, grow, random) < 1e-15);
}

TEST_CASE("a singular or non-finite matrix is not factorised: false, with the reason", "[core][fast]") {
  KluSolver solver;
  solver.analyze(two_by_two(1.0, 2.0, 2.0, 4.0));
  CHECK_FALSE(solver.factorize(two_by_two(1.0, 2.0, 2.0, 4.0)));  // rank 1
  CHECK_FALSE(solver.factorized());
  INFO(solver.last_error());
  CHECK(solver.last_error().find("singular") != std::string::npos);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(2);
  fetire::test::require_argument_error([&] { solver.solve(b); }, {"factorized()", "singular"});
  // It recovers with regular values, and a singular matrix after a good one also fails.
  REQUIRE(solver.factorize(two_by_two(1.0, 2.0, 3.0, 4.0)));
  solver.solve(b);
  CHECK((b - Eigen::Vector2d(-1.0, 1.0)).norm() < 1e-15);
  CHECK_FALSE(solver.factorize(two_by_two(0.0, 0.0, 3.0, 4.0)));
  CHECK(solver.last_error().find("singular") != std::string::npos);
  CHECK_FALSE(solver.factorize(two_by_two(1.0, std::nan(""), 3.0, 4.0)));
  CHECK(solver.last_error().find("non-finite entry nan at row 0, column 1") != std::string::npos);
  REQUIRE(solver.factorize(two_by_two(1.0, 2.0, 3.0, 4.0)));

  // Structurally singular: an empty column.
  SparseMatrix empty_column(3, 3);
  empty_column.insert(0, 0) = 1.0;
  empty_column.insert(1, 0) = 1.0;
  empty_column.insert(2, 2) = 1.0;
  empty_column.makeCompressed();
  KluSolver structural;
  structural.analyze(empty_column);
  CHECK_FALSE(structural.factorize(empty_column));
  CHECK(structural.last_error().find("singular") != std::string::npos);
}

TEST_CASE("KluSolver refuses misuse: a matrix that is not square or not compressed, another pattern, a wrong "
          "size, solve before factorize",
          "[core][fast]") {
  KluSolver solver;
  fetire::test::require_argument_error([&] { solver.factorize(two_by_two(1, 0, 0, 1)); }, {"analyze()"});
  SparseMatrix wide(2, 3);
  wide.insert(0, 0) = 1.0;
  wide.makeCompressed();
  fetire::test::require_argument_error([&] { solver.analyze(wide); }, {"square", "2"});
  SparseMatrix loose(2, 2);
  loose.reserve(Eigen::VectorXi::Constant(2, 2));
  loose.insert(0, 0) = 1.0;
  fetire::test::require_argument_error([&] { solver.analyze(loose); }, {"compressed"});

  SparseMatrix diagonal(2, 2);
  diagonal.insert(0, 0) = 1.0;
  diagonal.insert(1, 1) = 2.0;
  diagonal.makeCompressed();
  solver.analyze(diagonal);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(2);
  fetire::test::require_argument_error([&] { solver.solve(b); }, {"factorized()"});
  fetire::test::require_argument_error([&] { solver.factorize(two_by_two(1, 0, 0, 1)); },
                                       {"4 entries", "expected the compressed pattern given to analyze()",
                                        "2 entries"});
  REQUIRE(solver.factorize(diagonal));
  Eigen::VectorXd three = Eigen::VectorXd::Ones(3);
  fetire::test::require_argument_error([&] { solver.solve(three); }, {"b.size()", "3", "2"});
  solver.solve(b);
  CHECK(b[1] == 0.5);
}

TEST_CASE("a moved KluSolver keeps its factorisation, the moved-from one can analyse anew, n = 0 is trivial",
          "[core][fast]") {
  SparseMatrix diagonal(2, 2);
  diagonal.insert(0, 0) = 4.0;
  diagonal.insert(1, 1) = 2.0;
  diagonal.makeCompressed();
  KluSolver first;
  first.analyze(diagonal);
  REQUIRE(first.factorize(diagonal));
  KluSolver second(std::move(first));
  Eigen::VectorXd b = Eigen::VectorXd::Ones(2);
  second.solve(b);
  CHECK(b == Eigen::Vector2d(0.25, 0.5));
  CHECK(second.full_factorizations() == 1);
  CHECK_FALSE(first.analyzed());  // NOLINT(bugprone-use-after-move): a moved-from solver is as new
  first.analyze(two_by_two(1, 2, 3, 4));
  REQUIRE(first.factorize(two_by_two(1, 2, 3, 4)));
  first = std::move(second);
  b.setOnes();
  first.solve(b);
  CHECK(b == Eigen::Vector2d(0.25, 0.5));

  KluSolver none;
  none.analyze(SparseMatrix(0, 0));
  REQUIRE(none.factorize(SparseMatrix(0, 0)));
  Eigen::VectorXd nothing(0);
  none.solve(nothing);
  CHECK(none.rcond() == 1.0);
}

namespace {
/// The pattern of a shell-like mesh closed on itself: an nx x ny grid of nodes, periodic in x
/// (a ring, as the tire's mesh), `dofs` coordinates per node, every coordinate of a node
/// coupled to those of its eight neighbours; values random with a dominant diagonal.
SparseMatrix ring_mesh_matrix(int nx, int ny, int dofs, std::mt19937& random) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Eigen::Triplet<double, int>> entries;
  const auto node = [&](int i, int j) { return ((i + nx) % nx) * ny + j; };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj) {
          if (j + dj < 0 || j + dj >= ny) continue;
          for (int a = 0; a < dofs; ++a)
            for (int b = 0; b < dofs; ++b) {
              const int row = dofs * node(i, j) + a, column = dofs * node(i + di, j + dj) + b;
              entries.emplace_back(row, column, row == column ? 100.0 : uniform(random));
            }
        }
  SparseMatrix m(dofs * nx * ny, dofs * nx * ny);
  m.setFromTriplets(entries.begin(), entries.end());
  m.makeCompressed();
  return m;
}
} // namespace

TEST_CASE("KLU orders by METIS nested dissection from metis_min_size coordinates on (automatic) or when asked, by "
          "AMD below or when asked, and the solutions agree",
          "[core][fast]") {
  std::mt19937 random(5);
  // 60 x 8 nodes x 6 coordinates = 2880 >= metis_min_size: a ring like the tire's mesh.
  const SparseMatrix ring = ring_mesh_matrix(60, 8, 6, random);
  REQUIRE(ring.rows() >= KluSolver::metis_min_size);
  Eigen::VectorXd b(ring.rows());
  for (auto& x : b) x = std::uniform_real_distribution<double>(-1.0, 1.0)(random);

  KluSolver automatic, amd(fetire::KluOrdering::amd), metis(fetire::KluOrdering::metis);
  Eigen::VectorXd x_automatic = b, x_amd = b, x_metis = b;
  for (auto [solver, x] : {std::pair{&automatic, &x_automatic}, std::pair{&amd, &x_amd}, std::pair{&metis, &x_metis}}) {
    solver->analyze(ring);
    REQUIRE(solver->factorize(ring));
    solver->solve(*x);
    CHECK((ring * *x - b).norm() <= 1e-13 * b.norm());
  }
  CHECK(automatic.metis_ordered());
  CHECK_FALSE(amd.metis_ordered());
  CHECK(metis.metis_ordered());
  CHECK((x_amd - x_metis).norm() <= 1e-12 * x_amd.norm());
  INFO("factor entries: AMD " << amd.factor_nonzeros() << ", METIS " << metis.factor_nonzeros());
  CHECK(automatic.factor_nonzeros() == metis.factor_nonzeros());

  // Below the threshold automatic is AMD; METIS on request orders small patterns too, a
  // diagonal one (a graph without edges) included.
  std::mt19937 small_random(2);
  SparseMatrix small = random_pattern(120, small_random);
  randomise(small, small_random);
  KluSolver small_automatic, small_metis(fetire::KluOrdering::metis);
  small_automatic.analyze(small);
  CHECK_FALSE(small_automatic.metis_ordered());
  small_metis.analyze(small);
  CHECK(small_metis.metis_ordered());
  REQUIRE(small_metis.factorize(small));
  CHECK(relative_error_against_dense(small_metis, small, small_random) < 1e-10);
  SparseMatrix diagonal(50, 50);
  diagonal.setIdentity();
  diagonal.makeCompressed();
  KluSolver diagonal_metis(fetire::KluOrdering::metis);
  diagonal_metis.analyze(diagonal);
  REQUIRE(diagonal_metis.factorize(diagonal));
  Eigen::VectorXd ones = Eigen::VectorXd::Ones(50);
  diagonal_metis.solve(ones);
  CHECK((ones - Eigen::VectorXd::Ones(50)).norm() == 0.0);
}

namespace {
/// True if `order` holds each of 0 .. n-1 once.
template <typename Index>
bool is_permutation_of_columns(const std::vector<Index>& order) {
  std::vector<bool> seen(order.size(), false);
  for (const Index k : order) {
    if (k < 0 || k >= static_cast<Index>(order.size()) || seen[static_cast<std::size_t>(k)]) return false;
    seen[static_cast<std::size_t>(k)] = true;
  }
  return true;
}

/// Entries of L and U when KLU's 64-bit interface factorises `m` with the given controls.
double klu_l_factor_entries(const SparseMatrix& m, klu_l_common& common) {
  const std::vector<SuiteSparse_long> starts(m.outerIndexPtr(), m.outerIndexPtr() + m.cols() + 1);
  const std::vector<SuiteSparse_long> rows(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
  std::vector<double> values(m.valuePtr(), m.valuePtr() + m.nonZeros());
  klu_l_symbolic* symbolic = klu_l_analyze(m.cols(), const_cast<SuiteSparse_long*>(starts.data()),
                                           const_cast<SuiteSparse_long*>(rows.data()), &common);
  REQUIRE(symbolic != nullptr);
  klu_l_numeric* numeric = klu_l_factor(const_cast<SuiteSparse_long*>(starts.data()),
                                        const_cast<SuiteSparse_long*>(rows.data()), values.data(), symbolic, &common);
  REQUIRE(numeric != nullptr);
  const double entries = static_cast<double>(numeric->lnz + numeric->unz);
  klu_l_free_numeric(&numeric, &common);
  klu_l_free_symbolic(&symbolic, &common);
  return entries;
}
} // namespace

TEST_CASE("the fill-reducing orders: METIS and its AMD fallback are permutations, the 64-bit callback that the "
          "SUNDIALS solvers' KLU gets is the same order and factorises as KluSolver does",
          "[core][fast]") {
  std::mt19937 random(11);
  const SparseMatrix ring = ring_mesh_matrix(60, 8, 6, random);
  const int n = static_cast<int>(ring.rows());
  std::vector<int> metis(n), amd(n);
  REQUIRE(fetire::detail::metis_order(n, ring.outerIndexPtr(), ring.innerIndexPtr(), metis.data()));
  REQUIRE(fetire::detail::amd_order_of(n, ring.outerIndexPtr(), ring.innerIndexPtr(), amd.data()));
  CHECK(is_permutation_of_columns(metis));
  CHECK(is_permutation_of_columns(amd));
  CHECK(metis != amd);
  std::vector<int> chosen(n);
  REQUIRE(fetire::detail::fill_reducing_order(n, ring.outerIndexPtr(), ring.innerIndexPtr(), chosen.data()));
  CHECK(chosen == metis);  // METIS did not fail, so no fallback

  std::vector<SuiteSparse_long> starts(ring.outerIndexPtr(), ring.outerIndexPtr() + n + 1);
  std::vector<SuiteSparse_long> rows(ring.innerIndexPtr(), ring.innerIndexPtr() + ring.nonZeros());
  std::vector<SuiteSparse_long> order_long(n);
  CHECK(fetire::detail::fill_reducing_order_long(n, starts.data(), rows.data(), order_long.data(), nullptr) == 1);
  CHECK(std::vector<int>(order_long.begin(), order_long.end()) == metis);

  klu_l_common with_metis, with_amd;
  klu_l_defaults(&with_metis);
  klu_l_defaults(&with_amd);
  fetire::use_automatic_ordering(with_metis, n);
  CHECK(with_metis.ordering == 3);
  fetire::use_automatic_ordering(with_amd, KluSolver::metis_min_size - 1);  // below the threshold: AMD
  CHECK(with_amd.ordering == 0);
  CHECK(with_amd.user_order == nullptr);
  const double metis_entries = klu_l_factor_entries(ring, with_metis), amd_entries = klu_l_factor_entries(ring, with_amd);
  INFO("64-bit KLU factor entries: METIS " << metis_entries << ", AMD " << amd_entries);
  // The 32-bit KluSolver with the same orders makes the same factors. (On this narrow ring AMD
  // leaves fewer entries; on the tire's 8282-coordinate matrix METIS does, file comment.)
  KluSolver reference_metis(fetire::KluOrdering::metis), reference_amd(fetire::KluOrdering::amd);
  for (KluSolver* reference : {&reference_metis, &reference_amd}) {
    reference->analyze(ring);
    REQUIRE(reference->factorize(ring));
  }
  CHECK(static_cast<double>(reference_metis.factor_nonzeros()) == metis_entries);
  CHECK(static_cast<double>(reference_amd.factor_nonzeros()) == amd_entries);
}
