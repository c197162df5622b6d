#pragma once
// What the tests of the SUNDIALS integrators share (test_sundials_shell.cpp, test_ida.cpp,
// test_cvode.cpp): Ida and Cvode as parameters of TEMPLATE_TEST_CASE, random vectors, the
// accuracy allowed to a dense solve, and the set-up of the checks of the EliminationSolver
// against a dense solve of the full 2n x 2n Newton system.

#include <limits>
#include <random>

#include <Eigen/Core>
#include <Eigen/Dense>

#include <catch2/catch.hpp>

#include "fetire/integrate/cvode.hpp"
#include "fetire/integrate/ida.hpp"
#include "fetire/integrate/sundials_common.hpp"
#include "systems.hpp"

namespace fetire::test {

/// Ida as a TEMPLATE_TEST_CASE parameter: `typename TestType::template Integrator<System>`.
struct IdaFamily {
  template <class S>
  using Integrator = integrate::Ida<S>;
  static constexpr const char* flag_prefix = "IDA_";  ///< of IDA's return flags (IDA_REP_RES_ERR, ...)
};

/// Cvode as a TEMPLATE_TEST_CASE parameter.
struct CvodeFamily {
  template <class S>
  using Integrator = integrate::Cvode<S>;
  static constexpr const char* flag_prefix = "CV_";  ///< of CVODE's return flags (CV_REPTD_RHSFUNC_ERR, ...)
};

/// Uniform random entries in [-1, 1].
inline Eigen::VectorXd random_vector(std::mt19937& random, Eigen::Index size) {
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd v(size);
  for (auto& x : v) x = uniform(random);
  return v;
}

/// The forward error a backward-stable solve of J x = b may have: 100 eps cond_2(J).
inline double solve_accuracy(const Eigen::MatrixXd& J) {
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
  return 100.0 * std::numeric_limits<double>::epsilon() * sigma[0] / sigma[sigma.size() - 1];
}

/// An EliminationSolver of `form` on the pattern of a system's first evaluation, initialized,
/// with its context and four 2n-vectors, for the solver's matrix callback (ida_jacobian,
/// cvode_linear_system) and SUNLinSolSetup / SUNLinSolSolve called by hand.
struct EliminationBench {
  using Vector = integrate::detail::SunVectorPtr;

  integrate::detail::FixedPattern pattern;
  Eigen::Index n;
  integrate::detail::SunContextPtr context;
  integrate::detail::SunLinearSolverPtr solver;
  Vector y, y_dot, x, b;  ///< y_dot: IDA's yp, CVODE's f(y)

  template <integrate::SecondOrderSystem S>
  EliminationBench(integrate::detail::NewtonForm form, S& system, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0)
      : pattern(integrate::detail::first_evaluation(system, "test", 0.0, q0, v0)), n(pattern.n) {
    SUNContext context_handle = nullptr;
    REQUIRE(SUNContext_Create(nullptr, &context_handle) == 0);
    context.reset(context_handle);
    solver.reset(integrate::detail::EliminationSolver::create(form, pattern, context.get(), "test"));
    REQUIRE(SUNLinSolInitialize(solver.get()) == SUNLS_SUCCESS);
    for (Vector* v : {&y, &y_dot, &x, &b}) v->reset(N_VNew_Serial(2 * n, context.get()));
  }
  integrate::detail::EliminationSolver& newton() { return integrate::detail::EliminationSolver::of(solver.get()); }
  SUNMatrix matrix() { return newton().matrix.get(); }  ///< N, SUNDIALS' "A"
  Eigen::Map<Eigen::VectorXd> values(const Vector& v) const {
    return Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(v.get()), 2 * n);
  }
};

} // namespace fetire::test
