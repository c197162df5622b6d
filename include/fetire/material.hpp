#pragma once
/// \file
/// Umbrella header of fetire's multilayer material module (namespace fetire::material):
/// layers and cord-rubber micromechanics (material/layer.hpp), classical lamination theory
/// (material/laminate.hpp), and the material seam of a tire zone (material/concepts.hpp): the
/// layer stack (material/layer_stack.hpp), the given stiffness (material/given_stiffness.hpp)
/// and the variant of the two a zone holds (material/zone_material.hpp).
/// Theory: docs/theory/material.md.

#include "fetire/material/concepts.hpp"
#include "fetire/material/given_stiffness.hpp"
#include "fetire/material/laminate.hpp"
#include "fetire/material/layer.hpp"
#include "fetire/material/layer_stack.hpp"
#include "fetire/material/zone_material.hpp"
