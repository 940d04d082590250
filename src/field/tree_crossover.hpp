// When the treecode is worth it: the sizes above which make_tree_field beats the direct sum.
//
// Measured on the synthetic ground-effect wake of tests/helical_wake.hpp at theta = 0.3,
// tree build included, half the points on the filaments and half at random, one core
// (2-core figures were the same within the noise of a shared machine). Time of the direct
// sum over the tree:
//   segments \ points    30     100    300    1000   3000   10000
//        500           0.70   0.82   0.83   0.94   1.04   1.13
//       1000           0.64   1.00   0.99   1.18   1.65   1.82
//       2000           0.71   1.04   1.39   1.70   2.29   2.91
//       4000           0.76   1.50   2.33   2.95   3.56   5.06
//       8000           0.94   1.99   3.91   5.78   6.94   8.90
//      16000           0.85   2.23   5.13   8.64   12.2   15.2
// The tree is chosen where it is at least about 1.5 times faster, so that its small error
// (RMS ~5e-4 relative at the default theta) always buys time: at 2000 segments or more, 64
// points or more (a batch or two cannot pay for the build) and 1e6 segment-point pairs or
// more (where the direct sum takes more than about 10 ms on one core).
#pragma once

#include <cstddef>

namespace dustwake::field {

constexpr std::size_t kTreeMinSegments = 2000;
constexpr std::size_t kTreeMinPoints = 64;
constexpr double kTreeMinPairs = 1e6;

/// True where the tree field is the faster way to evaluate `segments` at `points`.
inline bool tree_is_faster(std::size_t segments, std::size_t points) {
  return segments >= kTreeMinSegments && points >= kTreeMinPoints &&
         double(segments) * double(points) >= kTreeMinPairs;
}

}  // namespace dustwake::field
