// Valid key names per case table, and the walk that finds an unknown key with a suggestion.
#include "case/key_schema.hpp"

#include <algorithm>

#include "case/nearest_name.hpp"

namespace dustwake {
namespace {

/// A sub-table reachable from a table: `[name]`, or `[[name]]` when `array` is set.
struct Child {
  const char* key;
  CaseTable table;
  bool array;
};

std::vector<Child> children_of(CaseTable table) {
  switch (table) {
    case CaseTable::root:
      return {{"run", CaseTable::run, false},       {"air", CaseTable::air, false},
              {"rotor", CaseTable::rotor, true},    {"wake", CaseTable::wake, false},
              {"ground", CaseTable::ground, false}, {"output", CaseTable::output, false},
              {"ground_effect", CaseTable::ground_effect, false},
              {"dust", CaseTable::dust, false},
              {"visibility", CaseTable::visibility, false}};
    case CaseTable::rotor:
      return {{"airfoil", CaseTable::airfoil, false}};
    case CaseTable::dust:
      return {{"bed", CaseTable::dust_bed, false},
              {"size_bin", CaseTable::dust_size_bin, true},
              {"cluster", CaseTable::dust_cluster, true},
              {"bombardment", CaseTable::dust_bombardment, false},
              {"merge", CaseTable::dust_merge, false},
              {"velocity_grid", CaseTable::dust_velocity_grid, false},
              {"coupling", CaseTable::dust_coupling, false},
              {"flux_gates", CaseTable::dust_flux_gate, true}};
    default:
      return {};
  }
}

std::optional<UnknownKey> check_table(const toml::table& tbl, CaseTable kind,
                                      const std::string& prefix) {
  const std::vector<std::string>& keys = case_table_keys(kind);
  for (const auto& [k, node] : tbl) {
    const std::string name(k.str());
    if (std::find(keys.begin(), keys.end(), name) == keys.end())
      return UnknownKey{prefix + name, prefix + nearest_name(name, keys), &node};
  }
  for (const Child& child : children_of(kind)) {
    const toml::node* node = tbl.get(child.key);
    if (!node) continue;
    const std::string child_prefix = prefix + child.key + ".";
    if (const toml::table* sub = node->as_table(); sub && !child.array) {
      if (auto unknown = check_table(*sub, child.table, child_prefix)) return unknown;
    } else if (const toml::array* arr = node->as_array(); arr && child.array) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const toml::table* element = arr->get(i)->as_table();
        if (!element) continue;
        const std::string element_prefix = child_prefix + std::to_string(i) + ".";
        if (auto unknown = check_table(*element, child.table, element_prefix)) return unknown;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

const std::vector<std::string>& case_table_keys(CaseTable table) {
  static const std::vector<std::string> root{"preset", "run",    "air",
                                             "rotor",  "wake",   "ground",
                                             "output", "ground_effect", "dust",
                                             "visibility"};
  static const std::vector<std::string> run{"duration_s", "seed", "threads"};
  static const std::vector<std::string> air{"density_kg_m3", "viscosity_pa_s", "gravity_mps2",
                                            "wind_mps"};
  static const std::vector<std::string> rotor{
      "name",         "blades",           "radius_m",     "chord_m",        "root_cutout",
      "twist_deg",    "rpm",              "rotation",     "hub_m",          "hub_velocity_mps",
      "azimuth0_deg", "collective_deg",   "trim_thrust_N", "collective_ref", "cyclic_1c_deg",
      "cyclic_1s_deg", "stations",        "airfoil"};
  static const std::vector<std::string> airfoil{"lift_slope_per_rad", "zero_lift_deg", "cl_max",
                                                "cl_min", "cd0", "cd1", "cd2"};
  static const std::vector<std::string> wake{"azimuth_step_deg",   "turns",        "trailed",
                                             "core_radius_chords", "squire_delta", "rtol",
                                             "atol_m", "max_substeps", "start", "near_wake_deg",
                                             "velocity", "tree_theta", "far_wake_turns",
                                             "ground_jet"};
  static const std::vector<std::string> ground{"images", "bl_thickness_m"};
  static const std::vector<std::string> output{"average_turns", "grid_extent_over_R",
                                               "grid_points", "wake_snapshot",
                                               "spec_table"};
  static const std::vector<std::string> ground_effect{"z_over_R", "revolutions"};
  static const std::vector<std::string> dust{
      "diameter_um",   "size_bin",      "density_kg_m3",       "drag",
      "turbulence",    "turbulence_model", "threshold_A",   "cohesion_beta",       "bed",
      "cluster",       "domain_top_m",  "domain_half_width_m", "output_times_s",
      "track_points_m", "bombardment",   "merge",         "events_window_s",
      "events_max_rows", "velocity_grid", "step_interval",
      "coupling", "lift_off", "lift_off_coefficient",
      "flux_gates",    "flux_interval_s"};
  static const std::vector<std::string> dust_bombardment{
      "mode",            "plastic_pressure_pa", "friction",   "restitution",
      "spawning",        "ejecta_clusters",     "bed_cell_m", "max_impacts_per_step",
      "repose_angle_deg", "slump_interval_steps",
      // issue 22: the splash model, the paper's open points, the energy splash
      "splash", "impactor", "stopped_impactor", "ejecta_rounding", "rebound_probability_max",
      "rebound_probability_rate_s_per_m", "splash_energy_loss", "splash_momentum_loss",
      "ejection_speed_ratio", "ejection_speed_log_sd", "ejection_angle_deg"};
  static const std::vector<std::string> dust_merge{"budget", "per_cell_cap", "cell_size_m",
                                                   "velocity_bin_mps"};
  static const std::vector<std::string> dust_coupling{"cell_m", "saltation_height_m",
                                                      "relaxation_s", "floor_fraction"};
  static const std::vector<std::string> dust_velocity_grid{
      "refresh_steps", "spacing_m", "vertical_spacing_m", "height_m", "half_width_m"};
  static const std::vector<std::string> dust_bed{"size_m",  "particles", "center_m",
                                                 "weights", "depth_m",   "packing",
                                                 "surface_height_m"};
  static const std::vector<std::string> dust_size_bin{"diameter_um", "mass_fraction"};
  static const std::vector<std::string> dust_cluster{"position_m", "velocity_mps", "diameter_um",
                                                     "density_kg_m3", "weight"};
  static const std::vector<std::string> dust_flux_gate{"x_m", "r_m"};
  static const std::vector<std::string> visibility{
      "enabled",          "eye_offset_m", "eye_m",   "heading_deg",
      "pitch_deg",        "fov_horizontal_deg",      "fov_vertical_deg",
      "columns",          "rows",         "cell_m",  "extinction_efficiency"};
  switch (table) {
    case CaseTable::root: return root;
    case CaseTable::run: return run;
    case CaseTable::air: return air;
    case CaseTable::rotor: return rotor;
    case CaseTable::airfoil: return airfoil;
    case CaseTable::wake: return wake;
    case CaseTable::ground: return ground;
    case CaseTable::output: return output;
    case CaseTable::ground_effect: return ground_effect;
    case CaseTable::dust: return dust;
    case CaseTable::dust_bed: return dust_bed;
    case CaseTable::dust_size_bin: return dust_size_bin;
    case CaseTable::dust_cluster: return dust_cluster;
    case CaseTable::dust_bombardment: return dust_bombardment;
    case CaseTable::dust_merge: return dust_merge;
    case CaseTable::dust_velocity_grid: return dust_velocity_grid;
    case CaseTable::visibility: return visibility;
    case CaseTable::dust_coupling: return dust_coupling;
    case CaseTable::dust_flux_gate: return dust_flux_gate;
  }
  return root;  // unreachable: every enumerator is handled above
}

std::optional<UnknownKey> find_unknown_key(const toml::table& root) {
  return check_table(root, CaseTable::root, "");
}

}  // namespace dustwake
