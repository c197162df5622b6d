// The wheel's equations (33.4) assembled on the rim (33.2.2): weight, Lagrange's equations of
// the assembled energies, finite-difference Jacobians, rotational symmetry, thread count;
// the inflated equilibrium (KINSOL, Ipopt) and the frequencies and damped eigenvalues
// (33.2.8, 33.3.13.2). One translation unit: every tire test instantiates the same element
// code, which takes minutes to compile.
#include "fetire/tire/assembly.hpp"
#include "fetire/tire/inflation.hpp"
#include "fetire/tire/modes.hpp"
#include "fetire/tire.hpp"  // the umbrella compiles with the parts
#include "fetire/integrate/cvode.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/integrate/ida.hpp"
#include "fetire/integrate/simulation.hpp"
#include "fetire/integrate/state_file.hpp"
#include "fetire/tire/tire_system.hpp"

#include <catch2/catch.hpp>

#include <random>

#include "fetire/element/corotational.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/tire_file.hpp"

using namespace fetire;
using namespace fetire::tire;
using Element = element::CraigBamptonTrapezoid;

namespace {

/// The bundled tire on a coarse mesh (8 x 12: 510 coordinates), so that finite differences
/// over every coordinate stay cheap.
TireDescription coarse_tire() {
  TireDescription tire = io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json");
  tire.mesh.segments = 8;
  tire.mesh.sections = 12;
  tire.fe_options.error_tolerance = 1e-13;  // the finite differences need the frame well below their step
  return tire;
}

/// A deformed state: relative displacements ~1 mm, relative angles ~0.01 rad; the rim
/// displaced and turned (camber, spin, yaw).
template <typename E>
VectorX deformed_coordinates(const TireModel<E>& model, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VectorX q = undeformed_coordinates(model, Vector3(0.3, 0.1, 0.35), Vector3(0.04, 0.7, -0.1));
  for (int k = 0; k < model.rim_first(); ++k) q[k] = unit(generator) * ((k % 6) < 3 ? 1e-3 : 1e-2);
  return q;
}

/// Rates: relative ~0.1 m/s and ~1 rad/s, the rim translating and spinning at 30 rad/s.
template <typename E>
VectorX state_rates(const TireModel<E>& model, unsigned seed) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VectorX q_dot(model.coordinate_count());
  for (Eigen::Index k = 0; k < q_dot.size(); ++k) q_dot[k] = unit(generator) * ((k % 6) < 3 ? 0.1 : 1.0);
  q_dot.segment<3>(model.rim_first() + 3) += Vector3(0.0, 30.0, 0.0);
  return q_dot;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

} // namespace

// The tests of the assembly and the inflation run with both element policies (the element
// seam of the tire, tire/tire_model.hpp); the later ones with the default element.

TEMPLATE_TEST_CASE("tire: the undeformed wheel at rest has no elastic forces and weighs the shell plus the rim",
                   "[tire]", element::CraigBamptonTrapezoid, element::CorotationalTrapezoid) {
  using Element = TestType;
  TireOptions options;
  options.pressure = 0.0;
  const auto model = make_tire_model<Element>(coarse_tire(), options);
  TireData<Element> data(model);
  const VectorX q = undeformed_coordinates(model, Vector3(0.2, -0.1, 0.4), Vector3(0.05, 1.3, 0.2));
  const VectorX zero = VectorX::Zero(q.size());
  reset_element_frames(model, data, q);
  evaluate_tire(model, data, q, zero, zero);
  // Moving r_w moves the whole wheel, so its generalised force is the total weight; a free
  // node's relative position feels its own weight (rim components). F = M q_ddot + k - Q.
  const int rim = model.rim_first();
  const Matrix3 rim_rotation = rotation_312(Vector3(q.segment<3>(rim + 3)));
  const Vector3 weight = (model.shell_mass + model.rim_mass) * model.gravity;
  CHECK((data.residual.template segment<3>(rim) + weight).norm() < 1e-9 * weight.norm());
  double worst = 0.0;  // N; the elastic forces' round-off floor from absolute positions is ~1e-9 N
  for (std::size_t node = 0; node < model.mesh.node_count(); ++node) {
    const std::ptrdiff_t first = model.mesh.node_first_coordinate[node];
    if (first == mesh::no_coordinate) continue;
    const Vector3 own_weight = model.node_mass[node] * model.gravity;
    worst = std::max(worst, (rim_rotation * data.residual.template segment<3>(first) + own_weight).norm());
  }
  CHECK(worst < 1e-6);
  CHECK(model.shell_mass == Approx(8.37).epsilon(0.05));  // the bundled tire (docs/theory/material.md)
  CHECK(data.elastic_energy < 1e-18);

  TireOptions weightless = options;
  weightless.gravity.setZero();
  const auto free_model = make_tire_model<Element>(coarse_tire(), weightless);
  TireData<Element> free_data(free_model);
  reset_element_frames(free_model, free_data, q);
  evaluate_tire(free_model, free_data, q, zero, zero);
  CHECK(free_data.residual.cwiseAbs().maxCoeff() < 1e-6);  // N: round-off of absolute positions only
}

TEMPLATE_TEST_CASE("tire: the assembled forces are Lagrange's equations of the assembled energies",
                   "[tire][slow]", element::CraigBamptonTrapezoid, element::CorotationalTrapezoid) {
  using Element = TestType;
  // Undamped, weightless, no pressure: F(q, q_dot, 0) = d/dt(dT/dq_dot) - dT/dq + dU/dq, with
  // T and U the energies the assembly reports (shell elements + rim), by finite differences.
  TireDescription description = coarse_tire();
  description.damping.beta = 0.0;
  description.damping.modal_damping_ratio = 0.0;
  TireOptions options;
  options.pressure = 0.0;
  options.gravity.setZero();
  const auto model = make_tire_model<Element>(description, options);
  TireData<Element> data(model);
  const VectorX q = deformed_coordinates(model, 5), q_dot = state_rates(model, 6);
  const VectorX zero = VectorX::Zero(q.size());
  reset_element_frames(model, data, q);
  evaluate_tire(model, data, q, q_dot, zero, Evaluate::residual_and_jacobians);
  const VectorX force = data.residual;
  const Eigen::MatrixXd mass = Eigen::MatrixXd(data.mass);

  auto energies = [&](const VectorX& position, const VectorX& rate) {
    evaluate_tire(model, data, position, rate, zero);
    return std::pair{data.kinetic_energy, data.elastic_energy};
  };
  // 2 T = q_dot^T M q_dot
  CHECK(q_dot.dot(mass * q_dot) == Approx(2.0 * energies(q, q_dot).first).epsilon(1e-10));

  const double h = 1e-6, t = 1e-5;
  auto momentum = [&](const VectorX& position, Eigen::Index k) {
    // dT/dq_dot_k: T is quadratic in q_dot, so a central difference of any step is exact
    VectorX plus = q_dot, minus = q_dot;
    plus[k] += 1.0;
    minus[k] -= 1.0;
    return (energies(position, plus).first - energies(position, minus).first) / 2.0;
  };
  double worst = 0.0, scale = force.cwiseAbs().maxCoeff();
  for (Eigen::Index k = 0; k < q.size(); ++k) {
    const double momentum_rate = (momentum(q + t * q_dot, k) - momentum(q - t * q_dot, k)) / (2 * t);
    VectorX plus = q, minus = q;
    plus[k] += h;
    minus[k] -= h;
    const auto [t_plus, u_plus] = energies(plus, q_dot);
    const auto [t_minus, u_minus] = energies(minus, q_dot);
    const double lagrange = momentum_rate - (t_plus - t_minus) / (2 * h) + (u_plus - u_minus) / (2 * h);
    worst = std::max(worst, std::abs(lagrange - force[k]));
  }
  INFO("max |Lagrange - F| = " << worst << " N, max |F| = " << scale << " N");
  CHECK(scale > 1.0);
  CHECK(worst < 1e-5 * scale);
}

TEMPLATE_TEST_CASE("tire: dF/dq (static), dF/dq_dot and M agree with finite differences on the whole tire",
                   "[tire][slow]", element::CraigBamptonTrapezoid, element::CorotationalTrapezoid) {
  using Element = TestType;
  const auto model = make_tire_model<Element>(coarse_tire());  // pressure and gravity on
  TireData<Element> data(model);
  const VectorX zero = VectorX::Zero(model.coordinate_count());
  const double h = 1e-7;

  SECTION("a static state: the complete dF/dq") {
    const VectorX q = deformed_coordinates(model, 1);
    reset_element_frames(model, data, q);
    evaluate_tire(model, data, q, zero, zero, Evaluate::residual_and_jacobians);
    const Eigen::MatrixXd jacobian = Eigen::MatrixXd(data.jacobian_q);
    Eigen::MatrixXd difference(jacobian.rows(), jacobian.cols());
    for (Eigen::Index k = 0; k < q.size(); ++k) {
      VectorX plus = q, minus = q;
      plus[k] += h;
      minus[k] -= h;
      evaluate_tire(model, data, plus, zero, zero);
      const VectorX f_plus = data.residual;
      evaluate_tire(model, data, minus, zero, zero);
      difference.col(k) = (f_plus - data.residual) / (2 * h);
    }
    const double error = max_abs(difference - jacobian), scale = max_abs(jacobian);
    INFO("max |FD - dF/dq| = " << error << ", max |dF/dq| = " << scale);
    CHECK(error < 1e-6 * scale);
    // the pattern holds every nonzero of the difference quotient
    const Eigen::MatrixXd outside = difference.cwiseProduct(
        (Eigen::MatrixXd(data.jacobian_q.cwiseAbs()).array() == 0.0).cast<double>().matrix());
    CHECK(max_abs(outside) < 1e-6 * scale);
  }

  SECTION("a moving state: dF/dq_dot and M exactly") {
    const VectorX q = deformed_coordinates(model, 2), q_dot = state_rates(model, 3);
    std::mt19937 generator(4);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    VectorX q_ddot(q.size());
    for (Eigen::Index k = 0; k < q.size(); ++k) q_ddot[k] = 10.0 * unit(generator);
    reset_element_frames(model, data, q);
    evaluate_tire(model, data, q, q_dot, q_ddot, Evaluate::residual_and_jacobians);
    const VectorX force = data.residual;
    const Eigen::MatrixXd damping = Eigen::MatrixXd(data.jacobian_qdot), mass = Eigen::MatrixXd(data.mass);
    Eigen::MatrixXd damping_fd(q.size(), q.size()), mass_fd(q.size(), q.size());
    for (Eigen::Index k = 0; k < q.size(); ++k) {
      VectorX plus = q_dot, minus = q_dot;
      plus[k] += h;
      minus[k] -= h;
      evaluate_tire(model, data, q, plus, q_ddot);
      const VectorX f_plus = data.residual;
      evaluate_tire(model, data, q, minus, q_ddot);
      damping_fd.col(k) = (f_plus - data.residual) / (2 * h);
      VectorX accelerated = q_ddot;
      accelerated[k] += 1.0;
      evaluate_tire(model, data, q, q_dot, accelerated);
      mass_fd.col(k) = data.residual - force;  // F is linear in q_ddot
    }
    INFO("max |FD - dF/dq_dot| = " << max_abs(damping_fd - damping) << " of " << max_abs(damping));
    CHECK(max_abs(damping_fd - damping) < 1e-6 * max_abs(damping));
    INFO("max |FD - M| = " << max_abs(mass_fd - mass) << " of " << max_abs(mass));
    CHECK(max_abs(mass_fd - mass) < 1e-8 * max_abs(mass));
    CHECK(max_abs(mass - mass.transpose()) < 1e-12 * max_abs(mass));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (mass + mass.transpose()));
    CHECK(eigen.eigenvalues().minCoeff() > 0.0);
  }
}

TEMPLATE_TEST_CASE("tire: every ring is the first one turned (pressure, spin), and threads do not change results",
                   "[tire]", element::CraigBamptonTrapezoid, element::CorotationalTrapezoid) {
  using Element = TestType;
  const auto model = make_tire_model<Element>(coarse_tire());
  const VectorX zero = VectorX::Zero(model.coordinate_count());
  // Rim at rest at the origin, undeformed, inflated, spinning at 40 rad/s: F at section i is
  // F at section 0 turned by the section's rotation (rim components).
  VectorX q_dot = zero;
  q_dot[model.rim_first() + 4] = 40.0;
  const VectorX q = undeformed_coordinates(model);
  TireData<Element> data(model, 1);
  evaluate_tire(model, data, q, q_dot, zero, Evaluate::residual_and_jacobians);
  TireOptions weightless;
  weightless.gravity.setZero();
  const auto symmetric_model = make_tire_model<Element>(coarse_tire(), weightless);
  TireData<Element> symmetric(symmetric_model, 1);
  evaluate_tire(symmetric_model, symmetric, q, q_dot, zero);
  const auto& mesh = model.mesh;
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < mesh.section_count; ++i)
    for (std::size_t j = 1; j < mesh.segment_count; ++j) {
      const auto first = mesh.node_first_coordinate[mesh.node_index(i, j)];
      const auto first0 = mesh.node_first_coordinate[mesh.node_index(0, j)];
      const Vector3 turned = mesh.section_rotation(i) * symmetric.residual.template segment<3>(first0);
      worst = std::max(worst, (symmetric.residual.template segment<3>(first) - turned).norm());
      scale = std::max(scale, turned.norm());
    }
  CHECK(scale > 1.0);  // pressure and centrifugal forces, N
  CHECK(worst < 1e-9 * scale);

  for (unsigned threads : {2u, 3u}) {
    TireData<Element> other(model, threads);
    evaluate_tire(model, other, q, q_dot, zero, Evaluate::residual_and_jacobians);
    CHECK(other.residual == data.residual);  // bitwise
    CHECK(max_abs(Eigen::MatrixXd(other.jacobian_q - data.jacobian_q)) == 0.0);
    CHECK(max_abs(Eigen::MatrixXd(other.jacobian_qdot - data.jacobian_qdot)) == 0.0);
    CHECK(max_abs(Eigen::MatrixXd(other.mass - data.mass)) == 0.0);
  }
}

namespace {

/// The bundled tire with another number of sections, undamped by delta, weightless.
TireModel<Element> bundled_model(std::size_t sections, double pressure) {
  TireDescription tire = io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json");
  if (sections > 0) tire.mesh.sections = sections;
  TireOptions options;
  options.pressure = pressure;
  options.gravity.setZero();  // the manual's frequency analysis: equilibrium at zero coordinates for p = 0
  return make_tire_model<Element>(tire, options);
}

} // namespace

TEMPLATE_TEST_CASE("inflation: KINSOL and Ipopt find the same inflated state, the tire grows",
                   "[tire][slow]", element::CraigBamptonTrapezoid, element::CorotationalTrapezoid) {
  using Element = TestType;
  TireOptions options;
  options.gravity.setZero();
  const auto model = make_tire_model<Element>(coarse_tire(), options);  // 2.2 bar
  TireData<Element> data(model);
  InflationOptions kinsol_options;
  const InflationResult by_kinsol = inflated_equilibrium(model, data, kinsol_options);
  InflationOptions ipopt_options;
  ipopt_options.solver = EquilibriumSolver::ipopt;
  TireData<Element> other(model);
  const InflationResult by_ipopt = inflated_equilibrium(model, other, ipopt_options);
  INFO("KINSOL: " << by_kinsol.solve.message);
  INFO("Ipopt: " << by_ipopt.solve.message);
  CHECK(by_kinsol.solve.converged);
  CHECK(by_ipopt.solve.converged);
  const double largest = by_kinsol.q.head(model.rim_first()).cwiseAbs().maxCoeff();
  CHECK((by_kinsol.q - by_ipopt.q).cwiseAbs().maxCoeff() < 1e-6 * largest);
  // an independent evaluation of the returned state is an equilibrium
  TireData<Element> check(model);
  const VectorX zero = VectorX::Zero(by_kinsol.q.size());
  reset_element_frames(model, check, by_kinsol.q);
  evaluate_tire(model, check, by_kinsol.q, zero, zero);
  const double force_scale = model.pressure * model.mesh.segment_shapes[model.mesh.segment_count / 2].area;
  CHECK(check.residual.head(model.rim_first()).cwiseAbs().maxCoeff() < 1e-6 * force_scale);
  // pressure pushes outward: the tread grows and the section widens
  CHECK(by_kinsol.radius_growth > 0.0);
  CHECK(by_kinsol.section_width > by_kinsol.undeformed_section_width);
  WARN("coarse tire inflated to " << model.pressure << " Pa: radius +" << by_kinsol.radius_growth * 1e3
       << " mm, section width " << by_kinsol.undeformed_section_width * 1e3 << " -> "
       << by_kinsol.section_width * 1e3 << " mm; KINSOL " << by_kinsol.solve.iterations << " iterations, Ipopt "
       << by_ipopt.solve.iterations);
}

TEST_CASE("inflation: a solve that cannot converge says where it stopped and keeps the last iterate", "[tire]") {
  TireOptions options;
  options.gravity.setZero();
  const auto model = make_tire_model<Element>(coarse_tire(), options);
  TireData<Element> data(model);
  InflationOptions too_few;
  too_few.max_iterations = 2;
  too_few.pressure_increments = 2;
  try {
    inflated_equilibrium(model, data, too_few);
    FAIL("two Newton iterations cannot inflate the tire to 1e-9");
  } catch (const InflationError& error) {
    const std::string message = error.what();
    INFO(message);
    CHECK(message.find("pressure increment 1 of 2") != std::string::npos);
    CHECK(message.find("KINSOL") != std::string::npos);
    CHECK(error.result().iterations == 2);
    CHECK(error.result().scaled_residual_max_norm > 1e-9);
    CHECK(error.last_iterate().size() == static_cast<Eigen::Index>(model.coordinate_count()));
    CHECK(error.last_iterate().head(model.rim_first()).cwiseAbs().maxCoeff() > 0.0);  // it moved
  }
}

TEST_CASE("modes without pressure: damping ratio beta omega / 2 (33.13) and overdamping above 2 / beta (33.12)",
          "[tire][slow]") {
  SECTION("every mode of the coarse tire") {
    TireDescription tire = coarse_tire();
    TireOptions options;
    options.pressure = 0.0;
    options.gravity.setZero();
    const auto model = make_tire_model<Element>(tire, options);
    TireData<Element> data(model);
    const double beta = tire.damping.beta;
    REQUIRE(beta > 0.0);
    REQUIRE(tire.damping.modal_damping_ratio == 0.0);
    const VectorX q = undeformed_coordinates(model);
    const auto n = static_cast<int>(model.free_coordinate_count());
    const TireModes modes = tire_modes(model, data, q, n, solve::EigenMethod::dense);
    const double critical = 2.0 / beta;  // omega* (33.12), rad/s
    int underdamped = 0, overdamped = 0;
    double worst_ratio_error = 0.0;
    for (int j = 0; j < n; ++j) {
      const double omega = std::sqrt(modes.natural.eigenvalues[j]);
      if (omega < 0.98 * critical) ++underdamped;
      if (omega > 1.02 * critical) ++overdamped;
    }
    int complex_pairs = 0, real_decaying = 0;
    for (const auto& eigenvalue : modes.damped.eigenvalues) {
      if (eigenvalue.real) {
        CHECK(eigenvalue.overdamped);
        ++real_decaying;
        continue;
      }
      ++complex_pairs;
      const double omega = 2.0 * pi * eigenvalue.undamped_frequency_hz;
      worst_ratio_error = std::max(worst_ratio_error, std::abs(eigenvalue.damping_ratio / (beta * omega / 2.0) - 1.0));
      CHECK(omega < critical);
    }
    INFO(underdamped << " modes below omega* = " << critical << " rad/s, " << overdamped << " above");
    CHECK(underdamped > 10);
    CHECK(overdamped > 10);
    CHECK(complex_pairs >= underdamped);
    CHECK(complex_pairs <= n - overdamped);
    CHECK(real_decaying == 2 * (n - complex_pairs));
    CHECK(worst_ratio_error < 1e-6);
  }
  SECTION("the first ten modes of the bundled tire") {
    const auto model = bundled_model(0, 0.0);
    TireData<Element> data(model);
    const double beta = model.description.damping.beta;
    const TireModes modes = tire_modes(model, data, undeformed_coordinates(model), 10);
    REQUIRE(modes.damped.eigenvalues.size() >= 10);
    for (int j = 0; j < 10; ++j) {
      const auto& eigenvalue = modes.damped.eigenvalues[j];
      const double omega = 2.0 * pi * eigenvalue.undamped_frequency_hz;
      INFO("mode " << j << ": " << eigenvalue.frequency_hz << " Hz, damping ratio " << eigenvalue.damping_ratio);
      CHECK(eigenvalue.damping_ratio == Approx(beta * omega / 2.0).epsilon(0.01));
      CHECK(eigenvalue.undamped_frequency_hz == Approx(modes.natural.frequencies_hz[j]).epsilon(1e-6));
    }
    WARN("bundled tire at 0 bar, first frequencies [Hz]: " << modes.natural.frequencies_hz.head(10).transpose());
  }
}

TEST_CASE("modes: frequencies rise with pressure, refined and symmetrised frequencies are close", "[tire][slow]") {
  const auto deflated = bundled_model(0, 0.0);
  TireData<Element> deflated_data(deflated);
  const TireModes at_zero = tire_modes(deflated, deflated_data, undeformed_coordinates(deflated), 6);

  const auto inflated = bundled_model(0, -1.0);  // the tire file's 2.2 bar
  TireData<Element> data(inflated);
  const InflationResult state = inflated_equilibrium(inflated, data);
  const TireModes at_pressure = tire_modes(inflated, data, state.q, 6);
  WARN("bundled tire: inflated " << state.solve.iterations << " KINSOL iterations, radius +"
       << state.radius_growth * 1e3 << " mm, width " << state.undeformed_section_width * 1e3 << " -> "
       << state.section_width * 1e3 << " mm; frequencies at 0 bar " << at_zero.natural.frequencies_hz.transpose()
       << " Hz, at " << inflated.pressure / 1e5 << " bar " << at_pressure.natural.frequencies_hz.transpose()
       << " Hz (refined " << at_pressure.refined.eigenvalues[0].frequency_hz << ", ...), K asymmetry "
       << at_pressure.natural.asymmetry);
  for (int j = 0; j < 6; ++j) CHECK(at_pressure.natural.frequencies_hz[j] > 1.2 * at_zero.natural.frequencies_hz[j]);
  for (int j = 0; j < 6; ++j)
    CHECK(at_pressure.refined.eigenvalues[j].frequency_hz ==
          Approx(at_pressure.natural.frequencies_hz[j]).epsilon(0.05));
}

TEST_CASE("modes: the first five frequencies converge as n_alpha grows (40, 60, 80)", "[tire][slow]") {
  std::vector<Eigen::VectorXd> frequencies;
  for (std::size_t sections : {40u, 60u, 80u}) {
    const auto model = bundled_model(sections, 0.0);
    TireData<Element> data(model);
    frequencies.push_back(tire_modes(model, data, undeformed_coordinates(model), 5).natural.frequencies_hz);
  }
  WARN("first five frequencies [Hz] at n_alpha 40: " << frequencies[0].transpose() << "; 60: "
       << frequencies[1].transpose() << "; 80: " << frequencies[2].transpose());
  // Observed order of convergence p from the three meshes (h ~ 1 / n_alpha):
  // (f40 - f60) / (f60 - f80) = (40^-p - 60^-p) / (60^-p - 80^-p); a consistent element
  // converges at p ~ 2 in the mesh size.
  auto change_ratio = [](double p) {
    return (std::pow(40.0, -p) - std::pow(60.0, -p)) / (std::pow(60.0, -p) - std::pow(80.0, -p));
  };
  for (int j = 0; j < 5; ++j) {
    const double coarse_change = frequencies[0][j] - frequencies[1][j];
    const double fine_change = frequencies[1][j] - frequencies[2][j];
    INFO("mode " << j << ": changes " << coarse_change << " Hz, " << fine_change << " Hz");
    CHECK(std::abs(fine_change) < std::abs(coarse_change));
    REQUIRE(coarse_change * fine_change > 0.0);  // monotone
    const double ratio = coarse_change / fine_change;
    CHECK(ratio > change_ratio(1.5));
    CHECK(ratio < change_ratio(3.5));
  }
}

namespace {

/// The history of a crown node's relative displacement (rim components) at the sample times.
template <template <class> class IntegratorT>
std::vector<Vector3> crown_history(const TireModel<Element>& model, const VectorX& q0,
                                   const typename IntegratorT<TireSystem<Element>>::Options& options,
                                   const std::vector<double>& times, integrate::IntegratorStatistics& statistics) {
  TireData<Element> data(model);
  TireSystem<Element> system(model, data, Eigen::Matrix<double, 6, 1>::Zero());
  reset_element_frames(model, data, system.wheel_coordinates(q0));
  IntegratorT<TireSystem<Element>> integrator(system, options, 0.0, q0, VectorX::Zero(q0.size()));
  const auto crown = model.mesh.node_first_coordinate[model.mesh.node_index(0, model.mesh.segment_count / 2)];
  std::vector<Vector3> history;
  for (double t : times) {
    while (integrator.time() < t - 1e-12) integrator.step(t);
    const VectorX& q = integrator.q();
    history.push_back(q.segment<3>(crown));
  }
  statistics = integrator.statistics();
  return history;
}

} // namespace

TEST_CASE("dynamics: IDA, CVODE and generalized-alpha agree on the inflated tire released from a deformed state",
          "[tire][slow]") {
  TireOptions options;
  options.gravity.setZero();
  const auto model = make_tire_model<Element>(coarse_tire(), options);
  TireData<Element> data(model);
  const InflationResult inflated = inflated_equilibrium(model, data);
  // Released from the equilibrium plus 1 mm along the lowest mode (rim fixed).
  const TireModes modes = tire_modes(model, data, inflated.q, 1);
  VectorX shape = modes.natural.shapes.col(0);
  double largest = 0.0;
  for (Eigen::Index k = 0; k < shape.size(); k += 6) largest = std::max(largest, shape.segment<3>(k).norm());
  const VectorX q0 = VectorX(inflated.q.head(model.rim_first())) + (1e-3 / largest) * shape;
  const double period = 1.0 / modes.natural.frequencies_hz[0];
  std::vector<double> times;
  for (int k = 1; k <= 8; ++k) times.push_back(0.25 * period * k);  // two periods of the lowest mode

  integrate::IntegratorStatistics ida_statistics, cvode_statistics, alpha_statistics;
  integrate::IdaOptions ida_options;
  ida_options.relative_tolerance = 1e-7;
  ida_options.absolute_tolerance = 1e-9;
  ida_options.rate_absolute_tolerance = 1e-6;
  const auto by_ida = crown_history<integrate::Ida>(model, q0, ida_options, times, ida_statistics);
  integrate::CvodeOptions cvode_options;
  cvode_options.relative_tolerance = 1e-7;
  cvode_options.absolute_tolerance = 1e-9;
  cvode_options.rate_absolute_tolerance = 1e-6;
  const auto by_cvode = crown_history<integrate::Cvode>(model, q0, cvode_options, times, cvode_statistics);
  integrate::GeneralizedAlphaOptions alpha_options;
  alpha_options.rho_infinity = 0.9;
  alpha_options.step = period / 400.0;
  const auto by_alpha = crown_history<integrate::GeneralizedAlpha>(model, q0, alpha_options, times, alpha_statistics);

  double amplitude = 0.0, ida_cvode = 0.0, ida_alpha = 0.0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const Vector3 start = q0.segment<3>(model.mesh.node_first_coordinate[model.mesh.node_index(0, model.mesh.segment_count / 2)]);
    amplitude = std::max(amplitude, (by_ida[k] - start).norm());
    ida_cvode = std::max(ida_cvode, (by_ida[k] - by_cvode[k]).norm());
    ida_alpha = std::max(ida_alpha, (by_ida[k] - by_alpha[k]).norm());
  }
  WARN("inflated coarse tire, lowest mode " << modes.natural.frequencies_hz[0] << " Hz, crown amplitude "
       << amplitude * 1e3 << " mm; max difference IDA-CVODE " << ida_cvode * 1e3 << " mm, IDA-alpha "
       << ida_alpha * 1e3 << " mm; steps IDA " << ida_statistics.steps << " (" << ida_statistics.factorizations
       << " factorizations), CVODE " << cvode_statistics.steps << " (" << cvode_statistics.factorizations
       << "), alpha " << alpha_statistics.steps << " (" << alpha_statistics.factorizations << ")");
  CHECK(amplitude > 1e-4);                // it moves
  CHECK(ida_cvode < 0.01 * amplitude);    // both BDF codes at 1e-7
  CHECK(ida_alpha < 0.02 * amplitude);    // second-order method, 400 steps per period
}

TEST_CASE("dynamics: equilibrium by integration (33.3.13.2.1) agrees with the KINSOL equilibrium", "[tire][slow]") {
  TireOptions options;
  options.gravity.setZero();
  const auto model = make_tire_model<Element>(coarse_tire(), options);
  TireData<Element> data(model);
  const InflationResult by_kinsol = inflated_equilibrium(model, data);

  // The manual's fallback: hub fixed, zero coordinates, integrate until the kinetic energy has
  // died away (internal damping beta and the method's high-frequency dissipation).
  TireData<Element> dynamic_data(model);
  TireSystem<Element> system(model, dynamic_data, Eigen::Matrix<double, 6, 1>::Zero());
  integrate::GeneralizedAlphaOptions alpha;
  alpha.rho_infinity = 0.5;
  alpha.step = 5e-4;
  alpha.keep_decomposition_steps = 20;
  integrate::EquilibriumByIntegrationOptions settle;
  settle.kinetic_energy_threshold = 1e-10;  // J
  settle.settle_time = 0.01;
  settle.maximum_time = 3.0;
  const auto result = integrate::equilibrium_by_integration<integrate::GeneralizedAlpha>(
      system, alpha, 0.0, VectorX::Zero(system.size()), settle);
  INFO(result.run.message);
  REQUIRE(result.converged);
  const VectorX difference = result.q - by_kinsol.q.head(system.size());
  const double largest = by_kinsol.q.head(system.size()).cwiseAbs().maxCoeff();
  WARN("equilibrium by integration: settled at t = " << result.time << " s (" << result.run.steps
       << " steps); max difference to KINSOL " << difference.cwiseAbs().maxCoeff() << " of max |q| " << largest);
  CHECK(difference.cwiseAbs().maxCoeff() < 1e-4 * largest);
}

TEST_CASE("state files: a tire state loads on its own mesh and is refused on another mesh or another tire",
          "[tire][fast]") {
  TireOptions options;
  const auto model = make_tire_model<Element>(coarse_tire(), options);
  TireDescription finer = coarse_tire();
  finer.mesh.sections = 16;
  const auto finer_model = make_tire_model<Element>(finer, options);
  // Same mesh size, another tire: the profile 1 % larger.
  TireDescription larger = coarse_tire();
  for (auto& piece : larger.profile.pieces)
    for (auto& point : piece.points) point *= 1.01;
  larger.tread.overall_diameter *= 1.01;
  const auto larger_model = make_tire_model<Element>(larger, options);

  const std::string signature = mesh_signature(model);
  CHECK(signature.find("n_s=8") != std::string::npos);
  CHECK(signature.find("n_alpha=12") != std::string::npos);
  CHECK(signature.find("coordinates=" + std::to_string(model.coordinate_count())) != std::string::npos);
  CHECK(signature.find("craig-bampton") != std::string::npos);
  CHECK(mesh_signature(make_tire_model<Element>(coarse_tire(), options)) == signature);  // reproducible
  CHECK(mesh_signature(larger_model) != signature);

  integrate::State state;
  state.time = 0.25;
  state.q = deformed_coordinates(model, 3);
  state.q_dot = state_rates(model, 4);
  const std::string path = FETIRE_TEST_OUTPUT_DIR "/tire_state.json";
  integrate::save_state(path, state, signature);
  const integrate::State loaded =
      integrate::load_state(path, mesh_signature(model), static_cast<Eigen::Index>(model.coordinate_count()));
  CHECK(loaded.time == state.time);
  CHECK(loaded.q == state.q);
  CHECK(loaded.q_dot == state.q_dot);
  const auto refused_message = [&](const auto& other) {
    try {
      integrate::load_state(path, mesh_signature(other), static_cast<Eigen::Index>(other.coordinate_count()));
    } catch (const FileError& error) {
      return std::string(error.what());
    }
    return std::string("loaded");
  };
  const std::string on_finer = refused_message(finer_model);
  INFO(on_finer);
  CHECK(on_finer.find("n_alpha=12") != std::string::npos);  // names the state's mesh
  CHECK(on_finer.find("n_alpha=16") != std::string::npos);  // and the model's
  const std::string on_larger = refused_message(larger_model);
  INFO(on_larger);
  CHECK(on_larger.find(path) != std::string::npos);
  CHECK(on_larger != "loaded");
}
