#pragma once
/// \file
/// Umbrella header of fetire's time integration (namespace fetire::integrate): the system
/// and integrator seams (second_order_system.hpp, integrator.hpp), SUNDIALS IDA and CVODE
/// (ida.hpp, cvode.hpp), the generalized-alpha method (generalized_alpha.hpp), the
/// Simulation driver with equilibrium by integration (simulation.hpp) and state files
/// (state_file.hpp). Theory: docs/theory/integrators.md, docs/theory/integrators-sundials.md.
#include "fetire/integrate/second_order_system.hpp"
#include "fetire/integrate/integrator.hpp"
#include "fetire/integrate/run_result.hpp"
#include "fetire/integrate/sundials_shell.hpp"
#include "fetire/integrate/ida.hpp"
#include "fetire/integrate/cvode.hpp"
#include "fetire/integrate/generalized_alpha_options.hpp"
#include "fetire/integrate/newton_matrix.hpp"
#include "fetire/integrate/local_correction.hpp"
#include "fetire/integrate/symmetry_cache.hpp"
#include "fetire/integrate/step_size_controller.hpp"
#include "fetire/integrate/anderson_acceleration.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/integrate/simulation.hpp"
#include "fetire/integrate/state_file.hpp"
