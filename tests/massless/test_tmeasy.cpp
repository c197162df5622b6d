// TMEasy (docs/theory/massless.md): Rill's characteristic against hand computations, its
// continuity and slopes, the load law at F_N and 2 F_N, the generalized slip, the trail laws
// nMz = 1 and 2, and bad parameters refused.
#include "fetire/massless/tmeasy.hpp"
#include "fetire/massless.hpp"  // the umbrella compiles

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "../support/require_argument_error.hpp"
#include "massless_samples.hpp"

using namespace fetire;
using namespace fetire::massless;

namespace {

TMeasyCurve longitudinal() { return test::sample_longitudinal_curve(); }
TMeasyCurve lateral() { return test::sample_lateral_curve(); }
TMeasyParameters sample() { return test::sample_tmeasy(1); }

double slope(const TMeasyCurve& c, double s, double h) { return (c.force(s + h) - c.force(s - h)) / (2.0 * h); }

} // namespace

TEST_CASE("TMEasy curve matches hand computations of Rill's formulas", "[massless][fast]") {
  const TMeasyCurve c = longitudinal();
  // Rational part, s = 0.05: sigma = 0.5, F = dF0 s / (1 + sigma (sigma + p))
  //   = 120000 * 0.05 / (1 + 0.5 * 1.5) = 6000 / 1.75 = 3428.5714 N
  CHECK(c.force(0.05) == Approx(6000.0 / 1.75).epsilon(1e-14));
  // s = 0.02: sigma = 0.2, F = 2400 / (1 + 0.2 * 1.2) = 2400 / 1.24 = 1935.4839 N
  CHECK(c.force(0.02) == Approx(2400.0 / 1.24).epsilon(1e-14));
  // Cubic blend, s = 0.45: sigma = (0.45 - 0.1) / 0.7 = 0.5,
  //   F = FM - (FM - FS) sigma^2 (3 - 2 sigma) = 4000 - 400 * 0.25 * 2 = 3800 N
  CHECK(c.force(0.45) == Approx(3800.0).epsilon(1e-14));
  // s = 0.24: sigma = 0.2, F = 4000 - 400 * 0.04 * 2.6 = 3958.4 N
  CHECK(c.force(0.24) == Approx(3958.4).epsilon(1e-14));
  // Sliding: FS from sS on.
  CHECK(c.force(0.8) == Approx(3600.0).epsilon(1e-14));
  CHECK(c.force(1.5) == 3600.0);
  CHECK(c.force(0.0) == 0.0);
}

TEST_CASE("TMEasy curve has slope dF0 at zero, its maximum FM at sM and FS beyond sS", "[massless][fast]") {
  for (const TMeasyCurve& c : {longitudinal(), lateral()}) {
    CHECK(slope(c, 0.0, 1e-7) == Approx(c.initial_slope).epsilon(1e-6));
    CHECK(c.force(c.slip_at_maximum) == Approx(c.maximum).epsilon(1e-14));
    double largest = 0.0;
    for (int i = 0; i <= 2000; ++i) largest = std::max(largest, c.force(1.5 * i / 2000.0));
    CHECK(largest <= c.maximum * (1.0 + 1e-14));
    for (double s : {c.slip_at_sliding, c.slip_at_sliding + 1e-9, 2.0 * c.slip_at_sliding, 50.0})
      CHECK(c.force(s) == Approx(c.sliding).epsilon(1e-12));
  }
}

TEST_CASE("TMEasy curve and its first derivative are continuous at sM and sS", "[massless][fast]") {
  for (const TMeasyCurve& c : {longitudinal(), lateral()}) {
    for (double knot : {c.slip_at_maximum, c.slip_at_sliding}) {
      const double e = 1e-10;
      CHECK(c.force(knot - e) == Approx(c.force(knot + e)).margin(1e-5));
      // one-sided slopes on either side: both zero at the knots (peak of the rational part,
      // flat start and end of the cubic blend, flat sliding level)
      const double h = 1e-6;
      const double left = (c.force(knot) - c.force(knot - h)) / h;
      const double right = (c.force(knot + h) - c.force(knot)) / h;
      CHECK(left == Approx(0.0).margin(1e-5 * c.initial_slope));
      CHECK(right == Approx(0.0).margin(1e-5 * c.initial_slope));
    }
  }
}

TEST_CASE("TMEasy curve is odd in the slip", "[massless][fast]") {
  const TMeasyCurve c = lateral();
  for (double s : {1e-4, 0.05, 0.2, 0.5, 0.9, 3.0}) CHECK(c.force(-s) == -c.force(s));
}

TEST_CASE("TMEasy load law reproduces the curves at F_N and 2 F_N", "[massless][fast]") {
  const TMeasyParameters p = sample();
  const auto same = [](const TMeasyCurve& a, const TMeasyCurve& b) {
    CHECK(a.initial_slope == Approx(b.initial_slope).epsilon(1e-14));
    CHECK(a.slip_at_maximum == Approx(b.slip_at_maximum).epsilon(1e-14));
    CHECK(a.maximum == Approx(b.maximum).epsilon(1e-14));
    CHECK(a.slip_at_sliding == Approx(b.slip_at_sliding).epsilon(1e-14));
    CHECK(a.sliding == Approx(b.sliding).epsilon(1e-14));
  };
  const TMeasyLoadPoint at_rated = tmeasy_at_load(p, 3000.0);
  same(at_rated.x, p.rated.x);
  same(at_rated.y, p.rated.y);
  CHECK(at_rated.trail.ratio_at_zero == Approx(0.18));
  CHECK(at_rated.contact_length == Approx(0.12));
  const TMeasyLoadPoint at_double = tmeasy_at_load(p, 6000.0);
  same(at_double.x, p.doubled.x);
  same(at_double.y, p.doubled.y);
  CHECK(at_double.trail.slip_at_vanishing == Approx(0.5));
  CHECK(at_double.contact_length == Approx(0.17));

  // Fz = 4500 N, q = 1.5, by hand:
  //   dF0 = q (2 y1 - y2/2 - (y1 - y2/2) q) = 1.5 (240000 - 100000 - 20000 * 1.5) = 165000
  //   FM  = 1.5 (8000 - 3500 - 500 * 1.5) = 5625;  sM = 0.1 + 0.02 * 0.5 = 0.11
  //   (n/L)_0 = 0.18 - 0.02 * 0.5 = 0.17
  const TMeasyLoadPoint mid = tmeasy_at_load(p, 4500.0);
  CHECK(mid.x.initial_slope == Approx(165000.0).epsilon(1e-14));
  CHECK(mid.x.maximum == Approx(5625.0).epsilon(1e-14));
  CHECK(mid.x.slip_at_maximum == Approx(0.11).epsilon(1e-14));
  CHECK(mid.trail.ratio_at_zero == Approx(0.17).epsilon(1e-14));

  // The forces themselves: pure slip at F_N and 2 F_N follow the given curves.
  for (double s : {0.03, 0.1, 0.3, 1.2}) {
    CHECK(tmeasy_forces(p, 3000.0, s, 0.0).Fx == Approx(p.rated.x.force(s)).epsilon(1e-12));
    CHECK(tmeasy_forces(p, 6000.0, s, 0.0).Fx == Approx(p.doubled.x.force(s)).epsilon(1e-12));
    CHECK(tmeasy_forces(p, 3000.0, 0.0, s).Fy == Approx(p.rated.y.force(s)).epsilon(1e-12));
    CHECK(tmeasy_forces(p, 6000.0, 0.0, s).Fy == Approx(p.doubled.y.force(s)).epsilon(1e-12));
  }
}

TEST_CASE("TMEasy combined slip reduces to pure slip and stays within the largest maximum", "[massless][fast]") {
  TMeasyParameters p = sample();
  for (double sG : {0.0, 0.7}) {
    p.sG_x = sG;
    p.sG_y = sG == 0.0 ? 0.0 : 1.6;
    for (double s : {-0.6, -0.1, 0.01, 0.1, 0.25, 0.9}) {
      const TMeasyForces fx = tmeasy_forces(p, 3000.0, s, 0.0);
      CHECK(fx.Fx == Approx(p.rated.x.force(s)).epsilon(1e-12));
      CHECK(fx.Fy == 0.0);
      const TMeasyForces fy = tmeasy_forces(p, 3000.0, 0.0, s);
      CHECK(fy.Fy == Approx(p.rated.y.force(s)).epsilon(1e-12));
      CHECK(fy.Fx == 0.0);
    }
    for (double load : {1500.0, 3000.0, 4500.0, 6000.0}) {
      const TMeasyLoadPoint at = tmeasy_at_load(p, load);
      const double bound = std::max(at.x.maximum, at.y.maximum);
      for (int i = -12; i <= 12; ++i)
        for (int j = -12; j <= 12; ++j) {
          const double sx = 0.08 * i, sy = 0.08 * j;
          const TMeasyForces f = tmeasy_forces(p, load, sx, sy);
          CHECK(std::hypot(f.Fx, f.Fy) <= bound * (1.0 + 1e-12));
          CHECK(std::hypot(f.Fx, f.Fy) == Approx(f.force).epsilon(1e-12));
          // forces along the slips: Fx with s_x, Fy with s_y
          CHECK(f.Fx * sx >= 0.0);
          CHECK(f.Fy * sy >= 0.0);
        }
    }
  }
}

TEST_CASE("TMEasy combined slip matches a hand computation of the generalized slip", "[massless][fast]") {
  const TMeasyParameters p = sample();
  // At F_N, (T4): s^_x = sMx/(sMx+sMy) + (FMx/dF0x)/(FMx/dF0x + FMy/dF0y)
  //   = 0.1/0.3 + (1/30)/(1/30 + 19/300) = 1/3 + 10/29 = 59/87, s^_y = 2 - 59/87 = 115/87.
  const auto [hx, hy] = slip_normalization(p.rated.x, p.rated.y);
  CHECK(hx == Approx(59.0 / 87.0).epsilon(1e-14));
  CHECK(hy == Approx(115.0 / 87.0).epsilon(1e-14));
  // s_x = s_y = 0.05: sxN = 0.0737288, syN = 0.0378261, s = 0.0828659,
  //   cos = 0.889737, sin = 0.456474; (T5): dF0 = |(120000 hx cos, 60000 hy sin)| = 80952.56,
  //   sM = |(0.1/hx cos, 0.2/hy sin)| = 0.148267, FM = |(4000 cos, 3800 sin)| = 3959.160,
  //   p = dF0 sM / FM - 2 = 1.031609, sigma = s / sM = 0.558895,
  //   F = dF0 s / (1 + sigma (sigma + p)) = 3551.3355 N, Fx = F cos = 3159.7542 N,
  //   Fy = F sin = 1621.0913 N.
  const TMeasyForces f = tmeasy_forces(p, 3000.0, 0.05, 0.05);
  CHECK(f.generalized_slip == Approx(0.08286586030029262).epsilon(1e-12));
  CHECK(f.force == Approx(3551.335480932807).epsilon(1e-10));
  CHECK(f.Fx == Approx(3159.7542173755187).epsilon(1e-10));
  CHECK(f.Fy == Approx(1621.0912941317877).epsilon(1e-10));

  // An isotropic tire (equal curves): s^_x = s^_y = 1 and F = F(|(s_x, s_y)|) along the slip.
  TMeasyParameters iso = p;
  iso.rated.y = iso.rated.x;
  iso.doubled.y = iso.doubled.x;
  const TMeasyForces g = tmeasy_forces(iso, 3000.0, 0.03, 0.04);
  CHECK(g.generalized_slip == Approx(0.05).epsilon(1e-14));
  CHECK(g.Fx == Approx(0.6 * 6000.0 / 1.75).epsilon(1e-13));  // F(0.05) = 3428.57 N, cos = 0.6
  CHECK(g.Fy == Approx(0.8 * 6000.0 / 1.75).epsilon(1e-13));
}

TEST_CASE("TMEasy trail follows Rill's law for nMz 1 and the spec's square law for nMz 2", "[massless][fast]") {
  const TMeasyTrail t{0.18, 0.2, 0.4};  // w = sQ0 / sQE = 0.5
  // nMz = 1, |s_y| = 0.05: sigma = 0.25, (1 - w)(1 - sigma) = 0.375,
  //   w (1 - (3 - 2 sigma) sigma^2) = 0.5 (1 - 2.5 * 0.0625) = 0.421875 -> 0.18 * 0.796875 = 0.1434375
  CHECK(pneumatic_trail_ratio(t, 1, 0.05) == Approx(0.1434375).epsilon(1e-14));
  CHECK(pneumatic_trail_ratio(t, 1, -0.05) == Approx(0.1434375).epsilon(1e-14));
  CHECK(pneumatic_trail_ratio(t, 1, 0.0) == Approx(0.18).epsilon(1e-14));
  CHECK(pneumatic_trail_ratio(t, 1, 0.2) == Approx(0.0).margin(1e-16));
  // |s_y| = 0.3: -(1 - w) 0.18 (0.3 - 0.2)/0.2 ((0.4 - 0.3)/0.2)^2 = -0.5 * 0.18 * 0.5 * 0.25 = -0.01125
  CHECK(pneumatic_trail_ratio(t, 1, 0.3) == Approx(-0.01125).epsilon(1e-13));
  CHECK(pneumatic_trail_ratio(t, 1, 0.4) == Approx(0.0).margin(1e-16));
  CHECK(pneumatic_trail_ratio(t, 1, 0.7) == 0.0);

  // nMz = 2: (n/L)_0 (1 - s/sQ0)^2 up to sQ0, 0 beyond, never negative.
  for (double s : {0.0, 0.02, 0.05, 0.1, 0.15, 0.2}) {
    const double expected = 0.18 * (1.0 - s / 0.2) * (1.0 - s / 0.2);
    CHECK(pneumatic_trail_ratio(t, 2, s) == Approx(expected).epsilon(1e-14).margin(1e-16));
    CHECK(pneumatic_trail_ratio(t, 2, -s) == Approx(expected).epsilon(1e-14).margin(1e-16));
  }
  CHECK(pneumatic_trail_ratio(t, 2, 0.05) == Approx(0.10125).epsilon(1e-14));  // 0.18 * 0.75^2
  for (double s : {0.2001, 0.3, 0.4, 2.0}) CHECK(pneumatic_trail_ratio(t, 2, s) == 0.0);
  // nMz = 2 does not need s_Q^E.
  CHECK(pneumatic_trail_ratio({0.18, 0.2, 0.0}, 2, 0.1) == Approx(0.045).epsilon(1e-14));
}

TEST_CASE("TMEasy aligning moment is minus the trail times the lateral force", "[massless][fast]") {
  TMeasyParameters p = sample();
  for (int nMz : {1, 2}) {
    p.nMz = nMz;
    // alpha = 2 deg to the left: s_y = tan(alpha) > 0, Fy > 0 and Mz < 0 (the rig's convention)
    const double sy = std::tan(2.0 * std::numbers::pi / 180.0);
    const TMeasyForces f = tmeasy_forces(p, 3000.0, 0.0, sy);
    CHECK(f.Fy > 0.0);
    CHECK(f.Mz < 0.0);
    CHECK(f.trail == Approx(pneumatic_trail_ratio(p.rated.trail, nMz, sy) * 0.12).epsilon(1e-14));
    CHECK(f.Mz == Approx(-f.trail * f.Fy).epsilon(1e-14));
    const TMeasyForces g = tmeasy_forces(p, 3000.0, 0.0, -sy);
    CHECK(g.Fy == Approx(-f.Fy).epsilon(1e-14));
    CHECK(g.Mz == Approx(-f.Mz).epsilon(1e-14));
  }
  // No load, no force.
  const TMeasyForces z = tmeasy_forces(p, 0.0, 0.1, 0.1);
  CHECK(z.Fx == 0.0);
  CHECK(z.Fy == 0.0);
  CHECK(z.Mz == 0.0);
}

TEST_CASE("TMEasy refuses bad parameters with ArgumentError", "[massless][fast]") {
  using fetire::test::require_argument_error;
  TMeasyCurve c = longitudinal();
  c.slip_at_maximum = 0.0;
  require_argument_error([&] { c.validate("x"); }, {"x: slip_at_maximum sM", "> 0"});
  c = longitudinal();
  c.slip_at_sliding = 0.05;
  require_argument_error([&] { c.validate(); }, {"slip_at_sliding sS", "0.05", "> sM"});
  c = longitudinal();
  c.sliding = 4100.0;
  require_argument_error([&] { c.validate(); }, {"sliding FS", "4100", "FM"});
  c = longitudinal();
  c.initial_slope = 70000.0;  // < 2 FM / sM = 80000
  require_argument_error([&] { c.validate(); }, {"initial_slope dF0", "70000", ">= 2 FM / sM = 80000"});
  c = longitudinal();
  c.maximum = std::nan("");
  require_argument_error([&] { c.validate(); }, {"maximum FM"});
  CHECK_NOTHROW(longitudinal().validate());
  // the bound itself is a physical curve (p = 0)
  CHECK_NOTHROW(TMeasyCurve{80000.0, 0.1, 4000.0, 0.8, 3600.0}.validate());

  TMeasyParameters p = sample();
  p.rated_load = -1.0;
  require_argument_error([&] { p.validate(); }, {"rated load F_N", "-1"});
  p = sample();
  p.nMz = 3;
  require_argument_error([&] { p.validate(); }, {"nMz", "3"});
  p = sample();
  p.doubled.y.slip_at_maximum = -0.1;
  require_argument_error([&] { tmeasy_forces(p, 3000.0, 0.0, 0.1); }, {"lateral curve at 2 F_N: slip_at_maximum sM"});
  p = sample();
  p.rated.trail.slip_at_vanishing = 0.1;  // < s_Q^0 = 0.2 with nMz = 1
  require_argument_error([&] { p.validate(); }, {"trail at F_N: slip_at_vanishing s_Q^E", "0.1"});
  p.nMz = 2;
  CHECK_NOTHROW(p.validate());
  p = sample();
  p.rated.contact_length = 0.0;
  require_argument_error([&] { p.validate(); }, {"contact length L at F_N"});
  p = sample();
  p.sG_x = 0.8;
  require_argument_error([&] { p.validate(); }, {"sG_y", "> 0"});
  p = sample();
  require_argument_error([&] { tmeasy_forces(p, -5.0, 0.0, 0.0); }, {"load Fz", "-5"});
  require_argument_error([&] { tmeasy_forces(p, 3000.0, std::nan(""), 0.0); }, {"longitudinal slip s_x"});
  require_argument_error([&] { pneumatic_trail_ratio({0.18, 0.0, 0.4}, 1, 0.1); }, {"s_Q^0"});
  require_argument_error([&] { pneumatic_trail_ratio({0.18, 0.2, 0.4}, 0, 0.1); }, {"nMz", "0"});
  // Extrapolated below F_N, a steep sM(Fz) = 0.1 + 0.25 (q - 1) is <= 0 for q <= 0.6.
  p.doubled.x.slip_at_maximum = 0.35;
  require_argument_error([&] { tmeasy_forces(p, 1200.0, 0.1, 0.0); },
                         {"longitudinal curve at Fz = 1200", "slip_at_maximum sM"});
}
