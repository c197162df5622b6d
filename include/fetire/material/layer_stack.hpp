#pragma once
/// \file
/// The layer-stack material of a zone: rubber layers and cord-rubber or orthotropic plies
/// from the inner face outward, and where the shell's reference surface lies in them. Its
/// section properties are the classical lamination theory of material/laminate.hpp.

#include <span>
#include <vector>

#include "fetire/material/concepts.hpp"
#include "fetire/material/laminate.hpp"
#include "fetire/material/layer.hpp"

namespace fetire::material {

/// A stack of layers about a reference surface (the tire file's `layers` and
/// `reference_from_inner_face_m`).
struct LayerStack {
  std::vector<Layer> layers;             ///< from the inner face (cavity side) outward
  double reference_from_inner_face = 0;  ///< distance of the reference surface from the inner face [m]
};

/// The stack's section properties by classical lamination theory: laminate(layers,
/// reference_from_inner_face).
/// \return the laminate, by value.
/// \throws ArgumentError as laminate() does (an empty stack, an invalid layer, a reference
///         outside the stack).
inline Laminate section_properties(const LayerStack& stack) {
  return laminate(std::span<const Layer>(stack.layers), stack.reference_from_inner_face);
}

static_assert(ZoneMaterial<LayerStack>);

} // namespace fetire::material
