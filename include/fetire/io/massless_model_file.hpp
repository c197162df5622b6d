#pragma once
/// \file
/// Massless model files (docs/file-formats.md, "Massless model files"): TMEasy parameters or
/// a tabular model, with the vertical properties the force element needs
/// (massless/force_element.hpp), as JSON. The top-level key "model" says which ("tmeasy" or
/// "tabular"), so that one reader serves `fetire massless` for both. Written by `fetire fit
/// --out DIR` (a later step) and by write_massless_model; read by read_massless_model.
///
/// A file read back gives the model it was written from to the last bit: the writer stores
/// every number in nlohmann's shortest representation that parses back to the same double,
/// and the tabular curves are stored as their points (s_i, F_i), from which TabularCurve
/// rebuilds the same slopes. Units are SI as the keys name them; s_x is a fraction (not %),
/// s_y = tan(alpha) (docs/theory/massless.md, "Sign conventions"). Unknown keys are refused
/// (a misspelt optional key would otherwise read as its default).

#include <cmath>
#include <cstddef>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "fetire/core/error.hpp"
#include "fetire/io/json_reader.hpp"
#include "fetire/massless/force_element.hpp"
#include "fetire/massless/tabular.hpp"
#include "fetire/massless/tmeasy.hpp"

namespace fetire::io {

/// Which model a file holds: its "model" key.
enum class MasslessModelKind { tmeasy, tabular };

/// The value of the "model" key: "tmeasy" or "tabular".
inline const char* massless_model_name(MasslessModelKind kind) {
  return kind == MasslessModelKind::tmeasy ? "tmeasy" : "tabular";
}

/// The content of a massless model file.
struct MasslessModelFile {
  std::string tire;    ///< the tire's name ("tire")
  std::string source;  ///< the rig result it was made from ("source", optional; empty when absent)
  massless::VerticalProperties vertical;  ///< "vertical"
  std::variant<massless::TMeasyParameters, massless::TabularModel> model;  ///< the model's keys

  MasslessModelKind kind() const {
    return std::holds_alternative<massless::TMeasyParameters>(model) ? MasslessModelKind::tmeasy
                                                                     : MasslessModelKind::tabular;
  }
};

namespace detail {

inline nlohmann::ordered_json tmeasy_curve_json(const massless::TMeasyCurve& c) {
  nlohmann::ordered_json j;
  j["initial_slope_N"] = c.initial_slope;
  j["slip_at_maximum"] = c.slip_at_maximum;
  j["maximum_N"] = c.maximum;
  j["slip_at_sliding"] = c.slip_at_sliding;
  j["sliding_N"] = c.sliding;
  return j;
}

inline nlohmann::ordered_json tmeasy_load_point_json(const massless::TMeasyLoadPoint& p) {
  nlohmann::ordered_json j;
  j["longitudinal"] = tmeasy_curve_json(p.x);
  j["lateral"] = tmeasy_curve_json(p.y);
  nlohmann::ordered_json& trail = j["trail"];
  trail["ratio_at_zero"] = p.trail.ratio_at_zero;
  trail["slip_at_zero_trail"] = p.trail.slip_at_zero_trail;
  trail["slip_at_vanishing"] = p.trail.slip_at_vanishing;
  j["contact_length_m"] = p.contact_length;
  return j;
}

inline nlohmann::ordered_json tabular_curve_json(const massless::TabularCurve& c, const char* slip,
                                                 const char* values) {
  nlohmann::ordered_json j;
  j[slip] = c.slips();
  j[values] = c.values();
  return j;
}

/// Turns an ArgumentError of a model's own validate() into a FileError at `where`: the
/// checks below name the key of every single-value condition; this catches the rest.
template <typename F>
void validated(const JsonReader& where, F&& check) {
  try {
    check();
  } catch (const ArgumentError& e) {
    throw FileError(where.file(), where.key(), where.shown(), std::string("a valid model: ") + e.what());
  }
}

/// An array of at least `minimum` finite numbers.
inline std::vector<double> massless_numbers(const JsonReader& value, std::size_t minimum) {
  std::vector<double> out;
  for (const JsonReader& entry : value.array(minimum)) out.push_back(entry.number());
  return out;
}

/// The slips of a tabular curve: s_0 = 0, strictly ascending, at least 2.
inline std::vector<double> tabular_slips(const JsonReader& value) {
  const std::vector<double> slips = massless_numbers(value, 2);
  if (slips[0] != 0.0) value[0].fail("0 (the point at zero slip)");
  for (std::size_t i = 1; i < slips.size(); ++i)
    if (!(slips[i] > slips[i - 1]))
      value[i].fail("a number > the previous slip " + massless::detail::number(slips[i - 1]) + " (ascending)");
  return slips;
}

inline massless::TabularCurve read_tabular_curve(const JsonReader& j, const char* slip, const char* values,
                                                 const std::string& name) {
  j.only_keys({slip, values});
  std::vector<double> s = tabular_slips(j[slip]);
  const JsonReader v = j[values];
  std::vector<double> f = massless_numbers(v, 0);
  if (f.size() != s.size())
    v.fail("an array of " + std::to_string(s.size()) + " numbers (one per entry of " + j.path() + "." + slip + ")");
  std::optional<massless::TabularCurve> curve;
  validated(j, [&] { curve.emplace(std::move(s), std::move(f), name); });
  return std::move(*curve);
}

inline massless::TMeasyCurve read_tmeasy_curve(const JsonReader& j) {
  j.only_keys({"initial_slope_N", "slip_at_maximum", "maximum_N", "slip_at_sliding", "sliding_N"});
  massless::TMeasyCurve c;
  c.initial_slope = j["initial_slope_N"].positive("dF0");
  c.slip_at_maximum = j["slip_at_maximum"].positive("sM");
  c.maximum = j["maximum_N"].positive("FM");
  c.slip_at_sliding = j["slip_at_sliding"].number();
  if (!(c.slip_at_sliding > c.slip_at_maximum))
    j["slip_at_sliding"].fail("a number > slip_at_maximum = " + massless::detail::number(c.slip_at_maximum) +
                              " (sS > sM)");
  c.sliding = j["sliding_N"].number();
  if (!(c.sliding > 0.0 && c.sliding <= c.maximum))
    j["sliding_N"].fail("a number in (0, maximum_N = " + massless::detail::number(c.maximum) + "] (0 < FS <= FM)");
  // (T1): p = dF0 sM / FM - 2 >= 0, with the tolerance of TMeasyCurve::validate.
  const double bound = 2.0 * c.maximum / c.slip_at_maximum;
  if (!(c.initial_slope >= bound * (1.0 - 1e-12)))
    j["initial_slope_N"].fail("a number >= 2 maximum_N / slip_at_maximum = " + massless::detail::number(bound) +
                              " (dF0 >= 2 FM / sM, docs/theory/massless.md (T1))");
  return c;
}

inline massless::TMeasyLoadPoint read_tmeasy_load_point(const JsonReader& j, int nMz) {
  j.only_keys({"longitudinal", "lateral", "trail", "contact_length_m"});
  massless::TMeasyLoadPoint p;
  p.x = read_tmeasy_curve(j["longitudinal"]);
  p.y = read_tmeasy_curve(j["lateral"]);
  const JsonReader t = j["trail"];
  t.only_keys({"ratio_at_zero", "slip_at_zero_trail", "slip_at_vanishing"});
  p.trail.ratio_at_zero = t["ratio_at_zero"].non_negative("(n/L)_0");
  p.trail.slip_at_zero_trail = t["slip_at_zero_trail"].positive("s_Q^0");
  if (nMz == 1 || t.has("slip_at_vanishing")) {
    p.trail.slip_at_vanishing = t["slip_at_vanishing"].number();
    if (nMz == 1 && !(p.trail.slip_at_vanishing >= p.trail.slip_at_zero_trail))
      t["slip_at_vanishing"].fail("a number >= slip_at_zero_trail = " +
                                  massless::detail::number(p.trail.slip_at_zero_trail) + " (s_Q^E >= s_Q^0, nMz = 1)");
  }
  p.contact_length = j["contact_length_m"].positive("contact length L");
  return p;
}

/// sG_x, sG_y: optional, both 0 (Rill's factors) or both > 0.
inline std::pair<double, double> read_slip_normalization(const JsonReader& root) {
  const double x = root.has("sG_x") ? root["sG_x"].non_negative() : 0.0;
  const double y = root.has("sG_y") ? root["sG_y"].non_negative() : 0.0;
  if ((x == 0.0) == (y == 0.0)) return {x, y};
  const char* zero = x == 0.0 ? "sG_x" : "sG_y";
  const std::string other = x == 0.0 ? "sG_y = " + massless::detail::number(y) : "sG_x = " + massless::detail::number(x);
  const std::string expected = "a number > 0, since " + other + " is given (sG_x, sG_y both > 0, or both 0 for Rill's "
                               "normalisation (T4))";
  if (root.has(zero)) root[zero].fail(expected);
  throw FileError(root.file(), zero, "(missing)", expected);
}

inline massless::VerticalProperties read_vertical(const JsonReader& j) {
  j.only_keys({"R0_m", "Kz_N_per_m", "Dz_N_s_per_m", "effective_radius_loads_N", "effective_radius_m"});
  massless::VerticalProperties v;
  v.unloaded_radius = j["R0_m"].positive("unloaded radius");
  v.vertical_stiffness = j["Kz_N_per_m"].positive("vertical stiffness");
  v.vertical_damping = j["Dz_N_s_per_m"].non_negative("vertical damping");
  const JsonReader loads = j["effective_radius_loads_N"];
  v.rolling_radius_loads = massless_numbers(loads, 1);
  for (std::size_t k = 0; k < v.rolling_radius_loads.size(); ++k)
    if (!(v.rolling_radius_loads[k] > 0.0) || (k > 0 && !(v.rolling_radius_loads[k] > v.rolling_radius_loads[k - 1])))
      loads[k].fail("ascending loads > 0");
  const JsonReader radii = j["effective_radius_m"];
  v.rolling_radius = massless_numbers(radii, 0);
  if (v.rolling_radius.size() != v.rolling_radius_loads.size())
    radii.fail("an array of " + std::to_string(v.rolling_radius_loads.size()) +
               " numbers (one per entry of effective_radius_loads_N)");
  for (std::size_t k = 0; k < v.rolling_radius.size(); ++k)
    if (!(v.rolling_radius[k] > 0.0)) radii[k].fail("a radius > 0");
  validated(j, [&] { v.validate(); });
  return v;
}

} // namespace detail

/// The document of a massless model file (docs/file-formats.md, "Massless model files").
/// \throws ArgumentError for an invalid model or vertical properties (nothing invalid is written)
inline nlohmann::ordered_json massless_model_json(const MasslessModelFile& content) {
  content.vertical.validate();
  nlohmann::ordered_json j;
  j["model"] = massless_model_name(content.kind());
  j["tire"] = content.tire;
  if (!content.source.empty()) j["source"] = content.source;
  nlohmann::ordered_json& v = j["vertical"];
  v["R0_m"] = content.vertical.unloaded_radius;
  v["Kz_N_per_m"] = content.vertical.vertical_stiffness;
  v["Dz_N_s_per_m"] = content.vertical.vertical_damping;
  v["effective_radius_loads_N"] = content.vertical.rolling_radius_loads;
  v["effective_radius_m"] = content.vertical.rolling_radius;
  if (const auto* p = std::get_if<massless::TMeasyParameters>(&content.model)) {
    p->validate();
    j["rated_load_N"] = p->rated_load;
    j["nMz"] = p->nMz;
    j["sG_x"] = p->sG_x;
    j["sG_y"] = p->sG_y;
    j["rated"] = detail::tmeasy_load_point_json(p->rated);
    j["doubled"] = detail::tmeasy_load_point_json(p->doubled);
  } else {
    const massless::TabularModel& m = std::get<massless::TabularModel>(content.model);
    m.validate();
    j["sG_x"] = m.sG_x;
    j["sG_y"] = m.sG_y;
    nlohmann::ordered_json& curves = j["curves"] = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < m.loads.size(); ++k) {
      nlohmann::ordered_json c;
      c["load_N"] = m.loads[k];
      c["Fx"] = detail::tabular_curve_json(m.Fx[k], "sx", "values_N");
      c["Fy"] = detail::tabular_curve_json(m.Fy[k], "sy", "values_N");
      c["Mz"] = detail::tabular_curve_json(m.Mz[k], "sy", "values_Nm");
      curves.push_back(std::move(c));
    }
  }
  return j;
}

/// Writes a massless model file (overwriting `file`).
/// \throws ArgumentError for an invalid model; FileError when the file cannot be written
inline void write_massless_model(const std::string& file, const MasslessModelFile& content) {
  const nlohmann::ordered_json document = massless_model_json(content);
  std::ofstream out(file);
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file");
  out << document.dump(2) << '\n';
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file (writing failed)");
}

/// Reads a massless model file.
/// \throws FileError naming the file, the key, the value and what was expected: a missing or
///         unreadable file, invalid JSON, an unknown "model", a missing key or one of the wrong
///         type, an unknown key, a value out of range (the conditions of the models' validate())
inline MasslessModelFile read_massless_model(const std::string& file) {
  const nlohmann::json document = parse_json_file(file);
  const JsonReader root(document, file);
  if (!document.is_object()) root.fail("an object (a massless model file)");
  const JsonReader kind = root["model"];
  const std::string name = kind.string();
  MasslessModelFile out;
  if (name == "tmeasy") {
    root.only_keys({"model", "tire", "source", "vertical", "rated_load_N", "nMz", "sG_x", "sG_y", "rated", "doubled"});
  } else if (name == "tabular") {
    root.only_keys({"model", "tire", "source", "vertical", "sG_x", "sG_y", "curves"});
  } else {
    kind.fail("\"tmeasy\" or \"tabular\"");
  }
  out.tire = root["tire"].string();
  if (root.has("source")) out.source = root["source"].string();
  out.vertical = detail::read_vertical(root["vertical"]);
  const auto [sG_x, sG_y] = detail::read_slip_normalization(root);

  if (name == "tmeasy") {
    massless::TMeasyParameters p;
    p.rated_load = root["rated_load_N"].positive("rated load F_N");
    p.nMz = static_cast<int>(root["nMz"].integer_in(1, 2, "1: Rill's trail law, 2: the specification's"));
    p.sG_x = sG_x;
    p.sG_y = sG_y;
    p.rated = detail::read_tmeasy_load_point(root["rated"], p.nMz);
    p.doubled = detail::read_tmeasy_load_point(root["doubled"], p.nMz);
    detail::validated(root, [&] { p.validate(); });
    out.model = std::move(p);
    return out;
  }

  massless::TabularModel m;
  m.sG_x = sG_x;
  m.sG_y = sG_y;
  const JsonReader curves = root["curves"];
  const std::vector<JsonReader> entries = curves.array(1);
  const bool automatic = sG_x == 0.0;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const JsonReader& e = entries[k];
    e.only_keys({"load_N", "Fx", "Fy", "Mz"});
    const double load = e["load_N"].positive("load");
    if (k > 0 && !(load > m.loads.back()))
      e["load_N"].fail("a load > curves[" + std::to_string(k - 1) + "].load_N = " + massless::detail::number(m.loads.back()) +
                       " (loads ascending)");
    const std::string at = " at load " + massless::detail::number(load) + " N";
    m.loads.push_back(load);
    m.Fx.push_back(detail::read_tabular_curve(e["Fx"], "sx", "values_N", "Fx(s_x)" + at));
    m.Fy.push_back(detail::read_tabular_curve(e["Fy"], "sy", "values_N", "Fy(s_y)" + at));
    m.Mz.push_back(detail::read_tabular_curve(e["Mz"], "sy", "values_Nm", "Mz(s_y)" + at));
    // Rill's normalisation (T4) needs a rising force curve (TabularModel::validate).
    if (automatic)
      for (const auto& [curve, key] : {std::pair{&m.Fx.back(), "Fx"}, std::pair{&m.Fy.back(), "Fy"}})
        if (!(curve->initial_slope() > 0.0 && curve->maximum() > 0.0))
          e[key].fail("a curve with a positive initial slope and maximum above its value at zero slip (Rill's "
                      "normalisation (T4)), or set sG_x, sG_y");
  }
  detail::validated(root, [&] { m.validate(); });
  out.model = std::move(m);
  return out;
}

} // namespace fetire::io
