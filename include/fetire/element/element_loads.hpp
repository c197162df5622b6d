#pragma once
/// \file
/// The seam through which forces from outside the shell (the road's contact forces) enter
/// the wheel's equations (tire/assembly.hpp): per element, a force on its four node positions
/// and its derivatives with respect to those positions and their velocities. It sits with the
/// element, below both the tire that assembles the loads and the contact that makes them.
/// Position-only loads need no moments: a force applied at a point fixed to the element's
/// surface is carried to the nodes by virtual work (contact/bristle_tip.hpp).
///
/// | expression | meaning |
/// |---|---|
/// | `loads.element_load(e, x, v, jacobians, load)` | `bool`: false if element e carries no load now; else fills `load` (tangents only if `jacobians`). x, v: the element's node positions and velocities (inertial, m and m/s) as 12-vectors a, b, c, d. Called concurrently for different elements: must be thread-safe. |

#include <concepts>
#include <cstddef>

#include <Eigen/Core>

namespace fetire::element {

/// External force on an element's four node positions (inertial components).
struct ElementLoad {
  Eigen::Matrix<double, 12, 1> force;              ///< on x_a, x_b, x_c, x_d, N
  Eigen::Matrix<double, 12, 12> force_position;    ///< d force / d x, N/m
  Eigen::Matrix<double, 12, 12> force_velocity;    ///< d force / d x_dot, N s/m
};

/// A source of element loads: see the table in this header.
template <typename L>
concept ElementLoads = requires(const L& loads, std::size_t element_index, const Eigen::Matrix<double, 12, 1>& x,
                                bool jacobians, ElementLoad& load) {
  { loads.element_load(element_index, x, x, jacobians, load) } -> std::convertible_to<bool>;
};

/// No loads (a tire in the air, on the frequency rig, inflating).
struct NoElementLoads {
  bool element_load(std::size_t, const Eigen::Matrix<double, 12, 1>&, const Eigen::Matrix<double, 12, 1>&, bool,
                    ElementLoad&) const {
    return false;
  }
};

static_assert(ElementLoads<NoElementLoads>);

} // namespace fetire::element
