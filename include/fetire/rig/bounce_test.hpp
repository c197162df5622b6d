#pragma once
/// \file
/// The bounce test (33.3.13.3, "free falling" hub of 33.3.1): the inflated wheel, hanging
/// at rest on its hub under gravity, is released with the bottom of its tread `drop_height`
/// above a rigid flat road; only the hub's vertical coordinate is free and no load or hub
/// damping acts. It falls, bounces and falls again. The results are the impact velocities
/// v_i (the wheel centre's velocity when the tire touches the road) and the apex heights
/// h_i (the centre's highest rise above the touching position, where the hanging wheel's
/// lowest bristle tip meets the road; h_1 is the drop itself), and their ratios, which energy conservation in flight ties by
/// h_{i+1} / h_i = (v_{i+1} / v_i)^2. The restitution v_{i+1} / v_i measures the tire's
/// internal damping (beta): Table 33.1 of the manual.

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/contact/road_contact.hpp"
#include "fetire/core/error.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/integrate/simulation.hpp"
#include "fetire/road/flat_road.hpp"
#include "fetire/road/ground.hpp"
#include "fetire/tire/inflation.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

/// Settings of the bounce test.
struct BounceTestOptions {
  double drop_height = 0.5;  ///< bottom of the tread above the road at release, m (the manual's h_0)
  double duration = 5.0;     ///< simulated time, s
  /// Stiffness-proportional damping factor beta, s; NaN keeps the tire file's.
  double beta = std::numeric_limits<double>::quiet_NaN();
  std::size_t segments = 0;  ///< n_s; 0 keeps the tire file's
  std::size_t sections = 0;  ///< n_alpha; 0 keeps the tire file's
  unsigned threads = 0;      ///< 0: all cores
  integrate::GeneralizedAlphaOptions integrator = default_integrator();
  /// Called after every accepted step with the fraction of the duration done.
  std::function<void(double)> progress;

  /// Adaptive generalized-alpha: small steps through each impact, large ones in flight.
  static integrate::GeneralizedAlphaOptions default_integrator() {
    integrate::GeneralizedAlphaOptions alpha;
    alpha.rho_infinity = 0.8;
    alpha.adaptive = true;
    alpha.step = 1e-4;
    alpha.max_step = 2e-3;
    alpha.relative_tolerance = 1e-3;
    alpha.absolute_tolerance = 1e-5;
    alpha.keep_decomposition_steps = 10;
    return alpha;
  }
};

/// The bounce test's history and results (SI units).
struct BounceTestResult {
  double beta = 0.0;                    ///< s
  std::vector<double> time;             ///< s, every accepted step
  std::vector<double> centre_height;    ///< wheel centre above the touching position, m
  std::vector<double> centre_velocity;  ///< its vertical velocity, m/s
  std::vector<double> normal_force;     ///< the road's total normal force on the tire, N
  std::vector<double> impact_velocities;  ///< |v_i| at each touch, m/s
  std::vector<double> apex_heights;       ///< h_i: h_1 the drop, then each rebound's apex, m
  std::vector<double> velocity_ratios;    ///< v_{i+1} / v_i
  std::vector<double> height_ratios;      ///< h_{i+1} / h_i
  integrate::RunResult run;
  integrate::IntegratorStatistics statistics;
  std::size_t coordinates = 0;          ///< system coordinates (tire free nodes and the hub height)
};

namespace detail {

/// Impacts and apexes from the history: a touch starts where the normal force becomes
/// positive; v_i is the most negative velocity before it since the last apex; h_{i+1} the
/// highest centre between the end of contact i and the next touch (only if the wheel left
/// the road and came back, so that the apex is complete).
inline void bounce_ratios(BounceTestResult& result, double release_height) {
  const std::size_t n = result.time.size();
  std::size_t k = 0;
  result.apex_heights.push_back(release_height);
  while (k < n) {
    while (k < n && result.normal_force[k] <= 0.0) ++k;  // flight
    if (k == n) break;
    double impact = 0.0;
    for (std::size_t j = k; j-- > 0 && result.normal_force[j] <= 0.0;) impact = std::min(impact, result.centre_velocity[j]);
    impact = std::min(impact, result.centre_velocity[k]);
    result.impact_velocities.push_back(-impact);
    while (k < n && result.normal_force[k] > 0.0) ++k;  // contact
    if (k == n) break;
    double apex = -std::numeric_limits<double>::infinity();
    const std::size_t flight = k;
    while (k < n && result.normal_force[k] <= 0.0) apex = std::max(apex, result.centre_height[k++]);
    if (k == n || k == flight) break;  // the last flight did not end within the duration
    result.apex_heights.push_back(apex);
  }
  for (std::size_t i = 1; i < result.impact_velocities.size(); ++i)
    result.velocity_ratios.push_back(result.impact_velocities[i] / result.impact_velocities[i - 1]);
  for (std::size_t i = 1; i < result.apex_heights.size(); ++i)
    result.height_ratios.push_back(result.apex_heights[i] / result.apex_heights[i - 1]);
}

} // namespace detail

/// Runs the bounce test on `description` (its contact and tread data, gravity -9.81 Z).
/// A failed integration keeps the history so far; result.run says when and why.
/// \throws ArgumentError for bad options; InflationError if the hanging wheel cannot be solved
template <element::ElementFormulation E = element::CraigBamptonTrapezoid>
BounceTestResult bounce_test(TireDescription description, const BounceTestOptions& options = {}) {
  require_argument(options.drop_height > 0.0, "bounce drop height [m]", options.drop_height, "> 0");
  require_argument(options.duration > 0.0, "bounce duration [s]", options.duration, "> 0");
  if (!std::isnan(options.beta)) {
    require_argument(options.beta >= 0.0, "bounce beta [s]", options.beta, ">= 0");
    description.damping.beta = options.beta;
  }
  if (options.segments > 0) description.mesh.segments = options.segments;
  if (options.sections > 0) description.mesh.sections = options.sections;

  // 1. The wheel hanging on its hub under gravity, inflated.
  const auto model = tire::make_tire_model<E>(description);
  tire::TireData<E> data(model, options.threads);
  const tire::InflationResult hanging = tire::inflated_equilibrium(model, data);

  // 2. The road below the tread: the overall radius plus the drop.
  const double overall_radius = 0.5 * description.tread.overall_diameter;
  const double road_height = -overall_radius - options.drop_height;
  const road::Ground ground = road::fixed_ground(std::make_shared<road::FlatRoad>(road_height));
  const auto contact_model =
      contact::make_contact_model(model.mesh, description, contact::brush_stribeck_from(description.contact));
  contact::ContactData contact_data(contact_model.layout);

  // 3. Free falling: the hub free vertically only, no load (33.3.1).
  using Law = contact::BrushStribeck;
  using System = tire::TireSystem<E, Law>;
  System system(model, data, tire::RimSupport::vertical_load(Eigen::Matrix<double, 6, 1>::Zero(), 0.0), contact_model,
                contact_data, ground);
  const Eigen::Index height = system.size() - 1;  // the hub's vertical coordinate comes last
  // The touching position: the centre's height when the hanging wheel's lowest bristle tip
  // reaches the road (the accept at the start computes every tip).
  const VectorX start = system.system_coordinates(hanging.q);
  system.accept_step(0.0, start, VectorX::Zero(system.size()));
  double lowest_tip = std::numeric_limits<double>::infinity();
  for (const contact::BristleResult& bristle : contact_data.results) lowest_tip = std::min(lowest_tip, bristle.tip.z());
  const double touch = start[height] - (lowest_tip - road_height);

  BounceTestResult result;
  result.beta = description.damping.beta;
  result.coordinates = static_cast<std::size_t>(system.size());
  std::vector<double> absolute_height;
  const auto record = [&](double t, const VectorX& q, const VectorX& q_dot) {
    result.time.push_back(t);
    absolute_height.push_back(q[height]);
    result.centre_velocity.push_back(q_dot[height]);
    result.normal_force.push_back(contact_data.totals.bristles_in_contact > 0 ? contact_data.totals.normal_force : 0.0);
  };
  integrate::Simulation<System, integrate::GeneralizedAlpha> simulation(system, options.integrator, 0.0, start,
                                                                       VectorX::Zero(system.size()));
  record(0.0, start, VectorX::Zero(system.size()));
  simulation.add_observer(record);
  if (options.progress) simulation.set_progress(options.progress);
  result.run = simulation.run_to(options.duration);
  result.statistics = simulation.integrator().statistics();

  // 4. Heights above the touching position; impacts and apexes.
  for (const double z : absolute_height) result.centre_height.push_back(z - touch);
  detail::bounce_ratios(result, absolute_height.front() - touch);
  return result;
}

} // namespace fetire::rig

/// The rig's templates of the bounce test for element policy E, compiled once for fetire's own
/// programs (instances/; see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_RIG_BOUNCE_INSTANCES(kind, E)                                                                          \
  kind template fetire::rig::BounceTestResult fetire::rig::bounce_test<E>(                                            \
      fetire::TireDescription, const fetire::rig::BounceTestOptions&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/craig_bampton.hpp"
FETIRE_RIG_BOUNCE_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
#endif
