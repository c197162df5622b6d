#pragma once
/// \file
/// The stepwise slip program of the series (33.3.14.1 tests 7-8, 33.3.14.2, Figure 33.108),
/// the lateral slip test: Fy and Mz against the slip angle alpha (33.3.13.8) with the wear
/// index w_y, and the longitudinal slip test: Fx against the slip s_x (33.3.13.7) with the
/// wear index w_x (33.3.14.4).
///
/// Slip program: the levels step, 2 step, ..., max; each is reached from the previous one by
/// the smooth step over the transition time T_t, then held for T_c; the means over the last
/// T_a of each hold are the curve's points (the averaging absorbs self-excited oscillations).
///
/// Lateral test (the manual's "Fy, Mz vs alpha" configuration): from the load equilibrium,
/// the Ground pulled backwards at v0, the hub free in height under the load, its spin
/// prescribed at the free-rolling rate v0 / r_e0 with the integrated angle (the manual's
/// om_y and angle_y_t), and its yaw pi_z following the program (alpha in degrees, a held
/// coordinate that moves). Forces are taken in the wheel's ground axes (ISO W): Fx along the
/// wheel's heading in the road plane, Fy across it to the left, Mz about the vertical
/// through the wheel centre; all are the road's on the tire.
///
/// Longitudinal test (the manual's "Fx vs Sx" configuration): the same hub, the yaw at zero,
/// the spin prescribed by the slip, s_x = 1 - v0 / (r_e0 omega) (33.3.13.6), so
/// omega(t) = v0 / (r_e0 (1 - s_x(t))), and its angle the time integral of omega (the manual's
/// angle_y_t): closed form on the holds, Gauss-Legendre quadrature over the transitions (the
/// integrand is smooth there). s_x > 0 drives: the road pushes the tire forward, Fx > 0.
#include <array>
#include <cmath>
#include <numbers>
#include <string>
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
#include "fetire/road/ground.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

/// The slip program as a time function, its value times `scale` (e.g. degrees to radians).
inline tire::TimeFunction slip_control(const SlipProgram& program, double scale) {
  program.validate();
  const std::vector<double> level = program.levels();
  return [program, level, scale](double t) {
    if (t <= program.start) return tire::PrescribedValue{};
    const auto i = static_cast<std::size_t>(std::floor((t - program.start) / program.period()));
    if (i >= level.size()) return tire::PrescribedValue{scale * level.back(), 0.0, 0.0};
    const double phase = t - program.start - program.period() * static_cast<double>(i);
    const double from = i == 0 ? 0.0 : level[i - 1];
    tire::PrescribedValue v = phase < program.transition_time
                                  ? smooth_step(phase, 0.0, from, program.transition_time, level[i])
                                  : tire::PrescribedValue{level[i], 0.0, 0.0};
    v.value *= scale;
    v.rate *= scale;
    v.acceleration *= scale;
    return v;
  };
}

namespace detail {

/// What a slip run measured: the means of each level whose window it finished.
struct SlipRun {
  std::vector<SlipLevelMeans> levels;
  integrate::RunResult run;
  integrate::IntegratorStatistics statistics;
};

/// Runs `program` from the load equilibrium `at`: the Ground pulled back at `speed`, the hub
/// free in height under the load, spin and yaw held and moving as `spin` and `yaw` say.
template <template <class> class Integrator = integrate::GeneralizedAlpha, element::ElementFormulation E,
          RigContactLaw Law>
SlipRun run_slip_program(RigTire<E, Law>& rig, const LoadedState& at, double speed, tire::TimeFunction spin,
                         tire::TimeFunction yaw, const SlipProgram& program,
                         const integrate::GeneralizedAlphaOptions& integrator, const TestMonitor& monitor) {
  rig.reset_element_frames();
  contact::ContactData contact_data(rig.contact_model(true).layout);
  road::Ground ground = rig.ground();
  tire::RimSupport support = tire::RimSupport::vertical_load(detail::rest_pose(), -at.load);
  support.motion[4] = std::move(spin);
  support.motion[5] = std::move(yaw);
  using System = RigSystem<E, Law>;
  System system(rig, support, true, contact_data, ground);
  const VectorX q0 = system.system_coordinates(at.q, at.hub_pose);
  system.accept_step(0.0, q0, VectorX::Zero(q0.size()));  // anchors at the resting contact points
  ground.velocity = Vector3(-speed, 0.0, 0.0);
  // The nodes start with the rim's spin (their coordinates are relative to the rim): zero rates.
  integrate::Simulation<System, Integrator> simulation(
      system, integrate::options_for<Integrator<System>>(integrator), 0.0, q0, VectorX::Zero(q0.size()));
  attach(simulation, monitor, system, contact_data);

  const std::size_t count = program.levels().size();
  std::vector<SlipLevelMeans> sums(count);
  std::vector<double> weights(count, 0.0);
  double previous = 0.0;
  simulation.add_observer([&](double t, const VectorX&, const VectorX&) {
    const double angle = support.motion[5](t).value;
    const Vector3 heading(std::cos(angle), std::sin(angle), 0.0), across(-std::sin(angle), std::cos(angle), 0.0);
    const contact::ContactTotals& totals = contact_data.totals;
    for (std::size_t i = 0; i < count; ++i) {
      const auto [from, to] = program.window(i);
      const double dt = std::min(t, to) - std::max(previous, from);
      if (dt <= 0.0) continue;
      weights[i] += dt;
      SlipLevelMeans& s = sums[i];
      s.fx += dt * totals.force.dot(heading);
      s.fy += dt * totals.force.dot(across);
      s.mz += dt * totals.moment.z();
      s.normal_force += dt * totals.normal_force;
      s.friction_power += dt * totals.friction_power;
    }
    previous = t;
  });
  SlipRun out;
  out.run = simulation.run_to(program.end_time());
  out.statistics = simulation.integrator().statistics();
  for (std::size_t i = 0; i < count; ++i) {
    const auto [from, to] = program.window(i);
    if (weights[i] < 0.999 * (to - from)) break;  // the run stopped before this window ended
    SlipLevelMeans m = sums[i];
    for (double* v : {&m.fx, &m.fy, &m.mz, &m.normal_force, &m.friction_power}) *v /= weights[i];
    out.levels.push_back(m);
  }
  return out;
}

} // namespace detail

/// Runs the lateral slip test from the load equilibrium `at` (see the file comment). A failed
/// or interrupted run keeps the points finished so far (result.run says when and why).
/// \throws ArgumentError for bad options
template <template <class> class Integrator = integrate::GeneralizedAlpha, element::ElementFormulation E,
          RigContactLaw Law>
LateralSlipCurve lateral_slip_test(RigTire<E, Law>& rig, const LoadedState& at, LateralSlipOptions options,
                                   const TestMonitor& monitor = {}) {
  options.program.start = options.settle_time;
  options.validate("LateralSlipOptions");
  require_argument(options.direction == 1.0 || options.direction == -1.0, "LateralSlipOptions.direction",
                   options.direction, "+1 or -1");

  const double spin_rate = options.speed / options.effective_radius, spin0 = at.hub_pose[4];
  const detail::SlipRun run = detail::run_slip_program<Integrator>(
      rig, at, options.speed,
      [spin_rate, spin0](double t) { return tire::PrescribedValue{spin0 + spin_rate * t, spin_rate, 0.0}; },
      slip_control(options.program, options.direction * std::numbers::pi / 180.0), options.program, options.integrator,
      monitor);

  LateralSlipCurve curve;
  curve.load = at.load;
  curve.run = run.run;
  curve.statistics = run.statistics;
  const std::vector<double> levels = options.program.levels();
  for (std::size_t i = 0; i < run.levels.size(); ++i) {
    const SlipLevelMeans& m = run.levels[i];
    curve.alpha_deg.push_back(options.direction * levels[i]);
    curve.longitudinal_force.push_back(m.fx);
    curve.lateral_force.push_back(m.fy);
    curve.aligning_moment.push_back(m.mz);
    curve.normal_force.push_back(m.normal_force);
    curve.friction_power.push_back(m.friction_power);
    curve.wear_index.push_back(m.friction_power / (m.normal_force * options.speed * levels[i] * std::numbers::pi / 180.0));
  }
  return curve;
}

/// The spin angle and rate of the longitudinal test: omega = v0 / (r_e0 (1 - s_x(t))) with
/// s_x(t) = program(t) / 100, the angle its integral from `angle0` at t = 0 (see the file
/// comment). \throws ArgumentError unless the program's max is below 100 %
inline tire::TimeFunction spin_for_slip(const SlipProgram& program, double speed, double effective_radius,
                                        double angle0) {
  program.validate();
  require_argument(program.max < 100.0, "longitudinal slip program max [%]", program.max, "< 100");
  const tire::TimeFunction slip = slip_control(program, 0.01);
  const double rolling_rate = speed / effective_radius;
  const auto rate = [slip, rolling_rate](double t) { return rolling_rate / (1.0 - slip(t).value); };
  // 8-point Gauss-Legendre on [a, b].
  static constexpr std::array<double, 4> nodes{0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                               0.9602898564975363};
  static constexpr std::array<double, 4> weights{0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                                 0.1012285362903763};
  const auto integral = [rate](double a, double b) {
    const double middle = 0.5 * (a + b), half = 0.5 * (b - a);
    double sum = 0.0;
    for (std::size_t k = 0; k < nodes.size(); ++k)
      sum += weights[k] * (rate(middle - half * nodes[k]) + rate(middle + half * nodes[k]));
    return half * sum;
  };
  // The angle at the start of each level's transition, then at the program's end.
  const std::vector<double> levels = program.levels();
  std::vector<double> angle_at{angle0 + rolling_rate * program.start};
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const double t0 = program.start + program.period() * static_cast<double>(i);
    angle_at.push_back(angle_at.back() + integral(t0, t0 + program.transition_time) +
                       program.hold_time * rolling_rate / (1.0 - 0.01 * levels[i]));
  }
  return [=](double t) {
    const tire::PrescribedValue s = slip(t);
    const double one_minus = 1.0 - s.value;
    // omega = c / (1 - s): omega' = c s' / (1 - s)^2.
    const double omega = rolling_rate / one_minus, omega_dot = rolling_rate * s.rate / (one_minus * one_minus);
    if (t <= program.start) return tire::PrescribedValue{angle0 + rolling_rate * t, omega, omega_dot};
    const auto i = static_cast<std::size_t>(std::floor((t - program.start) / program.period()));
    if (i >= levels.size()) return tire::PrescribedValue{angle_at.back() + omega * (t - program.end_time()), omega, 0.0};
    const double t0 = program.start + program.period() * static_cast<double>(i);
    const double phase = t - t0;
    const double angle = phase < program.transition_time
                             ? angle_at[i] + integral(t0, t)
                             : angle_at[i] + integral(t0, t0 + program.transition_time) +
                                   (phase - program.transition_time) * omega;
    return tire::PrescribedValue{angle, omega, omega_dot};
  };
}

/// Runs the longitudinal slip test from the load equilibrium `at` (see the file comment). A
/// failed or interrupted run keeps the points finished so far (result.run says when and why).
/// \throws ArgumentError for bad options
template <template <class> class Integrator = integrate::GeneralizedAlpha, element::ElementFormulation E,
          RigContactLaw Law>
LongitudinalSlipCurve longitudinal_slip_test(RigTire<E, Law>& rig, const LoadedState& at,
                                             LongitudinalSlipOptions options,
                                             const TestMonitor& monitor = {}) {
  options.program.start = options.settle_time;
  options.validate("LongitudinalSlipOptions");

  const double angle0 = at.hub_pose[4];
  const detail::SlipRun run = detail::run_slip_program<Integrator>(
      rig, at, options.speed, spin_for_slip(options.program, options.speed, options.effective_radius, angle0),
      constant_control(0.0), options.program, options.integrator, monitor);

  LongitudinalSlipCurve curve;
  curve.load = at.load;
  curve.run = run.run;
  curve.statistics = run.statistics;
  const std::vector<double> levels = options.program.levels();
  for (std::size_t i = 0; i < run.levels.size(); ++i) {
    const SlipLevelMeans& m = run.levels[i];
    curve.slip_percent.push_back(levels[i]);
    curve.longitudinal_force.push_back(m.fx);
    curve.lateral_force.push_back(m.fy);
    curve.aligning_moment.push_back(m.mz);
    curve.normal_force.push_back(m.normal_force);
    curve.friction_power.push_back(m.friction_power);
    curve.wear_index.push_back(m.friction_power / (m.normal_force * options.speed * 0.01 * levels[i]));
  }
  return curve;
}

} // namespace fetire::rig

/// The rig's templates of the slip tests for element policy E, compiled once for fetire's own
/// programs (instances/; see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_RIG_SLIP_INSTANCES(kind, E)                                                                             \
  kind template fetire::rig::LateralSlipCurve fetire::rig::lateral_slip_test(                                          \
      fetire::rig::RigTire<E>&, const fetire::rig::LoadedState&, fetire::rig::LateralSlipOptions,                      \
      const fetire::rig::TestMonitor&);                                                                                \
  kind template fetire::rig::LongitudinalSlipCurve fetire::rig::longitudinal_slip_test(                                \
      fetire::rig::RigTire<E>&, const fetire::rig::LoadedState&, fetire::rig::LongitudinalSlipOptions,                 \
      const fetire::rig::TestMonitor&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/craig_bampton.hpp"
FETIRE_RIG_SLIP_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
#endif
