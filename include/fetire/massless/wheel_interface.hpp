#pragma once
/// \file
/// Kept for one release: WheelState and WheelLoads moved to wheel/wheel_state.hpp
/// (fetire::wheel, still reachable as fetire::massless::WheelState and WheelLoads).
#include "fetire/wheel/wheel_state.hpp"
