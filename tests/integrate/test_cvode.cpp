// Tests of integrate/cvode.hpp: SUNDIALS CVODE (BDF, Newton, block-eliminated KLU solve) on
// the first-order ODE form: constant_mass against the general path, Ida on the same free
// vibration, and a dense solve of the full Newton system I - gamma J. The checks Cvode shares
// with Ida (analytic solutions, the controls, failures, reset) are in test_sundials_shell.cpp.
#include "fetire/integrate/cvode.hpp"

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include <catch2/catch.hpp>

#include "fetire/integrate/ida.hpp"
#include "sundials_fixtures.hpp"
#include "systems.hpp"

namespace {

using fetire::integrate::Cvode;
using fetire::integrate::Ida;
using fetire::test::mode_one_error;
using fetire::test::random_vector;
using fetire::test::RandomSystem;
using fetire::test::solve_accuracy;
using fetire::test::SpringChain;

constexpr auto tolerances = fetire::test::tolerances<fetire::integrate::CvodeOptions>;

} // namespace

TEST_CASE("Cvode with constant_mass gives the damped first mode as it does without", "[integrate][fast]") {
  SpringChain probe(5, 1.0, 100.0);
  const double beta = 2.0 * 0.05 / probe.natural_frequency(1);  // zeta_1 = 0.05
  SpringChain chain(5, 1.0, 100.0, beta);
  const double t_end = 3.0 * 2.0 * M_PI / chain.natural_frequency(1);
  const double tight = mode_one_error<Cvode>(chain, tolerances(1e-8), t_end);
  auto constant = tolerances(1e-8);
  constant.constant_mass = true;
  const double tight_constant_mass = mode_one_error<Cvode>(chain, constant, t_end);
  INFO("max error: " << tight << " at tol 1e-8, " << tight_constant_mass << " at tol 1e-8 with constant_mass");
  CHECK(tight_constant_mass == Approx(tight).epsilon(1e-6));  // the same algorithm, fewer evaluations
}

TEST_CASE("Cvode and Ida agree on a free vibration of a spring chain from a random displacement",
          "[integrate][fast]") {
  SpringChain chain(8, 2.0, 300.0, 1e-3);
  std::mt19937 random(12345);
  const Eigen::VectorXd q0 = random_vector(random, 8);
  fetire::integrate::CvodeOptions cvode_options;
  fetire::integrate::IdaOptions ida_options;
  for (fetire::integrate::SundialsOptions* o :
       {static_cast<fetire::integrate::SundialsOptions*>(&cvode_options),
        static_cast<fetire::integrate::SundialsOptions*>(&ida_options)}) {
    o->relative_tolerance = 1e-9;
    o->absolute_tolerance = 1e-11;
    o->rate_absolute_tolerance = 1e-10;
  }
  Cvode<SpringChain> cvode(chain, cvode_options, 0.0, q0, Eigen::VectorXd::Zero(8));
  Ida<SpringChain> ida(chain, ida_options, 0.0, q0, Eigen::VectorXd::Zero(8));
  double difference = 0.0;
  for (int k = 1; k <= 40; ++k) {
    const double t_out = 0.05 * k;
    while (cvode.time() < t_out) cvode.step(t_out);
    while (ida.time() < t_out) ida.step(t_out);
    REQUIRE(cvode.time() == t_out);
    REQUIRE(ida.time() == t_out);
    difference = std::max(difference, (cvode.q() - ida.q()).lpNorm<Eigen::Infinity>());
  }
  INFO("largest difference " << difference << " m; steps CVODE " << cvode.statistics().steps << ", IDA "
                             << ida.statistics().steps);
  CHECK(difference < 1e-6 * q0.lpNorm<Eigen::Infinity>());
  CHECK((cvode.q_ddot() - ida.q_ddot()).lpNorm<Eigen::Infinity>() < 1e-4 * (300.0 / 2.0));
}

TEST_CASE("Cvode's linear solver gives the dense solution of the full 2n x 2n Newton system I - gamma J",
          "[integrate][fast]") {
  namespace detail = fetire::integrate::detail;
  const int n = 6;
  RandomSystem system(n, 99);
  std::mt19937 random(3);
  const Eigen::VectorXd q0 = random_vector(random, n), v0 = random_vector(random, n);
  fetire::test::EliminationBench bench(detail::NewtonForm::ode, system, q0, v0);
  detail::CvodeData<RandomSystem> data(system, bench.pattern, false);
  data.newton = &bench.newton();
  SUNMatrix A = bench.matrix();
  auto values = [&](const detail::SunVectorPtr& v) { return bench.values(v); };
  const auto &y = bench.y, &fy = bench.y_dot, &x = bench.x, &b = bench.b;
  values(y) = random_vector(random, 2 * n);
  values(fy) = random_vector(random, 2 * n);
  values(b) = random_vector(random, 2 * n);

  // CVODE's linear-system call at (y, f(y)) with gamma; the dense I - gamma J there, with
  // J = [[0, I], [-M^-1 K, -M^-1 C]] and K = dF/dq at the q of y.
  auto linear_system_call = [&](double gamma, bool jacobian_ok) {
    sunbooleantype jacobian_current = SUNFALSE;
    REQUIRE(detail::cvode_linear_system<RandomSystem>(0.2, y.get(), fy.get(), A, jacobian_ok ? SUNTRUE : SUNFALSE,
                                                      &jacobian_current, gamma, &data, nullptr, nullptr,
                                                      nullptr) == 0);
    CHECK(jacobian_current == (jacobian_ok ? SUNFALSE : SUNTRUE));
    system.evaluate(0.2, values(y).head(n), values(y).tail(n), values(fy).tail(n), true);
    const Eigen::MatrixXd M = Eigen::MatrixXd(system.mass());
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd J(2 * n, 2 * n);
    J << Eigen::MatrixXd::Zero(n, n), I, -M.lu().solve(Eigen::MatrixXd(system.jacobian_q())),
        -M.lu().solve(Eigen::MatrixXd(system.jacobian_qdot()));
    return Eigen::MatrixXd(Eigen::MatrixXd::Identity(2 * n, 2 * n) - gamma * J);
  };
  auto check_solve = [&](const Eigen::MatrixXd& newton_matrix) {
    REQUIRE(SUNLinSolSetup(bench.solver.get(), A) == SUNLS_SUCCESS);
    REQUIRE(SUNLinSolSolve(bench.solver.get(), A, x.get(), b.get(), 0.0) == SUNLS_SUCCESS);
    const Eigen::VectorXd exact = newton_matrix.partialPivLu().solve(Eigen::VectorXd(values(b)));
    const double allowed = solve_accuracy(newton_matrix);
    INFO("relative error " << (values(x) - exact).norm() / exact.norm() << ", allowed " << allowed);
    CHECK((values(x) - exact).norm() <= allowed * exact.norm());
  };
  check_solve(linear_system_call(0.02, false));
  // CVODE keeps the Jacobians (jok) and renews only gamma: N is rebuilt from the saved ones.
  check_solve(linear_system_call(0.5, true));
}
