#pragma once
/// \file
/// The material of one tire zone as a tire file decides it: a layer stack (classical
/// lamination theory) or a given stiffness. A variant, because the file picks the model at
/// run time (STYLE.md 3); both models satisfy ZoneMaterial, and so does the variant.

#include <variant>

#include "fetire/material/concepts.hpp"
#include "fetire/material/given_stiffness.hpp"
#include "fetire/material/laminate.hpp"
#include "fetire/material/layer_stack.hpp"

namespace fetire::material {

/// Either model of a zone's material.
using ZoneMaterialModel = std::variant<LayerStack, GivenStiffness>;

/// The section properties of whichever model `material` holds.
/// \throws ArgumentError as that model's section_properties() does.
inline Laminate section_properties(const ZoneMaterialModel& material) {
  return std::visit([](const auto& model) { return section_properties(model); }, material);
}

static_assert(ZoneMaterial<ZoneMaterialModel>);

} // namespace fetire::material
