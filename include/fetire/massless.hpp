#pragma once
/// \file
/// Umbrella header of the massless tire models generated from the rig (33.3.15): TMEasy
/// (G. Rill) with the specification's aligning-moment modification nMz = 2, and the tabular
/// model of the rig's curves (33.3.15.3), TMEasy fitted to the rig by least squares, and both
/// as force elements behind the wheel interface. Theory: docs/theory/massless.md.
#include "fetire/massless/tmeasy.hpp"
#include "fetire/massless/tabular.hpp"
#include "fetire/massless/tmeasy_fit.hpp"
#include "fetire/wheel/wheel_state.hpp"
#include "fetire/massless/force_element.hpp"
