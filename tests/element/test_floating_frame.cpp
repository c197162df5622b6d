#include "fetire/element/craig_bampton.hpp"
#include "fetire/element/corotational.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include "element_samples.hpp"
#include "fetire/element.hpp" // the umbrella compiles with the parts

using namespace fetire;
using element::CorotationalTrapezoid;
using element::CraigBamptonTrapezoid;
using element::Matrix24;
using element::Vector24;

namespace {

template <typename E>
typename E::Data evaluated(const typename E::Model& model, const Vector24& q, const Vector24& q_dot, bool tangents) {
  typename E::Data data(model);
  E::evaluate(model, data, q, q_dot, tangents);
  return data;
}

/// Moment (inertial components) equivalent to generalised forces on the 3-1-2 angles:
/// delta W = m . G delta pi, so f_pi = G^T m.
Vector3 moment_of(const Vector24& q, const Vector24& force, int node) {
  const Vector3 angles = q.segment<3>(6 * node + 3);
  return angular_velocity_matrix_fixed(angles).transpose().partialPivLu().solve(Vector3(force.segment<3>(6 * node + 3)));
}

} // namespace

TEMPLATE_TEST_CASE("pure rigid motion gives no deformation and no elastic force", "[element][fast]",
                   CraigBamptonTrapezoid, CorotationalTrapezoid) {
  const auto model = test::sample_model(test::trapezoid_nodes());
  const Vector24 q0 = test::reference_coordinates(model);
  const Matrix3 Q = rotation_312(Vector3(0.7, -0.6, 0.7)); // about 1 rad about a skew axis
  REQUIRE(std::acos((Q.trace() - 1.0) / 2.0) > 0.95);
  const Vector24 q = test::rigidly_moved(q0, Q, Vector3(0.3, -1.0, 2.0));
  const element::FloatingFrameData data = evaluated<TestType>(model, q, Vector24::Zero(), false);
  CHECK(data.dq.norm() < 1e-12);
  CHECK(data.elastic_energy < 1e-20);
  CHECK(data.force.norm() < 1e-8);
}

TEMPLATE_TEST_CASE("a large rigid rotation and translation of a deformed element leaves dq and the elastic forces unchanged",
                   "[element][fast]", CraigBamptonTrapezoid, CorotationalTrapezoid) {
  const auto model = test::sample_model(test::trapezoid_nodes());
  const Vector24 q = test::deformed(test::reference_coordinates(model), 5e-4, 0.03);
  const Matrix3 Q = rotation_312(Vector3(0.7, -0.6, 0.7));
  const Vector24 moved = test::rigidly_moved(q, Q, Vector3(0.3, -1.0, 2.0));
  const element::FloatingFrameData a = evaluated<TestType>(model, q, Vector24::Zero(), false);
  const element::FloatingFrameData b = evaluated<TestType>(model, moved, Vector24::Zero(), false);
  REQUIRE(a.elastic_energy > 1e-3);
  CHECK((a.dq - b.dq).norm() < 1e-10 * a.dq.norm());
  CHECK(b.elastic_energy == Approx(a.elastic_energy).epsilon(1e-10));
  double force_scale = a.force.norm();
  for (int i = 0; i < 4; ++i) {
    CHECK((Vector3(b.force.segment<3>(6 * i)) - Q * Vector3(a.force.segment<3>(6 * i))).norm() < 1e-9 * force_scale);
    CHECK((moment_of(moved, b.force, i) - Q * moment_of(q, a.force, i)).norm() < 1e-9 * force_scale);
  }
}

TEMPLATE_TEST_CASE("the frame solve restarts from the nodes' geometry when its warm start is radians away",
                   "[element][fast]", CraigBamptonTrapezoid, CorotationalTrapezoid) {
  // The rig's case: the element data keep the frame of the last evaluation, and the state has
  // jumped by a rigid turn of 3 rad. From there the warm-started Newton needs about 10
  // iterations; with the limit at 6 it fails, the restart from the geometric estimate (Kabsch,
  // within 0.05 rad) converges in fewer, and the result is the rigidly rotated one.
  auto model = test::sample_model(test::trapezoid_nodes());
  model.max_iterations = 6;
  const Vector24 q = test::deformed(test::reference_coordinates(model), 5e-4, 0.03);
  typename TestType::Data data(model);
  TestType::evaluate(model, data, q, Vector24::Zero(), false);
  const element::FloatingFrameData a = data;
  REQUIRE(a.statistics.restarts == 0);
  const Matrix3 Q = Eigen::AngleAxisd(3.0, Vector3(0.3, 1.0, -0.2).normalized()).toRotationMatrix();
  const Vector24 moved = test::rigidly_moved(q, Q, Vector3(0.3, -1.0, 2.0));
  TestType::evaluate(model, data, moved, Vector24::Zero(), false);
  const element::FloatingFrameData& b = data;
  INFO("restarts " << b.statistics.restarts << ", iterations " << b.statistics.last_iterations);
  CHECK(b.statistics.restarts == 1);
  CHECK(b.elastic_energy == Approx(a.elastic_energy).epsilon(1e-10));
  CHECK((b.dq - a.dq).norm() < 1e-10 * a.dq.norm());
  const double force_scale = a.force.norm();
  for (int i = 0; i < 4; ++i) {
    CHECK((Vector3(b.force.segment<3>(6 * i)) - Q * Vector3(a.force.segment<3>(6 * i))).norm() < 1e-9 * force_scale);
    CHECK((moment_of(moved, b.force, i) - Q * moment_of(q, a.force, i)).norm() < 1e-9 * force_scale);
  }
  // The geometric estimate alone lies near the solved frame (a deformed element: not on it).
  Vector3 origin;
  Matrix3 orientation;
  element::detail::geometric_frame_estimate(*model.reference, moved, origin, orientation);
  const Eigen::AngleAxisd difference(Matrix3(orientation.transpose() * b.frame_orientation));
  CHECK(difference.angle() < 0.05);
  CHECK((origin - b.frame_origin).norm() < 0.05 * model.reference->size);
}

TEMPLATE_TEST_CASE("the element is in equilibrium: elastic forces have no resultant force or moment", "[element][fast]",
                   CraigBamptonTrapezoid, CorotationalTrapezoid) {
  const auto model = test::sample_model(test::distorted_nodes());
  const Vector24 q = test::deformed(test::reference_coordinates(model), 1e-3, 0.05, 3);
  const element::FloatingFrameData data = evaluated<TestType>(model, q, Vector24::Zero(), false);
  Vector3 force = Vector3::Zero(), moment = Vector3::Zero();
  for (int i = 0; i < 4; ++i) {
    const Vector3 f = data.force.segment<3>(6 * i);
    force += f;
    moment += Vector3(q.segment<3>(6 * i)).cross(f) + moment_of(q, data.force, i);
  }
  CHECK(force.norm() < 1e-9 * data.force.norm());
  CHECK(moment.norm() < 1e-9 * data.force.norm());
}

TEMPLATE_TEST_CASE("M_k is symmetric positive definite at a deformed, rotating state", "[element][fast]",
                   CraigBamptonTrapezoid, CorotationalTrapezoid) {
  const auto model = test::sample_model(test::trapezoid_nodes());
  const Vector24 q = test::deformed(test::reference_coordinates(model), 1e-3, 0.05);
  const Vector24 q_dot = test::spinning_rates(q, Vector3(30.0, -80.0, 20.0), 0.5);
  const element::FloatingFrameData data = evaluated<TestType>(model, q, q_dot, false);
  CHECK((data.mass - data.mass.transpose()).norm() < 1e-14 * data.mass.norm());
  const Eigen::SelfAdjointEigenSolver<Matrix24> eigen(data.mass);
  CHECK(eigen.eigenvalues().minCoeff() > 0.0);
  // Total mass: a rigid translation has kinetic energy 1/2 m v^2.
  Vector24 translation = Vector24::Zero();
  for (int i = 0; i < 4; ++i) translation.segment<3>(6 * i) = Vector3(0.3, -0.2, 0.5);
  const double total_mass = translation.dot(data.mass * translation) / Vector3(0.3, -0.2, 0.5).squaredNorm();
  double area = 0.0;
  const auto& p = model.reference->local_nodes;
  for (int k = 0; k < 4; ++k) area += 0.5 * (p[k].x() * p[(k + 1) % 4].y() - p[(k + 1) % 4].x() * p[k].y());
  CHECK(total_mass == Approx(area * test::tire_like_laminate().mass_per_area).epsilon(1e-10));
}

TEMPLATE_TEST_CASE("dk/dq and dk/dq_dot agree with central finite differences at a strongly deformed, rotating state",
                   "[element][fast]", CraigBamptonTrapezoid, CorotationalTrapezoid) {
  const auto model = test::sample_model(test::trapezoid_nodes(), element::ElementDamping{1e-4, 0.05});
  const Vector24 q = test::deformed(test::reference_coordinates(model), 1e-3, 0.08);
  const Vector24 q_dot = test::spinning_rates(q, Vector3(40.0, -90.0, 25.0), 2.0);
  const element::FloatingFrameData data = evaluated<TestType>(model, q, q_dot, true);
  Matrix24 fd_q, fd_qdot;
  const double h = 1e-6;
  for (int k = 0; k < 24; ++k) {
    Vector24 plus = q, minus = q;
    plus[k] += h;
    minus[k] -= h;
    fd_q.col(k) = (evaluated<TestType>(model, plus, q_dot, false).force -
                   evaluated<TestType>(model, minus, q_dot, false).force) / (2 * h);
    Vector24 rate_plus = q_dot, rate_minus = q_dot;
    rate_plus[k] += h;
    rate_minus[k] -= h;
    fd_qdot.col(k) = (evaluated<TestType>(model, q, rate_plus, false).force -
                      evaluated<TestType>(model, q, rate_minus, false).force) / (2 * h);
  }
  INFO("|dk/dq| = " << data.force_q.norm() << ", error " << (data.force_q - fd_q).norm());
  CHECK((data.force_q - fd_q).norm() < 1e-6 * data.force_q.norm());
  INFO("|dk/dqdot| = " << data.force_qdot.norm() << ", error " << (data.force_qdot - fd_qdot).norm());
  CHECK((data.force_qdot - fd_qdot).norm() < 1e-6 * data.force_qdot.norm());
}

TEMPLATE_TEST_CASE("forces follow from the energies: k_elastic = dU/dq and k_inertia = d/dt(M_k q_dot) - dT/dq",
                   "[element][fast]", CraigBamptonTrapezoid, CorotationalTrapezoid) {
  const auto model = test::sample_model(test::distorted_nodes()); // beta = delta = 0
  const Vector24 q = test::deformed(test::reference_coordinates(model), 1e-3, 0.06, 5);
  const Vector24 q_dot = test::spinning_rates(q, Vector3(-60.0, 45.0, 70.0), 1.0, 13);
  const element::FloatingFrameData at_rest = evaluated<TestType>(model, q, Vector24::Zero(), false);
  const element::FloatingFrameData moving = evaluated<TestType>(model, q, q_dot, false);
  const double h = 1e-6;
  Vector24 dU_dq, dT_dq;
  for (int k = 0; k < 24; ++k) {
    Vector24 plus = q, minus = q;
    plus[k] += h;
    minus[k] -= h;
    const element::FloatingFrameData p = evaluated<TestType>(model, plus, q_dot, false), m = evaluated<TestType>(model, minus, q_dot, false);
    dU_dq[k] = (p.elastic_energy - m.elastic_energy) / (2 * h);
    dT_dq[k] = (p.kinetic_energy - m.kinetic_energy) / (2 * h);
  }
  CHECK((at_rest.force - dU_dq).norm() < 1e-6 * at_rest.force.norm());
  // d/dt of the momentum along q(t) = q + t q_dot (q_ddot = 0).
  const element::FloatingFrameData ahead = evaluated<TestType>(model, Vector24(q + h * q_dot), q_dot, false);
  const element::FloatingFrameData behind = evaluated<TestType>(model, Vector24(q - h * q_dot), q_dot, false);
  const Vector24 momentum_rate = (ahead.mass * q_dot - behind.mass * q_dot) / (2 * h);
  const Vector24 inertia = moving.force - at_rest.force;
  REQUIRE(inertia.norm() > 1e-6);
  CHECK((inertia - (momentum_rate - dT_dq)).norm() < 1e-6 * inertia.norm());
  CHECK(moving.kinetic_energy == Approx(0.5 * q_dot.dot(moving.mass * q_dot)).epsilon(1e-12));
}

TEMPLATE_TEST_CASE("linearised at rest, every elastic mode has damping ratio (delta + beta omega) / 2 (33.13)",
                   "[element][fast]", CraigBamptonTrapezoid, CorotationalTrapezoid) {
  for (const auto damping : {element::ElementDamping{2e-6, 0.0}, element::ElementDamping{1e-6, 0.02}}) {
    const auto model = test::sample_model(test::trapezoid_nodes(), damping);
    const Vector24 q = test::reference_coordinates(model);
    const element::FloatingFrameData data = evaluated<TestType>(model, q, Vector24::Zero(), true);
    // Modes of the linearised element M x'' + C x' + K x = 0 with K = dk/dq, C = dk/dq_dot.
    const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix24> modes(data.force_q, data.mass);
    const Matrix24& phi = modes.eigenvectors(); // M-orthonormal
    const Matrix24 modal_damping = phi.transpose() * data.force_qdot * phi;
    const auto& omega = model.reference->omega;
    const double largest = modal_damping.diagonal().cwiseAbs().maxCoeff();
    for (int k = 0; k < 6; ++k) CHECK(std::sqrt(std::abs(modes.eigenvalues()[k])) < 1e-6 * omega[0]); // rigid
    for (int k = 6; k < 24; ++k) {
      const double omega_k = std::sqrt(modes.eigenvalues()[k]);
      CHECK(omega_k == Approx(omega[k - 6]).epsilon(1e-9));
      const double zeta = modal_damping(k, k) / (2.0 * omega_k);
      CHECK(zeta == Approx((damping.delta + damping.beta * omega_k) / 2.0).epsilon(1e-8));
      for (int j = 0; j < 24; ++j)
        if (j != k) CHECK(std::abs(modal_damping(j, k)) < 1e-10 * largest);
    }
  }
}
