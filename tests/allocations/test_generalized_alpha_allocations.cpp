// Generalized-alpha's step loop allocates nothing once its workspaces are sized
// (integrate/generalized_alpha.hpp, issue 22 item 7): every strategy of the Newton matrix
// (full Newton, kept factorisation with and without Anderson acceleration, local correction,
// symmetry cache), fixed and adaptive steps, on the ring of masses under a stiff patch of
// tests/integrate/ring.hpp, whose evaluation itself allocates nothing. The count is of every
// heap allocation of the process (allocation_counter.hpp).
#include "fetire/integrate/generalized_alpha.hpp"

#include <catch2/catch.hpp>

#include "../integrate/ring.hpp"
#include "allocation_counter.hpp"

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace {

using fetire::integrate::GeneralizedAlpha;
using fetire::integrate::GeneralizedAlphaOptions;
using fetire::integrate::NewtonMatrixStrategy;

using Ring = fetire::test::RingUnderPatch;  // tests/integrate/ring.hpp
using fetire::test::allocations;
using fetire::test::counting;

struct Setting {
  std::string name;
  NewtonMatrixStrategy strategy;
  bool moving;  // the bump travels (else it stays and pulses over hardening springs)
  int keep, anderson, cache;
  double local_threshold;
};

} // namespace

TEST_CASE("generalized-alpha's step loop allocates nothing once its workspaces are sized, with every Newton-matrix "
          "strategy and with fixed and adaptive steps") {
#ifndef FETIRE_COUNTS_ALLOCATIONS
  WARN("allocations are not counted here: malloc belongs to the sanitizer (or this is not glibc)");
  return;
#else
  // Anderson acceleration with one earlier correction: with more, Eigen's column-pivoted QR
  // makes a temporary in each Householder update of its trailing columns
  // (integrate/anderson_acceleration.hpp says so); the local correction with a block that
  // keeps its coordinates: a new block is analysed by KLU, which allocates.
  const std::vector<Setting> settings = {
      {"full Newton", NewtonMatrixStrategy::full_newton, true, 0, 0, 0, 0.0},
      {"kept factorisation", NewtonMatrixStrategy::kept_factorization, true, 10, 0, 0, 0.0},
      {"kept factorisation with Anderson acceleration", NewtonMatrixStrategy::kept_factorization, true, 10, 1, 0, 0.0},
      {"local correction, a patch that stays", NewtonMatrixStrategy::local_correction, false, 10, 0, 0, 1e-9},
      {"symmetry cache", NewtonMatrixStrategy::symmetry_cache, true, 10, 0, 8, 0.0},
      {"symmetry cache with Anderson acceleration", NewtonMatrixStrategy::symmetry_cache, true, 10, 1, 8, 0.0},
  };
  for (const Setting& setting : settings)
    for (const bool adaptive : {false, true}) {
      CAPTURE(setting.name, adaptive);
      Ring ring;
      ring.moving = setting.moving;
      if (!setting.moving) ring.hardening = 1e8;  // a patch that stays and pulses over hardening springs
      GeneralizedAlphaOptions o;
      o.step = 1e-3;
      o.adaptive = adaptive;
      o.relative_tolerance = 1e-4;
      o.absolute_tolerance = 1e-6;
      o.keep_decomposition_steps = setting.keep;
      o.anderson_depth = setting.anderson;
      o.symmetry_cache_size = setting.cache;
      o.local_correction_threshold = setting.local_threshold;
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(ring.size());
      GeneralizedAlpha<Ring> integrator(ring, o, 0.0, zero, zero);
      REQUIRE(integrator.strategy() == setting.strategy);
      // Warm-up: a turn of the moving bump round the ring (0.2 s) fills the symmetry cache,
      // sizes the workspaces and analyses the local block.
      while (integrator.time() < 0.2) integrator.step(0.2);
      const fetire::integrate::IntegratorStatistics before = integrator.statistics();
      allocations = 0;
      counting = true;
      while (integrator.time() < 0.4) integrator.step(0.4);
      counting = false;
      const fetire::integrate::IntegratorStatistics& after = integrator.statistics();
      CHECK(allocations.load() == 0);
      // The counted steps went through the strategy's own path, not around it.
      CHECK(after.steps - before.steps >= 20);
      if (setting.strategy != NewtonMatrixStrategy::symmetry_cache) CHECK(after.factorizations > before.factorizations);
      if (setting.anderson > 0 && setting.strategy == NewtonMatrixStrategy::kept_factorization)
        CHECK(after.newton_iterations - before.newton_iterations > after.steps - before.steps);
      if (setting.strategy == NewtonMatrixStrategy::local_correction)
        CHECK(after.local_factorizations - before.local_factorizations >= 10);
      if (setting.strategy == NewtonMatrixStrategy::symmetry_cache)
        CHECK(after.symmetric_reuses - before.symmetric_reuses >= 10);
      CHECK(integrator.q().allFinite());
    }
#endif
}

TEST_CASE("the allocation count of this program sees an allocation") {
#ifdef FETIRE_COUNTS_ALLOCATIONS
  // The counter itself is checked: a vector's growth, an Eigen vector and a string are counted.
  allocations = 0;
  counting = true;
  std::vector<double> values(100);
  Eigen::VectorXd vector(100);
  std::string text(100, 'x');
  counting = false;
  CHECK(allocations.load() >= 3);
  CHECK(values.size() + static_cast<std::size_t>(vector.size()) + text.size() == 300);
#endif
}
