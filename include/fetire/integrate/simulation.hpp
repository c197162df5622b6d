#pragma once
/// \file
/// Simulation<System, IntegratorT>: the driver of a time integration. It owns an
/// integrator IntegratorT<System> (integrate/integrator.hpp) built on a system held by
/// reference, steps it to a given time, calls observers after every accepted step, stops
/// at an optional event, reports progress, and turns an IntegrationError into a RunResult
/// that says when and why the run stopped (everything observed until then stays valid).
/// equilibrium_by_integration() is the specification's fallback for the equilibrium
/// (33.3.13.2.1): integrate until the kinetic energy has died out, keep the coordinates.
/// Theory and usage: docs/theory/integrators.md, "Simulation driver".

#include <cmath>
#include <exception>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fetire/core/error.hpp"
#include "fetire/integrate/integrator.hpp"
#include "fetire/integrate/run_result.hpp"
#include "fetire/integrate/second_order_system.hpp"

namespace fetire::integrate {

/// A state to save and restart from (integrate/state_file.hpp writes it to JSON).
struct State {
  double time = 0.0;         ///< s
  Eigen::VectorXd q;         ///< coordinates, m and rad
  Eigen::VectorXd q_dot;     ///< rates, m/s and rad/s
  /// Named blocks of history state that the system keeps outside q (e.g. bristle stick
  /// anchors); filled and applied by the caller, the integrator does not see them.
  std::map<std::string, Eigen::VectorXd> history;
};

/// The driver (see the file comment).
template <SecondOrderSystem System, template <class> class IntegratorT>
  requires Integrator<IntegratorT<System>>
class Simulation {
public:
  using IntegratorType = IntegratorT<System>;
  using Options = typename IntegratorType::Options;
  /// Called after every accepted step with (t in s, q, q_dot).
  using Observer = std::function<void(double, const Eigen::VectorXd&, const Eigen::VectorXd&)>;
  /// Returns true at the first accepted step where the run shall stop.
  using StopEvent = std::function<bool(double, const Eigen::VectorXd&, const Eigen::VectorXd&)>;
  /// Receives the fraction of run_to's interval done, in (0, 1].
  using Progress = std::function<void(double)>;

  /// Builds the integrator IntegratorT<System>(system, options, t0, q0, q_dot0).
  /// \param system held by reference; must outlive the simulation
  Simulation(System& system, const Options& options, double t0, const Eigen::VectorXd& q0,
             const Eigen::VectorXd& q_dot0)
      : system_(system), integrator_(system, options, t0, q0, q_dot0) {}

  /// Starts from a saved state (its history blocks are the caller's to apply to the system).
  Simulation(System& system, const Options& options, const State& state)
      : Simulation(system, options, state.time, state.q, state.q_dot) {}

  void add_observer(Observer observer) { observers_.push_back(std::move(observer)); }

  /// Sets the stop event; `reason` becomes RunResult::message when it fires.
  void set_stop_event(StopEvent event, std::string reason = "stop event") {
    stop_event_ = std::move(event);
    stop_reason_text_ = std::move(reason);
  }
  void clear_stop_event() { stop_event_ = nullptr; }

  void set_progress(Progress progress) { progress_ = std::move(progress); }

  /// At most this many accepted steps per run_to (0: no limit).
  void set_max_steps(long long max_steps) {
    require_argument(max_steps >= 0, "max_steps", max_steps, ">= 0 (0: no limit)");
    max_steps_ = max_steps;
  }

  /// Steps until t_end (s), the stop event or an error. An IntegrationError does not
  /// escape: the result says where and why, and the state stays at the last accepted step.
  /// \throws ArgumentError for t_end before the current time; exceptions of observers and
  ///         callbacks pass through.
  RunResult run_to(double t_end) {
    require_argument(t_end >= time(), "t_end", t_end, "a time not before the current time " + std::to_string(time()));
    RunResult result;
    const double t_start = time();
    while (time() < t_end) {
      try {
        integrator_.step(t_end);
      } catch (const IntegrationError& e) {
        return stopped(result, e.what(), e.step(), std::current_exception());
      } catch (const NumericalError& e) {
        return stopped(result, e.what(), 0.0, std::current_exception());
      }
      ++result.steps;
      const double t = time();
      for (const Observer& observer : observers_) observer(t, q(), q_dot());
      if (progress_) progress_((t - t_start) / (t_end - t_start));
      if (stop_event_ && stop_event_(t, q(), q_dot())) {
        result.stop_reason = StopReason::stop_event;
        result.message = stop_reason_text_;
        result.time = t;
        return result;
      }
      if (max_steps_ > 0 && result.steps >= max_steps_ && t < t_end) {
        result.stop_reason = StopReason::max_steps;
        result.message = "stopped after " + std::to_string(result.steps) + " steps (set_max_steps)";
        result.time = t;
        return result;
      }
    }
    result.completed = true;
    result.stop_reason = StopReason::end_time;
    result.time = time();
    return result;
  }

  /// Restarts the integrator from (t, q, q_dot) (IntegratorT::reset).
  void reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) { integrator_.reset(t, q, q_dot); }
  /// Restarts from a saved state (history blocks: the caller's).
  void restore(const State& state) { reset(state.time, state.q, state.q_dot); }
  /// The state after the last accepted step, without history blocks.
  State state() const { return State{time(), q(), q_dot(), {}}; }

  double time() const { return integrator_.time(); }
  const Eigen::VectorXd& q() const { return integrator_.q(); }
  const Eigen::VectorXd& q_dot() const { return integrator_.q_dot(); }
  IntegratorType& integrator() { return integrator_; }
  const IntegratorType& integrator() const { return integrator_; }
  System& system() { return system_; }

private:
  RunResult& stopped(RunResult& result, const char* what, double step, std::exception_ptr error) {
    result.completed = false;
    result.stop_reason = StopReason::integration_error;
    result.time = time();
    result.message = what;
    result.failed_step = step;
    result.error = std::move(error);
    return result;
  }

  System& system_;
  IntegratorType integrator_;
  std::vector<Observer> observers_;
  StopEvent stop_event_;
  std::string stop_reason_text_ = "stop event";
  Progress progress_;
  long long max_steps_ = 0;
};

/// Settings of equilibrium_by_integration.
struct EquilibriumByIntegrationOptions {
  double kinetic_energy_threshold = 1e-6;  ///< J: "at rest" below this
  /// s after t0: the energy test counts only after this time, or after the energy was
  /// once above the threshold (a start from rest is below it at once).
  double minimum_time = 0.0;
  /// s: the energy must stay below the threshold this long (kinetic energy vanishes twice
  /// per period of an oscillation; take at least half the longest period).
  double settle_time = 0.0;
  double maximum_time = 10.0;  ///< s after t0: give up (result.converged = false)
};

/// The outcome of equilibrium_by_integration.
struct EquilibriumByIntegrationResult {
  bool converged = false;    ///< the energy test was met
  Eigen::VectorXd q;         ///< coordinates at the end (use with zero rates), m and rad
  double time = 0.0;         ///< s
  double kinetic_energy = 0.0;  ///< J, at the end
  RunResult run;             ///< how the integration ended
};

/// Equilibrium by integration of the equations of motion (33.3.13.2.1, the fallback when
/// the direct solve of the equilibrium equations diverges): start from q0 at rest,
/// integrate with IntegratorT until the kinetic energy 1/2 q_dot^T M q_dot stays below the
/// threshold, return the coordinates (to be used with zero velocities). The system should
/// dissipate (damping, or rho_infinity < 1 for the high modes). M is the system's mass()
/// from its latest Jacobian evaluation.
/// \param q0 starting coordinates (the specification starts from zero), m and rad
template <template <class> class IntegratorT, SecondOrderSystem System>
  requires Integrator<IntegratorT<System>>
EquilibriumByIntegrationResult equilibrium_by_integration(System& system,
                                                          const typename IntegratorT<System>::Options& options,
                                                          double t0, const Eigen::VectorXd& q0,
                                                          const EquilibriumByIntegrationOptions& equilibrium = {}) {
  require_argument(equilibrium.kinetic_energy_threshold > 0.0, "kinetic_energy_threshold",
                   equilibrium.kinetic_energy_threshold, "> 0 (J)");
  require_argument(equilibrium.maximum_time > 0.0, "maximum_time", equilibrium.maximum_time, "> 0 (s)");
  require_argument(equilibrium.settle_time >= 0.0 && equilibrium.minimum_time >= 0.0, "settle_time",
                   equilibrium.settle_time, ">= 0 (s), and minimum_time >= 0");
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(q0.size());
  Simulation<System, IntegratorT> simulation(system, options, t0, q0, rest);
  const auto kinetic_energy = [&system](const Eigen::VectorXd& q_dot) {
    return 0.5 * q_dot.dot(system.mass() * q_dot);
  };
  bool was_above = false;
  double below_since = std::nan("");
  simulation.set_stop_event(
      [&](double t, const Eigen::VectorXd&, const Eigen::VectorXd& q_dot) {
        if (kinetic_energy(q_dot) >= equilibrium.kinetic_energy_threshold) {
          was_above = true;
          below_since = std::nan("");
          return false;
        }
        if (!was_above && t - t0 < equilibrium.minimum_time) return false;
        if (std::isnan(below_since)) below_since = t;
        return t - below_since >= equilibrium.settle_time;
      },
      "kinetic energy below the threshold");
  EquilibriumByIntegrationResult result;
  result.run = simulation.run_to(t0 + equilibrium.maximum_time);
  result.converged = result.run.stop_reason == StopReason::stop_event;
  result.q = simulation.q();
  result.time = simulation.time();
  result.kinetic_energy = kinetic_energy(simulation.q_dot());
  return result;
}

} // namespace fetire::integrate
