// The rig's tests on a coarse mesh of the bundled tire. Static (33.3.13.4, series tests 1-5
// of 33.3.14.1): loads carried, deflection and patch growing with load, Kz equal to the
// slope of the deflection-load curve, the shift and turn responses antisymmetric for the
// symmetric tire, and the sticking factor against the closed form for a uniform square.
// Free rolling (33.3.13.6): the effective radius between the loaded radius and R0. One
// translation unit (the element code compiles slowly).
#include "fetire/rig.hpp"  // the umbrella with its parts

#include <catch2/catch.hpp>

#include <cmath>
#include <variant>

#include "fetire/io/tire_file.hpp"

using namespace fetire;

namespace {

TireDescription bundled_tire() { return io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json"); }

/// `tire` on the rig at a coarse mesh (returned in place: RigTire is not movable).
rig::RigTire<> on_rig(TireDescription tire, std::size_t segments, std::size_t sections) {
  rig::RigTireOptions options;
  options.segments = segments;
  options.sections = sections;
  return rig::RigTire<>(std::move(tire), options);
}

} // namespace

TEST_CASE("rig sticking factor: a uniform square patch gives the mean distance from its centre", "[rig][fast]") {
  // Mean distance of a uniform square of side a from its centre: a (sqrt 2 + asinh 1) / 6.
  const int n = 200;
  const double side = 0.1;
  std::vector<contact::BristleResult> bristles;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      contact::BristleResult b;
      b.in_contact = true;
      b.normal_force = 2.0;
      b.contact_point = Vector3((i + 0.5) * side / n + 3.0, (j + 0.5) * side / n - 1.0, -0.3);
      bristles.push_back(b);
    }
  contact::BristleResult away;  // not touching: does not count
  away.contact_point = Vector3(10.0, 10.0, 0.0);
  away.normal_force = 100.0;
  bristles.push_back(away);
  const double expected = side * (std::sqrt(2.0) + std::asinh(1.0)) / 6.0;
  CHECK(rig::detail::sticking_factor(bristles) == Approx(expected).epsilon(1e-4));
}

TEST_CASE("rig static tests: loads carried, deflection and patch rising, Kz = slope of the deflection curve, "
          "antisymmetric shift responses",
          "[rig][slow]") {
  // 60 sections (34 mm elements, the bundled default): with 24 the flat bottom facet of the
  // 24-gon (86 mm) decides the patch length, which then does not grow with load.
  rig::RigTire<> tire = on_rig(bundled_tire(), 12, 60);
  const std::vector<double> loads{2000.0, 3000.0, 4000.0};
  const rig::StaticSeries series = rig::static_series(tire, loads);

  const double overall_radius = tire.overall_radius();
  INFO("R0 " << series.unloaded_radius << " m, overall radius " << overall_radius << " m");
  CHECK(series.unloaded_radius < overall_radius + 2e-3);  // the inflated tread grows by less than that
  CHECK(series.unloaded_radius > overall_radius - 3e-3);
  for (std::size_t i = 0; i < loads.size(); ++i) {
    const rig::StaticResult& r = series.results[i];
    const rig::LoadedState& eq = series.equilibria[i];
    WARN("load " << r.load << " N: deflection " << 1e3 * r.deflection << " mm, patch " << 1e3 * r.contact_patch_length
         << " mm, Kx " << r.kx << " Ky " << r.ky << " Kz " << r.kz << " N/m, Kaz " << r.kaz << " N m/rad, k_mz "
         << r.rot_z_sticking_factor << " m, Fx +- " << r.fx_plus << " / " << r.fx_minus << ", Fy +- " << r.fy_plus
         << " / " << r.fy_minus << ", Mz +- " << r.mz_plus << " / " << r.mz_minus << ", bristles " << r.bristles_in_contact
         << " (sliding in the shifts up to " << r.bristles_sliding_in_shifts << ")");
    CHECK(std::abs(eq.totals.normal_force - r.load) < 0.005 * r.load);
    CHECK(std::abs(eq.totals.force.z() - r.load) < 0.005 * r.load);
    CHECK(r.kx > 0.0);
    CHECK(r.ky > 0.0);
    CHECK(r.kz > 0.0);
    CHECK(r.kaz > 0.0);
    // The symmetric tire at rest: a shift (turn) and its opposite give opposite forces (moments).
    CHECK(std::abs(r.fx_plus + r.fx_minus) < 0.02 * std::abs(r.fx_plus));
    CHECK(std::abs(r.fy_plus + r.fy_minus) < 0.02 * std::abs(r.fy_plus));
    CHECK(std::abs(r.mz_plus + r.mz_minus) < 0.02 * std::abs(r.mz_plus));
    // k_mz is a mean distance inside the patch: below its half diagonal.
    CHECK(r.rot_z_sticking_factor > 0.0);
    CHECK(r.rot_z_sticking_factor < 0.5 * std::hypot(eq.totals.patch_length, eq.totals.patch_width));
    if (i > 0) {
      CHECK(r.deflection > series.results[i - 1].deflection);
      CHECK(r.contact_patch_length >= series.results[i - 1].contact_patch_length);
    }
  }
  // Kz at the middle load against the secant of the deflection-load curve across it.
  const double secant = (loads[2] - loads[0]) / (series.results[2].deflection - series.results[0].deflection);
  INFO("Kz " << series.results[1].kz << " N/m, secant " << secant << " N/m");
  CHECK(std::abs(series.results[1].kz - secant) < 0.05 * secant);
}

TEST_CASE("rig free rolling (33.3.13.6): the effective radius lies between the loaded radius and R0", "[rig][slow]") {
  rig::RigTire<> tire = on_rig(bundled_tire(), 12, 60);
  const double unloaded_radius = rig::minimum_load_equilibrium(tire).centre_height;
  const rig::LoadedState loaded = rig::loaded_equilibrium(tire, 3000.0);
  const rig::FreeRollingResult rolling = rig::free_rolling(tire, loaded);
  REQUIRE(rolling.run.completed);
  WARN("free rolling at " << rolling.speed << " m/s, " << rolling.load << " N: omega_0 " << rolling.spin_rate
       << " rad/s, r_e0 " << rolling.effective_radius << " m, loaded radius " << loaded.centre_height
       << " m at rest / " << rolling.centre_height << " m rolling, R0 " << unloaded_radius << " m, Fx "
       << rolling.longitudinal_force << " N, Fy " << rolling.lateral_force << " N, Mz " << rolling.aligning_moment
       << " N m, N " << rolling.normal_force << " N, patch "
       << 1e3 * rolling.contact_patch_length << " mm; " << rolling.statistics.steps << " steps, "
       << rolling.statistics.factorizations << " factorizations");
  CHECK(rolling.effective_radius > rolling.centre_height);
  CHECK(rolling.effective_radius < unloaded_radius);
  // Rolling on its own: the mean normal force is the load, the mean longitudinal force a
  // small rolling resistance (below 2 % of the load) that points backwards.
  CHECK(std::abs(rolling.normal_force - rolling.load) < 0.01 * rolling.load);
  CHECK(rolling.longitudinal_force < 0.0);
  CHECK(-rolling.longitudinal_force < 0.02 * rolling.load);
}

TEST_CASE("rig controls: the smooth step holds its ends, passes the middle, and its derivatives are the finite "
          "differences of its value",
          "[rig][fast]") {
  const double x0 = 0.2, h0 = -1.5, x1 = 0.7, h1 = 2.5;
  CHECK(rig::smooth_step(0.0, x0, h0, x1, h1).value == h0);
  CHECK(rig::smooth_step(1.0, x0, h0, x1, h1).value == h1);
  CHECK(rig::smooth_step(0.45, x0, h0, x1, h1).value == Approx(0.5 * (h0 + h1)));
  CHECK(rig::smooth_step(x1 - 1e-9, x0, h0, x1, h1).rate == Approx(0.0).margin(1e-6));  // C1 at the ends
  const double e = 1e-6;
  for (const double x : {0.25, 0.4, 0.55, 0.68}) {
    const tire::PrescribedValue at = rig::smooth_step(x, x0, h0, x1, h1);
    const tire::PrescribedValue plus = rig::smooth_step(x + e, x0, h0, x1, h1);
    const tire::PrescribedValue minus = rig::smooth_step(x - e, x0, h0, x1, h1);
    CHECK(at.rate == Approx((plus.value - minus.value) / (2 * e)).epsilon(1e-7));
    CHECK(at.acceleration == Approx((plus.rate - minus.rate) / (2 * e)).epsilon(1e-6));
  }
  CHECK_THROWS_AS(rig::step_control(1.0, 0.0, 1.0, 1.0), ArgumentError);
}

TEST_CASE("hub joint (33.3.1.2.1): a spring holds the wheel where it balances the load, and the wheel on a spring "
          "and damper in the air oscillates at sqrt(k / m) with the damping ratio d / (2 sqrt(k m))",
          "[rig][slow]") {
  rig::RigTire<> tire = on_rig(bundled_tire(), 8, 24);
  const road::Ground far_road = road::fixed_ground(std::make_shared<road::FlatRoad>(-10.0));  // never touched
  contact::ContactData contact_data(tire.contact_model().layout);
  const double wheel_mass = tire.model().shell_mass + tire.description().rim.mass;
  const double frequency = 5.0, damping_ratio = 0.02;  // Hz; far below the tire's own modes (37 Hz and up)
  const double stiffness = wheel_mass * std::pow(2.0 * M_PI * frequency, 2);
  tire::RimSupport support = tire::RimSupport::vertical_load(rig::RimPose::Zero(), -500.0);
  support.held[0] = false;  // x free on a spring towards a target of 2 mm
  support.stiffness[0] = 1e5;
  support.target[0] = rig::constant_control(2e-3);
  support.stiffness[2] = stiffness;
  support.damping[2] = damping_ratio * 2.0 * std::sqrt(stiffness * wheel_mass);
  using System = rig::RigTire<>::System;
  System system(tire.model(), tire.data(), support, tire.contact_model(), contact_data, far_road);

  // Static: the springs balance the load and hold the target.
  const tire::StaticEquilibriumResult rest =
      tire::static_equilibrium(system, system.system_coordinates(tire.inflated().q));
  const VectorX at_rest = system.wheel_coordinates(rest.q);
  const int rim = tire.model().rim_first();
  CHECK(at_rest[rim + 2] == Approx(-500.0 / stiffness).epsilon(1e-6));
  CHECK(at_rest[rim + 0] == Approx(2e-3).epsilon(1e-6));

  // Dynamic: released 5 mm above its rest height, in the air (no load change).
  VectorX q0 = rest.q;
  const Eigen::Index height = system.size() - 1;  // z is the last free rim coordinate here
  q0[height] += 5e-3;
  integrate::GeneralizedAlphaOptions alpha;
  alpha.rho_infinity = 1.0;  // no numerical damping: the measured decay is the damper's
  alpha.step = 1e-3;
  alpha.keep_decomposition_steps = 20;
  integrate::Simulation<System, integrate::GeneralizedAlpha> simulation(system, alpha, 0.0, q0,
                                                                        VectorX::Zero(q0.size()));
  std::vector<double> times, heights;
  simulation.add_observer([&](double t, const VectorX& q, const VectorX&) {
    times.push_back(t);
    heights.push_back(q[height] - rest.q[height]);
  });
  REQUIRE(simulation.run_to(0.8).completed);
  // Upward zero crossings (linear interpolation) give the period; successive maxima the decrement.
  std::vector<double> crossings, maxima;
  for (std::size_t k = 1; k + 1 < heights.size(); ++k) {
    if (heights[k] < 0.0 && heights[k + 1] >= 0.0)
      crossings.push_back(times[k] + (times[k + 1] - times[k]) * (-heights[k]) / (heights[k + 1] - heights[k]));
    if (heights[k] > heights[k - 1] && heights[k] >= heights[k + 1]) maxima.push_back(heights[k]);
  }
  REQUIRE(crossings.size() >= 3);
  REQUIRE(maxima.size() >= 3);
  const double period = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  const double decrement = std::log(maxima.front() / maxima.back()) / static_cast<double>(maxima.size() - 1);
  const double measured_ratio = decrement / std::sqrt(4.0 * M_PI * M_PI + decrement * decrement);
  WARN("wheel on the hub spring: period " << period << " s (1 / f = " << 1.0 / frequency << " s), damping ratio "
       << measured_ratio << " (set " << damping_ratio << ")");
  // The damped period 1 / (f sqrt(1 - zeta^2)); the tire on its sidewalls adds a little mass
  // compliance, so within 2 %.
  CHECK(period == Approx(1.0 / (frequency * std::sqrt(1.0 - damping_ratio * damping_ratio))).epsilon(0.02));
  CHECK(measured_ratio == Approx(damping_ratio).epsilon(0.1));
}

TEST_CASE("rig slip program: levels, windows and the control's smooth steps", "[rig][fast]") {
  rig::SlipProgram program{2.5, 1.0, 0.1, 0.3, 0.1, 0.2};
  const std::vector<double> levels = program.levels();
  REQUIRE(levels.size() == 3);
  CHECK(levels[2] == 2.5);
  CHECK(program.end_time() == Approx(0.2 + 3 * 0.4));
  CHECK(program.window(1).first == Approx(0.2 + 0.8 - 0.1));
  const tire::TimeFunction control = program.control(2.0);
  CHECK(control(0.1).value == 0.0);
  CHECK(control(0.25).value == Approx(2.0 * 0.5));           // half-way through the first transition
  CHECK(control(0.5).value == Approx(2.0 * 1.0));            // first hold
  CHECK(control(0.65).value == Approx(2.0 * 1.5));           // half-way to the second level
  CHECK(control(5.0).value == Approx(2.0 * 2.5));            // after the program: its last level
  CHECK_THROWS_AS((rig::SlipProgram{1.0, 0.5, 0.1, 0.1, 0.2, 0.0}.validate()), ArgumentError);  // window > hold
}

namespace {

/// The bundled tire made mirror-symmetric about its mid-plane: every ply at an angle other
/// than 0 or 90 degrees (the +-20 degree steel belts) turned to 0. The angle-ply belts make the
/// bundled tire itself asymmetric: rolling straight it has a ply-steer force (Fy = 110 N at
/// 3 kN on 12 x 60, the free-rolling test), so Fy(-alpha) = -Fy(alpha) holds only about that offset.
TireDescription mirror_symmetric(TireDescription tire) {
  for (MaterialZone& zone : tire.zones)
    for (material::Layer& layer : zone.layers)
      std::visit(
          [](auto& ply) {
            if constexpr (requires { ply.angle; })
              if (std::abs(std::remainder(ply.angle, 0.5 * M_PI)) > 1e-9) ply.angle = 0.0;
          },
          layer);
  return tire;
}

} // namespace

TEST_CASE("rig lateral slip (33.3.13.8): on a mirror-symmetric tire Fy and Mz antisymmetric in alpha, |Fy| rising "
          "and below f0 N, the pneumatic trail falling",
          "[rig][slow]") {
  rig::RigTire<> tire = on_rig(mirror_symmetric(bundled_tire()), 12, 60);
  const rig::LoadedState loaded = rig::loaded_equilibrium(tire, 3000.0);
  rig::FreeRollingOptions free;
  free.duration = 0.15;
  free.averaging_window = 0.05;
  const rig::FreeRollingResult rolling = rig::free_rolling(tire, loaded, free);
  REQUIRE(rolling.run.completed);
  WARN("mirror-symmetric tire rolling straight: Fy " << rolling.lateral_force << " N, Mz " << rolling.aligning_moment
       << " N m, r_e0 " << rolling.effective_radius << " m");
  rig::LateralSlipOptions lateral;
  lateral.effective_radius = rolling.effective_radius;
  lateral.program = rig::SlipProgram{2.0, 1.0, 0.05, 0.15, 0.05, 0.0};
  lateral.settle_time = 0.1;
  const rig::LateralSlipCurve left = rig::lateral_slip_test(tire, loaded, lateral);
  lateral.direction = -1.0;
  const rig::LateralSlipCurve right = rig::lateral_slip_test(tire, loaded, lateral);
  REQUIRE(left.run.completed);
  REQUIRE(right.run.completed);
  REQUIRE(left.alpha_deg.size() == 2);
  REQUIRE(right.alpha_deg.size() == 2);
  const double f0 = tire.description().contact.f0;
  for (std::size_t i = 0; i < 2; ++i) {
    WARN("alpha +-" << left.alpha_deg[i] << " deg: Fy " << left.lateral_force[i] << " / " << right.lateral_force[i]
         << " N, Mz " << left.aligning_moment[i] << " / " << right.aligning_moment[i] << " N m, Fx "
         << left.longitudinal_force[i] << " / " << right.longitudinal_force[i] << " N, N " << left.normal_force[i]
         << " N, w_y " << left.wear_index[i] << " / " << right.wear_index[i] << "; " << left.statistics.steps
         << " steps, " << left.statistics.factorizations << " factorizations");
    CHECK(std::abs(left.lateral_force[i] + right.lateral_force[i]) < 0.05 * std::abs(left.lateral_force[i]));
    CHECK(std::abs(left.aligning_moment[i] + right.aligning_moment[i]) < 0.05 * std::abs(left.aligning_moment[i]));
    CHECK(std::abs(left.lateral_force[i]) < 1.02 * f0 * left.normal_force[i]);
    CHECK(std::abs(left.normal_force[i] - 3000.0) < 0.01 * 3000.0);
    CHECK(left.wear_index[i] >= 0.0);
    // The same sign at both angles: one cornering stiffness.
    CHECK(left.lateral_force[i] * left.lateral_force[0] > 0.0);
  }
  CHECK(std::abs(left.lateral_force[1]) > std::abs(left.lateral_force[0]));
  const double trail_1 = left.aligning_moment[0] / left.lateral_force[0];
  const double trail_2 = left.aligning_moment[1] / left.lateral_force[1];
  INFO("pneumatic trail -Mz/Fy: " << -trail_1 << " m at 1 deg, " << -trail_2 << " m at 2 deg");
  CHECK(std::abs(trail_2) < std::abs(trail_1));
}
