#pragma once
/// \file
/// The rig series' result file `rig.json` (docs/file-formats.md, "Rig result") and its CSV
/// tables: the static table of the manual's Figure 33.116 (deflection, patch length, r_e0,
/// k_mz, Kx, Ky, Kz, Kaz against the load, 33.3.14.1 tests 1-6), the curves Fx (s_x) with
/// w_x and Fy, Mz (alpha) with w_y per load (tests 7-8, wear indices 33.3.14.4), the
/// standing turn's M_z,max beside its estimate k_mz f0 N, and the settings of the series.
///
/// The file holds everything a LoadResult keeps (the histories are not kept by the series),
/// so that read_rig_result rebuilds the finished loads of an interrupted series and
/// run_series goes on from there (resume). The keys of the schema ("tire", "loads_N",
/// "static", "curves") are required; every other key is optional and defaults to 0 or empty,
/// so that a table written by other means (measurements, another program) reads as well;
/// unknown keys are refused (a misspelt optional key would otherwise read as 0).
/// Units are SI as the keys name them (mm for deflection and patch length, % for s_x,
/// degrees for angles).

#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fetire/core/error.hpp"
#include "fetire/io/json_reader.hpp"
#include "fetire/rig/options.hpp"
#include "fetire/rig/results.hpp"

namespace fetire::io {

/// What the result file says about the run besides the series' results.
struct RigResultInfo {
  std::string tire;           ///< the tire file's `name`
  std::string tire_file;      ///< the tire file as given
  std::string element;        ///< element formulation (`craig-bampton`)
  std::size_t segments = 0;   ///< n_s used
  std::size_t sections = 0;   ///< n_alpha used
  long long coordinates = 0;  ///< wheel coordinates of the model
  rig::SeriesOptions settings;  ///< the series' settings (settings.loads: all loads asked for)
  std::optional<rig::HubCoupling> hub_coupling;  ///< the bushing between hub and rim, if the rig had one
  double wall_time = 0.0;     ///< s, wall-clock time of the run (summed over resumed runs)
};

/// A result file read back.
struct RigResultFile {
  rig::SeriesResult series;   ///< R0 and the finished loads, rebuilt
  RigResultInfo info;         ///< the settings are info.settings
  bool has_settings = false;  ///< the file has a "settings" object (without it info.settings are defaults: no resume)
  /// The file has a `free_rolling` entry per load (its Fx, Fy, Mz are the curves' values at
  /// zero slip; absent keys in it read as 0).
  bool has_free_rolling = false;
};

namespace detail {

inline constexpr double degrees_per_radian = 180.0 / std::numbers::pi;

/// The value of `f` for each load: one column of a table.
template <typename F>
nlohmann::ordered_json rig_column(const rig::SeriesResult& series, F f) {
  nlohmann::ordered_json column = nlohmann::ordered_json::array();
  for (const rig::LoadResult& r : series.loads) column.push_back(f(r));
  return column;
}

/// A test's steps and factorisations (enough to judge its cost; the run finished).
inline void write_rig_run(nlohmann::ordered_json& j, const integrate::RunResult& run,
                          const integrate::IntegratorStatistics& statistics) {
  j["end_time_s"] = run.time;
  j["steps"] = statistics.steps;
  j["failed_steps"] = statistics.failed_steps;
  j["factorizations"] = statistics.factorizations;
  j["newton_iterations"] = statistics.newton_iterations;
}

/// One setting of struct S in rig.json: its key, the member, what a reader accepts, and for a
/// key that older files lack the value they had. A struct's table is the one place its keys
/// are written and read (write_settings, read_settings), so that the two cannot drift.
template <typename S>
struct SettingField {
  enum class Accepts { positive, range, integer_range };
  const char* key;
  double S::*number = nullptr;  ///< a double member, or
  int S::*integer = nullptr;    ///< an int member
  Accepts accepts = Accepts::positive;
  double low = 0.0, high = 0.0;  ///< range and integer_range: [low, high]
  const char* what = "";         ///< the range's meaning, for the message
  std::optional<double> absent{};  ///< the value of a file without the key; none: required
};

template <typename S, std::size_t N>
nlohmann::ordered_json write_settings(const S& s, const std::array<SettingField<S>, N>& fields) {
  nlohmann::ordered_json j;
  for (const SettingField<S>& f : fields) {
    if (f.number) j[f.key] = s.*(f.number);
    else j[f.key] = s.*(f.integer);
  }
  return j;
}

template <typename S, std::size_t N>
void read_settings(const JsonReader& j, S& s, const std::array<SettingField<S>, N>& fields) {
  if (!j.json().is_object()) j.fail("an object");
  for (auto it = j.json().begin(); it != j.json().end(); ++it) {  // as JsonReader::only_keys
    bool known = false;
    for (const SettingField<S>& f : fields) known = known || it.key() == f.key;
    if (known) continue;
    std::string list;
    for (const SettingField<S>& f : fields) list += (list.empty() ? "" : ", ") + std::string(f.key);
    throw FileError(j.file(), j.path().empty() ? it.key() : j.path() + "." + it.key(), "(unknown key)",
                    "one of the keys " + list);
  }
  using Accepts = typename SettingField<S>::Accepts;
  for (const SettingField<S>& f : fields) {
    double value = 0.0;
    if (!j.has(f.key) && f.absent) {
      value = *f.absent;
    } else {
      const JsonReader v = j[f.key];
      value = f.accepts == Accepts::positive ? v.positive(f.what)
              : f.accepts == Accepts::range  ? v.number_in(f.low, f.high, f.what)
                                             : static_cast<double>(v.integer_in(static_cast<std::size_t>(f.low),
                                                                                static_cast<std::size_t>(f.high), f.what));
    }
    if (f.number) s.*(f.number) = value;
    else s.*(f.integer) = static_cast<int>(value);
  }
}

/// A slip program's keys; its levels in `unit` ("percent" for s_x, "deg" for alpha).
inline std::array<SettingField<rig::SlipProgram>, 5> slip_program_fields(bool percent) {
  using F = SettingField<rig::SlipProgram>;
  return {F{percent ? "max_percent" : "max_deg", &rig::SlipProgram::max},
          F{percent ? "step_percent" : "step_deg", &rig::SlipProgram::step},
          F{"transition_time_s", &rig::SlipProgram::transition_time},
          F{"hold_time_s", &rig::SlipProgram::hold_time},
          F{"averaging_time_s", &rig::SlipProgram::averaging_window}};
}

/// The rig's integrator settings (generalized-alpha's) in rig.json.
inline std::array<SettingField<integrate::GeneralizedAlphaOptions>, 6> integrator_fields() {
  using O = integrate::GeneralizedAlphaOptions;
  using F = SettingField<O>;
  return {F{"step_s", &O::step},
          F{"rho_infinity", &O::rho_infinity, nullptr, F::Accepts::range, 0.0, 1.0},
          F{"keep_decomposition_steps", nullptr, &O::keep_decomposition_steps, F::Accepts::integer_range, 0.0, 1e6},
          // Absent in files written before the local correction existed: it was off.
          F{"local_correction_threshold", &O::local_correction_threshold, nullptr, F::Accepts::range, 0.0, 1e6, "", 0.0},
          // Absent in files written before the Newton matrices by symmetry phase: none were kept.
          F{"symmetry_cache_size", nullptr, &O::symmetry_cache_size, F::Accepts::integer_range, 0.0, 64.0, "", 0.0},
          // Absent in files written before the tire's weight reached the rig's integrator: it was 1.
          F{"rotational_accuracy_weight", &O::rotational_accuracy_weight, nullptr, F::Accepts::range, 0.01, 1.0,
            "the manual's range (33.3.4)", 1.0}};
}

/// An optional number: 0 (or `fallback`) when absent.
inline double optional_number(const JsonReader& object, const char* name, double fallback = 0.0) {
  return object.has(name) ? object[name].number() : fallback;
}
inline long long optional_count(const JsonReader& object, const char* name) {
  return object.has(name)
             ? static_cast<long long>(object[name].integer_in(0, std::numeric_limits<long long>::max(), "a count"))
             : 0;
}

inline bool boolean(const JsonReader& value) {
  if (!value.json().is_boolean()) value.fail("true or false");
  return value.json().get<bool>();
}
/// An optional boolean: false when absent.
inline bool optional_bool(const JsonReader& object, const char* name) {
  return object.has(name) && boolean(object[name]);
}

/// An array of `count` numbers (count = npos: any length).
inline std::vector<double> numbers(const JsonReader& value, std::size_t count, const std::string& as_many_as) {
  if (!value.json().is_array() || (count != std::string::npos && value.json().size() != count))
    value.fail(count == std::string::npos ? std::string("an array of numbers")
                                          : "an array of " + std::to_string(count) + " numbers (one per entry of " +
                                                as_many_as + ")");
  std::vector<double> out;
  for (const JsonReader& entry : value.array()) out.push_back(entry.number());
  return out;
}
/// The optional array `name` of `object`: `count` numbers, or empty when absent.
inline std::vector<double> optional_numbers(const JsonReader& object, const char* name, std::size_t count,
                                            const std::string& as_many_as) {
  return object.has(name) ? numbers(object[name], count, as_many_as) : std::vector<double>{};
}
/// Entry `i` of an optional column (0 when the column is absent).
inline double entry(const std::vector<double>& column, std::size_t i) { return column.empty() ? 0.0 : column[i]; }

inline void read_rig_run(const JsonReader& j, integrate::RunResult& run, integrate::IntegratorStatistics& statistics) {
  run.completed = true;  // a finished load's tests all reached their end
  run.time = optional_number(j, "end_time_s");
  statistics.steps = optional_count(j, "steps");
  run.steps = statistics.steps;
  statistics.failed_steps = optional_count(j, "failed_steps");
  statistics.factorizations = optional_count(j, "factorizations");
  statistics.newton_iterations = optional_count(j, "newton_iterations");
}

} // namespace detail

/// The result document of `series` (see the file comment; every key in docs/file-formats.md).
/// Its "loads_N" are the finished loads; info.settings.loads all loads asked for.
inline nlohmann::ordered_json rig_result_json(const rig::SeriesResult& series, const RigResultInfo& info) {
  using detail::rig_column;
  using R = const rig::LoadResult&;
  nlohmann::ordered_json j;
  j["tire"] = info.tire;
  j["loads_N"] = rig_column(series, [](R r) { return r.load; });

  nlohmann::ordered_json& s = j["static"];
  s["R0_m"] = series.unloaded_radius;
  s["deflection_mm"] = rig_column(series, [](R r) { return 1e3 * r.statics.deflection; });
  s["contact_patch_length_mm"] = rig_column(series, [](R r) { return 1e3 * r.statics.contact_patch_length; });
  s["effective_radius_m"] = rig_column(series, [](R r) { return r.free_rolling.effective_radius; });
  s["rot_z_sticking_factor_m"] = rig_column(series, [](R r) { return r.statics.rot_z_sticking_factor; });
  s["Kx_N_per_m"] = rig_column(series, [](R r) { return r.statics.kx; });
  s["Ky_N_per_m"] = rig_column(series, [](R r) { return r.statics.ky; });
  s["Kz_N_per_m"] = rig_column(series, [](R r) { return r.statics.kz; });
  s["Kaz_Nm_per_rad"] = rig_column(series, [](R r) { return r.statics.kaz; });
  s["centre_height_m"] = rig_column(series, [](R r) { return r.statics.centre_height; });
  s["Fx_plus_N"] = rig_column(series, [](R r) { return r.statics.fx_plus; });
  s["Fx_minus_N"] = rig_column(series, [](R r) { return r.statics.fx_minus; });
  s["Fy_plus_N"] = rig_column(series, [](R r) { return r.statics.fy_plus; });
  s["Fy_minus_N"] = rig_column(series, [](R r) { return r.statics.fy_minus; });
  s["Mz_plus_Nm"] = rig_column(series, [](R r) { return r.statics.mz_plus; });
  s["Mz_minus_Nm"] = rig_column(series, [](R r) { return r.statics.mz_minus; });
  s["bristles_in_contact"] = rig_column(series, [](R r) { return r.statics.bristles_in_contact; });
  s["bristles_sliding_in_shifts"] = rig_column(series, [](R r) { return r.statics.bristles_sliding_in_shifts; });

  nlohmann::ordered_json& curves = j["curves"] = nlohmann::ordered_json::array();
  for (const rig::LoadResult& r : series.loads) {
    nlohmann::ordered_json c;
    c["load_N"] = r.load;
    nlohmann::ordered_json& x = c["longitudinal"];
    x["sx_percent"] = r.longitudinal.slip_percent;
    x["Fx_N"] = r.longitudinal.longitudinal_force;
    x["wear_index_x"] = r.longitudinal.wear_index;
    x["Fy_N"] = r.longitudinal.lateral_force;
    x["Mz_Nm"] = r.longitudinal.aligning_moment;
    x["N_N"] = r.longitudinal.normal_force;
    x["FrPower_W"] = r.longitudinal.friction_power;
    detail::write_rig_run(x, r.longitudinal.run, r.longitudinal.statistics);
    nlohmann::ordered_json& y = c["lateral"];
    y["alpha_deg"] = r.lateral.alpha_deg;
    y["Fy_N"] = r.lateral.lateral_force;
    y["Mz_Nm"] = r.lateral.aligning_moment;
    y["wear_index_y"] = r.lateral.wear_index;
    y["Fx_N"] = r.lateral.longitudinal_force;
    y["N_N"] = r.lateral.normal_force;
    y["FrPower_W"] = r.lateral.friction_power;
    detail::write_rig_run(y, r.lateral.run, r.lateral.statistics);
    curves.push_back(std::move(c));
  }

  nlohmann::ordered_json& free = j["free_rolling"] = nlohmann::ordered_json::array();
  for (const rig::LoadResult& r : series.loads) {
    const rig::FreeRollingResult& f = r.free_rolling;
    nlohmann::ordered_json e;
    e["load_N"] = r.load;
    e["speed_m_per_s"] = f.speed;
    e["spin_rate_rad_per_s"] = f.spin_rate;
    e["effective_radius_m"] = f.effective_radius;
    e["centre_height_m"] = f.centre_height;
    e["Fx_N"] = f.longitudinal_force;
    e["Fy_N"] = f.lateral_force;
    e["Mz_Nm"] = f.aligning_moment;
    e["N_N"] = f.normal_force;
    e["contact_patch_length_mm"] = 1e3 * f.contact_patch_length;
    detail::write_rig_run(e, f.run, f.statistics);
    free.push_back(std::move(e));
  }

  nlohmann::ordered_json& turns = j["standing_turn"] = nlohmann::ordered_json::array();
  for (const rig::LoadResult& r : series.loads) {
    nlohmann::ordered_json e;
    e["load_N"] = r.load;
    e["turned"] = r.turned;
    e["max_yaw_moment_Nm"] = r.turn.max_yaw_moment;
    e["angle_at_max_deg"] = detail::degrees_per_radian * r.turn.angle_at_max;
    e["max_yaw_moment_estimate_Nm"] = r.max_yaw_moment_estimate;  // k_mz f0 N (33.3.14.4)
    detail::write_rig_run(e, r.turn.run, r.turn.statistics);
    turns.push_back(std::move(e));
  }

  j["completed"] = series.completed;
  j["message"] = series.message;
  j["tire_file"] = info.tire_file;
  j["element"] = info.element;
  j["coordinates"] = info.coordinates;
  j["wall_time_s"] = info.wall_time;

  const rig::SeriesOptions& o = info.settings;
  nlohmann::ordered_json& settings = j["settings"];
  settings["loads_N"] = o.loads;
  settings["n_s"] = info.segments;
  settings["n_alpha"] = info.sections;
  settings["speed_m_per_s"] = o.speed;
  settings["longitudinal"] = detail::write_settings(o.longitudinal, detail::slip_program_fields(true));
  settings["lateral"] = detail::write_settings(o.lateral, detail::slip_program_fields(false));
  settings["free_rolling_time_s"] = o.free_rolling_time;
  settings["free_rolling_averaging_time_s"] = o.free_rolling_window;
  settings["settle_time_s"] = o.settle_time;
  nlohmann::ordered_json& turn = settings["standing_turn"];
  turn["enabled"] = o.standing_turn;
  turn["angle_deg"] = detail::degrees_per_radian * o.turn.angle;
  turn["duration_s"] = o.turn.duration;
  turn["hold_time_s"] = o.turn.hold_time;
  turn["integrator"] = detail::write_settings(o.turn.integrator, detail::integrator_fields());
  settings["integrator"] = detail::write_settings(o.integrator, detail::integrator_fields());
  nlohmann::ordered_json& statics = settings["statics"];
  statics["shift_mm"] = 1e3 * o.statics.shift;
  statics["yaw_deg"] = detail::degrees_per_radian * o.statics.yaw;
  statics["load_step"] = o.statics.load_step;
  if (info.hub_coupling) {
    const rig::HubCoupling& c = *info.hub_coupling;
    const auto triple = [](const Vector3& v) { return std::vector<double>{v.x(), v.y(), v.z()}; };
    nlohmann::ordered_json& coupling = settings["hub_coupling"];
    coupling["hub_mass_kg"] = c.hub_mass;
    coupling["hub_inertia_kg_m2"] = triple(c.hub_inertia);
    coupling["translational_stiffness_N_per_m"] = triple(c.translational_stiffness);
    coupling["translational_damping_N_s_per_m"] = triple(c.translational_damping);
    coupling["rotational_stiffness_Nm_per_rad"] = triple(c.rotational_stiffness);
    coupling["rotational_damping_Nm_s_per_rad"] = triple(c.rotational_damping);
  }
  return j;
}

/// Reads a result file of rig_result_json (or one with the keys only, see the file
/// comment), parsed as `document`; `file` names it in errors. \throws FileError naming the
/// file and the key: a missing required key, a wrong type, a column or curve whose length
/// differs from its loads or its abscissa
inline RigResultFile read_rig_result(const nlohmann::json& document, const std::string& file) {
  const JsonReader root(document, file);
  root.only_keys({"tire", "loads_N", "static", "curves", "free_rolling", "standing_turn", "completed", "message",
                  "tire_file", "element", "coordinates", "wall_time_s", "settings"});
  RigResultFile out;
  RigResultInfo& info = out.info;
  rig::SeriesResult& series = out.series;
  info.tire = root["tire"].string();
  const std::vector<double> loads = detail::numbers(root["loads_N"], std::string::npos, "");
  for (std::size_t i = 0; i < loads.size(); ++i)
    if (!(loads[i] > 0.0) || (i > 0 && !(loads[i] > loads[i - 1]))) root["loads_N"][i].fail("ascending loads > 0");
  const std::size_t n = loads.size();
  series.loads.resize(n);

  const JsonReader s = root["static"];
  s.only_keys({"R0_m", "deflection_mm", "contact_patch_length_mm", "effective_radius_m", "rot_z_sticking_factor_m",
               "Kx_N_per_m", "Ky_N_per_m", "Kz_N_per_m", "Kaz_Nm_per_rad", "centre_height_m", "Fx_plus_N", "Fx_minus_N",
               "Fy_plus_N", "Fy_minus_N", "Mz_plus_Nm", "Mz_minus_Nm", "bristles_in_contact",
               "bristles_sliding_in_shifts"});
  series.unloaded_radius = s["R0_m"].number();
  const auto column = [&](const char* name) { return detail::numbers(s[name], n, "loads_N"); };
  const auto optional_column = [&](const char* name) { return detail::optional_numbers(s, name, n, "loads_N"); };
  const std::vector<double> deflection = column("deflection_mm"), patch = column("contact_patch_length_mm"),
                            effective_radius = column("effective_radius_m"),
                            sticking = column("rot_z_sticking_factor_m"), kx = column("Kx_N_per_m"),
                            ky = column("Ky_N_per_m"), kz = column("Kz_N_per_m"), kaz = column("Kaz_Nm_per_rad");
  const std::vector<double> centre = optional_column("centre_height_m"), fx_plus = optional_column("Fx_plus_N"),
                            fx_minus = optional_column("Fx_minus_N"), fy_plus = optional_column("Fy_plus_N"),
                            fy_minus = optional_column("Fy_minus_N"), mz_plus = optional_column("Mz_plus_Nm"),
                            mz_minus = optional_column("Mz_minus_Nm"), in_contact = optional_column("bristles_in_contact"),
                            sliding = optional_column("bristles_sliding_in_shifts");
  for (std::size_t i = 0; i < n; ++i) {
    rig::LoadResult& r = series.loads[i];
    r.load = loads[i];
    rig::StaticResult& st = r.statics;
    st.load = loads[i];
    st.deflection = 1e-3 * deflection[i];
    st.contact_patch_length = 1e-3 * patch[i];
    st.rot_z_sticking_factor = sticking[i];
    st.kx = kx[i];
    st.ky = ky[i];
    st.kz = kz[i];
    st.kaz = kaz[i];
    // Without the column the centre height follows from R0 and the deflection.
    st.centre_height = centre.empty() ? series.unloaded_radius - st.deflection : centre[i];
    st.fx_plus = detail::entry(fx_plus, i);
    st.fx_minus = detail::entry(fx_minus, i);
    st.fy_plus = detail::entry(fy_plus, i);
    st.fy_minus = detail::entry(fy_minus, i);
    st.mz_plus = detail::entry(mz_plus, i);
    st.mz_minus = detail::entry(mz_minus, i);
    st.bristles_in_contact = static_cast<std::size_t>(detail::entry(in_contact, i));
    st.bristles_sliding_in_shifts = static_cast<std::size_t>(detail::entry(sliding, i));
    r.free_rolling.load = loads[i];
    r.free_rolling.effective_radius = effective_radius[i];
  }

  // Per-load arrays of objects: as many as the loads, each naming its load.
  const auto per_load = [&](const JsonReader& array, bool required) {
    std::vector<JsonReader> entries = array.array();
    if (entries.size() != n && (required || !entries.empty()))
      array.fail("an array of " + std::to_string(n) + " objects (one per entry of loads_N)");
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const double load = entries[i]["load_N"].number();
      if (std::abs(load - loads[i]) > 1e-9 * std::abs(loads[i]))
        entries[i]["load_N"].fail("the load of loads_N[" + std::to_string(i) + "], " + std::to_string(loads[i]));
    }
    return entries;
  };

  const std::vector<JsonReader> curves = per_load(root["curves"], true);
  for (std::size_t i = 0; i < n; ++i) {
    rig::LoadResult& r = series.loads[i];
    curves[i].only_keys({"load_N", "longitudinal", "lateral"});
    const JsonReader x = curves[i]["longitudinal"];
    x.only_keys({"sx_percent", "Fx_N", "wear_index_x", "Fy_N", "Mz_Nm", "N_N", "FrPower_W", "end_time_s", "steps",
                 "failed_steps", "factorizations", "newton_iterations"});
    rig::LongitudinalSlipCurve& lx = r.longitudinal;
    lx.load = loads[i];
    lx.slip_percent = detail::numbers(x["sx_percent"], std::string::npos, "");
    const std::size_t nx = lx.slip_percent.size();
    const std::string sx_key = x.path() + ".sx_percent";
    lx.longitudinal_force = detail::numbers(x["Fx_N"], nx, sx_key);
    lx.wear_index = detail::numbers(x["wear_index_x"], nx, sx_key);
    lx.lateral_force = detail::optional_numbers(x, "Fy_N", nx, sx_key);
    lx.aligning_moment = detail::optional_numbers(x, "Mz_Nm", nx, sx_key);
    lx.normal_force = detail::optional_numbers(x, "N_N", nx, sx_key);
    lx.friction_power = detail::optional_numbers(x, "FrPower_W", nx, sx_key);
    detail::read_rig_run(x, lx.run, lx.statistics);

    const JsonReader y = curves[i]["lateral"];
    y.only_keys({"alpha_deg", "Fy_N", "Mz_Nm", "wear_index_y", "Fx_N", "N_N", "FrPower_W", "end_time_s", "steps",
                 "failed_steps", "factorizations", "newton_iterations"});
    rig::LateralSlipCurve& ly = r.lateral;
    ly.load = loads[i];
    ly.alpha_deg = detail::numbers(y["alpha_deg"], std::string::npos, "");
    const std::size_t ny = ly.alpha_deg.size();
    const std::string alpha_key = y.path() + ".alpha_deg";
    ly.lateral_force = detail::numbers(y["Fy_N"], ny, alpha_key);
    ly.aligning_moment = detail::numbers(y["Mz_Nm"], ny, alpha_key);
    ly.wear_index = detail::numbers(y["wear_index_y"], ny, alpha_key);
    ly.longitudinal_force = detail::optional_numbers(y, "Fx_N", ny, alpha_key);
    ly.normal_force = detail::optional_numbers(y, "N_N", ny, alpha_key);
    ly.friction_power = detail::optional_numbers(y, "FrPower_W", ny, alpha_key);
    detail::read_rig_run(y, ly.run, ly.statistics);
  }

  if (root.has("free_rolling")) {
    const std::vector<JsonReader> entries = per_load(root["free_rolling"], false);
    out.has_free_rolling = !entries.empty();
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const JsonReader& e = entries[i];
      e.only_keys({"load_N", "speed_m_per_s", "spin_rate_rad_per_s", "effective_radius_m", "centre_height_m", "Fx_N",
                   "Fy_N", "Mz_Nm", "N_N", "contact_patch_length_mm", "end_time_s", "steps", "failed_steps",
                   "factorizations", "newton_iterations"});
      rig::FreeRollingResult& f = series.loads[i].free_rolling;
      f.speed = detail::optional_number(e, "speed_m_per_s");
      f.spin_rate = detail::optional_number(e, "spin_rate_rad_per_s");
      f.effective_radius = detail::optional_number(e, "effective_radius_m", f.effective_radius);
      f.centre_height = detail::optional_number(e, "centre_height_m");
      f.longitudinal_force = detail::optional_number(e, "Fx_N");
      f.lateral_force = detail::optional_number(e, "Fy_N");
      f.aligning_moment = detail::optional_number(e, "Mz_Nm");
      f.normal_force = detail::optional_number(e, "N_N");
      f.contact_patch_length = 1e-3 * detail::optional_number(e, "contact_patch_length_mm");
      detail::read_rig_run(e, f.run, f.statistics);
    }
  }
  if (root.has("standing_turn")) {
    const std::vector<JsonReader> entries = per_load(root["standing_turn"], false);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const JsonReader& e = entries[i];
      e.only_keys({"load_N", "turned", "max_yaw_moment_Nm", "angle_at_max_deg", "max_yaw_moment_estimate_Nm",
                   "end_time_s", "steps", "failed_steps", "factorizations", "newton_iterations"});
      rig::LoadResult& r = series.loads[i];
      r.turned = detail::optional_bool(e, "turned");
      r.turn.load = loads[i];
      r.turn.max_yaw_moment = detail::optional_number(e, "max_yaw_moment_Nm");
      r.turn.angle_at_max = detail::optional_number(e, "angle_at_max_deg") / detail::degrees_per_radian;
      r.max_yaw_moment_estimate = detail::optional_number(e, "max_yaw_moment_estimate_Nm");
      detail::read_rig_run(e, r.turn.run, r.turn.statistics);
    }
  }

  const auto optional_string = [&](const char* name) { return root.has(name) ? root[name].string() : std::string(); };
  series.completed = detail::optional_bool(root, "completed");
  series.message = optional_string("message");
  info.tire_file = optional_string("tire_file");
  info.element = optional_string("element");
  info.coordinates = detail::optional_count(root, "coordinates");
  info.wall_time = detail::optional_number(root, "wall_time_s");

  rig::SeriesOptions& o = info.settings;
  o.loads = loads;
  out.has_settings = root.has("settings");
  if (out.has_settings) {
    const JsonReader g = root["settings"];
    g.only_keys({"loads_N", "n_s", "n_alpha", "speed_m_per_s", "longitudinal", "lateral", "free_rolling_time_s",
                 "free_rolling_averaging_time_s", "settle_time_s", "standing_turn", "integrator", "statics",
                 "hub_coupling"});
    o.loads = detail::numbers(g["loads_N"], std::string::npos, "");
    info.segments = g["n_s"].integer_in(1, 100000, "profile segments");
    info.sections = g["n_alpha"].integer_in(1, 100000, "sections");
    o.speed = g["speed_m_per_s"].positive();
    detail::read_settings(g["longitudinal"], o.longitudinal, detail::slip_program_fields(true));
    detail::read_settings(g["lateral"], o.lateral, detail::slip_program_fields(false));
    o.free_rolling_time = g["free_rolling_time_s"].positive();
    o.free_rolling_window = g["free_rolling_averaging_time_s"].positive();
    o.settle_time = g["settle_time_s"].non_negative();
    const JsonReader turn = g["standing_turn"];
    turn.only_keys({"enabled", "angle_deg", "duration_s", "hold_time_s", "integrator"});
    o.standing_turn = detail::boolean(turn["enabled"]);
    o.turn.angle = turn["angle_deg"].positive() / detail::degrees_per_radian;
    o.turn.duration = turn["duration_s"].positive();
    o.turn.hold_time = turn["hold_time_s"].non_negative();
    detail::read_settings(g["integrator"], o.integrator, detail::integrator_fields());
    o.turn.integrator = o.integrator;  // the turn's own integrator is optional: the series' by default
    if (turn.has("integrator")) detail::read_settings(turn["integrator"], o.turn.integrator, detail::integrator_fields());
    const JsonReader statics = g["statics"];
    statics.only_keys({"shift_mm", "yaw_deg", "load_step"});
    o.statics.shift = 1e-3 * statics["shift_mm"].positive();
    o.statics.yaw = statics["yaw_deg"].positive() / detail::degrees_per_radian;
    o.statics.load_step = statics["load_step"].number_in(0.0, 0.5);
    if (g.has("hub_coupling")) {
      const JsonReader c = g["hub_coupling"];
      c.only_keys({"hub_mass_kg", "hub_inertia_kg_m2", "translational_stiffness_N_per_m",
                   "translational_damping_N_s_per_m", "rotational_stiffness_Nm_per_rad",
                   "rotational_damping_Nm_s_per_rad"});
      const auto triple = [&c](const char* name) {
        const std::vector<double> v = detail::numbers(c[name], 3, "the hub axes x, y, z");
        return Vector3(v[0], v[1], v[2]);
      };
      rig::HubCoupling coupling;
      coupling.hub_mass = c["hub_mass_kg"].positive();
      coupling.hub_inertia = triple("hub_inertia_kg_m2");
      coupling.translational_stiffness = triple("translational_stiffness_N_per_m");
      coupling.translational_damping = triple("translational_damping_N_s_per_m");
      coupling.rotational_stiffness = triple("rotational_stiffness_Nm_per_rad");
      coupling.rotational_damping = triple("rotational_damping_Nm_s_per_rad");
      try {
        coupling.validate();
      } catch (const ArgumentError& e) {
        c.fail(std::string("a physical bushing (") + e.what() + ")");
      }
      info.hub_coupling = coupling;
    }
  }
  return out;
}

/// Reads the result file `file` (see read_rig_result(document, file)).
/// \throws FileError naming the file: missing, not JSON, or as the reader above
inline RigResultFile read_rig_result(const std::string& file) { return read_rig_result(parse_json_file(file), file); }

/// The load as it appears in CSV file names: `2000` for 2000 N, `2500.5` for 2500.5 N.
inline std::string rig_load_label(double load) {
  std::ostringstream text;
  text.precision(10);
  text << load;
  return text.str();
}

/// Writes `static.csv` (one row per load) and per load `longitudinal_<load>N.csv` and
/// `lateral_<load>N.csv` (one row per level) into `directory` (which must exist); columns in
/// docs/file-formats.md, "Rig result".
/// \return the files written, static.csv first
/// \throws FileError when a file cannot be written
inline std::vector<std::string> write_rig_csv_files(const rig::SeriesResult& series, const std::string& directory) {
  std::vector<std::string> files;
  const auto write = [&](const std::string& name, const std::function<void(std::ostream&)>& body) {
    const std::string file = (std::filesystem::path(directory) / name).string();
    std::ofstream out(file);
    if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file");
    out.precision(10);
    body(out);
    if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file (writing failed)");
    files.push_back(file);
  };
  write("static.csv", [&](std::ostream& out) {
    out << "load_N,deflection_mm,contact_patch_length_mm,effective_radius_m,rot_z_sticking_factor_m,Kx_N_per_m,"
           "Ky_N_per_m,Kz_N_per_m,Kaz_Nm_per_rad,max_yaw_moment_Nm,max_yaw_moment_estimate_Nm\n";
    for (const rig::LoadResult& r : series.loads)
      out << r.load << ',' << 1e3 * r.statics.deflection << ',' << 1e3 * r.statics.contact_patch_length << ','
          << r.free_rolling.effective_radius << ',' << r.statics.rot_z_sticking_factor << ',' << r.statics.kx << ','
          << r.statics.ky << ',' << r.statics.kz << ',' << r.statics.kaz << ',' << r.turn.max_yaw_moment << ','
          << r.max_yaw_moment_estimate << '\n';
  });
  // A column absent (a file of the keys only) is written as 0.
  const auto at = [](const std::vector<double>& v, std::size_t k) { return k < v.size() ? v[k] : 0.0; };
  for (const rig::LoadResult& r : series.loads) {
    const std::string label = rig_load_label(r.load);
    write("longitudinal_" + label + "N.csv", [&](std::ostream& out) {
      const rig::LongitudinalSlipCurve& c = r.longitudinal;
      out << "sx_percent,Fx_N,Fy_N,Mz_Nm,N_N,FrPower_W,wear_index_x\n";
      for (std::size_t k = 0; k < c.slip_percent.size(); ++k)
        out << c.slip_percent[k] << ',' << at(c.longitudinal_force, k) << ',' << at(c.lateral_force, k) << ','
            << at(c.aligning_moment, k) << ',' << at(c.normal_force, k) << ',' << at(c.friction_power, k) << ','
            << at(c.wear_index, k) << '\n';
    });
    write("lateral_" + label + "N.csv", [&](std::ostream& out) {
      const rig::LateralSlipCurve& c = r.lateral;
      out << "alpha_deg,Fy_N,Mz_Nm,Fx_N,N_N,FrPower_W,wear_index_y\n";
      for (std::size_t k = 0; k < c.alpha_deg.size(); ++k)
        out << c.alpha_deg[k] << ',' << at(c.lateral_force, k) << ',' << at(c.aligning_moment, k) << ','
            << at(c.longitudinal_force, k) << ',' << at(c.normal_force, k) << ',' << at(c.friction_power, k) << ','
            << at(c.wear_index, k) << '\n';
    });
  }
  return files;
}

} // namespace fetire::io
