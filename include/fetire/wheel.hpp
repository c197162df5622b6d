#pragma once
/// \file
/// Umbrella header of the wheel interface that every tire model presents to a host
/// (namespace fetire::wheel): the wheel's state in, its loads out (wheel_state.hpp).
#include "fetire/wheel/wheel_state.hpp"
