#pragma once
/// \file
/// Everything of fetire in one include, folder by folder from the ground up (the layers of
/// docs/architecture.md). A program that embeds fetire compiles faster with the umbrella of
/// each folder it uses (fetire/tire.hpp, fetire/rig.hpp, ...) or the single headers.
#include "fetire/core.hpp"
#include "fetire/material.hpp"
#include "fetire/mesh.hpp"
#include "fetire/road.hpp"
#include "fetire/solve.hpp"
#include "fetire/integrate.hpp"
#include "fetire/wheel.hpp"
#include "fetire/reduction.hpp"
#include "fetire/description.hpp"
#include "fetire/element.hpp"
#include "fetire/massless.hpp"
#include "fetire/samples/profiles.hpp"
#include "fetire/shell.hpp"
#include "fetire/contact.hpp"
#include "fetire/tire.hpp"
#include "fetire/rig.hpp"
#include "fetire/io.hpp"
// Headers that no folder umbrella includes, for the dependencies they bring or their weight.
#include "fetire/core/klu_solver.hpp"
#include "fetire/core/sundials_callback.hpp"
#include "fetire/io/contact_vtk.hpp"
#include "fetire/io/rig_result_file.hpp"
#include "fetire/io/shell_problem.hpp"
