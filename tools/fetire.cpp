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

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <string>
#include <type_traits>
#include <variant>

#include "fetire/element/corotational.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/shell_problem.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/io/vtk.hpp"
#include "fetire/material/laminate.hpp"
#include "fetire/material/zone_material.hpp"
#include "fetire/tire/shell_properties.hpp"

#include "commands.hpp"

namespace {

void print_matrix(std::ostream& out, const std::string& name, const std::string& unit, const Eigen::MatrixXd& m) {
  out << "    " << name << " [" << unit << "]\n";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out << "      ";
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << std::setw(13) << std::scientific << std::setprecision(4) << m(i, j);
    out << '\n';
  }
  out << std::defaultfloat;
}

int run_info(const std::string& tire_file, const std::string& vtu_file) {
  using namespace fetire;
  const TireDescription tire = io::read_tire_file(tire_file);
  const mesh::TireMesh mesh = tire_mesh(tire);
  const auto laminates = zone_laminates(tire);
  const auto masses = zone_masses(mesh, laminates);
  std::cout << std::setprecision(6);

  std::cout << "tire: " << tire.name << "\n  file: " << tire_file << "\n"
            << "  inflation pressure: " << tire.inflation_pressure / 1e5 << " bar\n"
            << "  overall diameter: " << tire.tread.overall_diameter * 1e3 << " mm\n\n";

  double shortest = 1e300, longest = 0.0;
  for (std::size_t j = 0; j < mesh.segment_count; ++j) {
    const double length = (mesh.profile.points[j + 1] - mesh.profile.points[j]).norm();
    shortest = std::min(shortest, length);
    longest = std::max(longest, length);
  }
  std::size_t fixed = 0;
  for (std::size_t n = 0; n < mesh.node_count(); ++n) fixed += mesh.is_fixed(n) ? 1 : 0;
  std::cout << "mesh (33.2.4):\n"
            << "  profile segments n_s = " << mesh.segment_count << ", sections n_alpha = " << mesh.section_count << "\n"
            << "  nodes: " << mesh.node_count() << " (" << mesh.node_count() - fixed << " free, " << fixed
            << " bead nodes fixed to the rim)\n"
            << "  elements: " << mesh.element_count() << " flat isosceles trapezoids\n"
            << "  coordinates (DOF): " << mesh.coordinate_count << " = 6 (n_s - 1) n_alpha + 6, rim coordinates "
            << mesh.rim_first_coordinate << ".." << mesh.coordinate_count - 1 << " last\n"
            << "  profile length: " << mesh::polyline_length(mesh.profile.points) * 1e3 << " mm, segments "
            << shortest * 1e3 << " to " << longest * 1e3 << " mm\n"
            << "  shell area: " << mesh_area(mesh) << " m^2 (surface of revolution "
            << mesh::revolved_area(mesh.profile.points) << " m^2)\n\n";

  const double shell = shell_mass(mesh, laminates);
  std::cout << "masses:\n";
  for (std::size_t z = 0; z < tire.zones.size(); ++z)
    std::cout << "  zone " << std::left << std::setw(10) << tire.zones[z].name << std::right << masses[z] << " kg ("
              << laminates[z].mass_per_area << " kg/m^2)\n";
  std::cout << "  tire (shell): " << shell << " kg\n  rim: " << tire.rim.mass << " kg\n"
            << "  wheel: " << shell + tire.rim.mass << " kg\n\n";

  std::cout << "material zones: A, B, D about the reference surface (Voigt xx, yy, xy; x circumferential, "
               "y along the profile)\n";
  for (std::size_t z = 0; z < tire.zones.size(); ++z) {
    const auto& zone = tire.zones[z];
    const auto& l = laminates[z];
    if (const auto* stack = std::get_if<material::LayerStack>(&zone.material)) {
      std::cout << "  zone " << zone.name << ": " << stack->layers.size() << " layers, thickness " << l.thickness * 1e3
                << " mm, reference " << stack->reference_from_inner_face * 1e3 << " mm from the inner face\n";
      for (const auto& layer : stack->layers) std::cout << "    - " << material::layer_name(layer) << ", "
                                                        << material::layer_thickness(layer) * 1e3 << " mm\n";
    } else {
      std::cout << "  zone " << zone.name << ": given section stiffness, thickness " << l.thickness * 1e3 << " mm\n";
    }
    print_matrix(std::cout, "A", "N/m", l.A);
    print_matrix(std::cout, "B", "N", l.B);
    print_matrix(std::cout, "D", "N m", l.D);
    print_matrix(std::cout, "transverse shear", "N/m", l.transverse_shear);
    std::cout << "    mass " << l.mass_per_area << " kg/m^2, first moment " << l.first_mass_moment_per_area
              << " kg/m, rotary inertia " << l.rotary_inertia_per_area << " kg\n";
  }

  if (!vtu_file.empty()) {
    io::write_vtu(vtu_file, mesh);
    std::cout << "\nParaView file of the mesh: " << vtu_file << "\n";
  }
  return 0;
}

int run_shell(const std::string& problem_file, const std::string& out_file) {
  using namespace fetire;
  const io::ShellProblem problem = io::read_shell_problem(problem_file);
  const auto progress = [](const shell::LoadIncrement& s) {
    std::cerr << "fetire shell: load factor " << s.load_factor << ": converged in " << s.iterations
              << " Newton iterations, residual " << s.residual_norm << '\n';
  };
  const nlohmann::json result = problem.element == element::CorotationalTrapezoid::name
                                    ? io::run_shell_problem<element::CorotationalTrapezoid>(problem, progress)
                                    : io::run_shell_problem<element::CraigBamptonTrapezoid>(problem, progress);
  if (out_file.empty()) {
    std::cout << result.dump(2) << '\n';
    return 0;
  }
  io::write_json_file(out_file, result);
  std::cout << std::setprecision(6) << "shell problem: " << problem_file << "\n  element: " << problem.element
            << "\n  nodes: " << result["nodes"].get<std::size_t>() << ", elements: " << result["elements"].get<std::size_t>()
            << ", free coordinates: " << result["free_coordinates"].get<long long>()
            << "\n  analysis: " << io::analysis_name(problem.analysis) << '\n';
  if (result.contains("frequencies_hz")) {
    std::cout << "  natural frequencies [Hz]:";
    for (const auto& f : result["frequencies_hz"]) std::cout << ' ' << f.get<double>();
    std::cout << '\n';
  }
  if (result.contains("displacements")) {
    double largest = 0.0;
    std::size_t node = 0;
    const auto& u = result["displacements"];
    for (std::size_t n = 0; n < u.size(); ++n) {
      const double norm = std::hypot(u[n][0].get<double>(), u[n][1].get<double>(), u[n][2].get<double>());
      if (norm > largest) {
        largest = norm;
        node = n;
      }
    }
    std::cout << "  largest displacement: " << largest << " m at node " << node << '\n';
  }
  if (result.contains("increments")) std::cout << "  load increments: " << result["increments"].size() << '\n';
  std::cout << "  result: " << out_file << '\n';
  return 0;
}

} // namespace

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

  fetire::cli::RigCommand rig_command;
  auto* rig = app.add_subcommand("rig", "The rig's automatic test series (33.3.14): static tests, free rolling, "
                                        "Fx (s_x), Fy and Mz (alpha), standing turn per load (rig.json, CSV tables, "
                                        "PNG plots in --out DIR)");
  rig->add_option("tire", rig_command.tire_file, "tire file (JSON)")->required();
  rig->add_option("--loads", rig_command.loads_kN, "the list of loads, kN, ascending, comma separated (2,3,4,5)")
      ->delimiter(',')
      ->capture_default_str();
  rig->add_option("--speed", rig_command.speed, "road speed V of the rolling tests, m/s")->capture_default_str();
  rig->add_option("--sx-max", rig_command.sx_max, "largest longitudinal slip s_x of Fx (s_x), %")->capture_default_str();
  rig->add_option("--sx-step", rig_command.sx_step, "s_x step, %")->capture_default_str();
  rig->add_option("--alpha-max", rig_command.alpha_max, "largest slip angle of Fy, Mz (alpha), deg")
      ->capture_default_str();
  rig->add_option("--alpha-step", rig_command.alpha_step, "slip angle step, deg")->capture_default_str();
  rig->add_option("--transition-time", rig_command.transition_time, "T_t: time from one slip level to the next, s "
                                                                    "(both programs)")
      ->capture_default_str();
  rig->add_option("--hold-time-x", rig_command.hold_time_x, "T_cx: time each s_x level is held, s")
      ->capture_default_str();
  rig->add_option("--hold-time-y", rig_command.hold_time_y, "T_cy: time each slip angle is held, s")
      ->capture_default_str();
  rig->add_option("--averaging-time", rig_command.averaging_time, "T_a: the means are taken over the last T_a of "
                                                                  "each hold and of free rolling, s")
      ->capture_default_str();
  rig->add_option("--free-rolling-time", rig_command.free_rolling_time, "free rolling time (r_e0), s")
      ->capture_default_str();
  rig->add_option("--settle-time", rig_command.settle_time, "rolling at zero slip before each slip program, s")
      ->capture_default_str();
  rig->add_flag_callback("--no-standing-turn", [&] { rig_command.standing_turn = false; },
                         "skip the standing wheel's turn (Mz,max)");
  rig->add_option("--turn-angle", rig_command.turn_angle, "standing turn: yaw angle, deg")->capture_default_str();
  rig->add_option("--turn-time", rig_command.turn_time, "standing turn: duration of the turn, s")->capture_default_str();
  rig->add_option("--turn-hold-time", rig_command.turn_hold_time, "standing turn: held at the angle afterwards, s")
      ->capture_default_str();
  rig->add_option("--shift", rig_command.shift, "hub shift of the stiffnesses Kx and Ky, mm")->capture_default_str();
  rig->add_option("--yaw", rig_command.yaw, "hub turn of the yaw stiffness Kaz, deg")->capture_default_str();
  rig->add_option("--load-step", rig_command.load_step, "relative load change of Kz")->capture_default_str();
  rig->add_option("--step", rig_command.step, "generalized-alpha time step of the rolling tests and the turn, s")
      ->capture_default_str();
  rig->add_option("--rho-infinity", rig_command.rho_infinity, "generalized-alpha spectral radius at infinite step")
      ->capture_default_str();
  rig->add_option("--keep-steps", rig_command.keep_steps, "a Newton factorisation is kept up to this many steps")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  rig->add_option("--local-correction", rig_command.local_correction,
                  "generalized-alpha: correct a kept Newton matrix near the road where it changed by more than this "
                  "fraction of its diagonal (0: off)")
      ->capture_default_str();
  rig->add_option("--rotational-weight", rig_command.rotational_weight,
                  "accuracy weight of the node angles in the integrator's norms, [0.01, 1] (33.3.4; default: the tire "
                  "file's fe_options.rotational_accuracy_weight)")
      ->check(CLI::Range(0.01, 1.0));
  rig->add_option("--symmetry-cache", rig_command.symmetry_cache,
                  "generalized-alpha: Newton matrices kept by the wheel's phase and reused turned by whole sections "
                  "(default: 8, or 0 with --local-correction; 0: off)")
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
  const auto hub_option = [&](const char* name, auto& value, const char* what) {
    CLI::Option* option = rig->add_option(name, value, what)->capture_default_str()->each(
        [&](const std::string&) { rig_command.hub_coupling = true; });
    if constexpr (!std::is_same_v<std::decay_t<decltype(value)>, double>) option->delimiter(',');
  };
  hub_option("--hub-mass", rig_command.hub_mass, "hub coupling: mass of the hub body, kg");
  hub_option("--hub-inertia", rig_command.hub_inertia, "hub coupling: principal moments of inertia of the hub, X,Y,Z, "
                                                       "kg m^2");
  hub_option("--hub-stiffness", rig_command.hub_stiffness, "hub coupling: bushing stiffness along the hub's axes, "
                                                           "X,Y,Z, N/m");
  hub_option("--hub-damping", rig_command.hub_damping, "hub coupling: bushing damping along the hub's axes, X,Y,Z, "
                                                       "N s/m");
  hub_option("--hub-rotational-stiffness", rig_command.hub_rotational_stiffness,
             "hub coupling: bushing stiffness about the hub's axes, X,Y,Z, N m/rad");
  hub_option("--hub-rotational-damping", rig_command.hub_rotational_damping,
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
    if (info->parsed()) return run_info(tire_file, vtu_file);
    if (shell->parsed()) return run_shell(problem_file, out_file);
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
