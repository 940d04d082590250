// When the treecode is worth it, in two stages: by size, whether to build a tree at all
// (tree_may_be_faster), then by the work the built tree counts for the points at hand
// (make_auto_field, tree_field.cpp). All times on one core with the AVX2 loops, theta = 0.3,
// tree build included.
//
// By size. On the synthetic ground-effect wake of tests/helical_wake.hpp (segments
// 0.2-0.3 m long: the kindest case), half the points on the filaments and half at random,
// the direct sum's time over the tree's was
//   segments \ points    30     100    300    1000   3000   10000
//        500           0.57   0.78   0.88   0.94   1.03   1.06
//       1000           0.56   0.81   0.92   1.03   1.35   1.57
//       2000           0.46   0.83   1.06   1.45   1.84   2.43
//       4000           0.41   0.90   1.36   2.18   2.72   3.93
//       8000           0.41   1.08   2.10   3.43   4.90   6.64
//      16000           0.47   1.16   2.33   4.52   8.08   11.1
// so below 2000 segments, 128 points or 2e6 segment-point pairs no tree is built.
//
// By work. The wakes dustwake makes are less kind. The Bo105 wake of the default case
// (6.6e3 segments with images, 15 deg steps) has a median segment 3.9 m long: the ground
// wake spreads to r/R = 3 and the shed segments span tip to root. With 21 turns the median
// is 7.7 m. A cell holding a long segment is big, so most of the wake stays near: at its
// markers the tree was 1.05 times as fast as the direct sum for the default wake, 1.44 for
// a 5 deg wake (1.2e4 segments) and 0.95 for the 21-turn wake (1.3e4). So the automatic field
// counts the exact segment-point pairs (near), multipole-point pairs (far) and segments
// copied into the batches' near lists (gathered), and takes the tree where their cost, in
// direct-sum pairs, is under kTreeCostMargin of the direct sum's. The weights were fitted
// to 24 timed evaluations (those three wakes and the synthetic one, theta 0.3 and 0.5) and
// predict the measured speed-up within 10% where it is between 0.7 and 3. They assume the
// direct sum's loop is vectorised as the tree's are, which it is since issue 6
// (direct_kernel.cpp, the same AVX2 clone of the same kernel): measured then on one core,
// 3.3 ns a pair for the direct sum (2e4 segments, bench/README.md) against the 3.2 ns the
// weights were fitted with, and 3.8 ns a pair for the tree at theta = 0 (near pairs and their
// gathering): within the machine's noise, so the weights stand unrefitted.
#pragma once

#include <cstddef>

namespace dustwake::field {

constexpr std::size_t kTreeMinSegments = 2000;
constexpr std::size_t kTreeMinPoints = 128;
constexpr double kTreeMinPairs = 2e6;

constexpr double kTreeNearPairCost = 1.0;  // in pairs of the direct sum (3.2 ns at AVX2)
constexpr double kTreeFarPairCost = 3.8;
constexpr double kTreeGatherCost = 1.5;
/// The tree is used where it is predicted at least 1.25 times faster, so that its error is
/// always bought with time.
constexpr double kTreeCostMargin = 0.8;

/// False where a tree cannot beat the direct sum for `segments` at `points` (by size).
inline bool tree_may_be_faster(std::size_t segments, std::size_t points) {
  return segments >= kTreeMinSegments && points >= kTreeMinPoints &&
         double(segments) * double(points) >= kTreeMinPairs;
}

}  // namespace dustwake::field
