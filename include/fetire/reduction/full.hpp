#pragma once
/// \file
/// The reduction policy of the specification's full model ("f", 33.3.4): every free node is
/// a coordinate, and the wheel's coordinates are the tire's (tire/tire_model.hpp,
/// TireModel::coordinate_count). The reduced models (upper part, sidewalls, modified
/// sidewalls, 33.8-33.9) replace this identity by an affine map q_wheel = q_ref + T (q - q_ref);
/// the one place that builds the tire's coordinate map is tire/coordinate_map.hpp.

namespace fetire::reduction {

/// Every free node is a coordinate.
struct Full {};

} // namespace fetire::reduction
