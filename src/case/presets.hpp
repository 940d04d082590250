// The top-level key `preset`: a named set of defaults for other keys (issue 6, item 4).
//
// "full" (the default) changes nothing: every key keeps its own default. "realtime" gives the
// keys listed in preset_keys("realtime") the values there, wherever the case (or an override)
// does not set them itself: an explicit key always wins. The values and the measurements that
// chose them are in README.md ("Presets") and bench/README.md.
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

namespace dustwake {

/// One key a preset sets: its dotted name and its value as TOML text.
struct PresetKey {
  std::string key;    ///< e.g. "wake.azimuth_step_deg"
  std::string value;  ///< e.g. "30.0"
};

/// The valid values of `preset`, in the order error messages list them.
const std::vector<std::string>& preset_names();

/// The keys `name` sets (empty for "full"). Throws std::invalid_argument for an unknown name.
const std::vector<PresetKey>& preset_keys(const std::string& name);

/// Inserts into `root` every key of preset `name` that `root` does not hold. Keys under
/// `dust.` are inserted only when the case has a [dust] table (a preset does not add dust),
/// and those under `dust.velocity_grid.` only when the grid has a square to cover (a
/// dust.bed, or dust.velocity_grid.half_width_m given). Inserted values carry the source name
/// "preset 'name'", so a later validation error says where the value came from.
void apply_preset(toml::table& root, const std::string& name);

}  // namespace dustwake
