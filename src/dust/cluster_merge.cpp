// Velocity-coincidence merging of clusters (SPEC 6; the contract is in cluster_merge.hpp).
//
// One sweep: key every eligible cluster by (size class, state, spatial cell, velocity cell),
// sort the keys (then id, for a strict order), and merge runs of equal keys and equal diameter
// and density bits of >= 3 members into two clusters, the largest runs first, until the count
// is down to the target (budget) or the cell to its cap. O(n log n) in the eligible count.
#include "dust/cluster_merge.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <boost/random/uniform_real_distribution.hpp>

#include "dust/grain_physics.hpp"
#include "dust/keyed_random.hpp"

namespace dustwake::dust {
namespace {

constexpr int kMaxSweeps = 12;  // budget sweeps with cell and bin edges x1, x2, ... x2048
// A pass over budget merges down to this fraction of it, not further: every merge loses the
// group's higher moments (its spread beyond the variance, its extent in space), so the fewer
// the better; the margin keeps the next steps' births from triggering a pass at once.
constexpr double kBudgetTarget = 0.9;
// The cluster id in the key of a sweep's grid shifts: one no cluster has (ids count up from 0).
constexpr std::uint64_t kNoCluster = ~std::uint64_t(0);

// One velocity group of a sweep: keys [begin, end) of one (class, state, cell, velocity cell).
struct Group {
  std::size_t begin, end;
  std::size_t size() const { return end - begin; }
};

// The groups in order of merging: the largest first (the most coincident clusters, whose merge
// loses least per cluster removed), then in key order, so the choice is deterministic.
void largest_first(std::vector<Group>& groups) {
  std::stable_sort(groups.begin(), groups.end(),
                   [](const Group& a, const Group& b) { return a.size() > b.size(); });
}

bool is_mergeable(const ClusterStore& s, std::size_t i) {
  return s.weight[i] > 0.0 && s.state[i] != ClusterState::bed && std::isfinite(s.x[i]) &&
         std::isfinite(s.y[i]) && std::isfinite(s.z[i]) && std::isfinite(s.vx[i]) &&
         std::isfinite(s.vy[i]) && std::isfinite(s.vz[i]);
}

// Same diameter and density bits.
bool same_grain(const ClusterStore& s, std::size_t i, std::size_t j) {
  return std::memcmp(&s.diameter[i], &s.diameter[j], sizeof(double)) == 0 &&
         std::memcmp(&s.density[i], &s.density[j], sizeof(double)) == 0;
}

// Cell index of coordinate v in cells of edge 1/inv_edge whose origin is shifted by `shift`
// cells; clamped to +/-1e9 cells (far beyond any domain), so the cast is always defined.
std::int32_t cell_of(double v, double inv_edge, double shift) {
  const double c = std::floor(v * inv_edge + shift);
  return static_cast<std::int32_t>(std::clamp(c, -1e9, 1e9));
}

// The vertical cell: in the boundary layer, octaves of height above kOctaveFloorM (as many
// octaves a cell as the sweep's scale), since grains there hop within millimetres to
// centimetres of the bed, where the log-law wind grows with ln z, and a 0.5 m cell would put a
// grain 2 mm up and one 30 mm up at their mean height; elsewhere cells of the spatial edge.
constexpr double kOctaveFloorM = 1e-4;
std::int32_t height_cell(const ClusterStore& s, std::size_t i, double inv_edge, double scale,
                         double shift, double surface_m) {
  if (s.state[i] != ClusterState::boundary_layer) return cell_of(s.z[i], inv_edge, shift);
  const double above = std::max(s.z[i] - surface_m, kOctaveFloorM);
  return cell_of(std::log2(above / kOctaveFloorM), 1.0 / scale, shift);
}

// 24 bits of a hash of the diameter and density bits (the SplitMix64 finaliser, Steele, Lea &
// Flood 2014), so that clusters of one grain sort together even if a class held two.
std::uint64_t grain_hash(const ClusterStore& s, std::size_t i) {
  std::uint64_t d, r;
  std::memcpy(&d, &s.diameter[i], sizeof d);
  std::memcpy(&r, &s.density[i], sizeof r);
  std::uint64_t z = d ^ (r * 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return (z ^ (z >> 31)) >> 40;
}

// The sort key of one cluster in four words: (size class, grain hash, state), spatial cell x and y,
// spatial cell z and velocity cell x, velocity cells y and z (each cell index as 32 bits; only
// equality matters, not the order of the cells). Then id, for a strict order.
struct Key {
  std::uint64_t word[4];
  std::uint64_t id;
  std::size_t slot;

  bool same_cell(const Key& o) const {  // same (size class, grain hash, state, spatial cell)
    return word[0] == o.word[0] && word[1] == o.word[1] && (word[2] >> 32) == (o.word[2] >> 32);
  }
  bool same_velocity_cell(const Key& o) const {  // given same_cell
    return word[2] == o.word[2] && word[3] == o.word[3];
  }
  bool operator<(const Key& o) const {
    for (int k = 0; k < 4; ++k)
      if (word[k] != o.word[k]) return word[k] < o.word[k];
    return id < o.id;
  }
};

std::uint64_t pack(std::int32_t hi, std::int32_t lo) {
  return std::uint64_t(std::uint32_t(hi)) << 32 | std::uint32_t(lo);
}

// A unit vector normal to the unit vector n, at angle phi about it: the branchless orthonormal
// basis of Duff et al. 2017 (J. Comput. Graph. Tech. 6(1)), b1 cos phi + b2 sin phi.
void normal_unit_vector(const double n[3], double phi, double e[3]) {
  const double sign = std::copysign(1.0, n[2]);
  const double a = -1.0 / (sign + n[2]);
  const double b = n[0] * n[1] * a;
  const double b1[3] = {1.0 + sign * n[0] * n[0] * a, sign * b, -sign * n[0]};
  const double b2[3] = {b, sign + n[1] * n[1] * a, -n[1]};
  const double c = std::cos(phi), sn = std::sin(phi);
  for (int k = 0; k < 3; ++k) e[k] = c * b1[k] + sn * b2[k];
}

// The pair's direction for a group in the boundary layer: horizontal, along the principal axis
// of the group's horizontal velocity covariance (the best one-direction fit of that spread), or
// normal to U's horizontal part where the group has no horizontal spread. Any unit e conserves
// momentum and energy (the cross terms cancel); SPEC 6's random e normal to U comes from Vranic
// et al.'s relativistic pair, which needs equal |p|. Near the ground it gives the two clusters,
// placed at the group's mean height, vertical velocities of about +/- the whole spread, which
// inflates the cascade (docs/validation.md, "Bombardment").
void horizontal_spread_axis(const ClusterStore& s, const Key* g, const Key* h, const double u[3],
                            double e[3]) {
  double cxx = 0.0, cxy = 0.0, cyy = 0.0;
  for (const Key* k = g; k != h; ++k) {
    const std::size_t i = k->slot;
    const double dx = s.vx[i] - u[0], dy = s.vy[i] - u[1];
    cxx += s.weight[i] * dx * dx;
    cxy += s.weight[i] * dx * dy;
    cyy += s.weight[i] * dy * dy;
  }
  e[2] = 0.0;
  if (cxx + cyy > 0.0) {
    const double phi = 0.5 * std::atan2(2.0 * cxy, cxx - cyy);  // eigenvector of the 2x2 block
    e[0] = std::cos(phi);
    e[1] = std::sin(phi);
    return;
  }
  const double uh = std::hypot(u[0], u[1]);
  e[0] = uh > 0.0 ? -u[1] / uh : 1.0;
  e[1] = uh > 0.0 ? u[0] / uh : 0.0;
}

// Merges the group keys[g, h) (n >= 3) into two appended clusters; marks the members removed.
// Vranic et al. 2015 Sec. 2 (WarpX VelocityCoincidenceThinning): two clusters of weight W/2 at
// the weighted centre of mass, velocities U +/- a e, U = sum w v / W, a^2 = sum w |v - U|^2 / W
// (the group's velocity variance, computed about U to avoid cancellation), e a random unit
// vector normal to U (horizontal in the boundary layer: horizontal_spread_axis). Then
// sum w = W, sum w x = W X, sum w v = W U and sum w |v|^2 = W |U|^2 + W a^2, the group's,
// with the cross terms cancelling in the pair.
void merge_group(ClusterStore& s, const Key* g, const Key* h, double time_s, KeyedBits& rng,
                 std::vector<char>& keep) {
  double w_total = 0.0, wx[3] = {0, 0, 0}, wv[3] = {0, 0, 0}, wt[5] = {0, 0, 0, 0, 0};
  for (const Key* k = g; k != h; ++k) {
    const std::size_t i = k->slot;
    const double w = s.weight[i];
    w_total += w;
    wt[0] += w * s.tu[i];  // the air's fluctuation and the flight record: weighted means
    wt[1] += w * s.tv[i];
    wt[2] += w * s.tw[i];
    wt[3] += w * s.flight_s[i];
    wt[4] += w * s.flight_m[i];
    wx[0] += w * s.x[i];
    wx[1] += w * s.y[i];
    wx[2] += w * s.z[i];
    wv[0] += w * s.vx[i];
    wv[1] += w * s.vy[i];
    wv[2] += w * s.vz[i];
    keep[i] = 0;
  }
  const double centre[3] = {wx[0] / w_total, wx[1] / w_total, wx[2] / w_total};
  const double u[3] = {wv[0] / w_total, wv[1] / w_total, wv[2] / w_total};
  double w_var = 0.0;
  for (const Key* k = g; k != h; ++k) {
    const std::size_t i = k->slot;
    const double d0 = s.vx[i] - u[0], d1 = s.vy[i] - u[1], d2 = s.vz[i] - u[2];
    w_var += s.weight[i] * (d0 * d0 + d1 * d1 + d2 * d2);
  }
  const double spread = std::sqrt(std::max(0.0, w_var / w_total));  // a

  // Two draws per group whatever U is (keyed by the group's first, smallest, id).
  boost::random::uniform_real_distribution<double> u01(0.0, 1.0);
  const double r1 = u01(rng), r2 = u01(rng);
  double e[3];
  if (s.state[g->slot] == ClusterState::boundary_layer) {
    horizontal_spread_axis(s, g, h, u, e);
  } else {
    const double speed = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (speed > 0.0) {
      const double n[3] = {u[0] / speed, u[1] / speed, u[2] / speed};
      normal_unit_vector(n, 2.0 * kPi * r1, e);
    } else {  // any unit vector: uniform on the sphere (Archimedes: z uniform on [-1, 1])
      const double z = 2.0 * r1 - 1.0, rho = std::sqrt(std::max(0.0, 1.0 - z * z));
      e[0] = rho * std::cos(2.0 * kPi * r2);
      e[1] = rho * std::sin(2.0 * kPi * r2);
      e[2] = z;
    }
  }

  const std::size_t first = g->slot;
  const double diameter = s.diameter[first], density = s.density[first];
  const ClusterState state = s.state[first];
  const int cls = s.size_class[first];
  for (const double sign : {1.0, -1.0}) {
    const std::size_t j = s.add(centre[0], centre[1], centre[2], diameter, density,
                                0.5 * w_total, state, ClusterOrigin::merged, time_s, cls);
    s.vx[j] = u[0] + sign * spread * e[0];
    s.vy[j] = u[1] + sign * spread * e[1];
    s.vz[j] = u[2] + sign * spread * e[2];
    if (w_total > 0.0) {
      s.tu[j] = wt[0] / w_total;
      s.tv[j] = wt[1] / w_total;
      s.tw[j] = wt[2] / w_total;
      s.flight_s[j] = wt[3] / w_total;
      s.flight_m[j] = wt[4] / w_total;
    }
  }
}

}  // namespace

long count_mergeable(const ClusterStore& s) {
  long n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) n += is_mergeable(s, i) ? 1 : 0;
  return n;
}

namespace {

// A sweep's grid origins, fractions of a cell, keyed by (step, sweep): each sweep moves them,
// so that no cell boundary stays in place and heavy clusters do not accumulate systematically
// at fixed points (WarpX shifts its bins likewise).
std::array<double, 6> grid_shifts(const MergeDraws& draws, int sweep) {
  KeyedBits shifts(draws.run_seed, RandomStream::merging, kNoCluster, draws.step,
                   std::uint64_t(sweep));
  boost::random::uniform_real_distribution<double> u01(0.0, 1.0);
  std::array<double, 6> shift{};
  for (double& f : shift) f = u01(shifts);
  return shift;
}

// The mergeable clusters' keys for a sweep whose cells are `scale` times the settings' size,
// sorted: by grain and state, position cell, velocity cell and id.
void sweep_keys(const ClusterStore& s, const MergeSettings& m, double scale,
                const std::array<double, 6>& shift, double surface_m, std::vector<Key>& keys) {
  const double inv_h = 1.0 / (m.cell_size_m * scale);
  const double inv_b = 1.0 / (m.velocity_bin_mps * scale);
  keys.clear();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!is_mergeable(s, i)) continue;
    const std::int32_t c[6] = {
        cell_of(s.x[i], inv_h, shift[0]),  cell_of(s.y[i], inv_h, shift[1]),
        height_cell(s, i, inv_h, scale, shift[2], surface_m),  cell_of(s.vx[i], inv_b, shift[3]),
        cell_of(s.vy[i], inv_b, shift[4]), cell_of(s.vz[i], inv_b, shift[5])};
    const auto grain_state = std::int32_t(grain_hash(s, i) << 8 | std::uint64_t(s.state[i]));
    keys.push_back(Key{{pack(s.size_class[i], grain_state), pack(c[0], c[1]), pack(c[2], c[3]),
                        pack(c[4], c[5])},
                       s.id[i], i});
  }
  std::sort(keys.begin(), keys.end());
}

// The groups of one cell, keys[c, c_end): runs of 3 or more clusters in one velocity cell and
// of one grain. Diameter and density are one class's in practice; clusters of other bits
// (sorted apart by the grain hash, or split here on a collision) merge apart, as one group
// could not conserve both weight and mass.
void cell_groups(const ClusterStore& s, const std::vector<Key>& keys, std::size_t c,
                 std::size_t c_end, std::vector<Group>& groups) {
  for (std::size_t g = c; g != c_end;) {
    std::size_t g_end = g + 1;
    while (g_end != c_end && keys[g_end].same_velocity_cell(keys[g]) &&
           same_grain(s, keys[g_end].slot, keys[g].slot))
      ++g_end;
    if (g_end - g >= 3) groups.push_back(Group{g, g_end});
    g = g_end;
  }
}

}  // namespace

MergeStatistics merge_clusters(ClusterStore& s, const MergeSettings& m, double time_s,
                               const MergeDraws& draws, double surface_m) {
  MergeStatistics st;
  long live = count_mergeable(s);
  st.clusters_before = live;
  st.clusters_after = live;
  const bool over_budget = live > m.budget;
  const long target = long(kBudgetTarget * double(m.budget));
  // Under budget, only a cell holding more than the cap can merge: none can if all cannot.
  if (!over_budget && live <= m.per_cell_cap) return st;

  std::vector<Key> keys;
  keys.reserve(std::size_t(live));
  std::vector<char> keep;
  for (int sweep = 0; sweep < (over_budget ? kMaxSweeps : 1); ++sweep) {
    if (over_budget && live <= target) break;
    // Cell and bin edges double with each budget sweep.
    sweep_keys(s, m, std::ldexp(1.0, sweep), grid_shifts(draws, sweep), surface_m, keys);
    ++st.passes;

    const std::size_t n_before = s.size();
    keep.assign(n_before, 1);
    const Key* const k0 = keys.data();
    const auto merge = [&](const Group& g) {
      KeyedBits rng(draws.run_seed, RandomStream::merging, k0[g.begin].id, draws.step,
                    std::uint64_t(sweep));
      merge_group(s, k0 + g.begin, k0 + g.end, time_s, rng, keep);
      ++st.groups;
      live -= long(g.size()) - 2;
    };
    // Over budget: groups of every cell, merged largest first until the count is down to the
    // target. Under it: in each cell above the cap, its groups largest first until the cell is
    // down to the cap (or out of groups).
    std::vector<Group> candidates, in_cell;
    for (std::size_t c = 0; c != keys.size();) {
      std::size_t c_end = c + 1;
      while (c_end != keys.size() && keys[c_end].same_cell(keys[c])) ++c_end;
      const long excess = long(c_end - c) - m.per_cell_cap;
      if (over_budget) {
        cell_groups(s, keys, c, c_end, candidates);
      } else if (excess > 0) {
        in_cell.clear();
        cell_groups(s, keys, c, c_end, in_cell);
        largest_first(in_cell);
        long left = excess;
        for (std::size_t k = 0; k < in_cell.size() && left > 0; ++k) {
          merge(in_cell[k]);
          left -= long(in_cell[k].size()) - 2;
        }
      }
      c = c_end;
    }
    if (over_budget) {
      largest_first(candidates);
      for (std::size_t k = 0; k < candidates.size() && live > target; ++k) merge(candidates[k]);
    }
    if (s.size() != n_before) {
      keep.resize(s.size(), 1);  // the merged clusters appended in this sweep stay
      s.compact(keep);
    }
  }
  st.clusters_after = live;
  return st;
}

}  // namespace dustwake::dust
