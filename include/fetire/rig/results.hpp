#pragma once
/// \file
/// The results of the rig's tests (33.3.14), plain data: what the tests return, rig.json
/// holds and io/rig_result_file.hpp reads and writes without the rig's machinery.

#include <cstddef>
#include <string>
#include <vector>

#include "fetire/integrate/integrator.hpp"
#include "fetire/integrate/run_result.hpp"

namespace fetire::rig {

/// Static results at one load (the manual's Figure 33.116 columns).
struct StaticResult {
  double load = 0.0;                   ///< N
  double deflection = 0.0;             ///< R0 - hub height (without hub coupling: the centre's), m
  double centre_height = 0.0;          ///< loaded radius, m
  double contact_patch_length = 0.0;   ///< m
  double kx = 0.0, ky = 0.0, kz = 0.0; ///< N/m
  double kaz = 0.0;                    ///< N m/rad
  double rot_z_sticking_factor = 0.0;  ///< k_mz, m
  /// The forces (moment) of the +-shifts, road on tire: Fx(+dx), Fx(-dx), Fy(+dy), Fy(-dy) in N;
  /// Mz(+dalpha), Mz(-dalpha) in N m (for the symmetry checks).
  double fx_plus = 0.0, fx_minus = 0.0, fy_plus = 0.0, fy_minus = 0.0, mz_plus = 0.0, mz_minus = 0.0;
  std::size_t bristles_in_contact = 0;
  std::size_t bristles_sliding_in_shifts = 0;  ///< largest number sliding in any shifted state
};

/// Results of the free-rolling test (means over the averaging window; SI units).
struct FreeRollingResult {
  double load = 0.0;                ///< N
  double speed = 0.0;               ///< v0, m/s
  double spin_rate = 0.0;           ///< omega_0, rad/s
  double effective_radius = 0.0;    ///< r_e0 = v0 / omega_0, m
  double centre_height = 0.0;       ///< wheel centre above the road, m
  double longitudinal_force = 0.0;  ///< Fx, road on tire, N (the rolling resistance, negative)
  double lateral_force = 0.0;       ///< Fy, road on tire, N (at zero yaw and camber: ply steer and conicity)
  double aligning_moment = 0.0;     ///< Mz about the vertical through the wheel centre, N m
  double normal_force = 0.0;        ///< sum N, N
  double contact_patch_length = 0.0;  ///< m
  std::vector<double> time;         ///< s, every accepted step
  std::vector<double> spin_history; ///< omega at each accepted step, rad/s
  integrate::RunResult run;
  integrate::IntegratorStatistics statistics;
};

/// Means over one level's averaging window (the road's forces on the tire in ISO-W axes).
struct SlipLevelMeans {
  double fx = 0.0, fy = 0.0, mz = 0.0;  ///< N, N, N m
  double normal_force = 0.0;            ///< N
  double friction_power = 0.0;          ///< FrPower, W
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

/// One point per level: means over its averaging window (SI except s_x).
struct LongitudinalSlipCurve {
  double load = 0.0;                    ///< N
  std::vector<double> slip_percent;     ///< s_x, %
  std::vector<double> longitudinal_force;  ///< Fx, N
  std::vector<double> lateral_force;    ///< Fy, N (ply steer and conicity)
  std::vector<double> aligning_moment;  ///< Mz, N m
  std::vector<double> normal_force;     ///< sum N, N
  std::vector<double> friction_power;   ///< FrPower, W
  std::vector<double> wear_index;       ///< w_x = FrPower / (N v s_x/100) (33.3.14.4)
  integrate::RunResult run;
  integrate::IntegratorStatistics statistics;
};

/// Results of the standing wheel's turn.
struct StandingTurnResult {
  double load = 0.0;               ///< N
  double max_yaw_moment = 0.0;     ///< largest |Mz| of the road on the tire, N m
  double angle_at_max = 0.0;       ///< yaw where it was reached, rad
  std::vector<double> time;        ///< s, every accepted step
  std::vector<double> yaw;         ///< rad
  std::vector<double> yaw_moment;  ///< Mz, road on tire, N m
  integrate::RunResult run;
  integrate::IntegratorStatistics statistics;
};

/// Results of the driven wheel.
struct DriveForwardResult {
  double load = 0.0;               ///< N
  std::vector<double> time;        ///< s, every accepted step
  std::vector<double> speed;       ///< hub speed along x, m/s
  std::vector<double> spin_rate;   ///< omega, rad/s
  std::vector<double> longitudinal_force;  ///< Fx, road on tire, N
  integrate::RunResult run;
  integrate::IntegratorStatistics statistics;
};

/// Everything the series measured at one load.
struct LoadResult {
  double load = 0.0;                  ///< N
  StaticResult statics;
  FreeRollingResult free_rolling;     ///< histories cleared (the means stay)
  LateralSlipCurve lateral;
  LongitudinalSlipCurve longitudinal;
  bool turned = false;                ///< the standing turn ran
  StandingTurnResult turn;            ///< histories cleared
  /// k_mz f0 N: the manual's upper estimate of the turn's M_z,max (33.3.14.4), N m.
  double max_yaw_moment_estimate = 0.0;
};

/// The series' tests, in order, as the progress observer names them.
enum class SeriesTest { minimum_load, statics, free_rolling, lateral_slip, longitudinal_slip, standing_turn };

inline const char* series_test_name(SeriesTest test) {
  switch (test) {
  case SeriesTest::minimum_load: return "minimum-load equilibrium (R0)";
  case SeriesTest::statics: return "equilibrium and static stiffnesses";
  case SeriesTest::free_rolling: return "free rolling (r_e0)";
  case SeriesTest::lateral_slip: return "Fy, Mz (alpha)";
  case SeriesTest::longitudinal_slip: return "Fx (s_x)";
  case SeriesTest::standing_turn: return "standing wheel turn (Mz max)";
  }
  return "?";
}

/// What the series measured, load by load.
struct SeriesResult {
  double unloaded_radius = 0.0;       ///< R0, m
  std::vector<LoadResult> loads;      ///< the finished loads, ascending
  bool completed = false;             ///< every load finished
  std::string message;                ///< why the series stopped early (empty when completed)
};

} // namespace fetire::rig
