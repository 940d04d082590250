// The free wake of the default case (the Bo105 hovering at z/R = 1) as segments, for the
// direct-kernel tests and the benchmarks: the wake a Simulation seeds at t = 0 (Landgrebe's
// prescribed hover geometry), optionally stepped on, its filaments turned into segments with
// their ground images. The collective is held (8.1 deg, near the trimmed value) so that no
// trim runs. Bound vortex and near-wake sheet are left out (Simulation keeps them inside).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/simulation.hpp"
#include "field/vortex_segments.hpp"

namespace dustwake::testing {

inline Case bo105_case(const std::vector<std::string>& overrides = {}) {
  Case c = parse_case(default_case_text(), overrides, "bo105");
  for (auto& r : c.rotors) {
    r.collective_deg = 8.1;
    r.trim_thrust_N.reset();
  }
  return c;
}

struct Bo105Wake {
  field::VortexSegments segments;
  std::vector<double> markers;  ///< the filament points, x, y, z
};

inline Bo105Wake bo105_wake(const Simulation& sim, bool images = true) {
  Bo105Wake w;
  for (const auto& f : sim.wake_snapshot()) {
    for (std::size_t k = 0; k < f.points.size(); ++k) {
      const auto& p = f.points[k];
      w.markers.insert(w.markers.end(), {p[0], p[1], p[2]});
      if (k + 1 < f.points.size() && k < f.gamma.size()) {
        const auto& q = f.points[k + 1];
        w.segments.add_with_image(field::Vec3(p[0], p[1], p[2]), field::Vec3(q[0], q[1], q[2]),
                                  f.gamma[k], f.core_radius[k], images);
      }
    }
  }
  return w;
}

}  // namespace dustwake::testing
