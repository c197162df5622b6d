#pragma once
/// \file
/// The integrator seam: a time integrator is a class template `I<System>` over a
/// SecondOrderSystem (integrate/second_order_system.hpp), in the spirit of Boost.Odeint's
/// steppers: the system is a model of a concept, the stepper is a policy, and the driver
/// (integrate/simulation.hpp) calls observers after each accepted step. Switching
/// integrator is one template argument.
///
/// | expression | meaning |
/// |---|---|
/// | `typename I::Options` | the integrator's settings; a default-constructed one works |
/// | `I(system, options, t0, q0, q_dot0)` | starts at time t0 from coordinates q0 and rates q_dot0 (consistent accelerations are the integrator's business); keeps a reference to the system |
/// | `i.step(t_stop)` | takes ONE accepted step, never beyond t_stop, calls `system.accept_step` after it, and returns the new time; throws IntegrationError (time, step size, cause) when it cannot go on — the state then stays at the last accepted step |
/// | `i.reset(t, q, q_dot)` | restarts from a state (a loaded state, a changed model): forgets history, keeps statistics |
/// | `i.time()`, `i.q()`, `i.q_dot()`, `i.q_ddot()` | the state after the last accepted step |
/// | `i.statistics()` | IntegratorStatistics: counts for benchmarks |
/// | `I::name` | a short name for reports |

#include <concepts>
#include <iomanip>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "fetire/core/error.hpp"
#include "fetire/integrate/second_order_system.hpp"

namespace fetire::integrate {

/// Counters of an integrator (for benchmarks and reports).
struct IntegratorStatistics {
  long long steps = 0;                 ///< accepted steps
  long long failed_steps = 0;          ///< rejected attempts (error test or Newton failure)
  long long residual_evaluations = 0;  ///< system.evaluate calls without Jacobians
  long long jacobian_evaluations = 0;  ///< system.evaluate calls with Jacobians
  long long factorizations = 0;        ///< sparse LU factorizations of the Newton matrix
  long long newton_iterations = 0;
  long long local_factorizations = 0;  ///< generalized-alpha's local correction: factorisations of the corrected block
  long long local_coordinates = 0;     ///< the sum of those blocks' sizes (mean = / local_factorizations)
  long long symmetric_reuses = 0;      ///< generalized-alpha's symmetry cache: steps with a matrix made at another phase, shifted
  double last_step = 0.0;              ///< size of the last accepted step, s
  /// Wall time by phase (generalized-alpha only; zero for the SUNDIALS integrators), s: the
  /// system's evaluations without and with Jacobians, the Newton matrix's assembly and
  /// factorisation, its solves, and the local correction (the system's local change, the
  /// block's selection and factorisation, and its solves).
  double residual_seconds = 0.0, jacobian_seconds = 0.0, factorization_seconds = 0.0, solve_seconds = 0.0,
         local_seconds = 0.0;
};

/// An integration that cannot go on: where and why. The integrator's state stays at its
/// last accepted step.
class IntegrationError : public NumericalError {
public:
  IntegrationError(const std::string& integrator, double time, double step, const std::string& cause)
      : NumericalError(message(integrator, time, step, cause)), time_(time), step_(step) {}
  double time() const noexcept { return time_; }
  double step() const noexcept { return step_; }

private:
  static std::string message(const std::string& integrator, double time, double step, const std::string& cause) {
    std::ostringstream text;
    text << std::setprecision(9) << integrator << ": integration stopped at t = " << time << " s (step " << step
         << " s): " << cause;
    return text.str();
  }
  double time_, step_;
};

/// An integrator (see the table above).
template <typename I>
concept Integrator = requires(I& i, const I& ci, double t, const Eigen::VectorXd& v) {
  typename I::Options;
  { I::name } -> std::convertible_to<const char*>;
  { i.step(t) } -> std::convertible_to<double>;
  i.reset(t, v, v);
  { ci.time() } -> std::convertible_to<double>;
  { ci.q() } -> std::convertible_to<const Eigen::VectorXd&>;
  { ci.q_dot() } -> std::convertible_to<const Eigen::VectorXd&>;
  { ci.q_ddot() } -> std::convertible_to<const Eigen::VectorXd&>;
  { ci.statistics() } -> std::convertible_to<const IntegratorStatistics&>;
};

} // namespace fetire::integrate
