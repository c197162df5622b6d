#pragma once
/// \file
/// Where the bristles are (33.2.5, 33.3.3.2, 33.3.5): on each element, an (n_x + 1) x (n_y + 1)
/// grid of roots at the centres of equal cells of the element's bilinear coordinates
/// (xi along the circumference a->b, eta along the profile a->d), so that the bristles of
/// neighbouring elements never coincide; each stands for the element's area over the grid
/// size (33.3.9; exact for a parallelogram, the cells of a trapezoid differ slightly). A bristle points along the element's outward normal and reaches the tread's
/// contact curve revolved about the wheel axis; it exists only where that line meets the
/// contact surface within the curve's lateral extent, and not in a groove of the tread
/// pattern.
///
/// Each bristle stands for the tread rubber between the initial curve (the breaker) and the
/// contact curve along its line, of thickness h, on the area per bristle A = element area /
/// ((n_x + 1)(n_y + 1)) (the manual's "theoretical number of bristles", 33.3.9):
/// k_n = E A / h, and k_tau = G A / h with G = E / 3 (rubber is nearly incompressible);
/// d_n = d_tau = the contact damping (33.3.5). docs/theory/contact.md.
///
/// Bristles of the same profile segment and lateral row lie (to a fraction of a millimetre on
/// the shoulders) on one circle of the undeformed tire: their tread ribbon (33.4.8, wear).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fetire/contact/concepts.hpp"
#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/description/tire_description.hpp"
#include "fetire/mesh/tire_mesh.hpp"

namespace fetire::contact {

/// One bristle: root on an element, undeformed length and stiffness.
struct Bristle {
  std::uint32_t element = 0;  ///< element index (tire mesh)
  std::uint32_t ribbon = 0;   ///< tread ribbon (one circle of the undeformed tread)
  double xi = 0.0, eta = 0.0; ///< bilinear coordinates of the root on the element, in (0, 1)
  double free_length = 0.0;   ///< root to tip along the normal in the undeformed tire, m
  double tread_thickness = 0.0; ///< tread rubber along the bristle (initial to contact curve), m
  double lateral_position = 0.0; ///< the tip's abscissa on the contact curve, m
  BristleStiffness stiffness;
};

/// The bristles of a tire, grouped by element.
struct BristleLayout {
  std::size_t nx = 0, ny = 0;  ///< grid per element: (nx + 1) x (ny + 1) positions
  std::vector<Bristle> bristles;
  /// Bristles of element e are [element_first[e], element_first[e + 1]).
  std::vector<std::uint32_t> element_first;
  /// Area per bristle of each element: element area / ((nx + 1)(ny + 1)), m^2 (pressures).
  std::vector<double> area_per_bristle;
  /// Lateral position (contact-curve abscissa) of each ribbon, m.
  std::vector<double> ribbon_lateral_position;

  std::size_t size() const { return bristles.size(); }
  std::size_t element_bristle_count(std::size_t e) const { return element_first[e + 1] - element_first[e]; }
};

namespace detail {

/// Height of a tread curve (upward from the contact curve's centre, 33.3.3.2) at abscissa
/// y by linear interpolation; false outside the curve's extent.
inline bool curve_height(const std::vector<Vector2>& curve, double y, double& height) {
  if (y < curve.front().x() || y > curve.back().x()) return false;
  const auto upper = std::upper_bound(curve.begin(), curve.end(), y,
                                      [](double value, const Vector2& point) { return value < point.x(); });
  if (upper == curve.end()) {
    height = curve.back().y();
    return true;
  }
  const Vector2& b = *upper;
  const Vector2& a = *(upper - 1);
  const double s = (y - a.x()) / (b.x() - a.x());
  height = a.y() + s * (b.y() - a.y());
  return true;
}

/// Distance s > 0 along root + s normal to the surface of revolution of a tread curve
/// (radius = overall radius - curve height); false if the line misses it within
/// `search_length`. The radius is about the wheel axis Y.
inline bool distance_to_tread_surface(const Vector3& root, const Vector3& normal, const std::vector<Vector2>& curve,
                                      double overall_radius, double search_length, double& distance) {
  const auto gap = [&](double s, bool& inside) {
    const Vector3 p = root + s * normal;
    double height = 0.0;
    inside = curve_height(curve, p.y(), height);
    return std::hypot(p.x(), p.z()) - (overall_radius - height);  // < 0 below the surface
  };
  constexpr int samples = 400;
  bool inside_before = false;
  double s_before = 0.0, gap_before = gap(0.0, inside_before);
  for (int k = 1; k <= samples; ++k) {
    const double s = search_length * k / samples;
    bool inside = false;
    const double value = gap(s, inside);
    if (inside && inside_before && gap_before < 0.0 && value >= 0.0) {
      double low = s_before, high = s;
      for (int iteration = 0; iteration < 60; ++iteration) {
        const double middle = 0.5 * (low + high);
        bool inside_middle = false;
        (gap(middle, inside_middle) < 0.0 ? low : high) = middle;
      }
      distance = 0.5 * (low + high);
      return true;
    }
    s_before = s;
    gap_before = value;
    inside_before = inside;
  }
  return false;
}

/// Even-odd test of point (lateral, circumferential) in a closed polygon.
inline bool inside_polygon(const std::vector<Vector2>& polygon, const Vector2& point) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vector2& a = polygon[i];
    const Vector2& b = polygon[j];
    if ((a.y() > point.y()) != (b.y() > point.y()) &&
        point.x() < a.x() + (point.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  }
  return inside;
}

/// True if the tip at lateral position y and circumferential arc length s (on the overall
/// radius, from section 0) lies in a groove of the tread pattern.
inline bool in_groove(const TreadPattern& pattern, double y, double s, double overall_radius) {
  if (pattern.style == TreadPattern::Style::circumferential) {
    if (pattern.ribs.empty()) return false;  // no pattern: a slick tread
    for (const Vector2& rib : pattern.ribs)
      if (y >= rib.x() && y <= rib.y()) return false;
    return true;
  }
  const double period = 2.0 * pi * overall_radius / static_cast<double>(pattern.instances);
  double within = std::fmod(s, period);
  if (within < 0.0) within += period;
  for (const auto& polygon : pattern.groove_polygons)
    if (inside_polygon(polygon, Vector2(y, within))) return true;
  return false;
}

} // namespace detail

/// Bilinear shape functions at (xi, eta) for nodes a (0,0), b (1,0), c (1,1), d (0,1).
inline std::array<double, 4> bilinear_weights(double xi, double eta) {
  return {(1.0 - xi) * (1.0 - eta), xi * (1.0 - eta), xi * eta, (1.0 - xi) * eta};
}

/// Lays out the bristles of a tire mesh from its tread and contact parameters.
/// \throws ArgumentError when no bristle reaches the contact curve, or a bristle's tread
///         thickness is not positive (the initial curve outside the contact curve)
inline BristleLayout make_bristle_layout(const mesh::TireMesh& mesh, const Tread& tread,
                                         const ContactParameters& contact) {
  require_argument(contact.nx >= 1 && contact.ny >= 1, "contact.nx, ny", std::min(contact.nx, contact.ny),
                   ">= 1 bristle rows per element in each direction");
  require_argument(contact.tread_young_modulus > 0.0, "contact.tread_young_modulus [Pa]", contact.tread_young_modulus,
                   "> 0");
  require_argument(tread.contact_curve.size() >= 2 && tread.initial_curve.size() >= 2, "tread curves (points)",
                   std::min(tread.contact_curve.size(), tread.initial_curve.size()), ">= 2 points each");
  require_argument(tread.pattern.style != TreadPattern::Style::periodic || tread.pattern.instances >= 1,
                   "tread.pattern.instances", tread.pattern.instances, ">= 1 for a periodic pattern");
  BristleLayout layout;
  layout.nx = contact.nx;
  layout.ny = contact.ny;
  const double overall_radius = 0.5 * tread.overall_diameter;
  const std::size_t per_element = (contact.nx + 1) * (contact.ny + 1);

  // The bristles of segment j in section 0; every other section is the same turned by its
  // angle, except for the grooves of a periodic pattern.
  struct SegmentBristle {
    double xi, eta, free_length, tread_thickness, lateral_position, angle;
    std::uint32_t ribbon;
  };
  std::vector<std::vector<SegmentBristle>> segment_bristles(mesh.segment_count);
  std::uint32_t ribbons = 0;
  for (std::size_t j = 0; j < mesh.segment_count; ++j) {
    const auto& nodes = mesh.elements[mesh.element_index(0, j)];
    const Vector3 normal = mesh.segment_shapes[j].frame_section0.col(2);
    for (std::size_t row = 0; row <= contact.ny; ++row) {
      bool row_has_bristle = false;
      for (std::size_t column = 0; column <= contact.nx; ++column) {
        const double xi = (static_cast<double>(column) + 0.5) / static_cast<double>(contact.nx + 1);
        const double eta = (static_cast<double>(row) + 0.5) / static_cast<double>(contact.ny + 1);
        const auto weights = bilinear_weights(xi, eta);
        Vector3 root = Vector3::Zero();
        for (int a = 0; a < 4; ++a) root += weights[a] * mesh.node_positions[nodes[a]];
        double free_length = 0.0, to_initial = 0.0;
        if (!detail::distance_to_tread_surface(root, normal, tread.contact_curve, overall_radius,
                                               0.25 * overall_radius, free_length))
          continue;
        const Vector3 tip = root + free_length * normal;
        double contact_height = 0.0, initial_height = 0.0;
        detail::curve_height(tread.contact_curve, tip.y(), contact_height);
        if (detail::curve_height(tread.initial_curve, tip.y(), initial_height))
          require_argument(initial_height > contact_height,
                           "tread initial curve at lateral position " + std::to_string(tip.y()) + " m [m above the contact curve]",
                           initial_height - contact_height, "> 0 (the initial curve must lie inside the contact curve)");
        if (!detail::distance_to_tread_surface(root, normal, tread.initial_curve, overall_radius, free_length,
                                               to_initial))
          to_initial = 0.0;  // the breaker curve lies below the root: the whole length is tread
        const double thickness = free_length - to_initial;
        require_argument(thickness > 1e-6, "tread thickness along a bristle of profile segment " + std::to_string(j) + " [m]",
                         thickness, "> 0 (the initial curve must lie inside the contact curve)");
        segment_bristles[j].push_back(
            {xi, eta, free_length, thickness, tip.y(), std::atan2(tip.x(), tip.z()), ribbons});
        row_has_bristle = true;
      }
      if (row_has_bristle) {
        ++ribbons;
        layout.ribbon_lateral_position.push_back(segment_bristles[j].back().lateral_position);
      }
    }
  }

  layout.element_first.assign(mesh.element_count() + 1, 0);
  layout.area_per_bristle.resize(mesh.element_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const std::size_t j = mesh.element_segment(e);
    const double section_angle = mesh.section_angle_step() * static_cast<double>(mesh.element_section(e));
    const double area = mesh.segment_shapes[j].area / static_cast<double>(per_element);
    layout.area_per_bristle[e] = area;
    layout.element_first[e] = static_cast<std::uint32_t>(layout.bristles.size());
    for (const SegmentBristle& b : segment_bristles[j]) {
      const double arc = (section_angle + b.angle) * overall_radius;
      if (detail::in_groove(tread.pattern, b.lateral_position, arc, overall_radius)) continue;
      Bristle bristle;
      bristle.element = static_cast<std::uint32_t>(e);
      bristle.ribbon = b.ribbon;
      bristle.xi = b.xi;
      bristle.eta = b.eta;
      bristle.free_length = b.free_length;
      bristle.tread_thickness = b.tread_thickness;
      bristle.lateral_position = b.lateral_position;
      bristle.stiffness.normal_stiffness = contact.tread_young_modulus * area / b.tread_thickness;
      bristle.stiffness.shear_stiffness = bristle.stiffness.normal_stiffness / 3.0;
      bristle.stiffness.normal_damping = contact.contact_damping;
      bristle.stiffness.shear_damping = contact.contact_damping;
      layout.bristles.push_back(bristle);
    }
  }
  layout.element_first[mesh.element_count()] = static_cast<std::uint32_t>(layout.bristles.size());
  require_argument(!layout.bristles.empty(), "bristles", 0,
                   "at least one: no element's normal meets the tread contact curve (check overall_diameter_m and "
                   "contact_curve_m against the profile)");
  return layout;
}

} // namespace fetire::contact
