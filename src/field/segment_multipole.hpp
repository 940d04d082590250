// Far field of a cluster of straight vortex segments: Cartesian multipoles of the vector
// potential up to quadrupole order, and the velocity as their analytic curl.
//
// Source of the expansion. Biot-Savart is u = curl A with the vector potential
//   A(x) = sum_i (Gamma_i / 4 pi) integral_{segment i} dl / |x - y|
// (e.g. Saffman, Vortex Dynamics, 1992, ch. 2; curl_x (dl / |x - y|) = dl x (x - y) / |x - y|^3).
// About a centre c, with r = x - c and y = c + s, the Taylor series of 1/|r - s| in s
// (Barnes & Hut 1986 for the treecode, Salmon & Warren 1994 for the Cartesian moments and
// their error bound, Lindsay & Krasny 2001 for treecodes of vortex sheets) is
//   1/|r - s| = phi - s_j d_j phi + 1/2 s_j s_k d_j d_k phi - ...,  phi = 1/|r|.
// A straight segment with midpoint m, vector l and end points m -/+ l/2 is y = m + tau l,
// tau in [-1/2, 1/2], dl = l dtau. With d = m - c, s = d + tau l, and its moments are
//   integral dtau = 1,   integral s dtau = d,   integral s s^T dtau = d d^T + l l^T / 12
// (the cross terms are odd in tau and vanish; integral tau^2 dtau = 1/12). So, with
// g = Gamma / 4 pi,
//   M0_a    = sum g l_a                                      (monopole)
//   M1_aj   = sum g l_a d_j                                  (first moment)
//   M2_ajk  = sum g l_a (d_j d_k + l_j l_k / 12)             (second moment)
// and A_a(r) = M0_a phi - M1_aj d_j phi + 1/2 M2_ajk d_j d_k phi. The l l^T / 12 term is the
// segment's own length: without it a cluster of long segments would be a cluster of points.
//
// The curl, u_i = eps_ibc d_b A_c, with
//   d_b phi = -r_b / r^3,   d_b d_j phi = (3 r_b r_j - r^2 delta_bj) / r^5,
//   d_b d_j d_k phi = -15 r_b r_j r_k / r^7 + 3 (delta_bj r_k + delta_bk r_j + delta_jk r_b) / r^5
// is, term by term,
//   monopole:   (M0 x r) / r^3
//   first:      -3 r x (M1 r) / r^5 + w / r^3,                   w_i = eps_ibc M1_cb
//   second:     -15/2 r x q / r^7 + (3 e + 3/2 r x t) / r^5,
//               q_c = M2_cjk r_j r_k,  e_i = eps_ibc M2_cbk r_k,  t_c = M2_cjj.
// (The trace part of M2 in j, k induces nothing, since laplacian phi = 0: with
// M2_cjk = t_c delta_jk / 3 the second-order terms cancel exactly.) The truncation error is
// of third order, O(g L (R / r)^3 / r^2) for a cluster of radius R that bounds every segment
// end point: the series of 1/|r - s| converges for |s| < |r| and every point of a segment
// lies in the convex hull of the end points.
//
// The expansion is of the singular (uncored) kernel: it may only be used where the Vatistas
// core factor (segment_kernel.hpp) is 1 to the accuracy wanted, i.e. many core radii away.
#pragma once

#include <cmath>

namespace dustwake::field {

/// Multipole moments of a cluster about its centre (cx, cy, cz), m. Moments carry
/// g = Gamma / 4 pi: M0 in m^3/s, M1 in m^4/s, M2 in m^5/s.
struct SegmentMultipole {
  double cx = 0, cy = 0, cz = 0;
  double m0[3] = {};   ///< M0_a
  double m1[9] = {};   ///< M1_aj at [3 a + j]
  double m2[18] = {};  ///< M2_ajk at [6 a + s], s = xx, xy, xz, yy, yz, zz (symmetric in j, k)
  double w[3] = {};    ///< w_i = eps_ibc M1_cb, set by finish()
  double t[3] = {};    ///< t_c = M2_cjj, set by finish()

  /// Adds the segment A -> B of g = Gamma / 4 pi (m^2/s).
  void add_segment(double ax, double ay, double az, double bx, double by, double bz,
                   double g) {
    const double l[3] = {bx - ax, by - ay, bz - az};
    const double d[3] = {0.5 * (ax + bx) - cx, 0.5 * (ay + by) - cy, 0.5 * (az + bz) - cz};
    // Symmetric second moment of s over the segment: d d^T + l l^T / 12.
    const double s[6] = {d[0] * d[0] + l[0] * l[0] / 12, d[0] * d[1] + l[0] * l[1] / 12,
                         d[0] * d[2] + l[0] * l[2] / 12, d[1] * d[1] + l[1] * l[1] / 12,
                         d[1] * d[2] + l[1] * l[2] / 12, d[2] * d[2] + l[2] * l[2] / 12};
    for (int a = 0; a < 3; ++a) {
      const double gl = g * l[a];
      m0[a] += gl;
      for (int j = 0; j < 3; ++j) m1[3 * a + j] += gl * d[j];
      for (int k = 0; k < 6; ++k) m2[6 * a + k] += gl * s[k];
    }
  }

  /// Adds a sub-cluster's moments, taken about its own centre, shifted to this centre. With
  /// h = c' - c, d = d' + h, so (exactly: the moments are polynomials in d)
  ///   M0 += M0',  M1_aj += M1'_aj + M0'_a h_j,
  ///   M2_ajk += M2'_ajk + M1'_aj h_k + M1'_ak h_j + M0'_a h_j h_k
  /// (the moment translation of Greengard & Rokhlin 1987 in Cartesian form, Salmon & Warren
  /// 1994). A parent's moments then cost O(children), not O(segments).
  void add_shifted(const SegmentMultipole& sub) {
    const double h[3] = {sub.cx - cx, sub.cy - cy, sub.cz - cz};
    constexpr int kJ[6] = {0, 0, 0, 1, 1, 2}, kK[6] = {0, 1, 2, 1, 2, 2};  // s -> (j, k)
    for (int a = 0; a < 3; ++a) {
      const double* s1 = sub.m1 + 3 * a;
      m0[a] += sub.m0[a];
      for (int j = 0; j < 3; ++j) m1[3 * a + j] += s1[j] + sub.m0[a] * h[j];
      for (int s = 0; s < 6; ++s) {
        const int j = kJ[s], k = kK[s];
        m2[6 * a + s] +=
            sub.m2[6 * a + s] + s1[j] * h[k] + s1[k] * h[j] + sub.m0[a] * h[j] * h[k];
      }
    }
  }

  /// Derived quantities; call once after the last add_segment() or add_shifted().
  void finish() {
    w[0] = m1[3 * 2 + 1] - m1[3 * 1 + 2];  // M1_zy - M1_yz
    w[1] = m1[3 * 0 + 2] - m1[3 * 2 + 0];  // M1_xz - M1_zx
    w[2] = m1[3 * 1 + 0] - m1[3 * 0 + 1];  // M1_yx - M1_xy
    for (int c = 0; c < 3; ++c) t[c] = m2[6 * c + 0] + m2[6 * c + 3] + m2[6 * c + 5];
  }
};

/// Adds to (u, v, w) the far-field velocity of `mp` at P (the curl of the expansion in this
/// file's header). P must be outside the cluster's sphere; the error is of third order.
inline void add_multipole_velocity(const SegmentMultipole& mp, double px, double py, double pz,
                                   double& u, double& v, double& w) {
  const double rx = px - mp.cx, ry = py - mp.cy, rz = pz - mp.cz;
  const double r2 = rx * rx + ry * ry + rz * rz;
  const double inv_r = 1.0 / std::sqrt(r2);
  const double inv_r2 = inv_r * inv_r;
  const double inv_r3 = inv_r * inv_r2, inv_r5 = inv_r3 * inv_r2, inv_r7 = inv_r5 * inv_r2;
  const double* m1 = mp.m1;
  const double* m2 = mp.m2;
  // a = M1 r
  const double a0 = m1[0] * rx + m1[1] * ry + m1[2] * rz;
  const double a1 = m1[3] * rx + m1[4] * ry + m1[5] * rz;
  const double a2 = m1[6] * rx + m1[7] * ry + m1[8] * rz;
  // q_c = M2_cjk r_j r_k (the symmetric off-diagonal entries count twice)
  const double xx = rx * rx, yy = ry * ry, zz = rz * rz;
  const double xy2 = 2 * rx * ry, xz2 = 2 * rx * rz, yz2 = 2 * ry * rz;
  const double q0 =
      m2[0] * xx + m2[1] * xy2 + m2[2] * xz2 + m2[3] * yy + m2[4] * yz2 + m2[5] * zz;
  const double q1 =
      m2[6] * xx + m2[7] * xy2 + m2[8] * xz2 + m2[9] * yy + m2[10] * yz2 + m2[11] * zz;
  const double q2 =
      m2[12] * xx + m2[13] * xy2 + m2[14] * xz2 + m2[15] * yy + m2[16] * yz2 + m2[17] * zz;
  // p_cb = M2_cbk r_k, only the entries with c != b that e needs; row c of M2 is m2[6 c ..].
  const double p_xy = m2[1] * rx + m2[3] * ry + m2[4] * rz;     // c = x, b = y
  const double p_xz = m2[2] * rx + m2[4] * ry + m2[5] * rz;     // c = x, b = z
  const double p_yx = m2[6] * rx + m2[7] * ry + m2[8] * rz;     // c = y, b = x
  const double p_yz = m2[8] * rx + m2[10] * ry + m2[11] * rz;   // c = y, b = z
  const double p_zx = m2[12] * rx + m2[13] * ry + m2[14] * rz;  // c = z, b = x
  const double p_zy = m2[13] * rx + m2[15] * ry + m2[16] * rz;  // c = z, b = y
  const double e0 = p_zy - p_yz, e1 = p_xz - p_zx, e2 = p_yx - p_xy;
  // u = r x f + w / r^3 + 3 e / r^5 with f = -M0 / r^3 + (3/2 t - 3 a) / r^5 - 15/2 q / r^7,
  // the three cross products of the header folded into one.
  const double f0 = -mp.m0[0] * inv_r3 + (1.5 * mp.t[0] - 3 * a0) * inv_r5 - 7.5 * q0 * inv_r7;
  const double f1 = -mp.m0[1] * inv_r3 + (1.5 * mp.t[1] - 3 * a1) * inv_r5 - 7.5 * q1 * inv_r7;
  const double f2 = -mp.m0[2] * inv_r3 + (1.5 * mp.t[2] - 3 * a2) * inv_r5 - 7.5 * q2 * inv_r7;
  u += ry * f2 - rz * f1 + mp.w[0] * inv_r3 + 3 * e0 * inv_r5;
  v += rz * f0 - rx * f2 + mp.w[1] * inv_r3 + 3 * e1 * inv_r5;
  w += rx * f1 - ry * f0 + mp.w[2] * inv_r3 + 3 * e2 * inv_r5;
}

}  // namespace dustwake::field
