#pragma once
/// \file
/// Subcommands of the fetire program that live in their own translation units. The
/// command structs are plain settings (with the library's plain option structs,
/// rig/options.hpp), so that fetire.cpp parses options without including (and compiling) the
/// element code a subcommand runs; each run_* function is defined in
/// tools/fetire_<name>.cpp and compiles in parallel.

#include <cstddef>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "fetire/rig/options.hpp"  // plain settings: SeriesOptions, HubCoupling

namespace fetire::cli {

/// A number as --help shows a default (6 significant digits: "0.0005", "6").
inline std::string number_text(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

/// Numbers as a comma-separated list flag takes them ("2,3,4").
inline std::string numbers_text(const std::vector<double>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) out += (i > 0 ? "," : "") + number_text(values[i]);
  return out;
}

/// `fetire info`: prints the tire file's mesh, DOF, masses and the section properties of
/// every material zone; writes the mesh to `vtu_file` as a ParaView file unless it is empty.
/// \return 0  \throws fetire::Error for a bad tire file
int run_info(const std::string& tire_file, const std::string& vtu_file);

/// `fetire shell`: runs a shell problem file (docs/shell-problem-format.md) and writes the
/// result JSON to `out_file` with a summary to stdout, or the JSON to stdout when it is empty.
/// \return 0  \throws fetire::Error for a bad problem file
int run_shell(const std::string& problem_file, const std::string& out_file);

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
/// series' settings are rig::SeriesOptions itself with its defaults (one home): fetire.cpp's
/// flags write into `series` in the command line's units (kN, %, deg, mm) and show its
/// defaults. What only the command has (mesh, threads, output, the overrides of the tire
/// file's settings) sits beside it.
struct RigCommand {
  std::string tire_file;
  rig::SeriesOptions series;          ///< SI, rig::SeriesOptions' defaults
  /// --rotational-weight: the accuracy weight for rotational DOFs; none: the tire file's
  /// fe_options (rig/fe_integrator.hpp).
  std::optional<double> rotational_weight;
  /// --symmetry-cache: Newton matrices kept by the wheel's phase; none: SeriesOptions', or 0
  /// with --local-correction (the two ways of reusing a Newton matrix exclude each other).
  std::optional<int> symmetry_cache;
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
  /// The bushing between hub and rim (33.3.1.3): off, the rim is the hub; --hub-coupling or
  /// any --hub-* flag turns it on with `coupling`, rig::HubCoupling's defaults.
  bool hub_coupling = false;
  rig::HubCoupling coupling;
  /// Flags whose values could not be taken while parsing (a vector of two numbers where three
  /// are needed): run_rig refuses the first, so that bad input exits 1.
  std::vector<std::string> flag_errors;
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
