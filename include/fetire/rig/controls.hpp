#pragma once
/// \file
/// Controls of the rig as functions of time (the manual's identifier controls, 33.3.13.1.3):
/// the smooth step function step(x, x0, h0, x1, h1) of its template (33.3.1.6, Figure 33.31)
/// and time functions built from it, with the first and second time derivatives that a
/// prescribed hub motion needs (tire::TimeFunction).
///
/// The manual's figure is lost; its step function is the usual cubic of multibody codes
/// (as ADAMS' STEP): h0 for x <= x0, h1 for x >= x1, and between them
///     step = h0 + (h1 - h0) s^2 (3 - 2 s),  s = (x - x0) / (x1 - x0),
/// continuous with its first derivative (the second jumps at x0 and x1).

#include <cmath>
#include <string>

#include "fetire/core/error.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

/// step(x, x0, h0, x1, h1) with its first two derivatives in x (see the file comment).
/// \throws ArgumentError unless x0 < x1
inline tire::PrescribedValue smooth_step(double x, double x0, double h0, double x1, double h1) {
  require_argument(x0 < x1, "step function x1", x1, "> x0 = " + std::to_string(x0));
  if (x <= x0) return {h0, 0.0, 0.0};
  if (x >= x1) return {h1, 0.0, 0.0};
  const double width = x1 - x0, s = (x - x0) / width, rise = h1 - h0;
  return {h0 + rise * s * s * (3.0 - 2.0 * s), rise * 6.0 * s * (1.0 - s) / width,
          rise * 6.0 * (1.0 - 2.0 * s) / (width * width)};
}

/// A constant control.
inline tire::TimeFunction constant_control(double value) {
  return [value](double) { return tire::PrescribedValue{value, 0.0, 0.0}; };
}

/// The control going from `from` at time t0 to `to` at time t1 by the smooth step.
/// \throws ArgumentError unless t0 < t1
inline tire::TimeFunction step_control(double t0, double from, double t1, double to) {
  require_argument(t0 < t1, "step control t1 [s]", t1, "> t0 = " + std::to_string(t0));
  return [=](double t) { return smooth_step(t, t0, from, t1, to); };
}

} // namespace fetire::rig
