#pragma once
/// \file
/// The tabular massless tire model of the specification (33.3.15.3): the virtual test rig's
/// curves Fx(s_x), Fy(alpha), Mz(alpha) per load, interpolated in slip and in load by
/// shape-preserving piecewise cubic Hermite polynomials (PCHIP), combined slip by Rill's
/// generalized slip. Equations (P1)-(P8) are those of docs/theory/massless.md, "The tabular
/// model".
///
/// Conventions: those of TMEasy (tmeasy.hpp, docs/theory/massless.md "Sign conventions").
/// tabular_forces() takes s_x as a fraction and s_y = tan(alpha), so that it answers the same
/// call as tmeasy_forces(); the rig's % and degrees are converted by longitudinal_slip() and
/// lateral_slip() when the model is built. Forces in N, moments in N m, loads in N.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/massless/tmeasy.hpp"

namespace fetire::massless {

/// s_x as a fraction from the rig's percent: s_x = sx_percent / 100.
inline double longitudinal_slip(double sx_percent) { return sx_percent / 100.0; }

/// s_y = tan(alpha) from the rig's slip angle in degrees (TMEasy's lateral slip in free rolling).
inline double lateral_slip(double alpha_deg) { return std::tan(alpha_deg * std::numbers::pi / 180.0); }

namespace detail {

inline std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

/// "name[i]" (through a stream: GCC 12 warns falsely, -Wrestrict, on "[" + std::string).
inline std::string indexed(const std::string& name, std::size_t i) {
  std::ostringstream out;
  out << name << '[' << i << ']';
  return out.str();
}

/// (P2) Fritsch-Butland slope at an interior knot from the secants delta0 (left, width h0) and
/// delta1 (right, width h1): 0 at a sign change or a flat secant, else the weighted harmonic
/// mean (w0 + w1) / (w0 / delta0 + w1 / delta1), w0 = 2 h1 + h0, w1 = h1 + 2 h0. It lies in
/// (0, 3 min) of the secants' magnitudes: Fritsch-Carlson's monotonicity box.
inline double pchip_interior_slope(double h0, double h1, double delta0, double delta1) {
  if (delta0 * delta1 <= 0.0) return 0.0;
  const double w0 = 2.0 * h1 + h0;
  const double w1 = h1 + 2.0 * h0;
  return (w0 + w1) / (w0 / delta0 + w1 / delta1);
}

/// (P3) slope at an end knot: the one-sided three-point formula ((2 h0 + h1) delta0 - h0 delta1)
/// / (h0 + h1) of the end interval (width h0, secant delta0) and its neighbour (h1, delta1),
/// set to 0 if its sign differs from delta0's and limited to 3 delta0 (Fritsch-Carlson's box).
/// With a single interval (h1 = 0) the secant delta0.
inline double pchip_end_slope(double h0, double h1, double delta0, double delta1) {
  if (h1 == 0.0) return delta0;
  const double d = ((2.0 * h0 + h1) * delta0 - h0 * delta1) / (h0 + h1);
  if (d * delta0 <= 0.0) return 0.0;
  if (std::abs(d) > 3.0 * std::abs(delta0)) return 3.0 * delta0;
  return d;
}

/// (P1) the cubic Hermite polynomial on [x0, x0 + h] with values y0, y1 and slopes m0, m1, at
/// t = (x - x0) / h in [0, 1], written as y0 + (y1 - y0) t^2 (3 - 2t) + h t (1 - t) ((1 - t) m0 - t m1)
/// so that it returns y0 exactly at t = 0 and exactly a flat value on a flat interval.
inline double hermite(double t, double h, double y0, double y1, double m0, double m1) {
  return y0 + (y1 - y0) * t * t * (3.0 - 2.0 * t) + h * t * (1.0 - t) * ((1.0 - t) * m0 - t * m1);
}

/// d/dx of hermite().
inline double hermite_derivative(double t, double h, double y0, double y1, double m0, double m1) {
  const double t2 = t * t;
  return (6.0 * t2 - 6.0 * t) * (y0 - y1) / h + (3.0 * t2 - 4.0 * t + 1.0) * m0 + (3.0 * t2 - 2.0 * t) * m1;
}

} // namespace detail

/// One pure-slip curve of the tabular model: F(s) through the points (s_i, F_i), s_0 = 0 <
/// s_1 < ... < s_n, by the monotone piecewise cubic Hermite interpolant (P1)-(P4):
/// - between two points F is monotone, so it stays between them (no overshoot), and monotone
///   data give a monotone curve (Fritsch & Carlson 1980);
/// - F = F_n beyond s_n (no extrapolation; the slope at s_n is 0, so F stays C1);
/// - for s < 0, F(s) = 2 F_0 - F(-s) (P4): odd about the free-rolling value F_0 = F(0), which
///   keeps an offset (rolling resistance, ply steer) at zero slip; C1 at 0 by construction.
/// Built once and validated by the constructor; evaluating never allocates.
class TabularCurve {
public:
  /// \param slips s_i, dimensionless (the model's units: s_x as a fraction, s_y = tan(alpha));
  ///        s_0 = 0, strictly increasing, finite; at least 2 points
  /// \param values F_i (N or N m), finite; values[0] is the value at zero slip
  /// \param name names the curve in error messages ("Fy(alpha) at 3000 N")
  /// \throws ArgumentError naming the curve, the array and the index
  TabularCurve(std::vector<double> slips, std::vector<double> values, const std::string& name = "tabular curve")
      : slips_(std::move(slips)), values_(std::move(values)) {
    require_argument(slips_.size() >= 2, name + ": number of points", slips_.size(), ">= 2");
    require_argument(values_.size() == slips_.size(), name + ": number of values", values_.size(),
                     std::to_string(slips_.size()) + " (one per slip)");
    require_argument(slips_[0] == 0.0, name + ": slips[0]", slips_[0], "0 (the point at zero slip)");
    for (std::size_t i = 0; i < slips_.size(); ++i) {
      require_argument(std::isfinite(values_[i]), name + ": " + detail::indexed("values", i), values_[i], "finite");
      if (i > 0)
        require_argument(std::isfinite(slips_[i]) && slips_[i] > slips_[i - 1], name + ": " + detail::indexed("slips", i),
                         slips_[i], "finite and > " + detail::indexed("slips", i - 1) + " = " + detail::number(slips_[i - 1]));
    }
    const std::size_t n = slips_.size() - 1;  // number of intervals
    const auto h = [this](std::size_t i) { return slips_[i + 1] - slips_[i]; };
    const auto delta = [this, &h](std::size_t i) { return (values_[i + 1] - values_[i]) / h(i); };
    slopes_.assign(n + 1, 0.0);
    slopes_[0] = n == 1 ? delta(0) : detail::pchip_end_slope(h(0), h(1), delta(0), delta(1));  // (P3)
    for (std::size_t i = 1; i < n; ++i)
      slopes_[i] = detail::pchip_interior_slope(h(i - 1), h(i), delta(i - 1), delta(i));  // (P2)
    slopes_[n] = 0.0;  // flat continuation beyond s_n
    // Rill's data of the curve's odd part F - F_0: the largest value lies at a point, since F is
    // monotone between points.
    for (std::size_t i = 1; i <= n; ++i)
      if (i == 1 || values_[i] - values_[0] > maximum_) {
        maximum_ = values_[i] - values_[0];
        slip_at_maximum_ = slips_[i];
      }
  }

  /// F(s), (P1)-(P4): exactly F_i at s_i; F_n beyond s_n; 2 F_0 - F(-s) for s < 0.
  /// \param slip s (dimensionless); NaN gives NaN
  /// \return N or N m
  double value(double slip) const {
    if (std::isnan(slip)) return slip;
    if (slip < 0.0) return 2.0 * values_[0] - value(-slip);
    if (slip >= slips_.back()) return values_.back();
    const std::size_t i = interval(slip);
    const double h = slips_[i + 1] - slips_[i];
    return detail::hermite((slip - slips_[i]) / h, h, values_[i], values_[i + 1], slopes_[i], slopes_[i + 1]);
  }

  /// dF/ds (continuous; even about s = 0).
  double derivative(double slip) const {
    if (std::isnan(slip)) return slip;
    if (slip < 0.0) return derivative(-slip);
    if (slip >= slips_.back()) return 0.0;
    const std::size_t i = interval(slip);
    const double h = slips_[i + 1] - slips_[i];
    return detail::hermite_derivative((slip - slips_[i]) / h, h, values_[i], values_[i + 1], slopes_[i],
                                      slopes_[i + 1]);
  }

  const std::vector<double>& slips() const { return slips_; }     ///< s_i, s_0 = 0
  const std::vector<double>& values() const { return values_; }   ///< F_i
  const std::vector<double>& slopes() const { return slopes_; }   ///< the Hermite slopes m_i of (P2), (P3)
  double at_zero() const { return values_[0]; }                   ///< F_0, the free-rolling value
  double initial_slope() const { return slopes_[0]; }             ///< m_0 = F'(0), per unit slip
  /// The largest F_i - F_0 (i >= 1): Rill's FM of the curve's odd part, N or N m.
  double maximum() const { return maximum_; }
  /// The s_i of maximum(): Rill's sM.
  double slip_at_maximum() const { return slip_at_maximum_; }

private:
  std::size_t interval(double s) const {  // i with s_i <= s < s_{i+1}, for 0 <= s < s_n
    const auto it = std::upper_bound(slips_.begin(), slips_.end(), s);
    return static_cast<std::size_t>(it - slips_.begin()) - 1;
  }

  std::vector<double> slips_, values_, slopes_;
  double maximum_ = 0.0, slip_at_maximum_ = 0.0;
};

/// The rig's curves at one load, as the rig reports them (docs/file-formats.md "Rig result",
/// `curves[i]`, and fetire::rig::LoadResult): a plain struct, so that this header does not
/// depend on the rig. The rig's levels start at the first step; the point at zero slip is
/// (0, the free-rolling value), taken from `free_rolling_*` when given, else 0. A curve may
/// instead start with its own point at 0; then a given free-rolling value must equal it.
struct TabularLoadCurves {
  double load_N = 0.0;                      ///< vertical load, N
  std::vector<double> sx_percent;           ///< s_x levels, %
  std::vector<double> Fx_N;                 ///< Fx per s_x level, N
  std::vector<double> alpha_deg;            ///< slip angle levels, deg (< 90)
  std::vector<double> Fy_N;                 ///< Fy per alpha level, N
  std::vector<double> Mz_Nm;                ///< Mz per alpha level, N m
  std::optional<double> free_rolling_Fx_N;  ///< Fx at s_x = 0 (rolling resistance), N
  std::optional<double> free_rolling_Fy_N;  ///< Fy at alpha = 0 (ply steer), N
  std::optional<double> free_rolling_Mz_Nm; ///< Mz at alpha = 0, N m
};

/// The tabular model: at each tested load (ascending) the curves Fx(s_x), Fy(s_y), Mz(s_y) in
/// the model's slips (s_x fraction, s_y = tan alpha). Interpolated in load by (P7), combined
/// slip by (P5), (P6).
struct TabularModel {
  std::vector<double> loads;     ///< tested loads, N, > 0 and strictly ascending
  std::vector<TabularCurve> Fx;  ///< Fx(s_x) per load, N
  std::vector<TabularCurve> Fy;  ///< Fy(s_y) per load, N
  std::vector<TabularCurve> Mz;  ///< Mz(s_y) per load, N m
  /// The slip normalisation factors s^_x, s^_y of the generalized slip (P5), as TMEasy's
  /// sG_x, sG_y (33.3.15.2); both 0 (the default) selects Rill's factors (T4) at each load.
  double sG_x = 0.0;
  double sG_y = 0.0;

  /// \throws ArgumentError: no load; a load not finite, not > 0 or not above the previous one
  /// (naming the index); curve counts differing from the loads'; sG_x, sG_y not both 0 or both
  /// > 0; for Rill's factors, a force curve without a positive initial slope or maximum (naming
  /// the curve and load).
  void validate() const;
};

/// Forces and moment of tabular_forces().
struct TabularForces {
  double Fx = 0.0;  ///< longitudinal force, N (> 0 driving)
  double Fy = 0.0;  ///< lateral force, N (> 0 for s_y > 0)
  double Mz = 0.0;  ///< aligning moment, N m
};

inline void TabularModel::validate() const {
  // Called on every tabular_forces(): the messages are composed only when a check fails.
  require_argument(!loads.empty(), "tabular model: number of loads", loads.size(), ">= 1");
  for (std::size_t k = 0; k < loads.size(); ++k) {
    if (!detail::finite_positive(loads[k]))
      require_argument(false, "tabular model: " + detail::indexed("loads", k) + " [N]", loads[k], "finite and > 0");
    if (k > 0 && !(loads[k] > loads[k - 1]))
      require_argument(false, "tabular model: " + detail::indexed("loads", k) + " [N]", loads[k],
                       "> " + detail::indexed("loads", k - 1) + " = " + detail::number(loads[k - 1]) + " (ascending)");
  }
  for (const auto& [curves, name] : {std::pair{&Fx, "Fx"}, std::pair{&Fy, "Fy"}, std::pair{&Mz, "Mz"}})
    if (curves->size() != loads.size())
      require_argument(false, std::string("tabular model: number of ") + name + " curves", curves->size(),
                       std::to_string(loads.size()) + " (one per load)");
  const bool automatic = sG_x == 0.0 && sG_y == 0.0;
  require_argument(automatic || detail::finite_positive(sG_x), "tabular model: sG_x", sG_x,
                   "> 0, or sG_x = sG_y = 0 for Rill's automatic normalisation");
  require_argument(automatic || detail::finite_positive(sG_y), "tabular model: sG_y", sG_y,
                   "> 0, or sG_x = sG_y = 0 for Rill's automatic normalisation");
  if (!automatic) return;
  for (std::size_t k = 0; k < loads.size(); ++k)
    for (const auto& [curve, name] : {std::pair{&Fx[k], "Fx(s_x)"}, std::pair{&Fy[k], "Fy(s_y)"}}) {
      const bool slope_ok = curve->initial_slope() > 0.0;
      if (slope_ok && curve->maximum() > 0.0) continue;
      const std::string at = std::string(name) + " at load " + detail::number(loads[k]) + " N: ";
      require_argument(slope_ok, at + "initial slope", curve->initial_slope(),
                       "> 0 for Rill's normalisation (T4), or set sG_x, sG_y");
      require_argument(false, at + "maximum minus the value at zero slip", curve->maximum(),
                       "> 0 for Rill's normalisation (T4), or set sG_x, sG_y");
    }
}

namespace detail {

/// One curve of the input: the points as given, the point at zero prepended from the
/// free-rolling value (or 0) unless the curve has its own; `to_slip` converts the rig's unit.
template <typename ToSlip>
TabularCurve tabular_curve_from_rig(const std::vector<double>& levels, const std::vector<double>& values,
                                    const std::optional<double>& at_zero, ToSlip to_slip, const std::string& curve,
                                    const std::string& level_name, const std::string& value_name, double max_level) {
  require_argument(levels.size() >= 2, curve + ": number of points of " + level_name, levels.size(), ">= 2");
  require_argument(values.size() == levels.size(), curve + ": number of points of " + value_name, values.size(),
                   std::to_string(levels.size()) + " (one per " + level_name + " level)");
  for (std::size_t i = 0; i < levels.size(); ++i) {
    require_argument(std::isfinite(values[i]), curve + ": " + indexed(value_name, i), values[i], "finite");
    const bool first = i == 0;
    const double lower = first ? 0.0 : levels[i - 1];
    const bool ok = std::isfinite(levels[i]) && levels[i] < max_level && (first ? levels[i] >= 0.0 : levels[i] > lower);
    const std::string expected = first ? std::string(">= 0") : "> " + indexed(level_name, i - 1) + " = " + number(lower);
    require_argument(ok, curve + ": " + indexed(level_name, i), levels[i],
                     expected + " (ascending) and < " + number(max_level));
  }
  std::vector<double> slips, forces;
  slips.reserve(levels.size() + 1);
  forces.reserve(levels.size() + 1);
  if (levels[0] == 0.0) {
    require_argument(!at_zero || *at_zero == values[0], curve + ": free-rolling value", at_zero.value_or(0.0),
                     "equal to " + value_name + "[0] = " + number(values[0]) + " (the curve's own point at zero)");
  } else {
    slips.push_back(0.0);
    forces.push_back(at_zero.value_or(0.0));
  }
  for (std::size_t i = 0; i < levels.size(); ++i) {
    slips.push_back(to_slip(levels[i]));
    forces.push_back(values[i]);
  }
  return TabularCurve(std::move(slips), std::move(forces), curve);
}

} // namespace detail

/// Builds the tabular model from the rig's curves: s_x = sx_percent / 100 and
/// s_y = tan(alpha), the point at zero slip from the free-rolling values (else 0).
/// \param rig the curves per load, loads ascending
/// \param sG_x, sG_y the normalisation factors of (P5); 0, 0 for Rill's (T4)
/// \throws ArgumentError naming the curve, its load and the index: fewer than 2 points, slips
///         not ascending (or alpha >= 90 deg), NaN, mismatched lengths, loads not ascending
inline TabularModel make_tabular_model(const std::vector<TabularLoadCurves>& rig, double sG_x = 0.0,
                                       double sG_y = 0.0) {
  TabularModel model;
  model.sG_x = sG_x;
  model.sG_y = sG_y;
  for (std::size_t k = 0; k < rig.size(); ++k) {
    const TabularLoadCurves& r = rig[k];
    const std::string at = " at load " + detail::number(r.load_N) + " N (curves[" + std::to_string(k) + "])";
    require_argument(detail::finite_positive(r.load_N), "tabular model: curves[" + std::to_string(k) + "].load_N",
                     r.load_N, "finite and > 0");
    if (k > 0)
      require_argument(r.load_N > rig[k - 1].load_N, "tabular model: curves[" + std::to_string(k) + "].load_N",
                       r.load_N, "> curves[" + std::to_string(k - 1) + "].load_N = " + detail::number(rig[k - 1].load_N) +
                                     " (loads ascending)");
    model.loads.push_back(r.load_N);
    model.Fx.push_back(detail::tabular_curve_from_rig(r.sx_percent, r.Fx_N, r.free_rolling_Fx_N, longitudinal_slip,
                                                      "Fx(s_x)" + at, "sx_percent", "Fx_N", 100.0));
    model.Fy.push_back(detail::tabular_curve_from_rig(r.alpha_deg, r.Fy_N, r.free_rolling_Fy_N, lateral_slip,
                                                      "Fy(alpha)" + at, "alpha_deg", "Fy_N", 90.0));
    model.Mz.push_back(detail::tabular_curve_from_rig(r.alpha_deg, r.Mz_Nm, r.free_rolling_Mz_Nm, lateral_slip,
                                                      "Mz(alpha)" + at, "alpha_deg", "Mz_Nm", 90.0));
  }
  model.validate();
  return model;
}

namespace detail {

/// (P5), (P6) the model at its k-th tested load.
inline TabularForces tabular_forces_at_tested_load(const TabularModel& m, std::size_t k, double sx, double sy) {
  const TabularCurve& cx = m.Fx[k];
  const TabularCurve& cy = m.Fy[k];
  const TabularCurve& cm = m.Mz[k];
  TabularForces out;
  // Pure slip directly, so that the rig's points come back to the last bit.
  if (sy == 0.0) return {cx.value(sx), cy.at_zero(), cm.at_zero()};
  if (sx == 0.0) return {cx.at_zero(), cy.value(sy), cm.value(sy)};
  double hx = m.sG_x, hy = m.sG_y;
  if (hx == 0.0) {
    // Rill's factors (T4) from the odd parts' dF0, sM, FM: the TMEasy helper reads only these.
    const TMeasyCurve x{cx.initial_slope(), cx.slip_at_maximum(), cx.maximum(), 0.0, 0.0};
    const TMeasyCurve y{cy.initial_slope(), cy.slip_at_maximum(), cy.maximum(), 0.0, 0.0};
    std::tie(hx, hy) = slip_normalization(x, y);
  }
  // (P5) s = |(s_x / s^_x, s_y / s^_y)|, cos phi = s_x^N / s, sin phi = s_y^N / s
  const double sxn = sx / hx;
  const double syn = sy / hy;
  const double s = std::hypot(sxn, syn);
  const double c = sxn / s;
  const double d = syn / s;
  // (P6) F = g_x(s s^_x) cos^2 + g_y(s s^_y) sin^2 of the odd parts g = F(.) - F(0)
  const double gx = cx.value(s * hx) - cx.at_zero();
  const double gy = cy.value(s * hy) - cy.at_zero();
  const double f = gx * c * c + gy * d * d;
  out.Fx = cx.at_zero() + f * c;
  out.Fy = cy.at_zero() + f * d;
  // (P6) Mz - Mz(0) = -n (Fy - Fy(0)), the trail n of pure slip at s_y, as TMEasy's (T8), (T9)
  const double pure_fy = cy.value(sy) - cy.at_zero();
  const double pure_mz = cm.value(sy) - cm.at_zero();
  out.Mz = cm.at_zero() + (pure_fy != 0.0 ? pure_mz * (out.Fy - cy.at_zero()) / pure_fy : pure_mz);
  return out;
}

} // namespace detail

/// Steady-state forces and aligning moment of the tabular model: the same call as
/// tmeasy_forces(). At a tested load and pure slip, the rig's points exactly (P1); between
/// points and between tested loads the values stay between their neighbours (P1)-(P3), (P7);
/// below the first and above the last tested load the nearest load's result scaled by the load
/// ratio (P8). Combined slip by Rill's generalized slip (P5), (P6), exactly the pure curves
/// when the other slip is zero.
/// \param model the model (validated on every call)
/// \param load Fz >= 0, N; 0 gives zero forces
/// \param sx longitudinal slip s_x (fraction, > 0 driving)
/// \param sy lateral slip s_y = tan(alpha)
/// \return Fx, Fy (N) and Mz (N m)
/// \throws ArgumentError for an invalid model, a negative or non-finite load, non-finite slips
inline TabularForces tabular_forces(const TabularModel& model, double load, double sx, double sy) {
  if (!(std::isfinite(load) && load >= 0.0)) require_argument(false, "load Fz [N]", load, ">= 0");
  if (!std::isfinite(sx)) require_argument(false, "longitudinal slip s_x", sx, "finite");
  if (!std::isfinite(sy)) require_argument(false, "lateral slip s_y", sy, "finite");
  model.validate();  // allocates nothing unless the model is invalid
  const std::vector<double>& L = model.loads;
  const std::size_t n = L.size();
  const auto at = [&](std::size_t k) { return detail::tabular_forces_at_tested_load(model, k, sx, sy); };
  const auto scaled = [](TabularForces f, double ratio) { return TabularForces{f.Fx * ratio, f.Fy * ratio, f.Mz * ratio}; };
  if (load <= L.front()) return load == L.front() ? at(0) : scaled(at(0), load / L.front());  // (P8)
  if (load >= L.back()) return load == L.back() ? at(n - 1) : scaled(at(n - 1), load / L.back());
  // (P7) PCHIP in load through the tested loads' results at the same (s_x, s_y); the slopes at
  // L_k, L_k+1 need the loads k-1 .. k+2 only.
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(L.begin(), L.end(), load) - L.begin()) - 1;
  if (load == L[k]) return at(k);
  const std::size_t first = k == 0 ? 0 : k - 1;
  const std::size_t last = std::min(k + 2, n - 1);
  TabularForces r[4];
  for (std::size_t j = first; j <= last; ++j) r[j - first] = at(j);
  const auto component = [&](double TabularForces::*member) {
    const auto y = [&](std::size_t j) { return r[j - first].*member; };
    const auto h = [&](std::size_t j) { return L[j + 1] - L[j]; };
    const auto delta = [&](std::size_t j) { return (y(j + 1) - y(j)) / h(j); };
    const auto slope = [&](std::size_t j) {
      if (j == 0) return detail::pchip_end_slope(h(0), n > 2 ? h(1) : 0.0, delta(0), n > 2 ? delta(1) : 0.0);
      if (j == n - 1)
        return detail::pchip_end_slope(h(n - 2), n > 2 ? h(n - 3) : 0.0, delta(n - 2), n > 2 ? delta(n - 3) : 0.0);
      return detail::pchip_interior_slope(h(j - 1), h(j), delta(j - 1), delta(j));
    };
    return detail::hermite((load - L[k]) / h(k), h(k), y(k), y(k + 1), slope(k), slope(k + 1));
  };
  return {component(&TabularForces::Fx), component(&TabularForces::Fy), component(&TabularForces::Mz)};
}

} // namespace fetire::massless
