// Generalized-alpha's step loop allocates nothing once its workspaces are sized
// (integrate/generalized_alpha.hpp, issue 22 item 7): every strategy of the Newton matrix
// (full Newton, kept factorisation with and without Anderson acceleration, local correction,
// symmetry cache), fixed and adaptive steps, on a ring of masses under a stiff patch whose
// evaluation itself allocates nothing. The count is of every heap allocation of the process
// (malloc and its kin, which operator new, Eigen and SuiteSparse's KLU all call), replaced
// below through glibc's __libc_* entry points; so this test is a program of its own.
// Under AddressSanitizer, which owns malloc, it reports that it cannot count and passes.
#include "fetire/integrate/generalized_alpha.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define FETIRE_COUNTS_ALLOCATIONS 1
namespace {
std::atomic<bool> counting{false};
std::atomic<long long> allocations{0};
void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
} // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) noexcept {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  count();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t size) noexcept {
  count();
  *p = __libc_memalign(alignment, size);
  return *p != nullptr ? 0 : ENOMEM;
}
}
#endif

namespace {

using fetire::integrate::GeneralizedAlpha;
using fetire::integrate::GeneralizedAlphaOptions;
using fetire::integrate::NewtonMatrixStrategy;
using SparseMatrix = fetire::SparseMatrix;

/// 40 unit masses on a ring (springs 1e4 N/m to both neighbours, 1e2 N/m and 50 N s/m to the
/// ground) under a stiff one-sided foundation (1e6 N/m) where a parabolic bump, 5 masses wide
/// and 10 mm high, is above them. Either the bump travels round at 200 masses per second
/// (`moving`), or it stays and pulses (height times 1 + 0.5 sin(2 pi 30 t)) over masses held
/// by hardening springs k_h q^3 (k_h = 1e8 N/m^3, masses 8-12). Symmetric (the phase is the
/// bump's centre in masses; only the moving ring has the symmetry), with a local change (the
/// hardening springs' stiffness since the last evaluation with Jacobians, on their fixed
/// masses). Everything it computes is written in place.
class Ring {
public:
  explicit Ring(bool moving)
      : moving_(moving), residual_(Eigen::VectorXd::Zero(n_)), hard_at_jacobians_(Eigen::VectorXd::Zero(n_)) {
    std::vector<Eigen::Triplet<double, int>> pattern;
    for (int i = 0; i < n_; ++i)
      for (const int j : {(i + n_ - 1) % n_, i, (i + 1) % n_}) pattern.emplace_back(i, j, 0.0);
    SparseMatrix zero(n_, n_);
    zero.setFromTriplets(pattern.begin(), pattern.end());
    zero.makeCompressed();
    mass_ = damping_ = jacobian_q_ = zero_ = change_ = zero;
    for (int i = 0; i < n_; ++i) {
      mass_.coeffRef(i, i) = 1.0;
      damping_.coeffRef(i, i) = d_;
    }
  }
  Eigen::Index size() const { return n_; }
  void evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot, const Eigen::VectorXd& q_ddot,
                bool jacobians) {
    for (int i = 0; i < n_; ++i) {
      const double left = q[wrap(i - 1)], right = q[wrap(i + 1)];
      const double penetration = bump(t, i) - q[i];
      const double hard = hardening(i);
      residual_[i] = q_ddot[i] + d_ * q_dot[i] + k_ * (2.0 * q[i] - left - right) + k_ground_ * q[i] +
                     hard * q[i] * q[i] * q[i] - (penetration > 0.0 ? k_contact_ * penetration : 0.0);
      if (!jacobians) continue;
      hard_at_jacobians_[i] = 3.0 * hard * q[i] * q[i];
      jacobian_q_.coeffRef(i, i) =
          2.0 * k_ + k_ground_ + hard_at_jacobians_[i] + (penetration > 0.0 ? k_contact_ : 0.0);
      jacobian_q_.coeffRef(i, wrap(i - 1)) = -k_;
      jacobian_q_.coeffRef(i, wrap(i + 1)) = -k_;
    }
  }
  const Eigen::VectorXd& residual() const { return residual_; }
  const SparseMatrix& jacobian_q() const { return jacobian_q_; }
  const SparseMatrix& jacobian_qdot() const { return damping_; }
  const SparseMatrix& mass() const { return mass_; }
  void accept_step(double, const Eigen::VectorXd&, const Eigen::VectorXd&) {}
  bool coordinate_is_angle(Eigen::Index) const { return false; }

  double symmetry_phase(double t, const Eigen::VectorXd&) const { return moving_ ? centre(t) : std::nan(""); }
  void symmetry_map_residual(int k, const Eigen::VectorXd&, const Eigen::VectorXd& in, Eigen::VectorXd& out) const {
    out.resize(n_);
    for (int i = 0; i < n_; ++i) out[wrap(i - k)] = in[i];
  }
  void symmetry_map_correction(int k, const Eigen::VectorXd&, const Eigen::VectorXd& in, Eigen::VectorXd& out) const {
    out.resize(n_);
    for (int i = 0; i < n_; ++i) out[i] = in[wrap(i - k)];
  }

  void evaluate_local_change(double, const Eigen::VectorXd& q, const Eigen::VectorXd&, const Eigen::VectorXd&) {
    for (int i = 0; i < n_; ++i) change_.coeffRef(i, i) = 3.0 * hardening(i) * q[i] * q[i] - hard_at_jacobians_[i];
  }
  const SparseMatrix& local_mass_change() const { return zero_; }
  const SparseMatrix& local_jacobian_qdot_change() const { return zero_; }
  const SparseMatrix& local_jacobian_q_change() const { return change_; }

private:
  static int wrap(int i) { return ((i % n_) + n_) % n_; }
  double hardening(int i) const { return !moving_ && i >= 8 && i <= 12 ? 1e8 : 0.0; }
  double centre(double t) const { return moving_ ? 10.0 + 200.0 * t : 10.0; }
  double bump(double t, int i) const {
    const double s = std::remainder(i - centre(t), static_cast<double>(n_)) / 5.0;
    const double height = moving_ ? 0.01 : 0.01 * (1.0 + 0.5 * std::sin(2.0 * M_PI * 30.0 * t));
    return std::abs(s) < 1.0 ? height * (1.0 - s * s) : -1.0;
  }
  static constexpr int n_ = 40;
  bool moving_;
  double k_ = 1e4, k_ground_ = 1e2, k_contact_ = 1e6, d_ = 50.0;
  SparseMatrix mass_, damping_, jacobian_q_, zero_, change_;
  Eigen::VectorXd residual_, hard_at_jacobians_;
};

static_assert(fetire::integrate::SymmetricSystem<Ring>);
static_assert(fetire::integrate::LocalJacobianSystem<Ring>);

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
      Ring ring(setting.moving);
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
