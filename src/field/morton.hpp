// Morton (Z-order) keys: points to positions on a space-filling curve, for octrees.
//
// A bounding cube is cut into 2^21 cells per axis and the three 21-bit cell indices are
// interleaved bit by bit (Morton 1966; Warren & Salmon 1993, "A parallel hashed oct-tree
// N-body algorithm", use the same keys for their treecode). Sorted by key, the points of
// every octree cell form one contiguous range, and the cell's eight children are the
// sub-ranges whose next three key bits are 0..7: an octree is built by splitting ranges of
// a sorted array, with no pointers and no per-point insertion.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dustwake::field {

/// Levels below the root: 21 bits per axis fill 63 of a 64-bit key.
constexpr int kMortonLevels = 21;

/// Spreads the low 21 bits of v so that bit k moves to bit 3k (the usual magic-number
/// shifts, e.g. Karras 2012, "Maximizing parallelism in the construction of BVHs").
inline std::uint64_t spread_bits_by_3(std::uint64_t v) {
  v &= 0x1fffffULL;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

/// The cube that keys are taken in: the bounding box of a point set, made cubic.
class MortonFrame {
 public:
  /// The frame of n points packed x0, y0, z0, x1, ... (n >= 1).
  MortonFrame(const double* xyz, std::size_t n) {
    std::array<double, 3> lo{xyz[0], xyz[1], xyz[2]}, hi = lo;
    for (std::size_t i = 1; i < n; ++i)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], xyz[3 * i + k]);
        hi[k] = std::max(hi[k], xyz[3 * i + k]);
      }
    double side = 0.0;
    for (int k = 0; k < 3; ++k) side = std::max(side, hi[k] - lo[k]);
    // A zero-size set (one point) still needs a finite scale; any will do.
    if (!(side > 0.0)) side = 1.0;
    lo_ = lo;
    scale_ = double(1 << kMortonLevels) / side;
  }

  std::uint64_t key(double x, double y, double z) const {
    return spread_bits_by_3(cell(x, 0)) << 2 | spread_bits_by_3(cell(y, 1)) << 1 |
           spread_bits_by_3(cell(z, 2));
  }

 private:
  std::uint64_t cell(double x, int axis) const {
    const double c = std::floor((x - lo_[axis]) * scale_);
    constexpr double kLast = double((1 << kMortonLevels) - 1);
    return std::uint64_t(std::clamp(c, 0.0, kLast));  // the far face belongs to the last cell
  }

  std::array<double, 3> lo_{};
  double scale_ = 1.0;
};

/// The octant digit (0..7) of a key at `level` (0 = the root's children).
inline unsigned octant(std::uint64_t key, int level) {
  return unsigned(key >> (3 * (kMortonLevels - 1 - level))) & 7u;
}

/// Splits [begin, end) of sorted `keys`, whose keys agree above `level`, into its non-empty
/// octants at `level`: `ends` receives the end of each in order (the last is `end`).
inline void split_octants(const std::vector<std::uint64_t>& keys, std::size_t begin,
                          std::size_t end, int level, std::vector<std::size_t>& ends) {
  ends.clear();
  std::size_t at = begin;
  while (at < end) {
    const unsigned digit = octant(keys[at], level);
    const auto same = [&](std::uint64_t k) { return octant(k, level) == digit; };
    at = std::size_t(
        std::partition_point(keys.begin() + long(at), keys.begin() + long(end), same) -
        keys.begin());
    ends.push_back(at);
  }
}

}  // namespace dustwake::field
