// The free wake of the default case (the Bo105 hovering at z/R = 1) as segments, for the
// direct-kernel tests and the benchmarks: the wake a Simulation seeds at t = 0 (Landgrebe's
// prescribed hover geometry), optionally stepped on, its filaments turned into segments with
// their ground images. The collective is held (8.1 deg, near the trimmed value) so that no
// trim runs. Bound vortex and near-wake sheet are left out (Simulation keeps them inside).
#pragma once

#include <cstddef>
#include <sstream>
#include <string_view>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "dustwake/case.hpp"
#include "dustwake/simulation.hpp"
#include "case/presets.hpp"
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

/// The default case's text under `preset`: "full" is the text as it is; otherwise the keys
/// the preset covers are taken out of it (the default case writes wake.azimuth_step_deg and
/// wake.turns itself, and a written key wins over a preset) and `preset = "..."` is set, so
/// the preset's values stand. examples/bo105_hige_realtime.toml is this text for "realtime"
/// (tests/test_presets.cpp checks that they agree).
inline std::string bo105_preset_text(const std::string& preset) {
  if (preset == "full") return default_case_text();
  toml::table doc = toml::parse(std::string_view(default_case_text()), std::string_view("bo105"));
  for (const PresetKey& k : preset_keys(preset)) {
    const auto dot = k.key.rfind('.');
    if (toml::table* t = doc.at_path(k.key.substr(0, dot)).as_table()) t->erase(k.key.substr(dot + 1));
  }
  doc.insert_or_assign("preset", preset);
  std::ostringstream os;
  os << doc;
  return os.str();
}

/// bo105_case() of bo105_preset_text(preset).
inline Case bo105_preset_case(const std::string& preset,
                              const std::vector<std::string>& overrides = {}) {
  Case c = parse_case(bo105_preset_text(preset), overrides, "bo105-" + preset);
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
