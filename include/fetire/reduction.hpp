#pragma once
/// \file
/// Umbrella header of the reduction policies (namespace fetire::reduction): the full model
/// (full.hpp). The reduced models (upper part, sidewalls, modified sidewalls, 33.8-33.9)
/// come with their concept (reduction/concepts.hpp).
#include "fetire/reduction/full.hpp"
