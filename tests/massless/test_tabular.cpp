// The tabular model (docs/theory/massless.md, "The tabular model"): the rig's points come back
// exactly, the curves stay between neighbouring points and keep monotone data monotone, are C1
// and odd about the free-rolling value; the load interpolation is exact at the tested loads and
// bounded by them between; combined slip reduces to pure slip; bad input is refused.
#include "fetire/massless/tabular.hpp"
#include "fetire/massless.hpp"  // the umbrella compiles

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "../support/require_argument_error.hpp"

using namespace fetire;
using namespace fetire::massless;

namespace {

// The bundled tire's 3 kN curves (the rig's levels start at the first step).
const std::vector<double> sx_percent{2, 4, 6, 8, 10, 12};
const std::vector<double> Fx_3kN{1083.9, 1858.0, 2105.7, 2208.3, 2247.0, 2250.1};
const std::vector<double> alpha_deg{2, 4, 6, 8, 10};
const std::vector<double> Fy_3kN{1296.3, 1901.2, 2070.9, 2144.2, 2168.1};
const std::vector<double> Mz_3kN{-19.72, -9.62, -2.97, 1.15, 3.54};

std::vector<double> times(const std::vector<double>& v, double factor) {
  std::vector<double> out;
  for (double x : v) out.push_back(x * factor);
  return out;
}

// 2 kN and 4 kN as scaled variants; free-rolling values at 3 kN and 4 kN only (0 at 2 kN).
std::vector<TabularLoadCurves> rig_curves() {
  TabularLoadCurves a{2000.0, sx_percent, times(Fx_3kN, 0.71), alpha_deg, times(Fy_3kN, 0.7), times(Mz_3kN, 0.55),
                      {}, {}, {}};
  TabularLoadCurves b{3000.0, sx_percent, Fx_3kN, alpha_deg, Fy_3kN, Mz_3kN, -31.0, 14.0, -0.6};
  TabularLoadCurves c{4000.0, sx_percent, times(Fx_3kN, 1.27), alpha_deg, times(Fy_3kN, 1.25), times(Mz_3kN, 1.5),
                      -42.0, 17.0, -0.9};
  return {a, b, c};
}

TabularModel sample() { return make_tabular_model(rig_curves()); }

bool between(double v, double a, double b) {
  const double tolerance = 1e-9 * std::max({std::abs(a), std::abs(b), 1.0});
  return v >= std::min(a, b) - tolerance && v <= std::max(a, b) + tolerance;
}

} // namespace

TEST_CASE("Tabular model returns every rig point exactly", "[massless][fast]") {
  const TabularModel model = sample();
  const auto rig = rig_curves();
  for (const TabularLoadCurves& r : rig) {
    INFO("load " << r.load_N);
    for (std::size_t i = 0; i < r.sx_percent.size(); ++i)
      CHECK(tabular_forces(model, r.load_N, longitudinal_slip(r.sx_percent[i]), 0.0).Fx == r.Fx_N[i]);
    for (std::size_t i = 0; i < r.alpha_deg.size(); ++i) {
      const TabularForces f = tabular_forces(model, r.load_N, 0.0, lateral_slip(r.alpha_deg[i]));
      CHECK(f.Fy == r.Fy_N[i]);
      CHECK(f.Mz == r.Mz_Nm[i]);
    }
    // The point at zero slip is the free-rolling value, else 0.
    const TabularForces zero = tabular_forces(model, r.load_N, 0.0, 0.0);
    CHECK(zero.Fx == r.free_rolling_Fx_N.value_or(0.0));
    CHECK(zero.Fy == r.free_rolling_Fy_N.value_or(0.0));
    CHECK(zero.Mz == r.free_rolling_Mz_Nm.value_or(0.0));
  }
  // The slips are s_x = % / 100 and s_y = tan(alpha).
  CHECK(model.Fx[1].slips()[1] == 0.02);
  CHECK(model.Fy[1].slips()[3] == Approx(std::tan(6.0 * std::numbers::pi / 180.0)).epsilon(1e-15));
}

TEST_CASE("Tabular curve stays between neighbouring points and keeps monotone data monotone", "[massless][fast]") {
  const TabularModel model = sample();
  for (std::size_t k = 0; k < model.loads.size(); ++k) {
    for (const TabularCurve* c : {&model.Fx[k], &model.Fy[k], &model.Mz[k]}) {
      const auto& s = c->slips();
      const auto& v = c->values();
      for (std::size_t i = 0; i + 1 < s.size(); ++i)
        for (int j = 0; j <= 1000; ++j) {
          const double x = s[i] + (s[i + 1] - s[i]) * j / 1000.0;
          INFO("load " << model.loads[k] << " interval " << i << " s " << x);
          CHECK(between(c->value(x), v[i], v[i + 1]));
        }
      CHECK(c->value(s.back() * 3.0) == v.back());  // constant beyond the last point
    }
    // Fx and Fy data rise monotonically: so do the curves, over 0 .. beyond the last point.
    for (const TabularCurve* c : {&model.Fx[k], &model.Fy[k]}) {
      double previous = c->value(0.0);
      for (int j = 1; j <= 5000; ++j) {
        const double x = 1.2 * c->slips().back() * j / 5000.0;
        CHECK(c->value(x) >= previous - 1e-12);  // up to rounding
        previous = c->value(x);
      }
    }
  }
  // Decreasing data with a flat stretch: monotone, and exactly flat where the data are flat.
  const TabularCurve down({0.0, 0.1, 0.3, 0.4, 0.7}, {5.0, 3.0, 3.0, 1.0, -2.0});
  double previous = down.value(0.0);
  for (int j = 1; j <= 7000; ++j) {
    const double x = 0.7 * j / 7000.0;
    CHECK(down.value(x) <= previous + 1e-14);  // up to rounding
    previous = down.value(x);
  }
  CHECK(down.value(0.2) == 3.0);
}

TEST_CASE("Tabular curve uses the documented PCHIP slopes", "[massless][fast]") {
  // h = 1, 2; secants 2, 0.5: interior slope (w0 + w1) / (w0 / 2 + w1 / 0.5) with w0 = 2 h1 + h0 = 5,
  // w1 = h1 + 2 h0 = 4: 9 / 10.5; end slope ((2 + 2) 2 - 0.5) / 3 = 2.5; last slope 0.
  const TabularCurve c({0.0, 1.0, 3.0}, {0.0, 2.0, 3.0});
  CHECK(c.slopes()[0] == Approx(2.5));
  CHECK(c.slopes()[1] == Approx(9.0 / 10.5));
  CHECK(c.slopes()[2] == 0.0);
  CHECK(c.initial_slope() == c.slopes()[0]);
  CHECK(c.maximum() == 3.0);
  CHECK(c.slip_at_maximum() == 3.0);
  // The end slope is limited to 3 times the secant when the next secant turns.
  const TabularCurve turn({0.0, 1.0, 1.1}, {0.0, 1.0, -5.0});
  CHECK(turn.slopes()[0] == Approx(3.0));
  // A local extremum at a point gets slope 0.
  const TabularModel model = sample();
  CHECK(model.Mz[1].slopes()[1] == 0.0);
}

TEST_CASE("Tabular curve is C1 at its points, at zero and at the last point", "[massless][fast]") {
  const TabularModel model = sample();
  for (const TabularCurve* c : {&model.Fx[1], &model.Fy[1], &model.Mz[1], &model.Mz[2]}) {
    const auto& s = c->slips();
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double h = 1e-7 * s.back();
      const double left = (c->value(s[i]) - c->value(s[i] - h)) / h;
      const double right = (c->value(s[i] + h) - c->value(s[i])) / h;
      const double scale = std::abs(c->values().back() - c->values().front()) / s.back();
      INFO("point " << i);
      CHECK(std::abs(left - right) < 1e-4 * scale);
      CHECK(c->derivative(s[i]) == Approx(0.5 * (left + right)).margin(1e-4 * scale));
    }
    CHECK(c->derivative(s.back()) == 0.0);
    // The analytic derivative matches central differences inside the intervals.
    for (std::size_t i = 0; i + 1 < s.size(); ++i) {
      const double x = s[i] + 0.37 * (s[i + 1] - s[i]);
      const double h = 1e-6 * (s[i + 1] - s[i]);
      CHECK(c->derivative(x) == Approx((c->value(x + h) - c->value(x - h)) / (2.0 * h)).epsilon(1e-6));
    }
  }
}

TEST_CASE("Tabular curves are odd about the free-rolling value", "[massless][fast]") {
  const TabularModel model = sample();
  for (std::size_t k = 0; k < model.loads.size(); ++k)
    for (const TabularCurve* c : {&model.Fx[k], &model.Fy[k], &model.Mz[k]})
      for (double s : {0.003, 0.02, 0.05, 0.11, 0.2, 0.5}) {
        CHECK(c->value(-s) == Approx(2.0 * c->at_zero() - c->value(s)).margin(1e-12 * 3000.0));
        CHECK(c->derivative(-s) == c->derivative(s));
      }
  // Through the model: F(-s) = 2 F(0) - F(s) at every tested load, and at every load when the
  // free-rolling values are 0 (PCHIP in load is odd in the data, but not linear: with offsets the
  // symmetry holds at the tested loads only, docs/theory/massless.md (P7)).
  auto rig = rig_curves();
  for (auto& r : rig) r.free_rolling_Fx_N = r.free_rolling_Fy_N = r.free_rolling_Mz_Nm = std::nullopt;
  const TabularModel centred = make_tabular_model(rig);
  for (const auto& [m, loads] : {std::pair{&model, std::vector<double>{2000.0, 3000.0, 4000.0}},
                                 std::pair{&centred, std::vector<double>{1500.0, 2000.0, 2400.0, 3000.0, 3700.0, 4500.0}}})
    for (double load : loads) {
      const TabularForces zero = tabular_forces(*m, load, 0.0, 0.0);
      for (double s : {0.01, 0.04, 0.09, 0.15}) {
        INFO("load " << load << " s " << s);
        const TabularForces plus = tabular_forces(*m, load, s, s);
        const TabularForces minus = tabular_forces(*m, load, -s, -s);
        CHECK(minus.Fx == Approx(2.0 * zero.Fx - plus.Fx).margin(1e-9));
        CHECK(minus.Fy == Approx(2.0 * zero.Fy - plus.Fy).margin(1e-9));
        CHECK(minus.Mz == Approx(2.0 * zero.Mz - plus.Mz).margin(1e-9));
        // Mirror symmetry: a lateral slip of the other sign mirrors Fy and Mz, keeps Fx.
        const TabularForces mirrored = tabular_forces(*m, load, s, -s);
        CHECK(mirrored.Fx == Approx(plus.Fx).margin(1e-9));
        CHECK(mirrored.Fy == Approx(2.0 * zero.Fy - plus.Fy).margin(1e-9));
        CHECK(mirrored.Mz == Approx(2.0 * zero.Mz - plus.Mz).margin(1e-9));
      }
    }
}

TEST_CASE("Tabular load interpolation is exact at the tested loads and bounded by them between", "[massless][fast]") {
  const TabularModel model = sample();
  const std::vector<std::pair<double, double>> slips{{0.03, 0.0}, {0.0, 0.05}, {0.07, 0.02}, {-0.05, 0.12},
                                                     {0.2, -0.3}, {0.011, 0.0}, {0.0, -0.013}};
  for (const auto& [sx, sy] : slips) {
    INFO("s_x " << sx << " s_y " << sy);
    std::vector<TabularForces> tested;
    for (std::size_t k = 0; k < model.loads.size(); ++k) {
      tested.push_back(tabular_forces(model, model.loads[k], sx, sy));
      const TabularForces direct = massless::detail::tabular_forces_at_tested_load(model, k, sx, sy);
      CHECK(tested[k].Fx == direct.Fx);
      CHECK(tested[k].Fy == direct.Fy);
      CHECK(tested[k].Mz == direct.Mz);
    }
    for (std::size_t k = 0; k + 1 < model.loads.size(); ++k)
      for (int j = 1; j < 200; ++j) {
        const double load = model.loads[k] + (model.loads[k + 1] - model.loads[k]) * j / 200.0;
        const TabularForces f = tabular_forces(model, load, sx, sy);
        INFO("load " << load);
        CHECK(between(f.Fx, tested[k].Fx, tested[k + 1].Fx));
        CHECK(between(f.Fy, tested[k].Fy, tested[k + 1].Fy));
        CHECK(between(f.Mz, tested[k].Mz, tested[k + 1].Mz));
      }
    // Outside: the nearest tested load's result scaled by the load ratio; nothing at Fz = 0.
    const TabularForces low = tabular_forces(model, 1000.0, sx, sy);
    CHECK(low.Fx == Approx(0.5 * tested.front().Fx));
    CHECK(low.Mz == Approx(0.5 * tested.front().Mz));
    const TabularForces high = tabular_forces(model, 5000.0, sx, sy);
    CHECK(high.Fy == Approx(1.25 * tested.back().Fy));
    const TabularForces none = tabular_forces(model, 0.0, sx, sy);
    CHECK((none.Fx == 0.0 && none.Fy == 0.0 && none.Mz == 0.0));
  }
  // Two loads: linear in load between them.
  const auto rig = rig_curves();
  const TabularModel two = make_tabular_model({rig[0], rig[2]});
  const double mid = tabular_forces(two, 3000.0, 0.05, 0.0).Fx;
  CHECK(mid == Approx(0.5 * (tabular_forces(two, 2000.0, 0.05, 0.0).Fx + tabular_forces(two, 4000.0, 0.05, 0.0).Fx)));
  // One load: proportional in load.
  const TabularModel one = make_tabular_model({rig[1]});
  CHECK(tabular_forces(one, 6000.0, 0.0, 0.1).Fy == Approx(2.0 * tabular_forces(one, 3000.0, 0.0, 0.1).Fy));
}

TEST_CASE("Tabular combined slip reduces to pure slip and follows the generalized slip", "[massless][fast]") {
  const TabularModel model = sample();
  const TabularCurve& cx = model.Fx[1];
  const TabularCurve& cy = model.Fy[1];
  const TabularCurve& cm = model.Mz[1];
  for (double s : {-0.3, -0.05, 0.013, 0.04, 0.1, 0.25}) {
    const TabularForces x = tabular_forces(model, 3000.0, s, 0.0);
    CHECK(x.Fx == cx.value(s));
    CHECK(x.Fy == cy.at_zero());
    CHECK(x.Mz == cm.at_zero());
    const TabularForces y = tabular_forces(model, 3000.0, 0.0, s);
    CHECK(y.Fx == cx.at_zero());
    CHECK(y.Fy == cy.value(s));
    CHECK(y.Mz == cm.value(s));
    // The general formula is continuous into the pure case.
    const TabularForces near_x = tabular_forces(model, 3000.0, s, 1e-12);
    CHECK(near_x.Fx == Approx(x.Fx).margin(1e-6));
    CHECK(near_x.Fy == Approx(x.Fy).margin(1e-6));
    CHECK(near_x.Mz == Approx(x.Mz).margin(1e-6));
    const TabularForces near_y = tabular_forces(model, 3000.0, 1e-12, s);
    CHECK(near_y.Fy == Approx(y.Fy).margin(1e-6));
    CHECK(near_y.Mz == Approx(y.Mz).margin(1e-6));
  }
  // A hand computation of (P5), (P6) with Rill's factors (T4).
  const double sx = 0.05, sy = 0.04;
  const auto [hx, hy] = slip_normalization(TMeasyCurve{cx.initial_slope(), cx.slip_at_maximum(), cx.maximum(), 0, 0},
                                           TMeasyCurve{cy.initial_slope(), cy.slip_at_maximum(), cy.maximum(), 0, 0});
  CHECK(hx + hy == Approx(2.0));
  const double s = std::hypot(sx / hx, sy / hy);
  const double c = sx / hx / s, d = sy / hy / s;
  const double f = (cx.value(s * hx) - cx.at_zero()) * c * c + (cy.value(s * hy) - cy.at_zero()) * d * d;
  const TabularForces combined = tabular_forces(model, 3000.0, sx, sy);
  CHECK(combined.Fx == Approx(cx.at_zero() + f * c));
  CHECK(combined.Fy == Approx(cy.at_zero() + f * d));
  const double trail_ratio = (cm.value(sy) - cm.at_zero()) / (cy.value(sy) - cy.at_zero());
  CHECK(combined.Mz == Approx(cm.at_zero() + trail_ratio * (combined.Fy - cy.at_zero())));
  // The combined force (about the free-rolling values) stays within the larger of the maxima.
  const double bound = std::max(cx.maximum(), cy.maximum());
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const TabularForces g = tabular_forces(model, 3000.0, -0.3 + 0.6 * i / 39.0, -0.3 + 0.6 * j / 39.0);
      CHECK(std::hypot(g.Fx - cx.at_zero(), g.Fy - cy.at_zero()) <= bound * (1.0 + 1e-12));
    }
  // Given factors sG_x, sG_y change the blend, not the pure curves.
  TabularModel given = model;
  given.sG_x = 0.5;
  given.sG_y = 1.5;
  CHECK(tabular_forces(given, 3000.0, 0.07, 0.0).Fx == cx.value(0.07));
  CHECK(tabular_forces(given, 3000.0, 0.0, 0.07).Fy == cy.value(0.07));
  CHECK(tabular_forces(given, 3000.0, sx, sy).Fx != Approx(combined.Fx).epsilon(1e-6));
}

TEST_CASE("Tabular model refuses bad input naming the curve, load and index", "[massless][fast]") {
  using fetire::test::require_argument_error;
  auto rig = rig_curves();
  auto bad = rig;
  bad[1].alpha_deg = {2};
  bad[1].Fy_N = {1296.3};
  bad[1].Mz_Nm = {-19.72};
  require_argument_error([&] { make_tabular_model(bad); }, {"Fy(alpha)", "3000 N", "number of points", ">= 2"});
  bad = rig;
  bad[2].sx_percent[3] = 6.0;
  require_argument_error([&] { make_tabular_model(bad); }, {"Fx(s_x)", "4000 N", "sx_percent[3]", "sx_percent[2]"});
  bad = rig;
  bad[0].Mz_Nm[4] = std::numeric_limits<double>::quiet_NaN();
  require_argument_error([&] { make_tabular_model(bad); }, {"Mz(alpha)", "2000 N", "Mz_Nm[4]", "finite"});
  bad = rig;
  bad[1].alpha_deg[0] = std::numeric_limits<double>::quiet_NaN();
  require_argument_error([&] { make_tabular_model(bad); }, {"Fy(alpha)", "3000 N", "alpha_deg[0]"});
  bad = rig;
  bad[1].Fx_N.pop_back();
  require_argument_error([&] { make_tabular_model(bad); }, {"Fx(s_x)", "3000 N", "Fx_N", "6"});
  bad = rig;
  bad[2].load_N = 3000.0;
  require_argument_error([&] { make_tabular_model(bad); }, {"curves[2].load_N", "3000", "ascending"});
  bad = rig;
  bad[1].sx_percent.insert(bad[1].sx_percent.begin(), 0.0);
  bad[1].Fx_N.insert(bad[1].Fx_N.begin(), -20.0);  // its own point at 0 differs from free rolling (-31)
  require_argument_error([&] { make_tabular_model(bad); }, {"Fx(s_x)", "3000 N", "free-rolling", "-20"});
  bad[1].free_rolling_Fx_N.reset();
  CHECK(make_tabular_model(bad).Fx[1].at_zero() == -20.0);

  require_argument_error([] { TabularCurve({0.0}, {1.0}, "c"); }, {"c: number of points", ">= 2"});
  require_argument_error([] { TabularCurve({0.1, 0.2}, {1.0, 2.0}, "c"); }, {"c: slips[0]", "0"});
  require_argument_error([] { TabularCurve({0.0, 0.2, 0.2}, {0.0, 1.0, 2.0}, "c"); }, {"c: slips[2]", "slips[1]"});
  require_argument_error([] { TabularCurve({0.0, 0.2}, {0.0, NAN}, "c"); }, {"c: values[1]", "finite"});

  TabularModel model = sample();
  std::swap(model.loads[0], model.loads[1]);
  require_argument_error([&] { tabular_forces(model, 3000.0, 0.0, 0.0); }, {"loads[1]", "ascending"});
  model = sample();
  model.Mz.pop_back();
  require_argument_error([&] { tabular_forces(model, 3000.0, 0.0, 0.0); }, {"number of Mz curves", "3"});
  model = sample();
  model.sG_x = 1.0;
  require_argument_error([&] { tabular_forces(model, 3000.0, 0.0, 0.0); }, {"sG_y", "0"});
  model = sample();
  require_argument_error([&] { tabular_forces(model, -1.0, 0.0, 0.0); }, {"load Fz", "-1", ">= 0"});
  require_argument_error([&] { tabular_forces(model, 3000.0, NAN, 0.0); }, {"s_x", "finite"});
  // Rill's factors need a positive initial slope and maximum of each force curve.
  bad = rig;
  bad[0].Fy_N = {0.0, 0.0, 0.0, 0.0, 0.0};
  require_argument_error([&] { make_tabular_model(bad); }, {"Fy(s_y)", "2000 N", "or set sG_x, sG_y"});
  CHECK_NOTHROW(make_tabular_model(bad, 1.0, 1.0));
}
