#pragma once
/// \file
/// The rig's static tests (33.3.13.4, tests 1-5 of the series 33.3.14.1) as static
/// equilibria of the tire on the flat road, hub held except its height:
///  - equilibrium at a given load, friction off (33.3.13.4.1), by a static solve (KINSOL or
///    Ipopt); when the solve fails, by integration as the manual's fallback (33.3.13.2.1): the
///    wheel released under the load with a damper on the hub's height until it is at rest,
///    then the static solve again from there. The minimum-load equilibrium (load = the tire's
///    weight) gives the unloaded radius R0 (33.3.14.1);
///  - deflection R0 - (centre height above the road) and contact patch length;
///  - with a hub coupling (RigTireOptions::hub_coupling) the rig measures at the hub, as a
///    real rig does: R0, the deflection and Kz from the hub's height, Kx, Ky, Kaz from the
///    hub's shift and turn, so that tire and bushing act as springs in series;
///  - vertical stiffness Kz = dF/d(deflection) from equilibria at load (1 +- load_step);
///  - longitudinal and lateral stiffnesses Kx, Ky and the yaw stiffness Kaz: from the loaded
///    equilibrium the bristles stick where they touch (anchors at their contact points),
///    friction on, the hub shifted by +-shift along x or y, or turned by +-yaw about Z; the
///    road's force (moment) on the tire against the shift: Kx = -dFx/dx, Ky = -dFy/dy,
///    Kaz = -dMz/dalpha (central differences). The manual reaches the same states by slow
///    shifts in time (its "stiffness section computation time"); a static solve is that
///    limit without the time;
///  - the rotation-Z sticking factor k_mz (33.3.14.4): with every bristle of the loaded patch
///    sliding at f0 N_i against a turn about the patch centre, M_z,max = f0 sum N_i r_i, so
///    k_mz = sum N_i r_i / sum N_i, r_i the bristle's horizontal distance from the
///    normal-force-weighted centre of the patch (the upper estimate the manual describes).
/// Derivations and choices: docs/theory/rig.md.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "fetire/contact/road_contact.hpp"
#include "fetire/core/error.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/integrate/simulation.hpp"
#include "fetire/rig/options.hpp"
#include "fetire/rig/results.hpp"
#include "fetire/rig/rig_system.hpp"
#include "fetire/rig/rig_tire.hpp"
#include "fetire/solve/nonlinear_system.hpp"
#include "fetire/tire/static_equilibrium.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

/// The tire at rest on the road under a load (friction off), in wheel coordinates.
struct LoadedState {
  double load = 0.0;            ///< hub load, N (downwards)
  VectorX q;                    ///< all wheel coordinates at equilibrium
  RimPose hub_pose = RimPose::Zero();  ///< the hub's coordinates (without hub coupling: the rim's)
  double centre_height = 0.0;   ///< wheel centre above the road: the loaded radius, m
  /// The hub's centre above the road, m: what the rig measures (deflection, Kz, R0). Without
  /// hub coupling the rim is the hub and it equals centre_height; with it, it is lower by the
  /// bushing's deflection under the load.
  double hub_height = 0.0;
  contact::ContactTotals totals;             ///< the contact outputs at equilibrium
  std::vector<contact::BristleResult> bristles;  ///< per bristle (contact points, forces)
  int iterations = 0;           ///< nonlinear solver iterations
  bool by_integration = false;  ///< the state was first brought to rest by integration
  double integration_time = 0.0;   ///< s simulated to rest (by_integration)
  double integration_centre_height = 0.0;  ///< centre height at rest by integration, before the final solve, m
  std::string solve_failure;    ///< why the first static solve failed (solve_or_integration), else empty
};

namespace detail {

inline RimPose rest_pose() { return RimPose::Zero(); }

/// The static equilibrium of `system` from the wheel coordinates `start` (the hub where the
/// rim is), accepted (the contact outputs and anchors of `contact_data` describe it
/// afterwards): its wheel coordinates, and the hub's in `hub_pose` if given.
template <element::ElementFormulation E, RigContactLaw Law>
VectorX settle(RigSystem<E, Law>& system, const VectorX& start, const tire::StaticEquilibriumOptions& options,
               int* iterations = nullptr, RimPose* hub_pose = nullptr) {
  const tire::StaticEquilibriumResult rest = tire::static_equilibrium(system, system.system_coordinates(start), 0.0, options);
  system.accept_step(0.0, rest.q, VectorX::Zero(rest.q.size()));
  if (iterations) *iterations = rest.solve.iterations;
  if (hub_pose) *hub_pose = system.hub_pose(rest.q);
  return system.wheel_coordinates(rest.q);
}

/// k_mz (see the file comment) from the bristles of a loaded state.
inline double sticking_factor(const std::vector<contact::BristleResult>& bristles) {
  double total = 0.0;
  Vector3 centre = Vector3::Zero();
  for (const contact::BristleResult& b : bristles)
    if (b.in_contact) {
      total += b.normal_force;
      centre += b.normal_force * b.contact_point;
    }
  if (!(total > 0.0)) return 0.0;
  centre /= total;
  double moment_arm = 0.0;
  for (const contact::BristleResult& b : bristles)
    if (b.in_contact) moment_arm += b.normal_force * (b.contact_point - centre).head<2>().norm();
  return moment_arm / total;
}

/// The wheel released at rest from `start` under `load`, friction off, a damper on the hub's
/// height, integrated until it is at rest (33.3.13.2.1): its wheel coordinates then.
/// \throws solve::NonlinearSolveError when it does not come to rest
template <element::ElementFormulation E, RigContactLaw Law>
VectorX rest_by_integration(RigTire<E, Law>& rig, double load, const VectorX& start, const StaticTestOptions& options,
                            LoadedState& state) {
  require_argument(options.integration_hub_damping > 0.0, "StaticTestOptions.integration_hub_damping [N s/m]",
                   options.integration_hub_damping, "> 0");
  contact::ContactData contact_data(rig.contact_model(false).layout);
  tire::RimSupport support = tire::RimSupport::vertical_load(rest_pose(), -load);
  support.damping[2] = options.integration_hub_damping;
  RigSystem<E, Law> system(rig, support, false, contact_data, rig.ground());
  integrate::GeneralizedAlphaOptions alpha;
  alpha.rho_infinity = 0.5;
  alpha.step = 5e-4;
  alpha.keep_decomposition_steps = 10;
  integrate::EquilibriumByIntegrationOptions rest;
  rest.kinetic_energy_threshold = 1e-4;
  rest.settle_time = 0.02;
  rest.maximum_time = 2.0;
  const VectorX q0 = system.system_coordinates(start);
  system.accept_step(0.0, q0, VectorX::Zero(q0.size()));
  const integrate::EquilibriumByIntegrationResult result =
      integrate::equilibrium_by_integration<integrate::GeneralizedAlpha>(system, alpha, 0.0, q0, rest);
  if (!result.converged) {
    solve::NonlinearSolveResult failure;
    failure.message = "load equilibrium by integration at " + std::to_string(load) + " N: not at rest after " +
                      std::to_string(result.time) + " s (kinetic energy " + std::to_string(result.kinetic_energy) +
                      " J; " + result.run.message + ")";
    throw solve::NonlinearSolveError(failure);
  }
  state.by_integration = true;
  state.integration_time = result.time;
  const VectorX wheel = system.wheel_coordinates(result.q);
  state.integration_centre_height = wheel[rig.model().rim_first() + 2] - rig.road_height();
  return wheel;
}

} // namespace detail

/// Equilibrium at `load` (N, > 0, downwards on the hub), friction off (33.3.13.4.1), hub free
/// in height only, from the wheel coordinates `start` (default: the inflated tire).
/// \throws ArgumentError for a bad load; solve::NonlinearSolveError when it does not converge
template <element::ElementFormulation E, RigContactLaw Law>
LoadedState loaded_equilibrium(RigTire<E, Law>& rig, double load, const StaticTestOptions& options = {},
                               const VectorX* start = nullptr) {
  require_argument(std::isfinite(load) && load > 0.0, "rig load [N]", load, "> 0");
  rig.reset_element_frames();
  contact::ContactData contact_data(rig.contact_model(false).layout);
  RigSystem<E, Law> system(rig, tire::RimSupport::vertical_load(detail::rest_pose(), -load), false, contact_data,
                           rig.ground());
  LoadedState state;
  state.load = load;
  const VectorX& from = start ? *start : rig.inflated().q;
  if (options.method == EquilibriumMethod::integration) {
    state.q = detail::settle<E>(system, detail::rest_by_integration(rig, load, from, options, state), options.solver,
                                &state.iterations, &state.hub_pose);
  } else {
    try {
      state.q = detail::settle<E>(system, from, options.solver, &state.iterations, &state.hub_pose);
    } catch (const solve::NonlinearSolveError& e) {
      if (options.method == EquilibriumMethod::solve) throw;
      state.solve_failure = e.what();
      rig.reset_element_frames();
      state.q = detail::settle<E>(system, detail::rest_by_integration(rig, load, from, options, state), options.solver,
                                  &state.iterations, &state.hub_pose);
    }
  }
  state.centre_height = state.q[rig.model().rim_first() + 2] - rig.road_height();
  state.hub_height = state.hub_pose[2] - rig.road_height();
  state.totals = contact_data.totals;
  state.bristles = contact_data.results;
  return state;
}

/// The unloaded radius R0: the centre height at the minimum load, the tire's weight (33.3.14.1).
template <element::ElementFormulation E, RigContactLaw Law>
LoadedState minimum_load_equilibrium(RigTire<E, Law>& rig, const StaticTestOptions& options = {}) {
  return loaded_equilibrium(rig, rig.tire_weight(), options);
}

/// The static tests at the loaded state `at` (see the file comment), with R0 from the
/// minimum-load equilibrium.
template <element::ElementFormulation E, RigContactLaw Law>
StaticResult static_tests(RigTire<E, Law>& rig, const LoadedState& at, double unloaded_radius,
                          const StaticTestOptions& options = {}) {
  require_argument(options.shift > 0.0, "StaticTestOptions.shift [m]", options.shift, "> 0");
  require_argument(options.yaw > 0.0, "StaticTestOptions.yaw [rad]", options.yaw, "> 0");
  require_argument(options.load_step > 0.0 && options.load_step < 0.5, "StaticTestOptions.load_step",
                   options.load_step, "in (0, 0.5)");
  StaticResult result;
  result.load = at.load;
  result.centre_height = at.centre_height;
  result.deflection = unloaded_radius - at.hub_height;
  result.contact_patch_length = at.totals.patch_length;
  result.bristles_in_contact = at.totals.bristles_in_contact;
  result.rot_z_sticking_factor = detail::sticking_factor(at.bristles);

  // Kz: equilibria at load (1 +- step), friction off.
  const LoadedState heavier = loaded_equilibrium(rig, at.load * (1.0 + options.load_step), options, &at.q);
  const LoadedState lighter = loaded_equilibrium(rig, at.load * (1.0 - options.load_step), options, &at.q);
  result.kz = (heavier.load - lighter.load) / (lighter.hub_height - heavier.hub_height);

  // Kx, Ky, Kaz: the bristles stuck at their loaded contact points, friction on, the hub
  // moved by `offset` (held there) and free in height under the same load.
  const auto shifted = [&](int coordinate, double offset) {
    contact::ContactData contact_data(rig.contact_model(true).layout);
    {
      // Anchors: accepting the loaded state with friction on sets each touching bristle's
      // anchor at its contact point (no deviation yet).
      RigSystem<E, Law> at_rest(rig, tire::RimSupport::vertical_load(detail::rest_pose(), -at.load), true, contact_data,
                                rig.ground());
      at_rest.accept_step(0.0, at_rest.system_coordinates(at.q, at.hub_pose), VectorX::Zero(at_rest.size()));
    }
    RimPose pose = detail::rest_pose();
    pose[coordinate] = offset;
    RigSystem<E, Law> system(rig, tire::RimSupport::vertical_load(pose, -at.load), true, contact_data, rig.ground());
    VectorX start = at.q;
    start[rig.model().rim_first() + coordinate] = offset;
    detail::settle<E>(system, start, options.solver);
    result.bristles_sliding_in_shifts = std::max(result.bristles_sliding_in_shifts, contact_data.totals.bristles_sliding);
    return contact_data.totals;
  };
  result.fx_plus = shifted(0, options.shift).force.x();
  result.fx_minus = shifted(0, -options.shift).force.x();
  result.fy_plus = shifted(1, options.shift).force.y();
  result.fy_minus = shifted(1, -options.shift).force.y();
  result.mz_plus = shifted(5, options.yaw).moment.z();
  result.mz_minus = shifted(5, -options.yaw).moment.z();
  result.kx = -(result.fx_plus - result.fx_minus) / (2.0 * options.shift);
  result.ky = -(result.fy_plus - result.fy_minus) / (2.0 * options.shift);
  result.kaz = -(result.mz_plus - result.mz_minus) / (2.0 * options.yaw);
  return result;
}

/// The static part of the series (33.3.14.1 tests 1-5) over `loads` (N, ascending): R0 from
/// the minimum-load equilibrium, then per load the equilibrium (started from the previous
/// one) and the static tests.
struct StaticSeries {
  double unloaded_radius = 0.0;        ///< R0: the hub's height at the minimum load, m
  std::vector<StaticResult> results;   ///< one per load
  std::vector<LoadedState> equilibria; ///< the loaded states (start of the dynamic tests)
};

template <element::ElementFormulation E, RigContactLaw Law>
StaticSeries static_series(RigTire<E, Law>& rig, const std::vector<double>& loads,
                           const StaticTestOptions& options = {}) {
  require_argument(!loads.empty(), "rig loads", 0, "at least one load");
  for (std::size_t i = 0; i < loads.size(); ++i)
    require_argument(std::isfinite(loads[i]) && loads[i] > rig.tire_weight() && (i == 0 || loads[i] > loads[i - 1]),
                     "rig load " + std::to_string(i) + " [N]", loads[i],
                     "ascending loads above the tire's weight (" + std::to_string(rig.tire_weight()) + " N)");
  StaticSeries series;
  const LoadedState minimum = minimum_load_equilibrium(rig, options);
  series.unloaded_radius = minimum.hub_height;
  const VectorX* start = &minimum.q;
  for (const double load : loads) {
    series.equilibria.push_back(loaded_equilibrium(rig, load, options, start));
    start = &series.equilibria.back().q;
    series.results.push_back(static_tests(rig, series.equilibria.back(), series.unloaded_radius, options));
  }
  return series;
}

} // namespace fetire::rig

/// The rig's templates of the static tests for element policy E, compiled once for fetire's own
/// programs (instances/; see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_RIG_STATIC_INSTANCES(kind, E)                                                                           \
  kind template fetire::rig::LoadedState fetire::rig::loaded_equilibrium(                                              \
      fetire::rig::RigTire<E>&, double, const fetire::rig::StaticTestOptions&, const fetire::VectorX*);                \
  kind template fetire::rig::LoadedState fetire::rig::minimum_load_equilibrium(                                        \
      fetire::rig::RigTire<E>&, const fetire::rig::StaticTestOptions&);                                                \
  kind template fetire::rig::StaticResult fetire::rig::static_tests(                                                   \
      fetire::rig::RigTire<E>&, const fetire::rig::LoadedState&, double, const fetire::rig::StaticTestOptions&);       \
  kind template fetire::rig::StaticSeries fetire::rig::static_series(                                                  \
      fetire::rig::RigTire<E>&, const std::vector<double>&, const fetire::rig::StaticTestOptions&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/craig_bampton.hpp"
FETIRE_RIG_STATIC_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
#endif
