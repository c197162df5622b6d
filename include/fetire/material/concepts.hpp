#pragma once
/// \file
/// The material seam: what a material zone gives the shell. The shell (every element of a
/// zone's profile segments) reads one thing from a zone's material, its section properties
/// about the shell's reference surface (the profile), as a Laminate:
///
/// | expression | meaning |
/// |---|---|
/// | `section_properties(material)` | `Laminate`: A [N/m], B [N], D [N m] (Voigt xx, yy, xy, engineering shear), transverse shear [N/m] for (gamma_xz, gamma_yz), thickness [m], mass per area [kg/m^2], first mass moment per area [kg/m] and rotary inertia per area [kg] about the reference surface; validates the material first and throws ArgumentError naming what is wrong |
///
/// `section_properties` is a free function found by argument-dependent lookup, so that a
/// model is a plain struct. Two models: material::LayerStack (cord-rubber plies and rubber
/// layers by classical lamination theory, material/layer_stack.hpp) and
/// material::GivenStiffness (the section properties written out, measured or homogenised
/// elsewhere, material/given_stiffness.hpp). A tire zone holds either
/// (material/zone_material.hpp).
///
/// Damping does not travel with the zone's material: the stiffness-proportional factor beta
/// and the modal factor delta of (33.1) are one pair for the whole tire
/// (TireDescription::damping, the tire file's top-level `damping`), applied to every element
/// from its own modes. The bounce test's restitution measures that one beta (the manual's
/// Table 33.1) and its option overrides it for the whole tire, and the tire file has carried
/// it at the top level since format version 1; a per-zone damping would change the file
/// format and the bounce test's meaning for no model that needs it yet. A zone's material
/// therefore gives stiffness and inertia only. Theory: docs/theory/material.md, section 5a.

#include <concepts>

#include "fetire/material/laminate.hpp"

namespace fetire::material {

/// A zone material: see the table in this header.
template <typename M>
concept ZoneMaterial = requires(const M& material) {
  { section_properties(material) } -> std::same_as<Laminate>;
};

} // namespace fetire::material
