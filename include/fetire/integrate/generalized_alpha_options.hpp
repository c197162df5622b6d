#pragma once
/// \file
/// The settings of the generalized-alpha integrator (integrate/generalized_alpha.hpp): the
/// member of the alpha family and its parameters, the step, the tolerances, and the Newton
/// matrix's strategy; and the one function that checks them and their combinations,
/// `newton_matrix_strategy`. Plain data: readers and writers of result files include this
/// header, not the integrator.

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "fetire/core/error.hpp"

namespace fetire::integrate {

/// Which member of the alpha family.
enum class AlphaScheme {
  generalized_alpha,  ///< Chung-Hulbert: alpha_m = (2 rho - 1)/(rho + 1), alpha_f = rho/(rho + 1), rho in [0, 1]
  hht,                ///< Hilber-Hughes-Taylor: alpha_m = 0, alpha_f = (1 - rho)/(1 + rho), rho in [1/2, 1]
};

/// The four parameters of an alpha scheme (Chung and Hulbert's sign convention: the
/// equation of motion is weighted at t_{n+1-alpha_m} and t_{n+1-alpha_f}).
struct AlphaParameters {
  double alpha_m = 0.5, alpha_f = 0.5, gamma = 0.5, beta = 0.25;
};

/// Parameters from the spectral radius at infinite step, second order and unconditionally
/// stable for linear systems: gamma = 1/2 - alpha_m + alpha_f, beta = (1 - alpha_m + alpha_f)^2 / 4.
/// \param rho_infinity spectral radius for h omega -> infinity, in [0, 1] ([1/2, 1] for HHT)
/// \throws ArgumentError for rho_infinity out of range.
inline AlphaParameters alpha_parameters(AlphaScheme scheme, double rho_infinity) {
  AlphaParameters p;
  if (scheme == AlphaScheme::hht) {
    require_argument(rho_infinity >= 0.5 && rho_infinity <= 1.0, "rho_infinity (HHT)", rho_infinity,
                     "a value in [0.5, 1] (HHT-alpha cannot damp more; use the generalized-alpha scheme)");
    p.alpha_m = 0.0;
    p.alpha_f = (1.0 - rho_infinity) / (1.0 + rho_infinity);
  } else {
    require_argument(rho_infinity >= 0.0 && rho_infinity <= 1.0, "rho_infinity", rho_infinity,
                     "a value in [0, 1]");
    p.alpha_m = (2.0 * rho_infinity - 1.0) / (rho_infinity + 1.0);
    p.alpha_f = rho_infinity / (rho_infinity + 1.0);
  }
  p.gamma = 0.5 - p.alpha_m + p.alpha_f;
  const double s = 1.0 - p.alpha_m + p.alpha_f;
  p.beta = 0.25 * s * s;
  return p;
}

/// Settings of GeneralizedAlpha. A default-constructed one works (fixed step 1 ms).
struct GeneralizedAlphaOptions {
  AlphaScheme scheme = AlphaScheme::generalized_alpha;
  double rho_infinity = 0.8;         ///< spectral radius at infinite step, [0, 1] ([0.5, 1] for HHT)
  double step = 1e-3;                ///< the fixed step, or the first step when adaptive, s
  bool adaptive = false;             ///< control the step by the local error estimate
  double min_step = 1e-10;           ///< below this a failing step is an IntegrationError, s
  double max_step = std::numeric_limits<double>::infinity();  ///< adaptive steps stay below, s
  double relative_tolerance = 1e-4;  ///< per coordinate, of |q_k|
  double absolute_tolerance = 1e-6;  ///< per coordinate, in the coordinate's unit (m or rad)
  /// Weight of rotational coordinates (system.coordinate_is_angle) in the error and Newton
  /// norms, [0.01, 1]: the manual's "accuracy weight for rotational DOFs" (33.3.4); below 1
  /// angles may carry a larger error (tolerance / weight).
  double rotational_accuracy_weight = 1.0;
  /// Newton stops when the estimated remaining error of q (weighted norm) is below this
  /// fraction of the tolerance; with a fixed step the tolerances only serve Newton.
  double newton_tolerance = 0.1;
  int max_newton_iterations = 10;
  /// A factorised Newton matrix is kept for up to this many steps (0: full Newton, a new
  /// Jacobian and factorisation at every iteration; 1: one per step).
  int keep_decomposition_steps = 1;
  /// A kept factorisation is renewed when Newton contracts slower than this rate, or when
  /// the step changed by more than `refactor_step_change` (relative) since it was made.
  double refactor_convergence_rate = 0.3;
  double refactor_step_change = 0.25;
  /// Anderson acceleration of the iteration with a kept matrix: each correction is combined
  /// with up to this many earlier ones (0: off, plain chord/Newton iteration). It removes the
  /// few slow error components a stale matrix leaves (a contact patch that moved) at no extra
  /// residual; docs/theory/integrators.md "Anderson acceleration".
  int anderson_depth = 0;
  /// Local correction of a kept Newton matrix, for a LocalJacobianSystem (0: off). At each
  /// step with a kept matrix S the system's local change of its Jacobians since S was made (the
  /// tire's: its elements near the road) is evaluated at the predictor; the coordinates B of the
  /// entries where it changed S by more than this fraction of sqrt(|S_ii S_jj|) get a second
  /// solve with the updated matrix restricted to B after each solve with S;
  /// docs/theory/integrators.md "Local correction".
  double local_correction_threshold = 0.0;
  /// Newton matrices kept by symmetry phase, for a SymmetricSystem (0: off; not with the local
  /// correction). Up to this many factorised matrices are kept with the phase p_f at which they
  /// were made; a step at phase p uses the one with p - p_f nearest an integer k, within
  /// `symmetry_phase_tolerance`, carried over by the system's maps (solved as
  /// DPhi_k S^-1 Psi_k^-1: the system's symmetry_map_correction and symmetry_map_residual). On a tire rolling steadily (its Newton matrix changing only as the patch
  /// moves through the mesh) a few matrices then serve every section; a matrix is renewed only
  /// when Newton converges slowly with it or the step changed (keep_decomposition_steps does not
  /// apply); docs/theory/integrators.md "Newton matrices by symmetry phase".
  int symmetry_cache_size = 0;
  double symmetry_phase_tolerance = 0.1;  ///< in periods of the symmetry, (0, 0.5]
  double safety = 0.9;               ///< adaptive: new step = safety * h * error^(-1/3)
  double max_step_growth = 2.0;      ///< adaptive: largest growth factor after a step
  double min_step_growth = 1.2;      ///< adaptive: smaller growth is not taken (keeps the factorisation valid)
  double min_step_shrink = 0.2;      ///< adaptive: smallest factor after a rejected step
};

/// How the Newton matrix S of a step is made and reused: one option object
/// (GeneralizedAlphaOptions) chooses it, `newton_matrix_strategy` checks the combination.
enum class NewtonMatrixStrategy {
  full_newton,         ///< keep_decomposition_steps = 0: a new S at every Newton iteration
  kept_factorization,  ///< one S kept for up to keep_decomposition_steps steps, renewed when Newton slows
  local_correction,    ///< a kept S corrected on the coordinates where the system's Jacobians changed (integrate/local_correction.hpp)
  symmetry_cache,      ///< several S kept by symmetry phase and carried over by the system's maps (integrate/symmetry_cache.hpp)
};

inline const char* to_string(NewtonMatrixStrategy strategy) {
  switch (strategy) {
  case NewtonMatrixStrategy::full_newton: return "full Newton";
  case NewtonMatrixStrategy::kept_factorization: return "kept factorisation";
  case NewtonMatrixStrategy::local_correction: return "kept factorisation with local correction";
  case NewtonMatrixStrategy::symmetry_cache: return "Newton matrices by symmetry phase";
  }
  return "unknown";
}

/// Checks every setting and their combinations (the one place that does) and returns the
/// Newton-matrix strategy they choose.
/// \param system_has_symmetry the system is a SymmetricSystem (the symmetry cache needs one)
/// \param system_has_local_jacobians the system is a LocalJacobianSystem (the local correction needs one)
/// \throws ArgumentError naming the setting, its value and what was expected.
inline NewtonMatrixStrategy newton_matrix_strategy(const GeneralizedAlphaOptions& o, bool system_has_symmetry,
                                                   bool system_has_local_jacobians) {
  require_argument(o.step > 0.0 && std::isfinite(o.step), "step", o.step, "a positive step (s)");
  require_argument(o.min_step > 0.0 && o.min_step <= o.step, "min_step", o.min_step, "in (0, step]");
  require_argument(o.max_step >= o.step, "max_step", o.max_step, ">= step");
  require_argument(o.relative_tolerance >= 0.0, "relative_tolerance", o.relative_tolerance, ">= 0");
  require_argument(o.absolute_tolerance > 0.0, "absolute_tolerance", o.absolute_tolerance, "> 0");
  require_argument(o.rotational_accuracy_weight >= 0.01 && o.rotational_accuracy_weight <= 1.0,
                   "rotational_accuracy_weight", o.rotational_accuracy_weight, "a value in [0.01, 1] (33.3.4)");
  require_argument(o.newton_tolerance > 0.0, "newton_tolerance", o.newton_tolerance, "> 0");
  require_argument(o.max_newton_iterations >= 1, "max_newton_iterations", o.max_newton_iterations, ">= 1");
  require_argument(o.keep_decomposition_steps >= 0, "keep_decomposition_steps", o.keep_decomposition_steps, ">= 0");
  require_argument(o.refactor_convergence_rate > 0.0 && o.refactor_convergence_rate < 1.0,
                   "refactor_convergence_rate", o.refactor_convergence_rate, "in (0, 1)");
  require_argument(o.refactor_step_change >= 0.0 && std::isfinite(o.refactor_step_change), "refactor_step_change",
                   o.refactor_step_change, ">= 0 (relative)");
  require_argument(o.anderson_depth >= 0 && o.anderson_depth <= 20, "anderson_depth", o.anderson_depth, "in [0, 20]");
  require_argument(o.local_correction_threshold >= 0.0 && std::isfinite(o.local_correction_threshold),
                   "local_correction_threshold", o.local_correction_threshold, ">= 0 (0: off)");
  require_argument(o.symmetry_cache_size >= 0 && o.symmetry_cache_size <= 64, "symmetry_cache_size",
                   o.symmetry_cache_size, "in [0, 64] (0: off)");
  require_argument(o.symmetry_phase_tolerance > 0.0 && o.symmetry_phase_tolerance <= 0.5, "symmetry_phase_tolerance",
                   o.symmetry_phase_tolerance, "in (0, 0.5] periods");
  require_argument(o.safety > 0.0 && o.safety <= 1.0, "safety", o.safety, "in (0, 1]");
  require_argument(o.max_step_growth >= o.min_step_growth && o.min_step_growth >= 1.0, "min_step_growth",
                   o.min_step_growth, "in [1, max_step_growth]");
  require_argument(o.min_step_shrink > 0.0 && o.min_step_shrink < 1.0, "min_step_shrink", o.min_step_shrink,
                   "in (0, 1)");
  // The strategies exclude each other: the symmetry cache keeps several matrices (never full
  // Newton) and carries them over by maps the local correction's block does not follow.
  require_argument(o.symmetry_cache_size == 0 || o.local_correction_threshold == 0.0, "symmetry_cache_size",
                   o.symmetry_cache_size, "0 with the local correction (local_correction_threshold > 0)");
  require_argument(o.symmetry_cache_size == 0 || o.keep_decomposition_steps > 0, "symmetry_cache_size",
                   o.symmetry_cache_size, "0 with full Newton (keep_decomposition_steps = 0)");
  if (!system_has_symmetry)
    require_argument(o.symmetry_cache_size == 0, "symmetry_cache_size", o.symmetry_cache_size,
                     "0: the system has no symmetry (integrate/second_order_system.hpp, SymmetricSystem)");
  if (!system_has_local_jacobians)
    require_argument(o.local_correction_threshold == 0.0, "local_correction_threshold", o.local_correction_threshold,
                     "0: the system has no local Jacobians (integrate/second_order_system.hpp, LocalJacobianSystem)");
  if (o.symmetry_cache_size > 0) return NewtonMatrixStrategy::symmetry_cache;
  if (o.keep_decomposition_steps == 0) return NewtonMatrixStrategy::full_newton;  // a new matrix every iteration: nothing to correct
  if (o.local_correction_threshold > 0.0) return NewtonMatrixStrategy::local_correction;
  return NewtonMatrixStrategy::kept_factorization;
}

/// The rig's integrator settings are generalized-alpha's (rig/options.hpp: rig.json and the
/// command line know them); integrator I gets its own from them through options_for<I>():
/// an overload `integrator_options(std::type_identity<I::Options>, const
/// GeneralizedAlphaOptions&)` beside I (integrate/ida.hpp, integrate/cvode.hpp), found by
/// argument-dependent lookup. Generalized-alpha takes them as they are.
inline GeneralizedAlphaOptions integrator_options(std::type_identity<GeneralizedAlphaOptions>,
                                                  const GeneralizedAlphaOptions& options) {
  return options;
}

/// The Options of integrator I from generalized-alpha's settings (see integrator_options).
template <typename I>
typename I::Options options_for(const GeneralizedAlphaOptions& options) {
  return integrator_options(std::type_identity<typename I::Options>{}, options);
}

} // namespace fetire::integrate
