#pragma once
/// \file
/// Properties of the tire's shell that follow from its description and mesh: the laminate
/// of every material zone, the shell mass and its distribution over the zones.

#include <cstddef>
#include <string>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/description/tire_description.hpp"
#include "fetire/material/laminate.hpp"
#include "fetire/material/zone_material.hpp"
#include "fetire/mesh/tire_mesh.hpp"

namespace fetire {

/// The section properties (ABD, shear, mass moments) of each material zone, in zone order:
/// the one place the tire takes its material (material/concepts.hpp).
/// \throws ArgumentError naming the zone when its layer stack or given stiffness is invalid.
inline std::vector<material::Laminate> zone_laminates(const TireDescription& tire) {
  std::vector<material::Laminate> laminates;
  laminates.reserve(tire.zones.size());
  for (const auto& zone : tire.zones) {
    try {
      laminates.push_back(material::section_properties(zone.material));
    } catch (const ArgumentError& e) {
      throw ArgumentError("material zone '" + zone.name + "': " + e.what());
    }
  }
  return laminates;
}

/// Shell mass of each zone: the sum over its elements of area x mass per area, kg.
inline std::vector<double> zone_masses(const mesh::TireMesh& mesh, const std::vector<material::Laminate>& laminates) {
  std::vector<double> mass(laminates.size(), 0.0);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const std::size_t zone = mesh.element_zone[e];
    require_argument(zone < laminates.size(), "element zone", zone, "a zone index below " + std::to_string(laminates.size()));
    mass[zone] += mesh.segment_shapes[mesh.element_segment(e)].area * laminates[zone].mass_per_area;
  }
  return mass;
}

/// Total shell (tire) mass, kg.
inline double shell_mass(const mesh::TireMesh& mesh, const std::vector<material::Laminate>& laminates) {
  double total = 0.0;
  for (double m : zone_masses(mesh, laminates)) total += m;
  return total;
}

/// The mesh a description asks for.
inline mesh::TireMesh tire_mesh(const TireDescription& tire) {
  return mesh::revolve(tire.profile, tire.mesh.segments, tire.mesh.sections);
}

} // namespace fetire
