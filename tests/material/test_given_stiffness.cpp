// Tests of fetire/material/given_stiffness.hpp: a section given by its A, B, D, transverse shear
// and mass moments reaches the shell unchanged, and every physically impossible section is
// refused with the field, the entry, the value and what was expected.
#include "fetire/material/given_stiffness.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../support/require_argument_error.hpp"

namespace fm = fetire::material;
using fetire::Matrix3;
using fetire::test::require_argument_error;

namespace {

constexpr double deg = 3.14159265358979323846 / 180.0;

// A rubber-steel-rubber stack about its inner ply face: a laminate with B != 0, a valid section.
fm::Laminate sample_laminate() {
  const std::vector<fm::Layer> layers{
      fm::RubberLayer{"liner", 1.0e-3, 3e6, 0.49, 1200.0},
      fm::OrthotropicPly{"belt", 1.2e-3, 25.0 * deg, 60e9, 30e6, 0.35, 10e6, 10e6, 8e6, 3000.0},
      fm::RubberLayer{"tread", 5.0e-3, 5e6, 0.49, 1150.0}};
  return fm::laminate(layers, 1.0e-3);
}

} // namespace

TEST_CASE("a given stiffness reaches the shell as written, field by field", "[material][fast]") {
  const fm::Laminate l = sample_laminate();
  const fm::GivenStiffness g = fm::given_stiffness(l);
  CHECK_NOTHROW(fm::validate(g));
  const fm::Laminate s = fm::section_properties(g);
  CHECK(s.A == l.A);
  CHECK(s.B == l.B);
  CHECK(s.D == l.D);
  CHECK(s.transverse_shear == l.transverse_shear);
  CHECK(s.thickness == l.thickness);
  CHECK(s.mass_per_area == l.mass_per_area);
  CHECK(s.first_mass_moment_per_area == l.first_mass_moment_per_area);
  CHECK(s.rotary_inertia_per_area == l.rotary_inertia_per_area);
  CHECK(l.B.norm() > 1e-3 * std::sqrt(l.A.norm() * l.D.norm()));  // the coupling is carried, not lost
}

TEST_CASE("a given stiffness with an unsymmetric A, B, D or transverse shear is refused, naming the entry",
          "[material][fast]") {
  const fm::GivenStiffness valid = fm::given_stiffness(sample_laminate());
  fm::GivenStiffness g = valid;
  g.A(0, 1) *= 1.01;
  require_argument_error([&] { fm::validate(g); }, {"A [N/m] entry (0, 1)", "entry (1, 0)", "symmetric"});
  g = valid;
  g.D(2, 0) += 1e-6 * valid.D.norm();
  require_argument_error([&] { fm::validate(g); }, {"D [N m] entry (0, 2)", "symmetric"});
  g = valid;
  g.B(1, 2) = 0.5 * std::sqrt(valid.A(1, 1) * valid.D(2, 2));
  require_argument_error([&] { fm::validate(g); }, {"B [N] entry (1, 2)", "symmetric"});
  g = valid;
  g.transverse_shear(0, 1) = 0.1 * valid.transverse_shear(0, 0);
  g.transverse_shear(1, 0) = -g.transverse_shear(0, 1);
  require_argument_error([&] { fm::validate(g); }, {"transverse_shear [N/m] entry (0, 1)", "symmetric"});
  // Round-off of a lamination is accepted: asymmetry 1e-13 of the largest entry.
  g = valid;
  g.A(0, 2) += 1e-13 * valid.A.cwiseAbs().maxCoeff();
  CHECK_NOTHROW(fm::validate(g));
}

TEST_CASE("a given stiffness that is not positive definite is refused with its scaled smallest eigenvalue",
          "[material][fast]") {
  const fm::GivenStiffness valid = fm::given_stiffness(sample_laminate());
  fm::GivenStiffness g = valid;
  // B11^2 > A11 D11: stretching and bending in x together release energy.
  g.B(0, 0) = 1.5 * std::sqrt(valid.A(0, 0) * valid.D(0, 0));
  require_argument_error([&] { fm::validate(g); }, {"smallest eigenvalue", "B, D", "positive definite"});
  g = valid;
  g.D(1, 1) = -g.D(1, 1);
  require_argument_error([&] { fm::validate(g); }, {"D [N m] entry (1, 1)", "> 0"});
  g = valid;
  g.A(2, 2) = 0.0;
  require_argument_error([&] { fm::validate(g); }, {"A [N/m] entry (2, 2)", "> 0"});
  g = valid;
  g.transverse_shear(0, 1) = g.transverse_shear(1, 0) =
      1.1 * std::sqrt(valid.transverse_shear(0, 0) * valid.transverse_shear(1, 1));
  require_argument_error([&] { fm::validate(g); }, {"transverse_shear", "smallest eigenvalue", "positive definite"});
  g = valid;
  g.transverse_shear(1, 1) = -1.0;
  require_argument_error([&] { fm::validate(g); }, {"transverse_shear [N/m] entry (1, 1)", "> 0"});
}

TEST_CASE("a given stiffness without mass, rotary inertia or thickness, or with a non-finite entry, is refused",
          "[material][fast]") {
  const fm::GivenStiffness valid = fm::given_stiffness(sample_laminate());
  fm::GivenStiffness g = valid;
  g.mass_per_area = 0.0;
  require_argument_error([&] { fm::validate(g); }, {"mass_per_area [kg/m^2]", "= 0", "> 0"});
  g = valid;
  g.rotary_inertia_per_area = -1e-4;
  require_argument_error([&] { fm::validate(g); }, {"rotary_inertia_per_area [kg]", "-0.0001", "> 0"});
  g = valid;
  g.first_mass_moment_per_area = 1.01 * std::sqrt(valid.mass_per_area * valid.rotary_inertia_per_area);
  require_argument_error([&] { fm::validate(g); }, {"first_mass_moment_per_area [kg/m]", "spread through the thickness"});
  g = valid;
  g.thickness = std::numeric_limits<double>::quiet_NaN();
  require_argument_error([&] { fm::validate(g); }, {"thickness [m]", "> 0"});
  g = valid;
  g.B(2, 1) = std::numeric_limits<double>::infinity();
  require_argument_error([&] { fm::validate(g); }, {"B [N] entry (2, 1)", "inf", "finite"});
  // section_properties checks before it hands anything on.
  require_argument_error([&] { (void)fm::section_properties(g); }, {"B [N] entry (2, 1)"});
}
