#pragma once
// The TMEasy parameters the massless tests share: a physical model at F_N = 3 kN and 6 kN
// (p = dF0 sM / FM - 2 between 1 and 1.7 on every curve), Rill's trail law unless nMz = 2.

#include "fetire/massless/tmeasy.hpp"

namespace fetire::test {

// dF0 = 120 kN, sM = 0.1, FM = 4 kN, sS = 0.8, FS = 3.6 kN: p = dF0 sM / FM - 2 = 1.
inline massless::TMeasyCurve sample_longitudinal_curve() { return {120000.0, 0.1, 4000.0, 0.8, 3600.0}; }
// dF0 = 60 kN, sM = 0.2, FM = 3.8 kN, sS = 0.9, FS = 3.4 kN: p = 60000 * 0.2 / 3800 - 2 = 1.158.
inline massless::TMeasyCurve sample_lateral_curve() { return {60000.0, 0.2, 3800.0, 0.9, 3400.0}; }

/// The sample model with trail law nMz (1 or 2).
inline massless::TMeasyParameters sample_tmeasy(int nMz = 1) {
  massless::TMeasyParameters p;
  p.rated_load = 3000.0;
  p.nMz = nMz;
  p.rated.x = sample_longitudinal_curve();
  p.rated.y = sample_lateral_curve();
  p.rated.trail = {0.18, 0.2, 0.4};
  p.rated.contact_length = 0.12;
  p.doubled.x = {200000.0, 0.12, 7000.0, 0.9, 6200.0};
  p.doubled.y = {100000.0, 0.25, 6800.0, 1.0, 6000.0};
  p.doubled.trail = {0.16, 0.24, 0.5};
  p.doubled.contact_length = 0.17;
  return p;
}

} // namespace fetire::test
