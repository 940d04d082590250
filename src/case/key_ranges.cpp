// The range of every numeric case key whose range is fixed (not set by another key's value):
// the one declaration that the case parser checks against and the C API's setters quote.
#include "case/key_ranges.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace dustwake {
namespace {

using namespace key_range;

// clang-format off
const std::vector<KeyRange>& table() {
  static const std::vector<KeyRange> t{
    {CaseTable::run, "duration_s", left_open(0, 3600)},
    {CaseTable::run, "seed", closed(0, kInf)},
    {CaseTable::run, "threads", closed(0, 1024)},
    {CaseTable::air, "density_kg_m3", left_open(0, 10)},
    {CaseTable::air, "viscosity_pa_s", left_open(0, 1e-3)},
    {CaseTable::air, "gravity_mps2", closed(0, 100)},
    {CaseTable::air, "wind_mps", closed(-100, 100), any_finite()},
    {CaseTable::airfoil, "lift_slope_per_rad", left_open(0, 10)},
    {CaseTable::airfoil, "zero_lift_deg", closed(-10, 10)},
    {CaseTable::airfoil, "cl_max", left_open(0, 3)},
    {CaseTable::airfoil, "cl_min", right_open(-3, 0)},
    {CaseTable::airfoil, "cd0", closed(0, 0.5)},
    {CaseTable::airfoil, "cd1", closed(-1, 1)},
    {CaseTable::airfoil, "cd2", closed(0, 10)},
    {CaseTable::rotor, "blades", closed(1, 12)},
    {CaseTable::rotor, "radius_m", left_open(0, 100)},
    {CaseTable::rotor, "root_cutout", closed(0, 0.9)},
    {CaseTable::rotor, "twist_deg", closed(-45, 45)},
    {CaseTable::rotor, "rpm", left_open(0, 1e5)},
    {CaseTable::rotor, "hub_velocity_mps", closed(-1000, 1000), any_finite()},
    {CaseTable::rotor, "azimuth0_deg", any_finite()},
    {CaseTable::rotor, "collective_deg", closed(-20, 40)},
    {CaseTable::rotor, "trim_thrust_N", left_open(0, 1e7)},
    {CaseTable::rotor, "collective_ref", closed(0, 1)},
    {CaseTable::rotor, "cyclic_1c_deg", closed(-20, 20)},
    {CaseTable::rotor, "cyclic_1s_deg", closed(-20, 20)},
    {CaseTable::rotor, "stations", closed(10, 100)},
    {CaseTable::wake, "azimuth_step_deg", closed(1, 45)},
    {CaseTable::wake, "turns", left_open(0, 200)},
    {CaseTable::wake, "near_wake_deg", closed(0, 360)},
    {CaseTable::wake, "far_wake_turns", closed(0, 200)},
    {CaseTable::wake, "core_radius_chords", left_open(0, 5)},
    {CaseTable::wake, "squire_delta", closed(1, 1e4)},
    {CaseTable::wake, "rtol", closed(1e-10, 1e-1)},
    {CaseTable::wake, "atol_m", closed(1e-12, 1)},
    {CaseTable::wake, "max_substeps", closed(1, 1e6)},
    {CaseTable::wake, "tree_theta", left_open(0, 1)},
    {CaseTable::ground, "bl_thickness_m", left_open(0, 10)},
    {CaseTable::output, "average_turns", left_open(0, 200)},
    {CaseTable::output, "grid_extent_over_R", left_open(0, 100)},
    {CaseTable::output, "grid_points", closed(3, 1001)},
    {CaseTable::ground_effect, "z_over_R", closed(0.3, 20)},
    {CaseTable::ground_effect, "revolutions", left_open(0, 200)},
    {CaseTable::dust_bed, "size_m", left_open(0, 1e4)},
    {CaseTable::dust_bed, "particles", closed(0, 1e8)},
    {CaseTable::dust_bed, "center_m", any_finite()},
    {CaseTable::dust_bed, "depth_m", left_open(0, 100)},
    {CaseTable::dust_bed, "packing", with_note(left_open(0, 0.74), "0.74 is the densest packing of spheres")},
    {CaseTable::dust_cluster, "position_m", any_finite(), with_note(closed(0, kInf), "the ground is at z = 0")},
    {CaseTable::dust_cluster, "velocity_mps", closed(-1000, 1000), any_finite()},
    {CaseTable::dust_cluster, "diameter_um", closed(0.1, 1e4)},
    {CaseTable::dust_cluster, "density_kg_m3", left_open(0, 2e4)},
    {CaseTable::dust_cluster, "weight", closed(0, 1e30)},
    {CaseTable::dust_bombardment, "rebound_probability_max", closed(0, 1)},
    {CaseTable::dust_bombardment, "rebound_probability_rate_s_per_m", left_open(0, 100)},
    {CaseTable::dust_bombardment, "splash_energy_loss", right_open(0, 1)},
    {CaseTable::dust_bombardment, "splash_momentum_loss", right_open(0, 1)},
    {CaseTable::dust_bombardment, "ejection_speed_ratio", left_open(0, 1000)},
    {CaseTable::dust_bombardment, "ejection_speed_log_sd", closed(0, 3)},
    {CaseTable::dust_bombardment, "ejection_angle_deg", left_open(0, 90)},
    {CaseTable::dust_bombardment, "plastic_pressure_pa", left_open(0, 1e8)},
    {CaseTable::dust_bombardment, "friction", closed(0, 10)},
    {CaseTable::dust_bombardment, "restitution", closed(0, 1)},
    {CaseTable::dust_bombardment, "ejecta_clusters", closed(2, 64)},
    {CaseTable::dust_bombardment, "bed_cell_m", left_open(0, 100)},
    {CaseTable::dust_bombardment, "max_impacts_per_step", closed(1, 1000)},
    {CaseTable::dust_bombardment, "repose_angle_deg", left_open(0, 89)},
    {CaseTable::dust_bombardment, "slump_interval_steps", closed(1, 1e6)},
    {CaseTable::dust_merge, "budget", closed(10, 1e9)},
    {CaseTable::dust_merge, "per_cell_cap", closed(3, 1e9)},
    {CaseTable::dust_merge, "cell_size_m", left_open(0, 1000)},
    {CaseTable::dust_merge, "velocity_bin_mps", left_open(0, 1000)},
    {CaseTable::dust_coupling, "cell_m", left_open(0, 100)},
    {CaseTable::dust_coupling, "saltation_height_m", closed(0, 100)},
    {CaseTable::dust_coupling, "relaxation_s", left_open(0, 100)},
    {CaseTable::dust_coupling, "floor_fraction", closed(0, 1)},
    {CaseTable::dust_flux_gate, "x_m", any_finite()},
    {CaseTable::dust_flux_gate, "r_m", left_open(0, 1e5)},
    {CaseTable::dust_velocity_grid, "refresh_steps", closed(0, 1e6)},
    {CaseTable::dust_velocity_grid, "spacing_m", left_open(0, 100)},
    {CaseTable::dust_velocity_grid, "vertical_spacing_m", left_open(0, 100)},
    {CaseTable::dust_velocity_grid, "half_width_m", left_open(0, 1e5)},
    {CaseTable::dust_size_bin, "diameter_um", closed(0.1, 1e4)},
    {CaseTable::dust_size_bin, "mass_fraction", left_open(0, 1)},
    {CaseTable::dust, "lift_off_coefficient", left_open(0, 1e15)},
    {CaseTable::dust, "flux_interval_s", left_open(0, 3600)},
    {CaseTable::dust, "diameter_um", closed(0.1, 1e4)},
    {CaseTable::dust, "density_kg_m3", left_open(0, 2e4)},
    {CaseTable::dust, "threshold_A", left_open(0, 10)},
    {CaseTable::dust, "cohesion_beta", closed(0, 1)},
    {CaseTable::dust, "domain_half_width_m", left_open(0, 1e5)},
    {CaseTable::dust, "domain_top_m", left_open(0, 1e5)},
    {CaseTable::dust, "output_times_s", closed(0, 3600)},
    {CaseTable::dust, "track_points_m", any_finite()},
    {CaseTable::dust, "events_window_s", closed(0, 1e6)},
    {CaseTable::dust, "events_max_rows", closed(1, 1e9)},
    {CaseTable::dust, "step_interval", closed(1, 1000)},
    {CaseTable::visibility, "eye_offset_m", closed(-1000, 1000), any_finite()},
    {CaseTable::visibility, "eye_m", any_finite(), with_note(closed(0, kInf), "the ground is at z = 0")},
    {CaseTable::visibility, "heading_deg", closed(-360, 360)},
    {CaseTable::visibility, "pitch_deg", closed(-90, 90)},
    {CaseTable::visibility, "fov_horizontal_deg", left_open(0, 360)},
    {CaseTable::visibility, "fov_vertical_deg", left_open(0, 180)},
    {CaseTable::visibility, "columns", closed(1, 4000)},
    {CaseTable::visibility, "rows", closed(1, 4000)},
    {CaseTable::visibility, "cell_m", closed(0.01, 100)},
    {CaseTable::visibility, "extinction_efficiency", closed(0, 10)},
  };
  return t;
}
// clang-format on

struct TablePath {
  CaseTable table;
  const char* path;  ///< as in messages and docs; N stands for an array element's index
};

const TablePath kPaths[] = {
    {CaseTable::run, "run"},
    {CaseTable::air, "air"},
    {CaseTable::airfoil, "rotor.N.airfoil"},
    {CaseTable::rotor, "rotor.N"},
    {CaseTable::wake, "wake"},
    {CaseTable::ground, "ground"},
    {CaseTable::output, "output"},
    {CaseTable::ground_effect, "ground_effect"},
    {CaseTable::dust_bed, "dust.bed"},
    {CaseTable::dust_cluster, "dust.cluster.N"},
    {CaseTable::dust_bombardment, "dust.bombardment"},
    {CaseTable::dust_merge, "dust.merge"},
    {CaseTable::dust_coupling, "dust.coupling"},
    {CaseTable::dust_flux_gate, "dust.flux_gates.N"},
    {CaseTable::dust_velocity_grid, "dust.velocity_grid"},
    {CaseTable::dust_size_bin, "dust.size_bin.N"},
    {CaseTable::dust, "dust"},
    {CaseTable::visibility, "visibility"},
};

}  // namespace

const char* case_table_path(CaseTable t) {
  for (const TablePath& p : kPaths)
    if (p.table == t) return p.path;
  return "";
}

const std::vector<KeyRange>& key_ranges() { return table(); }

const KeyRange* find_key_range(CaseTable t, std::string_view key) {
  for (const KeyRange& r : table())
    if (r.table == t && key == r.key) return &r;
  return nullptr;
}

const KeyRange& case_key_range(std::string_view dotted) {
  for (const KeyRange& r : table())
    if (dotted == std::string(case_table_path(r.table)) + "." + r.key) return r;
  throw std::logic_error("no fixed range for case key '" + std::string(dotted) + "'");
}

std::string key_ranges_markdown() {
  std::ostringstream md;
  md << "# Case key ranges\n\n"
     << "The allowed values of the numeric case keys whose range is fixed, generated from\n"
     << "`src/case/key_ranges.cpp` (the case parser and the C API's setters check against it;\n"
     << "`tests/test_key_ranges.cpp` fails when this page is stale and says how to regenerate it).\n"
     << "A vector's range is each component's; a third component (z) with its own range says so.\n"
     << "Keys whose range depends on another key (`rotor.N.chord_m` below `radius_m`, `rotor.N.hub_m`'s\n"
     << "z above the ground with images, `dust.bed.surface_height_m` below delta,\n"
     << "`dust.velocity_grid.height_m` above delta) are checked where the parser reads them.\n"
     << "Back to [case keys](case_keys.md).\n\n"
     << "| Key | Allowed |\n|---|---|\n";
  const auto text = [](const key_range::Range& r) {
    const bool unbounded = std::isinf(r.lo) && std::isinf(r.hi);
    return unbounded ? "any finite" + (r.note.empty() ? "" : " (" + r.note + ")") : r.describe();
  };
  for (const KeyRange& r : table()) {
    const std::string path = case_table_path(r.table);
    md << "| `" << (path.empty() ? "" : path + ".") << r.key << "` | " << text(r.range);
    if (std::isfinite(r.z.lo) || std::isfinite(r.z.hi)) md << "; z " << text(r.z);
    md << " |\n";
  }
  return md.str();
}

}  // namespace dustwake
