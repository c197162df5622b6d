#pragma once
/// \file
/// Umbrella header of fetire's tire module: the description read from a tire file
/// (description/tire_description.hpp) and the shell properties it implies; the wheel model on its rim (tire_model.hpp), its node map
/// (node_motion.hpp), rim body, pressure, the assembled equations and Jacobians
/// (assembly.hpp), the inflated equilibrium (inflation.hpp) and the frequencies and damped
/// eigenvalues (modes.hpp); the wheel as one system for the integrators, with its rim
/// support and road contact (tire_system.hpp; the loads enter through element/element_loads.hpp), and its static equilibrium
/// (static_equilibrium.hpp). Theory: docs/theory/tire.md.
#include "fetire/description/tire_description.hpp"
#include "fetire/tire/shell_properties.hpp"
#include "fetire/tire/tire_model.hpp"
#include "fetire/tire/node_motion.hpp"
#include "fetire/tire/rim_body.hpp"
#include "fetire/tire/pressure.hpp"
#include "fetire/tire/assembly.hpp"
#include "fetire/tire/inflation.hpp"
#include "fetire/tire/modes.hpp"
#include "fetire/tire/tire_system.hpp"
#include "fetire/tire/static_equilibrium.hpp"
#include "fetire/tire/static_equilibrium_options.hpp"
