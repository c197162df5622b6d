#pragma once
/// \file
/// fetire's one sparse matrix type: compressed column storage with 32-bit indices, the form
/// that KLU's `int` interface, Spectra's operators and Eigen's sparse solvers all take. A
/// header of its own so that only the translation units that use sparse matrices parse
/// Eigen's sparse module.

#include <Eigen/SparseCore>

namespace fetire {

/// Global sparse matrices (Jacobians, mass and stiffness matrices of tires and shells).
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

} // namespace fetire
