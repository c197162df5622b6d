#pragma once
/// \file
/// RunResult: how a time integration run ended (integrate/simulation.hpp makes it), plain
/// data for the results that carry it and the files that write them.

#include <exception>
#include <string>

namespace fetire::integrate {

/// Why a run stopped.
enum class StopReason {
  end_time,           ///< reached t_end
  stop_event,         ///< the stop event returned true
  max_steps,          ///< the step limit of set_max_steps was reached
  integration_error,  ///< the integrator threw (IntegrationError or another NumericalError)
};

/// A short name for reports.
inline const char* to_string(StopReason reason) {
  switch (reason) {
  case StopReason::end_time: return "end time";
  case StopReason::stop_event: return "stop event";
  case StopReason::max_steps: return "step limit";
  case StopReason::integration_error: return "integration error";
  }
  return "unknown";
}

/// The outcome of Simulation::run_to.
struct RunResult {
  bool completed = false;                       ///< true when t_end was reached
  StopReason stop_reason = StopReason::end_time;
  double time = 0.0;                            ///< time of the last accepted step, s
  std::string message;                          ///< the stop event's reason, or the error's what()
  double failed_step = 0.0;                     ///< integration_error: the step size that failed, s
  long long steps = 0;                          ///< accepted steps of this run
  std::exception_ptr error;                     ///< integration_error: the exception, for std::rethrow_exception
};

} // namespace fetire::integrate
