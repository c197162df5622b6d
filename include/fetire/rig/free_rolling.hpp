#pragma once
/// \file
/// Free rolling and the effective rolling radius (33.3.13.6, series test 6 of 33.3.14.1):
/// the hub free in height under the load and free in spin without torque (the manual's
/// "Free rolling" macro), the Ground pulled backwards at v0 under the wheel, which starts
/// from the loaded equilibrium spinning at v0 / (loaded radius), near its steady state (the
/// manual's advice, Figure 33.98). After the transient the spin rate omega_0 is averaged over
/// the last `averaging_window` (the manual's T_a) and r_e0 = v0 / omega_0 (33.3.13.6).

#include <cmath>
#include <vector>

#include "fetire/contact/road_contact.hpp"
#include "fetire/core/error.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/integrate/simulation.hpp"
#include "fetire/rig/fe_integrator.hpp"
#include "fetire/rig/monitor.hpp"
#include "fetire/rig/options.hpp"
#include "fetire/rig/results.hpp"
#include "fetire/rig/rig_system.hpp"
#include "fetire/rig/rig_tire.hpp"
#include "fetire/rig/static_tests.hpp"
#include "fetire/road/ground.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

/// rolling_integrator() with the tire's accuracy weight for rotational DOFs (its fe_options,
/// 33.3.4): the weight of the node angles in the Newton and error norms. The manual sets it on
/// the FE tire and advises 0.1 for speed (Figure 33.50), checked against 1; on the bundled
/// tire 0.1 takes a third fewer Newton iterations in rolling, and the rig's results move by
/// less than their own step and mesh errors (docs/benchmarks.md, "Accuracy weight for
/// rotational DOFs"; tests/rig/test_rig.cpp compares the two).
inline integrate::GeneralizedAlphaOptions rolling_integrator(const TireDescription& tire) {
  return with_fe_options(rolling_integrator(), tire.fe_options);
}

/// Runs the free-rolling test from the loaded state `at` (rig.contact_model(true), the
/// fixed road of the rig moving at -speed along x).
/// A failed or interrupted run keeps the history so far and its means (result.run says when and why).
/// \throws ArgumentError for bad options
template <template <class> class Integrator = integrate::GeneralizedAlpha, element::ElementFormulation E,
          RigContactLaw Law>
FreeRollingResult free_rolling(RigTire<E, Law>& rig, const LoadedState& at, const FreeRollingOptions& options = {},
                               const TestMonitor& monitor = {}) {
  require_argument(std::isfinite(options.speed) && options.speed > 0.0, "FreeRollingOptions.speed [m/s]", options.speed,
                   "> 0");
  require_argument(options.duration > 0.0, "FreeRollingOptions.duration [s]", options.duration, "> 0");
  require_argument(options.averaging_window > 0.0 && options.averaging_window < options.duration,
                   "FreeRollingOptions.averaging_window [s]", options.averaging_window, "in (0, duration)");
  rig.reset_element_frames();
  contact::ContactData contact_data(rig.contact_model(true).layout);
  road::Ground ground = rig.ground();  // at rest while the anchors are set, then pulled
  using System = RigSystem<E, Law>;
  System system(rig, tire::RimSupport::free_rolling(detail::rest_pose(), -at.load), true, contact_data, ground);
  const VectorX q0 = system.system_coordinates(at.q, at.hub_pose);
  system.accept_step(0.0, q0, VectorX::Zero(q0.size()));
  ground.velocity = Vector3(-options.speed, 0.0, 0.0);  // the Ground pulled backwards: the wheel rolls forward

  // The rim's spin and height (with hub coupling the hub spins along: its spin is free too).
  const Eigen::Index spin = system.rim_index(4), height = system.rim_index(2);
  VectorX q_dot0 = VectorX::Zero(q0.size());
  q_dot0[spin] = options.speed / at.centre_height;
  if (system.hub_index(4) >= 0) q_dot0[system.hub_index(4)] = q_dot0[spin];
  integrate::Simulation<System, Integrator> simulation(
      system, integrate::options_for<Integrator<System>>(options.integrator), 0.0, q0, q_dot0);
  detail::attach(simulation, monitor, system, contact_data);

  FreeRollingResult result;
  result.load = at.load;
  result.speed = options.speed;
  const double window_start = options.duration - options.averaging_window;
  double weight = 0.0;
  double previous_time = 0.0;
  simulation.add_observer([&](double t, const VectorX& q, const VectorX& q_dot) {
    result.time.push_back(t);
    result.spin_history.push_back(q_dot[spin]);
    // Time-weighted means over [window_start, duration] (steps may differ in length).
    const double dt = t - std::max(previous_time, window_start);
    previous_time = t;
    if (dt <= 0.0) return;
    weight += dt;
    result.spin_rate += dt * q_dot[spin];
    result.centre_height += dt * (q[height] - rig.road_height());
    result.longitudinal_force += dt * contact_data.totals.force.x();
    result.lateral_force += dt * contact_data.totals.force.y();
    result.aligning_moment += dt * contact_data.totals.moment.z();
    result.normal_force += dt * contact_data.totals.normal_force;
    result.contact_patch_length += dt * contact_data.totals.patch_length;
  });
  result.run = simulation.run_to(options.duration);
  result.statistics = simulation.integrator().statistics();
  if (weight > 0.0) {
    for (double* mean : {&result.spin_rate, &result.centre_height, &result.longitudinal_force, &result.lateral_force,
                         &result.aligning_moment, &result.normal_force, &result.contact_patch_length})
      *mean /= weight;
    result.effective_radius = options.speed / result.spin_rate;
  }
  return result;
}

} // namespace fetire::rig

/// The rig's templates of free rolling for element policy E, compiled once for fetire's own
/// programs (instances/; see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_RIG_FREE_ROLLING_INSTANCES(kind, E)                                                                     \
  kind template fetire::rig::FreeRollingResult fetire::rig::free_rolling(                                              \
      fetire::rig::RigTire<E>&, const fetire::rig::LoadedState&, const fetire::rig::FreeRollingOptions&,               \
      const fetire::rig::TestMonitor&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/craig_bampton.hpp"
FETIRE_RIG_FREE_ROLLING_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
#endif
