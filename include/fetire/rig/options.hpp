#pragma once
/// \file
/// The settings of the rig and its tests (33.3.14), plain data with their checks: what a
/// caller sets, what rig.json and `fetire rig` carry, and what io/rig_result_file.hpp reads
/// and writes without the rig's machinery. The tests themselves are in rig/static_tests.hpp,
/// free_rolling.hpp, slip_tests.hpp, standing_turn.hpp, drive_forward.hpp and series.hpp.

#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/integrate/generalized_alpha_options.hpp"
#include "fetire/tire/static_equilibrium_options.hpp"

namespace fetire::rig {

/// The hub body and the bushing between hub and rim (rig/hub_coupling.hpp).
struct HubCoupling {
  double hub_mass = 1.0;                              ///< m_h, kg (> 0)
  Vector3 hub_inertia = Vector3::Constant(0.01);      ///< J_h, central principal moments, kg m^2 (> 0)
  Vector3 translational_stiffness = Vector3::Constant(1e7);  ///< K_t along the hub's x, y, z, N/m
  Vector3 translational_damping = Vector3::Constant(1e3);    ///< D_t, N s/m
  Vector3 rotational_stiffness = Vector3::Constant(1e6);     ///< K_r about the hub's x, y, z, N m/rad
  Vector3 rotational_damping = Vector3::Constant(1e2);       ///< D_r, N m s/rad

  /// \throws ArgumentError naming the bad field
  void validate() const {
    require_argument(std::isfinite(hub_mass) && hub_mass > 0.0, "HubCoupling.hub_mass [kg]", hub_mass, "> 0");
    require_argument(hub_inertia.allFinite() && hub_inertia.minCoeff() > 0.0, "HubCoupling.hub_inertia [kg m^2]",
                     hub_inertia.minCoeff(), "> 0");
    for (const auto& [name, v] : {std::pair{"translational_stiffness [N/m]", translational_stiffness},
                                  std::pair{"rotational_stiffness [N m/rad]", rotational_stiffness}})
      require_argument(v.allFinite() && v.minCoeff() > 0.0, std::string("HubCoupling.") + name, v.minCoeff(), "> 0");
    for (const auto& [name, v] : {std::pair{"translational_damping [N s/m]", translational_damping},
                                  std::pair{"rotational_damping [N m s/rad]", rotational_damping}})
      require_argument(v.allFinite() && v.minCoeff() >= 0.0, std::string("HubCoupling.") + name, v.minCoeff(), ">= 0");
  }
};

/// How a load equilibrium is found.
enum class EquilibriumMethod {
  solve,                 ///< the static solve only
  integration,           ///< integration to rest, then the static solve from there
  solve_or_integration,  ///< the static solve; integration when it fails (the default)
};

/// Settings of the static tests.
struct StaticTestOptions {
  EquilibriumMethod method = EquilibriumMethod::solve_or_integration;
  /// Integration to rest: a damper on the hub's height (N s/m; about critical for the wheel
  /// of 25 kg on 2e5 N/m), generalized-alpha at rho_inf 0.5 with h 5e-4 s, at rest when the
  /// kinetic energy stays below 1e-4 J for 0.02 s, at most 2 s.
  double integration_hub_damping = 4000.0;
  double shift = 1e-3;             ///< hub shift of Kx and Ky, m (the manual: of the order of 0.01 m over a test)
  double yaw = 0.5 * std::numbers::pi / 180.0;  ///< hub turn of Kaz, rad (the manual: about 0.5 deg)
  double load_step = 0.05;         ///< relative load change of Kz
  tire::StaticEquilibriumOptions solver{tire::EquilibriumSolver::kinsol, 1e-8, 1.0, 100};
};

/// The rig's integrator for rolling tests: generalized-alpha, rho_inf 0.8, fixed step 5e-4 s,
/// the factorisation kept up to 10 steps (docs/benchmarks.md, "Tire on the road": the step
/// against 2e-4 s changes the rolling radius by 0.3 mm in 322 at 10 m/s), the kept matrix's
/// iteration accelerated (Anderson, depth 4) and renewed only when it contracts slower than
/// 0.6: half the factorisations of the plain iteration on the rolling tire, the same results
/// to 0.3 % in Fx and 1e-5 in the spin rate. The local correction of the kept matrix
/// (local_correction_threshold) is off: it makes free rolling 1.3-1.5 times faster (0.01: half
/// the factorisations, a quarter to a half fewer iterations), but the whole rig series on the
/// 12 x 60 mesh took 173 s with it against 145 s without (docs/benchmarks.md, "local
/// correction"); `fetire rig --local-correction 0.01` turns it on. Up to 8 Newton matrices are
/// kept by the wheel's phase and reused turned by whole sections (symmetry_cache_size): on
/// the rolling tire they serve the whole revolution, with 8 factorisations in 400 steps and
/// 2.5 iterations per step on the benchmark (docs/benchmarks.md, "Newton matrices by symmetry
/// phase"); `fetire rig --symmetry-cache 0` turns it off. The weight of the node angles stays
/// the library's 1 here; rolling_integrator(tire) takes the tire file's (1.7 iterations per
/// step on the benchmark at the bundled tire's 0.1).
inline integrate::GeneralizedAlphaOptions rolling_integrator() {
  integrate::GeneralizedAlphaOptions alpha;
  alpha.rho_infinity = 0.8;
  alpha.step = 5e-4;
  alpha.keep_decomposition_steps = 10;
  alpha.anderson_depth = 4;
  alpha.refactor_convergence_rate = 0.6;
  // Newton matrices kept by the wheel's phase and reused turned by whole sections: on the
  // rolling tire a few serve the whole revolution (docs/theory/integrators.md).
  alpha.symmetry_cache_size = 8;
  return alpha;
}

/// Settings of the free-rolling test.
struct FreeRollingOptions {
  double speed = 4.0;              ///< v0, the Ground's speed, m/s (the manual's example, 33.3.13.6)
  double duration = 0.25;          ///< simulated time, s
  double averaging_window = 0.1;   ///< T_a: the means are taken over the run's last T_a, s
  integrate::GeneralizedAlphaOptions integrator = rolling_integrator();
};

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
};

/// What the lateral and the longitudinal slip tests share: rolling at v0 from the free-rolling
/// radius, a settling time at zero slip, the program of the slip quantity and the integrator.
struct SlipTestOptions {
  double speed = 4.0;            ///< v0, m/s
  double effective_radius = 0.0; ///< r_e0 of the free-rolling test at this load, m (> 0)
  double settle_time = 0.1;      ///< rolling at zero slip before the program starts, s
  SlipProgram program;           ///< of alpha in degrees (lateral) or of s_x in % (longitudinal)
  integrate::GeneralizedAlphaOptions integrator = rolling_integrator();

  /// \throws ArgumentError naming `options` (the test's settings) and the field
  void validate(const std::string& options) const {
    require_argument(std::isfinite(speed) && speed > 0.0, options + ".speed [m/s]", speed, "> 0");
    require_argument(std::isfinite(effective_radius) && effective_radius > 0.0, options + ".effective_radius [m]",
                     effective_radius, "> 0 (run free_rolling first)");
    require_argument(std::isfinite(settle_time) && settle_time >= 0.0, options + ".settle_time [s]", settle_time,
                     ">= 0");
    program.validate();
  }
};

/// Settings of the lateral slip test.
struct LateralSlipOptions : SlipTestOptions {
  /// The manual's example program of alpha in degrees: max 12, step 1, T_t 0.1, T_c 0.3, T_a 0.1.
  LateralSlipOptions() { program = SlipProgram{12.0, 1.0, 0.1, 0.3, 0.1, 0.0}; }
  explicit LateralSlipOptions(const SlipTestOptions& shared) : SlipTestOptions(shared) {}
  double direction = 1.0;        ///< +1 or -1: turns the wheel to positive or negative alpha
};

/// Settings of the longitudinal slip test.
struct LongitudinalSlipOptions : SlipTestOptions {
  /// A program of s_x in % in the manual's 1 % steps, to 10 %.
  LongitudinalSlipOptions() { program = SlipProgram{10.0, 1.0, 0.1, 0.3, 0.1, 0.0}; }
  explicit LongitudinalSlipOptions(const SlipTestOptions& shared) : SlipTestOptions(shared) {}
};

/// Settings of the standing wheel's turn.
struct StandingTurnOptions {
  double angle = 6.0 * std::numbers::pi / 180.0;  ///< turn, rad
  double duration = 0.3;                          ///< time of the turn, s
  double hold_time = 0.05;                        ///< held at the angle afterwards, s
  integrate::GeneralizedAlphaOptions integrator = rolling_integrator();
};

/// Settings of the driven wheel.
struct DriveForwardOptions {
  double traction_torque = 50.0;      ///< N m about +y (drives forward)
  double longitudinal_damping = 500;  ///< d_x, N s/m (> 0)
  double duration = 0.4;              ///< s
  integrate::GeneralizedAlphaOptions integrator = rolling_integrator();
};

/// The series' settings (the manual's numeric parameters, 33.3.14.2, in SI except the slips).
struct SeriesOptions {
  std::vector<double> loads{2000.0, 3000.0, 4000.0};  ///< N, ascending
  double speed = 4.0;                                 ///< V, m/s, of tests 6-8
  /// s_x in %: max, step, T_t, T_cx, T_a (the start is set by the series).
  SlipProgram longitudinal{10.0, 2.0, 0.1, 0.3, 0.1, 0.0};
  /// alpha in deg: max, step, T_t, T_cy, T_a.
  SlipProgram lateral{8.0, 1.0, 0.1, 0.3, 0.1, 0.0};
  double free_rolling_time = 0.25;    ///< s
  double free_rolling_window = 0.1;   ///< T_a of free rolling, s
  double settle_time = 0.1;           ///< rolling at zero slip before each slip program, s
  bool standing_turn = true;          ///< run the standing wheel's turn after the slip tests
  StandingTurnOptions turn;
  StaticTestOptions statics;
  integrate::GeneralizedAlphaOptions integrator = rolling_integrator();

  /// \throws ArgumentError naming the bad setting
  void validate(double tire_weight) const {
    require_argument(!loads.empty(), "series loads", 0, "at least one load");
    for (std::size_t i = 0; i < loads.size(); ++i)
      require_argument(std::isfinite(loads[i]) && loads[i] > tire_weight && (i == 0 || loads[i] > loads[i - 1]),
                       "series load " + std::to_string(i) + " [N]", loads[i],
                       "ascending loads above the tire's weight (" + std::to_string(tire_weight) + " N)");
    require_argument(std::isfinite(speed) && speed > 0.0, "series speed [m/s]", speed, "> 0");
    longitudinal.validate();
    require_argument(longitudinal.max < 100.0, "series max s_x [%]", longitudinal.max, "< 100");
    lateral.validate();
    require_argument(lateral.max < 90.0, "series max alpha [deg]", lateral.max, "< 90");
    require_argument(free_rolling_time > 0.0, "series free rolling time [s]", free_rolling_time, "> 0");
    require_argument(free_rolling_window > 0.0 && free_rolling_window < free_rolling_time,
                     "series free rolling averaging window [s]", free_rolling_window, "in (0, free rolling time)");
    require_argument(settle_time >= 0.0, "series settle time [s]", settle_time, ">= 0");
  }
};

} // namespace fetire::rig
