#include "fetire/core/rotation.hpp"  // first: the header compiles alone
#include "fetire/core.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

using fetire::Matrix3;
using fetire::Vector3;

namespace {

constexpr double half_pi = fetire::pi / 2;
const Vector3 e_x = Vector3::UnitX(), e_y = Vector3::UnitY(), e_z = Vector3::UnitZ();

/// Angles with pi_x in (-limit_x, limit_x) and pi_y, pi_z in (-pi, pi); fixed seed.
std::vector<Vector3> random_angles(int count, double limit_x, unsigned seed = 20240611u) {
  std::mt19937 engine(seed);
  std::uniform_real_distribution<double> x(-limit_x, limit_x), yz(-fetire::pi, fetire::pi);
  std::vector<Vector3> samples;
  for (int i = 0; i < count; ++i) {
    const double px = x(engine), py = yz(engine), pz = yz(engine);
    samples.emplace_back(px, py, pz);
  }
  return samples;
}

double max_abs(const Matrix3& m) { return m.cwiseAbs().maxCoeff(); }

/// |fd - exact| relative to |exact|, with an absolute floor of 1 for entries near zero.
double relative_error(const Matrix3& fd, const Matrix3& exact) {
  return max_abs(fd - exact) / std::max(1.0, max_abs(exact));
}

constexpr double fd_step = 1e-6;
constexpr double fd_tolerance = 1e-8;

} // namespace

TEST_CASE("skew(a) b = a x b and unskew inverts skew", "[core][fast]") {
  for (const Vector3& a : random_angles(50, 3.0, 1u)) {
    const Vector3 b = a.reverse() + Vector3(0.3, -1.1, 2.0);
    CHECK((fetire::skew(a) * b - a.cross(b)).norm() <= 1e-14);
    CHECK((fetire::skew(a) + fetire::skew(a).transpose()).norm() == 0.0);
    CHECK(fetire::unskew(fetire::skew(a)) == a);
  }
  // unskew takes the axial vector of the skew-symmetric part; the symmetric part is ignored.
  Matrix3 m;
  m << 1, 2, 3, 4, 5, 6, 7, 8, 10;
  const Matrix3 symmetric = m + m.transpose();
  CHECK((fetire::unskew(Matrix3(m + symmetric)) - fetire::unskew(m)).norm() <= 1e-14);
  CHECK((fetire::skew(fetire::unskew(m)) - (m - m.transpose()) / 2).norm() <= 1e-14);
}

TEST_CASE("axis rotations are right-handed", "[core][fast]") {
  CHECK((fetire::rotation_x(half_pi) * e_y - e_z).norm() <= 1e-15);
  CHECK((fetire::rotation_y(half_pi) * e_z - e_x).norm() <= 1e-15);
  CHECK((fetire::rotation_z(half_pi) * e_x - e_y).norm() <= 1e-15);
  CHECK((fetire::rotation_x(0.4) * e_x - e_x).norm() == 0.0);
  CHECK((fetire::rotation_y(0.4) * e_y - e_y).norm() == 0.0);
  CHECK((fetire::rotation_z(0.4) * e_z - e_z).norm() == 0.0);
}

TEST_CASE("rotation_312 applies z, then the new x, then the new y", "[core][fast]") {
  // Storage by axis: pi = (pi_x, pi_y, pi_z).
  CHECK((fetire::rotation_312(Vector3(0, 0, half_pi)) * e_x - e_y).norm() <= 1e-15);
  // Rz Rx: e_y -> e_z (in the order Rx Rz it would go to -e_x).
  CHECK((fetire::rotation_312(Vector3(half_pi, 0, half_pi)) * e_y - e_z).norm() <= 1e-15);
  // Rz Ry: e_z -> e_y (the order Ry Rz would give e_x).
  CHECK((fetire::rotation_312(Vector3(0, half_pi, half_pi)) * e_z - e_y).norm() <= 1e-15);
  // All three at 90 deg, worked by hand: columns are the rotated axes in the fixed frame.
  Matrix3 by_hand;
  by_hand << -1, 0, 0,
              0, 0, 1,
              0, 1, 0;
  CHECK(max_abs(fetire::rotation_312(Vector3(half_pi, half_pi, half_pi)) - by_hand) <= 1e-15);
  // The spin about the wheel axis Y keeps Y.
  CHECK((fetire::rotation_312(Vector3(0, 7.5, 0)) * e_y - e_y).norm() <= 1e-15);

  for (const Vector3& p : random_angles(100, fetire::pi)) {
    const Matrix3 product = fetire::rotation_z(p.z()) * fetire::rotation_x(p.x()) *
                            fetire::rotation_y(p.y());
    CHECK(max_abs(fetire::rotation_312(p) - product) <= 1e-15);
  }
}

TEST_CASE("A is orthogonal with det A = 1", "[core][fast]") {
  for (const Vector3& p : random_angles(1000, fetire::pi)) {
    const Matrix3 a = fetire::rotation_312(p);
    CHECK(max_abs(a.transpose() * a - Matrix3::Identity()) <= 1e-14);
    CHECK(std::abs(a.determinant() - 1.0) <= 1e-14);
  }
}

TEST_CASE("angles_312 inverts rotation_312 on the principal branch", "[core][fast]") {
  for (const Vector3& p : random_angles(1000, half_pi * (1 - 1e-6))) {
    const Vector3 back = fetire::angles_312(fetire::rotation_312(p));
    // Round-off in pi_y and pi_z grows as 1 / cos(pi_x) towards gimbal lock.
    CHECK((back - p).cwiseAbs().maxCoeff() <= 1e-14 / std::cos(p.x()));
  }
}

TEST_CASE("angles_312 of a product of rotations rebuilds the product", "[core][fast]") {
  const auto first = random_angles(300, fetire::pi, 7u);
  const auto second = random_angles(300, fetire::pi, 8u);
  for (std::size_t i = 0; i < first.size(); ++i) {
    const Matrix3 product = fetire::rotation_312(first[i]) * fetire::rotation_312(second[i]);
    const Vector3 p = fetire::angles_312(product);
    CHECK(std::abs(p.x()) <= half_pi);
    CHECK(std::abs(p.y()) <= fetire::pi);
    CHECK(std::abs(p.z()) <= fetire::pi);
    CHECK(max_abs(fetire::rotation_312(p) - product) <= 1e-14);
  }
}

TEST_CASE("angles_312 near a previous angle unwraps pi_y and pi_z by 2 pi", "[core][fast]") {
  const Vector3 spinning(0.3, 7.5, -0.4);
  const Matrix3 a = fetire::rotation_312(spinning);
  // The principal branch folds pi_y back into (-pi, pi] ...
  CHECK(std::abs(fetire::angles_312(a).y() - (7.5 - 2 * fetire::pi)) <= 1e-13);
  // ... the nearest branch keeps the accumulated spin.
  CHECK((fetire::angles_312(a, Vector3(0.3, 7.4, -0.4)) - spinning).norm() <= 1e-13);

  const Vector3 many_turns(-0.2, 7.5 + 20 * fetire::pi, -0.4 - 4 * fetire::pi);
  const Vector3 previous = many_turns + Vector3(0.05, -2.9, 3.0);  // within pi of the truth
  CHECK((fetire::angles_312(fetire::rotation_312(many_turns), previous) - many_turns).norm() <=
        1e-12);

  // A wheel spun through ten turns in steps of 0.1 rad: each step starts from the last.
  Vector3 tracked(0.1, 0.0, 0.2);
  for (int step = 1; step <= 630; ++step) {
    const Vector3 exact(0.1, 0.1 * step, 0.2);
    tracked = fetire::angles_312(fetire::rotation_312(exact), tracked);
    REQUIRE((tracked - exact).norm() <= 1e-12);
  }
}

TEST_CASE("rotation_312_partials match central finite differences", "[core][fast]") {
  for (const Vector3& p : random_angles(100, fetire::pi, 3u)) {
    const auto partials = fetire::rotation_312_partials(p);
    for (int k = 0; k < 3; ++k) {
      const Vector3 h = fd_step * Vector3::Unit(k);
      const Matrix3 fd = (fetire::rotation_312(Vector3(p + h)) -
                          fetire::rotation_312(Vector3(p - h))) / (2 * fd_step);
      CHECK(relative_error(fd, partials[static_cast<std::size_t>(k)]) <= fd_tolerance);
    }
  }
}

TEST_CASE("G and G' give the angular velocity of A along a trajectory", "[core][fast]") {
  // skew(omega) = A_dot A^T (fixed-frame components), skew(omega') = A^T A_dot (rotated frame),
  // with A_dot by central differences along pi(t) = pi0 + t pi_dot.
  const auto rates = random_angles(100, 3.0, 4u);
  const auto starts = random_angles(100, 1.4, 5u);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const Vector3& pi0 = starts[i];
    const Vector3& pi_dot = rates[i];
    const Matrix3 a = fetire::rotation_312(pi0);
    const Matrix3 a_dot = (fetire::rotation_312(Vector3(pi0 + fd_step * pi_dot)) -
                           fetire::rotation_312(Vector3(pi0 - fd_step * pi_dot))) / (2 * fd_step);
    const Vector3 omega = fetire::angular_velocity_matrix_fixed(pi0) * pi_dot;
    const Vector3 omega_body = fetire::angular_velocity_matrix_body(pi0) * pi_dot;
    CHECK(relative_error(a_dot * a.transpose(), fetire::skew(omega)) <= fd_tolerance);
    CHECK(relative_error(a.transpose() * a_dot, fetire::skew(omega_body)) <= fd_tolerance);
  }
}

TEST_CASE("G = A G'", "[core][fast]") {
  for (const Vector3& p : random_angles(200, fetire::pi, 6u)) {
    CHECK(max_abs(fetire::angular_velocity_matrix_fixed(p) -
                  fetire::rotation_312(p) * fetire::angular_velocity_matrix_body(p)) <= 1e-15);
  }
}

TEST_CASE("G of a rotation matrix's entries equals G of its angles", "[core][fast]") {
  // Every branch of pi_x in (-pi/2, pi/2) and a full turn of pi_y and pi_z: the trig-free form
  // that the tire's symmetry maps use (tire/tire_system.hpp) against the one of the angles.
  for (const Vector3& p : random_angles(200, half_pi - 0.05)) {
    const Matrix3 a = fetire::rotation_312(p);
    CHECK(max_abs(fetire::angular_velocity_matrix_fixed_of_rotation(a) - fetire::angular_velocity_matrix_fixed(p)) <
          1e-14);
  }
}

TEST_CASE("G_dot and G'_dot match central differences in time", "[core][fast]") {
  const auto rates = random_angles(100, 3.0, 9u);
  const auto starts = random_angles(100, fetire::pi, 10u);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const Vector3& pi0 = starts[i];
    const Vector3& pi_dot = rates[i];
    const Vector3 ahead = pi0 + fd_step * pi_dot, behind = pi0 - fd_step * pi_dot;
    const Matrix3 g_dot_fd = (fetire::angular_velocity_matrix_fixed(ahead) -
                              fetire::angular_velocity_matrix_fixed(behind)) / (2 * fd_step);
    const Matrix3 g_body_dot_fd = (fetire::angular_velocity_matrix_body(ahead) -
                                   fetire::angular_velocity_matrix_body(behind)) / (2 * fd_step);
    CHECK(relative_error(g_dot_fd, fetire::angular_velocity_matrix_fixed_derivative(pi0, pi_dot)) <=
          fd_tolerance);
    CHECK(relative_error(g_body_dot_fd,
                         fetire::angular_velocity_matrix_body_derivative(pi0, pi_dot)) <=
          fd_tolerance);
  }
}

TEST_CASE("angle rates from angular velocity invert G and G'", "[core][fast]") {
  const auto omegas = random_angles(200, 3.0, 11u);
  for (const Vector3& p : random_angles(200, 1.5, 12u)) {
    const Matrix3 g = fetire::angular_velocity_matrix_fixed(p);
    const Matrix3 g_body = fetire::angular_velocity_matrix_body(p);
    for (const Vector3& omega : {omegas[0], omegas[1], omegas[2]}) {
      const double tolerance = 1e-14 * omega.norm() / std::cos(p.x());
      CHECK((g * fetire::angle_rates_from_angular_velocity_fixed(p, omega) - omega).norm() <=
            tolerance);
      CHECK((g_body * fetire::angle_rates_from_angular_velocity_body(p, omega) - omega).norm() <=
            tolerance);
      CHECK((fetire::angle_rates_from_angular_velocity_fixed(p, Vector3(g * omega)) - omega)
                .norm() <= tolerance);
      CHECK((fetire::angle_rates_from_angular_velocity_body(p, Vector3(g_body * omega)) - omega)
                .norm() <= tolerance);
    }
  }
}

TEST_CASE("gimbal lock at cos(pi_x) = 0 throws NumericalError naming pi_x", "[core][fast]") {
  const Vector3 omega(0.1, 0.2, 0.3);
  for (const double pi_x : {half_pi, -half_pi}) {
    const Vector3 locked(pi_x, 0.3, -0.7);
    REQUIRE_THROWS_AS(fetire::angle_rates_from_angular_velocity_fixed(locked, omega),
                      fetire::NumericalError);
    REQUIRE_THROWS_AS(fetire::angle_rates_from_angular_velocity_body(locked, omega),
                      fetire::NumericalError);
    REQUIRE_THROWS_AS(fetire::angles_312(fetire::rotation_312(locked)), fetire::NumericalError);
    REQUIRE_THROWS_AS(fetire::angles_312(fetire::rotation_312(locked), Vector3::Zero().eval()),
                      fetire::NumericalError);
    REQUIRE_THROWS_WITH(fetire::angle_rates_from_angular_velocity_fixed(locked, omega),
                        Catch::Contains("cos(pi_x)") && Catch::Contains("gimbal lock"));
    REQUIRE_THROWS_WITH(fetire::angle_rates_from_angular_velocity_body(locked, omega),
                        Catch::Contains("cos(pi_x)"));
    REQUIRE_THROWS_WITH(fetire::angles_312(fetire::rotation_312(locked)),
                        Catch::Contains("angles_312") && Catch::Contains("cos(pi_x)"));
  }
  // Close to, but not at, the singularity the maps still work.
  const Vector3 near_lock(half_pi - 1e-6, 0.3, -0.7);
  CHECK_NOTHROW(fetire::angle_rates_from_angular_velocity_fixed(near_lock, omega));
  CHECK_NOTHROW(fetire::angle_rates_from_angular_velocity_body(near_lock, omega));
  CHECK_NOTHROW(fetire::angles_312(fetire::rotation_312(near_lock)));
}

TEST_CASE("angles_312 rejects a matrix that is not a rotation", "[core][fast]") {
  const Matrix3 reflection = Eigen::Vector3d(1, 1, -1).asDiagonal();
  REQUIRE_THROWS_AS(fetire::angles_312(reflection), fetire::ArgumentError);
  REQUIRE_THROWS_AS(fetire::angles_312(Matrix3(2 * Matrix3::Identity())), fetire::ArgumentError);
  Matrix3 not_a_number = Matrix3::Identity();
  not_a_number(0, 0) = std::numeric_limits<double>::quiet_NaN();
  REQUIRE_THROWS_AS(fetire::angles_312(not_a_number), fetire::ArgumentError);
  REQUIRE_THROWS_WITH(fetire::angles_312(reflection), Catch::Contains("det A"));
}

TEST_CASE("A = I + skew(pi) + O(|pi|^2) at small angles", "[core][fast]") {
  const Vector3 direction = Vector3(0.3, -0.5, 0.8).normalized();
  auto error = [&](double size) {
    const Vector3 p = size * direction;
    return (fetire::rotation_312(p) - fetire::rotation_312_small(p)).norm();
  };
  const double ratio = error(1e-3) / error(1e-4);
  CHECK(ratio == Approx(100).epsilon(0.02));
  CHECK(fetire::rotation_312_small(direction) == Matrix3::Identity() + fetire::skew(direction));
}

TEST_CASE("the inverse of G inverts G and refuses gimbal lock", "[core][fast]") {
  for (const Vector3& angles : {Vector3(0.3, -1.2, 2.5), Vector3(-1.4, 7.5, -0.2), Vector3(0.0, 0.0, 0.0)}) {
    const Matrix3 product = fetire::angular_velocity_matrix_fixed_inverse(angles) * fetire::angular_velocity_matrix_fixed(angles);
    CHECK((product - Matrix3::Identity()).norm() < 1e-13);
  }
  CHECK_THROWS_AS(fetire::angular_velocity_matrix_fixed_inverse(Vector3(fetire::pi / 2, 0.1, 0.2)), fetire::NumericalError);
}
