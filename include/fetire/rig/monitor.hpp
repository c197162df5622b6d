#pragma once
/// \file
/// What a caller sees of a running rig test, and how it stops one: progress as the fraction
/// of the test done, every accepted step's state (for a ParaView time series of one test),
/// and a stop request polled after every accepted step (the manual's pause and interrupt of
/// a series, 33.3.14.3). A stopped test returns what it measured so far, its run result
/// saying "interrupted" and at what time.

#include <functional>
#include <string>

#include "fetire/contact/road_contact.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/integrate/simulation.hpp"

namespace fetire::rig {

struct TestMonitor {
  std::function<void(double fraction)> progress;  ///< fraction of the current test done, in (0, 1]
  std::function<bool()> stop_requested;           ///< true: stop at the next accepted step
  /// After every accepted step: its time (s), all wheel coordinates (held ones filled in) and
  /// the contact's results at that step.
  std::function<void(double t, const VectorX& wheel_coordinates, const contact::ContactData& contact)> on_step;

  bool stopping() const { return stop_requested && stop_requested(); }
};

/// The message of a run stopped by TestMonitor::stop_requested.
inline const std::string& interrupted_message() {
  static const std::string message = "interrupted";
  return message;
}

namespace detail {

/// Connects `monitor` to `simulation` of `system` (progress of run_to's interval, the state
/// of every step, the stop request as the stop event). `system` and `contact` must outlive the run.
template <typename Simulation, typename System>
void attach(Simulation& simulation, const TestMonitor& monitor, const System& system,
            const contact::ContactData& contact) {
  if (monitor.progress) simulation.set_progress(monitor.progress);
  if (monitor.on_step)
    simulation.add_observer([&monitor, &system, &contact](double t, const VectorX& q, const VectorX&) {
      monitor.on_step(t, system.wheel_coordinates(q), contact);
    });
  if (monitor.stop_requested)
    simulation.set_stop_event([&monitor](double, const VectorX&, const VectorX&) { return monitor.stopping(); },
                              interrupted_message());
}

} // namespace detail
} // namespace fetire::rig
