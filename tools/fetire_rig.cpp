// fetire rig: the automatic test series of the rig (33.3.14) on a tire file; see
// commands.hpp. Alone in this translation unit because it instantiates the tire system, the
// contact and the integrator of every rig test, which take minutes to compile.
//
// rig.json is rewritten after every finished load (the series' load_finished hook): an
// interrupted or failed run keeps what it finished, and --resume passes those loads back as
// the series' `finished` loads.

#include "commands.hpp"
#include "output_directory.hpp"
#include "plot_script.hpp"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fetire/io/contact_vtk.hpp"
#include "fetire/io/rig_result_file.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/io/vtk.hpp"
#include "fetire/rig/fe_integrator.hpp"
#include "fetire/rig/series.hpp"


namespace fetire::cli {
namespace {

using Element = element::CraigBamptonTrapezoid;
constexpr double degree = std::numbers::pi / 180.0;

// ---- stop on SIGINT / SIGTERM ---------------------------------------------------------------

std::atomic<bool> stop_signalled{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void on_stop_signal(int) { stop_signalled.store(true); }

/// Installs the handler for SIGINT and SIGTERM while alive. SA_RESETHAND: a second Ctrl-C
/// gets the default action and ends the program at once.
class StopSignals {
public:
  StopSignals() {
    stop_signalled.store(false);
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

private:
  struct sigaction old_int_ {}, old_term_ {};
};

// ---- settings ---------------------------------------------------------------------------------

/// The series' settings of the command, in SI: its SeriesOptions with the tire file's
/// finite-element options (rig/fe_integrator.hpp) and then the command's overrides.
rig::SeriesOptions series_options(const RigCommand& c, const FeOptions& fe) {
  rig::SeriesOptions o = c.series;
  o.integrator = rig::with_fe_options(o.integrator, fe);
  if (c.rotational_weight) o.integrator.rotational_accuracy_weight = *c.rotational_weight;
  // The two ways of reusing a Newton matrix exclude each other: the local correction wins.
  if (c.symmetry_cache) o.integrator.symmetry_cache_size = *c.symmetry_cache;
  else if (o.integrator.local_correction_threshold > 0.0) o.integrator.symmetry_cache_size = 0;
  o.turn.integrator = o.integrator;
  return o;
}

/// The hub coupling of the command (--hub-coupling and --hub-*), or none.
std::optional<rig::HubCoupling> hub_coupling(const RigCommand& c) {
  if (!c.hub_coupling) return std::nullopt;
  const rig::HubCoupling& coupling = c.coupling;
  const auto check = [](const Vector3& v, const char* flag, bool zero_allowed) {
    for (int i = 0; i < 3; ++i)
      require_argument(std::isfinite(v[i]) && (zero_allowed ? v[i] >= 0.0 : v[i] > 0.0), flag, v[i],
                       zero_allowed ? ">= 0" : "> 0");
  };
  require_argument(std::isfinite(coupling.hub_mass) && coupling.hub_mass > 0.0, "--hub-mass [kg]", coupling.hub_mass,
                   "> 0");
  check(coupling.hub_inertia, "--hub-inertia [kg m^2]", false);
  check(coupling.translational_stiffness, "--hub-stiffness [N/m]", false);
  check(coupling.translational_damping, "--hub-damping [N s/m]", true);
  check(coupling.rotational_stiffness, "--hub-rotational-stiffness [N m/rad]", false);
  check(coupling.rotational_damping, "--hub-rotational-damping [N m s/rad]", true);
  return coupling;
}

/// Checks the settings the series checks only when it reaches them (the static tests', the
/// turn's, the integrator's), before minutes of work; in the command line's units and names.
void check_command(const RigCommand& c) {
  if (!c.flag_errors.empty()) throw ArgumentError(c.flag_errors.front());
  const rig::SeriesOptions& s = c.series;
  const rig::SlipProgram &x = s.longitudinal, &y = s.lateral;
  require_argument(!s.loads.empty(), "--loads [kN]", 0, "at least one load");
  for (std::size_t i = 0; i < s.loads.size(); ++i)
    require_argument(std::isfinite(s.loads[i]) && s.loads[i] > 0.0 && (i == 0 || s.loads[i] > s.loads[i - 1]),
                     "--loads [kN], load " + std::to_string(i + 1), 1e-3 * s.loads[i], "ascending loads > 0");
  require_argument(std::isfinite(s.speed) && s.speed > 0.0, "--speed [m/s]", s.speed, "> 0");
  require_argument(std::isfinite(x.max) && x.max > 0.0 && x.max < 100.0, "--sx-max [%]", x.max, "in (0, 100)");
  require_argument(x.step > 0.0 && x.step <= x.max, "--sx-step [%]", x.step, "in (0, --sx-max]");
  require_argument(std::isfinite(y.max) && y.max > 0.0 && y.max < 90.0, "--alpha-max [deg]", y.max, "in (0, 90)");
  require_argument(y.step > 0.0 && y.step <= y.max, "--alpha-step [deg]", y.step, "in (0, --alpha-max]");
  for (const rig::SlipProgram* p : {&x, &y})
    require_argument(p->transition_time > 0.0, "--transition-time [s]", p->transition_time, "> 0");
  require_argument(x.hold_time > 0.0, "--hold-time-x [s]", x.hold_time, "> 0");
  require_argument(y.hold_time > 0.0, "--hold-time-y [s]", y.hold_time, "> 0");
  for (const rig::SlipProgram* p : {&x, &y})
    require_argument(p->averaging_window > 0.0 && p->averaging_window <= std::min(x.hold_time, y.hold_time),
                     "--averaging-time [s]", p->averaging_window, "in (0, min(--hold-time-x, --hold-time-y)]");
  require_argument(s.free_rolling_time > 0.0, "--free-rolling-time [s]", s.free_rolling_time, "> 0");
  require_argument(s.settle_time >= 0.0, "--settle-time [s]", s.settle_time, ">= 0");
  require_argument(c.paraview_every > 0, "--paraview-every", c.paraview_every, "> 0");
  require_argument(s.free_rolling_window > 0.0 && s.free_rolling_window < s.free_rolling_time, "--averaging-time [s]",
                   s.free_rolling_window,
                   "in (0, --free-rolling-time = " + std::to_string(s.free_rolling_time) + " s)");
  require_argument(s.statics.shift > 0.0, "--shift [mm]", 1e3 * s.statics.shift, "> 0");
  require_argument(s.statics.yaw > 0.0, "--yaw [deg]", s.statics.yaw / degree, "> 0");
  require_argument(s.statics.load_step > 0.0 && s.statics.load_step < 0.5, "--load-step", s.statics.load_step,
                   "in (0, 0.5)");
  require_argument(s.turn.angle > 0.0, "--turn-angle [deg]", s.turn.angle / degree, "> 0");
  require_argument(s.turn.duration > 0.0, "--turn-time [s]", s.turn.duration, "> 0");
  require_argument(s.turn.hold_time >= 0.0, "--turn-hold-time [s]", s.turn.hold_time, ">= 0");
  const integrate::GeneralizedAlphaOptions& g = s.integrator;
  require_argument(std::isfinite(g.step) && g.step > 0.0, "--step [s]", g.step, "> 0");
  require_argument(g.rho_infinity >= 0.0 && g.rho_infinity <= 1.0, "--rho-infinity", g.rho_infinity, "in [0, 1]");
  require_argument(g.keep_decomposition_steps >= 0, "--keep-steps", g.keep_decomposition_steps, ">= 0");
  require_argument(std::isfinite(g.local_correction_threshold) && g.local_correction_threshold >= 0.0,
                   "--local-correction", g.local_correction_threshold, ">= 0 (0: off)");
}

/// The first setting in which a resumed file differs from the command, as a sentence; empty
/// when they agree.
std::string first_difference(const io::RigResultInfo& file, const rig::SeriesOptions& now, std::size_t segments,
                             std::size_t sections, const std::optional<rig::HubCoupling>& coupling) {
  const rig::SeriesOptions& was = file.settings;
  std::ostringstream out;
  out.precision(10);
  const auto differ = [&](const char* flag, double a, double b, double scale, const char* unit) {
    if (std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b))) return false;
    out << flag << ": rig.json has " << a * scale << unit << ", this command " << b * scale << unit;
    return true;
  };
  if (was.loads.size() != now.loads.size()) {
    out << "--loads: rig.json has " << was.loads.size() << " loads, this command " << now.loads.size();
    return out.str();
  }
  for (std::size_t i = 0; i < now.loads.size(); ++i)
    if (differ("--loads", was.loads[i], now.loads[i], 1e-3, " kN")) return out.str();
  if (file.hub_coupling.has_value() != coupling.has_value()) {
    out << "--hub-coupling: rig.json was computed " << (file.hub_coupling ? "with" : "without")
        << " a hub coupling, this command " << (coupling ? "has one" : "has none");
    return out.str();
  }
  if (coupling) {
    const rig::HubCoupling& a = *file.hub_coupling;
    const rig::HubCoupling& b = *coupling;
    if (differ("--hub-mass", a.hub_mass, b.hub_mass, 1.0, " kg")) return out.str();
    for (int i = 0; i < 3; ++i)
      if (differ("--hub-inertia", a.hub_inertia[i], b.hub_inertia[i], 1.0, " kg m^2") ||
          differ("--hub-stiffness", a.translational_stiffness[i], b.translational_stiffness[i], 1.0, " N/m") ||
          differ("--hub-damping", a.translational_damping[i], b.translational_damping[i], 1.0, " N s/m") ||
          differ("--hub-rotational-stiffness", a.rotational_stiffness[i], b.rotational_stiffness[i], 1.0, " N m/rad") ||
          differ("--hub-rotational-damping", a.rotational_damping[i], b.rotational_damping[i], 1.0, " N m s/rad"))
        return out.str();
  }
  if (differ("--n-s", static_cast<double>(file.segments), static_cast<double>(segments), 1.0, "") ||
      differ("--n-alpha", static_cast<double>(file.sections), static_cast<double>(sections), 1.0, "") ||
      differ("--speed", was.speed, now.speed, 1.0, " m/s") ||
      differ("--sx-max", was.longitudinal.max, now.longitudinal.max, 1.0, " %") ||
      differ("--sx-step", was.longitudinal.step, now.longitudinal.step, 1.0, " %") ||
      differ("--alpha-max", was.lateral.max, now.lateral.max, 1.0, " deg") ||
      differ("--alpha-step", was.lateral.step, now.lateral.step, 1.0, " deg") ||
      differ("--transition-time (s_x)", was.longitudinal.transition_time, now.longitudinal.transition_time, 1.0, " s") ||
      differ("--transition-time (alpha)", was.lateral.transition_time, now.lateral.transition_time, 1.0, " s") ||
      differ("--hold-time-x", was.longitudinal.hold_time, now.longitudinal.hold_time, 1.0, " s") ||
      differ("--hold-time-y", was.lateral.hold_time, now.lateral.hold_time, 1.0, " s") ||
      differ("--averaging-time (s_x)", was.longitudinal.averaging_window, now.longitudinal.averaging_window, 1.0, " s") ||
      differ("--averaging-time (alpha)", was.lateral.averaging_window, now.lateral.averaging_window, 1.0, " s") ||
      differ("--averaging-time (free rolling)", was.free_rolling_window, now.free_rolling_window, 1.0, " s") ||
      differ("--free-rolling-time", was.free_rolling_time, now.free_rolling_time, 1.0, " s") ||
      differ("--settle-time", was.settle_time, now.settle_time, 1.0, " s") ||
      differ("--no-standing-turn", was.standing_turn ? 0.0 : 1.0, now.standing_turn ? 0.0 : 1.0, 1.0, "") ||
      differ("--turn-angle", was.turn.angle, now.turn.angle, 1.0 / degree, " deg") ||
      differ("--turn-time", was.turn.duration, now.turn.duration, 1.0, " s") ||
      differ("--turn-hold-time", was.turn.hold_time, now.turn.hold_time, 1.0, " s") ||
      differ("--shift", was.statics.shift, now.statics.shift, 1e3, " mm") ||
      differ("--yaw", was.statics.yaw, now.statics.yaw, 1.0 / degree, " deg") ||
      differ("--load-step", was.statics.load_step, now.statics.load_step, 1.0, "") ||
      differ("--step", was.integrator.step, now.integrator.step, 1.0, " s") ||
      differ("--rho-infinity", was.integrator.rho_infinity, now.integrator.rho_infinity, 1.0, "") ||
      differ("--keep-steps", was.integrator.keep_decomposition_steps, now.integrator.keep_decomposition_steps, 1.0, "") ||
      differ("--local-correction", was.integrator.local_correction_threshold,
             now.integrator.local_correction_threshold, 1.0, "") ||
      differ("--symmetry-cache", was.integrator.symmetry_cache_size, now.integrator.symmetry_cache_size, 1.0, "") ||
      differ("--rotational-weight", was.integrator.rotational_accuracy_weight, now.integrator.rotational_accuracy_weight,
             1.0, "") ||
      differ("--step (standing turn)", was.turn.integrator.step, now.turn.integrator.step, 1.0, " s") ||
      differ("--rho-infinity (standing turn)", was.turn.integrator.rho_infinity, now.turn.integrator.rho_infinity, 1.0,
             "") ||
      differ("--keep-steps (standing turn)", was.turn.integrator.keep_decomposition_steps,
             now.turn.integrator.keep_decomposition_steps, 1.0, ""))
    return out.str();
  return "";
}

// ---- output -----------------------------------------------------------------------------------

/// Writes `document` to `file` through a temporary beside it and a rename, so that a reader
/// (or a kill while writing) never sees half a file.
void write_json_atomically(const std::string& file, const nlohmann::ordered_json& document) {
  const std::string temporary = file + ".tmp";
  {
    std::ofstream out(temporary);
    out << document.dump(2) << '\n';
    if (!out) throw FileError(temporary, "(file)", "'" + temporary + "'", "a writable file");
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) throw FileError(file, "(file)", "'" + file + "'", "a writable file (" + error.message() + ")");
}


/// The static table and the curves' peaks.
void print_summary(std::ostream& out, const rig::SeriesResult& series) {
  out << "  R0 = " << std::fixed << std::setprecision(2) << 1e3 * series.unloaded_radius << " mm\n\n";
  out << "  static tests and free rolling (33.3.14.1 tests 1-6):\n";
  out << "    load    defl.   patch    r_e0     k_mz      Kx        Ky        Kz        Kaz      Mz,max   k_mz f0 N\n"
         "    [kN]    [mm]    [mm]     [mm]     [mm]    [kN/m]    [kN/m]    [kN/m]   [Nm/rad]    [Nm]      [Nm]\n";
  for (const rig::LoadResult& r : series.loads) {
    const rig::StaticResult& s = r.statics;
    out << std::setw(8) << std::setprecision(2) << 1e-3 * r.load << std::setw(8) << 1e3 * s.deflection
        << std::setw(8) << std::setprecision(1) << 1e3 * s.contact_patch_length << std::setw(9) << std::setprecision(2)
        << 1e3 * r.free_rolling.effective_radius << std::setw(9) << 1e3 * s.rot_z_sticking_factor << std::setw(10)
        << std::setprecision(1) << 1e-3 * s.kx << std::setw(10) << 1e-3 * s.ky << std::setw(10) << 1e-3 * s.kz
        << std::setw(11) << std::setprecision(0) << s.kaz << std::setw(10) << std::setprecision(1);
    if (r.turned) out << r.turn.max_yaw_moment;
    else out << "-";
    out << std::setw(10) << r.max_yaw_moment_estimate << '\n';
  }
  out << "\n  curve peaks (33.3.14.1 tests 7-8; the largest |value| and where):\n"
         "    load    Fx max  at s_x   Fy max  at alpha  Mz max  at alpha\n"
         "    [kN]     [N]     [%]      [N]    [deg]    [Nm]    [deg]\n";
  const auto peak = [](const std::vector<double>& values) {
    std::size_t at = 0;
    for (std::size_t k = 1; k < values.size(); ++k)
      if (std::abs(values[k]) > std::abs(values[at])) at = k;
    return at;
  };
  for (const rig::LoadResult& r : series.loads) {
    out << std::setw(8) << std::setprecision(2) << 1e-3 * r.load;
    const auto column = [&](const std::vector<double>& y, const std::vector<double>& x) {
      if (y.empty()) {
        out << std::setw(9) << "-" << std::setw(8) << "-";
        return;
      }
      const std::size_t k = peak(y);
      out << std::setw(9) << std::setprecision(0) << y[k] << std::setw(8) << std::setprecision(1) << x[k];
    };
    column(r.longitudinal.longitudinal_force, r.longitudinal.slip_percent);
    column(r.lateral.lateral_force, r.lateral.alpha_deg);
    column(r.lateral.aligning_moment, r.lateral.alpha_deg);
    out << '\n';
  }
  out << std::defaultfloat << std::setprecision(6);
}

std::string kN(double load) {
  std::ostringstream text;
  text << load * 1e-3 << " kN";
  return text.str();
}

} // namespace

/// What --paraview asked for.
struct ParaviewRequest {
  bool requested = false;
  double load = 0.0;  ///< N, one of the series' loads
  rig::SeriesTest test = rig::SeriesTest::free_rolling;
  std::string stem;   ///< file names: <stem>_tire_NNNNNN.vtu, <stem>_contact_NNNNNN.vtu and their .pvd
};

/// Parses "LOAD_kN:TEST". \throws ArgumentError naming --paraview
ParaviewRequest parse_paraview(const std::string& text, const std::vector<double>& loads) {
  ParaviewRequest request;
  if (text.empty()) return request;
  const std::size_t colon = text.find(':');
  const std::string expected = "LOAD_kN:TEST with LOAD_kN one of the --loads and TEST free-rolling, lateral, "
                               "longitudinal or turn (e.g. 3:lateral)";
  if (colon == std::string::npos) throw ArgumentError("--paraview '" + text + "': expected " + expected);
  const std::string load_text = text.substr(0, colon), test = text.substr(colon + 1);
  double load_kN = 0.0;
  try {
    std::size_t used = 0;
    load_kN = std::stod(load_text, &used);
    if (used != load_text.size()) throw std::invalid_argument(load_text);
  } catch (const std::exception&) {
    throw ArgumentError("--paraview '" + text + "': the load '" + load_text + "' is not a number; expected " + expected);
  }
  request.load = 1e3 * load_kN;
  bool found = false;
  for (const double load : loads) found = found || std::abs(load - request.load) <= 1e-9 * load;
  if (!found) throw ArgumentError("--paraview '" + text + "': " + load_text + " kN is not one of the --loads");
  for (const double load : loads)
    if (std::abs(load - request.load) <= 1e-9 * load) request.load = load;
  if (test == "free-rolling") request.test = rig::SeriesTest::free_rolling;
  else if (test == "lateral") request.test = rig::SeriesTest::lateral_slip;
  else if (test == "longitudinal") request.test = rig::SeriesTest::longitudinal_slip;
  else if (test == "turn") request.test = rig::SeriesTest::standing_turn;
  else throw ArgumentError("--paraview '" + text + "': unknown test '" + test + "'; expected " + expected);
  request.requested = true;
  request.stem = test + "_" + load_text + "kN";
  return request;
}

int run_rig(const RigCommand& command) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  check_command(command);
  const TireDescription tire = io::read_tire_file(command.tire_file);
  const rig::SeriesOptions options = series_options(command, tire.fe_options);
  const std::optional<rig::HubCoupling> coupling = hub_coupling(command);
  options.validate(0.0);  // all but the loads against the tire's weight, before the model is built
  const ParaviewRequest paraview = parse_paraview(command.paraview, options.loads);

  const std::filesystem::path directory = command.out_dir.empty() ? default_directory("rig", tire.name) : command.out_dir;
  const std::string json_file = (directory / "rig.json").string();
  const std::size_t segments = command.segments > 0 ? command.segments : tire.mesh.segments;
  const std::size_t sections = command.sections > 0 ? command.sections : tire.mesh.sections;

  io::RigResultInfo info;
  info.tire = tire.name;
  info.tire_file = command.tire_file;
  info.element = Element::name;
  info.segments = segments;
  info.sections = sections;
  info.settings = options;
  info.hub_coupling = coupling;
  rig::SeriesResult series;
  double earlier_wall_time = 0.0;
  if (command.resume) {
    std::error_code ignored;
    if (!std::filesystem::exists(json_file, ignored))
      throw ArgumentError("--resume: " + json_file + " does not exist (--resume goes on from the rig.json of an "
                          "earlier, interrupted run in --out)");
    const io::RigResultFile file = io::read_rig_result(json_file);
    if (!file.has_settings)
      throw FileError(json_file, "settings", "(missing)", "the settings of the run to resume (a file of fetire rig)");
    const std::string file_name = std::filesystem::path(file.info.tire_file).filename().string();
    const std::string name_now = std::filesystem::path(command.tire_file).filename().string();
    if (file_name != name_now || file.info.tire != tire.name)
      throw ArgumentError("--resume: " + json_file + " is of tire file '" + file.info.tire_file + "' (" +
                          file.info.tire + "), this command's is '" + command.tire_file + "' (" + tire.name + ")");
    const std::string difference = first_difference(file.info, options, segments, sections, coupling);
    if (!difference.empty())
      throw ArgumentError("--resume: " + json_file + " was computed with other settings: " + difference +
                          " (resume with the same options, or start afresh without --resume)");
    series.loads = file.series.loads;
    series.unloaded_radius = file.series.unloaded_radius;
    earlier_wall_time = file.info.wall_time;
    std::cerr << "fetire rig: resuming from " << json_file << ": " << series.loads.size() << " of "
              << options.loads.size() << " loads done\n";
  }
  std::error_code made;
  std::filesystem::create_directories(directory, made);
  if (made) throw FileError(directory.string(), "(directory)", "'" + directory.string() + "'",
                            "a directory that can be created (" + made.message() + ")");

  std::cerr << "fetire rig: building " << tire.name << " (n_s = " << segments << ", n_alpha = " << sections
            << ") and its inflated equilibrium\n";
  rig::RigTire<Element> rig_tire(tire,
                                 rig::RigTireOptions{command.segments, command.sections, command.threads, false, coupling});
  options.validate(rig_tire.tire_weight());
  info.coordinates = static_cast<long long>(rig_tire.model().coordinate_count());

  // One line on stderr, redrawn at most every 0.5 s so that a captured log stays short.
  std::size_t current = 0;  // index of the load being run
  double shown_fraction = 0.0;
  rig::SeriesTest shown_test = rig::SeriesTest::minimum_load;
  std::size_t drawn_length = 0;
  Clock::time_point drawn = start - std::chrono::seconds(1);
  const auto draw = [&] {
    std::ostringstream line;
    line << "fetire rig: load " << kN(options.loads[current]) << " (" << current + 1 << "/" << options.loads.size()
         << "): " << rig::series_test_name(shown_test) << ' ' << std::fixed << std::setprecision(0)
         << 100.0 * shown_fraction << " %";
    std::string text = line.str();
    const std::size_t length = text.size();
    if (length < drawn_length) text.append(drawn_length - length, ' ');
    drawn_length = length;
    std::fprintf(stderr, "\r%s", text.c_str());
    std::fflush(stderr);
  };
  const rig::SeriesProgress progress = [&](double, rig::SeriesTest test, double fraction) {
    shown_test = test;
    shown_fraction = fraction;
    if (Clock::now() - drawn < std::chrono::milliseconds(500)) return;
    drawn = Clock::now();
    draw();
  };
  const auto end_line = [&] {
    if (drawn_length > 0) std::fputc('\n', stderr);
    drawn_length = 0;
  };

  const auto save = [&] {
    info.wall_time = earlier_wall_time + std::chrono::duration<double>(Clock::now() - start).count();
    write_json_atomically(json_file, io::rig_result_json(series, info));
  };

  // The ParaView series of one test (--paraview LOAD_kN:TEST).
  const std::filesystem::path paraview_dir = directory / "paraview";
  std::vector<io::PvdEntry> tire_frames, contact_frames;
  long long paraview_steps = 0;
  std::size_t paraview_frame = 0;
  if (paraview.requested) {
    std::error_code failed;
    std::filesystem::create_directories(paraview_dir, failed);
    if (failed) throw FileError(paraview_dir.string(), "(directory)", "'" + paraview_dir.string() + "'",
                                "a directory that can be created (" + failed.message() + ")");
  }

  bool interrupted = false;
  current = std::min(series.loads.size(), options.loads.size() - 1);
  Clock::time_point load_start = Clock::now();
  {
    const StopSignals signals;
    rig::SeriesMonitor monitor;
    monitor.progress = [&](double load, rig::SeriesTest test, double fraction) {
      for (std::size_t i = 0; i < options.loads.size(); ++i)
        if (load == options.loads[i]) current = i;
      progress(load, test, fraction);
    };
    monitor.stop_requested = [] { return stop_signalled.load(); };
    monitor.load_finished = [&](const rig::SeriesResult& so_far) {
      series.loads = so_far.loads;
      series.unloaded_radius = so_far.unloaded_radius;
      shown_fraction = 1.0;
      draw();
      end_line();
      const rig::LoadResult& r = series.loads.back();
      std::cerr << "fetire rig: load " << kN(r.load) << " done in " << std::fixed << std::setprecision(1)
                << std::chrono::duration<double>(Clock::now() - load_start).count() << " s: deflection "
                << 1e3 * r.statics.deflection << " mm, r_e0 " << std::setprecision(2)
                << 1e3 * r.free_rolling.effective_radius << " mm\n"
                << std::defaultfloat;
      save();
      load_start = Clock::now();
    };
    if (paraview.requested)
      monitor.on_step = [&](double load, rig::SeriesTest test, double t, const VectorX& wheel_q,
                            const contact::ContactData& contact) {
        if (load != paraview.load || test != paraview.test || paraview_steps++ % command.paraview_every != 0) return;
        char number[32];
        std::snprintf(number, sizeof number, "_%06zu.vtu", paraview_frame);
        const std::string tire_file = paraview.stem + "_tire" + number;
        io::write_vtu((paraview_dir / tire_file).string(), rig_tire.model().mesh,
                      io::node_displacements(rig_tire.model().mesh, wheel_q));
        tire_frames.push_back({t, tire_file});
        io::write_pvd((paraview_dir / (paraview.stem + "_tire.pvd")).string(), tire_frames);
        io::write_contact_series(paraview_dir.string(), paraview.stem + "_contact", paraview_frame,
                                 rig_tire.contact_model().layout, contact, contact_frames,
                                 io::ContactVtuOptions{true});
        ++paraview_frame;
      };
    rig::SeriesResult result = rig::run_series(rig_tire, options, monitor, series.loads, series.unloaded_radius);
    series = std::move(result);
    interrupted = !series.completed && stop_signalled.load();
    if (!series.completed) {
      draw();
      end_line();
    }
  }
  save();  // again: the stop's message, or a resumed file that had every load already
  const std::vector<std::string> csv_files = io::write_rig_csv_files(series, directory.string());

  std::cout << "rig series: " << tire.name << " (" << command.tire_file << ")\n"
            << "  mesh n_s = " << segments << ", n_alpha = " << sections << ": " << info.coordinates
            << " coordinates; " << series.loads.size() << " of " << options.loads.size() << " loads done, "
            << std::fixed << std::setprecision(1) << info.wall_time << " s wall\n"
            << std::defaultfloat;
  print_summary(std::cout, series);
  std::cout << "\n  result: " << json_file << "\n  tables:";
  for (const std::string& f : csv_files) std::cout << ' ' << std::filesystem::path(f).filename().string();
  std::cout << '\n';

  if (command.plots && !interrupted && !series.loads.empty()) {
    if (run_plot_script("fetire rig", "plot-rig.py", {json_file}))
      std::cout << "  plots: " << (directory / "*.png").string() << '\n';
  }
  if (!series.completed) {
    std::ostringstream where;
    where << "load " << kN(options.loads[current]) << " (" << current + 1 << "/" << options.loads.size() << "), "
          << rig::series_test_name(shown_test) << " at " << std::fixed << std::setprecision(0) << 100.0 * shown_fraction
          << " %";
    std::cerr << "fetire rig: " << (interrupted ? "interrupted" : "stopped") << " at " << where.str() << ": "
              << series.message << "\nfetire rig: the finished loads (" << series.loads.size() << " of "
              << options.loads.size() << ") are in " << json_file << "; the same command with --resume goes on from load "
              << kN(options.loads[current]) << '\n';
    return 2;
  }
  return 0;
}

} // namespace fetire::cli
