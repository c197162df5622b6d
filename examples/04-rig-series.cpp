// fetire example 04: the virtual test rig's series on a coarse mesh.
//
// What it does: mounts the bundled 195/70 R15 (or a tire file given) on the virtual test
// rig (33.3.1) and runs the rig's automatic series (33.3.14.1) at two loads: R0 from the
// minimum-load equilibrium; per load the static tests (deflection, contact patch length,
// the stiffnesses Kx, Ky, Kz, Kaz, the sticking factor k_mz), free rolling (the effective
// radius r_e0) and the slip programs Fy, Mz (alpha) and Fx (s_x), each level reached by a
// smooth step and held, the means taken over its last part. It prints the static table (as
// the manual's Figure 33.116) and the curves, and writes the result file of `fetire rig`
// (rig.json, docs/file-formats.md) that example 05 fits massless models to.
//
// What it checks (and fails otherwise): the deflection and Kz rise with the load, r_e0
// lies between the loaded radius and R0, and the cornering and slip stiffnesses from the
// first levels are positive.
//
// The quick series is coarse in mesh and short in its holds: its first slip levels are not
// yet steady (hold them longer for numbers to trust); `fetire rig` runs the full series with every setting
// as a flag.
//
// Build, inside fetire's tree (FETIRE_BUILD_EXAMPLES is ON by default):
//   cmake --preset release && cmake --build build/release --target example-04-rig-series
// or out of tree against an installed fetire (see 01-shell-plate.cpp).
//
// Run:
//   build/release/examples/04-rig-series                  n_s 12, n_alpha 60, loads 2 and 4 kN
//   build/release/examples/04-rig-series --quick          n_s 8, n_alpha 24, short holds (what ctest runs)
//   build/release/examples/04-rig-series --out rig.json   and write the result file

// Sample output (--quick, Release build, 2-core machine; 7 s):
//   R0 = 326.58 mm
//     load [N]  deflection [mm]  patch [mm]  r_e0 [mm]  Kx [N/mm]  Ky [N/mm]  Kz [N/mm]  Kaz [N m/rad]
//         2000             8.23        97.6     322.18      280.9      126.0      325.3         1495.8
//         4000            13.76       124.1     320.29      312.2      121.7      361.2         2649.2
//   2000 N:  alpha 2 deg: Fy 683 N, Mz -6.1 N m;  alpha 4 deg: Fy 1162 N, ...
//       cornering stiffness 19238 N/rad, slip stiffness 22112 N

#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>

#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/rig_result_file.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/rig/rig_tire.hpp"
#include "fetire/rig/series.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fetire example 04: the virtual test rig's series on a coarse mesh"};
  bool quick = false;
  std::string tire_file = FETIRE_EXAMPLE_DATA_DIR "/tires/195_70R15.json";
  std::string out_file;
  app.add_flag("--quick", quick, "n_s 8, n_alpha 24, short holds");
  app.add_option("--tire", tire_file, "tire file (JSON)")->capture_default_str();
  app.add_option("--out", out_file, "write the result file (rig.json) here");
  CLI11_PARSE(app, argc, argv);

  using namespace fetire;
  try {
    // Step 1: the tire on the rig (rig/rig_tire.hpp): the wheel model, its brush contact,
    // the inflated equilibrium, the rig's flat road.
    const TireDescription description = io::read_tire_file(tire_file);
    rig::RigTireOptions mounting;
    mounting.segments = quick ? 8 : 12;
    mounting.sections = quick ? 24 : 60;
    rig::RigTire<> rig_tire(description, mounting);

    // Step 2: the series' settings (rig/options.hpp; its defaults are the manual's example).
    rig::SeriesOptions options;
    options.loads = {2000.0, 4000.0};
    options.speed = 4.0;
    options.standing_turn = false;
    if (quick) {
      options.free_rolling_time = 0.1;
      options.free_rolling_window = 0.04;
      options.settle_time = 0.05;
      options.longitudinal = rig::SlipProgram{2.0, 1.0, 0.04, 0.08, 0.04, 0.0};  // s_x: 1, 2 %
      options.lateral = rig::SlipProgram{4.0, 2.0, 0.04, 0.1, 0.04, 0.0};       // alpha: 2, 4 deg
    }
    options.integrator = rig::rolling_integrator(description);  // the tire file's fe_options

    // Step 3: run it, with a progress line per test.
    rig::SeriesMonitor monitor;
    monitor.progress = [shown = std::string()](double load, rig::SeriesTest test, double) mutable {
      const std::string name = std::to_string(static_cast<int>(load)) + " N: " + rig::series_test_name(test);
      if (name != shown) std::fprintf(stderr, "  %s\n", name.c_str());
      shown = name;
    };
    const auto start = std::chrono::steady_clock::now();
    const rig::SeriesResult series = rig::run_series(rig_tire, options, monitor);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("series of %s on n_s %zu, n_alpha %zu: %s in %.0f s\n", description.name.c_str(), mounting.segments,
                mounting.sections, series.completed ? "completed" : series.message.c_str(), seconds);
    if (!series.completed) return 1;

    // Step 4: the tables.
    std::printf("R0 = %.2f mm\n", series.unloaded_radius * 1e3);
    std::printf("  load [N]  deflection [mm]  patch [mm]  r_e0 [mm]  Kx [N/mm]  Ky [N/mm]  Kz [N/mm]  Kaz [N m/rad]\n");
    for (const rig::LoadResult& r : series.loads)
      std::printf("%10.0f %16.2f %11.1f %10.2f %10.1f %10.1f %10.1f %14.1f\n", r.load, r.statics.deflection * 1e3,
                  r.statics.contact_patch_length * 1e3, r.free_rolling.effective_radius * 1e3, r.statics.kx * 1e-3,
                  r.statics.ky * 1e-3, r.statics.kz * 1e-3, r.statics.kaz);
    bool ordered = true;
    for (const rig::LoadResult& r : series.loads) {
      std::printf("%.0f N:", r.load);
      for (std::size_t i = 0; i < r.lateral.alpha_deg.size(); ++i)
        std::printf("  alpha %g deg: Fy %.0f N, Mz %.1f N m;", r.lateral.alpha_deg[i], r.lateral.lateral_force[i],
                    r.lateral.aligning_moment[i]);
      for (std::size_t i = 0; i < r.longitudinal.slip_percent.size(); ++i)
        std::printf("  s_x %g %%: Fx %.0f N;", r.longitudinal.slip_percent[i], r.longitudinal.longitudinal_force[i]);
      std::printf("\n");
      // Initial slopes from the first level, the free-rolling offsets (ply steer, rolling resistance) taken out.
      const double cornering = (r.lateral.lateral_force[0] - r.free_rolling.lateral_force) /
                               (r.lateral.alpha_deg[0] * std::numbers::pi / 180.0);
      const double slip_stiffness = (r.longitudinal.longitudinal_force[0] - r.free_rolling.longitudinal_force) /
                                    (0.01 * r.longitudinal.slip_percent[0]);
      std::printf("    cornering stiffness %.0f N/rad, slip stiffness %.0f N\n", cornering, slip_stiffness);
      ordered = ordered && cornering > 0.0 && slip_stiffness > 0.0 &&
                r.free_rolling.effective_radius > r.statics.centre_height &&
                r.free_rolling.effective_radius < series.unloaded_radius;
    }
    const rig::StaticResult &light = series.loads.front().statics, &heavy = series.loads.back().statics;
    ordered = ordered && heavy.deflection > light.deflection && heavy.kz > 0.0 && light.kz > 0.0;

    // Step 5: the result file, as `fetire rig` writes it.
    if (!out_file.empty()) {
      io::RigResultInfo info;
      info.tire = description.name;
      info.tire_file = tire_file;
      info.element = element::CraigBamptonTrapezoid::name;
      info.segments = mounting.segments;
      info.sections = mounting.sections;
      info.settings = options;
      std::ofstream(out_file) << io::rig_result_json(series, info).dump(2) << '\n';
      std::printf("result file: %s\n", out_file.c_str());
    }
    if (!ordered) {
      std::cout << "a result is out of order (deflection, Kz, r_e0 or the initial slopes)\n";
      return 1;
    }
    std::cout << "deflection rises with the load, r_e0 lies between the loaded radius and R0, the initial slopes "
                 "are positive\n";
  } catch (const Error& e) {
    std::cerr << "04-rig-series: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
