#pragma once
/// \file
/// The settings of the tire's static equilibrium (tire/static_equilibrium.hpp), plain data.

namespace fetire::tire {

/// Which solver computes the equilibrium.
enum class EquilibriumSolver { kinsol, ipopt };

/// Options of static_equilibrium().
struct StaticEquilibriumOptions {
  EquilibriumSolver solver = EquilibriumSolver::kinsol;
  /// Convergence: max |F_i| / scale_i <= residual_tolerance, the scales being force_scale (N)
  /// for translations and force_scale x 0.01 m for rotations.
  double residual_tolerance = 1e-8;
  double force_scale = 1.0;  ///< N
  int max_iterations = 100;
};

} // namespace fetire::tire
