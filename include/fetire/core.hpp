#pragma once
/// \file
/// Umbrella header of fetire/core: exceptions, common Eigen types, the sparse matrix type,
/// 3-1-2 rotations and angular-velocity maps, dual numbers and the thread helper. The KLU
/// solver and the SUNDIALS callback guard (klu_solver.hpp, sundials_callback.hpp) are
/// included on their own: they bring SuiteSparse and SUNDIALS with them.

#include "fetire/core/dual.hpp"
#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/core/parallel.hpp"
#include "fetire/core/rotation.hpp"
#include "fetire/core/sparse.hpp"
