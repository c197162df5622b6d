// Element benchmark: time per evaluation of the two element formulations (forces and mass;
// forces, mass and analytic tangents; the dual-number tangents kept as the reference), frame
// Newton iterations per evaluation, how far the analytic tangents are from the dual-number
// ones, and how far the two formulations differ on the same deformed, spinning state.
//
//   cmake --build --preset release --target bench_element && ./build/release/bench/bench_element

#include <chrono>
#include <algorithm>
#include <cstdio>
#include <random>
#include <type_traits>

#include "fetire/core/rotation.hpp"
#include "fetire/element/corotational.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/tire/shell_properties.hpp"

#include "instruction_set.hpp"

using namespace fetire;
using element::Vector24;

namespace {

/// A crown element of the bundled tire, placed at section 0.
element::FloatingFrameModel crown_element(const std::string& tire_file) {
  const auto tire = io::read_tire_file(tire_file);
  const auto mesh = tire_mesh(tire);
  const auto laminates = zone_laminates(tire);
  const std::size_t segment = mesh.segment_count / 2;
  const auto& shape = mesh.segment_shapes[segment];
  element::FloatingFrameModel model;
  model.reference = element::make_element_reference(
      shape.local_nodes, laminates[mesh.profile.segment_zone[segment]],
      element::DrillingParameters{tire.fe_options.drilling_stiffness_factor, tire.fe_options.drilling_frequency},
      element::ElementDamping{tire.damping.beta, tire.damping.modal_damping_ratio});
  model.placement = element::ElementPlacement::with_aligned_nodes(shape.frame_section0, shape.origin_section0);
  model.tolerance = tire.fe_options.error_tolerance;
  return model;
}

/// A deformed state (displacements ~1 % of the element size) and a wheel-like spin.
void sample_state(const element::FloatingFrameModel& model, Vector24& q, Vector24& q_dot) {
  std::mt19937 generator(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double size = model.reference->size;
  const Vector3 spin(0.0, 60.0, 0.0);  // about 70 km/h on this tire, rad/s
  for (int i = 0; i < 4; ++i) {
    const Vector2 p = model.reference->local_nodes[i];
    const Vector3 r = model.placement.origin + model.placement.frame * Vector3(p.x(), p.y(), 0.0);
    for (int k = 0; k < 3; ++k) {
      q[6 * i + k] = r[k] + 0.01 * size * unit(generator);
      q[6 * i + 3 + k] = 0.01 * unit(generator);
    }
    q_dot.segment<3>(6 * i) = spin.cross(Vector3(q.segment<3>(6 * i)));
    q_dot.segment<3>(6 * i + 3) = angle_rates_from_angular_velocity_fixed(Vector3(q.segment<3>(6 * i + 3)), spin);
  }
}

template <typename E>
const Eigen::Matrix<double, 6, 24>& frame_weights(const element::FloatingFrameModel& model) {
  if constexpr (std::is_same_v<E, element::CraigBamptonTrapezoid>) return model.reference->rigid_transpose_mass;
  else return model.reference->geometric_frame_weights;
}

/// Time per call of call(k), k = 0, 1, ...: the best mean over `batches` batches of `calls`
/// calls, so that a machine shared with other jobs reports what an evaluation costs rather
/// than how often the benchmark was descheduled.
template <typename F>
double microseconds_per_call(int calls, F&& call, int batches = 20) {
  double best = 1e300;
  for (int batch = 0, k = 0; batch < batches; ++batch) {
    const auto start = std::chrono::steady_clock::now();
    for (int c = 0; c < calls; ++c, ++k) call(k);
    best = std::min(best, std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() /
                              calls);
  }
  return best;
}

template <element::ElementFormulation E>
void time_formulation(const typename E::Model& model, const Vector24& q, const Vector24& q_dot) {
  typename E::Data data(model);
  // Each call is a new state near the last (as in time integration): perturb q a little.
  Vector24 state = q;
  const auto next_state = [&](int call) { state[call % 24] += (call % 2 ? -1e-7 : 1e-7); };
  const double force_us = microseconds_per_call(10000, [&](int call) {
    next_state(call);
    E::evaluate(model, data, state, q_dot, false);
  });
  const double iterations = double(data.statistics.total_iterations) / double(data.statistics.evaluations);
  const double tangent_us = microseconds_per_call(2000, [&](int call) {
    next_state(call);
    E::evaluate(model, data, state, q_dot, true);
  });
  // The reference: the forces and mass plus one forward pass in 48-direction dual numbers.
  element::Matrix24 dual_q, dual_qdot;
  const double dual_us = microseconds_per_call(50, [&](int call) {
    next_state(call);
    E::evaluate(model, data, state, q_dot, false);
    element::detail::floating_frame_tangents_by_dual_numbers(*model.reference, model.placement,
                                                             frame_weights<E>(model), state, q_dot, data.frame_origin,
                                                             data.frame_orientation, dual_q, dual_qdot);
  });
  E::evaluate(model, data, state, q_dot, true);
  const double difference = std::max((data.force_q - dual_q).norm() / dual_q.norm(),
                                     (data.force_qdot - dual_qdot).norm() / dual_qdot.norm());
  std::printf("%-14s forces+mass %6.2f us   with analytic tangents %6.2f us   with dual-number tangents %7.1f us   "
              "frame Newton iterations/evaluation %.2f   analytic vs dual: %.1e relative\n",
              E::name, force_us, tangent_us, dual_us, iterations, difference);
}

/// The benchmark on the crown element of `tire_file`; \throws what reading the file throws.
void run(const std::string& tire_file) {
  const auto model = crown_element(tire_file);
  Vector24 q, q_dot;
  sample_state(model, q, q_dot);
  std::printf("crown element of %s: %.1f x %.1f mm, 24 DOF, lowest elastic frequency %.0f Hz; compiled for %s\n",
              tire_file.c_str(),
              1e3 * (model.reference->local_nodes[1] - model.reference->local_nodes[0]).norm(),
              1e3 * (model.reference->local_nodes[3] - model.reference->local_nodes[0]).norm(),
              model.reference->omega[0] / (2 * pi), fetire::bench::instruction_set());
  time_formulation<element::CraigBamptonTrapezoid>(model, q, q_dot);
  time_formulation<element::CorotationalTrapezoid>(model, q, q_dot);

  // Accuracy: the two formulations on the same state (they agree to first order in strain).
  element::FloatingFrameData a(model), b(model);
  element::CraigBamptonTrapezoid::evaluate(model, a, q, Vector24::Zero(), false);
  element::CorotationalTrapezoid::evaluate(model, b, q, Vector24::Zero(), false);
  std::printf("difference of elastic forces (corotational vs Craig-Bampton) at 1 %% deformation: %.2e relative, "
              "strain energy %.6e J vs %.6e J\n",
              (a.force - b.force).norm() / a.force.norm(), a.elastic_energy, b.elastic_energy);
}

} // namespace

int main(int argc, char** argv) {
  if (argc > 2 || (argc == 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help"))) {
    std::printf("usage: %s [tire.json]   (default: the bundled %s/tires/195_70R15.json)\n", argv[0], FETIRE_DATA_DIR);
    return argc > 2 ? 1 : 0;
  }
  const std::string tire_file = argc > 1 ? argv[1] : std::string(FETIRE_DATA_DIR) + "/tires/195_70R15.json";
  try {
    run(tire_file);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_element: %s\n", error.what());
    return 1;
  }
  return 0;
}
