#pragma once
/// \file
/// The stepwise slip program of the series (33.3.14.1 tests 7-8, 33.3.14.2, Figure 33.108)
/// and the lateral slip test: Fy and Mz against the slip angle alpha (33.3.13.8) with the
/// wear index w_y (33.3.14.4).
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
#include "fetire/rig/rig_tire.hpp"
#include "fetire/rig/static_tests.hpp"
#include "fetire/road/ground.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

/// The stepwise program of one slip quantity (its unit: % for s_x, degrees for alpha).
struct SlipProgram {
  double max = 0.0;               ///< largest level (> 0)
  double step = 0.0;              ///< level spacing (> 0, <= max)
  double transition_time = 0.1;   ///< T_t, s
  double hold_time = 0.3;         ///< T_c, s
  double averaging_window = 0.1;  ///< T_a, s (<= hold_time)
  double start = 0.0;             ///< time at which the first transition starts, s

  /// \throws ArgumentError naming the bad field
  void validate() const {
    require_argument(std::isfinite(max) && max > 0.0, "slip program max", max, "> 0");
    require_argument(std::isfinite(step) && step > 0.0 && step <= max * (1.0 + 1e-12), "slip program step", step,
                     "in (0, max]");
    require_argument(transition_time > 0.0, "slip program transition time [s]", transition_time, "> 0");
    require_argument(hold_time > 0.0, "slip program hold time [s]", hold_time, "> 0");
    require_argument(averaging_window > 0.0 && averaging_window <= hold_time, "slip program averaging window [s]",
                     averaging_window, "in (0, hold time]");
    require_argument(start >= 0.0, "slip program start [s]", start, ">= 0");
  }
  /// step, 2 step, ... up to max (the last level is max itself if the steps do not land on it).
  std::vector<double> levels() const {
    std::vector<double> out;
    const int count = static_cast<int>(std::floor(max / step + 1e-9));
    for (int i = 1; i <= count; ++i) out.push_back(i * step);
    if (out.empty() || out.back() < max * (1.0 - 1e-9)) out.push_back(max);
    return out;
  }
  double period() const { return transition_time + hold_time; }
  double end_time() const { return start + period() * static_cast<double>(levels().size()); }
  /// Averaging window [from, to] of level i, s.
  std::pair<double, double> window(std::size_t i) const {
    const double hold_end = start + period() * static_cast<double>(i + 1);
    return {hold_end - averaging_window, hold_end};
  }
  /// The program as a time function, its value times `scale` (e.g. degrees to radians).
  tire::TimeFunction control(double scale) const {
    validate();
    const std::vector<double> level = levels();
    const SlipProgram program = *this;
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
};

/// Settings of the lateral slip test.
struct LateralSlipOptions {
  double speed = 4.0;            ///< v0, m/s
  double effective_radius = 0.0; ///< r_e0 of the free-rolling test at this load, m (> 0)
  double settle_time = 0.1;      ///< rolling straight before the program starts, s
  /// The program of alpha in degrees (the manual's example: max 12, step 1, T_t 0.1, T_c 0.3, T_a 0.1).
  SlipProgram program{12.0, 1.0, 0.1, 0.3, 0.1, 0.0};
  double direction = 1.0;        ///< +1 or -1: turns the wheel to positive or negative alpha
  integrate::GeneralizedAlphaOptions integrator = rolling_integrator();
};

/// One point per level: means over its averaging window (SI except alpha).
struct LateralSlipCurve {
  double load = 0.0;                    ///< N
  std::vector<double> alpha_deg;        ///< slip angle, deg (signed by the direction)
  std::vector<double> lateral_force;    ///< Fy, N
  std::vector<double> aligning_moment;  ///< Mz, N m
  std::vector<double> longitudinal_force;  ///< Fx, N
  std::vector<double> normal_force;     ///< sum N, N
  std::vector<double> friction_power;   ///< FrPower, W
  std::vector<double> wear_index;       ///< w_y = FrPower / (N v |alpha| [rad]) (33.3.14.4)
  integrate::RunResult run;
  integrate::IntegratorStatistics statistics;
};

/// Runs the lateral slip test from the load equilibrium `at` (see the file comment). A failed
/// integration keeps the points finished so far (result.run says when and why).
/// \throws ArgumentError for bad options
template <element::ElementFormulation E>
LateralSlipCurve lateral_slip_test(RigTire<E>& rig, const LoadedState& at, LateralSlipOptions options) {
  require_argument(std::isfinite(options.speed) && options.speed > 0.0, "LateralSlipOptions.speed [m/s]", options.speed,
                   "> 0");
  require_argument(options.effective_radius > 0.0, "LateralSlipOptions.effective_radius [m]", options.effective_radius,
                   "> 0 (run free_rolling first)");
  require_argument(options.direction == 1.0 || options.direction == -1.0, "LateralSlipOptions.direction",
                   options.direction, "+1 or -1");
  require_argument(options.settle_time >= 0.0, "LateralSlipOptions.settle_time [s]", options.settle_time, ">= 0");
  options.program.start = options.settle_time;
  options.program.validate();

  rig.reset_element_frames();
  contact::ContactData contact_data(rig.contact_model(true).layout);
  road::Ground ground = rig.ground();
  const int rim = rig.model().rim_first();
  tire::RimSupport support = tire::RimSupport::vertical_load(detail::rest_pose(), -at.load);
  const double spin_rate = options.speed / options.effective_radius, spin0 = at.q[rim + 4];
  support.motion[4] = [spin_rate, spin0](double t) { return tire::PrescribedValue{spin0 + spin_rate * t, spin_rate, 0.0}; };
  support.motion[5] = options.program.control(options.direction * std::numbers::pi / 180.0);
  using System = typename RigTire<E>::System;
  System system(rig.model(), rig.data(), support, rig.contact_model(true), contact_data, ground);
  const VectorX q0 = system.system_coordinates(at.q);
  system.accept_step(0.0, q0, VectorX::Zero(q0.size()));  // anchors at the resting contact points
  ground.velocity = Vector3(-options.speed, 0.0, 0.0);
  // The nodes start with the rim's spin (their coordinates are relative to the rim): zero rates.
  integrate::Simulation<System, integrate::GeneralizedAlpha> simulation(system, options.integrator, 0.0, q0,
                                                                        VectorX::Zero(q0.size()));

  LateralSlipCurve curve;
  curve.load = at.load;
  const std::vector<double> levels = options.program.levels();
  struct Sums {
    double weight = 0, fx = 0, fy = 0, mz = 0, n = 0, power = 0;
  };
  std::vector<Sums> sums(levels.size());
  double previous = 0.0;
  simulation.add_observer([&](double t, const VectorX&, const VectorX&) {
    const double yaw = support.motion[5](t).value;
    const Vector3 heading(std::cos(yaw), std::sin(yaw), 0.0), across(-std::sin(yaw), std::cos(yaw), 0.0);
    const contact::ContactTotals& totals = contact_data.totals;
    for (std::size_t i = 0; i < levels.size(); ++i) {
      const auto [from, to] = options.program.window(i);
      const double dt = std::min(t, to) - std::max(previous, from);
      if (dt <= 0.0) continue;
      Sums& s = sums[i];
      s.weight += dt;
      s.fx += dt * totals.force.dot(heading);
      s.fy += dt * totals.force.dot(across);
      s.mz += dt * totals.moment.z();
      s.n += dt * totals.normal_force;
      s.power += dt * totals.friction_power;
    }
    previous = t;
  });
  curve.run = simulation.run_to(options.program.end_time());
  curve.statistics = simulation.integrator().statistics();
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const Sums& s = sums[i];
    const auto [from, to] = options.program.window(i);
    if (s.weight < 0.999 * (to - from)) break;  // the run stopped before this window ended
    const double alpha = options.direction * levels[i];
    curve.alpha_deg.push_back(alpha);
    curve.longitudinal_force.push_back(s.fx / s.weight);
    curve.lateral_force.push_back(s.fy / s.weight);
    curve.aligning_moment.push_back(s.mz / s.weight);
    curve.normal_force.push_back(s.n / s.weight);
    curve.friction_power.push_back(s.power / s.weight);
    curve.wear_index.push_back(curve.friction_power.back() /
                               (curve.normal_force.back() * options.speed * levels[i] * std::numbers::pi / 180.0));
  }
  return curve;
}

} // namespace fetire::rig
