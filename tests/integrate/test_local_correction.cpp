// Tests of generalized-alpha's local correction of a kept Newton matrix
// (integrate/generalized_alpha.hpp, options.local_correction_threshold) on a chain under a
// moving stiff patch, whose local Jacobian change is exact: the full-Newton motion in the
// full-Newton number of iterations with a kept matrix (400 instead of 979); no
// correction where no change reaches the threshold; bad settings refused.
#include "fetire/integrate/generalized_alpha.hpp"

#include <catch2/catch.hpp>

#include <utility>

#include <Eigen/Core>

#include "systems.hpp"

namespace {

using fetire::integrate::GeneralizedAlpha;
using fetire::integrate::GeneralizedAlphaOptions;
using fetire::integrate::IntegratorStatistics;
using fetire::test::LocalMovingPatchChain;
using fetire::test::MovingPatchChain;

static_assert(fetire::integrate::LocalJacobianSystem<LocalMovingPatchChain>);
static_assert(!fetire::integrate::LocalJacobianSystem<MovingPatchChain>);

GeneralizedAlphaOptions chain_options(int keep, int anderson_depth, double threshold) {
  GeneralizedAlphaOptions o;
  o.step = 1e-3;
  o.relative_tolerance = 1e-6;
  o.absolute_tolerance = 1e-8;
  o.keep_decomposition_steps = keep;
  o.refactor_convergence_rate = 0.3;
  o.anderson_depth = anderson_depth;
  o.local_correction_threshold = threshold;
  return o;
}

template <typename Chain>
std::pair<Eigen::VectorXd, IntegratorStatistics> roll(Chain& chain, const GeneralizedAlphaOptions& o) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(chain.size());
  GeneralizedAlpha<Chain> integrator(chain, o, 0.0, zero, zero);
  while (integrator.time() < 0.2) integrator.step(0.2);
  return {integrator.q(), integrator.statistics()};
}

} // namespace

TEST_CASE("the local correction of a kept matrix gives the full-Newton motion of a chain under a moving patch "
          "in fewer iterations than the kept matrix alone",
          "[integrate][fast]") {
  LocalMovingPatchChain chain;
  const auto [reference, full] = roll(chain, chain_options(0, 0, 0.0));  // full Newton
  const auto [kept, kept_stats] = roll(chain, chain_options(20, 0, 0.0));
  const auto [accelerated, accelerated_stats] = roll(chain, chain_options(20, 4, 0.0));
  chain.local_evaluations = 0;
  const auto [local, local_stats] = roll(chain, chain_options(20, 0, 1e-3));
  const int local_evaluations = chain.local_evaluations;
  const auto [both, both_stats] = roll(chain, chain_options(20, 4, 1e-3));
  const double scale = reference.cwiseAbs().maxCoeff();
  const auto difference = [&](const Eigen::VectorXd& q) { return (q - reference).cwiseAbs().maxCoeff() / scale; };
  INFO("factorisations / iterations: full Newton " << full.factorizations << " / " << full.newton_iterations
                                                   << "; kept " << kept_stats.factorizations << " / "
                                                   << kept_stats.newton_iterations << "; Anderson 4 "
                                                   << accelerated_stats.factorizations << " / "
                                                   << accelerated_stats.newton_iterations << "; local "
                                                   << local_stats.factorizations << " / "
                                                   << local_stats.newton_iterations << " ("
                                                   << local_stats.local_factorizations << " blocks of mean size "
                                                   << double(local_stats.local_coordinates) /
                                                          double(local_stats.local_factorizations)
                                                   << "); local + Anderson " << both_stats.factorizations << " / "
                                                   << both_stats.newton_iterations << "; differences from full Newton "
                                                   << difference(kept) << ", " << difference(accelerated) << ", "
                                                   << difference(local) << ", " << difference(both));
  // The change is exact and on few coordinates: Newton converges as with a new matrix, so the
  // motion is the full-Newton one to far below the kept iteration's 1e-4.
  CHECK(difference(local) < 1e-6);
  CHECK(difference(both) < 1e-6);
  // One local evaluation at each step that keeps the matrix, a block where the bump entered or
  // left a mass since the factorisation, and only those few masses in it.
  CHECK(local_stats.local_factorizations > 0);
  CHECK(local_evaluations >= local_stats.local_factorizations);
  CHECK(double(local_stats.local_coordinates) / double(local_stats.local_factorizations) < 15.0);
  CHECK(local_stats.factorizations <= kept_stats.factorizations);
  CHECK(local_stats.newton_iterations < 0.5 * kept_stats.newton_iterations);
  CHECK(both_stats.factorizations <= accelerated_stats.factorizations);
  CHECK(both_stats.newton_iterations < accelerated_stats.newton_iterations);
  // At keep 20 the factorisations are the keep limit's (200 steps / 20 + 1); kept up to 100
  // steps, the corrected iteration still needs only full Newton's iterations.
  const auto [long_kept, long_kept_stats] = roll(chain, chain_options(100, 0, 0.0));
  const auto [long_local, long_local_stats] = roll(chain, chain_options(100, 0, 1e-3));
  INFO("keep 100: factorisations / iterations kept " << long_kept_stats.factorizations << " / "
                                                     << long_kept_stats.newton_iterations << ", local "
                                                     << long_local_stats.factorizations << " / "
                                                     << long_local_stats.newton_iterations);
  CHECK(difference(long_local) < 1e-6);
  CHECK(long_local_stats.factorizations <= long_kept_stats.factorizations);
  CHECK(long_local_stats.newton_iterations < 0.5 * long_kept_stats.newton_iterations);
}

TEST_CASE("a local-correction threshold that no change reaches makes no block and changes nothing",
          "[integrate][fast]") {
  LocalMovingPatchChain chain;
  const auto [without, without_stats] = roll(chain, chain_options(20, 4, 0.0));
  const auto [high, high_stats] = roll(chain, chain_options(20, 4, 1e6));
  CHECK(high_stats.local_factorizations == 0);
  CHECK(high_stats.newton_iterations == without_stats.newton_iterations);
  CHECK(high_stats.factorizations == without_stats.factorizations);
  CHECK((high - without).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("a local correction on a system without local Jacobians, or a negative threshold, is an ArgumentError "
          "that names local_correction_threshold",
          "[integrate][fast]") {
  MovingPatchChain plain;
  LocalMovingPatchChain local;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(plain.size());
  CHECK_THROWS_WITH((GeneralizedAlpha<MovingPatchChain>(plain, chain_options(20, 0, 0.01), 0.0, zero, zero)),
                    Catch::Contains("local_correction_threshold") && Catch::Contains("LocalJacobianSystem"));
  CHECK_THROWS_WITH((GeneralizedAlpha<LocalMovingPatchChain>(local, chain_options(20, 0, -0.01), 0.0, zero, zero)),
                    Catch::Contains("local_correction_threshold"));
  CHECK_NOTHROW(GeneralizedAlpha<MovingPatchChain>(plain, chain_options(20, 0, 0.0), 0.0, zero, zero));
}
