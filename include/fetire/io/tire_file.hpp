#pragma once
/// \file
/// Reads a JSON tire file (schema: docs/file-formats.md, "Tire file") into a
/// TireDescription. Every problem is a FileError naming the file, the key path, the value
/// and what was expected; nothing is defaulted silently (optional keys and their defaults
/// are listed in the schema). A zone's material is a layer stack (`layers`) or a given
/// stiffness (`section_stiffness`); section_stiffness_json() writes the latter.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/description/tire_description.hpp"
#include "fetire/io/json_reader.hpp"
#include "fetire/material/given_stiffness.hpp"
#include "fetire/material/layer.hpp"
#include "fetire/material/layer_stack.hpp"
#include "fetire/mesh/profile.hpp"

namespace fetire::io {

namespace detail {

inline constexpr double degree = pi / 180.0;
inline constexpr auto unbounded = std::numeric_limits<double>::infinity();

inline double poisson_ratio(const JsonReader& r) {
  const double nu = r.number_in(-1.0, 0.5, "Poisson ratio, -1 < nu <= 0.5");
  if (nu <= -1.0) r.fail("a Poisson ratio -1 < nu <= 0.5");
  return nu;
}

inline material::RubberLayer read_rubber_layer(const JsonReader& r, const std::string& name) {
  r.only_keys({"type", "name", "thickness_m", "young_modulus_Pa", "poisson_ratio", "density_kg_per_m3"});
  material::RubberLayer layer;
  layer.name = name;
  layer.thickness = r["thickness_m"].positive("layer thickness, m");
  layer.young_modulus = r["young_modulus_Pa"].positive("Young's modulus, Pa");
  layer.poisson_ratio = poisson_ratio(r["poisson_ratio"]);
  layer.density = r["density_kg_per_m3"].positive("density, kg/m^3");
  return layer;
}

inline material::Micromechanics read_micromechanics(const JsonReader& r) {
  const std::string rule = r.string();
  if (rule == "halpin-tsai") return material::Micromechanics::halpin_tsai;
  if (rule == "gough-tangorra") return material::Micromechanics::gough_tangorra;
  r.fail("\"halpin-tsai\" or \"gough-tangorra\"");
}

inline material::CordRubberPly read_cord_ply(const JsonReader& r, const std::string& name) {
  r.only_keys({"type", "name", "thickness_m", "angle_deg", "micromechanics", "cord", "rubber"});
  material::CordRubberPly ply;
  ply.name = name;
  ply.thickness = r["thickness_m"].positive("ply thickness, m");
  ply.angle = r["angle_deg"].number_in(-180.0, 180.0, "cord angle from the circumferential direction, deg") * degree;
  if (r.has("micromechanics")) ply.rule = read_micromechanics(r["micromechanics"]);
  const auto cord = r["cord"];
  cord.only_keys({"young_modulus_Pa", "poisson_ratio", "diameter_m", "density_kg_per_m3", "ends_per_m"});
  ply.cord.young_modulus = cord["young_modulus_Pa"].positive("cord Young's modulus, Pa");
  ply.cord.poisson_ratio = poisson_ratio(cord["poisson_ratio"]);
  ply.cord.diameter = cord["diameter_m"].positive("cord diameter, m");
  ply.cord.density = cord["density_kg_per_m3"].positive("cord density, kg/m^3");
  ply.cord.ends_per_metre = cord["ends_per_m"].positive("cords per metre of ply width");
  const auto rubber = r["rubber"];
  rubber.only_keys({"young_modulus_Pa", "poisson_ratio", "density_kg_per_m3"});
  ply.rubber_young_modulus = rubber["young_modulus_Pa"].positive("rubber Young's modulus, Pa");
  ply.rubber_poisson_ratio = poisson_ratio(rubber["poisson_ratio"]);
  ply.rubber_density = rubber["density_kg_per_m3"].positive("rubber density, kg/m^3");
  try {
    (void)material::cord_volume_fraction(ply);
  } catch (const ArgumentError& e) {
    throw FileError(r.file(), r.key() + ".cord", r["cord"].shown(), std::string("cords that fit in the ply: ") + e.what());
  }
  return ply;
}

inline material::OrthotropicPly read_orthotropic_ply(const JsonReader& r, const std::string& name) {
  r.only_keys({"type", "name", "thickness_m", "angle_deg", "E1_Pa", "E2_Pa", "nu12", "G12_Pa", "G13_Pa", "G23_Pa",
               "density_kg_per_m3"});
  material::OrthotropicPly ply;
  ply.name = name;
  ply.thickness = r["thickness_m"].positive("ply thickness, m");
  ply.angle = r["angle_deg"].number_in(-180.0, 180.0, "fibre angle from the circumferential direction, deg") * degree;
  ply.E1 = r["E1_Pa"].positive("Pa");
  ply.E2 = r["E2_Pa"].positive("Pa");
  ply.nu12 = r["nu12"].number();
  ply.G12 = r["G12_Pa"].positive("Pa");
  ply.G13 = r["G13_Pa"].positive("Pa");
  ply.G23 = r["G23_Pa"].positive("Pa");
  ply.density = r["density_kg_per_m3"].positive("density, kg/m^3");
  // Positive definite plane-stress compliance needs nu12^2 < E1 / E2.
  if (!(ply.nu12 * ply.nu12 < ply.E1 / ply.E2)) r["nu12"].fail("|nu12| < sqrt(E1/E2) (positive definite stiffness)");
  return ply;
}

inline material::Layer read_layer(const JsonReader& r) {
  const std::string type = r["type"].string();
  const std::string name = r.has("name") ? r["name"].string() : r.key();
  if (type == "rubber") return read_rubber_layer(r, name);
  if (type == "cord_ply") return read_cord_ply(r, name);
  if (type == "orthotropic_ply") return read_orthotropic_ply(r, name);
  r["type"].fail("\"rubber\", \"cord_ply\" or \"orthotropic_ply\"");
}

/// A square matrix as the tire file writes it, row by row.
template <typename Derived>
nlohmann::json matrix_json(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

/// A square matrix of numbers written row by row, [[a00, a01, ...], [a10, ...], ...].
template <int N>
Eigen::Matrix<double, N, N> read_square_matrix(const JsonReader& r, const std::string& what) {
  const std::string n = std::to_string(N);
  if (!r.json().is_array() || r.json().size() != static_cast<std::size_t>(N))
    r.fail("a " + n + " x " + n + " matrix, " + n + " rows of " + n + " numbers [[...], ...] (" + what + ")");
  Eigen::Matrix<double, N, N> m;
  for (int i = 0; i < N; ++i) {
    const auto row = r[static_cast<std::size_t>(i)];
    if (!row.json().is_array() || row.json().size() != static_cast<std::size_t>(N))
      row.fail("a row of " + n + " numbers (" + what + ")");
    for (int j = 0; j < N; ++j) m(i, j) = row[static_cast<std::size_t>(j)].number();
  }
  return m;
}

/// Refuses an entry (i, j) that differs from (j, i) by more than the material's symmetry
/// tolerance of `scale` (material/given_stiffness.hpp), naming the entry above the diagonal.
template <int N>
void require_symmetric(const JsonReader& r, const Eigen::Matrix<double, N, N>& m, double scale) {
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j)
      if (!material::detail::symmetric_pair(m(i, j), m(j, i), scale)) {
        std::ostringstream tolerance;
        tolerance.precision(3);
        tolerance << material::detail::symmetry_tolerance * scale;
        const auto mirror = r[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)];
        r[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)].fail(
            "the value of " + mirror.key() + " (" + mirror.shown() + ") to within " + tolerance.str() +
            " (a symmetric matrix)");
      }
}

/// Refuses a diagonal entry <= 0 of a matrix that must be positive definite.
template <int N>
void require_positive_diagonal(const JsonReader& r, const Eigen::Matrix<double, N, N>& m, const std::string& what) {
  for (int k = 0; k < N; ++k)
    if (!(m(k, k) > 0.0))
      r[static_cast<std::size_t>(k)][static_cast<std::size_t>(k)].fail("a diagonal entry > 0 (" + what + ")");
}

/// A zone's given stiffness (`section_stiffness`): A, B, D, transverse shear, thickness and
/// the mass moments about the shell reference surface, checked as material::validate does.
inline material::GivenStiffness read_section_stiffness(const JsonReader& r) {
  r.only_keys({"A_N_per_m", "B_N", "D_N_m", "transverse_shear_N_per_m", "thickness_m", "mass_per_area_kg_per_m2",
               "first_mass_moment_per_area_kg_per_m", "rotary_inertia_per_area_kg"});
  namespace md = material::detail;
  material::GivenStiffness s;
  const auto a = r["A_N_per_m"], b = r["B_N"], d = r["D_N_m"], shear = r["transverse_shear_N_per_m"];
  s.A = read_square_matrix<3>(a, "extensional stiffness A, N/m, Voigt xx, yy, xy");
  s.B = read_square_matrix<3>(b, "coupling stiffness B, N, Voigt xx, yy, xy");
  s.D = read_square_matrix<3>(d, "bending stiffness D, N m, Voigt xx, yy, xy");
  s.transverse_shear = read_square_matrix<2>(shear, "transverse-shear stiffness, N/m, for gamma_xz, gamma_yz");
  require_symmetric(a, s.A, md::largest_entry(s.A));
  require_symmetric(d, s.D, md::largest_entry(s.D));
  require_symmetric(b, s.B, md::coupling_scale(s.A, s.D));
  require_symmetric(shear, s.transverse_shear, md::largest_entry(s.transverse_shear));
  require_positive_diagonal(a, s.A, "A of a positive definite [[A, B], [B, D]]");
  require_positive_diagonal(d, s.D, "D of a positive definite [[A, B], [B, D]]");
  require_positive_diagonal(shear, s.transverse_shear, "a positive definite transverse-shear stiffness");
  const double abd_eigenvalue = md::scaled_smallest_eigenvalue(md::section_matrix(s.A, s.B, s.D));
  if (!(abd_eigenvalue > 0.0))
    r.fail("a positive definite [[A, B], [B, D]] (its smallest eigenvalue scaled to unit diagonal is " +
           md::number_text(abd_eigenvalue) + ")");
  const double shear_eigenvalue = md::scaled_smallest_eigenvalue(Matrix2(s.transverse_shear));
  if (!(shear_eigenvalue > 0.0))
    shear.fail("a positive definite transverse-shear stiffness (its smallest eigenvalue scaled to unit diagonal is " +
               md::number_text(shear_eigenvalue) + ")");
  s.thickness = r["thickness_m"].positive("section thickness, m");
  s.mass_per_area = r["mass_per_area_kg_per_m2"].positive("mass per area, kg/m^2");
  const auto first_moment = r["first_mass_moment_per_area_kg_per_m"];
  s.first_mass_moment_per_area = first_moment.number();
  s.rotary_inertia_per_area = r["rotary_inertia_per_area_kg"].positive("rotary inertia per area about the reference surface, kg");
  if (!md::mass_spread_through_thickness(s.mass_per_area, s.first_mass_moment_per_area, s.rotary_inertia_per_area))
    first_moment.fail("first_mass_moment^2 < mass_per_area * rotary_inertia_per_area = " +
                      md::number_text(s.mass_per_area * s.rotary_inertia_per_area) +
                      " kg^2/m^2 (a mass spread through the thickness)");
  // The material's own check, so that the file and the API accept the same sections.
  try {
    material::validate(s);
  } catch (const ArgumentError& e) {
    r.fail(std::string("a section the material accepts: ") + e.what());
  }
  return s;
}

/// A zone's layers (`layers`, inner face first) and the reference surface in them.
inline material::LayerStack read_layer_stack(const JsonReader& r) {
  material::LayerStack stack;
  double thickness = 0.0;
  for (const auto& layer_reader : r["layers"].array(1)) {
    stack.layers.push_back(read_layer(layer_reader));
    thickness += material::layer_thickness(stack.layers.back());
  }
  stack.reference_from_inner_face =
      r["reference_from_inner_face_m"].number_in(0.0, thickness, "within the stack, 0 to its thickness in m");
  return stack;
}

inline std::vector<MaterialZone> read_zones(const JsonReader& r, std::map<std::string, std::size_t>& index) {
  std::vector<MaterialZone> zones;
  const auto members = r.members();
  if (members.empty()) r.fail("at least one material zone");
  const std::string models = "a layer stack ('layers' and 'reference_from_inner_face_m') or a given stiffness "
                             "('section_stiffness')";
  for (const auto& [name, zone_reader] : members) {
    zone_reader.only_keys({"layers", "reference_from_inner_face_m", "section_stiffness"});
    MaterialZone zone;
    zone.name = name;
    const bool layers = zone_reader.has("layers"), given = zone_reader.has("section_stiffness");
    if (layers && given) zone_reader.fail(models + ", not both");
    if (given) {
      if (zone_reader.has("reference_from_inner_face_m"))
        zone_reader["reference_from_inner_face_m"].fail(
            "no reference beside 'section_stiffness' (a given stiffness is about the shell reference surface, the "
            "profile; the key belongs to a layer stack)");
      zone.material = read_section_stiffness(zone_reader["section_stiffness"]);
    } else if (layers) {
      zone.material = read_layer_stack(zone_reader);
    } else {
      zone_reader.fail(models);
    }
    index[name] = zones.size();
    zones.push_back(std::move(zone));
  }
  return zones;
}

/// Checks a curve's abscissae increase strictly.
inline void require_increasing_abscissa(const JsonReader& r, const std::vector<Vector2>& points) {
  for (std::size_t k = 1; k < points.size(); ++k)
    if (!(points[k].x() > points[k - 1].x()))
      r[k].fail("abscissa greater than the previous point's (" + std::to_string(points[k - 1].x()) + " m): curves are monotonic in the lateral coordinate");
}

inline mesh::Profile read_profile(const JsonReader& r, const std::map<std::string, std::size_t>& zone_index) {
  mesh::Profile profile;
  for (const auto& piece_reader : r.array(1)) {
    piece_reader.only_keys({"zone", "points_m", "mesh_density"});
    mesh::ProfilePiece piece;
    const auto zone = piece_reader["zone"];
    const auto found = zone_index.find(zone.string());
    if (found == zone_index.end()) {
      std::string known;
      for (const auto& [name, k] : zone_index) known += (known.empty() ? "" : ", ") + name;
      zone.fail("one of the zones defined under 'zones' (" + known + ")");
    }
    piece.zone = found->second;
    const auto points_reader = piece_reader["points_m"];
    piece.points = points_reader.points2(2);
    for (std::size_t k = 0; k < piece.points.size(); ++k)
      if (!(piece.points[k][mesh::radial] > 0.0)) points_reader[k].fail("a point [y, r] with radius r > 0 m");
    if (piece_reader.has("mesh_density")) piece.mesh_density = piece_reader["mesh_density"].positive("relative segment density");
    if (!profile.pieces.empty() && (piece.points.front() - profile.pieces.back().points.back()).norm() > 1e-9)
      points_reader[0].fail("the last point of the previous piece (pieces join end to start)");
    profile.pieces.push_back(std::move(piece));
  }
  // Monotonic: no repeated point, no turning back on itself; then no self-intersection.
  std::vector<std::pair<std::size_t, std::size_t>> where; // (piece, point) of each joined point
  for (std::size_t p = 0; p < profile.pieces.size(); ++p)
    for (std::size_t k = p == 0 ? 0 : 1; k < profile.pieces[p].points.size(); ++k) where.emplace_back(p, k);
  const auto points = mesh::joined_points(profile);
  auto point_reader = [&](std::size_t n) { return r[where[n].first]["points_m"][where[n].second]; };
  for (std::size_t n = 1; n < points.size(); ++n) {
    const Vector2 step = points[n] - points[n - 1];
    if (step.norm() < 1e-9) point_reader(n).fail("a point distinct from the previous one (the profile must advance)");
    if (n >= 2) {
      const Vector2 previous = points[n - 1] - points[n - 2];
      if (step.dot(previous) < -0.5 * step.norm() * previous.norm())
        point_reader(n).fail("a profile that advances monotonically (it turns back by more than 120 degrees here)");
    }
  }
  if (const auto hit = mesh::find_self_intersection(points))
    point_reader(hit->second).fail("a profile that does not cross itself (the segment from this point touches the one from " +
                                   point_reader(hit->first).key() + ")");
  if (!(points.front()[mesh::axial] < points.back()[mesh::axial]))
    r.fail("a profile from the right bead (smaller y) to the left bead (larger y)");
  return profile;
}

inline TreadPattern read_pattern(const JsonReader& r, double contact_left, double contact_right) {
  TreadPattern pattern;
  const std::string style = r["style"].string();
  if (style == "circumferential") {
    r.only_keys({"style", "instances", "ribs_m"});
    pattern.style = TreadPattern::Style::circumferential;
    if (r.has("instances")) (void)r["instances"].integer_in(0, 0, "0 for the circumferential style");
    const auto ribs_reader = r["ribs_m"];
    double previous_end = -std::numeric_limits<double>::infinity();
    for (const auto& rib_reader : ribs_reader.array(1)) {
      const Vector2 rib = rib_reader.vector2();
      if (!(rib[0] < rib[1])) rib_reader.fail("an interval [from, to] with from < to, m");
      if (!(rib[0] >= previous_end)) rib_reader.fail("ribs in increasing lateral order, not overlapping");
      if (rib[0] < contact_left - 1e-12 || rib[1] > contact_right + 1e-12)
        rib_reader.fail("an interval within the contact curve's lateral extent [" + std::to_string(contact_left) + ", " +
                        std::to_string(contact_right) + "] m");
      previous_end = rib[1];
      pattern.ribs.push_back(rib);
    }
  } else if (style == "periodic") {
    r.only_keys({"style", "instances", "groove_polygons_m"});
    pattern.style = TreadPattern::Style::periodic;
    pattern.instances = r["instances"].integer_in(1, 100000, "pattern periods round the tire");
    for (const auto& polygon_reader : r["groove_polygons_m"].array(1)) {
      auto polygon = polygon_reader.points2(3);
      if (mesh::find_self_intersection(polygon)) polygon_reader.fail("a simple polygon (its edges cross)");
      pattern.groove_polygons.push_back(std::move(polygon));
    }
  } else {
    r["style"].fail("\"circumferential\" (first style) or \"periodic\" (second style)");
  }
  return pattern;
}

inline Tread read_tread(const JsonReader& r, const mesh::Profile& profile) {
  r.only_keys({"contact_curve_m", "initial_curve_m", "overall_diameter_m", "pattern"});
  Tread tread;
  const auto contact_reader = r["contact_curve_m"];
  tread.contact_curve = contact_reader.points2(2);
  require_increasing_abscissa(contact_reader, tread.contact_curve);
  const auto initial_reader = r["initial_curve_m"];
  tread.initial_curve = initial_reader.points2(2);
  require_increasing_abscissa(initial_reader, tread.initial_curve);
  tread.overall_diameter = r["overall_diameter_m"].positive("diameter of the contact curve's centre, m");
  double largest_radius = 0.0;
  for (const auto& point : mesh::joined_points(profile)) largest_radius = std::max(largest_radius, point[mesh::radial]);
  if (!(0.5 * tread.overall_diameter > largest_radius))
    r["overall_diameter_m"].fail("a diameter larger than the shell's, 2 x " + std::to_string(largest_radius) +
                                 " m (the tread lies outside the shell)");
  tread.pattern = read_pattern(r["pattern"], tread.contact_curve.front().x(), tread.contact_curve.back().x());
  return tread;
}

inline ContactParameters read_contact(const JsonReader& r) {
  r.only_keys({"tread_young_modulus_Pa", "contact_damping", "f0", "f_inf", "v_stribeck_m_per_s", "stribeck_exponent",
               "nx", "ny"});
  ContactParameters c;
  c.tread_young_modulus = r["tread_young_modulus_Pa"].positive("Pa");
  c.contact_damping = r["contact_damping"].non_negative("per-bristle damping d_n = d_tau, N s/m");
  c.f0 = r["f0"].non_negative("static friction coefficient");
  c.f_inf = r["f_inf"].non_negative("friction coefficient at large sliding velocity");
  c.v_stribeck = r["v_stribeck_m_per_s"].positive("Stribeck velocity, m/s");
  c.stribeck_exponent = r["stribeck_exponent"].number_in(0.5, 1.0, "Stribeck exponent delta of (33.7)");
  c.nx = r["nx"].integer_in(1, 100, "bristle rows per element, longitudinal");
  c.ny = r["ny"].integer_in(1, 100, "bristle rows per element, lateral");
  return c;
}

} // namespace detail

/// Reads a tire file. \throws FileError naming file, key, value and expectation.
inline TireDescription read_tire_file(const std::string& file) {
  using namespace detail;
  const nlohmann::json document = parse_json_file(file);
  const JsonReader top(document, file);
  top.only_keys({"format", "format_version", "name", "description", "inflation_pressure_Pa", "zones", "profile",
                 "tread", "contact", "damping", "fe_options", "rim", "mesh"});
  if (top["format"].string() != "fetire-tire") top["format"].fail("\"fetire-tire\"");
  (void)top["format_version"].integer_in(1, 1, "the tire-file format version this fetire reads");
  TireDescription tire;
  tire.source_file = file;
  tire.name = top["name"].string();
  std::map<std::string, std::size_t> zone_index;
  tire.zones = read_zones(top["zones"], zone_index);
  tire.profile = read_profile(top["profile"], zone_index);
  tire.tread = read_tread(top["tread"], tire.profile);
  tire.contact = read_contact(top["contact"]);

  const auto damping = top["damping"];
  damping.only_keys({"beta_s", "modal_damping_ratio"});
  tire.damping.beta = damping["beta_s"].non_negative("stiffness-proportional damping factor, s");
  tire.damping.modal_damping_ratio = damping["modal_damping_ratio"].non_negative("damping ratio delta as a fraction");

  const auto fe = top["fe_options"];
  fe.only_keys({"error_tolerance", "drilling_frequency_Hz", "drilling_stiffness_factor", "rotational_accuracy_weight"});
  tire.fe_options.error_tolerance = fe["error_tolerance"].positive("tolerance of the element solve (33.2)");
  tire.fe_options.drilling_frequency = fe["drilling_frequency_Hz"].positive("Hz");
  tire.fe_options.drilling_stiffness_factor = fe["drilling_stiffness_factor"].positive();
  tire.fe_options.rotational_accuracy_weight =
      fe["rotational_accuracy_weight"].number_in(0.01, 1.0, "the manual's range for the rotational accuracy weight");

  tire.inflation_pressure = top["inflation_pressure_Pa"].non_negative("gauge pressure, Pa");

  const auto rim = top["rim"];
  rim.only_keys({"mass_kg", "inertia_kg_m2"});
  tire.rim.mass = rim["mass_kg"].positive("kg");
  tire.rim.inertia = rim["inertia_kg_m2"].vector3();
  for (int k = 0; k < 3; ++k)
    if (!(tire.rim.inertia[k] > 0.0)) rim["inertia_kg_m2"][static_cast<std::size_t>(k)].fail("a principal moment of inertia > 0 kg m^2");
  const Vector3& I = tire.rim.inertia;
  if (I[0] + I[1] < I[2] || I[1] + I[2] < I[0] || I[0] + I[2] < I[1])
    rim["inertia_kg_m2"].fail("moments that satisfy the triangle inequality (a physical body)");

  const auto mesh_reader = top["mesh"];
  mesh_reader.only_keys({"n_s", "n_alpha"});
  tire.mesh.segments = mesh_reader["n_s"].integer_in(std::max<std::size_t>(2, tire.profile.pieces.size()), 100000,
                                                     "segments along the profile, at least one per profile piece");
  tire.mesh.sections = mesh_reader["n_alpha"].integer_in(3, 100000, "sections round the wheel, at least 3");
  return tire;
}

/// A given stiffness as the tire file's `section_stiffness` object (docs/file-formats.md,
/// "Given stiffness"), the counterpart of the reader: every number is written so that it reads
/// back exactly (nlohmann::json writes the shortest text that round-trips a double).
inline nlohmann::json section_stiffness_json(const material::GivenStiffness& s) {
  using detail::matrix_json;
  return {{"A_N_per_m", matrix_json(s.A)},
          {"B_N", matrix_json(s.B)},
          {"D_N_m", matrix_json(s.D)},
          {"transverse_shear_N_per_m", matrix_json(s.transverse_shear)},
          {"thickness_m", s.thickness},
          {"mass_per_area_kg_per_m2", s.mass_per_area},
          {"first_mass_moment_per_area_kg_per_m", s.first_mass_moment_per_area},
          {"rotary_inertia_per_area_kg", s.rotary_inertia_per_area}};
}

} // namespace fetire::io
