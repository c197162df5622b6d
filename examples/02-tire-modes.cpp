// fetire example 02: the natural frequencies of a tire, deflated and inflated.
//
// What it does: reads a tire file (the bundled 195/70 R15 by default), builds its finite-
// element model on the rim, and computes the lowest natural frequencies with the rim held
// (33.3.13.2) twice: at zero pressure, where the undeformed tire is the equilibrium, and at
// the tire file's pressure after the inflated equilibrium (KINSOL, in pressure increments).
// For each mode it prints the frequency and the damping ratio; the model's damping is
// stiffness-proportional, D = beta K, so at zero pressure the ratio of mode j is
// beta omega_j / 2 (33.13), which the example checks. Pressure stiffens the membrane: every
// inflated frequency lies above its deflated one, which it checks too (and fails otherwise).
// The specification's table of the deflated tire (Figures 33.73, 33.75) has the same shape:
// a first mode near 21 Hz, then pairs of equal frequencies (modes that differ by a turn).
//
// Build, inside fetire's tree (FETIRE_BUILD_EXAMPLES is ON by default):
//   cmake --preset release && cmake --build build/release --target example-02-tire-modes
// or out of tree against an installed fetire (see 01-shell-plate.cpp).
//
// Run:
//   build/release/examples/02-tire-modes                      the tire file's mesh (24 x 60)
//   build/release/examples/02-tire-modes --quick              n_s 8, n_alpha 24 (what ctest runs)
//   build/release/examples/02-tire-modes --tire my_tire.json --modes 12
//
// Sample output (--quick, Release build, 2-core machine; a coarse mesh, not the manual's):
//   tire 195/70 R15 passenger tire (fetire sample): n_s 8, n_alpha 24, 1014 coordinates
//   inflated to 2.20 bar in 5 KINSOL iterations: crown radius +0.53 mm, section width 158.0 -> 160.4 mm
//    mode   0 bar [Hz]   ratio [%]   2.2 bar [Hz]   ratio [%]
//       1        8.938       2.809         39.753       2.628
//       2       22.523       7.094         50.808      11.915
//       3       22.523       7.094         52.016       5.858
//     ...
//   the damping ratios at 0 bar are beta omega / 2; every frequency rises with the pressure

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <string>

#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/tire/inflation.hpp"
#include "fetire/tire/modes.hpp"
#include "fetire/tire/tire_model.hpp"

namespace {

using Element = fetire::element::CraigBamptonTrapezoid;

// The modes of the tire at `pressure` (Pa; 0: deflated), rim held, no gravity (the manual's
// frequency analysis: the equilibrium at zero pressure is the undeformed tire).
fetire::tire::TireModes modes_at(const fetire::TireDescription& tire, double pressure, int count, bool report) {
  using namespace fetire;
  tire::TireOptions options;
  options.pressure = pressure;
  options.gravity.setZero();
  const tire::TireModel<Element> model = tire::make_tire_model<Element>(tire, options);
  tire::TireData<Element> data(model);
  VectorX q = tire::undeformed_coordinates(model);
  if (pressure > 0.0) {
    // Step 2: the inflated equilibrium, rim held.
    const tire::InflationResult inflated = tire::inflated_equilibrium(model, data);
    q = inflated.q;
    if (report)
      std::printf("inflated to %.2f bar in %d KINSOL iterations: crown radius %+.2f mm, section width %.1f -> %.1f mm\n",
                  pressure / 1e5, inflated.total_iterations, inflated.radius_growth * 1e3,
                  inflated.undeformed_section_width * 1e3, inflated.section_width * 1e3);
  } else if (report) {
    std::printf("tire %s: n_s %zu, n_alpha %zu, %zu coordinates\n", tire.name.c_str(), tire.mesh.segments,
                tire.mesh.sections, model.coordinate_count());
  }
  // Step 3: the lowest modes of the linearised equations, their damped eigenvalues.
  return tire::tire_modes(model, data, q, count);
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"fetire example 02: natural frequencies of a tire, deflated and inflated"};
  bool quick = false;
  std::string tire_file = FETIRE_EXAMPLE_DATA_DIR "/tires/195_70R15.json";
  int count = 10;
  app.add_flag("--quick", quick, "a coarse mesh, n_s 8 and n_alpha 24");
  app.add_option("--tire", tire_file, "tire file (JSON)")->capture_default_str();
  app.add_option("--modes", count, "modes to compute")->capture_default_str()->check(CLI::Range(1, 50));
  CLI11_PARSE(app, argc, argv);

  try {
    // Step 1: the tire file (docs/file-formats.md); a coarse mesh for a quick look.
    fetire::TireDescription tire = fetire::io::read_tire_file(tire_file);
    if (quick) {
      tire.mesh.segments = 8;
      tire.mesh.sections = 24;
    }
    const auto start = std::chrono::steady_clock::now();
    const fetire::tire::TireModes deflated = modes_at(tire, 0.0, count, true);
    const fetire::tire::TireModes inflated = modes_at(tire, tire.inflation_pressure, count, true);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    // Step 4: the table, and the two checks.
    const double beta = tire.damping.beta;
    bool ratios_agree = true, all_rise = true;
    std::printf(" mode   0 bar [Hz]   ratio [%%]   %.1f bar [Hz]   ratio [%%]\n", tire.inflation_pressure / 1e5);
    const std::size_t shown = std::min(deflated.damped.eigenvalues.size(), inflated.damped.eigenvalues.size());
    for (std::size_t j = 0; j < shown && static_cast<int>(j) < count; ++j) {
      const auto& d = deflated.damped.eigenvalues[j];
      const auto& p = inflated.damped.eigenvalues[j];
      std::printf("%5zu %12.3f %11.3f %14.3f %11.3f\n", j + 1, d.frequency_hz, 100.0 * d.damping_ratio,
                  p.frequency_hz, 100.0 * p.damping_ratio);
      const double expected_ratio = beta * 2.0 * std::numbers::pi * d.undamped_frequency_hz / 2.0;
      ratios_agree = ratios_agree && std::abs(d.damping_ratio - expected_ratio) <= 0.01 * expected_ratio;
      all_rise = all_rise && inflated.natural.frequencies_hz[static_cast<Eigen::Index>(j)] >
                                 deflated.natural.frequencies_hz[static_cast<Eigen::Index>(j)];
    }
    std::printf("%.1f s\n", seconds);
    if (!ratios_agree) {
      std::cout << "the damping ratios at 0 bar differ from beta omega / 2 (33.13) by more than 1 %\n";
      return 1;
    }
    if (!all_rise) {
      std::cout << "an inflated frequency lies below its deflated one\n";
      return 1;
    }
    std::cout << "the damping ratios at 0 bar are beta omega / 2; every frequency rises with the pressure\n";
  } catch (const fetire::Error& e) {
    std::cerr << "02-tire-modes: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
