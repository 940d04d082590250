// Cluster merging (SPEC 6) against sums taken here: weight, weighted centre of mass, momentum,
// kinetic energy and mass of every (size class, state) before and after a pass, on random
// populations of several sizes, classes, states and seeds; no merge across classes; untouched
// stores, tracers and bed clusters; the budget reached; the same result for the same seed.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include "dust/cluster_merge.hpp"
#include "dustwake/cluster_store.hpp"

using dustwake::ClusterOrigin;
using dustwake::ClusterState;
using dustwake::ClusterStore;
using dustwake::dust::count_mergeable;
using dustwake::dust::merge_clusters;
using dustwake::dust::MergeDraws;
using dustwake::dust::MergeSettings;
using dustwake::dust::MergeStatistics;

namespace {

constexpr double kPi = 3.14159265358979323846;

double class_diameter(int k) { return 10e-6 * (k + 1); }
double class_density(int k) { return 2650.0 - 100.0 * k; }

// n clusters over n_classes classes in a box of edge box_m: 10 % on the bed, 20 % in the
// boundary layer, 50 % airborne, 20 % deposited; 5 % tracers; log-normal weights; random
// velocity histories so that any change to a kept cluster shows.
ClusterStore make_population(std::size_t n, int n_classes, std::uint64_t seed, double box_m) {
  boost::random::mt19937_64 g(seed);
  boost::random::uniform_real_distribution<double> u(0.0, 1.0);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  ClusterStore s;
  for (std::size_t i = 0; i < n; ++i) {
    const int k = std::min(n_classes - 1, int(u(g) * n_classes));
    const double r = u(g);
    const ClusterState st = r < 0.1   ? ClusterState::bed
                            : r < 0.3 ? ClusterState::boundary_layer
                            : r < 0.8 ? ClusterState::airborne
                                      : ClusterState::deposited;
    const double w = u(g) < 0.05 ? 0.0 : std::exp(2.0 * normal(g));
    const double x = box_m * (u(g) - 0.5), y = box_m * (u(g) - 0.5);
    const bool resting = st == ClusterState::bed || st == ClusterState::deposited;
    const double z = resting ? 0.0 : 0.5 * box_m * u(g);
    const std::size_t j =
        s.add(x, y, z, class_diameter(k), class_density(k), w, st,
              st == ClusterState::bed ? ClusterOrigin::bed : ClusterOrigin::entrained,
              0.01 * double(i), k, st == ClusterState::bed ? std::int32_t(i) : -1);
    if (!resting) {
      const double sd = st == ClusterState::airborne ? 1.5 : 0.5;
      s.vx[j] = 3.0 + sd * normal(g);
      s.vy[j] = -1.0 + sd * normal(g);
      s.vz[j] = 0.5 + sd * normal(g);
      s.vx1[j] = normal(g);
      s.vy1[j] = normal(g);
      s.vz1[j] = normal(g);
      s.vx2[j] = normal(g);
      s.vy2[j] = normal(g);
      s.vz2[j] = normal(g);
      s.history[j] = 2;
    }
  }
  return s;
}

// Sums of one (size class, state), in long double, with the scales the errors are taken
// against (sum w |x|, sum w |v|), as a signed sum near zero has no relative error of its own.
struct Moments {
  long double w = 0, mass = 0, wx[3] = {0, 0, 0}, wabsx = 0, wv[3] = {0, 0, 0}, wabsv = 0,
              wv2 = 0;
};

std::map<std::pair<int, int>, Moments> moments(const ClusterStore& s) {
  std::map<std::pair<int, int>, Moments> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    Moments& m = out[{s.size_class[i], int(s.state[i])}];
    const long double w = s.weight[i];
    const long double x[3] = {s.x[i], s.y[i], s.z[i]}, v[3] = {s.vx[i], s.vy[i], s.vz[i]};
    const long double d = s.diameter[i];
    m.w += w;
    m.mass += w * s.density[i] * kPi * d * d * d / 6;
    for (int k = 0; k < 3; ++k) {
      m.wx[k] += w * x[k];
      m.wabsx += w * std::fabs(x[k]);
      m.wv[k] += w * v[k];
      m.wabsv += w * std::fabs(v[k]);
      m.wv2 += w * v[k] * v[k];
    }
  }
  return out;
}

double rel(long double a, long double b, long double scale) {
  return scale > 0 ? double(std::fabs(a - b) / scale) : double(std::fabs(a - b));
}

// Largest relative change of any conserved sum of any (class, state), and the class weights.
double worst_change(const ClusterStore& before, const ClusterStore& after) {
  const auto mb = moments(before), ma = moments(after);
  double worst = 0.0;
  for (const auto& [key, b] : mb) {
    const auto it = ma.find(key);
    REQUIRE(it != ma.end());
    const Moments& a = it->second;
    worst = std::max({worst, rel(a.w, b.w, b.w), rel(a.mass, b.mass, b.mass),
                      rel(a.wv2, b.wv2, b.wv2)});
    for (int k = 0; k < 3; ++k)
      worst = std::max({worst, rel(a.wx[k], b.wx[k], b.wabsx), rel(a.wv[k], b.wv[k], b.wabsv)});
  }
  CHECK(ma.size() == mb.size());  // no (class, state) appears or vanishes
  return worst;
}

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool identical(const ClusterStore& a, const ClusterStore& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z) &&
         same_bits(a.vx, b.vx) && same_bits(a.vy, b.vy) && same_bits(a.vz, b.vz) &&
         same_bits(a.vx1, b.vx1) && same_bits(a.vy1, b.vy1) && same_bits(a.vz1, b.vz1) &&
         same_bits(a.vx2, b.vx2) && same_bits(a.vy2, b.vy2) && same_bits(a.vz2, b.vz2) &&
         same_bits(a.history, b.history) && same_bits(a.diameter, b.diameter) &&
         same_bits(a.density, b.density) && same_bits(a.weight, b.weight) &&
         same_bits(a.state, b.state) && same_bits(a.origin, b.origin) &&
         same_bits(a.birth_time, b.birth_time) && same_bits(a.id, b.id) &&
         same_bits(a.size_class, b.size_class) && same_bits(a.site, b.site);
}

// Slot i of a and slot j of b hold the same cluster, bit for bit.
bool same_cluster(const ClusterStore& a, std::size_t i, const ClusterStore& b, std::size_t j) {
  const auto eq = [](double p, double q) { return std::memcmp(&p, &q, sizeof p) == 0; };
  return eq(a.x[i], b.x[j]) && eq(a.y[i], b.y[j]) && eq(a.z[i], b.z[j]) &&
         eq(a.vx[i], b.vx[j]) && eq(a.vy[i], b.vy[j]) && eq(a.vz[i], b.vz[j]) &&
         eq(a.vx1[i], b.vx1[j]) && eq(a.vy1[i], b.vy1[j]) && eq(a.vz1[i], b.vz1[j]) &&
         eq(a.vx2[i], b.vx2[j]) && eq(a.vy2[i], b.vy2[j]) && eq(a.vz2[i], b.vz2[j]) &&
         a.history[i] == b.history[j] && eq(a.diameter[i], b.diameter[j]) &&
         eq(a.density[i], b.density[j]) && eq(a.weight[i], b.weight[j]) &&
         a.state[i] == b.state[j] && a.origin[i] == b.origin[j] &&
         eq(a.birth_time[i], b.birth_time[j]) && a.id[i] == b.id[j] &&
         a.size_class[i] == b.size_class[j] && a.site[i] == b.site[j];
}

struct Trigger {
  const char* name;
  bool budget;  // true: budget at half the eligible count; false: budget above, cap 16
};

}  // namespace

TEST_CASE("dust merge: weight, centre of mass, momentum, kinetic energy and mass of each class and state conserved to 1e-12") {
  double worst = 0.0;
  long groups = 0;
  for (const Trigger trig : {Trigger{"budget", true}, Trigger{"cap", false}})
    for (const std::size_t n : {std::size_t(500), std::size_t(5000), std::size_t(50000)})
      for (const int classes : {1, 3})
        for (const std::uint64_t seed : {1u, 2u, 3u}) {
          const std::string trigger = trig.name;
          CAPTURE(trigger);
          CAPTURE(n);
          CAPTURE(classes);
          CAPTURE(seed);
          const ClusterStore before = make_population(n, classes, seed, 2.0);
          ClusterStore s = before;
          MergeSettings m;
          const long live = count_mergeable(before);
          m.budget = trig.budget ? live / 2 : live + 1;
          m.per_cell_cap = 16;
          const MergeDraws draws{std::uint64_t(seed + 100), 0};
          const MergeStatistics st = merge_clusters(s, m, 7.5, draws);
          // 500 clusters in 2 m x 2 m x 1 m hold no cell over the cap of 16.
          if (trig.budget || n > 500) {
            CHECK(st.groups > 0);
            CHECK(st.clusters_after < live);
          }
          CHECK(st.clusters_before == live);
          CHECK(st.clusters_after == count_mergeable(s));
          const double change = worst_change(before, s);
          CHECK(change < 1e-12);
          worst = std::max(worst, change);
          groups += st.groups;
        }
  MESSAGE("largest relative change of a conserved sum: " << worst << " over " << groups
                                                         << " merged groups");
}

TEST_CASE("dust merge: no merge across size classes; merged clusters carry their group's class, state, diameter and density") {
  for (const std::uint64_t seed : {4u, 5u}) {
    const ClusterStore before = make_population(20000, 4, seed, 1.0);
    ClusterStore s = before;
    MergeSettings m;
    m.budget = count_mergeable(before) / 4;
    const MergeDraws draws{std::uint64_t(seed), 0};
    const MergeStatistics st = merge_clusters(s, m, 3.25, draws);
    REQUIRE(st.groups > 0);
    const std::uint64_t first_new = before.id.back() + 1;
    std::vector<long double> w_before(4, 0.0L), w_after(4, 0.0L);
    for (std::size_t i = 0; i < before.size(); ++i) w_before[std::size_t(before.size_class[i])] += before.weight[i];
    long merged = 0;
    std::vector<std::uint64_t> ids = s.id;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const int k = s.size_class[i];
      w_after[std::size_t(k)] += s.weight[i];
      CHECK(s.diameter[i] == class_diameter(k));
      CHECK(s.density[i] == class_density(k));
      if (s.id[i] >= first_new) {
        ++merged;
        CHECK(s.origin[i] == ClusterOrigin::merged);
        CHECK(s.birth_time[i] == 3.25);
        CHECK(s.history[i] == 0);
        CHECK(s.site[i] == -1);
        CHECK(s.weight[i] > 0.0);
        CHECK(s.state[i] != ClusterState::bed);
      } else {
        CHECK(s.origin[i] != ClusterOrigin::merged);
      }
    }
    // Pairs of an earlier sweep may merge again in a later one.
    CHECK(merged >= 2);
    CHECK(merged <= 2 * st.groups);
    if (st.passes == 1) CHECK(merged == 2 * st.groups);
    for (int k = 0; k < 4; ++k)
      CHECK(double(std::fabs(w_after[std::size_t(k)] - w_before[std::size_t(k)]) / w_before[std::size_t(k)]) < 1e-13);
    std::sort(ids.begin(), ids.end());
    CHECK(std::adjacent_find(ids.begin(), ids.end()) == ids.end());  // ids unique
  }
}

TEST_CASE("dust merge: a population under the budget and under the per-cell cap is untouched, bit for bit") {
  for (const std::uint64_t seed : {6u, 7u}) {
    const ClusterStore before = make_population(3000, 3, seed, 20.0);
    ClusterStore s = before;
    MergeSettings m;
    m.budget = count_mergeable(before);  // at the budget, not above it
    m.per_cell_cap = 64;                 // 2400 eligible over 1600 cells of 0.5 m and 3 classes
    const MergeDraws draws{std::uint64_t(seed), 0};
    const MergeStatistics st = merge_clusters(s, m, 1.0, draws);
    CHECK(st.groups == 0);
    CHECK(identical(before, s));
  }
  // Exactly at the cap: 64 equal clusters stay, 65 become two.
  for (const long n : {64L, 65L}) {
    ClusterStore s;
    for (long i = 0; i < n; ++i) {
      const std::size_t j = s.add(0.1, 0.2, 0.3, 1e-5, 2650.0, 1.0 + double(i), ClusterState::airborne,
                                  ClusterOrigin::entrained, 0.0, 0);
      s.vx[j] = 2.0;
      s.vy[j] = -1.0;
      s.vz[j] = 0.25;
    }
    const ClusterStore before = s;
    const MergeDraws draws{9, 0};
    merge_clusters(s, MergeSettings{}, 1.0, draws);
    if (n == 64) {
      CHECK(identical(before, s));
    } else {
      REQUIRE(s.size() == 2);
      for (std::size_t i = 0; i < 2; ++i) {
        CHECK(s.weight[i] == doctest::Approx(0.5 * 65 * 66 / 2).epsilon(1e-15));
        CHECK(s.x[i] == doctest::Approx(0.1).epsilon(1e-15));
        CHECK(s.vx[i] == doctest::Approx(2.0).epsilon(1e-14));  // no spread: a = 0
        CHECK(s.vz[i] == doctest::Approx(0.25).epsilon(1e-14));
      }
    }
  }
}

TEST_CASE("dust merge: tracers and bed clusters are never touched, and kept clusters keep every field") {
  const ClusterStore before = make_population(30000, 2, 11, 1.0);
  ClusterStore s = before;
  MergeSettings m;
  m.budget = 100;  // as hard as it goes
  const MergeDraws draws{11, 0};
  const MergeStatistics st = merge_clusters(s, m, 2.0, draws);
  REQUIRE(st.groups > 0);
  std::unordered_map<std::uint64_t, std::size_t> slot_after;
  for (std::size_t j = 0; j < s.size(); ++j) slot_after[s.id[j]] = j;
  long protected_count = 0, kept = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const auto it = slot_after.find(before.id[i]);
    const bool is_protected = before.weight[i] == 0.0 || before.state[i] == ClusterState::bed;
    if (is_protected) {
      ++protected_count;
      REQUIRE(it != slot_after.end());
    }
    if (it != slot_after.end()) {
      ++kept;
      CHECK(same_cluster(before, i, s, it->second));
    }
  }
  // Kept clusters keep their order.
  std::vector<std::uint64_t> old_ids;
  for (std::size_t j = 0; j < s.size(); ++j)
    if (s.origin[j] != ClusterOrigin::merged) old_ids.push_back(s.id[j]);
  CHECK(std::is_sorted(old_ids.begin(), old_ids.end()));
  MESSAGE(protected_count << " tracers and bed clusters kept of " << kept << " kept; "
                          << s.size() << " clusters after " << st.passes << " sweeps");
  CHECK(protected_count > 4000);
}

TEST_CASE("dust merge: a pass over budget brings the eligible count under it, with coarser cells when needed") {
  // 20000 airborne clusters of one class in a 1 m box, velocities of spread 1 m/s.
  ClusterStore s;
  boost::random::mt19937_64 g(21);
  boost::random::uniform_real_distribution<double> u(0.0, 1.0);
  boost::random::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const std::size_t j = s.add(u(g), u(g), u(g), 2e-5, 2650.0, 1.0, ClusterState::airborne,
                                ClusterOrigin::entrained, 0.0, 0);
    s.vx[j] = normal(g);
    s.vy[j] = normal(g);
    s.vz[j] = normal(g);
  }
  const ClusterStore before = s;
  for (const long budget : {10000L, 2000L, 300L}) {
    CAPTURE(budget);
    s = before;
    MergeSettings m;
    m.budget = budget;
    const MergeDraws draws{std::uint64_t(budget), 0};
    const MergeStatistics st = merge_clusters(s, m, 1.0, draws);
    CHECK(count_mergeable(s) <= budget);
    CHECK(st.clusters_after == count_mergeable(s));
    CHECK(worst_change(before, s) < 1e-12);
    if (budget == 300) CHECK(st.passes >= 2);  // needs the doubled cells
    MESSAGE("budget " << budget << ": " << st.clusters_after << " clusters after " << st.passes
                      << " sweeps, " << st.groups << " groups");
  }
}

TEST_CASE("dust merge: the same seed gives the same store bit for bit, another seed another one") {
  const ClusterStore before = make_population(20000, 3, 31, 2.0);
  MergeSettings m;
  m.budget = count_mergeable(before) / 3;
  ClusterStore a = before, b = before, c = before;
  const MergeStatistics sa = merge_clusters(a, m, 1.0, MergeDraws{5, 0});
  const MergeStatistics sb = merge_clusters(b, m, 1.0, MergeDraws{5, 0});
  merge_clusters(c, m, 1.0, MergeDraws{6, 0});
  CHECK(identical(a, b));
  CHECK(sa.groups == sb.groups);
  CHECK(sa.passes == sb.passes);
  CHECK_FALSE(identical(a, c));
}

// The store's clusters as (id -> slot), to compare two stores cluster by cluster.
std::map<std::uint64_t, std::size_t> slots_by_id(const ClusterStore& s) {
  std::map<std::uint64_t, std::size_t> out;
  for (std::size_t i = 0; i < s.size(); ++i) out[s.id[i]] = i;
  return out;
}

TEST_CASE("dust merge: a store with its slots permuted merges to the same clusters, id by id, bit for bit") {
  const ClusterStore before = make_population(20000, 3, 41, 2.0);
  for (const bool over_budget : {true, false}) {
    CAPTURE(over_budget);
    MergeSettings m;
    m.budget = over_budget ? count_mergeable(before) / 3 : 1000000;
    m.per_cell_cap = over_budget ? m.per_cell_cap : 8;
    ClusterStore a = before, b = before;
    std::vector<std::size_t> from(b.size());
    for (std::size_t i = 0; i < from.size(); ++i) from[i] = (i * 7919) % from.size();  // 7919 prime
    b.reorder(from);
    const MergeStatistics sa = merge_clusters(a, m, 1.0, MergeDraws{5, 3});
    const MergeStatistics sb = merge_clusters(b, m, 1.0, MergeDraws{5, 3});
    REQUIRE(sa.groups > 0);
    CHECK(sa.groups == sb.groups);
    const auto ia = slots_by_id(a), ib = slots_by_id(b);
    REQUIRE(ia.size() == ib.size());
    long differ = 0;
    for (const auto& [id, i] : ia) {
      const auto it = ib.find(id);
      REQUIRE(it != ib.end());
      differ += same_cluster(a, i, b, it->second) ? 0 : 1;
    }
    CHECK(differ == 0);
  }
}

TEST_CASE("dust merge: clusters of one class but other diameter bits merge apart, so mass is conserved too") {
  // parse_case() puts a placed cluster within 1e-9 of a class's diameter into that class.
  ClusterStore s;
  for (int i = 0; i < 300; ++i) {
    const double d = i % 2 == 0 ? 1e-5 : 1e-5 * (1 + 1e-10);
    const std::size_t j = s.add(0.1, 0.2, 0.3, d, 2650.0, 1.0, ClusterState::airborne,
                                ClusterOrigin::placed, 0.0, 0);
    s.vx[j] = 1.0 + 1e-3 * i;
  }
  const ClusterStore before = s;
  const MergeDraws draws{3, 0};
  const MergeStatistics st = merge_clusters(s, MergeSettings{}, 1.0, draws);
  CHECK(st.groups == 2);
  REQUIRE(s.size() == 4);
  CHECK(s.diameter[0] == s.diameter[1]);
  CHECK(s.diameter[2] == s.diameter[3]);
  CHECK(s.diameter[0] != s.diameter[2]);
  CHECK(worst_change(before, s) < 1e-12);
}

TEST_CASE("dust merge: a boundary-layer pair spreads horizontally, along the group's principal horizontal axis") {
  // 80 clusters in one cell and velocity bin (over the cap of 64): horizontal velocities spread
  // along the direction (cos 30 deg, sin 30 deg) by +/- 0.3 m/s, vertical ones by +/- 0.2 m/s.
  // An airborne group of the same velocities keeps SPEC 6's pair normal to U.
  const double c30 = std::cos(kPi / 6.0), s30 = std::sin(kPi / 6.0);
  for (const ClusterState state : {ClusterState::boundary_layer, ClusterState::airborne}) {
    CAPTURE(int(state));
    ClusterStore s;
    double w_sum = 0.0, e2 = 0.0, vz_sum = 0.0;
    for (int i = 0; i < 80; ++i) {
      const double a = (i % 2 ? 0.3 : -0.3), b = (i % 4 < 2 ? 0.2 : -0.2), w = 1.0 + (i % 3);
      const std::size_t j = s.add(0.1, 0.2, 0.1, 1e-4, 2650.0, w, state, ClusterOrigin::ejected, 0.0, 0);
      s.vx[j] = 5.4 + a * c30;
      s.vy[j] = 0.4 + a * s30;
      s.vz[j] = 0.4 + b;
      w_sum += w;
      vz_sum += w * s.vz[j];
      e2 += w * (s.vx[j] * s.vx[j] + s.vy[j] * s.vy[j] + s.vz[j] * s.vz[j]);
    }
    MergeSettings m;
    m.velocity_bin_mps = 10.0;  // one bin and one cell, wherever their random origins fall
    m.cell_size_m = 10.0;
    const MergeDraws draws{3, 0};
    merge_clusters(s, m, 1.0, draws);
    REQUIRE(s.size() == 2);
    const double dx = s.vx[0] - s.vx[1], dy = s.vy[0] - s.vy[1], dz = s.vz[0] - s.vz[1];
    const double pair_e2 = 0.5 * w_sum * (s.vx[0] * s.vx[0] + s.vy[0] * s.vy[0] + s.vz[0] * s.vz[0] +
                                          s.vx[1] * s.vx[1] + s.vy[1] * s.vy[1] + s.vz[1] * s.vz[1]);
    CHECK(pair_e2 == doctest::Approx(e2).epsilon(1e-13));  // energy, whatever the direction
    if (state == ClusterState::boundary_layer) {
      // No vertical spread: both at the group's mean vertical velocity; the difference lies
      // along the principal axis (30 deg) of the horizontal spread.
      CHECK(s.vz[0] == doctest::Approx(vz_sum / w_sum).epsilon(1e-13));
      CHECK(s.vz[1] == doctest::Approx(vz_sum / w_sum).epsilon(1e-13));
      CHECK(std::abs(dx * s30 - dy * c30) <= 1e-12 * std::hypot(dx, dy));
      CHECK(std::abs(dz) <= 1e-13);
    } else {
      const double ux = 0.5 * (s.vx[0] + s.vx[1]), uy = 0.5 * (s.vy[0] + s.vy[1]), uz = 0.5 * (s.vz[0] + s.vz[1]);
      CHECK(std::abs(dx * ux + dy * uy + dz * uz) <= 1e-12 * std::hypot(dx, dy, dz) * std::hypot(ux, uy, uz));
    }
  }
}
