// The rig's static tests (33.3.13.4, series tests 1-5 of 33.3.14.1) on a coarse mesh of the
// bundled tire: loads carried, deflection and patch growing with load, Kz equal to the slope
// of the deflection-load curve, the shift and turn responses antisymmetric for the
// symmetric tire; and the sticking factor against the closed form for a uniform square.
// One translation unit (the element code compiles slowly).
#include "fetire/rig/static_tests.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "fetire/io/tire_file.hpp"

using namespace fetire;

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
  rig::RigTireOptions options;
  // 60 sections (34 mm elements, the bundled default): with 24 the flat bottom facet of the
  // 24-gon (86 mm) decides the patch length, which then does not grow with load.
  options.segments = 12;
  options.sections = 60;
  rig::RigTire<> tire(io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json"), options);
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
