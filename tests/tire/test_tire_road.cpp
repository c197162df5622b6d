// The tire on the road (33.2.5): contact forces in the wheel's equations and their
// Jacobians against finite differences; a tire pressed on a flat road by a load, whose
// bristles carry the load. One translation unit (the element code compiles slowly).
#include "fetire/contact.hpp"  // the umbrellas compile with the parts
#include "fetire/rig.hpp"
#include "fetire/tire/static_equilibrium.hpp"
#include "fetire/tire/tire_system.hpp"

#include <catch2/catch.hpp>

#include <memory>

#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/road/flat_road.hpp"
#include "fetire/road/ground.hpp"
#include "fetire/road/read_road.hpp"
#include "fetire/integrate/state_file.hpp"

#include <sstream>

using namespace fetire;
using namespace fetire::tire;
using Element = element::CraigBamptonTrapezoid;
using Law = contact::BrushStribeck;

namespace {

TireDescription bundled_tire(std::size_t segments, std::size_t sections) {
  TireDescription tire = io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json");
  tire.mesh.segments = segments;
  tire.mesh.sections = sections;
  return tire;
}

Eigen::Matrix<double, 6, 1> rim_pose_zero() { return Eigen::Matrix<double, 6, 1>::Zero(); }

/// The bundled tire on a coarse mesh, inflated, without gravity, with its contact model: for
/// the tests that put it on a road.
struct PressedTire {
  TireDescription tire;
  TireModel<Element> model;
  TireData<Element> data;
  contact::ContactModel<Law> contact_model;
  contact::ContactData contact_data;
  InflationResult inflated;

  PressedTire(std::size_t segments, std::size_t sections)
      : tire(bundled_tire(segments, sections)), model(make_tire_model<Element>(tire, no_gravity())), data(model),
        contact_model(contact::make_contact_model(model.mesh, tire, contact::brush_stribeck_from(tire.contact))),
        contact_data(contact_model.layout), inflated(inflated_equilibrium(model, data)) {}
  static TireOptions no_gravity() {
    TireOptions options;
    options.gravity.setZero();
    return options;
  }
  double overall_radius() const { return 0.5 * tire.tread.overall_diameter; }
};

} // namespace

TEST_CASE("road contact: the contact forces' Jacobians agree with finite differences, sticking and sliding",
          "[tire][contact][slow]") {
  TireDescription tire = bundled_tire(8, 12);
  tire.fe_options.error_tolerance = 1e-13;
  TireOptions options;
  options.gravity.setZero();
  const auto model = make_tire_model<Element>(tire, options);
  TireData<Element> data(model);
  const InflationResult inflated = inflated_equilibrium(model, data);
  const auto contact_model = contact::make_contact_model(model.mesh, tire, contact::brush_stribeck_from(tire.contact));
  contact::ContactData contact_data(contact_model.layout);
  // The road 4 mm into the tire's lowest point; the whole wheel free, rolling forward.
  const double overall_radius = 0.5 * tire.tread.overall_diameter;
  const road::Ground ground = road::fixed_ground(std::make_shared<road::FlatRoad>(-overall_radius + 4e-3));
  TireSystem<Element, Law> on_road(model, data, RimSupport::free(), contact_model, contact_data, ground);
  TireSystem<Element> in_air(model, data, RimSupport::free());

  VectorX q = inflated.q;
  VectorX q_dot = VectorX::Zero(q.size());
  const int rim = model.rim_first();
  // Anchors from an accepted state; then move on so that deviations build up.
  on_road.accept_step(0.0, q, q_dot);
  REQUIRE(contact_data.totals.bristles_in_contact > 10);
  q[rim + 0] += 4e-3;          // the wheel centre 4 mm forward: the patch's lightly loaded edges slide,
  q[rim + 4] += 1e-3;          // turned 1 mrad on its axle,
  q[rim + 2] -= 5e-4;          // pressed 0.5 mm further
  q_dot[rim + 0] = 1.0;        // moving at 1 m/s and
  q_dot[rim + 4] = 1.0 / overall_radius * 0.9;  // spinning at 10 % drive slip: some bristles slide
  q_dot[rim + 2] = -0.01;
  const VectorX q_ddot = VectorX::Zero(q.size());

  const auto contact_residual = [&](const VectorX& qq, const VectorX& qq_dot) {
    on_road.evaluate(0.01, qq, qq_dot, q_ddot, false);
    const VectorX with = on_road.residual();
    in_air.evaluate(0.01, qq, qq_dot, q_ddot, false);
    return VectorX(with - in_air.residual());
  };
  on_road.evaluate(0.01, q, q_dot, q_ddot, true);
  const Eigen::MatrixXd with_q = Eigen::MatrixXd(on_road.jacobian_q()), with_qdot = Eigen::MatrixXd(on_road.jacobian_qdot());
  std::size_t in_contact = 0, sliding = 0;
  {
    // Count the bristles' modes at this state through an accept on a copy of the data.
    contact::ContactData probe = contact_data;
    TireSystem<Element, Law> counter(model, data, RimSupport::free(), contact_model, probe, ground);
    counter.accept_step(0.01, q, q_dot);
    in_contact = probe.totals.bristles_in_contact;
    sliding = probe.totals.bristles_sliding;
  }
  in_air.evaluate(0.01, q, q_dot, q_ddot, true);
  const Eigen::MatrixXd contact_q = with_q - Eigen::MatrixXd(in_air.jacobian_q());
  const Eigen::MatrixXd contact_qdot = with_qdot - Eigen::MatrixXd(in_air.jacobian_qdot());
  INFO("bristles in contact " << in_contact << ", sliding " << sliding);
  REQUIRE(in_contact > 10);
  REQUIRE(sliding > 0);
  REQUIRE(sliding < in_contact);

  double error_q = 0.0, error_qdot = 0.0;
  const double h = 1e-7, h_rate = 1e-6;
  for (Eigen::Index k = 0; k < q.size(); ++k) {
    VectorX plus = q, minus = q;
    plus[k] += h;
    minus[k] -= h;
    const VectorX by_q = (contact_residual(plus, q_dot) - contact_residual(minus, q_dot)) / (2 * h);
    error_q = std::max(error_q, (by_q - contact_q.col(k)).cwiseAbs().maxCoeff());
    VectorX plus_dot = q_dot, minus_dot = q_dot;
    plus_dot[k] += h_rate;
    minus_dot[k] -= h_rate;
    const VectorX by_qdot = (contact_residual(q, plus_dot) - contact_residual(q, minus_dot)) / (2 * h_rate);
    error_qdot = std::max(error_qdot, (by_qdot - contact_qdot.col(k)).cwiseAbs().maxCoeff());
  }
  const double largest_q = contact_q.cwiseAbs().maxCoeff(), largest_qdot = contact_qdot.cwiseAbs().maxCoeff();
  WARN("contact Jacobians: " << in_contact << " bristles in contact, " << sliding << " sliding; dF/dq max "
       << largest_q << " N/m, error " << error_q << "; dF/dq_dot max " << largest_qdot << " N s/m, error "
       << error_qdot);
  CHECK(largest_q > 1e3);
  CHECK(error_q < 1e-5 * largest_q);
  CHECK(error_qdot < 1e-5 * largest_qdot);
}

TEST_CASE("road contact: a bristle that touches the road within a step is anchored where it touched",
          "[tire][contact]") {
  // The inflated wheel above the flat road, then moved rigidly by (dx, 0, -dz) over a step:
  // every tip moves on a straight line and touches the road at the fraction
  // s = (z_old - H) / (z_old - z_new) of the step, at x_old + s dx. A sticking bristle's
  // anchor after the step must be there, not at its end-of-step contact point.
  PressedTire tire(8, 12);
  const auto& model = tire.model;
  auto& data = tire.data;
  const auto& contact_model = tire.contact_model;
  const double road_height = -tire.overall_radius() - 1e-3;  // 1 mm below the lowest tip
  const road::Ground ground = road::fixed_ground(std::make_shared<road::FlatRoad>(road_height));
  const VectorX q0 = tire.inflated.q, at_rest = VectorX::Zero(q0.size());
  VectorX q1 = q0;
  const int rim = model.rim_first();
  const double dx = 1e-3, dz = 3e-3, step = 1e-3;
  q1[rim + 0] += dx;
  q1[rim + 2] -= dz;

  contact::ContactData moved(contact_model.layout);
  TireSystem<Element, Law> system(model, data, RimSupport::free(), contact_model, moved, ground);
  system.accept_step(0.0, q0, at_rest);
  REQUIRE(moved.totals.bristles_in_contact == 0);
  std::vector<Vector3> old_tips(moved.results.size());
  for (std::size_t b = 0; b < old_tips.size(); ++b) old_tips[b] = moved.results[b].tip;
  system.accept_step(step, q1, at_rest);

  std::size_t checked = 0;
  double tip_motion_error = 0.0, anchor_error = 0.0, smallest_fraction = 1.0, largest_fraction = 0.0;
  for (std::size_t b = 0; b < old_tips.size(); ++b) {
    const contact::BristleResult& result = moved.results[b];
    if (!result.in_contact || result.mode != contact::FrictionMode::sticking) continue;
    tip_motion_error = std::max(tip_motion_error, (result.tip - old_tips[b] - Vector3(dx, 0.0, -dz)).norm());
    const double s = (old_tips[b].z() - road_height) / (old_tips[b].z() - result.tip.z());
    const Vector3 touched(old_tips[b].x() + s * dx, old_tips[b].y(), road_height);
    anchor_error = std::max(anchor_error, (moved.state[b].anchor - touched).head<2>().norm());
    smallest_fraction = std::min(smallest_fraction, s);
    largest_fraction = std::max(largest_fraction, s);
    ++checked;
  }
  INFO(checked << " sticking bristles touched at s = " << smallest_fraction << " .. " << largest_fraction);
  REQUIRE(checked > 10);
  CHECK(largest_fraction - smallest_fraction > 0.1);  // several rows, touching at different times
  CHECK(tip_motion_error < 1e-12);                    // the wheel moved rigidly
  CHECK(anchor_error < 1e-12);
  CHECK(moved.totals.bristles_sliding == 0);

  // The same move accepted at the same time (a static solve's state, no step in between):
  // the bristles touch "now", at their contact points, without a deviation.
  contact::ContactData in_place(contact_model.layout);
  TireSystem<Element, Law> static_system(model, data, RimSupport::free(), contact_model, in_place, ground);
  static_system.accept_step(0.0, q0, at_rest);
  static_system.accept_step(0.0, q1, at_rest);
  double static_offset = 0.0;
  for (std::size_t b = 0; b < in_place.results.size(); ++b)
    if (in_place.results[b].in_contact)
      static_offset = std::max(static_offset, (in_place.state[b].anchor - in_place.results[b].contact_point).norm());
  CHECK(in_place.totals.bristles_in_contact == moved.totals.bristles_in_contact);
  CHECK(static_offset < 1e-15);

  // The history keeps the tips out of contact: saved and restored, the next step is the same.
  contact::ContactData restored(contact_model.layout);
  contact::restore_contact_history(restored, contact::contact_history(moved));
  for (std::size_t b = 0; b < restored.state.size(); ++b) {
    const contact::BristleState &a = moved.state[b], &c = restored.state[b];
    REQUIRE(a.in_contact == c.in_contact);
    REQUIRE(a.previous_tip_known == c.previous_tip_known);
    REQUIRE(a.previous_penetration == c.previous_penetration);
    REQUIRE((a.in_contact ? a.anchor == c.anchor : a.previous_tip == c.previous_tip));
  }
  // An older history of five numbers per bristle still loads (tips out of contact unknown),
  // and a wrong size is refused with the expected sizes.
  const auto n = static_cast<Eigen::Index>(moved.state.size());
  Eigen::VectorXd older = Eigen::VectorXd::Zero(5 * n + 2);
  older[5 * n] = step;
  contact::ContactData from_older(contact_model.layout);
  contact::restore_contact_history(from_older, older);
  CHECK_FALSE(from_older.state[0].previous_tip_known);
  CHECK(from_older.totals.time == step);
  CHECK_THROWS_WITH(contact::restore_contact_history(from_older, Eigen::VectorXd::Zero(4 * n)),
                    Catch::Contains("6 per bristle"));
}

TEST_CASE("road contact: a tire pressed on the flat road by a load carries it on its bristles", "[tire][contact][slow]") {
  const TireDescription tire = bundled_tire(24, 36);
  TireOptions options;
  options.gravity.setZero();
  const auto model = make_tire_model<Element>(tire, options);
  TireData<Element> data(model);
  const InflationResult inflated = inflated_equilibrium(model, data);
  const auto contact_model = contact::make_contact_model(model.mesh, tire, contact::brush_stribeck_from(tire.contact));
  contact::ContactData contact_data(contact_model.layout);
  const double overall_radius = 0.5 * tire.tread.overall_diameter;
  const road::Ground ground = road::fixed_ground(std::make_shared<road::FlatRoad>(-overall_radius + 1e-3));
  const double load = 3000.0;  // N, down
  TireSystem<Element, Law> system(model, data, RimSupport::vertical_load(rim_pose_zero(), -load), contact_model,
                                  contact_data, ground);
  const StaticEquilibriumOptions static_options{EquilibriumSolver::kinsol, 1e-8, 1.0, 100};
  const StaticEquilibriumResult rest = static_equilibrium(system, system.system_coordinates(inflated.q), 0.0, static_options);
  INFO(rest.solve.message);
  REQUIRE(rest.solve.converged);
  system.accept_step(0.0, rest.q, VectorX::Zero(rest.q.size()));
  const contact::ContactTotals& totals = contact_data.totals;
  const VectorX wheel = system.wheel_coordinates(rest.q);
  // The unloaded tire touches the road with its centre at road height + overall radius = 1 mm.
  const double deflection = 1e-3 - wheel[model.rim_first() + 2];
  WARN("3 kN on the flat road: deflection " << 1e3 * deflection << " mm, " << totals.bristles_in_contact << " bristles in contact, sum N "
       << totals.normal_force << " N, Fz " << totals.force.z() << " N, Fx " << totals.force.x() << " N, Fy "
       << totals.force.y() << " N, patch " << 1e3 * totals.patch_length << " x " << 1e3 * totals.patch_width
       << " mm, Pmax " << totals.max_pressure / 1e3 << " kPa, Pmean " << totals.mean_pressure / 1e3 << " kPa; "
       << rest.solve.iterations << " Newton iterations");
  CHECK(deflection > 0.01);  // 10 to 40 mm: a passenger tire at 2.2 bar under its rated load
  CHECK(deflection < 0.04);
  CHECK(std::abs(totals.normal_force - load) < 0.005 * load);
  CHECK(std::abs(totals.force.z() - load) < 0.005 * load);
  CHECK(std::abs(totals.force.x()) < 1e-3 * load);
  CHECK(std::abs(totals.force.y()) < 1e-3 * load);
  // A passenger tire's patch under its rated load: of the order of 0.1 m long.
  CHECK(totals.patch_length > 0.05);
  CHECK(totals.patch_length < 0.25);
  CHECK(totals.mean_pressure > 0.5 * model.pressure);

  // The second contact law behind the same seam: at rest the regularised Coulomb law has no
  // friction, nor has the brush law without anchors: the same frictionless equilibrium.
  contact::RegularizedCoulomb coulomb;
  coulomb.friction_coefficient = tire.contact.f0;
  const auto coulomb_model = contact::make_contact_model(model.mesh, tire, coulomb);
  contact::ContactData coulomb_data(coulomb_model.layout);
  TireSystem<Element, contact::RegularizedCoulomb> coulomb_system(
      model, data, RimSupport::vertical_load(rim_pose_zero(), -load), coulomb_model, coulomb_data, ground);
  const StaticEquilibriumResult coulomb_rest =
      static_equilibrium(coulomb_system, system.system_coordinates(inflated.q), 0.0, static_options);
  REQUIRE(coulomb_rest.solve.converged);
  coulomb_system.accept_step(0.0, coulomb_rest.q, VectorX::Zero(coulomb_rest.q.size()));
  CHECK(coulomb_data.totals.normal_force == Approx(load).epsilon(0.005));
  CHECK((coulomb_rest.q - rest.q).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("bounce test (33.3.13.3): h_{i+1}/h_i = (v_{i+1}/v_i)^2 over five bounces, restitution falls as beta rises",
          "[tire][contact][rig][slow]") {
  const TireDescription tire = io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json");
  std::vector<double> restitution;
  for (const double beta : {0.0005, 0.001, 0.002}) {
    rig::BounceTestOptions options;
    options.beta = beta;
    options.segments = 12;
    options.sections = 24;
    options.duration = 4.0;
    const rig::BounceTestResult result = rig::bounce_test(tire, options);
    INFO("beta " << beta << ": " << result.run.message);
    REQUIRE(result.run.completed);
    REQUIRE(result.velocity_ratios.size() >= 5);
    REQUIRE(result.height_ratios.size() >= 5);
    double mean = 0.0;
    std::ostringstream ratios;
    for (std::size_t i = 0; i < 5; ++i) {
      const double v = result.velocity_ratios[i], h = result.height_ratios[i];
      ratios << " " << v << "/" << h;
      CHECK(std::abs(h - v * v) < 0.03 * v * v);
      mean += v / 5.0;
    }
    WARN("bounce, beta " << beta << " s, " << result.coordinates << " coordinates: first impact "
         << result.impact_velocities[0] << " m/s; v_{i+1}/v_i / h_{i+1}/h_i:" << ratios.str() << "; "
         << result.statistics.steps << " steps, " << result.statistics.factorizations << " factorizations");
    CHECK(result.impact_velocities[0] == Approx(std::sqrt(2 * 9.81 * 0.5)).epsilon(0.01));  // free fall from 0.5 m
    restitution.push_back(mean);
  }
  CHECK(restitution[0] > restitution[1]);
  CHECK(restitution[1] > restitution[2]);
  CHECK(restitution[2] > 0.3);
  CHECK(restitution[0] < 1.0);
}


TEST_CASE("road contact: the same tire on a flat OBJ mesh gives the flat road's equilibrium", "[tire][contact][slow]") {
  PressedTire pressed(12, 24);
  const double road_height = -pressed.overall_radius() + 1e-3;
  const double load = 3000.0;
  const auto press = [&](const road::Ground& ground) {
    contact::ContactData contact_data(pressed.contact_model.layout);
    TireSystem<Element, Law> system(pressed.model, pressed.data, RimSupport::vertical_load(rim_pose_zero(), -load),
                                    pressed.contact_model, contact_data, ground);
    const StaticEquilibriumResult rest =
        static_equilibrium(system, system.system_coordinates(pressed.inflated.q), 0.0, {EquilibriumSolver::kinsol, 1e-8, 1.0, 100});
    REQUIRE(rest.solve.converged);
    system.accept_step(0.0, rest.q, VectorX::Zero(rest.q.size()));
    return std::make_pair(rest.q, contact_data.totals);
  };
  const auto [on_plane, plane_totals] = press(road::fixed_ground(std::make_shared<road::FlatRoad>(road_height)));
  // The OBJ plane is Z = 0 over x in [-1, 19] m: its frame put with the wheel above x = 9 m.
  road::Ground mesh_ground = road::fixed_ground(road::read_road(FETIRE_DATA_DIR "/roads/flat_plane.obj"));
  mesh_ground.origin = Vector3(-9.0, 0.0, road_height);
  const auto [on_mesh, mesh_totals] = press(mesh_ground);
  WARN("flat road vs flat OBJ: sum N " << plane_totals.normal_force << " / " << mesh_totals.normal_force
       << " N, bristles " << plane_totals.bristles_in_contact << " / " << mesh_totals.bristles_in_contact
       << ", max coordinate difference " << (on_plane - on_mesh).cwiseAbs().maxCoeff() << " m");
  CHECK(mesh_totals.bristles_in_contact == plane_totals.bristles_in_contact);
  CHECK(std::abs(mesh_totals.normal_force - plane_totals.normal_force) < 1e-6 * load);
  CHECK((on_plane - on_mesh).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("road contact: rolling on the moving ground, saving, loading and continuing with the bristle anchors "
          "gives the run restarted in place",
          "[tire][contact][slow]") {
  PressedTire pressed(12, 24);
  const double road_height = -pressed.overall_radius() + 1e-3;
  const double load = 3000.0, speed = 5.0;  // N, m/s
  road::Ground ground = road::fixed_ground(std::make_shared<road::FlatRoad>(road_height));
  const RimSupport support = RimSupport::free_rolling(rim_pose_zero(), -load);
  // 1. Put down at rest (fixed ground), then the ground pulled backwards and the wheel spun up.
  TireSystem<Element, Law> system(pressed.model, pressed.data, support, pressed.contact_model, pressed.contact_data,
                                  ground);
  const StaticEquilibriumResult rest =
      static_equilibrium(system, system.system_coordinates(pressed.inflated.q), 0.0, {EquilibriumSolver::kinsol, 1e-8, 1.0, 100});
  REQUIRE(rest.solve.converged);
  system.accept_step(0.0, rest.q, VectorX::Zero(rest.q.size()));
  ground.velocity = Vector3(-speed, 0.0, 0.0);
  VectorX q_dot = VectorX::Zero(rest.q.size());
  const Eigen::Index spin = system.size() - 1;  // pi_y comes after the height
  q_dot[spin] = speed / (pressed.overall_radius() - 0.01);

  integrate::GeneralizedAlphaOptions alpha;
  alpha.rho_infinity = 0.8;
  alpha.step = 2e-4;
  alpha.keep_decomposition_steps = 10;
  using RoadSystem = TireSystem<Element, Law>;
  integrate::Simulation<RoadSystem, integrate::GeneralizedAlpha> uninterrupted(system, alpha, 0.0, rest.q, q_dot);
  const double t_save = 0.01, t_end = 0.02;
  REQUIRE(uninterrupted.run_to(t_save).completed);
  integrate::State saved = uninterrupted.state();
  saved.history[contact::contact_history_name] = contact::contact_history(pressed.contact_data);
  const std::string path = FETIRE_TEST_OUTPUT_DIR "/rolling_state.json";
  integrate::save_state(path, saved, mesh_signature(pressed.model));
  // Restarted where it was saved, as a loaded run restarts (the integrator's own history,
  // e.g. generalized-alpha's algorithmic accelerations, begins anew at a restart).
  uninterrupted.restore(saved);
  REQUIRE(uninterrupted.run_to(t_end).completed);
  const VectorX q_uninterrupted = uninterrupted.q();
  const contact::ContactTotals rolling = pressed.contact_data.totals;

  // 2. A fresh tire data and contact data from the file.
  const auto continued = [&](bool with_history) {
    TireData<Element> data(pressed.model);
    contact::ContactData contact_data(pressed.contact_model.layout);
    const integrate::State loaded =
        integrate::load_state(path, mesh_signature(pressed.model), static_cast<Eigen::Index>(saved.q.size()));
    if (with_history) contact::restore_contact_history(contact_data, loaded.history.at(contact::contact_history_name));
    RoadSystem restarted(pressed.model, data, support, pressed.contact_model, contact_data, ground);
    reset_element_frames(pressed.model, data, restarted.wheel_coordinates(loaded.q));
    integrate::Simulation<RoadSystem, integrate::GeneralizedAlpha> simulation(restarted, alpha, loaded);
    REQUIRE(simulation.run_to(t_end).completed);
    return VectorX(simulation.q());
  };
  const double with_history = (continued(true) - q_uninterrupted).cwiseAbs().maxCoeff();
  const double without_history = (continued(false) - q_uninterrupted).cwiseAbs().maxCoeff();
  WARN("rolling at " << speed << " m/s, 3 kN: N " << rolling.normal_force << " N, Fx " << rolling.force.x()
       << " N, Fy " << rolling.force.y() << " N, " << rolling.bristles_in_contact << " bristles ("
       << rolling.bristles_sliding << " sliding), FrPower " << rolling.friction_power << " W; restart differs by "
       << with_history << " m with the anchors, " << without_history << " m without");
  CHECK(rolling.normal_force == Approx(load).epsilon(0.2));  // rolling, not at rest: within 20 %
  CHECK(rolling.bristles_in_contact > 0);
  CHECK(with_history < 1e-8);  // the elements' frame solves converge to 1e-9 from other starts
  CHECK(without_history > 1e3 * with_history);
}
