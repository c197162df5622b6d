// The rig on another contact law (issue 22, item 6): RigTire<CraigBamptonTrapezoid,
// RegularizedCoulomb>. Both laws share the normal force of (33.5), and the rig's load
// equilibria are frictionless, so the loaded states agree to round-off; rolling, the
// regularised law (no stick anchor, a creep of order eps) still rolls the wheel on an
// effective radius between the loaded radius and R0 and carries the load. Its own unit: the
// rig's system and generalized-alpha on it are compiled here for the second law.
#include "fetire/contact/regularized_coulomb.hpp"
#include "fetire/rig/free_rolling.hpp"
#include "fetire/rig/rig_tire.hpp"
#include "fetire/rig/static_tests.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "fetire/io/tire_file.hpp"

using namespace fetire;

namespace {

rig::RigTireOptions coarse() {
  rig::RigTireOptions options;
  options.segments = 8;
  options.sections = 24;
  return options;
}

} // namespace

TEST_CASE("rig on regularised Coulomb: the frictionless load equilibrium equals the brush law's, free rolling on "
          "an effective radius between the loaded radius and R0 carries the load",
          "[rig][slow]") {
  const TireDescription tire = io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json");
  rig::RigTire<element::CraigBamptonTrapezoid, contact::RegularizedCoulomb> coulomb(tire, coarse());
  rig::RigTire<> brush(tire, coarse());
  CHECK(coulomb.contact_model(true).law.friction_coefficient == tire.contact.f0);
  CHECK(coulomb.contact_model(false).law.friction_coefficient == 0.0);

  const double load = 3000.0;
  const rig::LoadedState at = rig::loaded_equilibrium(coulomb, load);
  const rig::LoadedState at_brush = rig::loaded_equilibrium(brush, load);
  const double difference = (at.q - at_brush.q).cwiseAbs().maxCoeff();
  WARN("loaded at " << load << " N: centre height " << at.centre_height << " m (regularised Coulomb), "
       << at_brush.centre_height << " m (brush); largest coordinate difference " << difference);
  CHECK(difference < 1e-9);

  rig::FreeRollingOptions options;
  options.duration = 0.1;
  options.averaging_window = 0.04;
  options.integrator = rig::rolling_integrator(tire);
  const rig::FreeRollingResult rolling = rig::free_rolling(coulomb, at, options);
  REQUIRE(rolling.run.completed);
  const double unloaded_radius = rig::minimum_load_equilibrium(coulomb).centre_height;
  WARN("regularised Coulomb rolling at " << rolling.speed << " m/s: r_e0 " << rolling.effective_radius
       << " m, rolling centre height " << rolling.centre_height << " m, R0 " << unloaded_radius << " m, N "
       << rolling.normal_force << " N, Fx " << rolling.longitudinal_force << " N");
  CHECK(rolling.effective_radius > rolling.centre_height);
  CHECK(rolling.effective_radius < unloaded_radius);
  CHECK(std::abs(rolling.normal_force - load) < 0.01 * load);
}
