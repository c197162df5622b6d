#pragma once
/// \file
/// What a caller sees of a running rig test, and how it stops one: progress as the fraction
/// of the test done, and a stop request polled after every accepted step (the manual's pause
/// and interrupt of a series, 33.3.14.3). A stopped test returns what it measured so far, its
/// run result saying "interrupted" and at what time.

#include <functional>
#include <string>

#include "fetire/integrate/simulation.hpp"

namespace fetire::rig {

struct TestMonitor {
  std::function<void(double fraction)> progress;  ///< fraction of the current test done, in (0, 1]
  std::function<bool()> stop_requested;           ///< true: stop at the next accepted step

  bool stopping() const { return stop_requested && stop_requested(); }
};

/// The message of a run stopped by TestMonitor::stop_requested.
inline const std::string& interrupted_message() {
  static const std::string message = "interrupted";
  return message;
}

namespace detail {

/// Connects `monitor` to `simulation` (progress of run_to's interval, the stop request as its stop event).
template <typename Simulation>
void attach(Simulation& simulation, const TestMonitor& monitor) {
  if (monitor.progress) simulation.set_progress(monitor.progress);
  if (monitor.stop_requested)
    simulation.set_stop_event([&monitor](double, const VectorX&, const VectorX&) { return monitor.stopping(); },
                              interrupted_message());
}

} // namespace detail
} // namespace fetire::rig
