// The formulas of one impact on the bed (SPEC 5; the paper's section 5): crater volume
// (Lu & Shao 1999), ejected grains, rebound (Syal & Leishman) and the moments of the ejecta's
// velocities. Plain functions of numbers, SI units, each testable against its closed form.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <boost/math/special_functions/erf.hpp>

#include "dust/grain_physics.hpp"

namespace dustwake::dust {

using Vec3 = std::array<double, 3>;

/// Impact angle alpha_0 between the velocity V_0 and the ground plane, rad, in [0, pi/2].
inline double impact_angle(const Vec3& v0) {
  return std::atan2(std::abs(v0[2]), std::hypot(v0[0], v0[1]));
}

/// Crater volume theta, m^3, paper Eq. 18 (Lu & Shao 1999):
/// pi rho_p d^3 |V0|^2 / (12 P_s) (sin 2a - 4 sin^2 a + 7.5 pi |V0| sin^3 a / (beta_v d)),
/// beta_v = sqrt(2 P_s d / m_0), m_0 = rho_p pi d^3 / 6. A negative bracket (slow, steep
/// impacts) is no crater: 0 (SPEC 5).
inline double crater_volume(double speed, double alpha, double diameter, double rho_p,
                            double plastic_pressure) {
  const double d3 = diameter * diameter * diameter;
  const double m0 = rho_p * kPi * d3 / 6.0;
  const double beta_v = std::sqrt(2.0 * plastic_pressure * diameter / m0);
  const double s = std::sin(alpha);
  const double bracket =
      std::sin(2.0 * alpha) - 4.0 * s * s + 7.5 * kPi * speed * s * s * s / (beta_v * diameter);
  if (!(bracket > 0.0)) return 0.0;
  return kPi * rho_p * d3 * speed * speed / (12.0 * plastic_pressure) * bracket;
}

/// Grains ejected per impacting grain, paper Eq. 19: N_B = 6 theta / (pi d^3).
inline double ejected_grains(double crater_volume_m3, double diameter) {
  return 6.0 * crater_volume_m3 / (kPi * diameter * diameter * diameter);
}

/// Rebound velocity, paper Eq. 20 (Syal & Leishman): V_Rh = V_0h + eps_h f (1 + e) V_0z with
/// eps the horizontal unit vector of V_0, V_Rz = -e V_0z. V_0z < 0 at an impact, so friction
/// slows the horizontal motion; it may stop it but never reverse it (SPEC 5).
inline Vec3 rebound_velocity(const Vec3& v0, double friction, double restitution) {
  const double vh = std::hypot(v0[0], v0[1]);
  const double vh_after = std::max(0.0, vh + friction * (1.0 + restitution) * v0[2]);
  const double scale = vh > 0.0 ? vh_after / vh : 0.0;
  return {v0[0] * scale, v0[1] * scale, -restitution * v0[2]};
}

/// The N_B + 1 grains (rebound included) share the momentum m V_R and energy E_R = m |V_R|^2/2
/// (paper Eqs. 25-27): mean V_R / (N_B + 1) (Eq. 26) and diagonal variances (Eq. 30 with E_R
/// substituted) sigma_ii^2 = V_Ri^2 N_B / (N_B + 1)^2.
struct EjectaMoments {
  Vec3 mean{};
  Vec3 variance{};
};
inline EjectaMoments ejecta_moments(const Vec3& v_rebound, double grains_ejected) {
  EjectaMoments m;
  const double n1 = grains_ejected + 1.0;
  for (int i = 0; i < 3; ++i) {
    m.mean[std::size_t(i)] = v_rebound[std::size_t(i)] / n1;
    m.variance[std::size_t(i)] =
        v_rebound[std::size_t(i)] * v_rebound[std::size_t(i)] * grains_ejected / (n1 * n1);
  }
  return m;
}

/// The four sigma points of a distribution with mean mu and diagonal variance s^2: mu + s o t_k
/// with t_k the sign patterns (+,+,+), (+,-,-), (-,+,-), (-,-,+), vertices of a regular
/// tetrahedron. With equal weights their mean is mu and their covariance exactly diag(s^2)
/// (sum_k t_k = 0, sum_k t_k t_k^T = 4 I) - the fewest points that do it in three dimensions
/// (Julier & Uhlmann's simplex sigma points).
inline std::array<Vec3, 4> tetrahedral_sigma_points(const Vec3& mean, const Vec3& variance) {
  static constexpr double sign[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  std::array<Vec3, 4> p{};
  for (std::size_t k = 0; k < 4; ++k)
    for (std::size_t i = 0; i < 3; ++i) p[k][i] = mean[i] + sign[k][i] * std::sqrt(variance[i]);
  return p;
}

/// The part of a normal N(mu, sd^2) above a: its share P(X > a) and the mean and variance of
/// X given X > a (Johnson, Kotz & Balakrishnan 1994, ch. 13): with alpha = (a - mu)/sd and
/// lambda = phi(alpha) / (1 - Phi(alpha)), mean mu + sd lambda, variance
/// sd^2 (1 + alpha lambda - lambda^2).
struct TruncatedNormal {
  double share = 0.0, mean = 0.0, variance = 0.0;
};
inline TruncatedNormal truncated_above(double mu, double sd, double a) {
  TruncatedNormal t;
  const double alpha = (a - mu) / sd;
  t.share = 0.5 * std::erfc(alpha / std::sqrt(2.0));
  if (!(t.share > 0.0)) return t;
  const double phi = std::exp(-0.5 * alpha * alpha) / std::sqrt(2.0 * kPi);
  const double lambda = phi / t.share;
  t.mean = mu + sd * lambda;
  t.variance = std::max(0.0, sd * sd * (1.0 + alpha * lambda - lambda * lambda));
  return t;
}

/// A standard normal variate conditioned on X > alpha from a uniform u in [0, 1), by inverting
/// the upper tail: X = sqrt(2) erfc^-1(2 (1 - u) Q(alpha)), Q(alpha) = P(X > alpha).
inline double normal_quantile_above(double alpha, double u) {
  const double q = 0.5 * std::erfc(alpha / std::sqrt(2.0));
  const double z = std::clamp(2.0 * (1.0 - u) * q, 1e-300, 2.0 - 1e-16);
  return std::sqrt(2.0) * boost::math::erfc_inv(z);
}

/// Unbiased stochastic rounding: floor(x) + 1 with probability frac(x), for x >= 0 and a
/// uniform draw u in [0, 1): the expectation is x exactly.
inline long stochastic_round(double x, double u) {
  const double f = std::floor(x);
  return long(f) + (u < x - f ? 1 : 0);
}

/// Box-Muller (Box & Muller 1958): a standard normal from two uniforms, u1 in (0, 1].
inline double box_muller(double u1, double u2) {
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

}  // namespace dustwake::dust
