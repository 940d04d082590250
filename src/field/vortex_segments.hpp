// VortexSegments: the straight vortex segments that induce the flow, structure of arrays.
//
// Each segment runs from A to B with circulation Gamma (right-handed about A->B) and core
// radius r_c. Every source of vorticity (wake filaments, bound vortices, shed segments) is
// flattened into one of these per evaluation. add_with_image() also appends the mirror image
// in the ground plane z = 0 (method of images, SPEC 1): reflected end points and opposite
// circulation, which makes the velocity normal to z = 0 vanish for any segment orientation.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace dustwake::field {

using Vec3 = Eigen::Vector3d;

struct VortexSegments {
  std::vector<double> ax, ay, az, bx, by, bz;
  std::vector<double> gamma_over_4pi;  ///< Gamma / (4 pi), m^2/s
  std::vector<double> rc4;             ///< core radius^4, m^4
  std::vector<double> inv_l2;          ///< 1 / length^2, 1/m^2 (0 if degenerate)

  std::size_t size() const { return ax.size(); }
  void clear();
  void reserve(std::size_t n);
  /// Appends A->B with circulation gamma (m^2/s) and core radius rc (m, > 0).
  void add(const Vec3& a, const Vec3& b, double gamma, double rc);
  /// Appends A->B and, when `image` is true, its mirror image in z = 0.
  void add_with_image(const Vec3& a, const Vec3& b, double gamma, double rc, bool image);
};

}  // namespace dustwake::field
