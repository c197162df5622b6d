// fetire: the command-line program of the fetire library.
//
//   fetire info <tire.json> [--vtu FILE]   mesh summary, DOF count, masses, ABD matrices of
//                                          every material zone; writes a ParaView file of the mesh
//   fetire shell <problem.json> [--out FILE]
//                                          a shell structure (any mesh of the tire's elements):
//                                          natural frequencies, linear or nonlinear statics;
//                                          the result JSON goes to FILE (a summary to stdout)
//                                          or, without --out, to stdout
//                                          (docs/shell-problem-format.md)
//   fetire bounce <tire.json> [--height M --beta S --time S --n-s NS --n-alpha NA --threads T]
//                 [--out FILE.json] [--no-plots]
//                                          the bounce test (33.3.13.3): impact velocities, apex
//                                          heights and their ratios to FILE.json, the history
//                                          to FILE.csv and a plot to FILE.png
//                                          (tools/fetire_bounce.cpp, docs/file-formats.md)
//   fetire rig <tire.json> [--loads KN,KN,... --speed M/S --sx-max % --alpha-max DEG ... (every
//              series setting, see --help)] [--out DIR] [--no-plots] [--resume]
//                                          the rig's automatic test series (33.3.14): R0, per load
//                                          deflection, patch length, r_e0, k_mz, Kx, Ky, Kz, Kaz,
//                                          Fx (s_x), Fy and Mz (alpha), wear indices, the standing
//                                          turn's Mz,max; DIR/rig.json (rewritten after every load;
//                                          Ctrl-C keeps the finished loads, --resume goes on), CSV
//                                          tables and PNG plots (tools/fetire_rig.cpp,
//                                          docs/file-formats.md, "Rig result")
//   fetire massless <model.json> --load N [--sx S --alpha-deg A --camber-deg 0]
//                                          a massless model file's (TMEasy or tabular) steady-state
//                                          Fx, Fy, Mz at Fz = N, s_x = S (fraction), s_y = tan(A)
//                                          as one line of JSON (tools/fetire_massless.cpp,
//                                          docs/file-formats.md, "Massless model files")
//   fetire fit <rig.json> --rated-load N [--nmz 1|2 --sgx SX --sgy SY --weight-mz W
//              --vertical-damping DZ --max-iterations N] [--out DIR] [--no-plots]
//                                          the massless models of a rig result (33.3.15.2): TMEasy
//                                          fitted by least squares and the tabular model as model
//                                          files, the fit's report and residuals, the curves and
//                                          PNG plots against the rig's points (Figures
//                                          33.126-33.128; tools/fetire_fit.cpp,
//                                          docs/file-formats.md, "Fit output")
//
// Later subcommands (modes, ...) join this one program.

#include <CLI/CLI.hpp>

#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "fetire/core/error.hpp"

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fetire: finite-element tire dynamics"};
  app.require_subcommand(1);

  std::string tire_file, vtu_file;
  auto* info = app.add_subcommand("info", "Summary of a tire: mesh, DOF, masses, ABD of every zone; ParaView file");
  info->add_option("tire", tire_file, "tire file (JSON)")->required()->check(CLI::ExistingFile);
  info->add_option("--vtu", vtu_file, "write the mesh as a ParaView .vtu file");

  std::string problem_file, out_file;
  auto* shell = app.add_subcommand("shell", "A shell structure of the tire's elements: natural frequencies, linear or "
                                            "nonlinear statics (docs/shell-problem-format.md)");
  shell->add_option("problem", problem_file, "shell problem file (JSON)")->required()->check(CLI::ExistingFile);
  shell->add_option("--out", out_file, "write the result JSON here (and a summary to stdout); default: JSON to stdout");

  // The tire file is not checked with CLI::ExistingFile: read_tire_file's FileError names
  // it, and bad input then exits 1 like the library's checks of the height and the time.
  fetire::cli::BounceCommand bounce_command;
  auto* bounce = app.add_subcommand("bounce", "Bounce test (33.3.13.3): the wheel falls on a flat road; impact "
                                              "velocities, apex heights, ratios (JSON, CSV history, PNG plot)");
  bounce->add_option("tire", bounce_command.tire_file, "tire file (JSON)")->required();
  bounce->add_option("--height", bounce_command.drop_height, "bottom of the tread above the road at release, m")
      ->capture_default_str();
  bounce->add_option("--beta", bounce_command.beta, "stiffness-proportional damping factor, s (default: the tire "
                                                    "file's)");
  bounce->add_option("--time", bounce_command.duration, "simulated time, s")->capture_default_str();
  // CLI11 reads "-3" into an unsigned as a huge number: the ranges check the text first.
  bounce->add_option("--n-s", bounce_command.segments, "profile segments n_s (default: the tire file's)")
      ->check(CLI::Range(1, 10000));
  bounce->add_option("--n-alpha", bounce_command.sections, "sections round the wheel n_alpha (default: the tire "
                                                           "file's)")
      ->check(CLI::Range(1, 10000));
  bounce->add_option("--threads", bounce_command.threads, "assembly threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  bounce->add_option("--out", bounce_command.out_file, "result JSON; the history CSV and the PNG take its stem")
      ->capture_default_str();
  bounce->add_flag_callback("--no-plots", [&] { bounce_command.plots = false; },
                            "do not run tools/plot-bounce.py for the PNG");

  // The rig's flags write into rig_command.series (rig::SeriesOptions, the one home of the
  // defaults) in the command line's units and show its defaults.
  fetire::cli::RigCommand rig_command;
  fetire::rig::SeriesOptions& series = rig_command.series;
  auto* rig = app.add_subcommand("rig", "The rig's automatic test series (33.3.14): static tests, free rolling, "
                                        "Fx (s_x), Fy and Mz (alpha), standing turn per load (rig.json, CSV tables, "
                                        "PNG plots in --out DIR)");
  constexpr double degree = std::numbers::pi / 180.0;
  // A flag of a number in the command line's unit: each target becomes value * scale; the
  // default shown is the first target's.
  const auto number_flag = [&](const char* name, std::vector<double*> targets, double scale, const std::string& what) {
    return rig->add_option_function<double>(
                  name, [targets, scale](double value) { for (double* t : targets) *t = value * scale; }, what)
        ->default_str(fetire::cli::number_text(*targets.front() / scale));
  };
  rig->add_option("tire", rig_command.tire_file, "tire file (JSON)")->required();
  std::vector<double> default_loads_kN;
  for (const double load : series.loads) default_loads_kN.push_back(1e-3 * load);
  rig->add_option_function<std::vector<double>>(
         "--loads",
         [&series](const std::vector<double>& kN) {
           series.loads.clear();
           for (const double load : kN) series.loads.push_back(1e3 * load);
         },
         "the list of loads, kN, ascending, comma separated (2,3,4,5)")
      ->delimiter(',')
      ->default_str(fetire::cli::numbers_text(default_loads_kN));
  number_flag("--speed", {&series.speed}, 1.0, "road speed V of the rolling tests, m/s");
  number_flag("--sx-max", {&series.longitudinal.max}, 1.0, "largest longitudinal slip s_x of Fx (s_x), %");
  number_flag("--sx-step", {&series.longitudinal.step}, 1.0, "s_x step, %");
  number_flag("--alpha-max", {&series.lateral.max}, 1.0, "largest slip angle of Fy, Mz (alpha), deg");
  number_flag("--alpha-step", {&series.lateral.step}, 1.0, "slip angle step, deg");
  number_flag("--transition-time", {&series.longitudinal.transition_time, &series.lateral.transition_time}, 1.0,
              "T_t: time from one slip level to the next, s (both programs)");
  number_flag("--hold-time-x", {&series.longitudinal.hold_time}, 1.0, "T_cx: time each s_x level is held, s");
  number_flag("--hold-time-y", {&series.lateral.hold_time}, 1.0, "T_cy: time each slip angle is held, s");
  number_flag("--averaging-time",
              {&series.longitudinal.averaging_window, &series.lateral.averaging_window, &series.free_rolling_window},
              1.0, "T_a: the means are taken over the last T_a of each hold and of free rolling, s");
  number_flag("--free-rolling-time", {&series.free_rolling_time}, 1.0, "free rolling time (r_e0), s");
  number_flag("--settle-time", {&series.settle_time}, 1.0, "rolling at zero slip before each slip program, s");
  rig->add_flag_callback("--no-standing-turn", [&] { series.standing_turn = false; },
                         "skip the standing wheel's turn (Mz,max)");
  number_flag("--turn-angle", {&series.turn.angle}, degree, "standing turn: yaw angle, deg");
  number_flag("--turn-time", {&series.turn.duration}, 1.0, "standing turn: duration of the turn, s");
  number_flag("--turn-hold-time", {&series.turn.hold_time}, 1.0, "standing turn: held at the angle afterwards, s");
  number_flag("--shift", {&series.statics.shift}, 1e-3, "hub shift of the stiffnesses Kx and Ky, mm");
  number_flag("--yaw", {&series.statics.yaw}, degree, "hub turn of the yaw stiffness Kaz, deg");
  number_flag("--load-step", {&series.statics.load_step}, 1.0, "relative load change of Kz");
  number_flag("--step", {&series.integrator.step}, 1.0,
              "generalized-alpha time step of the rolling tests and the turn, s");
  number_flag("--rho-infinity", {&series.integrator.rho_infinity}, 1.0,
              "generalized-alpha spectral radius at infinite step");
  rig->add_option("--keep-steps", series.integrator.keep_decomposition_steps,
                  "a Newton factorisation is kept up to this many steps")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  number_flag("--local-correction", {&series.integrator.local_correction_threshold}, 1.0,
              "generalized-alpha: correct a kept Newton matrix near the road where it changed by more than this "
              "fraction of its diagonal (0: off)");
  rig->add_option_function<double>(
         "--rotational-weight", [&rig_command](double weight) { rig_command.rotational_weight = weight; },
         "accuracy weight of the node angles in the integrator's norms, [0.01, 1] (33.3.4; default: the tire "
         "file's fe_options.rotational_accuracy_weight)")
      ->check(CLI::Range(0.01, 1.0));
  rig->add_option_function<int>(
         "--symmetry-cache", [&rig_command](int size) { rig_command.symmetry_cache = size; },
         "generalized-alpha: Newton matrices kept by the wheel's phase and reused turned by whole sections "
         "(default: " + std::to_string(series.integrator.symmetry_cache_size) + ", or 0 with --local-correction; 0: off)")
      ->check(CLI::Range(0, 64));
  rig->add_option("--n-s", rig_command.segments, "profile segments n_s (default: the tire file's)")
      ->check(CLI::Range(1, 10000));
  rig->add_option("--n-alpha", rig_command.sections, "sections round the wheel n_alpha (default: the tire file's)")
      ->check(CLI::Range(1, 10000));
  rig->add_option("--threads", rig_command.threads, "assembly threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  rig->add_option("--out", rig_command.out_dir, "directory of rig.json, the CSVs and the PNGs (default: "
                                                "rig-<tire name>)");
  rig->add_flag_callback("--no-plots", [&] { rig_command.plots = false; }, "do not run tools/plot-rig.py for the PNGs");
  rig->add_option("--paraview", rig_command.paraview,
                  "ParaView time series of one test, LOAD_kN:TEST with TEST free-rolling, lateral, longitudinal or "
                  "turn (e.g. 3:lateral): the deformed tire (rim frame) and the bristles with their pressures, in "
                  "DIR/paraview/");
  rig->add_option("--paraview-every", rig_command.paraview_every, "ParaView: every this many accepted steps")
      ->capture_default_str();
  rig->add_flag("--resume", rig_command.resume, "go on from DIR/rig.json of an interrupted run with the same tire "
                                                "and settings");
  rig->add_flag("--hub-coupling", rig_command.hub_coupling,
                "couple the rim to the hub through a 6-DOF bushing (33.3.1.3); R0, the deflection and the "
                "stiffnesses are then measured at the hub (tire and bushing in series). Any --hub-* option turns "
                "it on");
  fetire::rig::HubCoupling& coupling = rig_command.coupling;
  rig->add_option_function<double>(
         "--hub-mass",
         [&rig_command](double mass) {
           rig_command.coupling.hub_mass = mass;
           rig_command.hub_coupling = true;
         },
         "hub coupling: mass of the hub body, kg")
      ->default_str(fetire::cli::number_text(coupling.hub_mass));
  // A bushing vector X,Y,Z along (about) the hub's axes.
  const auto hub_vector = [&](const char* name, fetire::Vector3& target, const char* what) {
    rig->add_option_function<std::vector<double>>(
           name,
           [&rig_command, &target, name](const std::vector<double>& v) {
             rig_command.hub_coupling = true;
             if (v.size() == 3) target = fetire::Vector3(v[0], v[1], v[2]);
             else rig_command.flag_errors.push_back(std::string(name) + ": " + std::to_string(v.size()) +
                                                    " values: expected three values X,Y,Z (comma separated)");
           },
           what)
        ->delimiter(',')
        ->default_str(fetire::cli::numbers_text({target[0], target[1], target[2]}));
  };
  hub_vector("--hub-inertia", coupling.hub_inertia, "hub coupling: principal moments of inertia of the hub, X,Y,Z, "
                                                    "kg m^2");
  hub_vector("--hub-stiffness", coupling.translational_stiffness, "hub coupling: bushing stiffness along the hub's "
                                                                  "axes, X,Y,Z, N/m");
  hub_vector("--hub-damping", coupling.translational_damping, "hub coupling: bushing damping along the hub's axes, "
                                                              "X,Y,Z, N s/m");
  hub_vector("--hub-rotational-stiffness", coupling.rotational_stiffness,
             "hub coupling: bushing stiffness about the hub's axes, X,Y,Z, N m/rad");
  hub_vector("--hub-rotational-damping", coupling.rotational_damping,
             "hub coupling: bushing damping about the hub's axes, X,Y,Z, N m s/rad");

  // The model file is not checked with CLI::ExistingFile and --load is not required() by CLI11:
  // read_massless_model and run_massless name what is wrong, and bad input exits 1.
  fetire::cli::MasslessCommand massless_command;
  auto* massless = app.add_subcommand("massless", "Steady-state Fx, Fy, Mz of a massless model file (TMEasy or "
                                                  "tabular) at one load and slip, as one line of JSON");
  massless->add_option("model", massless_command.model_file, "massless model file (JSON)")->required();
  massless->add_option("--load", massless_command.load, "vertical load Fz, N (required)");
  massless->add_option("--sx", massless_command.sx, "longitudinal slip s_x, a fraction (0.1 is 10 %), > 0 driving")
      ->capture_default_str();
  massless->add_option("--alpha-deg", massless_command.alpha_deg, "slip angle alpha, deg (s_y = tan(alpha))")
      ->capture_default_str();
  massless->add_option("--camber-deg", massless_command.camber_deg, "camber, deg: the models have none, only 0 "
                                                                    "is accepted")
      ->capture_default_str();

  // The rig file is not checked with CLI::ExistingFile and --rated-load is not required() by
  // CLI11: read_rig_curves and run_fit name what is wrong, and bad input exits 1.
  fetire::cli::FitCommand fit_command;
  auto* fit = app.add_subcommand("fit", "The massless models of a rig result (33.3.15.2): TMEasy fitted by least "
                                        "squares and the tabular model as model files, the fit's report, the curves "
                                        "and plots against the rig's points (in --out DIR)");
  fit->add_option("rig", fit_command.rig_file, "rig result file (rig.json of fetire rig)")->required();
  fit->add_option("--rated-load", fit_command.rated_load, "rated load F_N, N, inside the tested loads (required)");
  fit->add_option("--nmz", fit_command.nMz, "TMEasy's trail law: 1 Rill's, 2 the specification's modification")
      ->capture_default_str();
  fit->add_option("--sgx", fit_command.sG_x, "slip normalisation sG_x of the generalized slip (0 with --sgy 0: "
                                             "Rill's automatic factors)")
      ->capture_default_str();
  fit->add_option("--sgy", fit_command.sG_y, "slip normalisation sG_y")->capture_default_str();
  fit->add_option("--weight-mz", fit_command.weight_Mz, "weight of the Mz curves in the fit's objective")
      ->capture_default_str();
  fit->add_option("--vertical-damping", fit_command.vertical_damping, "vertical damping Dz of both model files, "
                                                                      "N s/m (the rig does not measure it)")
      ->capture_default_str();
  fit->add_option("--max-iterations", fit_command.max_iterations, "Ipopt's iteration limit; a fit that reaches "
                                                                  "it is reported (exit status 2), not accepted")
      ->capture_default_str();
  fit->add_option("--out", fit_command.out_dir, "directory of the model files, fit.json, fit_curves.csv and the "
                                                "PNGs (default: fit-<tire name>)");
  fit->add_flag_callback("--no-plots", [&] { fit_command.plots = false; }, "do not run tools/plot-fit.py for the PNGs");

  CLI11_PARSE(app, argc, argv);
  try {
    if (info->parsed()) return fetire::cli::run_info(tire_file, vtu_file);
    if (shell->parsed()) return fetire::cli::run_shell(problem_file, out_file);
    if (bounce->parsed()) return fetire::cli::run_bounce(bounce_command);
    if (rig->parsed()) return fetire::cli::run_rig(rig_command);
    if (massless->parsed()) return fetire::cli::run_massless(massless_command);
    if (fit->parsed()) return fetire::cli::run_fit(fit_command);
  } catch (const fetire::Error& e) {
    std::cerr << "fetire: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
