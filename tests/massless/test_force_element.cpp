// The massless tire as a force element (massless/force_element.hpp): the static load from the
// deflection, free rolling, prescribed longitudinal slip, the yawed wheel's lateral slip and
// its sign, the moment at the centre against a hand calculation on a cambered wheel, the
// loads on a banked road as the flat road's rotated, mirror symmetry, the wheel off the road,
// and bad input refused.
#include "fetire/massless/force_element.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "fetire/core/rotation.hpp"
#include "fetire/road/flat_road.hpp"

#include "../support/require_argument_error.hpp"
#include "massless_samples.hpp"

using namespace fetire;
using namespace fetire::massless;

namespace {

constexpr double degree = std::numbers::pi / 180.0;

// The shared sample (massless_samples.hpp), with the specification's trail law.
TMeasyParameters tmeasy() { return test::sample_tmeasy(2); }

// Two loads of rig-like curves; `offsets` adds rolling resistance, ply steer and its moment.
TabularModel tabular(bool offsets) {
  const std::vector<double> sx{2, 4, 6, 8, 10, 12};
  const std::vector<double> alpha{2, 4, 6, 8, 10};
  TabularLoadCurves a{2000.0, sx, {760, 1300, 1480, 1550, 1580, 1585}, alpha, {900, 1330, 1450, 1500, 1520},
                      {-11, -5, -1.6, 0.6, 1.9}, {}, {}, {}};
  TabularLoadCurves b{3000.0, sx, {1083.9, 1858.0, 2105.7, 2208.3, 2247.0, 2250.1}, alpha,
                      {1296.3, 1901.2, 2070.9, 2144.2, 2168.1}, {-19.72, -9.62, -2.97, 1.15, 3.54}, {}, {}, {}};
  if (offsets) {
    a.free_rolling_Fx_N = -25.0, a.free_rolling_Fy_N = 60.0, a.free_rolling_Mz_Nm = -1.2;
    b.free_rolling_Fx_N = -32.0, b.free_rolling_Fy_N = 75.0, b.free_rolling_Mz_Nm = -1.5;
  }
  return make_tabular_model({a, b});
}

VerticalProperties vertical() {
  VerticalProperties v;
  v.unloaded_radius = 0.33;
  v.vertical_stiffness = 200000.0;
  v.vertical_damping = 400.0;
  v.rolling_radius_loads = {2000.0, 4000.0};
  v.rolling_radius = {0.322, 0.318};
  return v;
}

// The wheel standing upright, heading +X, its centre at `height` above the road frame's origin.
WheelState upright(double height) {
  WheelState s;
  s.position = Vector3(1.5, -0.4, height);
  return s;
}

// A road that is a plane through `origin` with unit normal `normal` (banked, sloped).
class TiltedPlane final : public road::Road {
public:
  TiltedPlane(Vector3 origin, Vector3 normal) : origin_(origin), normal_(normal.normalized()) {}
  road::SurfacePoint probe(const Vector3& point) const override {
    road::SurfacePoint s;
    s.found = true;
    s.penetration = -normal_.dot(point - origin_);
    s.normal = normal_;
    s.surface_point = point + s.penetration * normal_;
    return s;
  }
  bool may_touch(const Vector3&, const Vector3&) const override { return true; }
  std::string description() const override { return "tilted plane (test)"; }

private:
  Vector3 origin_, normal_;
};

// A road with nothing under the wheel.
class NoRoad final : public road::Road {
public:
  road::SurfacePoint probe(const Vector3&) const override { return {}; }
  bool may_touch(const Vector3&, const Vector3&) const override { return false; }
  std::string description() const override { return "no road (test)"; }
};

void check_close(const Vector3& a, const Vector3& b, double margin) {
  INFO("a = " << a.transpose() << ", b = " << b.transpose());
  CHECK((a - b).cwiseAbs().maxCoeff() <= margin);
}

} // namespace

TEST_CASE("massless tire at the static deflection of a load F carries Fz = F on a flat road", "[massless][fast]") {
  const MasslessTire tire(tmeasy(), vertical());
  const road::FlatRoad road(0.2);
  for (double F : {1500.0, 3000.0, 4500.0}) {
    const double height = 0.2 + 0.33 - F / 200000.0;
    const WheelLoads loads = tire.evaluate(upright(height), road);
    CHECK(loads.in_contact);
    CHECK(loads.normal_load == Approx(F).epsilon(1e-10));
    check_close(loads.force, Vector3(0.0, 0.0, F), 1e-9 * F);
    // The force acts at P straight below the centre: no moment about the centre.
    check_close(loads.moment, Vector3::Zero(), 1e-9 * F);
    check_close(loads.contact_point, Vector3(1.5, -0.4, 0.2), 1e-15);
    CHECK(loads.static_radius == Approx(0.33 - F / 200000.0).epsilon(1e-12));
    CHECK(loads.slip_x == 0.0);
    CHECK(loads.slip_y == 0.0);
  }
}

TEST_CASE("massless tire adds the damping force of the deflection rate and never pulls", "[massless][fast]") {
  const MasslessTire tire(tmeasy(), vertical());
  const road::FlatRoad road;
  WheelState s = upright(0.33 - 0.015);  // Kz dz = 3000 N
  s.velocity = Vector3(0.0, 0.0, -0.5);  // moving down: dz grows at 0.5 m/s
  WheelLoads loads = tire.evaluate(s, road);
  CHECK(loads.deflection_rate == Approx(0.5).epsilon(1e-15));
  CHECK(loads.normal_load == Approx(3000.0 + 400.0 * 0.5).epsilon(1e-12));
  s.velocity = Vector3(0.0, 0.0, 10.0);  // Kz dz + Dz dz_dot = 3000 - 4000 < 0
  loads = tire.evaluate(s, road);
  CHECK(loads.in_contact);
  CHECK(loads.normal_load == 0.0);
  CHECK(loads.force == Vector3::Zero());
  CHECK(loads.moment == Vector3::Zero());
}

TEST_CASE("massless tire in free rolling has no TMEasy Fx and the tabular model's free-rolling values",
          "[massless][fast]") {
  const VerticalProperties v = vertical();
  const double height = 0.33 - 0.0137;
  const double Fz = 200000.0 * (0.33 - height);  // as the element computes it: Kz (R0 - r_S)
  const double r_D = v.rolling_radius_at(Fz);
  CHECK(r_D == Approx(0.322 - 0.004 * (Fz - 2000.0) / 2000.0).epsilon(1e-14));
  WheelState s = upright(height);
  s.velocity = Vector3(12.0, 0.0, 0.0);
  s.angular_velocity = Vector3(0.0, 12.0 / r_D, 0.0);

  const WheelLoads t = MasslessTire(tmeasy(), v).evaluate(s, road::FlatRoad());
  CHECK(t.normal_load == Approx(Fz).epsilon(1e-12));
  CHECK(t.dynamic_radius == r_D);
  CHECK(std::abs(t.slip_x) <= 1e-15);
  CHECK(std::abs(t.longitudinal_force) <= 1e-9);
  CHECK(std::abs(t.force.x()) <= 1e-9);

  const TabularModel model = tabular(true);
  const WheelLoads b = MasslessTire(model, v).evaluate(s, road::FlatRoad());
  const TabularForces rolling = tabular_forces(model, b.normal_load, 0.0, 0.0);
  CHECK(rolling.Fx < -25.0);  // the rolling resistance, interpolated between the loads
  CHECK(b.longitudinal_force == Approx(rolling.Fx).margin(1e-9));
  CHECK(b.lateral_force == Approx(rolling.Fy).margin(1e-9));
  CHECK(b.aligning_moment == Approx(rolling.Mz).margin(1e-9));
}

TEST_CASE("massless tire driven or braked at a slip s_x reproduces tmeasy_forces at its load and slip",
          "[massless][fast]") {
  const TMeasyParameters p = tmeasy();
  const VerticalProperties v = vertical();
  const MasslessTire tire(p, v);
  const double V = 8.0, vN = ForceElementOptions{}.regularization_speed;
  for (double target : {0.03, 0.1, 0.4, -0.05, -0.3}) {
    WheelState s = upright(0.33 - 0.012);
    const double r_D = v.rolling_radius_at(200000.0 * 0.012);
    // (W5) solved for Omega: s_x = -(V - r_D Omega) / (r_D Omega + v_N)
    s.velocity = Vector3(V, 0.0, 0.0);
    s.angular_velocity = Vector3(0.0, (V + target * vN) / (r_D * (1.0 - target)), 0.0);
    const WheelLoads loads = tire.evaluate(s, road::FlatRoad());
    INFO("s_x = " << target);
    CHECK(loads.slip_x == Approx(target).epsilon(1e-12));
    CHECK(loads.slip_y == 0.0);
    const TMeasyForces expected = tmeasy_forces(p, loads.normal_load, loads.slip_x, loads.slip_y);
    CHECK(loads.longitudinal_force == expected.Fx);
    CHECK(loads.lateral_force == expected.Fy);
    CHECK(loads.force.x() == expected.Fx);
    CHECK(loads.force.z() == loads.normal_load);
    CHECK(loads.force.x() == Approx(tmeasy_forces(p, 2400.0, target, 0.0).Fx).epsilon(1e-9));
    CHECK((target > 0.0) == (loads.force.x() > 0.0));  // driving pushes forward, braking back
  }
}

TEST_CASE("massless tire yawed left of its path by alpha has s_y = tan(alpha) and Fy > 0", "[massless][fast]") {
  ForceElementOptions exact;
  exact.regularization_speed = 0.0;  // Rill's slips without regularisation
  const VerticalProperties v = vertical();
  const MasslessTire tire(tmeasy(), v, exact);
  const MasslessTire regularized(tmeasy(), v);
  const double V = 10.0;
  for (double alpha_deg : {1.0, 3.0, 8.0, 20.0}) {
    const double alpha = alpha_deg * degree;
    WheelState s = upright(0.33 - 0.015);
    s.rotation = rotation_z(alpha);  // heading (cos, sin, 0): turned to the left of the velocity +X
    s.velocity = Vector3(V, 0.0, 0.0);
    const double r_D = v.rolling_radius_at(3000.0);
    s.angular_velocity = (V * std::cos(alpha) / r_D) * s.rotation.col(1);  // free rolling along the heading
    INFO("alpha = " << alpha_deg << " deg");
    const WheelLoads loads = tire.evaluate(s, road::FlatRoad());
    CHECK(loads.slip_y == Approx(std::tan(alpha)).epsilon(1e-13));
    CHECK(std::abs(loads.slip_x) <= 1e-15);
    CHECK(loads.lateral_force > 0.0);
    // The positive trail turns the wheel back to its path; beyond s_Q^0 (0.2 at 3 kN) the
    // trail of nMz = 2 has vanished (T7).
    if (std::tan(alpha) < 0.2)
      CHECK(loads.aligning_moment < 0.0);
    else
      CHECK(loads.aligning_moment == 0.0);
    // Fy pushes the wheel to its left: along e_y = (-sin, cos, 0) in the road frame.
    check_close(loads.lateral_direction, Vector3(-std::sin(alpha), std::cos(alpha), 0.0), 1e-15);
    CHECK(loads.force.dot(Vector3(-std::sin(alpha), std::cos(alpha), 0.0)) == Approx(loads.lateral_force));
    CHECK(loads.force.y() > 0.0);
    // With v_N the slip is V sin / (V cos + v_N), (W5).
    const WheelLoads r = regularized.evaluate(s, road::FlatRoad());
    CHECK(r.slip_y == Approx(V * std::sin(alpha) / (V * std::cos(alpha) + 0.01)).epsilon(1e-13));
  }
}

TEST_CASE("massless tire moment at the centre is (P - C) x F + Mz e_n on a cambered wheel, by hand",
          "[massless][fast]") {
  const VerticalProperties v = vertical();
  const MasslessTire tire(tmeasy(), v);
  const double gamma = 4.0 * degree, h = 0.315;
  WheelState s = upright(h);
  s.rotation = rotation_x(gamma);  // rolled about the heading: the spin axis (0, cos, sin)
  const double Omega = 9.0 / 0.32;
  s.velocity = Vector3(9.0, -0.6, 0.0);  // sliding to the right: s_y > 0
  s.angular_velocity = Omega * s.rotation.col(1);
  const WheelLoads loads = tire.evaluate(s, road::FlatRoad());
  // By hand: e_x = X, e_y = Y, e_n = Z; the rim plane's up direction e_zB = (0, -sin, cos) meets
  // the road at r_S = h / cos(gamma), P = C + (0, h tan(gamma), -h).
  const double r_S = h / std::cos(gamma);
  CHECK(loads.static_radius == Approx(r_S).epsilon(1e-14));
  CHECK(loads.normal_load == Approx(200000.0 * (0.33 - r_S)).epsilon(1e-12));
  check_close(loads.contact_point, Vector3(1.5, -0.4 + h * std::tan(gamma), 0.0), 1e-15);
  check_close(loads.longitudinal_direction, Vector3::UnitX(), 1e-15);
  CHECK(loads.spin_rate == Approx(Omega).epsilon(1e-15));
  CHECK(loads.slip_y == Approx(0.6 / (loads.dynamic_radius * Omega + 0.01)).epsilon(1e-14));
  const double Fx = loads.longitudinal_force, Fy = loads.lateral_force, Fz = loads.normal_load;
  const double Mz = loads.aligning_moment;
  CHECK(Fy > 0.0);
  CHECK(Mz != 0.0);
  check_close(loads.force, Vector3(Fx, Fy, Fz), 1e-12);
  // r = (0, h tan, -h): M = r x F + Mz Z = (h tan Fz + h Fy, -h Fx, -h tan Fx + Mz)
  const double t = std::tan(gamma);
  check_close(loads.moment, Vector3(h * t * Fz + h * Fy, -h * Fx, -h * t * Fx + Mz), 1e-9);
}

TEST_CASE("massless tire on a banked road gives the flat road's loads rotated with the road", "[massless][fast]") {
  const MasslessTire tire(tmeasy(), vertical());
  WheelState s = upright(0.318);
  s.rotation = rotation_z(5.0 * degree) * rotation_x(-3.0 * degree);  // yawed and cambered
  s.velocity = Vector3(7.0, 0.3, -0.2);
  s.angular_velocity = 23.0 * s.rotation.col(1) + Vector3(0.4, 0.0, 0.7);  // spin and the carrier's rotation
  const WheelLoads flat = tire.evaluate(s, road::FlatRoad());
  CHECK(flat.in_contact);
  CHECK(std::abs(flat.slip_x) > 0.01);
  CHECK(std::abs(flat.slip_y) > 0.01);
  for (const Matrix3& Q : {Matrix3(rotation_x(12.0 * degree)), Matrix3(rotation_y(-8.0 * degree) * rotation_z(0.5)),
                           Matrix3(rotation_x(3.0 * degree) * rotation_y(6.0 * degree))}) {
    const Vector3 origin(0.3, -2.0, 0.7);  // the plane through `origin` with normal Q Z
    const TiltedPlane banked(origin, Q * Vector3::UnitZ());
    WheelState q;
    q.position = origin + Q * s.position;
    q.rotation = Q * s.rotation;
    q.velocity = Q * s.velocity;
    q.angular_velocity = Q * s.angular_velocity;
    const WheelLoads loads = tire.evaluate(q, banked);
    CHECK(loads.normal_load == Approx(flat.normal_load).epsilon(1e-11));
    CHECK(loads.slip_x == Approx(flat.slip_x).epsilon(1e-11));
    CHECK(loads.slip_y == Approx(flat.slip_y).epsilon(1e-11));
    check_close(loads.force, Q * flat.force, 1e-8);
    check_close(loads.moment, Q * flat.moment, 1e-8);
    check_close(loads.contact_point, origin + Q * flat.contact_point, 1e-13);
    // and the hand formula at the contact point found
    const Vector3 F = loads.longitudinal_force * loads.longitudinal_direction +
                      loads.lateral_force * loads.lateral_direction + loads.normal_load * loads.contact_normal;
    check_close(loads.moment, (loads.contact_point - q.position).cross(F) + loads.aligning_moment * loads.contact_normal,
                1e-9);
  }
}

TEST_CASE("massless tire mirrored about the wheel's vertical plane mirrors Fy and Mz", "[massless][fast]") {
  const Matrix3 mirror = Vector3(1.0, -1.0, 1.0).asDiagonal();
  for (bool use_tabular : {false, true}) {
    WheelState s = upright(0.316);
    s.rotation = rotation_z(4.0 * degree) * rotation_x(2.0 * degree);
    s.velocity = Vector3(10.0, 0.2, 0.05);
    s.angular_velocity = 33.0 * s.rotation.col(1) + Vector3(0.1, 0.2, 0.3);
    // The mirror image: positions and velocities by M, the rotation M A M, the angular velocity
    // (an axial vector) by -M.
    WheelState m;
    m.position = mirror * s.position;
    m.rotation = mirror * s.rotation * mirror;
    m.velocity = mirror * s.velocity;
    m.angular_velocity = -(mirror * s.angular_velocity);
    const auto check_mirrored = [&](const WheelLoads& a, const WheelLoads& b) {
      CHECK(a.slip_x == Approx(b.slip_x).epsilon(1e-13));
      CHECK(a.slip_y == Approx(-b.slip_y).epsilon(1e-13));
      CHECK(a.slip_y != 0.0);
      CHECK(a.longitudinal_force == Approx(b.longitudinal_force).epsilon(1e-12));
      CHECK(a.lateral_force == Approx(-b.lateral_force).epsilon(1e-12));
      CHECK(a.aligning_moment == Approx(-b.aligning_moment).epsilon(1e-12));
      check_close(a.force, mirror * b.force, 1e-9);
      check_close(a.moment, -(mirror * b.moment), 1e-9);
    };
    INFO((use_tabular ? "tabular" : "tmeasy"));
    if (use_tabular) {
      const MasslessTire tire(tabular(false), vertical());  // no ply steer: the model is symmetric
      check_mirrored(tire.evaluate(s, road::FlatRoad()), tire.evaluate(m, road::FlatRoad()));
    } else {
      const MasslessTire tire(tmeasy(), vertical());
      check_mirrored(tire.evaluate(s, road::FlatRoad()), tire.evaluate(m, road::FlatRoad()));
    }
  }
}

TEST_CASE("massless tire lifted off the road, or over no road, gives zero loads", "[massless][fast]") {
  const MasslessTire tire(tmeasy(), vertical());
  for (double height : {0.33, 0.331, 2.0}) {
    WheelState s = upright(height);
    s.velocity = Vector3(10.0, 1.0, -3.0);
    s.angular_velocity = Vector3(0.0, 30.0, 0.0);
    const WheelLoads loads = tire.evaluate(s, road::FlatRoad());
    INFO("height " << height);
    CHECK_FALSE(loads.in_contact);
    CHECK(loads.force == Vector3::Zero());
    CHECK(loads.moment == Vector3::Zero());
    CHECK(loads.normal_load == 0.0);
  }
  const WheelLoads none = tire.evaluate(upright(0.3), NoRoad());
  CHECK_FALSE(none.in_contact);
  CHECK(none.force == Vector3::Zero());
  // A wheel lying flat (spin axis along the normal) has no heading and no contact.
  WheelState flat = upright(0.05);
  flat.rotation = rotation_x(std::numbers::pi / 2.0);
  CHECK_FALSE(tire.evaluate(flat, road::FlatRoad()).in_contact);
}

TEST_CASE("massless tire with Rill's dynamic radius uses r_D = 2/3 R0 + 1/3 r_S", "[massless][fast]") {
  ForceElementOptions options;
  options.dynamic_radius = DynamicRadius::rill;
  const MasslessTire tire(tmeasy(), vertical(), options);
  WheelState s = upright(0.318);
  s.velocity = Vector3(5.0, 0.0, 0.0);
  s.angular_velocity = Vector3(0.0, 16.0, 0.0);
  const WheelLoads loads = tire.evaluate(s, road::FlatRoad());
  const double r_D = 2.0 / 3.0 * 0.33 + 1.0 / 3.0 * 0.318;
  CHECK(loads.dynamic_radius == Approx(r_D).epsilon(1e-15));
  CHECK(loads.slip_x == Approx(-(5.0 - r_D * 16.0) / (r_D * 16.0 + 0.01)).epsilon(1e-13));
}

TEST_CASE("massless tire refuses a bad state, bad vertical properties and bad options", "[massless][fast]") {
  const MasslessTire tire(tmeasy(), vertical());
  const road::FlatRoad road;
  WheelState s = upright(0.32);
  s.position.y() = std::numeric_limits<double>::quiet_NaN();
  test::require_argument_error([&] { tire.evaluate(s, road); }, {"position", "finite"});
  s = upright(0.32);
  s.velocity.x() = std::numeric_limits<double>::infinity();
  test::require_argument_error([&] { tire.evaluate(s, road); }, {"velocity", "finite"});
  s = upright(0.32);
  s.rotation = 1.01 * rotation_z(0.3);
  test::require_argument_error([&] { tire.evaluate(s, road); }, {"rotation", "orthonormal"});
  s.rotation = Vector3(1.0, -1.0, 1.0).asDiagonal();  // a reflection
  test::require_argument_error([&] { tire.evaluate(s, road); }, {"det", "-1"});

  VerticalProperties v = vertical();
  v.vertical_stiffness = -1.0;
  test::require_argument_error([&] { MasslessTire(tmeasy(), v); }, {"vertical stiffness Kz", "-1", "> 0"});
  v = vertical();
  v.vertical_damping = -2.0;
  test::require_argument_error([&] { MasslessTire(tmeasy(), v); }, {"vertical damping Dz", "-2"});
  v = vertical();
  v.rolling_radius = {0.32};
  test::require_argument_error([&] { MasslessTire(tmeasy(), v); }, {"number of radii", "1", "2 (one per load)"});
  v = vertical();
  v.rolling_radius_loads = {3000.0, 2000.0};
  test::require_argument_error([&] { MasslessTire(tmeasy(), v); }, {"loads[1]", "2000", "ascending"});

  ForceElementOptions bad;
  bad.regularization_speed = -0.1;
  test::require_argument_error([&] { MasslessTire(tmeasy(), vertical(), bad); }, {"regularization speed v_N", "-0.1"});
  TMeasyParameters p = tmeasy();
  p.rated_load = 0.0;
  test::require_argument_error([&] { MasslessTire(p, vertical()); }, {"rated load F_N", "> 0"});

  ForceElementOptions exact;
  exact.regularization_speed = 0.0;
  const MasslessTire standing(tmeasy(), vertical(), exact);
  test::require_argument_error([&] { standing.evaluate(upright(0.32), road); }, {"spin rate", "v_N = 0"});
}
