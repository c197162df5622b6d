#pragma once
/// \file
/// Umbrella header of fetire's element module (namespace fetire::element): the element seam
/// (concepts.hpp), the linear kernel of the flat 4-node shell element and its free-free modes
/// (linear_shell.hpp), and the two element policies on it: the Craig-Bampton floating-frame
/// element of the specification (craig_bampton.hpp, the default) and a corotational element
/// (corotational.hpp); the seam through which outside forces load an element (element_loads.hpp).
/// Theory: docs/theory/element.md, docs/theory/floating-frame.md.

#include "fetire/element/concepts.hpp"
#include "fetire/element/linear_shell.hpp"
#include "fetire/element/floating_frame.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/element/corotational.hpp"
#include "fetire/element/element_loads.hpp"
