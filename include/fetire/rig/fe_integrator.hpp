#pragma once
/// \file
/// The one place where a tire file's finite-element options (`fe_options`, 33.3.4) reach the
/// integrator of a rig test: today the accuracy weight for rotational DOFs, the weight of the
/// node angles in the Newton and error norms. The manual sets it on the FE tire and advises 0.1
/// for speed (Figure 33.50), checked against 1. fetire rig, fetire bounce and
/// rolling_integrator(tire) all go through with_fe_options(); a command-line override
/// (`fetire rig --rotational-weight`) is applied after it.

#include "fetire/description/tire_description.hpp"
#include "fetire/integrate/generalized_alpha_options.hpp"

namespace fetire::rig {

/// `options` with the tire file's finite-element options applied.
inline integrate::GeneralizedAlphaOptions with_fe_options(integrate::GeneralizedAlphaOptions options,
                                                          const FeOptions& fe) {
  options.rotational_accuracy_weight = fe.rotational_accuracy_weight;
  return options;
}

} // namespace fetire::rig
