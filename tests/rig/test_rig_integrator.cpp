// The rig on another integrator (issue 22, item 6): free rolling integrated by IDA instead
// of generalized-alpha, its settings mapped from the rig's (integrate::options_for). Both
// integrate the same equations to their tolerances: the effective radius agrees within
// 0.1 mm, and IDA's run carries the load. Its own unit: IDA on the rig's system is compiled
// here.
#include "fetire/integrate/ida.hpp"
#include "fetire/rig/free_rolling.hpp"
#include "fetire/rig/rig_tire.hpp"
#include "fetire/rig/static_tests.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "fetire/io/tire_file.hpp"

using namespace fetire;

TEST_CASE("integrator options: IDA takes generalized-alpha's tolerances, weight, kept factorisation and step",
          "[rig][fast]") {
  integrate::GeneralizedAlphaOptions alpha = rig::rolling_integrator();
  alpha.rotational_accuracy_weight = 0.1;
  using RigIda = integrate::Ida<rig::RigSystem<element::CraigBamptonTrapezoid>>;
  const integrate::IdaOptions ida = integrate::options_for<RigIda>(alpha);
  CHECK(ida.relative_tolerance == alpha.relative_tolerance);
  CHECK(ida.absolute_tolerance == alpha.absolute_tolerance);
  CHECK(ida.rotational_accuracy_weight == 0.1);
  CHECK(ida.keep_decomposition_steps == alpha.keep_decomposition_steps);
  CHECK(ida.initial_step == alpha.step);
  CHECK(ida.max_step == alpha.step);  // a fixed generalized-alpha step bounds IDA's
}

TEST_CASE("rig free rolling by IDA: the effective radius of generalized-alpha's within 0.1 mm, the load carried",
          "[rig][slow]") {
  rig::RigTireOptions coarse;
  coarse.segments = 8;
  coarse.sections = 24;
  const TireDescription tire = io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json");
  rig::RigTire<> rig_tire(tire, coarse);
  const double load = 3000.0;
  const rig::LoadedState at = rig::loaded_equilibrium(rig_tire, load);
  rig::FreeRollingOptions options;
  options.duration = 0.1;
  options.averaging_window = 0.04;
  options.integrator = rig::rolling_integrator(tire);
  const rig::FreeRollingResult alpha = rig::free_rolling(rig_tire, at, options);
  const rig::FreeRollingResult ida = rig::free_rolling<integrate::Ida>(rig_tire, at, options);
  REQUIRE(alpha.run.completed);
  REQUIRE(ida.run.completed);
  WARN("free rolling at 3 kN: r_e0 " << alpha.effective_radius << " m (generalized-alpha, " << alpha.statistics.steps
       << " steps, " << alpha.statistics.factorizations << " factorisations), " << ida.effective_radius << " m (IDA, "
       << ida.statistics.steps << " steps, " << ida.statistics.factorizations << " factorisations); N "
       << alpha.normal_force << " / " << ida.normal_force << " N");
  CHECK(std::abs(ida.effective_radius - alpha.effective_radius) < 1e-4);
  CHECK(std::abs(ida.normal_force - load) < 0.01 * load);
}
