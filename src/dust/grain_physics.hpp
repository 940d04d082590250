// The formulas of one grain near the ground and in the air (SPEC sections 2 and 3; the
// paper's section 4). Plain functions of numbers, SI units, so that each can be tested
// against its closed form.
#pragma once

#include <cmath>

#include "dustwake/dust_settings.hpp"

namespace dustwake::dust {

constexpr double kPi = 3.14159265358979323846;
constexpr double kKarman = 0.41;             // von Karman's constant k (paper Eq. 3)
constexpr double kOwenFactor = 2.8;          // lift-off speed / u*t (Owen 1964, paper 4.1)
constexpr double kRoughnessPerDiameter = 1.0 / 30.0;  // k_r = d_p / 30 (Nikuradse, paper 4.1)

/// Nikuradse roughness length k_r = d/30, m.
inline double roughness_length(double diameter) { return kRoughnessPerDiameter * diameter; }

/// Friction velocity from the outer speed u(delta) by the log law (SPEC 2, the corrected
/// Eq. 4): u* = k u(delta) / ln(delta / k_r).
inline double friction_velocity(double u_delta, double delta, double diameter) {
  return kKarman * u_delta / std::log(delta / roughness_length(diameter));
}

/// Shao & Lu (2000) threshold friction velocity, paper Eq. 5:
/// u*t = A sqrt(((rho_p - rho)/rho) g d + beta / (rho d)).
inline double threshold_friction_velocity(double diameter, double rho_p, double rho, double g,
                                          double A, double beta) {
  return A * std::sqrt((rho_p - rho) / rho * g * diameter + beta / (rho * diameter));
}

/// The outer speed at which a grain starts to move: u*t ln(delta/k_r) / k (SPEC 2).
inline double outer_speed_needed(double u_star_t, double delta, double diameter) {
  return u_star_t * std::log(delta / roughness_length(diameter)) / kKarman;
}

/// The log-law speed at height z inside the boundary layer, scaled from the outer speed:
/// u(z) = u(delta) ln(z/k_r) / ln(delta/k_r) (paper Eq. 3 with u* from u(delta)); zero at and
/// below the roughness height, where the profile has no meaning.
inline double log_law_fraction(double z, double delta, double diameter) {
  const double kr = roughness_length(diameter);
  if (z <= kr) return 0.0;
  return std::log(z / kr) / std::log(delta / kr);
}

/// Teunissen's horizontal turbulence intensity T_x = T_y = 1 / ln(z / z0), z0 = k_r
/// (SPEC 2, paper Eq. 17); T_z = T_x / 2. Zero where z <= z0 (no log layer there).
inline double turbulence_intensity(double z, double diameter) {
  const double z0 = roughness_length(diameter);
  return z > z0 ? 1.0 / std::log(z / z0) : 0.0;
}

/// Particle response time tau_p, s (paper Eq. 11). Stokes: rho_p d^2 / (18 mu) (SPEC 3, the
/// corrected Eq. 12). Schiller & Naumann (1933), Eq. 7 with Re_p of Eq. 8, gives the Stokes
/// time divided by 1 + 0.15 Re_p^0.687.
inline double response_time(double diameter, double rho_p, double mu, double rho,
                            double relative_speed, DragLaw law) {
  const double stokes = rho_p * diameter * diameter / (18.0 * mu);
  if (law == DragLaw::stokes) return stokes;
  const double re = rho * relative_speed * diameter / mu;
  return stokes / (1.0 + 0.15 * std::pow(re, 0.687));
}

/// The exact velocity after dt for a flow velocity U held over the step (SPEC 3, paper
/// Eq. 15): V + (V0 - U) e^(-dt/tau); the vertical component adds -g tau (1 - e^(-dt/tau)).
/// `decay` = e^(-dt/tau).
inline double relaxed_velocity(double v0, double u, double decay) { return u + (v0 - u) * decay; }

}  // namespace dustwake::dust
