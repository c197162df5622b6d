// Tests of integrate/ida.hpp: SUNDIALS IDA on the first-order residual form against Cvode,
// generalized-alpha and the exact modal solution (a damped chain from a random displacement,
// the pendulum), and a dense solve of the full Newton system (the elimination of the linear
// solver). The checks Ida shares with Cvode (analytic solutions, the controls, failures, reset)
// are in test_sundials_shell.cpp. One benchmark, tagged [.bench] (not run by default):
// `test_integrate "[.bench]"`.
#include "fetire/integrate/ida.hpp"

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include <Eigen/Dense>

#include <catch2/catch.hpp>

#include "fetire/integrate/cvode.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "sundials_fixtures.hpp"
#include "systems.hpp"

namespace {

using fetire::integrate::Cvode;
using fetire::integrate::GeneralizedAlpha;
using fetire::integrate::Ida;
using fetire::test::Pendulum;
using fetire::test::random_vector;
using fetire::test::RandomSystem;
using fetire::test::solve_accuracy;
using fetire::test::SpringChain;

constexpr auto tolerances = fetire::test::tolerances<fetire::integrate::IdaOptions>;

} // namespace

TEST_CASE("Ida's linear solver gives the dense solution of the full 2n x 2n Newton system dG/dy + cj dG/dy_dot",
          "[integrate][fast]") {
  namespace detail = fetire::integrate::detail;
  const int n = 7;
  RandomSystem system(n, 2024);
  std::mt19937 random(7);
  const Eigen::VectorXd q0 = random_vector(random, n), v0 = random_vector(random, n);
  fetire::test::EliminationBench bench(detail::NewtonForm::residual, system, q0, v0);
  detail::IdaData<RandomSystem> data(system, bench.pattern);
  data.newton = &bench.newton();
  SUNMatrix A = bench.matrix();
  auto values = [&](const detail::SunVectorPtr& v) { return bench.values(v); };
  const auto &y = bench.y, &yp = bench.y_dot, &x = bench.x, &b = bench.b;

  // IDA's Jacobian call at a random state (y, y_dot) and cj; returns the dense Newton matrix
  // [[cj I, -I], [K, C + cj M]] there, K = dF/dq depending on q.
  auto jacobian_call = [&](double cj) {
    values(y) = random_vector(random, 2 * n);
    values(yp) = random_vector(random, 2 * n);
    REQUIRE(detail::ida_jacobian<RandomSystem>(0.1, cj, y.get(), yp.get(), nullptr, A, &data, nullptr, nullptr,
                                               nullptr) == 0);
    system.evaluate(0.1, values(y).head(n), values(y).tail(n), values(yp).tail(n), true);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd J(2 * n, 2 * n);
    J << cj * I, -I, Eigen::MatrixXd(system.jacobian_q()),
        Eigen::MatrixXd(system.jacobian_qdot()) + cj * Eigen::MatrixXd(system.mass());
    return J;
  };
  auto solve = [&](N_Vector into) {
    REQUIRE(SUNLinSolSolve(bench.solver.get(), A, into, b.get(), 0.0) == SUNLS_SUCCESS);
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(into), 2 * n));
  };

  const Eigen::MatrixXd J1 = jacobian_call(40.0);  // cj = alpha_0 / h: a step of some 25 ms
  REQUIRE(SUNLinSolSetup(bench.solver.get(), A) == SUNLS_SUCCESS);
  values(b) = random_vector(random, 2 * n);
  const Eigen::VectorXd b1 = values(b);
  const Eigen::VectorXd exact1 = J1.partialPivLu().solve(b1);
  const Eigen::VectorXd x1 = solve(x.get());
  INFO("relative error " << (x1 - exact1).norm() / exact1.norm() << ", allowed " << solve_accuracy(J1));
  CHECK((x1 - exact1).norm() <= solve_accuracy(J1) * exact1.norm());

  // A Jacobian call that is not followed by a setup (e.g. a failed one) does not change the
  // matrix solve inverts: it stays the one of the factorization, as IDA's scaling for a
  // stale cj assumes.
  const Eigen::MatrixXd J2 = jacobian_call(3000.0);
  CHECK((solve(x.get()) - x1).norm() <= solve_accuracy(J1) * exact1.norm());
  // After the setup it inverts the new one; x may be b itself.
  REQUIRE(SUNLinSolSetup(bench.solver.get(), A) == SUNLS_SUCCESS);
  const Eigen::VectorXd exact2 = J2.partialPivLu().solve(b1);
  INFO("relative error at cj = 3000: " << (solve(x.get()) - exact2).norm() / exact2.norm() << ", allowed "
                                       << solve_accuracy(J2));
  CHECK((solve(x.get()) - exact2).norm() <= solve_accuracy(J2) * exact2.norm());
  CHECK((solve(b.get()) - exact2).norm() <= solve_accuracy(J2) * exact2.norm());
}

TEST_CASE("Ida, Cvode, generalized-alpha and the exact modal solution agree on a damped chain from a random "
          "displacement",
          "[integrate][fast]") {
  SpringChain chain(8, 2.0, 300.0, 2e-3);  // omega_1..8 = 1.9 .. 24.4 rad/s, zeta_j = 1e-3 omega_j
  std::mt19937 random(12345);
  const Eigen::VectorXd q0 = random_vector(random, 8), zero = Eigen::VectorXd::Zero(8);
  auto ida_options = tolerances(1e-9);
  auto cvode_options = fetire::test::tolerances<fetire::integrate::CvodeOptions>(1e-9);
  fetire::integrate::GeneralizedAlphaOptions alpha_options;
  alpha_options.step = 1e-4;  // omega_8 h = 2.4e-3
  Ida<SpringChain> ida(chain, ida_options, 0.0, q0, zero);
  Cvode<SpringChain> cvode(chain, cvode_options, 0.0, q0, zero);
  GeneralizedAlpha<SpringChain> alpha(chain, alpha_options, 0.0, q0, zero);
  double ida_error = 0.0, cvode_error = 0.0, alpha_error = 0.0, ida_cvode = 0.0, ida_alpha = 0.0;
  for (int k = 1; k <= 40; ++k) {
    const double t_out = 0.05 * k;
    while (ida.time() < t_out) ida.step(t_out);
    while (cvode.time() < t_out) cvode.step(t_out);
    while (alpha.time() < t_out) alpha.step(t_out);
    REQUIRE(ida.time() == t_out);
    const Eigen::VectorXd exact = fetire::test::free_vibration(chain, q0, t_out);
    ida_error = std::max(ida_error, (ida.q() - exact).lpNorm<Eigen::Infinity>());
    cvode_error = std::max(cvode_error, (cvode.q() - exact).lpNorm<Eigen::Infinity>());
    alpha_error = std::max(alpha_error, (alpha.q() - exact).lpNorm<Eigen::Infinity>());
    ida_cvode = std::max(ida_cvode, (ida.q() - cvode.q()).lpNorm<Eigen::Infinity>());
    ida_alpha = std::max(ida_alpha, (ida.q() - alpha.q()).lpNorm<Eigen::Infinity>());
  }
  const double amplitude = q0.lpNorm<Eigen::Infinity>();
  INFO("largest errors against the exact solution (m): IDA " << ida_error << ", CVODE " << cvode_error
       << ", generalized-alpha " << alpha_error << "; IDA-CVODE " << ida_cvode << ", IDA-alpha " << ida_alpha
       << "; IDA steps " << ida.statistics().steps << ", factorizations " << ida.statistics().factorizations);
  CHECK(ida_error < 1e-6 * amplitude);    // BDF at rtol 1e-9, two seconds
  CHECK(cvode_error < 1e-6 * amplitude);
  CHECK(ida_cvode < 1e-6 * amplitude);
  // Generalized-alpha's phase error after t = 2 s is about omega t (omega h)^2 / 12 = 2.4e-5
  // for the highest mode: IDA is within that of it, and both are close to the exact motion.
  CHECK(alpha_error < 1e-4 * amplitude);
  CHECK(ida_alpha < alpha_error + ida_error + 1e-12);
  // q_ddot is consistent with the motion: M q_ddot + D q_dot + K q = 0.
  chain.evaluate(ida.time(), ida.q(), ida.q_dot(), ida.q_ddot(), false);
  CHECK(chain.residual().lpNorm<Eigen::Infinity>() < 1e-5 * 300.0 * amplitude);
}

TEST_CASE("Ida, Cvode and generalized-alpha swing the pendulum alike, with the exact period", "[integrate][fast]") {
  Pendulum pendulum(2.0, 1.5, 9.81);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(1, 1.0), zero = Eigen::VectorXd::Zero(1);
  const double exact = pendulum.period(1.0);
  auto ida_options = tolerances(1e-9);
  auto cvode_options = fetire::test::tolerances<fetire::integrate::CvodeOptions>(1e-9);
  fetire::integrate::GeneralizedAlphaOptions alpha_options;
  alpha_options.step = exact / 2000.0;
  Ida<Pendulum> ida(pendulum, ida_options, 0.0, q0, zero);
  Cvode<Pendulum> cvode(pendulum, cvode_options, 0.0, q0, zero);
  GeneralizedAlpha<Pendulum> alpha(pendulum, alpha_options, 0.0, q0, zero);
  double ida_cvode = 0.0, ida_alpha = 0.0;
  for (int k = 1; k <= 30; ++k) {  // three periods
    const double t_out = 0.1 * k * exact;
    while (ida.time() < t_out) ida.step(t_out);
    while (cvode.time() < t_out) cvode.step(t_out);
    while (alpha.time() < t_out) alpha.step(t_out);
    ida_cvode = std::max(ida_cvode, std::abs(ida.q()[0] - cvode.q()[0]));
    ida_alpha = std::max(ida_alpha, std::abs(ida.q()[0] - alpha.q()[0]));
    if (k % 10 == 0) {  // back at the start after each period
      INFO("after " << k / 10 << " periods: IDA " << ida.q()[0] << " rad");
      CHECK(std::abs(ida.q()[0] - 1.0) < 1e-6);
      CHECK(std::abs(ida.q_dot()[0]) < 1e-5);
    }
  }
  INFO("largest difference IDA-CVODE " << ida_cvode << " rad, IDA-alpha " << ida_alpha << " rad");
  CHECK(ida_cvode < 1e-6);
  // 2000 steps per period: generalized-alpha's phase error (2 pi / 2000)^2 / 12 per radian of
  // phase, some 1.5e-5 rad after three periods
  CHECK(ida_alpha < 1e-4);
}

namespace {
/// Integrates a long chain over two periods of mode j and prints wall time and counters.
template <template <class> class Integrator>
void time_long_chain(SpringChain& chain, int j, const typename Integrator<SpringChain>::Options& options,
                     const char* setting) {
  const Eigen::VectorXd mode = chain.mode(j);
  const double t_end = 2.0 * 2.0 * M_PI / chain.natural_frequency(j);
  const auto start = std::chrono::steady_clock::now();
  Integrator<SpringChain> integrator(chain, options, 0.0, mode, Eigen::VectorXd::Zero(chain.size()));
  double error = 0.0;
  while (integrator.time() < t_end) {
    const double t = integrator.step(t_end);
    const Eigen::VectorXd exact = fetire::test::mode_amplitude(chain, j, t) * mode;
    error = std::max(error, (integrator.q() - exact).template lpNorm<Eigen::Infinity>());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& s = integrator.statistics();
  std::cout << Integrator<SpringChain>::name << ", n = " << chain.size() << ", " << setting << ": " << seconds
            << " s, steps " << s.steps << ", failed " << s.failed_steps << ", factorizations " << s.factorizations
            << ", Jacobians " << s.jacobian_evaluations << ", residuals " << s.residual_evaluations
            << ", Newton iterations " << s.newton_iterations << ", max error " << error << " m\n";
  CHECK(error < 1e-3);  // rtol 1e-6 over two periods of a unit-amplitude mode
}
} // namespace

TEST_CASE("benchmark: Ida (and Cvode) on spring chains of 20000 and 200000 masses in a mode near 5 rad/s",
          "[integrate][.bench]") {
  for (const int n : {20000, 200000}) {
    SpringChain probe(n, 1.0, 100.0);
    int j = 1;
    while (probe.natural_frequency(j) < 5.0) ++j;
    SpringChain chain(n, 1.0, 100.0, 2.0 * 0.01 / probe.natural_frequency(j));  // zeta_j = 0.01
    for (const bool keep : {true, false}) {
      auto options = tolerances(1e-6);
      options.keep_decomposition = keep;
      time_long_chain<Ida>(chain, j, options, keep ? "keep 20 steps" : "renew every step");
    }
    auto cvode_options = fetire::test::tolerances<fetire::integrate::CvodeOptions>(1e-6);
    cvode_options.constant_mass = true;
    time_long_chain<Cvode>(chain, j, cvode_options, "keep 20 steps, constant mass");
  }
}
