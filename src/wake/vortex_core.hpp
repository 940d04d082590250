// Vortex core radius growth with age (SPEC 1):
//   r_c(t) = sqrt(r_0^2 + 4 alpha delta nu t),  alpha = 1.25643 (Lamb-Oseen),
// delta the Squire turbulent-viscosity factor (Squire 1965; Bhagwat & Leishman 2002).
#pragma once

#include <algorithm>
#include <cmath>

namespace dustwake::wake {

constexpr double kLambOseenAlpha = 1.25643;

/// Core radius, m, of a filament of initial radius r0 (m) and age `age_s` (s), for kinematic
/// viscosity nu (m^2/s) and Squire factor delta.
inline double core_radius(double r0, double age_s, double nu, double delta) {
  return std::sqrt(r0 * r0 + 4.0 * kLambOseenAlpha * delta * nu * std::max(age_s, 0.0));
}

}  // namespace dustwake::wake
