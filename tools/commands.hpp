#pragma once
/// \file
/// Subcommands of the fetire program that live in their own translation units. The
/// command structs are plain settings, free of fetire headers, so that fetire.cpp parses
/// options without including (and compiling) the element code a subcommand runs; each
/// run_* function is defined in tools/fetire_<name>.cpp and compiles in parallel.

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace fetire::cli {

/// `fetire bounce`: the bounce test (fetire/rig/bounce_test.hpp, 33.3.13.3).
struct BounceCommand {
  std::string tire_file;
  double drop_height = 0.5;  ///< bottom of the tread above the road at release, m
  double duration = 5.0;     ///< simulated time, s
  /// Stiffness-proportional damping factor beta, s; NaN keeps the tire file's.
  double beta = std::numeric_limits<double>::quiet_NaN();
  std::size_t segments = 0;  ///< n_s; 0 keeps the tire file's
  std::size_t sections = 0;  ///< n_alpha; 0 keeps the tire file's
  unsigned threads = 0;      ///< 0: all cores
  std::string out_file = "bounce.json";  ///< the CSV and PNG take its stem
  bool plots = true;         ///< run tools/plot-bounce.py for the PNG
};

/// Runs the bounce test, writes the result JSON, the history CSV and (if `plots`) the PNG,
/// and prints a summary to stdout and the progress to stderr.
/// \return 0, or 2 when the integration stopped before the duration (files still written)
/// \throws fetire::Error for bad options or files (main turns it into exit status 1)
int run_bounce(const BounceCommand& command);

/// `fetire rig`: the automatic test series of the rig (fetire/rig/series.hpp, 33.3.14). The
/// defaults are rig::SeriesOptions' (fetire_rig.cpp checks that they agree); the units are
/// the command line's (kN, %, deg, mm), converted to SI by run_rig.
struct RigCommand {
  std::string tire_file;
  std::vector<double> loads_kN{2.0, 3.0, 4.0};  ///< ascending, kN
  double speed = 4.0;                 ///< V of the rolling tests, m/s
  double sx_max = 10.0;               ///< largest s_x, %
  double sx_step = 2.0;               ///< s_x step, %
  double alpha_max = 8.0;             ///< largest slip angle, deg
  double alpha_step = 1.0;            ///< slip angle step, deg
  double transition_time = 0.1;       ///< T_t of both slip programs, s
  double hold_time_x = 0.3;           ///< T_cx, s
  double hold_time_y = 0.3;           ///< T_cy, s
  double averaging_time = 0.1;        ///< T_a of both slip programs and of free rolling, s
  double free_rolling_time = 0.25;    ///< s
  double settle_time = 0.1;           ///< rolling at zero slip before each slip program, s
  bool standing_turn = true;
  double turn_angle = 6.0;            ///< deg
  double turn_time = 0.3;             ///< duration of the turn, s
  double turn_hold_time = 0.05;       ///< held at the angle afterwards, s
  double shift = 1.0;                 ///< hub shift of Kx, Ky, mm
  double yaw = 0.5;                   ///< hub turn of Kaz, deg
  double load_step = 0.05;            ///< relative load change of Kz
  double step = 5e-4;                 ///< generalized-alpha step, s
  double rho_infinity = 0.8;          ///< generalized-alpha spectral radius at infinite step
  int keep_steps = 10;                ///< a factorisation is kept up to this many steps
  double local_correction = 0.0;      ///< generalized-alpha's local correction threshold (0: off)
  double rotational_weight = -1.0;    ///< accuracy weight for rotational DOFs (-1: the tire file's, 33.3.4)
  int symmetry_cache = -1;            ///< Newton matrices kept by the wheel's phase (-1: the rig's default; 0: off)
  std::size_t segments = 0;           ///< n_s; 0 keeps the tire file's
  std::size_t sections = 0;           ///< n_alpha; 0 keeps the tire file's
  unsigned threads = 0;               ///< 0: all cores
  std::string out_dir;                ///< empty: rig-<tire name>
  bool plots = true;                  ///< run tools/plot-rig.py for the PNGs
  bool resume = false;                ///< go on from OUT/rig.json
  /// ParaView time series of one test: "LOAD_kN:TEST", TEST one of free-rolling, lateral,
  /// longitudinal, turn (e.g. "3:lateral"); empty: none.
  std::string paraview;
  int paraview_every = 10;            ///< every this many accepted steps
  /// The bushing between hub and rim (33.3.1.3, rig::HubCoupling, whose defaults these are):
  /// off, the rim is the hub. Vectors along (about) the hub's x, y, z.
  bool hub_coupling = false;
  double hub_mass = 1.0;                                  ///< kg
  std::vector<double> hub_inertia{0.01, 0.01, 0.01};      ///< kg m^2
  std::vector<double> hub_stiffness{1e7, 1e7, 1e7};       ///< N/m
  std::vector<double> hub_damping{1e3, 1e3, 1e3};         ///< N s/m
  std::vector<double> hub_rotational_stiffness{1e6, 1e6, 1e6};  ///< N m/rad
  std::vector<double> hub_rotational_damping{1e2, 1e2, 1e2};    ///< N m s/rad
};

/// Runs the series, rewriting OUT/rig.json after every finished load, then writes the CSVs
/// and (if `plots`) the PNGs and prints the tables to stdout, the progress to stderr.
/// SIGINT and SIGTERM stop it at the next step (the finished loads stay in rig.json).
/// \return 0; 2 when the series stopped early (interrupted or a test failed; rig.json holds
/// the finished loads and --resume goes on)
/// \throws fetire::Error for bad options or files (main turns it into exit status 1)
int run_rig(const RigCommand& command);

/// `fetire massless`: the steady-state forces of a massless model file (TMEasy or tabular,
/// docs/file-formats.md "Massless model files") at one load and slip (33.3.15).
struct MasslessCommand {
  std::string model_file;
  /// Fz, N; NaN when not given: run_massless refuses it naming --load, so that a missing load
  /// exits 1 like every other bad option (CLI11's required() would exit with its own status).
  double load = std::numeric_limits<double>::quiet_NaN();
  double sx = 0.0;          ///< longitudinal slip s_x, fraction (> 0 driving)
  double alpha_deg = 0.0;   ///< slip angle, deg; the model's s_y = tan(alpha)
  double camber_deg = 0.0;  ///< camber, deg; the models have none: only 0 is accepted
};

/// Reads the model file and prints {"Fx_N": .., "Fy_N": .., "Mz_Nm": ..} as one line of JSON
/// to stdout.
/// \return 0
/// \throws fetire::Error for bad options (naming the option) or a bad file (naming the file and
///         the key); main turns it into exit status 1
int run_massless(const MasslessCommand& command);

/// `fetire fit`: the massless models of a rig result (33.3.15.2): TMEasy fitted by least squares
/// (massless/tmeasy_fit.hpp) and the tabular model, written as massless model files with the
/// report of the fit, the curves of both models and their plots (Figures 33.126-33.128).
struct FitCommand {
  std::string rig_file;  ///< a rig result (`rig.json` of `fetire rig`)
  /// F_N, N; NaN when not given: run_fit refuses it naming --rated-load, so that a missing rated
  /// load exits 1 like every other bad option (as --load of `fetire massless`).
  double rated_load = std::numeric_limits<double>::quiet_NaN();
  int nMz = 2;                  ///< trail law: 1 Rill's, 2 the specification's (its default)
  double sG_x = 0.0;            ///< slip normalisation s^_x; sG_x = sG_y = 0: Rill's automatic (T4)
  double sG_y = 0.0;            ///< slip normalisation s^_y
  double weight_Mz = 1.0;       ///< weight of the Mz curves in the fit's objective (F1)
  double vertical_damping = 0.0;  ///< Dz of both files, N s/m: the rig does not measure it
  int max_iterations = 500;     ///< Ipopt's max_iter (TMeasyFitOptions::max_iterations)
  std::string out_dir;          ///< empty: fit-<tire name>
  bool plots = true;            ///< run tools/plot-fit.py for the PNGs
};

/// Fits TMEasy, builds the tabular model, writes OUT/tabular.json, OUT/tmeasy_nmz<N>.json,
/// OUT/fit.json, OUT/fit_curves.csv and (if `plots`) the PNGs, and prints the residual per load
/// and curve and the paths to stdout.
/// \return 0; 2 when Ipopt did not converge (every file still written, the reason on stderr)
/// \throws fetire::Error for bad options (naming the option) or a bad rig file (naming the file
///         and the key), a rated load outside the tested loads (the fit's message); main turns
///         it into exit status 1
int run_fit(const FitCommand& command);

} // namespace fetire::cli
