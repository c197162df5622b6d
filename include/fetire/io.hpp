#pragma once
/// \file
/// Umbrella header of fetire's file input and output: tire files, ParaView export, the rig
/// result's curves (for the massless fit) and the massless model files.
#include "fetire/io/json_reader.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/io/vtk.hpp"
#include "fetire/io/rig_curves.hpp"
#include "fetire/io/massless_model_file.hpp"
