// fetire example 03: a loaded tire rolling over an obstacle.
//
// What it does: builds the bundled 195/70 R15 (or a tire file given) with its brush contact
// (BrushStribeck: stick/slip bristles with the Stribeck curve), inflates it, puts it down
// at rest under a vertical load on a road read from a file (the 50 mm cosine speed bump of
// data/roads/speed_bump.csv by default), and then pulls the road backwards under the wheel
// at a constant speed, as the test rig's drum does (33.3.1): the rim is free in height
// (the load pushes it down) and free to spin, everything else held. Generalized-alpha
// integrates the wheel through the obstacle. Every 10 ms it prints the road height under
// the wheel centre, the rim's rise, the road's normal and longitudinal force on the tire
// and the bristles in contact.
//
// What it checks (and fails otherwise): the load is carried at rest (normal force within
// 1 % of the load); on the obstacle the normal force rises above the load and the rim
// rises by at least half the obstacle's height.
//
// Build, inside fetire's tree (FETIRE_BUILD_EXAMPLES is ON by default):
//   cmake --preset release && cmake --build build/release --target example-03-tire-over-obstacle
// or out of tree against an installed fetire (see 01-shell-plate.cpp).
//
// Run:
//   build/release/examples/03-tire-over-obstacle                 the tire file's mesh, 5 m/s, 3 kN
//   build/release/examples/03-tire-over-obstacle --quick         n_s 8, n_alpha 36 (what ctest runs)
//   build/release/examples/03-tire-over-obstacle --road data/roads/step_50mm.csv --speed 2
// Sample output (--quick, Release build, 2-core machine; 6.5 s):
//   at rest: normal force 3000.0 N (load 3000.0 N), rim 10.97 mm below its unloaded height
//      t [s]   road x [m]   road z [mm]   rim rise [mm]    Fz [N]    Fx [N]   bristles
//      0.080        0.995          0.00            0.72    4656.4    -276.7        233
//      0.090        1.045          3.89            9.95    4768.9   -2149.1        167
//      0.120        1.195         44.26           52.99    1166.8     139.6         35
//      0.130        1.245         49.95           49.79    2760.2    -419.1         78
//      0.180        1.495          0.05            0.33    5804.8    1915.8        238
//   peak normal force 7010.4 N (2.34 x the load), peak rim rise 53.1 mm (obstacle 50.0 mm)
// The tire meets the bump with the front of its patch before the centre is over it (it
// envelops the obstacle: the force rises and pushes back at 0.08-0.09 s), leaves the crest
// with little load at 5 m/s and lands behind it at twice the load.
// The road is a profile file (docs/file-formats.md, "Road files"): the other bundled
// profiles are a 50 mm step, a 110 mm curb, a 70 mm hole and a 50 mm gap (data/roads/).

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/contact/road_contact.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/integrate/simulation.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/rig/fe_integrator.hpp"
#include "fetire/road/ground.hpp"
#include "fetire/road/profile_road.hpp"
#include "fetire/road/read_road.hpp"
#include "fetire/tire/inflation.hpp"
#include "fetire/tire/static_equilibrium.hpp"
#include "fetire/tire/tire_model.hpp"
#include "fetire/tire/tire_system.hpp"

namespace {

using Element = fetire::element::CraigBamptonTrapezoid;
using Law = fetire::contact::BrushStribeck;
using System = fetire::tire::TireSystem<Element, Law>;

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"fetire example 03: a loaded tire rolling over an obstacle"};
  bool quick = false;
  std::string tire_file = FETIRE_EXAMPLE_DATA_DIR "/tires/195_70R15.json";
  std::string road_file = FETIRE_EXAMPLE_DATA_DIR "/roads/speed_bump.csv";
  double load = 3000.0, speed = 5.0, run_up = 0.4, run_out = 0.4;
  app.add_flag("--quick", quick, "a coarse mesh, n_s 8 and n_alpha 36");
  app.add_option("--tire", tire_file, "tire file (JSON)")->capture_default_str();
  app.add_option("--road", road_file, "road profile file (CSV, docs/file-formats.md \"Road files\")")
      ->capture_default_str();
  app.add_option("--load", load, "vertical load on the rim, N")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--speed", speed, "road speed, m/s")->capture_default_str()->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  using namespace fetire;
  try {
    // Step 1: the tire and its contact model. No gravity: the load is the rim's vertical force.
    TireDescription description = io::read_tire_file(tire_file);
    if (quick) {
      description.mesh.segments = 8;
      description.mesh.sections = 36;
    }
    tire::TireOptions options;
    options.gravity.setZero();
    const tire::TireModel<Element> model = tire::make_tire_model<Element>(description, options);
    tire::TireData<Element> data(model);
    const contact::ContactModel<Law> contact_model =
        contact::make_contact_model(model.mesh, description, contact::brush_stribeck_from(description.contact));
    contact::ContactData contact_data(contact_model.layout);
    std::printf("tire %s: n_s %zu, n_alpha %zu, %zu coordinates, %zu bristles\n", description.name.c_str(),
                description.mesh.segments, description.mesh.sections, model.coordinate_count(),
                contact_model.layout.bristles.size());

    // Step 2: inflated, rim held at the origin.
    const tire::InflationResult inflated = tire::inflated_equilibrium(model, data);

    // Step 3: the road. Its profile starts at x = 0; the wheel starts `run_up` before the
    // obstacle's first rise, the road's zero 1 mm into the unloaded tread.
    const auto surface = std::make_shared<const road::ProfileRoad>(road::read_profile_road(road_file));
    double obstacle_start = 0.0, obstacle_end = 0.0, obstacle_height = 0.0;
    for (const Vector2& point : surface->points())
      if (std::abs(point.y()) > 1e-6) {
        if (obstacle_start == 0.0) obstacle_start = point.x();
        obstacle_end = point.x();
        obstacle_height = std::max(obstacle_height, point.y());
      }
    if (obstacle_start == 0.0) throw ArgumentError("--road " + road_file + ": a flat profile (no obstacle)");
    obstacle_start = std::max(0.0, obstacle_start - 0.01);  // the rise begins between two points
    const double radius = 0.5 * description.tread.overall_diameter;
    road::Ground ground = road::fixed_ground(surface);
    ground.origin = Vector3(run_up - obstacle_start, 0.0, -radius + 1e-3);
    std::printf("road %s: obstacle from x = %.3f to %.3f m, %.1f mm high\n", surface->description().c_str(),
                obstacle_start, obstacle_end, obstacle_height * 1e3);

    // Step 4: put down at rest under the load (the static equilibrium, KINSOL).
    const tire::RimSupport support = tire::RimSupport::free_rolling(Eigen::Matrix<double, 6, 1>::Zero(), -load);
    System system(model, data, support, contact_model, contact_data, ground);
    const tire::StaticEquilibriumResult rest = tire::static_equilibrium(
        system, system.system_coordinates(inflated.q), 0.0, {tire::EquilibriumSolver::kinsol, 1e-8, 1.0, 100});
    if (!rest.solve.converged) throw NumericalError("the static equilibrium under the load did not converge");
    system.accept_step(0.0, rest.q, VectorX::Zero(rest.q.size()));
    const double rest_force = contact_data.totals.normal_force;
    const double rest_height = system.wheel_coordinates(rest.q)[model.rim_first() + 2];
    std::printf("at rest: normal force %.1f N (load %.1f N), rim %.2f mm below its unloaded height\n", rest_force, load,
                -rest_height * 1e3);

    // Step 5: the road pulled backwards, the wheel spun up to its rolling speed.
    ground.velocity = Vector3(-speed, 0.0, 0.0);
    VectorX q_dot = VectorX::Zero(rest.q.size());
    q_dot[system.size() - 1] = speed / (radius + rest_height);  // pi_y, the last selected coordinate
    integrate::GeneralizedAlphaOptions alpha;
    alpha.rho_infinity = 0.8;
    alpha.step = 2e-4;
    alpha.keep_decomposition_steps = 10;
    alpha = rig::with_fe_options(alpha, description.fe_options);
    integrate::Simulation<System, integrate::GeneralizedAlpha> simulation(system, alpha, 0.0, rest.q, q_dot);

    double next_print = 0.0, peak_force = 0.0, peak_rise = 0.0;
    std::printf("   t [s]   road x [m]   road z [mm]   rim rise [mm]    Fz [N]    Fx [N]   bristles\n");
    simulation.add_observer([&](double t, const VectorX& q, const VectorX&) {
      const double rise = system.wheel_coordinates(q)[model.rim_first() + 2] - rest_height;
      const contact::ContactTotals& totals = contact_data.totals;
      peak_force = std::max(peak_force, totals.normal_force);
      peak_rise = std::max(peak_rise, rise);
      if (t + 1e-9 < next_print) return;
      next_print += 0.01;
      const double road_x = -ground.origin.x() + speed * t;  // the road point under the wheel centre
      std::printf("%8.3f %12.3f %13.2f %15.2f %9.1f %9.1f %10zu\n", t, road_x,
                  surface->height(road_x) * 1e3, rise * 1e3, totals.normal_force, totals.force.x(),
                  totals.bristles_in_contact);
    });
    const double end_time = (run_up + (obstacle_end - obstacle_start) + run_out) / speed;
    const auto start = std::chrono::steady_clock::now();
    const integrate::RunResult run = simulation.run_to(end_time);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const integrate::IntegratorStatistics& statistics = simulation.integrator().statistics();
    std::printf("%.3f s simulated in %.1f s: %ld steps, %ld Newton iterations, %ld factorisations\n", run.time,
                seconds, static_cast<long>(statistics.steps), static_cast<long>(statistics.newton_iterations),
                static_cast<long>(statistics.factorizations));
    if (!run.completed) {
      std::cout << "the integration stopped at t = " << run.time << " s: " << run.message << '\n';
      return 1;
    }

    // Step 6: the checks.
    std::printf("peak normal force %.1f N (%.2f x the load), peak rim rise %.1f mm (obstacle %.1f mm)\n", peak_force,
                peak_force / load, peak_rise * 1e3, obstacle_height * 1e3);
    if (std::abs(rest_force - load) > 0.01 * load) {
      std::cout << "the road does not carry the load at rest\n";
      return 1;
    }
    if (!(peak_force > load) || !(peak_rise > 0.5 * obstacle_height)) {
      std::cout << "the obstacle neither pushed the tire harder nor lifted the rim by half its height\n";
      return 1;
    }
    std::cout << "the obstacle pushed the tire harder than the load and lifted the rim\n";
  } catch (const Error& e) {
    std::cerr << "03-tire-over-obstacle: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
