#pragma once
/// \file
/// Umbrella header of the virtual test rig (33.3.1, 33.3.13, 33.3.14): the tire mounted on
/// the rig over a flat road, the controls of the hub joint (smooth step), the static tests
/// (load equilibrium, R0, deflection, patch length, Kx, Ky, Kz, Kaz, rotation-Z sticking
/// factor), free rolling (r_e0), the slip tests (Fy, Mz (alpha), Fx (s_x), wear indices), the
/// standing wheel's turn, the wheel driven forward, the hub coupling bushing, the automatic
/// series and the bounce test. Theory: docs/theory/rig.md.
#include "fetire/rig/controls.hpp"
#include "fetire/rig/options.hpp"
#include "fetire/rig/results.hpp"
#include "fetire/rig/monitor.hpp"
#include "fetire/rig/rig_tire.hpp"
#include "fetire/rig/static_tests.hpp"
#include "fetire/rig/free_rolling.hpp"
#include "fetire/rig/slip_tests.hpp"
#include "fetire/rig/standing_turn.hpp"
#include "fetire/rig/drive_forward.hpp"
#include "fetire/rig/hub_coupling.hpp"
#include "fetire/rig/rig_system.hpp"
#include "fetire/rig/series.hpp"
#include "fetire/rig/bounce_test.hpp"
