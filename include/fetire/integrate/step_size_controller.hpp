#pragma once
/// \file
/// StepSizeController: the step sizes of the generalized-alpha integrator
/// (integrate/generalized_alpha.hpp), fixed or adaptive, apart from how a step is solved.
/// The integrator asks for a trial step, reports how the attempt ended (failed, or
/// converged with its local error estimate in the weighted norm, 1 = the tolerance), and the
/// controller says whether to accept it and which step to try next. Adaptive steps follow
/// the error estimate of a third-order local error, h_new = safety h e^(-1/3), limited in
/// growth and shrink; a growth too small to pay for a new Newton matrix is not taken
/// (docs/theory/integrators.md, "Step size").

#include <algorithm>
#include <cmath>

#include "fetire/integrate/generalized_alpha_options.hpp"

namespace fetire::integrate {

class StepSizeController {
public:
  /// A step to try: its size and whether it ends exactly at t_stop.
  struct Trial {
    double step = 0.0;
    bool to_stop = false;
  };
  /// The controller's word on an attempt that converged.
  struct Verdict {
    bool accepted = true;
    double factor = 1.0;  ///< accepted: the growth allowed for the next step; rejected: the shrink of this one
  };

  explicit StepSizeController(const GeneralizedAlphaOptions& options) : options_(options), step_(options.step) {}

  /// The first step again (a restart).
  void reset() { step_ = options_.step; }

  /// The step to try from t towards t_stop (> t): the current step, cut to end at t_stop
  /// (within 1e-9 of it); adaptive, two even steps instead of a full one and a sliver.
  Trial trial(double t, double t_stop) const {
    const double remaining = t_stop - t;
    Trial trial{step_, false};
    if (remaining <= step_ * (1.0 + 1e-9)) {
      trial.step = remaining;
      trial.to_stop = true;
    } else if (options_.adaptive && remaining < 2.0 * step_) {
      trial.step = 0.5 * remaining;
    }
    return trial;
  }

  /// An attempt at `step` converged with local error estimate `error` (1 = the tolerance):
  /// with adaptive steps an error above 1 rejects it.
  Verdict judge(double error) const {
    if (!options_.adaptive) return {true, options_.max_step_growth};
    const double factor = error > 0.0 ? options_.safety * std::pow(error, -1.0 / 3.0) : options_.max_step_growth;
    if (error > 1.0) return {false, std::max(options_.min_step_shrink, factor)};
    return {true, std::min(options_.max_step_growth, factor)};
  }

  /// The next step after an accepted `step` with the verdict's growth factor: adaptive, grown
  /// (only by min_step_growth or more, and only from a full step) or shrunk; fixed, back
  /// towards options.step after a halving.
  void accepted(double step, double growth) {
    if (options_.adaptive) {
      if (growth < 1.0) step_ = std::max(step * growth, options_.min_step);
      else if (growth >= options_.min_step_growth && step >= step_ * (1.0 - 1e-12))
        step_ = std::min(step * growth, options_.max_step);
    } else {
      step_ = std::min(options_.step, 2.0 * step_);
    }
  }

  /// A failed or rejected attempt: try `shorter` next. False (nothing changed) when it would
  /// fall below min_step: the integration cannot go on.
  bool shrink(double shorter) {
    if (shorter < options_.min_step) return false;
    step_ = shorter;
    return true;
  }

  /// The step the next trial starts from, s.
  double step() const { return step_; }

private:
  GeneralizedAlphaOptions options_;
  double step_;
};

} // namespace fetire::integrate
