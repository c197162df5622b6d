#pragma once
/// \file
/// The wheel driven forward by a constant torque (33.3.13.5, the manual's "Drive forward"
/// macro): the Ground at rest (v0 = 0), the hub free along x with the linear damper d_x that
/// limits the speed, free in height under the load, its spin free under the traction torque;
/// lateral shift, camber and yaw held at zero. From the load equilibrium at rest the speeds
/// rise to where the damper's force d_x v balances the road's traction Fx.

#include <cmath>
#include <vector>

#include "fetire/contact/road_contact.hpp"
#include "fetire/core/error.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/integrate/simulation.hpp"
#include "fetire/rig/free_rolling.hpp"
#include "fetire/rig/monitor.hpp"
#include "fetire/rig/options.hpp"
#include "fetire/rig/results.hpp"
#include "fetire/rig/rig_system.hpp"
#include "fetire/rig/rig_tire.hpp"
#include "fetire/rig/static_tests.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

/// Drives the wheel from the load equilibrium `at` (see the file comment). A failed or
/// interrupted run keeps its history.
/// \throws ArgumentError for bad options
template <template <class> class Integrator = integrate::GeneralizedAlpha, element::ElementFormulation E,
          RigContactLaw Law>
DriveForwardResult drive_forward(RigTire<E, Law>& rig, const LoadedState& at, const DriveForwardOptions& options = {},
                                 const TestMonitor& monitor = {}) {
  require_argument(std::isfinite(options.traction_torque), "DriveForwardOptions.traction_torque [N m]",
                   options.traction_torque, "finite");
  require_argument(options.longitudinal_damping > 0.0, "DriveForwardOptions.longitudinal_damping [N s/m]",
                   options.longitudinal_damping, "> 0 (it limits the speed)");
  require_argument(options.duration > 0.0, "DriveForwardOptions.duration [s]", options.duration, "> 0");
  rig.reset_element_frames();
  contact::ContactData contact_data(rig.contact_model(true).layout);
  tire::RimSupport support = tire::RimSupport::free_rolling(detail::rest_pose(), -at.load);
  support.held[0] = false;
  support.damping[0] = options.longitudinal_damping;
  support.applied[4] = options.traction_torque;
  using System = RigSystem<E, Law>;
  System system(rig, support, true, contact_data, rig.ground());
  const VectorX q0 = system.system_coordinates(at.q, at.hub_pose);
  system.accept_step(0.0, q0, VectorX::Zero(q0.size()));
  integrate::Simulation<System, Integrator> simulation(
      system, integrate::options_for<Integrator<System>>(options.integrator), 0.0, q0, VectorX::Zero(q0.size()));
  detail::attach(simulation, monitor, system, contact_data);

  const int rim = rig.model().rim_first();
  DriveForwardResult result;
  result.load = at.load;
  simulation.add_observer([&](double t, const VectorX&, const VectorX& q_dot) {
    const VectorX rates = system.wheel_rates(q_dot);
    result.time.push_back(t);
    result.speed.push_back(rates[rim + 0]);
    result.spin_rate.push_back(rates[rim + 4]);
    result.longitudinal_force.push_back(contact_data.totals.force.x());
  });
  result.run = simulation.run_to(options.duration);
  result.statistics = simulation.integrator().statistics();
  return result;
}

} // namespace fetire::rig

/// The rig's templates of driving forward for element policy E, compiled once for fetire's own
/// programs (instances/; see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_RIG_DRIVE_FORWARD_INSTANCES(kind, E)                                                                    \
  kind template fetire::rig::DriveForwardResult fetire::rig::drive_forward(                                            \
      fetire::rig::RigTire<E>&, const fetire::rig::LoadedState&, const fetire::rig::DriveForwardOptions&,              \
      const fetire::rig::TestMonitor&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/craig_bampton.hpp"
FETIRE_RIG_DRIVE_FORWARD_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
#endif
