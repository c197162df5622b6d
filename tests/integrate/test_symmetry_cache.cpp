// Tests of generalized-alpha's Newton matrices kept by symmetry phase
// (integrate/generalized_alpha.hpp, options.symmetry_cache_size) on a ring of masses under a
// stiff patch that travels round it: the patch's place is the phase, and a matrix made with
// the patch over mass i serves every later pass over mass i + k, shifted. The full-Newton
// motion with a handful of factorisations for good; bad settings refused.
#include "fetire/integrate/generalized_alpha.hpp"

#include <catch2/catch.hpp>

#include "ring.hpp"

#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace {

using fetire::integrate::GeneralizedAlpha;
using fetire::integrate::GeneralizedAlphaOptions;
using fetire::integrate::IntegratorStatistics;
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// The ring of ring.hpp with its bump travelling round (its defaults).
using RingUnderMovingPatch = fetire::test::RingUnderPatch;

GeneralizedAlphaOptions ring_options(int keep, int cache) {
  GeneralizedAlphaOptions o;
  o.step = 1e-3;
  o.relative_tolerance = 1e-6;
  o.absolute_tolerance = 1e-8;
  o.keep_decomposition_steps = keep;
  o.refactor_convergence_rate = 0.3;
  o.newton_tolerance = 1e-3;  // tight, so that every run's motion is the exact one to far below 1e-6
  o.symmetry_cache_size = cache;
  return o;
}

std::pair<Eigen::VectorXd, IntegratorStatistics> roll(RingUnderMovingPatch& ring, const GeneralizedAlphaOptions& o,
                                                      double duration = 0.6) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(ring.size());
  GeneralizedAlpha<RingUnderMovingPatch> integrator(ring, o, 0.0, zero, zero);
  while (integrator.time() < duration) integrator.step(duration);
  return {integrator.q(), integrator.statistics()};
}

} // namespace

TEST_CASE("Newton matrices kept by symmetry phase give the full-Newton motion of a ring under a travelling patch "
          "with a few factorisations for all its revolutions",
          "[integrate][fast]") {
  // 0.6 s: the bump goes round the ring three times, 600 steps of a fifth of a mass each.
  RingUnderMovingPatch ring;
  const auto [reference, full] = roll(ring, ring_options(0, 0));  // full Newton
  const auto [kept, kept_stats] = roll(ring, ring_options(20, 0));
  const auto [cached, cached_stats] = roll(ring, ring_options(20, 8));
  const double scale = reference.cwiseAbs().maxCoeff();
  const auto difference = [&](const Eigen::VectorXd& q) { return (q - reference).cwiseAbs().maxCoeff() / scale; };
  INFO("factorisations / iterations: full Newton " << full.factorizations << " / " << full.newton_iterations
                                                   << "; kept " << kept_stats.factorizations << " / "
                                                   << kept_stats.newton_iterations << "; by phase "
                                                   << cached_stats.factorizations << " / "
                                                   << cached_stats.newton_iterations << " ("
                                                   << cached_stats.symmetric_reuses
                                                   << " steps shifted); differences from full Newton "
                                                   << difference(kept) << ", " << difference(cached));
  REQUIRE(scale > 1e-3);
  // 600 steps, each converged to 1e-3 of the tolerance (1e-8 m): up to ~6e-9 m, 2e-6 of the
  // largest displacement, apart; the kept matrix (4e-7) and the cached ones (3e-6) stay within.
  CHECK(difference(kept) < 1e-5);
  CHECK(difference(cached) < 1e-5);
  // Phases 0.2 of a mass apart, a tolerance of 0.1: five matrices cover the cycle (plus the
  // mass matrix of the initial accelerations and a renewal or two while the ring settles),
  // against one every few steps for the kept matrix, whose patch moves away from it.
  CHECK(cached_stats.factorizations <= 10);
  CHECK(kept_stats.factorizations > 3 * cached_stats.factorizations);
  CHECK(cached_stats.symmetric_reuses > 500);
  CHECK(cached_stats.newton_iterations < kept_stats.newton_iterations);
  CHECK(cached_stats.newton_iterations < 2.0 * full.newton_iterations);

  // Without the symmetry (NaN phase) the same options keep one matrix as the plain iteration
  // does, with neither the keep limit nor any shift: the full-Newton motion still.
  ring.symmetric = false;
  const auto [unsymmetric, unsymmetric_stats] = roll(ring, ring_options(20, 8), 0.2);
  const auto [kept_short, kept_short_stats] = roll(ring, ring_options(20, 0), 0.2);
  CHECK(unsymmetric_stats.symmetric_reuses == 0);
  CHECK(unsymmetric_stats.factorizations == kept_short_stats.factorizations);
  CHECK(unsymmetric_stats.newton_iterations == kept_short_stats.newton_iterations);
  CHECK((unsymmetric - kept_short).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("a symmetry cache on a system without symmetry, with the local correction, with full Newton or of a bad "
          "size is an ArgumentError that names symmetry_cache_size",
          "[integrate][fast]") {
  // The ring seen only as a SecondOrderSystem.
  struct PlainRing {
    RingUnderMovingPatch ring;
    Eigen::Index size() const { return ring.size(); }
    void evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a, bool j) {
      ring.evaluate(t, q, v, a, j);
    }
    const Eigen::VectorXd& residual() const { return ring.residual(); }
    const SparseMatrix& jacobian_q() const { return ring.jacobian_q(); }
    const SparseMatrix& jacobian_qdot() const { return ring.jacobian_qdot(); }
    const SparseMatrix& mass() const { return ring.mass(); }
    void accept_step(double, const Eigen::VectorXd&, const Eigen::VectorXd&) {}
    bool coordinate_is_angle(Eigen::Index) const { return false; }
  };
  static_assert(!fetire::integrate::SymmetricSystem<PlainRing>);
  PlainRing plain;
  RingUnderMovingPatch ring;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(ring.size());
  CHECK_THROWS_WITH((GeneralizedAlpha<PlainRing>(plain, ring_options(20, 8), 0.0, zero, zero)),
                    Catch::Contains("symmetry_cache_size") && Catch::Contains("SymmetricSystem"));
  CHECK_NOTHROW(GeneralizedAlpha<PlainRing>(plain, ring_options(20, 0), 0.0, zero, zero));
  GeneralizedAlphaOptions o = ring_options(20, 8);
  o.local_correction_threshold = 0.01;
  CHECK_THROWS_WITH((GeneralizedAlpha<RingUnderMovingPatch>(ring, o, 0.0, zero, zero)),
                    Catch::Contains("symmetry_cache_size"));
  CHECK_THROWS_WITH((GeneralizedAlpha<RingUnderMovingPatch>(ring, ring_options(0, 8), 0.0, zero, zero)),
                    Catch::Contains("symmetry_cache_size") && Catch::Contains("full Newton"));
  CHECK_THROWS_WITH((GeneralizedAlpha<RingUnderMovingPatch>(ring, ring_options(20, -1), 0.0, zero, zero)),
                    Catch::Contains("symmetry_cache_size"));
  o = ring_options(20, 8);
  o.symmetry_phase_tolerance = 0.7;
  CHECK_THROWS_WITH((GeneralizedAlpha<RingUnderMovingPatch>(ring, o, 0.0, zero, zero)),
                    Catch::Contains("symmetry_phase_tolerance"));
  CHECK_NOTHROW(GeneralizedAlpha<RingUnderMovingPatch>(ring, ring_options(20, 8), 0.0, zero, zero));
}
