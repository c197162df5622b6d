// The given-stiffness material's checks (two eigenvalue solvers), compiled once for fetire's
// own programs (material/given_stiffness.hpp, FETIRE_MATERIAL_INSTANCES).
#include "fetire/material/given_stiffness.hpp"

FETIRE_MATERIAL_INSTANCES()
