#pragma once
/// \file
/// read_rig_curves(): the part of a rig result file (`rig.json`, docs/file-formats.md "Rig
/// result") that the massless models need: the tire's name, the loads, per load the pure-slip
/// curves Fx(s_x), Fy(alpha), Mz(alpha) with the free-rolling values, and the static results
/// R0, deflection, contact patch length, effective radius and vertical stiffness. It does not
/// include the rig (io/rig_result_file.hpp does, to rebuild a whole series for --resume), so
/// `fetire fit` and the tests of the massless models compile in seconds. Errors are FileErrors
/// naming the file, the key, the value and what was expected (JsonReader).

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/io/json_reader.hpp"
#include "fetire/massless/tabular.hpp"  // TabularLoadCurves, a plain struct

namespace fetire::io {

/// What read_rig_curves() reads; every per-load vector has one entry per load, in the file's
/// (ascending) order.
struct RigCurves {
  std::string tire;                                 ///< `tire`: the tire file's name
  std::vector<double> loads_N;                      ///< `loads_N`, N, > 0 and ascending
  /// `curves[i]` (`longitudinal.sx_percent`, `Fx_N`, `lateral.alpha_deg`, `Fy_N`, `Mz_Nm`) with
  /// `free_rolling[i]`'s `Fx_N`, `Fy_N`, `Mz_Nm` (absent keys leave them empty).
  std::vector<massless::TabularLoadCurves> curves;
  std::vector<double> contact_patch_length_m;       ///< `static.contact_patch_length_mm` / 1000, m
  /// `static.deflection_mm` / 1000: R0 minus the loaded centre height, m. With the load it gives
  /// the secant stiffness F / deflection(F) of a linear spring through the origin (`fetire fit`).
  std::vector<double> deflection_m;
  std::vector<double> effective_radius_m;           ///< `static.effective_radius_m`: r_e0, m
  std::vector<double> Kz_N_per_m;                   ///< `static.Kz_N_per_m`: vertical stiffness, N/m
  double R0_m = 0.0;                                ///< `static.R0_m`: unloaded radius, m
};

namespace detail {

/// The numbers of an array; `count` entries unless it is npos, `per` names what they follow.
inline std::vector<double> rig_numbers(const JsonReader& array, std::size_t count, const std::string& per) {
  const std::vector<JsonReader> entries = array.array();
  if (count != std::string::npos && entries.size() != count)
    array.fail("an array of " + std::to_string(count) + " numbers (one per entry of " + per + ")");
  std::vector<double> out;
  out.reserve(entries.size());
  for (const JsonReader& e : entries) out.push_back(e.number());
  return out;
}

inline std::optional<double> rig_optional_number(const JsonReader& object, const char* name) {
  if (!object.has(name)) return std::nullopt;
  return object[name].number();
}

} // namespace detail

/// Reads the curves and static results of a rig result file.
/// \param file path of a `rig.json` written by `fetire rig` (or with its required keys)
/// \return the curves per load (slips in % and degrees, forces in N, moments in N m, as the
///   file has them), the deflections and patch lengths in m, R0, r_e0, Kz
/// \throws FileError naming the file and the key: the file missing or not JSON, a key missing
///   (`tire`, `loads_N`, `static.R0_m`, `static.deflection_mm`, `static.contact_patch_length_mm`,
///   `static.effective_radius_m`, `static.Kz_N_per_m`, `curves`, and in each curve `load_N`,
///   `longitudinal.sx_percent`, `longitudinal.Fx_N`, `lateral.alpha_deg`, `lateral.Fy_N`,
///   `lateral.Mz_Nm`), an unknown top-level key, `curves` empty ("a result file without a
///   curve"), loads not > 0 and ascending, an array whose length differs from the loads' or
///   from its slip levels', a curve's load differing from `loads_N`, a value not a finite number
inline RigCurves read_rig_curves(const std::string& file) {
  const nlohmann::json document = parse_json_file(file);
  const JsonReader root(document, file);
  // The keys of the full reader (io/rig_result_file.hpp): a misspelt `free_rolling` would
  // otherwise drop the offsets silently.
  root.only_keys({"tire", "loads_N", "static", "curves", "free_rolling", "standing_turn", "completed", "message",
                  "tire_file", "element", "coordinates", "wall_time_s", "settings"});
  RigCurves out;
  out.tire = root["tire"].string();

  const JsonReader curves = root["curves"];
  if (curves.array().empty()) curves.fail("at least one curve: a result file without a curve has nothing to fit");
  out.loads_N = detail::rig_numbers(root["loads_N"], std::string::npos, "");
  const std::size_t n = out.loads_N.size();
  for (std::size_t i = 0; i < n; ++i)
    if (!(out.loads_N[i] > 0.0) || (i > 0 && !(out.loads_N[i] > out.loads_N[i - 1])))
      root["loads_N"][i].fail("ascending loads > 0");

  const JsonReader s = root["static"];
  out.R0_m = s["R0_m"].positive("the unloaded radius, m");
  const auto column = [&](const char* name) { return detail::rig_numbers(s[name], n, "loads_N"); };
  for (double mm : column("deflection_mm")) out.deflection_m.push_back(1e-3 * mm);
  for (double mm : column("contact_patch_length_mm")) out.contact_patch_length_m.push_back(1e-3 * mm);
  out.effective_radius_m = column("effective_radius_m");
  out.Kz_N_per_m = column("Kz_N_per_m");

  const std::vector<JsonReader> entries = curves.array();
  if (entries.size() != n) curves.fail("an array of " + std::to_string(n) + " curves (one per entry of loads_N)");
  std::vector<JsonReader> free_rolling;
  if (root.has("free_rolling")) {
    free_rolling = root["free_rolling"].array();
    if (!free_rolling.empty() && free_rolling.size() != n)
      root["free_rolling"].fail("an array of " + std::to_string(n) + " objects (one per entry of loads_N)");
  }
  const auto same_load = [&](const JsonReader& entry, std::size_t i) {
    const double load = entry["load_N"].number();
    if (std::abs(load - out.loads_N[i]) > 1e-9 * out.loads_N[i])
      entry["load_N"].fail("the load of loads_N[" + std::to_string(i) + "], " + std::to_string(out.loads_N[i]));
  };
  for (std::size_t i = 0; i < n; ++i) {
    same_load(entries[i], i);
    massless::TabularLoadCurves c;
    c.load_N = out.loads_N[i];
    const JsonReader x = entries[i]["longitudinal"];
    c.sx_percent = detail::rig_numbers(x["sx_percent"], std::string::npos, "");
    c.Fx_N = detail::rig_numbers(x["Fx_N"], c.sx_percent.size(), x.path() + ".sx_percent");
    const JsonReader y = entries[i]["lateral"];
    c.alpha_deg = detail::rig_numbers(y["alpha_deg"], std::string::npos, "");
    c.Fy_N = detail::rig_numbers(y["Fy_N"], c.alpha_deg.size(), y.path() + ".alpha_deg");
    c.Mz_Nm = detail::rig_numbers(y["Mz_Nm"], c.alpha_deg.size(), y.path() + ".alpha_deg");
    if (!free_rolling.empty()) {
      const JsonReader& f = free_rolling[i];
      same_load(f, i);
      c.free_rolling_Fx_N = detail::rig_optional_number(f, "Fx_N");
      c.free_rolling_Fy_N = detail::rig_optional_number(f, "Fy_N");
      c.free_rolling_Mz_Nm = detail::rig_optional_number(f, "Mz_Nm");
    }
    out.curves.push_back(std::move(c));
  }
  return out;
}

} // namespace fetire::io
