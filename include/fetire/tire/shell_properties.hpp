#pragma once
/// \file
/// Properties of the tire's shell that follow from its description and mesh: the laminate
/// of every material zone, the shell mass and its distribution over the zones.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/description/tire_description.hpp"
#include "fetire/material/laminate.hpp"
#include "fetire/mesh/tire_mesh.hpp"

namespace fetire {

/// The laminate (ABD, shear, mass moments) of each material zone, in zone order.
/// \throws ArgumentError naming the zone when a stack is invalid.
inline std::vector<material::Laminate> zone_laminates(const TireDescription& tire) {
  std::vector<material::Laminate> laminates;
  laminates.reserve(tire.zones.size());
  for (const auto& zone : tire.zones) {
    try {
      laminates.push_back(material::laminate(std::span<const material::Layer>(zone.layers), zone.reference_from_inner_face));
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
