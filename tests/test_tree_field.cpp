// The Barnes-Hut tree field against the direct sum: its limit, its convergence in theta,
// its determinism, the ground plane through it, the automatic choice, and the [wake] keys
// that choose it.
#include <doctest/doctest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/velocity_field.hpp"
#include "field/segment_multipole.hpp"
#include "field/segment_tree.hpp"
#include "helical_wake.hpp"

using dustwake::field::VortexSegments;
using dustwake::testing::helical_wake;
using dustwake::testing::random_targets;
using dustwake::testing::rms_relative_error;

namespace {

std::vector<double> direct(const VortexSegments& s, const std::vector<double>& p) {
  std::vector<double> v(p.size());
  dustwake::make_direct_sum_field(s)->induced_velocity(p.data(), p.size() / 3, v.data());
  return v;
}

std::vector<double> tree(const VortexSegments& s, const std::vector<double>& p, double theta) {
  std::vector<double> v(p.size());
  dustwake::make_tree_field(s, theta)->induced_velocity(p.data(), p.size() / 3, v.data());
  return v;
}

double rms_speed(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x * x;
  return std::sqrt(sum / double(v.size() / 3));
}

const double kDefaultTheta = dustwake::WakeSettings{}.tree_theta;

}  // namespace

TEST_CASE("tree field: a vanishing theta is the direct sum") {
  const auto wake = helical_wake(3000, 5);
  std::vector<double> pts = random_targets(600, 6);
  pts.insert(pts.end(), wake.nodes.begin(), wake.nodes.begin() + 600);  // on the filaments
  const std::vector<double> exact = direct(wake.segments, pts);
  for (const double theta : {0.0, 1e-6}) {
    const std::vector<double> got = tree(wake.segments, pts, theta);
    CHECK(rms_relative_error(got, exact) < 1e-12);
    double worst = 0.0;
    for (std::size_t i = 0; i < got.size(); ++i)
      worst = std::max(worst, std::abs(got[i] - exact[i]));
    CHECK(worst < 1e-12 * rms_speed(exact));
  }
}

TEST_CASE("tree field: the error falls faster than theta^2 and is under 1e-3 at the default") {
  const auto wake = helical_wake(20000, 1);
  const std::vector<double> pts = random_targets(10000, 2);
  const std::vector<double> exact = direct(wake.segments, pts);
  const double coarse = rms_relative_error(tree(wake.segments, pts, 2 * kDefaultTheta), exact);
  const double fine = rms_relative_error(tree(wake.segments, pts, kDefaultTheta), exact);
  const double order = std::log(coarse / fine) / std::log(2.0);
  MESSAGE("RMS relative error " << coarse << " at theta " << 2 * kDefaultTheta << ", " << fine
                                << " at " << kDefaultTheta << ": order " << order);
  CHECK(order >= 2.0);
  CHECK(fine <= 1e-3);
  CHECK(fine > 0.0);  // the far field was used at all
}

TEST_CASE("tree field: one multipole converges at third order and translates exactly") {
  // Twenty segments inside a ball of radius 1 about the origin, seen from 4 and 8 away.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.55, 0.55), g(-2.0, 2.0);
  VortexSegments s;
  for (int i = 0; i < 20; ++i)
    s.add({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, g(rng), 1e-4);
  dustwake::field::SegmentMultipole mp, half[2];
  for (std::size_t i = 0; i < s.size(); ++i) {
    mp.add_segment(s.ax[i], s.ay[i], s.az[i], s.bx[i], s.by[i], s.bz[i], s.gamma_over_4pi[i]);
    dustwake::field::SegmentMultipole& h = half[i % 2];
    h.cx = i % 2 ? 0.3 : -0.2;  // two sub-clusters about their own centres
    h.cy = 0.1;
    h.add_segment(s.ax[i], s.ay[i], s.az[i], s.bx[i], s.by[i], s.bz[i], s.gamma_over_4pi[i]);
  }
  mp.finish();
  dustwake::field::SegmentMultipole shifted;
  shifted.add_shifted(half[0]);
  shifted.add_shifted(half[1]);
  shifted.finish();
  for (int k = 0; k < 18; ++k) CHECK(shifted.m2[k] == doctest::Approx(mp.m2[k]).epsilon(1e-12));
  for (int k = 0; k < 9; ++k) CHECK(shifted.m1[k] == doctest::Approx(mp.m1[k]).epsilon(1e-12));

  std::uniform_real_distribution<double> dir(-1.0, 1.0);
  double ratio_sum = 0.0;
  const int directions = 20;
  for (int d = 0; d < directions; ++d) {
    dustwake::field::Vec3 e(dir(rng), dir(rng), dir(rng));
    e.normalize();
    double error[2];
    for (int j = 0; j < 2; ++j) {
      const dustwake::field::Vec3 p = e * (j == 0 ? 4.0 : 8.0);
      std::vector<double> pt{p.x(), p.y(), p.z()};
      const std::vector<double> exact = direct(s, pt);
      double v[3] = {0, 0, 0};
      dustwake::field::add_multipole_velocity(mp, p.x(), p.y(), p.z(), v[0], v[1], v[2]);
      error[j] = rms_relative_error({v[0], v[1], v[2]}, exact);
    }
    ratio_sum += std::log2(error[0] / error[1]);
  }
  const double order = ratio_sum / directions;  // relative error ~ (R / r)^order
  MESSAGE("relative error of one expansion falls as (R/r)^" << order);
  CHECK(order > 2.5);
}

TEST_CASE("tree field: the same bits for any thread count and any order of the points") {
  const auto wake = helical_wake(6000, 3);
  std::vector<double> pts = random_targets(2000, 4);
  pts.insert(pts.end(), wake.nodes.begin(), wake.nodes.end());
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const std::vector<double> one = tree(wake.segments, pts, kDefaultTheta);
  omp_set_num_threads(2);
  const std::vector<double> two = tree(wake.segments, pts, kDefaultTheta);
  omp_set_num_threads(threads);
  CHECK(one == two);

  const std::size_t n = pts.size() / 3;
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(9));
  std::vector<double> shuffled(pts.size());
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) shuffled[3 * i + k] = pts[3 * perm[i] + k];
  const std::vector<double> got = tree(wake.segments, shuffled, kDefaultTheta);
  std::size_t same = 0;
  for (std::size_t i = 0; i < n; ++i)
    same += got[3 * i] == one[3 * perm[i]] && got[3 * i + 1] == one[3 * perm[i] + 1] &&
            got[3 * i + 2] == one[3 * perm[i] + 2];
  CHECK(same == n);
}

TEST_CASE("tree field: with images, no flow through the ground to the tree's accuracy") {
  const auto wake = helical_wake(20000, 7);
  std::vector<double> pts = random_targets(3000, 8);
  for (std::size_t i = 0; i < pts.size(); i += 3) pts[i + 2] = 0.0;
  const std::vector<double> v = tree(wake.segments, pts, kDefaultTheta);
  double normal = 0.0;
  for (std::size_t i = 0; i < v.size(); i += 3) normal = std::max(normal, std::abs(v[i + 2]));
  const double typical = rms_speed(v);
  MESSAGE("max |w| on z = 0: " << normal << " m/s against an RMS speed of " << typical);
  CHECK(typical > 0.1);
  CHECK(normal < 1e-3 * typical);
}

TEST_CASE("tree field: the automatic field takes the tree only where it pays") {
  // Short segments on helices: the tree does far less work, and is taken.
  const auto wake = helical_wake(20000, 1);
  const std::vector<double> pts = random_targets(3000, 2);
  std::vector<double> got(pts.size());
  dustwake::make_auto_field(wake.segments, kDefaultTheta)
      ->induced_velocity(pts.data(), pts.size() / 3, got.data());
  CHECK(got == tree(wake.segments, pts, kDefaultTheta));
  // Segments as long as the box they fill: every cell is near every point, and the direct
  // sum (in the tree's order of the segments) is taken.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  VortexSegments tangle;
  for (int i = 0; i < 3000; ++i)
    tangle.add({u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, 1.0, 0.1);
  const std::vector<double> inside = random_targets(1000, 3);
  std::vector<double> automatic(inside.size());
  dustwake::make_auto_field(tangle, kDefaultTheta)
      ->induced_velocity(inside.data(), inside.size() / 3, automatic.data());
  CHECK(rms_relative_error(automatic, direct(tangle, inside)) < 1e-12);
  CHECK(automatic != tree(tangle, inside, kDefaultTheta));
}

TEST_CASE("tree field: wake.velocity and wake.tree_theta") {
  const std::string one_rotor = "[[rotor]]\nradius_m = 4.0\ncollective_deg = 8.0\n";
  const dustwake::Case c = dustwake::parse_case(one_rotor);
  CHECK(c.wake.velocity == dustwake::VelocitySum::automatic);
  CHECK(c.wake.tree_theta == kDefaultTheta);
  const dustwake::Case t = dustwake::parse_case(
      one_rotor + "[wake]\nvelocity = \"tree\"\ntree_theta = 0.5\n", {"wake.velocity=\"direct\""});
  CHECK(t.wake.velocity == dustwake::VelocitySum::direct);
  CHECK(t.wake.tree_theta == 0.5);
  CHECK(dustwake::parse_case(one_rotor, {"wake.velocity=\"tree\""}).wake.velocity ==
        dustwake::VelocitySum::tree);
  CHECK_THROWS_WITH_AS(dustwake::parse_case(one_rotor, {"wake.tree_theta=0"}),
                       doctest::Contains("wake.tree_theta = 0: must be in (0, 1]"),
                       dustwake::CaseError);
  CHECK_THROWS_WITH_AS(dustwake::parse_case(one_rotor, {"wake.velocity=\"fast\""}),
                       doctest::Contains("\"direct\", \"tree\" or \"auto\""), dustwake::CaseError);
  CHECK_THROWS_AS(dustwake::make_tree_field(VortexSegments{}, 1.5), std::invalid_argument);
}
