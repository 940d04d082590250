// Biot-Savart of straight segments against closed forms, and the method of images.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "dustwake/velocity_field.hpp"
#include "field/segment_kernel.hpp"
#include "field/vortex_segments.hpp"

using dustwake::field::add_segment_velocity;
using dustwake::field::kPi;
using dustwake::field::Vec3;

namespace {
Vec3 segment_velocity(const Vec3& p, const Vec3& a, const Vec3& b, double gamma, double rc) {
  double u = 0, v = 0, w = 0;
  add_segment_velocity(p.x(), p.y(), p.z(), a.x(), a.y(), a.z(), b.x(), b.y(), b.z(),
                       gamma / (4 * kPi), std::pow(rc, 4), 1.0 / (b - a).squaredNorm(), u, v,
                       w);
  return {u, v, w};
}
}  // namespace

TEST_CASE("segment: closed form Gamma/(4 pi h) (cos t1 - cos t2) far outside the core") {
  const Vec3 a(0.3, -0.2, 0.1), b(1.7, 0.9, -0.4);
  const double gamma = 2.5;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 50; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const Vec3 l = b - a, r1 = p - a, r2 = p - b;
    const Vec3 e = l.normalized();
    const double h = r1.cross(e).norm();
    if (h < 0.05) continue;
    const double cos1 = e.dot(r1) / r1.norm(), cos2 = e.dot(r2) / r2.norm();
    const Vec3 dir = e.cross(r1).normalized();
    const Vec3 expected = gamma / (4 * kPi * h) * (cos1 - cos2) * dir;
    const Vec3 got = segment_velocity(p, a, b, gamma, 1e-6);
    CHECK((got - expected).norm() <= 1e-10 * expected.norm() + 1e-14);
  }
}

TEST_CASE("segment: the long-segment limit is Gamma/(2 pi r), right-handed") {
  const double gamma = 3.0, r = 0.7;
  const Vec3 got = segment_velocity(Vec3(0, r, 0), Vec3(-1e5, 0, 0), Vec3(1e5, 0, 0), gamma, 1e-4);
  CHECK(got.z() == doctest::Approx(gamma / (2 * kPi * r)).epsilon(1e-9));
  CHECK(std::abs(got.x()) < 1e-12);
  CHECK(std::abs(got.y()) < 1e-12);
}

TEST_CASE("segment: Vatistas n = 2 profile in the core, finite and smooth at r -> 0") {
  const double gamma = 1.0, rc = 0.1;
  const Vec3 a(-1e3, 0, 0), b(1e3, 0, 0);
  double previous = -1.0;
  for (int i = 0; i <= 60; ++i) {
    const double h = 0.005 * i;
    const double v = segment_velocity(Vec3(0, h, 0), a, b, gamma, rc).z();
    const double vatistas = gamma * h / (2 * kPi * std::sqrt(h * h * h * h + rc * rc * rc * rc));
    CHECK(std::isfinite(v));
    CHECK(v == doctest::Approx(vatistas).epsilon(1e-7));  // a 2 km segment: ends at 1e-8
    if (h < rc) CHECK(v > previous);  // rises monotonically through the core
    previous = v;
  }
  // At the axis: zero, and the slope there is Gamma/(2 pi rc^2) (solid-body rotation).
  CHECK(segment_velocity(Vec3(0, 0, 0), a, b, gamma, rc).norm() == 0.0);
  const double eps = 1e-6;
  const double slope = segment_velocity(Vec3(0, eps, 0), a, b, gamma, rc).z() / eps;
  CHECK(slope == doctest::Approx(gamma / (2 * kPi * rc * rc)).epsilon(1e-6));
  // On the segment's end point and on its line outside: zero, never NaN.
  CHECK(segment_velocity(b, a, b, gamma, rc).norm() == 0.0);
  CHECK(segment_velocity(Vec3(2e3, 0, 0), a, b, gamma, rc).norm() == 0.0);
}

TEST_CASE("images: no flow through the ground for a random wake of oblique segments") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-5.0, 5.0), z(0.05, 4.0), g(-10.0, 10.0);
  dustwake::field::VortexSegments segs;
  for (int i = 0; i < 300; ++i) {
    const Vec3 a(xy(rng), xy(rng), z(rng));
    const Vec3 b = a + Vec3(xy(rng), xy(rng), xy(rng)) * 0.3;  // oblique, any direction
    segs.add_with_image(a, Vec3(b.x(), b.y(), std::abs(b.z()) + 0.01), g(rng), 0.05, true);
  }
  std::vector<double> pts, vel(3 * 200);
  for (int i = 0; i < 200; ++i) pts.insert(pts.end(), {xy(rng), xy(rng), 0.0});
  dustwake::make_direct_sum_field(segs)->induced_velocity(pts.data(), 200, vel.data());
  double horizontal = 0.0, normal = 0.0;
  for (int i = 0; i < 200; ++i) {
    horizontal = std::max(horizontal, std::hypot(vel[3 * i], vel[3 * i + 1]));
    normal = std::max(normal, std::abs(vel[3 * i + 2]));
  }
  MESSAGE("max |w| on z = 0: " << normal << " m/s against max horizontal " << horizontal);
  CHECK(horizontal > 0.1);
  CHECK(normal < 1e-13 * horizontal);

  // The wrong image (reflected geometry, same circulation: what a code gets if it reflects
  // only the z component of an element's direction) leaves a flow through the ground.
  dustwake::field::VortexSegments wrong;
  for (std::size_t i = 0; i < segs.size(); i += 2) {
    const Vec3 a(segs.ax[i], segs.ay[i], segs.az[i]), b(segs.bx[i], segs.by[i], segs.bz[i]);
    const double gamma = segs.gamma_over_4pi[i] * 4 * kPi;
    wrong.add(a, b, gamma, 0.05);
    wrong.add(Vec3(a.x(), a.y(), -a.z()), Vec3(b.x(), b.y(), -b.z()), gamma, 0.05);
  }
  dustwake::make_direct_sum_field(wrong)->induced_velocity(pts.data(), 200, vel.data());
  double wrong_normal = 0.0;
  for (int i = 0; i < 200; ++i) wrong_normal = std::max(wrong_normal, std::abs(vel[3 * i + 2]));
  CHECK(wrong_normal > 1e-3 * horizontal);
}
