#pragma once
/// \file
/// read_rig_curves(): the part of a rig result file (`rig.json`, docs/file-formats.md "Rig
/// result") that the massless models need: the tire's name, the loads, per load the pure-slip
/// curves Fx(s_x), Fy(alpha), Mz(alpha) with the free-rolling values, and the static results
/// R0, deflection, contact patch length, effective radius and vertical stiffness. A view of
/// the one reader of the file (io/rig_result_file.hpp, which depends on the rig's plain result
/// structs only), so the two cannot drift: every key is checked as `fetire rig --resume`
/// checks it, and on top of that a curve must exist and R0 be > 0. Errors are FileErrors
/// naming the file, the key, the value and what was expected (JsonReader).

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fetire/core/error.hpp"
#include "fetire/io/json_reader.hpp"
#include "fetire/io/rig_result_file.hpp"
#include "fetire/massless/tabular.hpp"  // TabularLoadCurves, a plain struct

namespace fetire::io {

/// What read_rig_curves() reads; every per-load vector has one entry per load, in the file's
/// (ascending) order.
struct RigCurves {
  std::string tire;                                 ///< `tire`: the tire file's name
  std::vector<double> loads_N;                      ///< `loads_N`, N, > 0 and ascending
  /// `curves[i]` (`longitudinal.sx_percent`, `Fx_N`, `lateral.alpha_deg`, `Fy_N`, `Mz_Nm`) with
  /// `free_rolling[i]`'s `Fx_N`, `Fy_N`, `Mz_Nm` (empty without a `free_rolling` array; a key
  /// absent from an entry reads as 0, as read_rig_result() reads it).
  std::vector<massless::TabularLoadCurves> curves;
  std::vector<double> contact_patch_length_m;       ///< `static.contact_patch_length_mm` / 1000, m
  /// `static.deflection_mm` / 1000: R0 minus the loaded centre height, m. With the load it gives
  /// the secant stiffness F / deflection(F) of a linear spring through the origin (`fetire fit`).
  std::vector<double> deflection_m;
  std::vector<double> effective_radius_m;           ///< `static.effective_radius_m`: r_e0, m
  std::vector<double> Kz_N_per_m;                   ///< `static.Kz_N_per_m`: vertical stiffness, N/m
  double R0_m = 0.0;                                ///< `static.R0_m`: unloaded radius, m
};

/// The curves and static results of a rig result read whole (see read_rig_curves()).
inline RigCurves rig_curves(const RigResultFile& result) {
  RigCurves out;
  out.tire = result.info.tire;
  out.R0_m = result.series.unloaded_radius;
  for (const rig::LoadResult& r : result.series.loads) {
    out.loads_N.push_back(r.load);
    out.deflection_m.push_back(r.statics.deflection);
    out.contact_patch_length_m.push_back(r.statics.contact_patch_length);
    out.effective_radius_m.push_back(r.free_rolling.effective_radius);
    out.Kz_N_per_m.push_back(r.statics.kz);
    massless::TabularLoadCurves c;
    c.load_N = r.load;
    c.sx_percent = r.longitudinal.slip_percent;
    c.Fx_N = r.longitudinal.longitudinal_force;
    c.alpha_deg = r.lateral.alpha_deg;
    c.Fy_N = r.lateral.lateral_force;
    c.Mz_Nm = r.lateral.aligning_moment;
    if (result.has_free_rolling) {
      c.free_rolling_Fx_N = r.free_rolling.longitudinal_force;
      c.free_rolling_Fy_N = r.free_rolling.lateral_force;
      c.free_rolling_Mz_Nm = r.free_rolling.aligning_moment;
    }
    out.curves.push_back(std::move(c));
  }
  return out;
}

/// Reads the curves and static results of a rig result file.
/// \param file path of a `rig.json` written by `fetire rig` (or with its required keys)
/// \return the curves per load (slips in % and degrees, forces in N, moments in N m, as the
///   file has them), the deflections and patch lengths in m, R0, r_e0, Kz
/// \throws FileError naming the file and the key: whatever read_rig_result() refuses (the file
///   missing or not JSON, a required key missing, an unknown key, loads not > 0 and ascending,
///   an array whose length differs from the loads' or from its slip levels', a curve's load
///   differing from `loads_N`, a value not a finite number), and `curves` empty ("a result
///   file without a curve") or `static.R0_m` not > 0
inline RigCurves read_rig_curves(const std::string& file) {
  const nlohmann::json document = parse_json_file(file);
  const JsonReader root(document, file);
  if (root.has("curves") && root["curves"].json().is_array() && root["curves"].json().empty())
    root["curves"].fail("at least one curve: a result file without a curve has nothing to fit");
  const RigResultFile result = read_rig_result(document, file);
  root["static"]["R0_m"].positive("the unloaded radius, m");
  return rig_curves(result);
}

} // namespace fetire::io
