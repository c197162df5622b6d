// The rig's tests on a coarse mesh of the bundled tire. Static (33.3.13.4, series tests 1-5
// of 33.3.14.1): loads carried, deflection and patch growing with load, Kz equal to the
// slope of the deflection-load curve, the shift and turn responses antisymmetric for the
// symmetric tire, and the sticking factor against the closed form for a uniform square.
// Free rolling (33.3.13.6): the effective radius between the loaded radius and R0. The slip
// tests, the standing turn, driving forward and the automatic series. One translation unit
// (the element code compiles slowly).
#include "fetire/rig.hpp"  // the umbrella with its parts

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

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

TEST_CASE("rig free rolling: the effective radius converges with the step (first contacts anchored within it)",
          "[rig][slow]") {
  // At 10 m/s a step of 1 ms moves the road 10 mm under the tire: bristle rows enter the
  // patch inside a step. Anchored where they touch (docs/theory/contact.md, C11a), r_e0 at
  // h = 1 ms is that at 0.5 ms to 0.1 mm; anchored at their end-of-step contact points (the
  // law before C11a) the two differed by 0.22 mm in this test (319.67 and 319.45 mm).
  rig::RigTire<> tire = on_rig(bundled_tire(), 12, 60);
  const rig::LoadedState loaded = rig::loaded_equilibrium(tire, 3000.0);
  rig::FreeRollingOptions free;
  free.speed = 10.0;
  free.duration = 0.06;
  free.averaging_window = 0.03;
  const rig::FreeRollingResult fine = rig::free_rolling(tire, loaded, free);
  free.integrator.step = 1e-3;
  const rig::FreeRollingResult coarse = rig::free_rolling(tire, loaded, free);
  REQUIRE(fine.run.completed);
  REQUIRE(coarse.run.completed);
  WARN("free rolling at 10 m/s: r_e0 " << 1e3 * fine.effective_radius << " mm at h 0.5 ms ("
       << fine.statistics.steps << " steps), " << 1e3 * coarse.effective_radius << " mm at h 1 ms ("
       << coarse.statistics.steps << " steps); Fx " << fine.longitudinal_force << " / " << coarse.longitudinal_force
       << " N");
  CHECK(std::abs(coarse.effective_radius - fine.effective_radius) < 1e-4);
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
  const tire::TimeFunction control = fetire::rig::slip_control(program, 2.0);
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
    for (material::Layer& layer : std::get<material::LayerStack>(zone.material).layers)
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

TEST_CASE("rig longitudinal slip program: the prescribed spin rate is v0 / (r_e0 (1 - s_x)) and the angle its "
          "integral",
          "[rig][fast]") {
  const rig::SlipProgram program{6.0, 2.0, 0.05, 0.1, 0.05, 0.1};
  const double speed = 4.0, radius = 0.31, angle0 = 0.2;
  const tire::TimeFunction spin = rig::spin_for_slip(program, speed, radius, angle0);
  const tire::TimeFunction slip = fetire::rig::slip_control(program, 0.01);
  CHECK(spin(0.0).value == angle0);
  CHECK(spin(0.05).rate == Approx(speed / radius));
  // Trapezoidal integral of the rate on a fine grid against the angle, and rates against
  // the slip, through transitions and holds.
  double angle = angle0;
  const double dt = 1e-5;
  for (double t = 0.0; t < program.end_time() + 0.05 - 0.5 * dt; t += dt) {
    angle += 0.5 * dt * (spin(t).rate + spin(t + dt).rate);
    if (std::fmod(t + dt, 0.01) < dt) {
      INFO("t = " << t + dt);
      CHECK(spin(t + dt).value == Approx(angle).epsilon(1e-9));
      CHECK(spin(t + dt).rate == Approx(speed / (radius * (1.0 - slip(t + dt).value))).epsilon(1e-12));
    }
  }
  const double e = 1e-6;
  for (const double t : {0.12, 0.14, 0.27, 0.5}) {
    CHECK(spin(t).acceleration == Approx((spin(t + e).rate - spin(t - e).rate) / (2 * e)).epsilon(1e-6));
  }
  CHECK_THROWS_AS(rig::spin_for_slip(rig::SlipProgram{100.0, 10.0, 0.1, 0.1, 0.1, 0.0}, speed, radius, 0.0),
                  ArgumentError);
}

TEST_CASE("rig accuracy weight for rotational DOFs (33.3.4): the tire file's 0.1 rolls with fewer Newton iterations "
          "and the results of weight 1",
          "[rig][slow]") {
  // The manual advises 0.1 for speed and asks for a comparison with 1 (Figure 33.50): the node
  // angles carry most of the first Newton correction's weighted norm (docs/benchmarks.md,
  // "Accuracy weight for rotational DOFs"). The results must agree within what the rig accepts
  // from its own step (0.1 mm of r_e0, the test above), the load within 0.1 %.
  rig::RigTire<> tire = on_rig(bundled_tire(), 12, 60);
  REQUIRE(tire.description().fe_options.rotational_accuracy_weight == 0.1);
  const rig::LoadedState loaded = rig::loaded_equilibrium(tire, 3000.0);
  rig::FreeRollingOptions free;
  free.speed = 10.0;
  free.duration = 0.06;
  free.averaging_window = 0.03;
  free.integrator = rig::rolling_integrator(tire.description());
  const rig::FreeRollingResult weighted = rig::free_rolling(tire, loaded, free);
  free.integrator.rotational_accuracy_weight = 1.0;
  const rig::FreeRollingResult full = rig::free_rolling(tire, loaded, free);
  REQUIRE(weighted.run.completed);
  REQUIRE(full.run.completed);
  WARN("free rolling at 10 m/s, angle weight 0.1 / 1: r_e0 " << 1e3 * weighted.effective_radius << " / "
       << 1e3 * full.effective_radius << " mm, Fx " << weighted.longitudinal_force << " / " << full.longitudinal_force
       << " N, N " << weighted.normal_force << " / " << full.normal_force << " N, Mz " << weighted.aligning_moment
       << " / " << full.aligning_moment << " N m; Newton iterations " << weighted.statistics.newton_iterations << " / "
       << full.statistics.newton_iterations << ", factorizations " << weighted.statistics.factorizations << " / "
       << full.statistics.factorizations);
  CHECK(weighted.statistics.newton_iterations < 0.85 * full.statistics.newton_iterations);
  CHECK(std::abs(weighted.effective_radius - full.effective_radius) < 1e-4);
  CHECK(std::abs(weighted.normal_force - full.normal_force) < 1e-3 * full.load);
  CHECK(std::abs(weighted.longitudinal_force - full.longitudinal_force) < 2e-3 * full.load);
}

TEST_CASE("rig longitudinal slip (33.3.13.7): Fx positive, rising with s_x and below f0 N, the load carried, the "
          "wear index positive",
          "[rig][slow]") {
  rig::RigTire<> tire = on_rig(bundled_tire(), 12, 60);
  const rig::LoadedState loaded = rig::loaded_equilibrium(tire, 3000.0);
  rig::FreeRollingOptions free;
  free.duration = 0.15;
  free.averaging_window = 0.05;
  const rig::FreeRollingResult rolling = rig::free_rolling(tire, loaded, free);
  REQUIRE(rolling.run.completed);
  rig::LongitudinalSlipOptions options;
  options.effective_radius = rolling.effective_radius;
  options.program = rig::SlipProgram{3.0, 1.0, 0.05, 0.1, 0.05, 0.0};
  options.settle_time = 0.05;
  const rig::LongitudinalSlipCurve curve = rig::longitudinal_slip_test(tire, loaded, options);
  REQUIRE(curve.run.completed);
  REQUIRE(curve.slip_percent.size() == 3);
  const double f0 = tire.description().contact.f0;
  for (std::size_t i = 0; i < curve.slip_percent.size(); ++i) {
    WARN("s_x " << curve.slip_percent[i] << " %: Fx " << curve.longitudinal_force[i] << " N, Fy "
         << curve.lateral_force[i] << " N, Mz " << curve.aligning_moment[i] << " N m, N " << curve.normal_force[i]
         << " N, FrPower " << curve.friction_power[i] << " W, w_x " << curve.wear_index[i] << "; "
         << curve.statistics.steps << " steps, " << curve.statistics.factorizations << " factorizations");
    CHECK(curve.longitudinal_force[i] > 0.0);
    CHECK(curve.longitudinal_force[i] < 1.02 * f0 * curve.normal_force[i]);
    CHECK(std::abs(curve.normal_force[i] - 3000.0) < 0.01 * 3000.0);
    CHECK(curve.wear_index[i] > 0.0);
    if (i > 0) CHECK(curve.longitudinal_force[i] > curve.longitudinal_force[i - 1]);
  }
}

TEST_CASE("rig standing wheel turn (33.3.14.4): the largest yaw moment agrees with k_mz f0 N within 10 %",
          "[rig][slow]") {
  rig::RigTire<> tire = on_rig(bundled_tire(), 12, 60);
  const rig::LoadedState loaded = rig::loaded_equilibrium(tire, 3000.0);
  const double k_mz = rig::detail::sticking_factor(loaded.bristles);
  const double estimate = k_mz * tire.description().contact.f0 * loaded.load;
  const rig::StandingTurnResult turn = rig::standing_turn(tire, loaded);
  REQUIRE(turn.run.completed);
  // The moment levels off: its value at the end of the turn is near the maximum.
  WARN("standing turn at 3 kN: max |Mz| " << turn.max_yaw_moment << " N m at " << turn.angle_at_max * 180.0 / M_PI
       << " deg, at the end " << turn.yaw_moment.back() << " N m; k_mz f0 N = " << estimate << " N m (k_mz " << k_mz
       << " m); " << turn.statistics.steps << " steps, " << turn.statistics.factorizations << " factorizations");
  CHECK(turn.max_yaw_moment == Approx(estimate).epsilon(0.10));
  CHECK(std::abs(turn.yaw_moment.back()) > 0.9 * turn.max_yaw_moment);
  // The road resists the turn: the moment opposes the positive yaw.
  CHECK(turn.yaw_moment.back() < 0.0);
}

TEST_CASE("rig drive forward (33.3.13.5): driven by a torque, the wheel reaches the speed where the damper's force "
          "balances the traction",
          "[rig][slow]") {
  rig::RigTire<> tire = on_rig(bundled_tire(), 12, 60);
  const rig::LoadedState loaded = rig::loaded_equilibrium(tire, 3000.0);
  rig::DriveForwardOptions options;
  options.traction_torque = 50.0;
  options.longitudinal_damping = 500.0;
  options.duration = 0.4;
  // The per-step hook sees the wheel's coordinates: the hub's travel is the integral of its speed.
  rig::TestMonitor monitor;
  std::size_t steps_seen = 0;
  double travel = 0.0, bristles_touching = 0.0;
  const int rim = tire.model().rim_first();
  monitor.on_step = [&](double, const VectorX& wheel_q, const contact::ContactData& contact) {
    ++steps_seen;
    travel = wheel_q[rim + 0];
    bristles_touching = static_cast<double>(contact.totals.bristles_in_contact);
  };
  const rig::DriveForwardResult drive = rig::drive_forward(tire, loaded, options, monitor);
  REQUIRE(drive.run.completed);
  CHECK(steps_seen == drive.time.size());
  CHECK(bristles_touching > 0.0);
  double integral = 0.0;
  for (std::size_t k = 1; k < drive.time.size(); ++k)
    integral += 0.5 * (drive.time[k] - drive.time[k - 1]) * (drive.speed[k] + drive.speed[k - 1]);
  CHECK(travel == Approx(integral).epsilon(0.01));
  // Means over the last 0.1 s.
  double speed = 0.0, spin = 0.0, force = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < drive.time.size(); ++k)
    if (drive.time[k] > options.duration - 0.1) {
      speed += drive.speed[k];
      spin += drive.spin_rate[k];
      force += drive.longitudinal_force[k];
      ++count;
    }
  REQUIRE(count > 0);
  speed /= count;
  spin /= count;
  force /= count;
  WARN("drive forward, 50 N m, d_x 500 N s/m: v " << speed << " m/s, omega " << spin << " rad/s, v / omega "
       << speed / spin << " m, Fx " << force << " N, d_x v " << options.longitudinal_damping * speed << " N, Fx r / T "
       << force * loaded.centre_height / options.traction_torque << "; " << drive.statistics.steps << " steps");
  CHECK(speed > 0.0);
  // The hub's force balance: the damper carries the road's traction.
  CHECK(options.longitudinal_damping * speed == Approx(force).epsilon(0.02));
  // The torque balance about the axle: the traction's lever is about the loaded radius (the
  // rest is rolling resistance), and a driven wheel rolls with v / omega below r_e0 ~ its height.
  CHECK(force * loaded.centre_height / options.traction_torque == Approx(1.0).epsilon(0.1));
  CHECK(speed / spin < tire.overall_radius());
}

TEST_CASE("rig series (33.3.14.1): per load every test in order, slip and cornering stiffness positive and rising "
          "with load, |F| <= f0 N, Mz peaking at a smaller angle than Fy, r_e0 between loaded radius and R0, "
          "interrupted after one load and resumed with the finished load kept",
          "[rig][slow]") {
  rig::RigTire<> tire = on_rig(bundled_tire(), 12, 60);
  rig::SeriesOptions options;
  options.loads = {2000.0, 4000.0};
  options.speed = 4.0;
  options.free_rolling_time = 0.1;
  options.free_rolling_window = 0.04;
  options.settle_time = 0.05;
  options.longitudinal = rig::SlipProgram{2.0, 1.0, 0.04, 0.08, 0.04, 0.0};
  options.lateral = rig::SlipProgram{10.0, 2.0, 0.04, 0.1, 0.04, 0.0};
  options.standing_turn = false;  // its own test above

  // Interrupted once the second load's tests begin: the first load is finished and kept.
  std::vector<std::string> seen;
  bool stop = false;
  const rig::SeriesProgress progress = [&](double load, rig::SeriesTest test, double) {
    const std::string name = std::to_string(static_cast<int>(load)) + " " + rig::series_test_name(test);
    if (seen.empty() || seen.back() != name) seen.push_back(name);
    if (load == 4000.0) stop = true;
  };
  rig::SeriesMonitor monitor;
  monitor.progress = progress;
  monitor.stop_requested = [&] { return stop; };
  std::size_t saved = 0;
  monitor.load_finished = [&](const rig::SeriesResult& so_far) { saved = so_far.loads.size(); };
  const rig::SeriesResult first = rig::run_series(tire, options, monitor);
  CHECK(saved == 1);
  CHECK_FALSE(first.completed);
  REQUIRE(first.loads.size() == 1);
  INFO("stopped: " << first.message);
  CHECK(first.message.find("interrupted") != std::string::npos);
  // The manual's order.
  REQUIRE(seen.size() >= 5);
  CHECK(seen[0] == "0 minimum-load equilibrium (R0)");
  CHECK(seen[1] == "2000 equilibrium and static stiffnesses");
  CHECK(seen[2] == "2000 free rolling (r_e0)");
  CHECK(seen[3] == "2000 Fy, Mz (alpha)");
  CHECK(seen[4] == "2000 Fx (s_x)");

  stop = false;
  const rig::SeriesResult series = rig::run_series(tire, options, {}, first.loads, first.unloaded_radius);
  REQUIRE(series.completed);
  REQUIRE(series.loads.size() == 2);
  CHECK(series.loads[0].lateral.lateral_force == first.loads[0].lateral.lateral_force);  // kept, not rerun

  const double f0 = tire.description().contact.f0;
  std::vector<double> cornering, slip_stiffness;
  for (const rig::LoadResult& r : series.loads) {
    const rig::LateralSlipCurve& lat = r.lateral;
    const rig::LongitudinalSlipCurve& lon = r.longitudinal;
    REQUIRE(lat.alpha_deg.size() == 5);
    REQUIRE(lon.slip_percent.size() == 2);
    // Initial slopes from the first level (the free-rolling offsets taken out). The wheel
    // turned to positive alpha (left) is pushed to the left: Fy > 0, and Mz < 0 aligns it.
    cornering.push_back((lat.lateral_force[0] - r.free_rolling.lateral_force) / (lat.alpha_deg[0] * M_PI / 180.0));
    slip_stiffness.push_back((lon.longitudinal_force[0] - r.free_rolling.longitudinal_force) /
                             (0.01 * lon.slip_percent[0]));
    std::ostringstream curve;
    for (std::size_t i = 0; i < lat.alpha_deg.size(); ++i)
      curve << " [" << lat.alpha_deg[i] << " deg: Fy " << lat.lateral_force[i] << " Mz " << lat.aligning_moment[i]
            << " w_y " << lat.wear_index[i] << "]";
    WARN("series " << r.load << " N: r_e0 " << r.free_rolling.effective_radius << " m, loaded radius "
         << r.statics.centre_height << " m, R0 " << series.unloaded_radius << " m, Fx(1 %) "
         << lon.longitudinal_force[0] << " N, Fx(2 %) " << lon.longitudinal_force[1] << " N;" << curve.str());
    CHECK(r.free_rolling.effective_radius > r.statics.centre_height);
    CHECK(r.free_rolling.effective_radius < series.unloaded_radius);
    std::size_t fy_peak = 0, mz_peak = 0;
    for (std::size_t i = 0; i < lat.alpha_deg.size(); ++i) {
      CHECK(std::abs(lat.lateral_force[i]) < 1.02 * f0 * lat.normal_force[i]);
      if (std::abs(lat.lateral_force[i]) > std::abs(lat.lateral_force[fy_peak])) fy_peak = i;
      if (std::abs(lat.aligning_moment[i]) > std::abs(lat.aligning_moment[mz_peak])) mz_peak = i;
    }
    for (std::size_t i = 0; i < lon.slip_percent.size(); ++i)
      CHECK(std::abs(lon.longitudinal_force[i]) < 1.02 * f0 * lon.normal_force[i]);
    CHECK(lat.alpha_deg[mz_peak] < lat.alpha_deg[fy_peak]);
  }
  INFO("cornering stiffness " << cornering[0] << " / " << cornering[1] << " N/rad, slip stiffness "
       << slip_stiffness[0] << " / " << slip_stiffness[1] << " N");
  CHECK(cornering[0] > 0.0);
  CHECK(slip_stiffness[0] > 0.0);
  CHECK(cornering[1] > cornering[0]);
  CHECK(slip_stiffness[1] > slip_stiffness[0]);
}

TEST_CASE("rig load equilibrium by integration (33.3.13.2.1, the fallback of the static solve) comes to the "
          "solved equilibrium",
          "[rig][slow]") {
  rig::RigTire<> tire = on_rig(bundled_tire(), 8, 36);
  const rig::LoadedState solved = rig::loaded_equilibrium(tire, 3000.0);
  CHECK_FALSE(solved.by_integration);
  rig::StaticTestOptions options;
  options.method = rig::EquilibriumMethod::integration;
  const rig::LoadedState integrated = rig::loaded_equilibrium(tire, 3000.0, options);
  REQUIRE(integrated.by_integration);
  WARN("load equilibrium at 3 kN on 8 x 36: solved centre height " << solved.centre_height << " m, by integration "
       << integrated.integration_centre_height << " m at rest after " << integrated.integration_time
       << " s simulated, " << integrated.centre_height << " m after the final solve of "
       << integrated.iterations << " solver iterations");
  // At rest (kinetic energy below 1e-4 J) the wheel is within 0.1 mm of the equilibrium.
  CHECK(integrated.integration_centre_height == Approx(solved.centre_height).margin(1e-4));
  CHECK(integrated.centre_height == Approx(solved.centre_height).margin(1e-6));
  CHECK(std::abs(integrated.totals.normal_force - 3000.0) < 0.005 * 3000.0);
  // From rest by integration, the final solve has little left to do.
  CHECK(integrated.iterations <= solved.iterations);
}

TEST_CASE("rig gravity switch (the manual's eg): with gravity on the road carries the load and the wheel's weight",
          "[rig][slow]") {
  rig::RigTireOptions options;
  options.segments = 8;
  options.sections = 36;
  options.gravity = true;
  rig::RigTire<> tire(bundled_tire(), options);
  const double load = 3000.0;
  const double weight = (tire.model().shell_mass + tire.description().rim.mass) * 9.81;
  const rig::LoadedState loaded = rig::loaded_equilibrium(tire, load);
  INFO("sum N " << loaded.totals.normal_force << " N, load + weight " << load + weight << " N");
  CHECK(loaded.totals.normal_force == Approx(load + weight).epsilon(0.005));
  CHECK(loaded.totals.normal_force - load > 0.9 * weight);
}

TEST_CASE("hub coupling (33.3.1.3): the bushing's generalised forces and their derivatives by dual numbers agree "
          "with finite differences, and they balance (no net force on the pair)",
          "[rig][fast]") {
  rig::HubCoupling c;
  c.translational_stiffness = Vector3(1e6, 2e6, 3e6);
  c.translational_damping = Vector3(10.0, 20.0, 30.0);
  c.rotational_stiffness = Vector3(4e4, 5e4, 6e4);
  c.rotational_damping = Vector3(1.0, 2.0, 3.0);
  Eigen::Matrix<double, 12, 1> x, x_dot;
  x << 0.01, -0.02, 0.3, 0.05, 2.0, 0.1, 0.012, -0.018, 0.297, 0.052, 1.98, 0.093;
  x_dot << 1.0, 0.2, -0.1, 0.3, 12.0, -0.2, 0.9, 0.25, -0.12, 0.28, 12.3, -0.19;
  using AD = Dual<24>;
  Eigen::Matrix<AD, 12, 1> x_ad, x_dot_ad;
  for (int k = 0; k < 12; ++k) {
    x_ad[k] = AD::variable(x[k], k);
    x_dot_ad[k] = AD::variable(x_dot[k], 12 + k);
  }
  const Eigen::Matrix<AD, 12, 1> q = rig::bushing_forces<AD>(c, x_ad, x_dot_ad);
  const Eigen::Matrix<double, 12, 1> q0 = rig::bushing_forces<double>(c, x, x_dot);
  // Action and reaction: the forces on rim and hub are opposite.
  CHECK((q0.segment<3>(0) + q0.segment<3>(6)).norm() < 1e-9 * q0.segment<3>(0).norm());
  const double e = 1e-7;
  for (int k = 0; k < 24; ++k) {
    Eigen::Matrix<double, 12, 1> xp = x, xm = x, vp = x_dot, vm = x_dot;
    (k < 12 ? xp[k] : vp[k - 12]) += e;
    (k < 12 ? xm[k] : vm[k - 12]) -= e;
    const Eigen::Matrix<double, 12, 1> fd =
        (rig::bushing_forces<double>(c, xp, vp) - rig::bushing_forces<double>(c, xm, vm)) / (2 * e);
    for (int row = 0; row < 12; ++row) {
      INFO("row " << row << ", variable " << k);
      CHECK(q[row].derivative[k] == Approx(fd[row]).margin(1e-5 * (1.0 + std::abs(fd[row]))));
    }
  }
  CHECK_THROWS_AS((rig::HubCoupling{0.0}.validate()), ArgumentError);
}

TEST_CASE("hub coupling (33.3.1.3): the loaded hub carries the load through the bushing (deflection load / k_z) onto "
          "the tire, and the wheel on the bushing of a held hub oscillates at sqrt(k / m)",
          "[rig][slow]") {
  rig::RigTire<> tire = on_rig(bundled_tire(), 8, 36);
  const rig::LoadedState loaded = rig::loaded_equilibrium(tire, 3000.0);
  const int rim = tire.model().rim_first();
  using Coupled = rig::HubCoupledSystem<element::CraigBamptonTrapezoid, rig::RigTire<>::Law>;
  integrate::GeneralizedAlphaOptions alpha;
  alpha.rho_infinity = 0.5;
  alpha.step = 5e-4;
  alpha.keep_decomposition_steps = 10;
  {
    // Static: the hub free in height under 3 kN, the bushing soft vertically.
    rig::HubCoupling coupling;
    coupling.translational_stiffness.z() = 2e5;
    coupling.translational_damping.z() = 3000.0;
    tire::RimSupport hub_joint = tire::RimSupport::vertical_load(rig::RimPose::Zero(), -3000.0);
    hub_joint.damping[2] = 2000.0;
    contact::ContactData contact_data(tire.contact_model(false).layout);
    Coupled system(tire.model(), tire.data(), hub_joint, coupling, tire.contact_model(false), contact_data,
                   tire.ground());
    Eigen::Matrix<double, 6, 1> hub = Eigen::Matrix<double, 6, 1>::Zero();
    hub[2] = loaded.q[rim + 2];  // the bushing unloaded at the start
    const VectorX q0 = system.system_coordinates(loaded.q, hub);
    system.accept_step(0.0, q0, VectorX::Zero(q0.size()));
    integrate::EquilibriumByIntegrationOptions rest;
    rest.kinetic_energy_threshold = 1e-6;
    rest.settle_time = 0.02;
    rest.maximum_time = 2.0;
    const integrate::EquilibriumByIntegrationResult r =
        integrate::equilibrium_by_integration<integrate::GeneralizedAlpha>(system, alpha, 0.0, q0, rest);
    REQUIRE(r.converged);
    system.evaluate(r.time, r.q, VectorX::Zero(r.q.size()), VectorX::Zero(r.q.size()), false);
    system.accept_step(r.time, r.q, VectorX::Zero(r.q.size()));
    const double hub_height = r.q[system.hub_index(2)], rim_height = r.q[rim + 2];
    WARN("hub coupling at 3 kN: bushing deflection " << 1e3 * (rim_height - hub_height) << " mm (load / k_z = "
         << 1e3 * 3000.0 / 2e5 << " mm), rim height " << rim_height << " m against " << loaded.q[rim + 2]
         << " m without the coupling, sum N " << contact_data.totals.normal_force << " N, at rest after " << r.time
         << " s");
    CHECK((rim_height - hub_height) * 2e5 == Approx(3000.0).epsilon(0.005));
    CHECK(contact_data.totals.normal_force == Approx(3000.0).epsilon(0.005));
    CHECK(rim_height == Approx(loaded.q[rim + 2]).margin(1e-4));
  }
  {
    // Dynamic: the hub held, the wheel in the air on a vertical bushing of 6 Hz.
    const road::Ground far_road = road::fixed_ground(std::make_shared<road::FlatRoad>(-10.0));
    const double wheel_mass = tire.model().shell_mass + tire.description().rim.mass, frequency = 6.0;
    rig::HubCoupling coupling;
    coupling.translational_stiffness.z() = wheel_mass * std::pow(2.0 * M_PI * frequency, 2);
    coupling.translational_damping.z() = 0.0;
    contact::ContactData contact_data(tire.contact_model().layout);
    Coupled system(tire.model(), tire.data(), tire::RimSupport::held_at(rig::RimPose::Zero()), coupling,
                   tire.contact_model(), contact_data, far_road);
    VectorX q0 = system.system_coordinates(tire.inflated().q, Eigen::Matrix<double, 6, 1>::Zero());
    q0[rim + 2] += 3e-3;
    alpha.rho_infinity = 1.0;
    alpha.step = 1e-3;
    integrate::Simulation<Coupled, integrate::GeneralizedAlpha> simulation(system, alpha, 0.0, q0,
                                                                           VectorX::Zero(q0.size()));
    std::vector<double> times, heights;
    simulation.add_observer([&](double t, const VectorX& q, const VectorX&) {
      times.push_back(t);
      heights.push_back(q[rim + 2]);
    });
    REQUIRE(simulation.run_to(0.6).completed);
    std::vector<double> crossings;
    for (std::size_t k = 0; k + 1 < heights.size(); ++k)
      if (heights[k] < 0.0 && heights[k + 1] >= 0.0)
        crossings.push_back(times[k] + (times[k + 1] - times[k]) * (-heights[k]) / (heights[k + 1] - heights[k]));
    REQUIRE(crossings.size() >= 3);
    const double period = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
    WARN("wheel on the hub bushing: period " << period << " s (1 / f = " << 1.0 / frequency << " s)");
    // The tire on its sidewalls adds a little compliance between rim and tread mass: within 2 %.
    CHECK(period == Approx(1.0 / frequency).epsilon(0.02));
  }
}

TEST_CASE("hub coupling (33.3.1.3): the rig's tests run on the hub, a soft bushing and the tire measure as springs in "
          "series, and a stiff one rolls as the rigid hub",
          "[rig][slow]") {
  const double load = 3000.0;
  rig::RigTire<> rigid = on_rig(bundled_tire(), 8, 36);
  const rig::LoadedState rigid_loaded = rig::loaded_equilibrium(rigid, load);
  const double rigid_unloaded = rig::minimum_load_equilibrium(rigid).hub_height;
  const rig::StaticResult rigid_static = rig::static_tests(rigid, rigid_loaded, rigid_unloaded);
  CHECK(rigid_loaded.hub_height == rigid_loaded.centre_height);  // without coupling the rim is the hub

  // A bushing as soft as the tire in translation, stiff in rotation: the rim's pitch under Fx
  // then moves the contact by about Fx r^2 / K_r, 2e-4 of the shift. (Stiffer, 1e9, puts the
  // round-off of K_r theta above the static solve's tolerance.)
  rig::RigTireOptions options;
  options.segments = 8;
  options.sections = 36;
  rig::HubCoupling bushing;
  bushing.translational_stiffness = Vector3(2e5, 1.5e5, 3e5);
  bushing.rotational_stiffness = Vector3::Constant(1e8);
  options.hub_coupling = bushing;
  rig::RigTire<> coupled(bundled_tire(), options);
  const rig::LoadedState coupled_loaded = rig::loaded_equilibrium(coupled, load);
  const double coupled_unloaded = rig::minimum_load_equilibrium(coupled).hub_height;
  const rig::StaticResult coupled_static = rig::static_tests(coupled, coupled_loaded, coupled_unloaded);

  const auto in_series = [](double tire, double spring) { return 1.0 / (1.0 / tire + 1.0 / spring); };
  WARN("hub coupling at " << load << " N: Kx " << coupled_static.kx << " (series " << in_series(rigid_static.kx, 2e5)
       << "), Ky " << coupled_static.ky << " (" << in_series(rigid_static.ky, 1.5e5) << "), Kz " << coupled_static.kz
       << " (" << in_series(rigid_static.kz, 3e5) << ") N/m; deflection " << 1e3 * coupled_static.deflection
       << " mm (tire " << 1e3 * rigid_static.deflection << " + bushing "
       << 1e3 * (load - rigid.tire_weight()) / 3e5 << "); bushing deflection "
       << 1e3 * (coupled_loaded.centre_height - coupled_loaded.hub_height) << " mm");
  CHECK(coupled_static.kx == Approx(in_series(rigid_static.kx, 2e5)).epsilon(0.002));
  CHECK(coupled_static.ky == Approx(in_series(rigid_static.ky, 1.5e5)).epsilon(0.002));
  CHECK(coupled_static.kz == Approx(in_series(rigid_static.kz, 3e5)).epsilon(0.002));
  // The yaw stiffness is the tire's in series with the bushing's (1e8 N m/rad).
  CHECK(coupled_static.kaz == Approx(in_series(rigid_static.kaz, 1e8)).epsilon(0.002));
  CHECK(coupled_loaded.centre_height - coupled_loaded.hub_height == Approx(load / 3e5).epsilon(0.005));
  CHECK(coupled_loaded.centre_height == Approx(rigid_loaded.centre_height).margin(2e-5));
  CHECK(coupled_static.deflection ==
        Approx(rigid_static.deflection + (load - rigid.tire_weight()) / 3e5).margin(2e-5));

  // Rolling on the default bushing (1e7 N/m, 1e6 N m/rad): the rig's free-rolling test gives
  // the rigid hub's effective radius.
  rig::RigTireOptions stiff = options;
  stiff.hub_coupling = rig::HubCoupling{};
  rig::RigTire<> stiff_rig(bundled_tire(), stiff);
  const rig::LoadedState stiff_loaded = rig::loaded_equilibrium(stiff_rig, load);
  const rig::FreeRollingResult stiff_rolling = rig::free_rolling(stiff_rig, stiff_loaded);
  const rig::FreeRollingResult rigid_rolling = rig::free_rolling(rigid, rigid_loaded);
  REQUIRE(stiff_rolling.run.completed);
  REQUIRE(rigid_rolling.run.completed);
  WARN("free rolling at 3 kN on 8x36: r_e0 " << stiff_rolling.effective_radius << " m on the bushing, "
       << rigid_rolling.effective_radius << " m on the rigid hub; Fx " << stiff_rolling.longitudinal_force << " / "
       << rigid_rolling.longitudinal_force << " N; " << stiff_rolling.statistics.steps << " / "
       << rigid_rolling.statistics.steps << " steps");
  CHECK(stiff_rolling.effective_radius == Approx(rigid_rolling.effective_radius).margin(1e-4));
  CHECK(stiff_rolling.normal_force == Approx(load).epsilon(0.01));
}
