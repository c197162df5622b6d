#pragma once
/// \file
/// Everything that describes one tire, as read from a tire file (docs/file-formats.md):
/// profile and material zones, tread, contact, damping, FE options, pressure, rim, mesh
/// sizes. Plain data in SI units; the model built from it (mesh, laminates) is elsewhere.
/// It sits below the tire and the contact, which both read it (docs/architecture.md).

#include <cstddef>
#include <string>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/material/zone_material.hpp"
#include "fetire/mesh/profile.hpp"

namespace fetire {

/// A material zone of the profile: its name and its material, either a layer stack (the
/// tire file's `layers`, about a reference surface `reference_from_inner_face_m` from the
/// inner face) or a given stiffness (`section_stiffness`) about the shell reference surface
/// (the profile). The shell reads it through material::section_properties()
/// (material/concepts.hpp, the material seam).
struct MaterialZone {
  std::string name;
  material::ZoneMaterialModel material;
};

/// Groove pattern of the tread (33.3.3.2, Figures 33.42-33.44).
struct TreadPattern {
  enum class Style {
    circumferential, ///< first style: ribs running all round, grooves between them
    periodic         ///< second style: a pattern period repeated `instances` times round the tire
  };
  Style style = Style::circumferential;
  /// First style: lateral intervals [from, to] of tread material (ribs) on the contact
  /// curve's abscissa, m; the gaps between them are grooves.
  std::vector<Vector2> ribs;
  /// Second style: number of pattern periods round the circumference (0 for the first style).
  std::size_t instances = 0;
  /// Second style: groove outlines in one period, closed polygons of points
  /// (lateral m, circumferential m from the period's start, 0 <= s < period length).
  std::vector<std::vector<Vector2>> groove_polygons;
};

/// Tread geometry (33.3.3.2): curves in (lateral, upward from the contact curve's centre), m.
struct Tread {
  std::vector<Vector2> contact_curve;  ///< outer tread surface; abscissa increasing
  std::vector<Vector2> initial_curve;  ///< boundary of the breaker (lower end of the tread rubber); above the contact curve
  double overall_diameter = 0;         ///< diameter of the contact curve's centre point at zero pressure, m
  TreadPattern pattern;
};

/// Brush contact parameters (33.3.5, Figure 33.47; laws (33.5)-(33.7)).
struct ContactParameters {
  double tread_young_modulus = 0;   ///< Pa
  double contact_damping = 0;       ///< d_n = d_tau per bristle, N s/m
  double f0 = 0;                    ///< static friction coefficient
  double f_inf = 0;                 ///< friction coefficient at large sliding velocity
  double v_stribeck = 0;            ///< Stribeck velocity, m/s
  double stribeck_exponent = 1;     ///< delta of (33.7), in [0.5, 1]
  std::size_t nx = 0, ny = 0;       ///< bristle rows per element, longitudinal and lateral
};

/// Internal damping of the elements (33.1, 33.3.4).
struct DampingParameters {
  double beta = 0;                  ///< stiffness-proportional damping factor, s
  double modal_damping_ratio = 0;   ///< delta of (33.1), as a fraction (the manual's % / 100)
};

/// Finite-element options (33.3.4).
struct FeOptions {
  double error_tolerance = 0;              ///< tolerance of the element's Craig-Bampton solve (33.2)
  double drilling_frequency = 0;           ///< drilling DOF fictitious frequency, Hz
  double drilling_stiffness_factor = 0;    ///< drilling DOF stiffness factor
  double rotational_accuracy_weight = 1;   ///< accuracy weight for rotational DOFs, [0.01, 1]
};

/// The rigid rim: mass and central principal moments of inertia in the rim frame.
struct RimParameters {
  double mass = 0;                 ///< kg
  Vector3 inertia = Vector3::Zero(); ///< (Ixx, Iyy, Izz) about the wheel centre, kg m^2; Y is the spin axis
};

/// Mesh sizes (33.2.4).
struct MeshSizes {
  std::size_t segments = 0;   ///< n_s, along the profile
  std::size_t sections = 0;   ///< n_alpha, round the wheel
};

/// A tire as read from its file.
struct TireDescription {
  std::string name;
  std::string source_file;              ///< where it was read from, for messages
  std::vector<MaterialZone> zones;       ///< in alphabetical order of their names (as JSON objects are read)
  mesh::Profile profile;                ///< pieces refer to zones by index
  Tread tread;
  ContactParameters contact;
  DampingParameters damping;
  FeOptions fe_options;
  double inflation_pressure = 0;        ///< gauge pressure, Pa
  RimParameters rim;
  MeshSizes mesh;

  /// Index of the zone called `zone_name`. \throws ArgumentError when there is none.
  std::size_t zone_index(const std::string& zone_name) const {
    for (std::size_t k = 0; k < zones.size(); ++k)
      if (zones[k].name == zone_name) return k;
    throw ArgumentError("tire '" + name + "' has no material zone '" + zone_name + "'");
  }
};

} // namespace fetire
