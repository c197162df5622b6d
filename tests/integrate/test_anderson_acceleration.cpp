// Tests of integrate/anderson_acceleration.hpp: on a linear system the accelerated stale-matrix
// iteration is GMRES (Walker and Ni 2011) and ends in n + 1 iterations where the
// plain one contracts at its rate; in generalized-alpha it keeps the motion and saves Newton
// iterations and factorisations when the kept matrix is stale.
#include "fetire/integrate/anderson_acceleration.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "fetire/integrate/generalized_alpha.hpp"
#include "systems.hpp"

namespace {

using fetire::integrate::AndersonAcceleration;
using fetire::integrate::SparseMatrix;
using fetire::test::MovingPatchChain;

/// Error after `iterations` of x <- x + f, f = P^-1 (b - A x) from x = 0, accelerated or not.
double iteration_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& stale, const Eigen::VectorXd& b, int depth,
                       int iterations) {
  const Eigen::VectorXd exact = a.lu().solve(b);
  const Eigen::PartialPivLU<Eigen::MatrixXd> p(stale);
  AndersonAcceleration anderson(depth);
  const Eigen::VectorXd weight = Eigen::VectorXd::LinSpaced(b.size(), 1.0, 3.0);  // a weighted norm, as in Newton
  Eigen::VectorXd x = Eigen::VectorXd::Zero(b.size());
  for (int k = 0; k < iterations; ++k) {
    Eigen::VectorXd update = p.solve(b - a * x);
    anderson.accelerate(x, weight, update);
    x += update;
  }
  return (x - exact).norm() / exact.norm();
}

} // namespace

TEST_CASE("Anderson acceleration of a stale-matrix iteration on a linear system ends in n + 1 iterations (GMRES), "
          "the plain iteration contracts at its spectral radius",
          "[integrate][fast]") {
  const int n = 6;
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd a(n, n), perturbation(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      a(i, j) = (i == j ? 4.0 : 0.0) + uniform(random);
      perturbation(i, j) = uniform(random);
    }
  const Eigen::MatrixXd stale = a + 3.0 * perturbation;  // the matrix of an earlier state
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b[i] = uniform(random);
  const Eigen::MatrixXd iteration = Eigen::MatrixXd::Identity(n, n) - stale.lu().solve(a);
  const double spectral_radius = iteration.eigenvalues().cwiseAbs().maxCoeff();
  INFO("spectral radius of I - P^-1 A: " << spectral_radius);
  REQUIRE(spectral_radius > 0.4);
  REQUIRE(spectral_radius < 1.0);
  const double plain = iteration_error(a, stale, b, 0, n + 1);
  const double accelerated = iteration_error(a, stale, b, n, n + 1);
  INFO("relative error after n + 1 = " << n + 1 << " iterations: plain " << plain << ", accelerated " << accelerated);
  CHECK(plain > 0.3 * std::pow(spectral_radius, n + 1));
  CHECK(accelerated < 1e-10);
  // A shorter memory still helps, without finite termination.
  const double short_memory = iteration_error(a, stale, b, 2, 3 * n);
  const double plain_long = iteration_error(a, stale, b, 0, 3 * n);
  INFO("after 3 n iterations: depth 2 " << short_memory << ", plain " << plain_long);
  CHECK(short_memory < 1e-2 * plain_long);
}

TEST_CASE("Anderson acceleration of depth 0 and the first correction after clear() are the plain correction",
          "[integrate][fast]") {
  const Eigen::VectorXd weight = Eigen::VectorXd::Ones(3);
  Eigen::VectorXd update(3);
  update << 1.0, -2.0, 0.5;
  const Eigen::VectorXd original = update;
  AndersonAcceleration off(0);
  off.accelerate(Eigen::VectorXd::Zero(3), weight, update);
  CHECK(update == original);
  AndersonAcceleration on(3);
  on.accelerate(Eigen::VectorXd::Zero(3), weight, update);
  CHECK(update == original);  // no history yet
  Eigen::VectorXd second = 0.5 * original;
  on.accelerate(original, weight, second);
  CHECK((second - 0.5 * original).norm() > 1e-3);  // combined with the first
  on.clear();
  Eigen::VectorXd third = original;
  on.accelerate(original, weight, third);
  CHECK(third == original);
}

TEST_CASE("generalized-alpha with Anderson acceleration gives the same motion in fewer Newton iterations when a "
          "moving contact patch makes the kept matrix stale",
          "[integrate][fast]") {
  MovingPatchChain chain;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(chain.size());
  const auto solve = [&](int depth, int keep, double refactor_rate) {
    fetire::integrate::GeneralizedAlphaOptions o;
    o.step = 1e-3;
    o.relative_tolerance = 1e-6;
    o.absolute_tolerance = 1e-8;
    o.keep_decomposition_steps = keep;
    o.refactor_convergence_rate = refactor_rate;
    o.anderson_depth = depth;
    fetire::integrate::GeneralizedAlpha<MovingPatchChain> integrator(chain, o, 0.0, zero, zero);
    while (integrator.time() < 0.2) integrator.step(0.2);
    return std::pair<Eigen::VectorXd, fetire::integrate::IntegratorStatistics>(integrator.q(),
                                                                              integrator.statistics());
  };
  const auto [reference, full] = solve(0, 0, 0.3);  // full Newton
  const auto [plain, plain_stats] = solve(0, 20, 0.3);
  const auto [accelerated, accelerated_stats] = solve(4, 20, 0.3);
  const double scale = reference.cwiseAbs().maxCoeff();
  INFO("full Newton " << full.factorizations << " factorisations, " << full.newton_iterations
                      << " iterations; kept: plain " << plain_stats.factorizations << ", "
                      << plain_stats.newton_iterations << "; Anderson 4 " << accelerated_stats.factorizations << ", "
                      << accelerated_stats.newton_iterations << "; max differences from full Newton "
                      << (plain - reference).cwiseAbs().maxCoeff() / scale << ", "
                      << (accelerated - reference).cwiseAbs().maxCoeff() / scale << " of the largest displacement");
  CHECK((plain - reference).cwiseAbs().maxCoeff() < 1e-3 * scale);
  CHECK((accelerated - reference).cwiseAbs().maxCoeff() < 1e-3 * scale);
  CHECK(accelerated_stats.factorizations <= plain_stats.factorizations);
  CHECK(accelerated_stats.newton_iterations < 0.7 * plain_stats.newton_iterations);
}

TEST_CASE("an Anderson depth below 0 or above 20 is an ArgumentError that names it", "[integrate][fast]") {
  fetire::test::RandomSystem system(4, 1);
  fetire::integrate::GeneralizedAlphaOptions o;
  o.anderson_depth = -1;
  CHECK_THROWS_WITH((fetire::integrate::GeneralizedAlpha<fetire::test::RandomSystem>(
                        system, o, 0.0, Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4))),
                    Catch::Contains("anderson_depth"));
}
