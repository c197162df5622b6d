#pragma once
/// \file
/// The standing wheel turned about the vertical (33.3.13.4.3, the rotation of the manual's
/// Figure 33.118): from the load equilibrium, friction on, the bristles stuck where they
/// touch, the hub's yaw pi_z turned by the smooth step from 0 to `angle` over `duration`
/// (spin held, the Ground at rest, height free under the load). The road's moment about the
/// vertical grows while the patch sticks and levels off at M_z,max once it all slides; the
/// manual estimates that maximum from above by k_mz f0 N (33.3.14.4). The turn is slow (the
/// sliding speeds stay far below the Stribeck speed), so the friction coefficient is f0.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "fetire/contact/road_contact.hpp"
#include "fetire/core/error.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/integrate/simulation.hpp"
#include "fetire/rig/controls.hpp"
#include "fetire/rig/free_rolling.hpp"
#include "fetire/rig/monitor.hpp"
#include "fetire/rig/options.hpp"
#include "fetire/rig/results.hpp"
#include "fetire/rig/rig_system.hpp"
#include "fetire/rig/rig_tire.hpp"
#include "fetire/rig/static_tests.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

/// Turns the standing wheel from the load equilibrium `at` (see the file comment). A failed
/// or interrupted run keeps its history and its maximum so far.
/// \throws ArgumentError for bad options
template <template <class> class Integrator = integrate::GeneralizedAlpha, element::ElementFormulation E,
          RigContactLaw Law>
StandingTurnResult standing_turn(RigTire<E, Law>& rig, const LoadedState& at, const StandingTurnOptions& options = {},
                                 const TestMonitor& monitor = {}) {
  require_argument(std::isfinite(options.angle) && options.angle > 0.0, "StandingTurnOptions.angle [rad]",
                   options.angle, "> 0");
  require_argument(options.duration > 0.0, "StandingTurnOptions.duration [s]", options.duration, "> 0");
  require_argument(options.hold_time >= 0.0, "StandingTurnOptions.hold_time [s]", options.hold_time, ">= 0");
  rig.reset_element_frames();
  contact::ContactData contact_data(rig.contact_model(true).layout);
  tire::RimSupport support = tire::RimSupport::vertical_load(detail::rest_pose(), -at.load);
  support.pose[4] = at.hub_pose[4];
  const tire::TimeFunction yaw = step_control(0.0, 0.0, options.duration, options.angle);
  support.motion[5] = yaw;
  using System = RigSystem<E, Law>;
  System system(rig, support, true, contact_data, rig.ground());
  const VectorX q0 = system.system_coordinates(at.q, at.hub_pose);
  system.accept_step(0.0, q0, VectorX::Zero(q0.size()));  // anchors at the resting contact points
  integrate::Simulation<System, Integrator> simulation(
      system, integrate::options_for<Integrator<System>>(options.integrator), 0.0, q0, VectorX::Zero(q0.size()));
  detail::attach(simulation, monitor, system, contact_data);

  StandingTurnResult result;
  result.load = at.load;
  simulation.add_observer([&](double t, const VectorX&, const VectorX&) {
    const double moment = contact_data.totals.moment.z(), angle = yaw(t).value;
    result.time.push_back(t);
    result.yaw.push_back(angle);
    result.yaw_moment.push_back(moment);
    if (std::abs(moment) > result.max_yaw_moment) {
      result.max_yaw_moment = std::abs(moment);
      result.angle_at_max = angle;
    }
  });
  result.run = simulation.run_to(options.duration + options.hold_time);
  result.statistics = simulation.integrator().statistics();
  return result;
}

} // namespace fetire::rig

/// The rig's templates of the standing turn for element policy E, compiled once for fetire's own
/// programs (instances/; see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_RIG_STANDING_TURN_INSTANCES(kind, E)                                                                    \
  kind template fetire::rig::StandingTurnResult fetire::rig::standing_turn(                                            \
      fetire::rig::RigTire<E>&, const fetire::rig::LoadedState&, const fetire::rig::StandingTurnOptions&,              \
      const fetire::rig::TestMonitor&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/craig_bampton.hpp"
FETIRE_RIG_STANDING_TURN_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
#endif
