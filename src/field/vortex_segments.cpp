#include "field/vortex_segments.hpp"

#include "field/segment_kernel.hpp"

namespace dustwake::field {

void VortexSegments::clear() {
  for (auto* v : {&ax, &ay, &az, &bx, &by, &bz, &gamma_over_4pi, &rc4, &inv_l2}) v->clear();
}

void VortexSegments::reserve(std::size_t n) {
  for (auto* v : {&ax, &ay, &az, &bx, &by, &bz, &gamma_over_4pi, &rc4, &inv_l2}) v->reserve(n);
}

void VortexSegments::add(const Vec3& a, const Vec3& b, double gamma, double rc) {
  ax.push_back(a.x());
  ay.push_back(a.y());
  az.push_back(a.z());
  bx.push_back(b.x());
  by.push_back(b.y());
  bz.push_back(b.z());
  gamma_over_4pi.push_back(gamma / (4.0 * kPi));
  const double rc2 = rc * rc;
  rc4.push_back(rc2 * rc2);
  const double l2 = (b - a).squaredNorm();
  inv_l2.push_back(l2 > 0.0 ? 1.0 / l2 : 0.0);
}

void VortexSegments::add_with_image(const Vec3& a, const Vec3& b, double gamma, double rc,
                                    bool image) {
  add(a, b, gamma, rc);
  // Mirror in z = 0: (x, y, z) -> (x, y, -z) for both ends, circulation reversed. The
  // vorticity direction (B - A) then maps to (-dx, -dy, +dz), the reflection of an axial
  // vector, so the normal velocities of segment and image cancel on the plane.
  if (image) add(Vec3(a.x(), a.y(), -a.z()), Vec3(b.x(), b.y(), -b.z()), -gamma, rc);
}

}  // namespace dustwake::field
