#pragma once
/// \file
/// Static equilibrium of a supported tire (tire/tire_system.hpp, or any StaticSystem such as
/// the rig's wheel on its hub coupling): F(q, 0, 0) = 0 for the
/// system's coordinates, with its rim support (a vertical load on a hub free only in height)
/// and its road contact, solved by KINSOL or Ipopt (solve/). At rest on a fixed ground no
/// bristle has a sliding velocity and, within one solve, every bristle keeps the anchors of the last
/// accepted step (a bristle that first touches within the solve has none): the equilibrium
/// of a tire put down on the road without rolling. The manual's equilibrium with friction
/// off (33.3.13) is the same solve with the law's friction disabled.

#include <cmath>
#include <concepts>
#include <string>
#include <utility>

#include "fetire/core/error.hpp"
#include "fetire/solve/ipopt.hpp"
#include "fetire/solve/kinsol.hpp"
#include "fetire/solve/nonlinear_system.hpp"
#include "fetire/tire/inflation.hpp"
#include "fetire/tire/static_equilibrium_options.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::tire {

/// What static_equilibrium() needs of a system: a SecondOrderSystem (evaluate, residual,
/// jacobian_q, size) that says which coordinates are angles and on which ground it stands
/// (tire::TireSystem, rig::HubCoupledSystem, rig::RigSystem).
template <typename S>
concept StaticSystem = requires(S& s, const S& c, double t, const VectorX& q, Eigen::Index k) {
  { c.size() } -> std::convertible_to<Eigen::Index>;
  s.evaluate(t, q, q, q, true);
  { c.residual() } -> std::convertible_to<const VectorX&>;
  c.jacobian_q();
  { c.coordinate_is_angle(k) } -> std::convertible_to<bool>;
  { c.ground() } -> std::convertible_to<const road::Ground*>;
};

/// A system at rest as a solve::SquareSystem (F(q, 0, 0), dF/dq).
template <StaticSystem System>
class StaticTireSystem {
public:
  StaticTireSystem(System& system, double time) : system_(system), time_(time), zero_(VectorX::Zero(system.size())) {}
  Eigen::Index size() const { return system_.size(); }
  void residual(const VectorX& q, VectorX& r) {
    system_.evaluate(time_, q, zero_, zero_, false);
    r = system_.residual();
  }
  void jacobian(const VectorX& q, solve::SparseJacobian& J) {
    system_.evaluate(time_, q, zero_, zero_, true);
    J = system_.jacobian_q();
  }

private:
  System& system_;
  double time_;
  VectorX zero_;
};

/// The solved state: system coordinates and the solver's numbers.
struct StaticEquilibriumResult {
  VectorX q;  ///< system coordinates (TireSystem::wheel_coordinates gives the wheel's)
  solve::NonlinearSolveResult solve;
};

/// The static equilibrium of `system` at time `time`, from `start` (system coordinates).
/// The contact state is not advanced: call system.accept_step(time, q, 0) to take the
/// result as a state (anchors, contact outputs).
/// \throws solve::NonlinearSolveError when the solve does not converge
template <StaticSystem System>
StaticEquilibriumResult static_equilibrium(System& system, const VectorX& start, double time = 0.0,
                                           const StaticEquilibriumOptions& options = {}) {
  require_argument(start.size() == system.size(), "static_equilibrium: start size", start.size(),
                   std::to_string(system.size()) + " system coordinates");
  require_argument(options.force_scale > 0.0, "StaticEquilibriumOptions.force_scale [N]", options.force_scale, "> 0");
  // At rest on a moving ground every bristle would slide: a static state needs a fixed one.
  require_argument(system.ground() == nullptr || system.ground()->velocity.norm() == 0.0,
                   "static_equilibrium: ground velocity [m/s]",
                   system.ground() ? system.ground()->velocity.norm() : 0.0, "0 (a tire at rest on a fixed ground)");
  StaticTireSystem<System> square(system, time);
  solve::NonlinearSolveOptions solve_options;
  solve_options.residual_tolerance = options.residual_tolerance;
  solve_options.max_iterations = options.max_iterations;
  solve_options.max_step = 1e12;  // the line search controls the step (tire/inflation.hpp)
  solve_options.x_scale.resize(system.size());
  solve_options.f_scale.resize(system.size());
  for (Eigen::Index k = 0; k < system.size(); ++k) {
    const bool angle = system.coordinate_is_angle(k);
    solve_options.x_scale[k] = angle ? 1e-2 : 1e-3;
    solve_options.f_scale[k] = angle ? options.force_scale * 1e-2 : options.force_scale;
  }
  StaticEquilibriumResult result;
  result.q = start;
  result.solve = options.solver == EquilibriumSolver::kinsol ? solve::solve_with_kinsol(square, result.q, solve_options)
                                                             : solve::solve_with_ipopt(square, result.q, solve_options);
  return result;
}

} // namespace fetire::tire
