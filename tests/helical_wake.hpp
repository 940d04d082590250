// A synthetic rotor wake in ground effect for the tree-field tests and benchmarks: tip and
// root vortex helices that descend from a Bo105-size rotor (R = 4.912 m, hub at z/R = 1,
// four blades) and spread out over the ground, jittered at random, with their images in
// z = 0 and cores growing with age from 0.03 m to 0.3 m (the range of the real wake, whose
// cores grow by Squire's law and are floored at half a chord near the blades).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "field/segment_kernel.hpp"
#include "field/vortex_segments.hpp"

namespace dustwake::testing {

struct HelicalWake {
  field::VortexSegments segments;
  std::vector<double> nodes;  ///< the filament marker points (above the ground), x, y, z
};

/// About `segments` segments in all (images included), seeded by `seed`.
inline HelicalWake helical_wake(std::size_t segments, unsigned seed) {
  constexpr double R = 4.912, hub = 4.912;
  constexpr int blades = 4, filaments = 2 * blades;  // one tip and one root vortex per blade
  constexpr double turns = 8.0;
  const std::size_t per_filament = std::max<std::size_t>(segments / (2 * filaments), 2);
  const double span = 2 * field::kPi * turns;
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0.0, 0.03);
  std::uniform_real_distribution<double> strength(0.9, 1.1);
  HelicalWake w;
  w.segments.reserve(2 * filaments * per_filament);
  for (int f = 0; f < filaments; ++f) {
    const bool tip = f < blades;
    const double gamma = (tip ? 12.0 : -6.0) * strength(rng);
    const double psi0 = 2 * field::kPi * (f % blades) / blades;
    field::Vec3 previous;
    for (std::size_t k = 0; k <= per_filament; ++k) {
      const double age = span * double(k) / double(per_filament);  // wake age, rad
      // Descends (faster after the first blade passage), contracts, then spreads over the
      // ground as the height falls toward 0.1 R.
      const double z = 0.1 * R + (hub - 0.1 * R) * std::exp(-age / (2 * field::kPi * 1.5));
      const double r0 = (tip ? 0.78 : 0.25) * R;
      const double r = r0 * std::sqrt(hub / (z + 0.3 * hub)) * (tip ? 0.9 : 1.0) *
                       (1.0 + 0.08 * age / (2 * field::kPi));
      const field::Vec3 p(r * std::cos(psi0 + age) + jitter(rng),
                          r * std::sin(psi0 + age) + jitter(rng), z + jitter(rng));
      if (k > 0) {
        const double rc = 0.03 + 0.27 * age / span;
        w.segments.add_with_image(previous, p, gamma, rc, true);
      }
      w.nodes.insert(w.nodes.end(), {p.x(), p.y(), p.z()});
      previous = p;
    }
  }
  return w;
}

/// n points drawn uniformly in the box around the wake, above the ground (z in [0.02, 1.5] R).
inline std::vector<double> random_targets(std::size_t n, unsigned seed) {
  constexpr double R = 4.912;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-2.5 * R, 2.5 * R), z(0.02 * R, 1.5 * R);
  std::vector<double> p(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    p[3 * i] = xy(rng);
    p[3 * i + 1] = xy(rng);
    p[3 * i + 2] = z(rng);
  }
  return p;
}

/// ||a - b|| / ||b|| over all components of all points.
inline double rms_relative_error(const std::vector<double>& a, const std::vector<double>& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    num += (a[i] - b[i]) * (a[i] - b[i]);
    den += b[i] * b[i];
  }
  return std::sqrt(num / den);
}

}  // namespace dustwake::testing
