// fetire example 06: a new contact law plugged into the tire (a researcher's first hour).
//
// What it does: writes a contact law of its own, checks it as the library checks its laws,
// and puts the tire on the road with it. The law: a Hertz-like normal force that stiffens
// with the compression, N = k_n delta_0 (delta / delta_0)^p + d_n delta_dot (p = 3/2 for a
// Hertzian contact, p = 1 gives the brush's linear (33.5)), and Coulomb friction
// regularised in the sliding velocity, F = -mu N v / sqrt(|v|^2 + eps^2), without a stick
// anchor (as contact/regularized_coulomb.hpp). A law is a compile-time policy: a struct with
// `name`, `stateless`, `validate()`, `respond()` (the forces and their derivatives from the
// bristle's compression, its rate, and the tip's deviation and sliding velocity) and
// `deviation_after_step()` (where the stick anchor goes; zero without one), checked by the
// concept contact::ContactLaw (contact/concepts.hpp). Nothing in the tire changes: the
// contact kernel (contact/road_contact.hpp) and the tire system (tire/tire_system.hpp) take
// the law as their template parameter.
//
// What it checks (and fails otherwise):
//  1. every derivative respond() returns agrees with central finite differences of its
//     forces (the Newton matrix of the tire is built from them: a wrong derivative costs
//     convergence, not accuracy);
//  2. the tire, inflated and pressed on a flat road by a load, comes to rest with the road
//     carrying the load (within 1 %), with the new law and with the tire file's brush law;
//     it prints both deflections (the power law is softer than the linear one below
//     delta_0 and stiffer above it).
//
// Build, inside fetire's tree (FETIRE_BUILD_EXAMPLES is ON by default):
//   cmake --preset release && cmake --build build/release --target example-06-new-contact-law
// or out of tree against an installed fetire (see 01-shell-plate.cpp).
//
// Run:
//   build/release/examples/06-new-contact-law                 n_s 12, n_alpha 36, 3 kN
//   build/release/examples/06-new-contact-law --quick         n_s 8, n_alpha 24 (what ctest runs)
//   build/release/examples/06-new-contact-law --exponent 2 --load 4000

// Sample output (--quick, Release build, 2-core machine; 0.5 s):
//   pressed by 3000 N on n_s 8, n_alpha 24:
//     power-law-normal, regularized-coulomb    normal force   3000.0 N, deflection  10.64 mm
//     brush-stribeck                           normal force   3000.0 N, deflection  10.46 mm

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/contact/concepts.hpp"
#include "fetire/contact/road_contact.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/road/flat_road.hpp"
#include "fetire/road/ground.hpp"
#include "fetire/tire/inflation.hpp"
#include "fetire/tire/static_equilibrium.hpp"
#include "fetire/tire/tire_model.hpp"
#include "fetire/tire/tire_system.hpp"

namespace {

using namespace fetire;

// Step 1: the law.
struct PowerLawContact {
  static constexpr const char* name = "power-law-normal, regularized-coulomb";
  static constexpr bool stateless = true;  // no stick anchor
  double exponent = 1.5;                  // p
  double reference_compression = 2e-3;    // delta_0, m: the linear law's stiffness at this compression
  double friction_coefficient = 0.8;      // mu
  double regularization_velocity = 0.01;  // eps, m/s

  void validate() const {
    require_argument(std::isfinite(exponent) && exponent >= 1.0, "power-law exponent p", exponent, ">= 1");
    require_argument(std::isfinite(reference_compression) && reference_compression > 0.0,
                     "reference compression delta_0 [m]", reference_compression, "> 0");
    require_argument(std::isfinite(friction_coefficient) && friction_coefficient >= 0.0, "friction coefficient mu",
                     friction_coefficient, ">= 0");
    require_argument(std::isfinite(regularization_velocity) && regularization_velocity > 0.0,
                     "regularization velocity eps [m/s]", regularization_velocity, "> 0");
  }

  contact::BristleResponse respond(const contact::BristleKinematics& k, const contact::BristleStiffness& s,
                                   contact::FrictionMode) const {
    contact::BristleResponse r;
    r.mode = contact::FrictionMode::sliding;
    if (k.penetration <= 0.0) return r;
    const double ratio = k.penetration / reference_compression;
    const double elastic = s.normal_stiffness * reference_compression * std::pow(ratio, exponent);
    const double elastic_slope = s.normal_stiffness * exponent * std::pow(ratio, exponent - 1.0);
    const double normal = elastic + s.normal_damping * k.penetration_rate;
    if (normal <= 0.0) return r;  // the damper pulls: the bristle lifts off
    r.normal_force = normal;
    r.normal_force_penetration = elastic_slope;
    r.normal_force_rate = s.normal_damping;
    const Vector3& v = k.sliding_velocity;
    const double root = std::sqrt(v.squaredNorm() + regularization_velocity * regularization_velocity);
    const Vector3 shape = v / root;
    r.friction_force = -friction_coefficient * normal * shape;
    r.friction_coefficient = friction_coefficient * shape.norm();
    r.friction_velocity = -friction_coefficient * normal * (Matrix3::Identity() - shape * shape.transpose()) / root;
    r.friction_penetration = -friction_coefficient * elastic_slope * shape;
    r.friction_rate = -friction_coefficient * s.normal_damping * shape;
    return r;
  }

  Vector3 deviation_after_step(const contact::BristleKinematics&, const contact::BristleStiffness&,
                               const contact::BristleResponse&) const {
    return Vector3::Zero();
  }
};
static_assert(contact::ContactLaw<PowerLawContact>);

// Step 2: its derivatives against central differences, at a compressed, sliding bristle.
double worst_derivative_error(const PowerLawContact& law, const contact::BristleStiffness& s) {
  contact::BristleKinematics k;
  k.penetration = 1.3e-3;
  k.penetration_rate = 0.02;
  k.sliding_velocity = Vector3(0.004, -0.007, 0.0);
  const contact::BristleResponse r = law.respond(k, s, contact::FrictionMode::sliding);
  const auto at = [&](auto change) {
    contact::BristleKinematics moved = k;
    change(moved);
    return law.respond(moved, s, contact::FrictionMode::sliding);
  };
  double worst = 0.0;
  const auto compare = [&worst](double analytic, double difference) {
    worst = std::max(worst, std::abs(analytic - difference) / std::max(1e-6, std::abs(difference)));
  };
  // Steps: small against the compression and the velocity (the forces curve in them), large
  // for the compression rate (the forces are linear in it, and a small step drowns the
  // damping's share in round-off).
  const double h_n = 1e-8, h_v = 1e-8, h_rate = 1e-3;
  const contact::BristleResponse np = at([&](auto& m) { m.penetration += h_n; });
  const contact::BristleResponse nm = at([&](auto& m) { m.penetration -= h_n; });
  compare(r.normal_force_penetration, (np.normal_force - nm.normal_force) / (2 * h_n));
  for (int i = 0; i < 2; ++i)
    compare(r.friction_penetration[i], (np.friction_force[i] - nm.friction_force[i]) / (2 * h_n));
  const contact::BristleResponse rp = at([&](auto& m) { m.penetration_rate += h_rate; });
  const contact::BristleResponse rm = at([&](auto& m) { m.penetration_rate -= h_rate; });
  compare(r.normal_force_rate, (rp.normal_force - rm.normal_force) / (2 * h_rate));
  for (int i = 0; i < 2; ++i)
    compare(r.friction_rate[i], (rp.friction_force[i] - rm.friction_force[i]) / (2 * h_rate));
  for (int j = 0; j < 2; ++j) {
    const contact::BristleResponse vp = at([&](auto& m) { m.sliding_velocity[j] += h_v; });
    const contact::BristleResponse vm = at([&](auto& m) { m.sliding_velocity[j] -= h_v; });
    for (int i = 0; i < 2; ++i)
      compare(r.friction_velocity(i, j), (vp.friction_force[i] - vm.friction_force[i]) / (2 * h_v));
  }
  return worst;
}

// Step 3: the inflated tire pressed on a flat road by `load` with contact law L: the static
// equilibrium, rim free in height only. Returns {normal force carried, deflection}.
template <contact::ContactLaw L>
std::pair<double, double> pressed(const TireDescription& description, const L& law, double load) {
  tire::TireOptions options;
  options.gravity.setZero();  // the load is the rim's vertical force
  const tire::TireModel<element::CraigBamptonTrapezoid> model =
      tire::make_tire_model<element::CraigBamptonTrapezoid>(description, options);
  tire::TireData<element::CraigBamptonTrapezoid> data(model);
  const tire::InflationResult inflated = tire::inflated_equilibrium(model, data);
  const contact::ContactModel<L> contact_model = contact::make_contact_model(model.mesh, description, law);
  contact::ContactData contact_data(contact_model.layout);
  const double radius = 0.5 * description.tread.overall_diameter;
  const road::Ground ground = road::fixed_ground(std::make_shared<road::FlatRoad>(-radius + 1e-3));
  const tire::RimSupport support = tire::RimSupport::vertical_load(Eigen::Matrix<double, 6, 1>::Zero(), -load);
  tire::TireSystem<element::CraigBamptonTrapezoid, L> system(model, data, support, contact_model, contact_data, ground);
  const tire::StaticEquilibriumResult rest = tire::static_equilibrium(
      system, system.system_coordinates(inflated.q), 0.0, {tire::EquilibriumSolver::kinsol, 1e-8, 1.0, 100});
  if (!rest.solve.converged) throw NumericalError(std::string(L::name) + ": the static equilibrium did not converge");
  system.accept_step(0.0, rest.q, VectorX::Zero(rest.q.size()));
  const double rim_height = system.wheel_coordinates(rest.q)[model.rim_first() + 2];
  return {contact_data.totals.normal_force, -rim_height};
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"fetire example 06: a new contact law plugged into the tire"};
  bool quick = false;
  std::string tire_file = FETIRE_EXAMPLE_DATA_DIR "/tires/195_70R15.json";
  double load = 3000.0;
  PowerLawContact law;
  app.add_flag("--quick", quick, "n_s 8, n_alpha 24");
  app.add_option("--tire", tire_file, "tire file (JSON)")->capture_default_str();
  app.add_option("--load", load, "vertical load on the rim, N")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--exponent", law.exponent, "the law's exponent p (>= 1)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    law.validate();
    TireDescription description = io::read_tire_file(tire_file);
    description.mesh.segments = quick ? 8 : 12;
    description.mesh.sections = quick ? 24 : 36;
    law.friction_coefficient = description.contact.f0;

    // The derivatives, with the stiffness of a bristle of the tire's tread.
    const contact::ContactModel<PowerLawContact> probe =
        contact::make_contact_model(tire_mesh(description), description, law);
    const double derivative_error = worst_derivative_error(law, probe.layout.bristles.front().stiffness);
    std::printf("law %s: largest relative error of its derivatives against central differences %.2e\n",
                PowerLawContact::name, derivative_error);

    const auto [new_force, new_deflection] = pressed(description, law, load);
    const auto [brush_force, brush_deflection] =
        pressed(description, contact::brush_stribeck_from(description.contact), load);
    std::printf("pressed by %.0f N on n_s %zu, n_alpha %zu:\n", load, description.mesh.segments,
                description.mesh.sections);
    std::printf("  %-40s normal force %8.1f N, deflection %6.2f mm\n", PowerLawContact::name, new_force,
                new_deflection * 1e3);
    std::printf("  %-40s normal force %8.1f N, deflection %6.2f mm\n", contact::BrushStribeck::name, brush_force,
                brush_deflection * 1e3);

    if (derivative_error > 1e-5) {
      std::cout << "a derivative of the law disagrees with its finite difference\n";
      return 1;
    }
    if (std::abs(new_force - load) > 0.01 * load || std::abs(brush_force - load) > 0.01 * load) {
      std::cout << "the road does not carry the load\n";
      return 1;
    }
    std::cout << "the law's derivatives are right, the road carries the load with both laws (deflections differ by "
              << (new_deflection - brush_deflection) * 1e3 << " mm)\n";
  } catch (const Error& e) {
    std::cerr << "06-new-contact-law: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
