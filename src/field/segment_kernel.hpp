// Velocity induced by one straight vortex segment with a Vatistas n = 2 core.
//
// Classical Biot-Savart of a straight segment A->B of circulation Gamma (Katz & Plotkin,
// Low-Speed Aerodynamics, eq. 10.115, in the form with |r1| + |r2| that is well conditioned
// away from the segment), multiplied by the Vatistas n = 2 core factor
//   F(d) = d^2 / sqrt(d^4 + r_c^4)                         (Vatistas et al. 1991, n = 2)
// where d is the distance from the point to the segment itself (the closest point on A-B,
// not on its infinite line). For a long straight filament this is exactly the Vatistas
// profile v = Gamma d / (2 pi sqrt(d^4 + r_c^4)). Regularising by the distance to the
// segment, rather than to its line, keeps the neighbours of a marker on a curved filament
// at full strength: the line-distance kernel suppresses them and a thin ring then moves at
// only ~0.58 of Kelvin's speed at any resolution (SPEC 1). In the fine-segment limit this
// kernel is the point kernel q(r) = r^2/sqrt(r^4 + r_c^4) times Biot-Savart, whose ring
// speed is Gamma/(4 pi R) (ln(8R/r_c) - ln(2)/2) (see tests/test_biot_savart.cpp).
#pragma once

#include <cmath>

namespace dustwake::field {

constexpr double kPi = 3.14159265358979323846;

/// add_segment_velocity (below) with the segment vector L = B - A given as (lx, ly, lz): the
/// vectorised direct sum (direct_kernel.cpp) computes it once per segment, not once per
/// segment and point. Given L = B - A, the arithmetic is add_segment_velocity's, operation
/// for operation.
inline void add_segment_velocity_l(double px, double py, double pz, double ax, double ay,
                                   double az, double bx, double by, double bz, double lx,
                                   double ly, double lz, double gamma_over_4pi, double rc4,
                                   double inv_l2, double& u, double& v, double& w) {
  const double r1x = px - ax, r1y = py - ay, r1z = pz - az;  // from A to P
  const double r2x = px - bx, r2y = py - by, r2z = pz - bz;  // from B to P
  const double cx = r1y * r2z - r1z * r2y;                   // r1 x r2
  const double cy = r1z * r2x - r1x * r2z;
  const double cz = r1x * r2y - r1y * r2x;
  const double cross2 = cx * cx + cy * cy + cz * cz;
  const double r1sq = r1x * r1x + r1y * r1y + r1z * r1z;
  const double r2sq = r2x * r2x + r2y * r2y + r2z * r2z;
  const double r1 = std::sqrt(r1sq), r2 = std::sqrt(r2sq);
  const double r1r2 = r1 * r2;
  const double dot = r1x * r2x + r1y * r2y + r1z * r2z;
  // The foot of the perpendicular lies inside the segment when 0 < r1.L < |L|^2.
  const double along = r1x * lx + r1y * ly + r1z * lz;
  const bool foot_inside = along > 0.0 && along * inv_l2 < 1.0;
  // Squared distance d^2 to the segment itself and the ratio d^2 / (|r1||r2| + r1.r2) that
  // the Vatistas factor multiplies the Biot-Savart denominator with. Inside the foot,
  // d^2 = |r1 x r2|^2 / L^2 and |r1||r2| + r1.r2 = |r1 x r2|^2 / (|r1||r2| - r1.r2), so the
  // ratio is (|r1||r2| - r1.r2) / L^2 exactly: no 0/0 on the segment. Outside, r1.r2 > 0
  // and the direct form has no cancellation. (A select, not std::fmin: a call to fmin keeps
  // the loops over segments from vectorising; for numbers the two are the same.)
  const double d2 = foot_inside ? cross2 * inv_l2 : (r1sq < r2sq ? r1sq : r2sq);
  const double ratio_num = foot_inside ? (r1r2 - dot) * inv_l2 : d2;
  const double ratio_den = foot_inside ? 1.0 : r1r2 + dot;
  const double root = std::sqrt(d2 * d2 + rc4);
  const double k = gamma_over_4pi * (r1 + r2) * ratio_num / (r1r2 * ratio_den * root + 1e-300);
  u += k * cx;
  v += k * cy;
  w += k * cz;
}

/// Adds to (u, v, w) the velocity at P = (px, py, pz) induced by the segment A -> B.
/// gamma_over_4pi = Gamma / (4 pi) in m^2/s; rc4 = r_c^4 in m^4 (r_c > 0 core radius);
/// inv_l2 = 1 / |B - A|^2 (0 for a degenerate segment).
/// Finite everywhere: zero on the segment and its line, smooth through the core.
inline void add_segment_velocity(double px, double py, double pz, double ax, double ay,
                                 double az, double bx, double by, double bz,
                                 double gamma_over_4pi, double rc4, double inv_l2, double& u,
                                 double& v, double& w) {
  add_segment_velocity_l(px, py, pz, ax, ay, az, bx, by, bz, bx - ax, by - ay, bz - az,
                         gamma_over_4pi, rc4, inv_l2, u, v, w);
}

}  // namespace dustwake::field
