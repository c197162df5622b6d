#pragma once
/// \file
/// Umbrella header of fetire's solvers (namespace fetire::solve): square nonlinear systems
/// with a sparse Jacobian (nonlinear_system.hpp) solved by KINSOL (kinsol.hpp) or Ipopt
/// (ipopt.hpp), bounded nonlinear least squares by Ipopt (ipopt_least_squares.hpp), and the
/// modal analysis of linearised equations (modal.hpp). They know nothing
/// about tires. Theory: docs/theory/solvers.md.

#include "fetire/solve/nonlinear_system.hpp"
#include "fetire/solve/kinsol.hpp"
#include "fetire/solve/ipopt.hpp"
#include "fetire/solve/ipopt_least_squares.hpp"
#include "fetire/solve/modal.hpp"
