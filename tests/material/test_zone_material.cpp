// Tests of the material seam (fetire/material/concepts.hpp, layer_stack.hpp, zone_material.hpp):
// both models of a zone's material satisfy ZoneMaterial, so does their variant, and each hands
// the shell exactly the section properties of its own definition.
#include "fetire/material/zone_material.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <variant>
#include <vector>

#include "../support/require_argument_error.hpp"
#include "fetire/material.hpp"  // the umbrella compiles with the parts

namespace fm = fetire::material;

namespace {

constexpr double deg = 3.14159265358979323846 / 180.0;

// Inner liner, a steel belt at 20 degrees, tread: unsymmetric, so B != 0 about any surface.
fm::LayerStack belt_stack() {
  fm::CordRubberPly belt;
  belt.name = "belt";
  belt.thickness = 1.2e-3;
  belt.angle = 20.0 * deg;
  belt.cord = {200e9, 0.3, 0.6e-3, 7850.0, 900.0};
  belt.rubber_young_modulus = 8e6;
  belt.rubber_poisson_ratio = 0.49;
  belt.rubber_density = 1150.0;
  return {{fm::RubberLayer{"inner liner", 1.0e-3, 3e6, 0.49, 1200.0}, belt,
           fm::RubberLayer{"tread", 6.0e-3, 5e6, 0.49, 1150.0}},
          1.5e-3};
}

bool same_numbers(const fm::Laminate& a, const fm::Laminate& b) {
  return a.A == b.A && a.B == b.B && a.D == b.D && a.transverse_shear == b.transverse_shear &&
         a.thickness == b.thickness && a.mass_per_area == b.mass_per_area &&
         a.first_mass_moment_per_area == b.first_mass_moment_per_area &&
         a.rotary_inertia_per_area == b.rotary_inertia_per_area;
}

} // namespace

// What the seam accepts is decided at compile time: these are the claims, checked where they are made.
static_assert(fm::ZoneMaterial<fm::LayerStack>);
static_assert(fm::ZoneMaterial<fm::GivenStiffness>);
static_assert(fm::ZoneMaterial<fm::ZoneMaterialModel>);
static_assert(!fm::ZoneMaterial<fm::Laminate>);  // the result the shell reads, not a material
static_assert(!fm::ZoneMaterial<fm::Layer>);     // one layer is not a zone's material
static_assert(!fm::ZoneMaterial<double>);

TEST_CASE("a layer stack gives the shell the laminate of classical lamination theory about its reference",
          "[material][fast]") {
  const fm::LayerStack stack = belt_stack();
  const fm::Laminate expected = fm::laminate(stack.layers, stack.reference_from_inner_face);
  CHECK(same_numbers(fm::section_properties(stack), expected));
  CHECK(expected.B.norm() > 0.0);
}

TEST_CASE("a zone material variant dispatches to the model it holds", "[material][fast]") {
  const fm::LayerStack stack = belt_stack();
  const fm::Laminate from_stack = fm::section_properties(stack);
  fm::ZoneMaterialModel zone = stack;
  CHECK(same_numbers(fm::section_properties(zone), from_stack));

  // The laminate's numbers given directly: the same section, unchanged to the bit.
  zone = fm::given_stiffness(from_stack);
  REQUIRE(std::holds_alternative<fm::GivenStiffness>(zone));
  CHECK(same_numbers(fm::section_properties(zone), from_stack));

  // Each model's own checks run through the variant.
  zone = fm::LayerStack{};
  fetire::test::require_argument_error([&] { (void)fm::section_properties(zone); }, {"layers", "at least one"});
  zone = fm::GivenStiffness{};
  fetire::test::require_argument_error([&] { (void)fm::section_properties(zone); }, {"given stiffness", "> 0"});
}
