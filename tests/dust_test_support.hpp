// Shared pieces of the dust tests (test_dust_physics.cpp, test_dust_cloud.cpp): the reference
// formulas of SPEC sections 2-3 written out independently of src/dust/, and small helpers to
// build a cloud from TOML text and to feed it an analytic air velocity.
#pragma once

#include <cmath>
#include <cstddef>
#include <memory>
#include <sstream>
#include <string>

#include "dustwake/case.hpp"
#include "dustwake/dust_cloud.hpp"

namespace dust_test {

// SPEC 0 defaults, written here rather than read from the code.
constexpr double kRho = 1.225;     // air density, kg/m^3
constexpr double kMu = 1.81e-5;    // air dynamic viscosity, Pa s
constexpr double kG = 9.81;        // gravity, m/s^2
constexpr double kRhoP = 2650.0;   // grain density, kg/m^3
constexpr double kDelta = 0.25;    // boundary-layer edge without a rotor (SPEC 2), m
constexpr double kPi = 3.14159265358979323846;

/// Stokes response time, SPEC 3 (the corrected paper Eq. 12): rho_p d^2 / (18 mu).
inline double tau_stokes(double d, double rho_p = kRhoP, double mu = kMu) {
  return rho_p * d * d / (18.0 * mu);
}

/// Response time of paper Eq. 11, m / (1/2 rho C_D A |V - U|), with the Schiller-Naumann drag
/// of Eq. 7 and the Reynolds number of Eq. 8, written from the mass and frontal area rather than
/// from the simplified Stokes-time form.
inline double tau_schiller_naumann(double d, double relative_speed, double rho_p = kRhoP,
                                   double mu = kMu, double rho = kRho) {
  const double nu = mu / rho;
  const double re = relative_speed * d / nu;                      // Eq. 8
  const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));  // Eq. 7
  const double mass = rho_p * kPi * d * d * d / 6.0;
  const double area = kPi * d * d / 4.0;
  return mass / (0.5 * rho * cd * area * relative_speed);          // Eq. 11
}

/// Shao-Lu threshold friction velocity, paper Eq. 5 (A = 0.1109, beta = 3e-4 kg/s^2).
inline double shao_lu(double d, double rho_p = kRhoP, double rho = kRho, double g = kG,
                      double A = 0.1109, double beta = 3e-4) {
  return A * std::sqrt((rho_p - rho) / rho * g * d + beta / (rho * d));
}

/// Outer speed u(delta) at which u* = u*t (SPEC 2): u*t ln(delta / k_r) / k, k_r = d/30.
inline double speed_needed(double d, double delta = kDelta) {
  return shao_lu(d) * std::log(delta / (d / 30.0)) / 0.41;
}

/// Mass of one grain, kg.
inline double grain_mass(double d, double rho_p = kRhoP) { return rho_p * kPi * d * d * d / 6.0; }

/// An air velocity the same everywhere.
inline dustwake::AirVelocity uniform_air(double ux, double uy, double uz) {
  return [ux, uy, uz](const double*, std::size_t n, double* v) {
    for (std::size_t i = 0; i < n; ++i) {
      v[3 * i] = ux;
      v[3 * i + 1] = uy;
      v[3 * i + 2] = uz;
    }
  };
}

/// 20 m/s upwind of x = 0 (lifts 100 um grains: 6.5 m/s needed), 3 m/s downwind (does not:
/// the downwind bed keeps its resting clusters), blowing down 1 m/s so that what was lifted
/// comes back.
inline void split_wind(const double* p, std::size_t n, double* v) {
  for (std::size_t i = 0; i < n; ++i) {
    v[3 * i] = p[3 * i] < 0.0 ? 20.0 : 3.0;
    v[3 * i + 1] = 0.0;
    v[3 * i + 2] = -1.0;
  }
}

/// One [[dust.cluster]] table.
inline std::string cluster_toml(double x, double y, double z, double vx, double vy, double vz,
                                double diameter_um, double weight = 1.0) {
  std::ostringstream s;
  s.precision(17);
  s << "[[dust.cluster]]\nposition_m = [" << x << ", " << y << ", " << z << "]\n"
    << "velocity_mps = [" << vx << ", " << vy << ", " << vz << "]\n"
    << "diameter_um = " << diameter_um << "\nweight = " << weight << "\n";
  return s.str();
}

inline std::unique_ptr<dustwake::DustCloud> make_cloud(const std::string& toml) {
  const dustwake::Case c = dustwake::parse_case(toml, {}, "dust_test.toml");
  return std::make_unique<dustwake::DustCloud>(c);
}

}  // namespace dust_test
