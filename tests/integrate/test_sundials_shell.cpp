// Tests of integrate/sundials_shell.hpp: what Ida and Cvode do alike, each check run for both
// (TEMPLATE_TEST_CASE over IdaFamily and CvodeFamily, sundials_fixtures.hpp): the spring
// chain's first mode, undamped and damped, against its analytic solution; the pendulum's
// exact period; the controls (keep decomposition, rotational weight); failures (an
// evaluation that fails, a foreign exception); step's stop time and reset. What belongs to
// one of them is in test_ida.cpp and test_cvode.cpp.
#include "fetire/integrate/sundials_shell.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <catch2/catch.hpp>

#include "sundials_fixtures.hpp"
#include "systems.hpp"

namespace {

using fetire::test::CvodeFamily;
using fetire::test::FailingChain;
using fetire::test::IdaFamily;
using fetire::test::measured_period;
using fetire::test::mode_one_error;
using fetire::test::Pendulum;
using fetire::test::SpringChain;

static_assert(fetire::integrate::Integrator<fetire::integrate::Ida<SpringChain>>);
static_assert(fetire::integrate::Integrator<fetire::integrate::Ida<Pendulum>>);
static_assert(fetire::integrate::Integrator<fetire::integrate::Cvode<SpringChain>>);
static_assert(fetire::integrate::Integrator<fetire::integrate::Cvode<Pendulum>>);

/// Options of TestType's integrator with relative tolerance `tol` (fetire::test::tolerances).
template <class Family>
auto tolerances(double tol) {
  return fetire::test::tolerances<typename Family::template Integrator<SpringChain>::Options>(tol);
}

} // namespace

TEMPLATE_TEST_CASE("Ida and Cvode reproduce the undamped first mode of a spring chain, more closely at a tighter "
                   "tolerance",
                   "[integrate][fast]", IdaFamily, CvodeFamily) {
  SpringChain chain(5, 1.0, 100.0);
  const double t_end = 3.0 * 2.0 * M_PI / chain.natural_frequency(1);  // three periods
  long long steps_loose = 0, steps_tight = 0;
  const double loose =
      mode_one_error<TestType::template Integrator>(chain, tolerances<TestType>(1e-5), t_end, &steps_loose);
  const double tight =
      mode_one_error<TestType::template Integrator>(chain, tolerances<TestType>(1e-8), t_end, &steps_tight);
  INFO("max error: " << loose << " at tol 1e-5 (" << steps_loose << " steps), " << tight << " at tol 1e-8 ("
                     << steps_tight << " steps)");
  CHECK(loose < 100.0 * 1e-5);
  CHECK(tight < 100.0 * 1e-8);
  CHECK(tight < 0.05 * loose);
  CHECK(chain.accepted_steps == steps_loose + steps_tight);  // accept_step once per accepted step
}

TEMPLATE_TEST_CASE("Ida and Cvode reproduce the damped first mode (damping ratio beta omega_1 / 2)",
                   "[integrate][fast]", IdaFamily, CvodeFamily) {
  SpringChain probe(5, 1.0, 100.0);
  const double beta = 2.0 * 0.05 / probe.natural_frequency(1);  // zeta_1 = 0.05
  SpringChain chain(5, 1.0, 100.0, beta);
  const double t_end = 3.0 * 2.0 * M_PI / chain.natural_frequency(1);
  const double loose = mode_one_error<TestType::template Integrator>(chain, tolerances<TestType>(1e-5), t_end);
  const double tight = mode_one_error<TestType::template Integrator>(chain, tolerances<TestType>(1e-8), t_end);
  INFO("max error: " << loose << " at tol 1e-5, " << tight << " at tol 1e-8");
  CHECK(loose < 100.0 * 1e-5);
  CHECK(tight < 100.0 * 1e-8);
  CHECK(tight < 0.05 * loose);
}

TEMPLATE_TEST_CASE("Ida and Cvode give the pendulum's period at 1 rad amplitude within 1e-4", "[integrate][fast]",
                   IdaFamily, CvodeFamily) {
  Pendulum pendulum(2.0, 1.5, 9.81);
  typename TestType::template Integrator<Pendulum> integrator(pendulum, tolerances<TestType>(1e-8), 0.0,
                                                              Eigen::VectorXd::Constant(1, 1.0),
                                                              Eigen::VectorXd::Zero(1));
  const double exact = pendulum.period(1.0);
  const double period = measured_period(integrator, 4.2 * exact);
  INFO("period " << period << " s, exact " << exact << " s, steps " << integrator.statistics().steps);
  CHECK(std::abs(period / exact - 1.0) < 1e-4);
  // The energy is a check of the whole trajectory, not only of the crossings.
  CHECK(std::abs(pendulum.energy(integrator.q(), integrator.q_dot()) /
                     pendulum.energy(Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Zero(1)) -
                 1.0) < 1e-4);
}

TEMPLATE_TEST_CASE("Ida and Cvode: keeping the decomposition reduces the number of factorizations",
                   "[integrate][fast]", IdaFamily, CvodeFamily) {
  SpringChain chain(20, 1.0, 100.0);
  const double t_end = 2.0 * 2.0 * M_PI / chain.natural_frequency(1);
  auto run = [&](bool keep, int keep_steps) {
    auto options = tolerances<TestType>(1e-6);
    options.keep_decomposition = keep;
    options.keep_decomposition_steps = keep_steps;
    typename TestType::template Integrator<SpringChain> integrator(chain, options, 0.0, chain.mode(1),
                                                                   Eigen::VectorXd::Zero(chain.size()));
    while (integrator.time() < t_end) integrator.step(t_end);
    return integrator.statistics();
  };
  const auto every_step = run(false, 20);
  const auto kept_20 = run(true, 20);
  const auto kept_100 = run(true, 100);
  INFO("factorizations / steps: every step " << every_step.factorizations << " / " << every_step.steps
       << ", keep 20: " << kept_20.factorizations << " / " << kept_20.steps << ", keep 100: "
       << kept_100.factorizations << " / " << kept_100.steps);
  CHECK(every_step.factorizations >= every_step.steps);
  // A linear system with a fresh, exact Newton matrix at every step: Newton converges at once
  // (one correction and one iteration that confirms it), so the linear algebra is right.
  INFO("Newton iterations / steps with a fresh matrix: " << every_step.newton_iterations << " / " << every_step.steps
       << ", failed attempts " << every_step.failed_steps);
  CHECK(every_step.newton_iterations <= 2 * every_step.steps + 10);
  CHECK(kept_20.factorizations < every_step.factorizations / 3);
  CHECK(kept_100.factorizations <= kept_20.factorizations);
  // The limit is respected: no factorization serves more than keep_decomposition_steps steps.
  CHECK(kept_20.factorizations * 20 >= kept_20.steps);
  INFO("Jacobian evaluations: every step " << every_step.jacobian_evaluations << ", keep 20 "
       << kept_20.jacobian_evaluations);
  CHECK(kept_20.jacobian_evaluations < every_step.jacobian_evaluations);
}

TEMPLATE_TEST_CASE("Ida and Cvode: the rotational weight divides the angles' absolute tolerances and relaxes their "
                   "accuracy",
                   "[integrate][fast]", IdaFamily, CvodeFamily) {
  using Options = typename TestType::template Integrator<Pendulum>::Options;
  Pendulum pendulum(1.0, 1.0, 9.81);
  Options options;
  options.relative_tolerance = 1e-10;  // absolute tolerances dominate
  options.absolute_tolerance = 1e-7;
  options.rate_absolute_tolerance = 1e-6;
  const double amplitude = 0.5;
  auto run = [&](double weight, Eigen::VectorXd* atol) {
    options.rotational_accuracy_weight = weight;
    typename TestType::template Integrator<Pendulum> integrator(
        pendulum, options, 0.0, Eigen::VectorXd::Constant(1, amplitude), Eigen::VectorXd::Zero(1));
    if (atol) *atol = integrator.absolute_tolerances();
    const double exact = pendulum.period(amplitude);
    return std::pair{std::abs(measured_period(integrator, 3.2 * exact) / exact - 1.0), integrator.statistics().steps};
  };
  Eigen::VectorXd atol_1, atol_01;
  const auto [error_1, steps_1] = run(1.0, &atol_1);
  const auto [error_01, steps_01] = run(0.01, &atol_01);
  INFO("period error / steps: weight 1: " << error_1 << " / " << steps_1 << ", weight 0.01: " << error_01 << " / "
                                          << steps_01);
  CHECK(atol_1[0] == Approx(1e-7));
  CHECK(atol_1[1] == Approx(1e-6));
  CHECK(atol_01[0] == Approx(1e-5));
  CHECK(atol_01[1] == Approx(1e-4));
  CHECK(steps_01 < steps_1);
  CHECK(error_01 > error_1);

  using ChainIntegrator = typename TestType::template Integrator<SpringChain>;
  SpringChain chain(3, 1.0, 1.0);  // no angles: the weight changes nothing
  Options weighted;
  weighted.rotational_accuracy_weight = 0.1;
  ChainIntegrator integrator(chain, weighted, 0.0, chain.mode(1), Eigen::VectorXd::Zero(3));
  CHECK(integrator.absolute_tolerances().head(3).isConstant(weighted.absolute_tolerance));
  CHECK(integrator.absolute_tolerances().tail(3).isConstant(weighted.rate_absolute_tolerance));

  weighted.rotational_accuracy_weight = 0.001;
  CHECK_THROWS_AS(ChainIntegrator(chain, weighted, 0.0, chain.mode(1), Eigen::VectorXd::Zero(3)),
                  fetire::ArgumentError);
}

TEMPLATE_TEST_CASE("Ida and Cvode: a system that cannot be evaluated from t = 0.3 s on stops with IntegrationError "
                   "at that time",
                   "[integrate][fast]", IdaFamily, CvodeFamily) {
  FailingChain chain(0.3, false);
  typename TestType::template Integrator<FailingChain> integrator(chain, {}, 0.0, chain.mode(1),
                                                                  Eigen::VectorXd::Zero(chain.size()));
  bool thrown = false;
  try {
    while (integrator.time() < 1.0) integrator.step(1.0);
  } catch (const fetire::integrate::IntegrationError& error) {
    thrown = true;
    INFO(error.what());
    CHECK(error.time() <= 0.3);
    CHECK(error.time() > 0.3 - 1e-3);
    CHECK(integrator.time() == error.time());  // the state stays at the last accepted step
    CHECK(std::string(error.what()).find(TestType::flag_prefix) != std::string::npos);
    CHECK(std::string(error.what()).find("element frame did not converge") != std::string::npos);
  }
  CHECK(thrown);
}

TEMPLATE_TEST_CASE("Ida and Cvode: a foreign exception of the system is carried out of SUNDIALS unchanged",
                   "[integrate][fast]", IdaFamily, CvodeFamily) {
  FailingChain chain(0.2, true);
  typename TestType::template Integrator<FailingChain> integrator(chain, {}, 0.0, chain.mode(1),
                                                                  Eigen::VectorXd::Zero(chain.size()));
  CHECK_THROWS_AS([&] { while (integrator.time() < 1.0) integrator.step(1.0); }(), std::logic_error);
  CHECK(integrator.time() <= 0.2);
}

TEMPLATE_TEST_CASE("Ida and Cvode: step stops at t_stop, reset restarts and keeps the statistics", "[integrate][fast]",
                   IdaFamily, CvodeFamily) {
  SpringChain chain(4, 1.0, 100.0);
  typename TestType::template Integrator<SpringChain> integrator(chain, tolerances<TestType>(1e-8), 0.0,
                                                                 chain.mode(1), Eigen::VectorXd::Zero(4));
  while (integrator.time() < 0.25) integrator.step(0.25);
  CHECK(integrator.time() == 0.25);
  const double omega = chain.natural_frequency(1);
  CHECK((integrator.q() - std::cos(omega * 0.25) * chain.mode(1)).template lpNorm<Eigen::Infinity>() < 1e-6);
  // q_ddot is consistent: M q_ddot + K q = 0 for the chain.
  chain.evaluate(0.25, integrator.q(), integrator.q_dot(), integrator.q_ddot(), false);
  CHECK(chain.residual().template lpNorm<Eigen::Infinity>() < 1e-4 * 100.0);
  CHECK_THROWS_AS(integrator.step(0.25), fetire::ArgumentError);

  const long long steps = integrator.statistics().steps;
  integrator.reset(1.0, chain.mode(1), Eigen::VectorXd::Zero(4));
  CHECK(integrator.time() == 1.0);
  while (integrator.time() < 1.25) integrator.step(1.25);
  CHECK(integrator.statistics().steps > steps);
  CHECK((integrator.q() - std::cos(omega * 0.25) * chain.mode(1)).template lpNorm<Eigen::Infinity>() < 1e-6);
}
