// Contact benchmark (issue 6): the bundled 195/70 R15 tire on the road.
//   1. Free rolling on the moving ground at 10 m/s under 3 kN (full mesh), generalized-alpha,
//      1 and 2 threads: wall time per simulated second, steps, Newton iterations, Jacobian
//      evaluations, factorizations, bristles in contact.
//   2. A drop comparable with other open tire codes: the wheel carrying a 200 kg spindle load
//      with gravity on, released 1 mm above a rigid flat road, 0.1 s (free fall, impact,
//      settling), at the default mesh and at a mesh of about 3 000 coordinates.
//
//   cmake --build --preset release --target bench_contact
//   ./build/release/bench/bench_contact [rolling s (0.2)] [drop s (0.1)] [--runs ga1,ga2,...] [--step H] ...
//   (--help lists the options)

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <unsupported/Eigen/SparseExtra>

#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/contact/road_contact.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/integrate/cvode.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/integrate/ida.hpp"
#include "fetire/integrate/simulation.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/road/flat_road.hpp"
#include "fetire/rig/free_rolling.hpp"
#include "fetire/road/ground.hpp"
#include "fetire/tire/inflation.hpp"
#include "fetire/tire/static_equilibrium.hpp"
#include "fetire/tire/tire_system.hpp"

#include "instruction_set.hpp"

using namespace fetire;
using namespace fetire::tire;
using Element = element::CraigBamptonTrapezoid;
using Law = contact::BrushStribeck;
using System = TireSystem<Element, Law>;
using Clock = std::chrono::steady_clock;

namespace {

bool friction_on = true;  // --no-friction: normal contact only (where Newton's trouble comes from)
double local_region_distance = 0.03;  // --local-region: TireSystem::local_region_distance, m

Law road_law(const TireDescription& tire) {
  Law law = contact::brush_stribeck_from(tire.contact);
  law.friction_enabled = friction_on;
  return law;
}

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

Eigen::Matrix<double, 6, 1> zero_pose() { return Eigen::Matrix<double, 6, 1>::Zero(); }

void print_run(const char* what, const System& system, double duration, double wall,
               const integrate::IntegratorStatistics& s, const contact::ContactTotals& totals) {
  std::printf("%-58s %6ld coordinates  %8.1f s per simulated s  %6lld steps  %6lld Newton  %5lld Jacobians  %5lld "
              "factorizations  | N %7.1f N  Fx %7.1f N  %4zu bristles in contact\n",
              what, static_cast<long>(system.size()), wall / duration, s.steps, s.newton_iterations,
              s.jacobian_evaluations, s.factorizations, totals.normal_force, totals.force.x(), totals.bristles_in_contact);
  const double timed = s.residual_seconds + s.jacobian_seconds + s.factorization_seconds + s.solve_seconds +
                       s.local_seconds;
  if (timed > 0.0)  // generalized-alpha's phase timers, per simulated second
    std::printf("  s per simulated s: residuals %.1f (%.2f ms each), Jacobians %.1f, factorisations %.1f, solves %.1f "
                "(%.2f ms each), local correction %.1f, other %.1f\n",
                s.residual_seconds / duration,
                s.residual_evaluations > 0 ? 1e3 * s.residual_seconds / static_cast<double>(s.residual_evaluations) : 0.0,
                s.jacobian_seconds / duration, s.factorization_seconds / duration, s.solve_seconds / duration,
                s.newton_iterations > 0 ? 1e3 * s.solve_seconds / static_cast<double>(s.newton_iterations) : 0.0,
                s.local_seconds / duration, (wall - timed) / duration);
  if (s.symmetric_reuses > 0) std::printf("  symmetry cache: %lld steps with a matrix turned by whole sections\n", s.symmetric_reuses);
  if (s.local_factorizations > 0)
    std::printf("  local correction: %lld blocks, mean size %.0f coordinates\n", s.local_factorizations,
                static_cast<double>(s.local_coordinates) / static_cast<double>(s.local_factorizations));
}

/// What the rolling runs report besides the statistics: means over the second half of the
/// run (after most of the spin-up), to compare step sizes and integrators.
struct RollingMeans {
  double normal_force = 0.0, longitudinal_force = 0.0, spin_rate = 0.0, hub_height = 0.0;
  int samples = 0;
};

template <template <class> class IntegratorT>
void free_rolling(const TireDescription& tire, unsigned threads, double duration,
                  const typename IntegratorT<System>::Options& integrator_options, const char* setting) {
  TireOptions options;
  options.gravity.setZero();
  const auto model = make_tire_model<Element>(tire, options);
  TireData<Element> data(model, threads);
  const InflationResult inflated = inflated_equilibrium(model, data);
  const auto contact_model = contact::make_contact_model(model.mesh, tire, road_law(tire));
  contact::ContactData contact_data(contact_model.layout);
  const double radius = 0.5 * tire.tread.overall_diameter, load = 3000.0, speed = 10.0;
  road::Ground ground = road::fixed_ground(std::make_shared<road::FlatRoad>(-radius + 1e-3));
  System system(model, data, RimSupport::free_rolling(zero_pose(), -load), contact_model, contact_data, ground);
  system.local_region_distance = local_region_distance;
  const StaticEquilibriumResult rest = static_equilibrium(system, system.system_coordinates(inflated.q));
  system.accept_step(0.0, rest.q, VectorX::Zero(rest.q.size()));
  ground.velocity = Vector3(-speed, 0.0, 0.0);  // the rig's Ground pulled backwards: the wheel rolls forward
  VectorX q_dot = VectorX::Zero(rest.q.size());
  const Eigen::Index spin = system.size() - 1, height = system.size() - 2;  // free_rolling: z, then the spin angle
  q_dot[spin] = speed / (radius - 0.01);  // spin near free rolling
  integrate::Simulation<System, IntegratorT> simulation(system, integrator_options, 0.0, rest.q, q_dot);
  RollingMeans means;
  simulation.add_observer([&](double t, const VectorX& q, const VectorX& v) {
    if (t < 0.5 * duration) return;
    means.normal_force += contact_data.totals.normal_force;
    means.longitudinal_force += contact_data.totals.force.x();
    means.spin_rate += v[spin];
    means.hub_height += q[height];
    ++means.samples;
  });
  const auto start = Clock::now();
  const integrate::RunResult run = simulation.run_to(duration);
  const double wall = seconds_since(start);
  if (!run.completed) std::printf("  (stopped at t = %.6f s: %s)\n", run.time, run.message.c_str());
  char what[256];
  std::snprintf(what, sizeof what, "rolling %s %u thr, %s", IntegratorT<System>::name, data.threads, setting);
  print_run(what, system, run.time, wall, simulation.integrator().statistics(), contact_data.totals);
  if (means.samples > 0) {
    const double n = means.samples;
    std::printf("  second half: mean N %.1f N, mean Fx %.2f N, mean spin %.4f rad/s (v / omega = %.2f mm), "
                "mean hub height %.3f mm\n",
                means.normal_force / n, means.longitudinal_force / n, means.spin_rate / n,
                1e3 * speed / (means.spin_rate / n), 1e3 * means.hub_height / n);
  }
}

void drop(TireDescription tire, std::size_t segments, std::size_t sections, double duration,
          const integrate::GeneralizedAlphaOptions& alpha) {
  tire.mesh.segments = segments;
  tire.mesh.sections = sections;
  const auto model = make_tire_model<Element>(tire);  // gravity on
  TireData<Element> data(model);
  const InflationResult hanging = inflated_equilibrium(model, data);
  const auto contact_model = contact::make_contact_model(model.mesh, tire, road_law(tire));
  contact::ContactData contact_data(contact_model.layout);
  const double radius = 0.5 * tire.tread.overall_diameter;
  const road::Ground ground = road::fixed_ground(std::make_shared<road::FlatRoad>(-radius - 1e-3));
  System system(model, data, RimSupport::vertical_load(zero_pose(), -200.0 * 9.81), contact_model, contact_data,
                ground);
  integrate::Simulation<System, integrate::GeneralizedAlpha> simulation(
      system, alpha, 0.0, system.system_coordinates(hanging.q), VectorX::Zero(system.size()));
  const auto start = Clock::now();
  const integrate::RunResult run = simulation.run_to(duration);
  const double wall = seconds_since(start);
  if (!run.completed) std::printf("  (stopped at t = %.6f s: %s)\n", run.time, run.message.c_str());
  char what[64];
  std::snprintf(what, sizeof what, "drop 200 kg, %zu x %zu mesh", segments, sections);
  print_run(what, system, run.time, wall, simulation.integrator().statistics(), contact_data.totals);
  std::printf("  hub %.2f mm below the release after %.3f s\n", -1e3 * simulation.q()[system.size() - 1], run.time);
}

/// Writes the generalized-alpha Newton matrix S = M + (h/2) C + (h^2/4) K of the pressed tire
/// (full mesh, h = 2e-4 s) to a Matrix Market file, for timing sparse LU packages outside.
void dump_newton_matrix(const TireDescription& tire, const char* path) {
  TireOptions options;
  options.gravity.setZero();
  const auto model = make_tire_model<Element>(tire, options);
  TireData<Element> data(model);
  const InflationResult inflated = inflated_equilibrium(model, data);
  const auto contact_model = contact::make_contact_model(model.mesh, tire, road_law(tire));
  contact::ContactData contact_data(contact_model.layout);
  const double radius = 0.5 * tire.tread.overall_diameter;
  const road::Ground ground = road::fixed_ground(std::make_shared<road::FlatRoad>(-radius + 1e-3));
  System system(model, data, RimSupport::free_rolling(zero_pose(), -3000.0), contact_model, contact_data, ground);
  const StaticEquilibriumResult rest = static_equilibrium(system, system.system_coordinates(inflated.q));
  const VectorX zero = VectorX::Zero(rest.q.size());
  system.evaluate(0.0, rest.q, zero, zero, true);
  const double h = 2e-4;
  SparseMatrix newton = system.mass();
  for (Eigen::Index k = 0; k < newton.nonZeros(); ++k)
    newton.valuePtr()[k] += 0.5 * h * system.jacobian_qdot().valuePtr()[k] + 0.25 * h * h * system.jacobian_q().valuePtr()[k];
  Eigen::saveMarket(newton, path);
  std::printf("wrote %s: %ld x %ld, %ld non-zeros\n", path, static_cast<long>(newton.rows()),
              static_cast<long>(newton.cols()), static_cast<long>(newton.nonZeros()));
}

} // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IONBF, 0);  // every line as soon as it is measured
  CLI::App app{"fetire contact benchmark: free rolling at 10 m/s under 3 kN, 200 kg drop"};
  // One revolution of the wheel (2 pi 0.32 m / 10 m/s): the default integrator's Newton matrices
  // by phase are made in its first section and serve the rest. IDA, CVODE and the run with a new
  // matrix at every step take 10 to 100 times as long: ask for them with --runs (and 0.02 s).
  double rolling_time = 0.2, drop_time = 0.1;
  std::vector<std::string> runs{"ga1", "ga2", "drop", "drop-small"};
  std::string dump_path;
  integrate::GeneralizedAlphaOptions alpha = rig::rolling_integrator();  // the rig's, the default
  int sundials_keep = 10;
  app.add_option("rolling_time", rolling_time, "simulated seconds of free rolling")->capture_default_str();
  app.add_option("drop_time", drop_time, "simulated seconds of the drop")->capture_default_str();
  app.add_option("--runs", runs,
                 "which runs: ga1 ga2 (generalized-alpha, 1 / 2 threads), ga-renew (a new Newton matrix every "
                 "step), ida, cvode (slow: give a short rolling time), drop (default mesh), drop-small (16 x 36)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--step", alpha.step, "generalized-alpha step, s")->capture_default_str();
  app.add_option("--keep", alpha.keep_decomposition_steps, "generalized-alpha: keep the factorisation up to N steps")
      ->capture_default_str();
  app.add_option("--refactor-rate", alpha.refactor_convergence_rate,
                 "generalized-alpha: renew a kept factorisation when Newton contracts slower")
      ->capture_default_str();
  app.add_option("--anderson", alpha.anderson_depth,
                 "generalized-alpha: Anderson acceleration depth of the kept-matrix iteration (0: off)")
      ->capture_default_str();
  app.add_option("--local-threshold", alpha.local_correction_threshold,
                 "generalized-alpha: local correction of the kept matrix where the contact changed it by more than "
                 "this fraction of its diagonal (0: off)")
      ->capture_default_str();
  app.add_option("--symmetry-cache", alpha.symmetry_cache_size,
                 "generalized-alpha: keep up to N Newton matrices by the wheel's phase (section angle) and reuse them "
                 "turned by whole sections (0: off)")
      ->capture_default_str();
  app.add_option("--phase-tolerance", alpha.symmetry_phase_tolerance,
                 "symmetry cache: largest phase difference (in sections) from a kept matrix's phase")
      ->capture_default_str();
  app.add_option("--local-region", local_region_distance,
                 "local correction: elements within this distance of the road (plus their bristles' reach), m")
      ->capture_default_str();
  std::size_t segments = 0, sections = 0;
  app.add_option("--n-s", segments, "rolling and drop: profile segments n_s (default: the tire file's)");
  app.add_option("--n-alpha", sections, "rolling and drop: sections n_alpha (default: the tire file's)");
  app.add_option("--rtol", alpha.relative_tolerance, "generalized-alpha relative tolerance")->capture_default_str();
  app.add_option("--atol", alpha.absolute_tolerance, "generalized-alpha absolute tolerance, m")->capture_default_str();
  app.add_option("--rotational-weight", alpha.rotational_accuracy_weight,
                 "accuracy weight of angles (33.3.4) of every run (default: the tire file's)");
  app.add_option("--rho", alpha.rho_infinity, "generalized-alpha spectral radius at infinity")->capture_default_str();
  app.add_option("--sundials-keep", sundials_keep, "IDA / CVODE: keep the factorisation up to N steps")
      ->capture_default_str();
  app.add_flag("--no-friction", [](std::int64_t) { friction_on = false; }, "normal contact only");
  app.add_option("--dump", dump_path, "only write the Newton matrix of the pressed tire (Matrix Market) and stop");
  CLI11_PARSE(app, argc, argv);
  // The local correction and the symmetry cache exclude each other: asking for the first turns
  // the rig's default cache off unless --symmetry-cache was given.
  if (alpha.local_correction_threshold > 0.0 && app.count("--symmetry-cache") == 0) alpha.symmetry_cache_size = 0;

  TireDescription tire = io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json");
  if (segments > 0) tire.mesh.segments = segments;
  if (sections > 0) tire.mesh.sections = sections;
  // The manual's accuracy weight for rotational DOFs is a setting of the FE tire (33.3.4).
  if (app.count("--rotational-weight") == 0) alpha.rotational_accuracy_weight = tire.fe_options.rotational_accuracy_weight;
  if (!dump_path.empty()) {
    dump_newton_matrix(tire, dump_path.c_str());
    return 0;
  }
  std::printf("bundled tire %s, mesh %zu x %zu; compiled for %s\n", tire.name.c_str(), tire.mesh.segments,
              tire.mesh.sections, fetire::bench::instruction_set());
  char setting[128];
  std::snprintf(setting, sizeof setting, "h %.1e keep %d rate %.2f anderson %d local %.2g cache %d angle weight %.2g",
                alpha.step, alpha.keep_decomposition_steps, alpha.refactor_convergence_rate, alpha.anderson_depth,
                alpha.local_correction_threshold, alpha.symmetry_cache_size, alpha.rotational_accuracy_weight);
  integrate::GeneralizedAlphaOptions renew = alpha;
  renew.keep_decomposition_steps = 1;
  integrate::IdaOptions ida;
  ida.relative_tolerance = 1e-4;
  ida.absolute_tolerance = 1e-6;
  ida.keep_decomposition_steps = sundials_keep;
  ida.rotational_accuracy_weight = alpha.rotational_accuracy_weight;
  integrate::CvodeOptions cvode;
  static_cast<integrate::SundialsOptions&>(cvode) = ida;
  char sundials_setting[96];
  std::snprintf(sundials_setting, sizeof sundials_setting, "rtol 1e-4 atol 1e-6 keep %d angle weight %.2g",
                sundials_keep, ida.rotational_accuracy_weight);
  integrate::GeneralizedAlphaOptions drop_alpha;  // adaptive: the impact needs short steps, the fall none
  drop_alpha.rho_infinity = alpha.rho_infinity;
  drop_alpha.adaptive = true;
  drop_alpha.step = 1e-4;
  drop_alpha.max_step = 1e-3;
  drop_alpha.relative_tolerance = 1e-3;
  drop_alpha.absolute_tolerance = 1e-5;
  drop_alpha.keep_decomposition_steps = alpha.keep_decomposition_steps;
  drop_alpha.rotational_accuracy_weight = alpha.rotational_accuracy_weight;
  try {
    for (const std::string& run : runs) {
      if (run == "ga1") free_rolling<integrate::GeneralizedAlpha>(tire, 1, rolling_time, alpha, setting);
      else if (run == "ga2") free_rolling<integrate::GeneralizedAlpha>(tire, 2, rolling_time, alpha, setting);
      else if (run == "ga-renew")
        free_rolling<integrate::GeneralizedAlpha>(tire, 2, rolling_time, renew, "renewed every step");
      else if (run == "ida") free_rolling<integrate::Ida>(tire, 2, rolling_time, ida, sundials_setting);
      else if (run == "cvode") free_rolling<integrate::Cvode>(tire, 2, rolling_time, cvode, sundials_setting);
      else if (run == "drop") drop(tire, tire.mesh.segments, tire.mesh.sections, drop_time, drop_alpha);
      else if (run == "drop-small") drop(tire, 16, 36, drop_time, drop_alpha);  // 3 246 coordinates
      else std::printf("unknown run '%s' (see --help)\n", run.c_str());
    }
  } catch (const std::exception& e) {
    std::printf("failed: %s\n", e.what());
    return 1;
  }
  return 0;
}
