#pragma once
/// \file
/// Umbrella header of the tire description: the plain data of a tire file (profile, material
/// zones, tread, contact, damping, FE options, rim, mesh sizes), below the tire and the
/// contact that both read it. Reading it from a file: io/tire_file.hpp.
#include "fetire/description/tire_description.hpp"
