// fetire bounce: the bounce test (33.3.13.3) of a tire file; see commands.hpp. Alone in
// this translation unit because it instantiates the whole tire system and its integrator,
// which take minutes to compile: the rest of the program compiles beside it.

#include "commands.hpp"
#include "plot_script.hpp"


#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "fetire/io/tire_file.hpp"
#include "fetire/rig/bounce_test.hpp"
#include "fetire/rig/fe_integrator.hpp"


namespace fetire::cli {
namespace {

using Element = element::CraigBamptonTrapezoid;

/// The result file (docs/file-formats.md, "Bounce result"): the four result lists of the
/// issue first, then what a reader needs to judge them.
nlohmann::ordered_json result_json(const BounceCommand& command, const TireDescription& tire, const rig::BounceTestResult& r,
                           const std::string& csv_file, double wall_time) {
  nlohmann::ordered_json j;
  j["beta_s"] = r.beta;
  j["impact_velocities_m_per_s"] = r.impact_velocities;
  j["apex_heights_m"] = r.apex_heights;
  j["velocity_ratios"] = r.velocity_ratios;
  j["height_ratios"] = r.height_ratios;
  j["tire"] = tire.name;
  j["tire_file"] = command.tire_file;
  j["element"] = Element::name;
  j["n_s"] = command.segments > 0 ? command.segments : tire.mesh.segments;
  j["n_alpha"] = command.sections > 0 ? command.sections : tire.mesh.sections;
  j["coordinates"] = r.coordinates;
  j["drop_height_m"] = command.drop_height;
  j["duration_s"] = command.duration;
  j["completed"] = r.run.completed;
  j["end_time_s"] = r.run.time;
  j["message"] = r.run.message;
  j["steps"] = r.statistics.steps;
  j["failed_steps"] = r.statistics.failed_steps;
  j["factorizations"] = r.statistics.factorizations;
  j["newton_iterations"] = r.statistics.newton_iterations;
  j["wall_time_s"] = wall_time;
  j["history_csv"] = csv_file;
  return j;
}

void write_json(const std::string& file, const nlohmann::ordered_json& document) {
  std::ofstream out(file);
  out << document.dump(2) << '\n';
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file");
}

/// One row per accepted step, the initial state first.
void write_csv(const std::string& file, const rig::BounceTestResult& r) {
  std::ofstream out(file);
  out << "time_s,centre_height_m,centre_velocity_m_per_s,normal_force_N\n";
  out.precision(10);
  for (std::size_t k = 0; k < r.time.size(); ++k)
    out << r.time[k] << ',' << r.centre_height[k] << ',' << r.centre_velocity[k] << ',' << r.normal_force[k] << '\n';
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file");
}


} // namespace

int run_bounce(const BounceCommand& command) {
  const TireDescription tire = io::read_tire_file(command.tire_file);

  rig::BounceTestOptions options;
  options.drop_height = command.drop_height;
  options.duration = command.duration;
  options.beta = command.beta;
  options.segments = command.segments;
  options.sections = command.sections;
  options.threads = command.threads;
  options.integrator = rig::with_fe_options(options.integrator, tire.fe_options);
  // One updating line on stderr, redrawn at most every 0.5 s so that a captured log stays short.
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  Clock::time_point drawn = start - std::chrono::seconds(1);
  double shown = -1.0;
  const auto draw = [&](double fraction) {
    if (fraction == shown) return;
    shown = fraction;
    std::fprintf(stderr, "\rfetire bounce: %5.1f %% of %g s simulated", 100.0 * fraction, command.duration);
    std::fflush(stderr);
  };
  options.progress = [&](double fraction) {
    if (Clock::now() - drawn < std::chrono::milliseconds(500)) return;
    drawn = Clock::now();
    draw(fraction);
  };

  const rig::BounceTestResult result = rig::bounce_test<Element>(tire, options);
  draw(result.run.time / command.duration);
  std::fputc('\n', stderr);
  const double wall_time = std::chrono::duration<double>(Clock::now() - start).count();

  const std::filesystem::path out(command.out_file);
  const std::string csv_file = std::filesystem::path(out).replace_extension(".csv").string();
  const std::string png_file = std::filesystem::path(out).replace_extension(".png").string();
  const nlohmann::ordered_json json = result_json(command, tire, result, csv_file, wall_time);
  write_json(command.out_file, json);
  write_csv(csv_file, result);

  const auto list = [](const std::vector<double>& values) {
    std::ostringstream text;
    text.precision(4);
    for (const double v : values) text << ' ' << v;
    return values.empty() ? std::string(" (none)") : text.str();
  };
  std::cout << "bounce test: " << tire.name << " (" << command.tire_file << ")\n"
            << "  mesh n_s = " << json["n_s"] << ", n_alpha = " << json["n_alpha"] << ": " << result.coordinates
            << " coordinates; beta = " << result.beta << " s\n"
            << "  drop " << command.drop_height << " m, " << result.run.time << " of " << command.duration
            << " s simulated: " << result.statistics.steps << " steps, " << result.statistics.factorizations
            << " factorizations, " << wall_time << " s wall\n"
            << "  impact velocities v_i [m/s]:" << list(result.impact_velocities) << '\n'
            << "  apex heights h_i [m]:" << list(result.apex_heights) << '\n'
            << "  v_{i+1} / v_i:" << list(result.velocity_ratios) << '\n'
            << "  h_{i+1} / h_i:" << list(result.height_ratios) << '\n'
            << "  result: " << command.out_file << ", history: " << csv_file << '\n';

  if (command.plots) {
    std::ostringstream title;
    title << tire.name << ": drop " << command.drop_height << " m, beta " << result.beta << " s";
    std::error_code ignored;
    std::filesystem::remove(png_file, ignored);  // a failed plot must not leave the last run's picture
    if (run_plot_script("fetire bounce", "plot-bounce.py", {csv_file, png_file, title.str()}))
      std::cout << "  plot: " << png_file << '\n';
  }
  if (!result.run.completed) {
    std::cerr << "fetire bounce: the integration stopped at t = " << result.run.time << " s of " << command.duration
              << " s: " << result.run.message << '\n';
    return 2;
  }
  return 0;
}

} // namespace fetire::cli
