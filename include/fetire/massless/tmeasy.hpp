#pragma once
/// \file
/// TMEasy, the handling tire model of G. Rill, in its steady-state form: the massless model
/// that the specification generates from the virtual test rig (33.3.15), with the spec's
/// aligning-moment modification nMz = 2. Equations (T1)-(T9) are those of
/// docs/theory/massless.md, which cites Rill's book and papers for each.
///
/// Conventions (docs/theory/massless.md, "Sign conventions"):
/// - s_x is the longitudinal slip as a fraction (not %), s_x > 0 drives: Fx > 0.
/// - s_y is Rill's lateral slip s_y = -v_y / (r_D |Omega|), which is tan(alpha) in free
///   rolling (r_D Omega = v_x); pass tan(alpha), not alpha and not degrees. With the rig's
///   alpha (the hub's yaw, the wheel turned to the left of its path for alpha > 0;
///   docs/theory/rig.md "Sign convention") s_y > 0 gives Fy > 0.
/// - Mz = -n Fy: the aligning moment, negative for Fy > 0 while the trail n is positive.
/// Forces in N, slips dimensionless, initial slopes in N per unit slip, lengths in m.

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "fetire/core/error.hpp"

namespace fetire::massless {

/// Rill's characteristic of one direction (x or y) at one load: the force rises from 0 with
/// the slope dF0, peaks at (sM, FM) and settles on FS from sS on (T1).
struct TMeasyCurve {
  double initial_slope = 0.0;     ///< dF0, N per unit slip
  double slip_at_maximum = 0.0;   ///< sM
  double maximum = 0.0;           ///< FM, N
  double slip_at_sliding = 0.0;   ///< sS
  double sliding = 0.0;           ///< FS, N

  /// Rill's conditions for a physical curve: 0 < sM < sS, 0 < FS <= FM and dF0 >= 2 FM / sM
  /// (the rational part has no inflection point before sM; below that bound it starts convex).
  /// \param where names the curve in the message ("longitudinal curve at F_N")
  /// \throws ArgumentError naming the field, its value and the condition
  void validate(const std::string& where = "TMEasy curve") const;

  /// F(s) of (T1): rational up to sM, cubic blend from FM to FS up to sS, FS beyond; odd in s.
  /// \param slip s (dimensionless)
  /// \return the force, N
  double force(double slip) const;
};

/// The pneumatic trail law of one load (T6), (T7): n / L starts at (n/L)_0, crosses zero at
/// sQ^0 and (Rill's original law only) returns to zero from below at sQ^E.
struct TMeasyTrail {
  double ratio_at_zero = 0.0;           ///< (n/L)_0, trail over contact length at s_y = 0
  double slip_at_zero_trail = 0.0;      ///< s_Q^0 (Rill's s_y^0)
  double slip_at_vanishing = 0.0;       ///< s_Q^E (Rill's s_y^E), used by nMz = 1 only
};

/// Everything TMEasy needs at one load: both characteristics, the trail law and the
/// contact length L that turns n / L into the trail n.
struct TMeasyLoadPoint {
  TMeasyCurve x;                 ///< longitudinal characteristic, Fx(s_x)
  TMeasyCurve y;                 ///< lateral characteristic, Fy(s_y)
  TMeasyTrail trail;             ///< n / L against s_y
  double contact_length = 0.0;   ///< L, m
};

/// The TMEasy model: data at the rated load F_N and at 2 F_N, interpolated in load by (T2).
struct TMeasyParameters {
  double rated_load = 0.0;       ///< F_N, N
  TMeasyLoadPoint rated;         ///< at F_N
  TMeasyLoadPoint doubled;       ///< at 2 F_N
  int nMz = 1;                   ///< trail law: 1 Rill's original (T6), 2 the spec's (T7)
  /// The spec's sG_x, sG_y (33.3.15.2), read as Rill's slip normalisation factors s^_x, s^_y
  /// of the generalized slip (T3); 0 (both) selects Rill's automatic factors (T4).
  double sG_x = 0.0;
  double sG_y = 0.0;

  /// \throws ArgumentError naming the field (F_N > 0, each curve by TMeasyCurve::validate,
  /// (n/L)_0 >= 0, 0 < s_Q^0 (<= s_Q^E for nMz = 1), L > 0, nMz 1 or 2, sG both 0 or both > 0)
  void validate() const;
};

/// Forces and moment of tmeasy_forces(), with the intermediate quantities a fit may want.
struct TMeasyForces {
  double Fx = 0.0;                 ///< longitudinal force, N (> 0 driving)
  double Fy = 0.0;                 ///< lateral force, N (> 0 for s_y > 0)
  double Mz = 0.0;                 ///< aligning moment -n Fy, N m
  double generalized_slip = 0.0;   ///< s of (T3)
  double force = 0.0;              ///< F(s) >= 0 of the combined curve (T5), N
  double trail = 0.0;              ///< n = (n/L) L, m
};

namespace detail {

/// (T2) Rill's degressive law for dF0, FM, FS: the parabola in q = Fz / F_N through 0, y1 at
/// q = 1 and y2 at q = 2.
inline double load_quadratic(double y1, double y2, double q) {
  return q * (2.0 * y1 - 0.5 * y2 - (y1 - 0.5 * y2) * q);
}

/// (T2) the straight line through y1 at q = 1 and y2 at q = 2, for sM, sS and the trail data.
inline double load_linear(double y1, double y2, double q) { return y1 + (y2 - y1) * (q - 1.0); }

inline bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

/// What force() needs (weaker than validate(): no bound on dF0, so that curves made by (T2)
/// and (T5) from valid ones pass). Throws ArgumentError naming `where`.
inline void require_defined(const TMeasyCurve& c, const std::string& where) {
  require_argument(finite_positive(c.initial_slope), where + ": initial_slope dF0", c.initial_slope, "> 0");
  require_argument(finite_positive(c.slip_at_maximum), where + ": slip_at_maximum sM", c.slip_at_maximum, "> 0");
  require_argument(finite_positive(c.maximum), where + ": maximum FM", c.maximum, "> 0");
  require_argument(std::isfinite(c.slip_at_sliding) && c.slip_at_sliding > c.slip_at_maximum,
                   where + ": slip_at_sliding sS", c.slip_at_sliding, "> sM = " + std::to_string(c.slip_at_maximum));
  require_argument(finite_positive(c.sliding) && c.sliding <= c.maximum, where + ": sliding FS", c.sliding,
                   "in (0, FM = " + std::to_string(c.maximum) + "]");
}

inline void require_trail(const TMeasyTrail& t, int nMz, const std::string& where) {
  require_argument(std::isfinite(t.ratio_at_zero) && t.ratio_at_zero >= 0.0, where + ": ratio_at_zero (n/L)_0",
                   t.ratio_at_zero, ">= 0");
  require_argument(finite_positive(t.slip_at_zero_trail), where + ": slip_at_zero_trail s_Q^0",
                   t.slip_at_zero_trail, "> 0");
  if (nMz == 1)
    require_argument(std::isfinite(t.slip_at_vanishing) && t.slip_at_vanishing >= t.slip_at_zero_trail,
                     where + ": slip_at_vanishing s_Q^E", t.slip_at_vanishing,
                     ">= s_Q^0 = " + std::to_string(t.slip_at_zero_trail) + " (nMz = 1)");
}

} // namespace detail

inline void TMeasyCurve::validate(const std::string& where) const {
  detail::require_defined(*this, where);
  // Rill: p = dF0 sM / FM - 2 >= 0, else F(s) is convex near 0 (an inflection before sM).
  const double bound = 2.0 * maximum / slip_at_maximum;
  require_argument(initial_slope >= bound * (1.0 - 1e-12), where + ": initial_slope dF0", initial_slope,
                   ">= 2 FM / sM = " + std::to_string(bound));
}

inline double TMeasyCurve::force(double slip) const {
  const double s = std::abs(slip);
  double f;
  if (s <= slip_at_maximum) {
    // (T1a) F = dF0 s / (1 + sigma (sigma + p)), sigma = s / sM, p = dF0 sM / FM - 2
    const double sigma = s / slip_at_maximum;
    const double p = initial_slope * slip_at_maximum / maximum - 2.0;
    f = initial_slope * s / (1.0 + sigma * (sigma + p));
  } else if (s <= slip_at_sliding) {
    // (T1b) F = FM - (FM - FS) sigma^2 (3 - 2 sigma), sigma = (s - sM) / (sS - sM)
    const double sigma = (s - slip_at_maximum) / (slip_at_sliding - slip_at_maximum);
    f = maximum - (maximum - sliding) * sigma * sigma * (3.0 - 2.0 * sigma);
  } else {
    f = sliding;  // (T1c)
  }
  return std::copysign(f, slip);
}

inline void TMeasyParameters::validate() const {
  require_argument(detail::finite_positive(rated_load), "rated load F_N [N]", rated_load, "> 0");
  require_argument(nMz == 1 || nMz == 2, "nMz", nMz, "1 (Rill's trail law) or 2 (the spec's modification)");
  rated.x.validate("longitudinal curve at F_N");
  rated.y.validate("lateral curve at F_N");
  doubled.x.validate("longitudinal curve at 2 F_N");
  doubled.y.validate("lateral curve at 2 F_N");
  detail::require_trail(rated.trail, nMz, "trail at F_N");
  detail::require_trail(doubled.trail, nMz, "trail at 2 F_N");
  require_argument(detail::finite_positive(rated.contact_length), "contact length L at F_N [m]",
                   rated.contact_length, "> 0");
  require_argument(detail::finite_positive(doubled.contact_length), "contact length L at 2 F_N [m]",
                   doubled.contact_length, "> 0");
  const bool automatic = sG_x == 0.0 && sG_y == 0.0;
  require_argument(automatic || detail::finite_positive(sG_x), "sG_x", sG_x,
                   "> 0, or sG_x = sG_y = 0 for Rill's automatic normalisation");
  require_argument(automatic || detail::finite_positive(sG_y), "sG_y", sG_y,
                   "> 0, or sG_x = sG_y = 0 for Rill's automatic normalisation");
}

/// The model's data at a load by Rill's load law (T2): dF0, FM, FS quadratic in Fz / F_N
/// through zero, sM, sS, (n/L)_0, s_Q^0, s_Q^E and L linear; exact at F_N and 2 F_N,
/// extrapolated outside.
/// \param load Fz > 0, N
/// \throws ArgumentError for invalid parameters, or when the extrapolation leaves a curve
///         or trail that is not defined (e.g. sM <= 0 at a small load), naming the load
inline TMeasyLoadPoint tmeasy_at_load(const TMeasyParameters& parameters, double load) {
  parameters.validate();
  require_argument(detail::finite_positive(load), "load Fz [N]", load, "> 0");
  const double q = load / parameters.rated_load;
  const TMeasyLoadPoint& a = parameters.rated;
  const TMeasyLoadPoint& b = parameters.doubled;
  const auto curve = [q](const TMeasyCurve& c1, const TMeasyCurve& c2) {
    TMeasyCurve c;
    c.initial_slope = detail::load_quadratic(c1.initial_slope, c2.initial_slope, q);
    c.slip_at_maximum = detail::load_linear(c1.slip_at_maximum, c2.slip_at_maximum, q);
    c.maximum = detail::load_quadratic(c1.maximum, c2.maximum, q);
    c.slip_at_sliding = detail::load_linear(c1.slip_at_sliding, c2.slip_at_sliding, q);
    c.sliding = detail::load_quadratic(c1.sliding, c2.sliding, q);
    return c;
  };
  TMeasyLoadPoint p;
  p.x = curve(a.x, b.x);
  p.y = curve(a.y, b.y);
  p.trail.ratio_at_zero = detail::load_linear(a.trail.ratio_at_zero, b.trail.ratio_at_zero, q);
  p.trail.slip_at_zero_trail = detail::load_linear(a.trail.slip_at_zero_trail, b.trail.slip_at_zero_trail, q);
  p.trail.slip_at_vanishing = detail::load_linear(a.trail.slip_at_vanishing, b.trail.slip_at_vanishing, q);
  p.contact_length = detail::load_linear(a.contact_length, b.contact_length, q);
  const std::string at = " at Fz = " + std::to_string(load) + " N";
  detail::require_defined(p.x, "longitudinal curve" + at);
  detail::require_defined(p.y, "lateral curve" + at);
  detail::require_trail(p.trail, parameters.nMz, "trail" + at);
  require_argument(detail::finite_positive(p.contact_length), "contact length L" + at, p.contact_length, "> 0");
  return p;
}

/// n / L against the lateral slip, even in s_y:
/// nMz = 1, Rill's law (T6): with w = sQ0 / sQE and sigma = |s_y| / sQ0,
///   (n/L)_0 [(1 - w)(1 - sigma) + w (1 - (3 - 2 sigma) sigma^2)]          for |s_y| <= sQ0,
///   -(1 - w) (n/L)_0 (|s_y| - sQ0) / sQ0 ((sQE - |s_y|) / (sQE - sQ0))^2   for sQ0 < |s_y| <= sQE,
///   0                                                                     beyond;
/// nMz = 2, the spec's modification (T7): (n/L)_0 (1 - |s_y| / sQ0)^2 up to sQ0, 0 beyond.
/// \param trail the law's data at the current load
/// \param nMz 1 or 2
/// \param sy lateral slip s_y (tan alpha)
/// \return n / L (dimensionless)
/// \throws ArgumentError for bad data or a non-finite slip
inline double pneumatic_trail_ratio(const TMeasyTrail& trail, int nMz, double sy) {
  require_argument(nMz == 1 || nMz == 2, "nMz", nMz, "1 or 2");
  detail::require_trail(trail, nMz, "trail");
  require_argument(std::isfinite(sy), "lateral slip s_y", sy, "finite");
  const double s = std::abs(sy);
  const double n0 = trail.ratio_at_zero;
  const double s0 = trail.slip_at_zero_trail;
  if (nMz == 2) return s <= s0 ? n0 * (1.0 - s / s0) * (1.0 - s / s0) : 0.0;
  const double sE = trail.slip_at_vanishing;
  if (s > sE) return 0.0;
  const double w = s0 / sE;
  if (s <= s0) {
    const double sigma = s / s0;
    return n0 * ((1.0 - w) * (1.0 - sigma) + w * (1.0 - (3.0 - 2.0 * sigma) * sigma * sigma));
  }
  const double fade = (sE - s) / (sE - s0);
  return -(1.0 - w) * n0 * (s - s0) / s0 * fade * fade;
}

/// Rill's slip normalisation factors s^_x, s^_y of (T4), from the characteristics at the
/// current load; they sum to 2 and weight the slips so that x and y saturate alike.
/// \return {s^_x, s^_y}
inline std::pair<double, double> slip_normalization(const TMeasyCurve& x, const TMeasyCurve& y) {
  const double sm = x.slip_at_maximum + y.slip_at_maximum;
  const double ax = x.maximum / x.initial_slope;
  const double ay = y.maximum / y.initial_slope;
  return {x.slip_at_maximum / sm + ax / (ax + ay), y.slip_at_maximum / sm + ay / (ax + ay)};
}

/// Steady-state TMEasy forces and aligning moment at combined slip, by Rill's generalized
/// slip (T3)-(T5) and the trail (T6)-(T8). Reduces to the pure characteristics when the
/// other slip is zero; |(Fx, Fy)| <= max(FMx, FMy) at the load.
/// \param parameters the model (validated on every call)
/// \param load Fz >= 0, N; at Fz = 0 (wheel off the ground) every output is zero
/// \param sx longitudinal slip s_x (fraction, > 0 driving)
/// \param sy lateral slip s_y = tan(alpha) (> 0 gives Fy > 0)
/// \return forces, moment and the generalized slip
/// \throws ArgumentError for invalid parameters, a negative or non-finite load, non-finite slips
inline TMeasyForces tmeasy_forces(const TMeasyParameters& parameters, double load, double sx, double sy) {
  require_argument(std::isfinite(load) && load >= 0.0, "load Fz [N]", load, ">= 0");
  require_argument(std::isfinite(sx), "longitudinal slip s_x", sx, "finite");
  require_argument(std::isfinite(sy), "lateral slip s_y", sy, "finite");
  TMeasyForces out;
  if (load == 0.0) {
    parameters.validate();
    return out;
  }
  const TMeasyLoadPoint p = tmeasy_at_load(parameters, load);
  auto [hx, hy] = slip_normalization(p.x, p.y);
  if (parameters.sG_x > 0.0) {
    hx = parameters.sG_x;
    hy = parameters.sG_y;
  }
  // (T3) s = |(s_x / s^_x, s_y / s^_y)|, cos phi = s_x^N / s, sin phi = s_y^N / s
  const double sxn = sx / hx;
  const double syn = sy / hy;
  const double s = std::hypot(sxn, syn);
  out.generalized_slip = s;
  out.trail = pneumatic_trail_ratio(p.trail, parameters.nMz, sy) * p.contact_length;  // (T8) n = (n/L) L
  if (s == 0.0) return out;
  const double c = sxn / s;
  const double d = syn / s;
  // (T5) the combined characteristic along phi
  TMeasyCurve g;
  g.initial_slope = std::hypot(p.x.initial_slope * hx * c, p.y.initial_slope * hy * d);
  g.slip_at_maximum = std::hypot(p.x.slip_at_maximum / hx * c, p.y.slip_at_maximum / hy * d);
  g.maximum = std::hypot(p.x.maximum * c, p.y.maximum * d);
  g.slip_at_sliding = std::hypot(p.x.slip_at_sliding / hx * c, p.y.slip_at_sliding / hy * d);
  g.sliding = std::hypot(p.x.sliding * c, p.y.sliding * d);
  out.force = g.force(s);
  out.Fx = out.force * c;
  out.Fy = out.force * d;
  out.Mz = -out.trail * out.Fy;  // (T9)
  return out;
}

} // namespace fetire::massless
