// The vectorised direct sum (src/field/direct_kernel.cpp) against the plain scalar loop that
// stays the reference (issue 6): the same kernel, summed in another order, so equal to
// 1e-12 relative at every point; finite and zero where the kernel is, whatever the padding;
// independent of the thread count.
#include <doctest/doctest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bo105_wake.hpp"
#include "field/direct_kernel.hpp"
#include "field/segment_kernel.hpp"
#include "helical_wake.hpp"

using dustwake::field::VortexSegments;
using dustwake::field::Vec3;

namespace {

std::vector<double> scalar(const VortexSegments& s, const std::vector<double>& p) {
  std::vector<double> v(p.size());
  dustwake::field::make_reference_direct_field(s)->induced_velocity(p.data(), p.size() / 3,
                                                                    v.data());
  return v;
}

std::vector<double> vectorised(const VortexSegments& s, const std::vector<double>& p) {
  std::vector<double> v(p.size());
  dustwake::field::make_vectorised_direct_field(s)->induced_velocity(p.data(), p.size() / 3,
                                                                     v.data());
  return v;
}

// max over points of |v - ref| / max(|ref|, floor) (floor = 0: relative at every point).
double worst_relative(const std::vector<double>& v, const std::vector<double>& ref,
                      double floor = 0.0) {
  double worst = 0.0;
  for (std::size_t i = 0; i < ref.size(); i += 3) {
    const double d = std::hypot(v[i] - ref[i], v[i + 1] - ref[i + 1], v[i + 2] - ref[i + 2]);
    const double r = std::max(std::hypot(ref[i], ref[i + 1], ref[i + 2]), floor);
    worst = std::max(worst, r > 0.0 ? d / r : (d > 0.0 ? 1.0 : 0.0));
  }
  return worst;
}

double rms_speed(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x * x;
  return std::sqrt(sum / double(std::max<std::size_t>(v.size() / 3, 1)));
}

}  // namespace

TEST_CASE("direct kernel: vectorised equals the scalar reference, synthetic wake") {
  const auto wake = dustwake::testing::helical_wake(6000, 3);
  std::vector<double> pts = dustwake::testing::random_targets(2000, 4);
  pts.insert(pts.end(), wake.nodes.begin(), wake.nodes.end());  // on the filaments
  const double worst = worst_relative(vectorised(wake.segments, pts), scalar(wake.segments, pts));
  MESSAGE("synthetic wake, " << wake.segments.size() << " segments at " << pts.size() / 3
                             << " points: max relative difference " << worst);
  CHECK(worst <= 1e-12);
}

TEST_CASE("direct kernel: vectorised equals the scalar reference, Bo105 wake") {
  dustwake::Simulation sim(dustwake::testing::bo105_case({"wake.turns=4"}));
  for (int k = 0; k < 3; ++k) sim.step();  // a free wake, not only the prescribed seed
  const auto wake = dustwake::testing::bo105_wake(sim);
  REQUIRE(wake.segments.size() > 500);
  std::vector<double> pts = dustwake::testing::random_targets(1000, 9);
  pts.insert(pts.end(), wake.markers.begin(), wake.markers.end());
  const double worst = worst_relative(vectorised(wake.segments, pts), scalar(wake.segments, pts));
  MESSAGE("Bo105 wake, " << wake.segments.size() << " segments at " << pts.size() / 3
                         << " points: max relative difference " << worst);
  CHECK(worst <= 1e-12);
}

TEST_CASE("direct kernel: every count of segments against the padding, zero on the lines") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const std::size_t m : {0u, 1u, 7u, 8u, 9u, 17u}) {
    VortexSegments s;
    for (std::size_t j = 0; j < m; ++j) {
      const Vec3 a(u(rng), u(rng), u(rng) + 1.5);
      s.add_with_image(a, a + 0.4 * Vec3(u(rng), u(rng), u(rng)), 3.0 * u(rng), 0.05, j % 2);
    }
    std::vector<double> pts;  // around the segments and their images
    for (int i = 0; i < 50; ++i) pts.insert(pts.end(), {2 * u(rng), 2 * u(rng), 1.5 + 2 * u(rng)});
    for (std::size_t j = 0; j < m; ++j) {  // the end points and a point on a line beyond B
      pts.insert(pts.end(), {s.ax[j], s.ay[j], s.az[j], s.bx[j], s.by[j], s.bz[j]});
      pts.insert(pts.end(), {2 * s.bx[j] - s.ax[j], 2 * s.by[j] - s.ay[j], 2 * s.bz[j] - s.az[j]});
    }
    pts.insert(pts.end(), {0.0, 0.0, 0.0});  // the padding's A = B = 0
    const auto v = vectorised(s, pts);
    for (double x : v) CHECK(std::isfinite(x));
    // On a segment's line beyond it the exact velocity is zero and both sums return round-off
    // (|r1 x r2| of nearly parallel vectors), so there the difference is taken against the
    // RMS speed of all points.
    const auto ref = scalar(s, pts);
    CHECK(worst_relative(v, ref, 1e-3 * rms_speed(ref)) <= 1e-12);
  }
  // One segment: zero on itself and its line, exactly as the kernel is.
  VortexSegments one;
  one.add(Vec3(0, 0, 1), Vec3(1, 0, 1), 2.0, 0.1);
  const std::vector<double> on = {0, 0, 1, 1, 0, 1, 0.5, 0, 1, 3, 0, 1, -2, 0, 1};
  for (double x : vectorised(one, on)) CHECK(x == 0.0);
  // A degenerate segment (A = B, 1/L^2 = 0) induces nothing, up to round-off: r1 = r2, and
  // r1 x r2 = 0 exactly only without fused multiply-adds (a b - b a contracted to
  // fma(a, b, -b a) is the rounding error of b a), which the AVX2 and AVX-512 loops use.
  VortexSegments point;
  point.add(Vec3(0.3, 0.2, 1), Vec3(0.3, 0.2, 1), 2.0, 0.1);
  for (double x : vectorised(point, on)) CHECK(std::abs(x) < 1e-15);
}

TEST_CASE("direct kernel: the vectorised sum does not depend on the thread count") {
  const auto wake = dustwake::testing::helical_wake(3000, 8);
  const std::vector<double> pts = dustwake::testing::random_targets(999, 5);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = vectorised(wake.segments, pts);
  omp_set_num_threads(std::max(2, threads));
  const auto many = vectorised(wake.segments, pts);
  omp_set_num_threads(threads);
  CHECK(one == many);
}
