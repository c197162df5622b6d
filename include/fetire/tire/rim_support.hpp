#pragma once
/// \file
/// How the rim of a tire's system is supported (tire/tire_system.hpp): per rim coordinate,
/// held at a value or on a prescribed motion, or free on the hub joint's spring-damper under
/// loads (33.3.1.2.1). Plain data and the time functions of the rig's controls
/// (33.3.13.1.3), free of the tire's model.

#include <array>
#include <functional>

#include <Eigen/Core>

namespace fetire::tire {

/// A prescribed value at a time with its first two time derivatives (units of the coordinate,
/// per s, per s^2).
struct PrescribedValue {
  double value = 0.0, rate = 0.0, acceleration = 0.0;
};

/// A function of time giving a prescribed value: the rig's controls (33.3.13.1.3).
using TimeFunction = std::function<PrescribedValue(double)>;

/// How the rim is supported, per rim coordinate k in (x, y, z, pi_x, pi_y, pi_z):
///  - held: the coordinate is not a system coordinate; it keeps `pose[k]` at rest, or follows
///    `motion[k](t)` (value, rate and acceleration: the inertia of a prescribed motion is in
///    the equations);
///  - free: it carries the generalised force (N on r_w, N m on the 3-1-2 angles' generalised
///    torques) of the hub joint (33.3.1.2.1), a linear spring-damper towards a target plus loads,
///        Q_k = applied[k] + load[k](t) - stiffness[k] (q_k - target_k) - damping[k] (q_dot_k - target_rate_k),
///    the target being `target[k](t)` or `pose[k]` at rest (the manual's -k_x (x - x_t) - d_x v,
///    the tire load with k_z and d_z, and the spin torque -k_ay (angle - angle_y) - d_ay (omega - om_y)
///    + traction_torque).
struct RimSupport {
  std::array<bool, 6> held{};                                    ///< per rim coordinate (x, y, z, pi_x, pi_y, pi_z)
  Eigen::Matrix<double, 6, 1> pose = Eigen::Matrix<double, 6, 1>::Zero();     ///< values of the held coordinates
  Eigen::Matrix<double, 6, 1> applied = Eigen::Matrix<double, 6, 1>::Zero();  ///< constant loads on the free ones
  std::array<TimeFunction, 6> motion{};   ///< held coordinates that move (empty: at rest at pose)
  Eigen::Matrix<double, 6, 1> stiffness = Eigen::Matrix<double, 6, 1>::Zero();  ///< joint springs of free coordinates
  Eigen::Matrix<double, 6, 1> damping = Eigen::Matrix<double, 6, 1>::Zero();    ///< joint dampers of free coordinates
  std::array<TimeFunction, 6> target{};   ///< spring-damper targets (empty: pose at rest)
  std::array<TimeFunction, 6> load{};     ///< time-dependent loads on free coordinates, added to applied

  /// Every rim coordinate free (the whole wheel), no load.
  static RimSupport free() { return {}; }
  /// The rim held at `pose` (r_w m, pi_w rad).
  static RimSupport held_at(const Eigen::Matrix<double, 6, 1>& pose) {
    RimSupport support;
    support.held.fill(true);
    support.pose = pose;
    return support;
  }
  /// The rim held at `pose` except its height, which is free under a vertical force
  /// `vertical_force` (N, along +Z: a downward load is negative).
  static RimSupport vertical_load(const Eigen::Matrix<double, 6, 1>& pose, double vertical_force) {
    RimSupport support = held_at(pose);
    support.held[2] = false;
    support.applied[2] = vertical_force;
    return support;
  }
  /// The manual's "free rolling" hub (33.3.1): height free under `vertical_force` (N, along
  /// +Z) and spin pi_y free without torque; position x, y, camber pi_x and yaw pi_z held at `pose`.
  static RimSupport free_rolling(const Eigen::Matrix<double, 6, 1>& pose, double vertical_force) {
    RimSupport support = vertical_load(pose, vertical_force);
    support.held[4] = false;
    return support;
  }
};

} // namespace fetire::tire
