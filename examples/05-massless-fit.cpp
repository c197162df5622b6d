// fetire example 05: massless tire models from a rig result.
//
// What it does: reads a result file of the virtual test rig (`rig.json` of `fetire rig` or
// of example 04; the bundled data/rig-results/195_70R15.json by default) and makes the two
// massless models of 33.3.15.2 from it: TMEasy, fitted by least squares with Ipopt over
// every tested load (massless/tmeasy_fit.hpp), and the tabular model, the rig's points
// themselves interpolated in slip and load (massless/tabular.hpp). It prints, at the rated
// load, the rig's points beside both models' steady-state Fx (s_x), Fy and Mz (alpha), and
// the fit's residuals per load.
//
// What it checks (and fails otherwise): the tabular model passes through the rig's points
// (it interpolates them); TMEasy converged and follows the rig's Fx and Fy within 10 % RMS
// of each curve's largest value.
//
// Build, inside fetire's tree (FETIRE_BUILD_EXAMPLES is ON by default):
//   cmake --preset release && cmake --build build/release --target example-05-massless-fit
// or out of tree against an installed fetire (see 01-shell-plate.cpp).
//
// Run:
//   build/release/examples/05-massless-fit                      the bundled rig result, 3 kN rated
//   build/release/examples/05-massless-fit --quick              the same (it takes a second; ctest)
//   build/release/examples/05-massless-fit --rig rig.json --rated-load 2500
// `fetire fit` does the same and writes the model files (docs/file-formats.md, "Fit output").

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "fetire/io/rig_curves.hpp"
#include "fetire/massless/tabular.hpp"
#include "fetire/massless/tmeasy.hpp"
#include "fetire/massless/tmeasy_fit.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fetire example 05: massless tire models from a rig result"};
  bool quick = false;
  std::string rig_file = FETIRE_EXAMPLE_DATA_DIR "/rig-results/195_70R15.json";
  double rated_load = 3000.0;
  app.add_flag("--quick", quick, "the same run (it is quick already); for ctest");
  app.add_option("--rig", rig_file, "rig result file (rig.json)")->capture_default_str();
  app.add_option("--rated-load", rated_load, "rated load F_N of TMEasy, N (inside the tested loads)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  using namespace fetire;
  try {
    // Step 1: the rig's curves (a view of the rig result reader, io/rig_curves.hpp).
    const io::RigCurves rig = io::read_rig_curves(rig_file);
    std::printf("rig result of %s: %zu loads\n", rig.tire.c_str(), rig.loads_N.size());

    // Step 2: TMEasy by least squares, and the tabular model.
    massless::TMeasyFitOptions options;
    options.rated_load = rated_load;
    const massless::TMeasyFitResult fit = massless::fit_tmeasy({rig.curves, rig.contact_patch_length_m}, options);
    const massless::TabularModel tabular = massless::make_tabular_model(rig.curves);
    std::printf("TMEasy fit: %s after %d Ipopt iterations, cost %.4g\n", fit.converged ? "converged" : "not converged",
                fit.iterations, fit.cost);

    // Step 3: the curves at the load nearest to the rated one.
    std::size_t at = 0;
    for (std::size_t k = 0; k < rig.loads_N.size(); ++k)
      if (std::abs(rig.loads_N[k] - rated_load) < std::abs(rig.loads_N[at] - rated_load)) at = k;
    const massless::TabularLoadCurves& c = rig.curves[at];
    double worst_tabular = 0.0;
    std::printf("at %.0f N\n  s_x [%%]   rig Fx [N]   tabular   TMEasy\n", c.load_N);
    for (std::size_t i = 0; i < c.sx_percent.size(); ++i) {
      const double sx = massless::longitudinal_slip(c.sx_percent[i]);
      const double table = massless::tabular_forces(tabular, c.load_N, sx, 0.0).Fx;
      const double model = massless::tmeasy_forces(fit.parameters, c.load_N, sx, 0.0).Fx;
      std::printf("%9.2f %12.1f %9.1f %8.1f\n", c.sx_percent[i], c.Fx_N[i], table, model);
      worst_tabular = std::max(worst_tabular, std::abs(table - c.Fx_N[i]) / std::max(1.0, std::abs(c.Fx_N[i])));
    }
    std::printf("  alpha [deg]   rig Fy [N]   tabular   TMEasy   rig Mz [N m]   tabular   TMEasy\n");
    for (std::size_t i = 0; i < c.alpha_deg.size(); ++i) {
      const double sy = massless::lateral_slip(c.alpha_deg[i]);
      const massless::TabularForces table = massless::tabular_forces(tabular, c.load_N, 0.0, sy);
      const massless::TMeasyForces model = massless::tmeasy_forces(fit.parameters, c.load_N, 0.0, sy);
      std::printf("%13.2f %12.1f %9.1f %8.1f %14.2f %9.2f %8.2f\n", c.alpha_deg[i], c.Fy_N[i], table.Fy, model.Fy,
                  c.Mz_Nm[i], table.Mz, model.Mz);
      worst_tabular = std::max(worst_tabular, std::abs(table.Fy - c.Fy_N[i]) / std::max(1.0, std::abs(c.Fy_N[i])));
    }

    // Step 4: the fit's residuals per load, and the checks.
    double worst_tmeasy = 0.0;
    for (const massless::TMeasyFitLoad& l : fit.loads) {
      std::printf("%.0f N: RMS / largest value: Fx %.3f, Fy %.3f, Mz %.3f\n", l.load_N, l.Fx.relative_rms,
                  l.Fy.relative_rms, l.Mz.relative_rms);
      worst_tmeasy = std::max({worst_tmeasy, l.Fx.relative_rms, l.Fy.relative_rms});
    }
    if (worst_tabular > 1e-6) {
      std::cout << "the tabular model misses a rig point by " << worst_tabular << " (relative)\n";
      return 1;
    }
    if (!fit.converged || worst_tmeasy > 0.1) {
      std::cout << "TMEasy did not converge, or misses Fx or Fy by more than 10 % RMS\n";
      return 1;
    }
    std::cout << "the tabular model passes through the rig's points; TMEasy follows Fx and Fy within "
              << 100.0 * worst_tmeasy << " % RMS\n";
  } catch (const Error& e) {
    std::cerr << "05-massless-fit: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
