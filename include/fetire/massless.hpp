#pragma once
/// \file
/// Umbrella header of the massless tire models generated from the rig (33.3.15): so far
/// TMEasy (G. Rill) with the specification's aligning-moment modification nMz = 2. Theory:
/// docs/theory/massless.md.
#include "fetire/massless/tmeasy.hpp"
