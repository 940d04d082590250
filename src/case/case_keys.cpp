// The table of case keys: each key's one declaration (see case_keys.hpp).
#include "case/case_keys.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace dustwake {
namespace {

using namespace key_range;

CaseKey numeric(CaseTable t, const char* key, KeyType type, const char* unit, Range range,
                Range z = any_finite()) {
  return {t, key, type, unit, std::move(range), std::move(z), {}, CaseTable::root, false};
}
CaseKey number(CaseTable t, const char* key, const char* unit, Range r) {
  return numeric(t, key, KeyType::number, unit, r);
}
CaseKey integer(CaseTable t, const char* key, const char* unit, Range r) {
  return numeric(t, key, KeyType::integer, unit, r);
}
CaseKey vec2(CaseTable t, const char* key, const char* unit, Range r) {
  return numeric(t, key, KeyType::vec2, unit, r);
}
CaseKey vec3(CaseTable t, const char* key, const char* unit, Range each, Range z) {
  return numeric(t, key, KeyType::vec3, unit, each, z);
}
CaseKey list(CaseTable t, const char* key, const char* unit, Range r) {
  return numeric(t, key, KeyType::list, unit, r);
}
CaseKey vec2_list(CaseTable t, const char* key, const char* unit, Range r) {
  return numeric(t, key, KeyType::vec2_list, unit, r);
}
CaseKey depends(CaseTable t, const char* key, const char* unit, KeyType type) {
  CaseKey k = numeric(t, key, type, unit, any_finite());
  k.depends = true;
  return k;
}
CaseKey flag(CaseTable t, const char* key) { return numeric(t, key, KeyType::boolean, "", {}); }
CaseKey text(CaseTable t, const char* key) { return numeric(t, key, KeyType::text, "", {}); }
CaseKey choice(CaseTable t, const char* key, std::vector<std::string> options) {
  CaseKey k = numeric(t, key, KeyType::choice, "", {});
  k.choices = std::move(options);
  return k;
}
CaseKey table(CaseTable t, const char* key, CaseTable child) {
  CaseKey k = numeric(t, key, KeyType::table, "", {});
  k.child = child;
  return k;
}
CaseKey table_array(CaseTable t, const char* key, CaseTable child) {
  CaseKey k = table(t, key, child);
  k.type = KeyType::table_array;
  return k;
}

// A data table, one line per key (hence its length).
// clang-format off
const std::vector<CaseKey>& all_keys() {
  static const std::vector<CaseKey> t{
      // [top level]
      choice(CaseTable::root, "preset", {"full", "realtime"}),
      table(CaseTable::root, "run", CaseTable::run),
      table(CaseTable::root, "air", CaseTable::air),
      table_array(CaseTable::root, "rotor", CaseTable::rotor),
      table(CaseTable::root, "wake", CaseTable::wake),
      table(CaseTable::root, "ground", CaseTable::ground),
      table(CaseTable::root, "output", CaseTable::output),
      table(CaseTable::root, "ground_effect", CaseTable::ground_effect),
      table(CaseTable::root, "dust", CaseTable::dust),
      table(CaseTable::root, "visibility", CaseTable::visibility),
      // [run]
      number(CaseTable::run, "duration_s", "s", left_open(0, 3600)),
      integer(CaseTable::run, "seed", "", closed(0, kInf)),
      integer(CaseTable::run, "threads", "", closed(0, 1024)),
      // [air]
      number(CaseTable::air, "density_kg_m3", "kg/m^3", left_open(0, 10)),
      number(CaseTable::air, "viscosity_pa_s", "Pa s", left_open(0, 1e-3)),
      number(CaseTable::air, "gravity_mps2", "m/s^2", closed(0, 100)),
      vec3(CaseTable::air, "wind_mps", "m/s", closed(-100, 100), any_finite()),
      // [rotor.N]
      text(CaseTable::rotor, "name"),
      integer(CaseTable::rotor, "blades", "", closed(1, 12)),
      number(CaseTable::rotor, "radius_m", "m", left_open(0, 100)),
      depends(CaseTable::rotor, "chord_m", "m", KeyType::number),
      number(CaseTable::rotor, "root_cutout", "R", closed(0, 0.9)),
      number(CaseTable::rotor, "twist_deg", "deg", closed(-45, 45)),
      number(CaseTable::rotor, "rpm", "rev/min", left_open(0, 1e5)),
      choice(CaseTable::rotor, "rotation", {"ccw", "cw"}),
      depends(CaseTable::rotor, "hub_m", "m", KeyType::vec3),
      vec3(CaseTable::rotor, "hub_velocity_mps", "m/s", closed(-1000, 1000), any_finite()),
      number(CaseTable::rotor, "azimuth0_deg", "deg", any_finite()),
      number(CaseTable::rotor, "collective_deg", "deg", closed(-20, 40)),
      number(CaseTable::rotor, "trim_thrust_N", "N", left_open(0, 1e7)),
      number(CaseTable::rotor, "collective_ref", "R", closed(0, 1)),
      number(CaseTable::rotor, "cyclic_1c_deg", "deg", closed(-20, 20)),
      number(CaseTable::rotor, "cyclic_1s_deg", "deg", closed(-20, 20)),
      integer(CaseTable::rotor, "stations", "", closed(10, 100)),
      table(CaseTable::rotor, "airfoil", CaseTable::airfoil),
      // [rotor.N.airfoil]
      number(CaseTable::airfoil, "lift_slope_per_rad", "1/rad", left_open(0, 10)),
      number(CaseTable::airfoil, "zero_lift_deg", "deg", closed(-10, 10)),
      number(CaseTable::airfoil, "cl_max", "", left_open(0, 3)),
      number(CaseTable::airfoil, "cl_min", "", right_open(-3, 0)),
      number(CaseTable::airfoil, "cd0", "", closed(0, 0.5)),
      number(CaseTable::airfoil, "cd1", "", closed(-1, 1)),
      number(CaseTable::airfoil, "cd2", "", closed(0, 10)),
      // [wake]
      number(CaseTable::wake, "azimuth_step_deg", "deg", closed(1, 45)),
      number(CaseTable::wake, "turns", "rotor turns", left_open(0, 200)),
      choice(CaseTable::wake, "trailed", {"tip_root", "full_sheet"}),
      number(CaseTable::wake, "core_radius_chords", "chords", left_open(0, 5)),
      number(CaseTable::wake, "squire_delta", "", closed(1, 1e4)),
      number(CaseTable::wake, "rtol", "", closed(1e-10, 1e-1)),
      number(CaseTable::wake, "atol_m", "m", closed(1e-12, 1)),
      integer(CaseTable::wake, "max_substeps", "", closed(1, 1e6)),
      choice(CaseTable::wake, "start", {"prescribed", "impulsive"}),
      number(CaseTable::wake, "near_wake_deg", "deg", closed(0, 360)),
      choice(CaseTable::wake, "velocity", {"direct", "tree", "auto"}),
      number(CaseTable::wake, "tree_theta", "", left_open(0, 1)),
      number(CaseTable::wake, "far_wake_turns", "rotor turns", closed(0, 200)),
      flag(CaseTable::wake, "ground_jet"),
      // [ground]
      flag(CaseTable::ground, "images"),
      number(CaseTable::ground, "bl_thickness_m", "m", left_open(0, 10)),
      // [output]
      number(CaseTable::output, "average_turns", "rotor turns", left_open(0, 200)),
      number(CaseTable::output, "grid_extent_over_R", "R", left_open(0, 100)),
      integer(CaseTable::output, "grid_points", "", closed(3, 1001)),
      flag(CaseTable::output, "wake_snapshot"),
      flag(CaseTable::output, "spec_table"),
      // [ground_effect]
      list(CaseTable::ground_effect, "z_over_R", "R", closed(0.3, 20)),
      number(CaseTable::ground_effect, "revolutions", "rotor turns", left_open(0, 200)),
      // [dust]
      number(CaseTable::dust, "diameter_um", "um", closed(0.1, 1e4)),
      table_array(CaseTable::dust, "size_bin", CaseTable::dust_size_bin),
      number(CaseTable::dust, "density_kg_m3", "kg/m^3", left_open(0, 2e4)),
      choice(CaseTable::dust, "drag", {"schiller_naumann", "stokes"}),
      flag(CaseTable::dust, "turbulence"),
      choice(CaseTable::dust, "turbulence_model", {"langevin", "paper"}),
      number(CaseTable::dust, "threshold_A", "", left_open(0, 10)),
      number(CaseTable::dust, "cohesion_beta", "kg/s^2", closed(0, 1)),
      table(CaseTable::dust, "bed", CaseTable::dust_bed),
      table_array(CaseTable::dust, "cluster", CaseTable::dust_cluster),
      number(CaseTable::dust, "domain_top_m", "m", left_open(0, 1e5)),
      number(CaseTable::dust, "domain_half_width_m", "m", left_open(0, 1e5)),
      list(CaseTable::dust, "output_times_s", "s", closed(0, 3600)),
      vec2_list(CaseTable::dust, "track_points_m", "m", any_finite()),
      table(CaseTable::dust, "bombardment", CaseTable::dust_bombardment),
      table(CaseTable::dust, "merge", CaseTable::dust_merge),
      vec2(CaseTable::dust, "events_window_s", "s", closed(0, 1e6)),
      integer(CaseTable::dust, "events_max_rows", "rows", closed(1, 1e9)),
      table(CaseTable::dust, "velocity_grid", CaseTable::dust_velocity_grid),
      integer(CaseTable::dust, "step_interval", "wake steps", closed(1, 1000)),
      table(CaseTable::dust, "coupling", CaseTable::dust_coupling),
      choice(CaseTable::dust, "lift_off", {"threshold", "rate"}),
      number(CaseTable::dust, "lift_off_coefficient", "grains/(N s)", left_open(0, 1e15)),
      table_array(CaseTable::dust, "flux_gates", CaseTable::dust_flux_gate),
      number(CaseTable::dust, "flux_interval_s", "s", left_open(0, 3600)),
      // [dust.bombardment]
      choice(CaseTable::dust_bombardment, "mode", {"particle", "cluster"}),
      number(CaseTable::dust_bombardment, "plastic_pressure_pa", "Pa", left_open(0, 1e8)),
      number(CaseTable::dust_bombardment, "friction", "", closed(0, 10)),
      number(CaseTable::dust_bombardment, "restitution", "", closed(0, 1)),
      choice(CaseTable::dust_bombardment, "spawning", {"sigma_points", "sampled"}),
      integer(CaseTable::dust_bombardment, "ejecta_clusters", "clusters", closed(2, 64)),
      number(CaseTable::dust_bombardment, "bed_cell_m", "m", left_open(0, 100)),
      integer(CaseTable::dust_bombardment, "max_impacts_per_step", "", closed(1, 1000)),
      number(CaseTable::dust_bombardment, "repose_angle_deg", "deg", left_open(0, 89)),
      integer(CaseTable::dust_bombardment, "slump_interval_steps", "dust steps", closed(1, 1e6)),
      choice(CaseTable::dust_bombardment, "splash", {"paper", "energy"}),
      choice(CaseTable::dust_bombardment, "impactor", {"shares", "rebounds"}),
      choice(CaseTable::dust_bombardment, "stopped_impactor", {"surface", "bed"}),
      choice(CaseTable::dust_bombardment, "ejecta_rounding", {"stochastic", "truncate"}),
      number(CaseTable::dust_bombardment, "rebound_probability_max", "", closed(0, 1)),
      number(CaseTable::dust_bombardment, "rebound_probability_rate_s_per_m", "s/m", left_open(0, 100)),
      number(CaseTable::dust_bombardment, "splash_energy_loss", "", right_open(0, 1)),
      number(CaseTable::dust_bombardment, "splash_momentum_loss", "", right_open(0, 1)),
      number(CaseTable::dust_bombardment, "ejection_speed_ratio", "sqrt(g d)", left_open(0, 1000)),
      number(CaseTable::dust_bombardment, "ejection_speed_log_sd", "", closed(0, 3)),
      number(CaseTable::dust_bombardment, "ejection_angle_deg", "deg", left_open(0, 90)),
      // [dust.merge]
      integer(CaseTable::dust_merge, "budget", "clusters", closed(10, 1e9)),
      integer(CaseTable::dust_merge, "per_cell_cap", "clusters", closed(3, 1e9)),
      number(CaseTable::dust_merge, "cell_size_m", "m", left_open(0, 1000)),
      number(CaseTable::dust_merge, "velocity_bin_mps", "m/s", left_open(0, 1000)),
      // [dust.coupling]
      number(CaseTable::dust_coupling, "cell_m", "m", left_open(0, 100)),
      number(CaseTable::dust_coupling, "saltation_height_m", "m", closed(0, 100)),
      number(CaseTable::dust_coupling, "relaxation_s", "s", left_open(0, 100)),
      number(CaseTable::dust_coupling, "floor_fraction", "", closed(0, 1)),
      // [dust.velocity_grid]
      integer(CaseTable::dust_velocity_grid, "refresh_steps", "wake steps", closed(0, 1e6)),
      number(CaseTable::dust_velocity_grid, "spacing_m", "m", left_open(0, 100)),
      number(CaseTable::dust_velocity_grid, "vertical_spacing_m", "m", left_open(0, 100)),
      depends(CaseTable::dust_velocity_grid, "height_m", "m", KeyType::number),
      number(CaseTable::dust_velocity_grid, "half_width_m", "m", left_open(0, 1e5)),
      // [dust.bed]
      number(CaseTable::dust_bed, "size_m", "m", left_open(0, 1e4)),
      integer(CaseTable::dust_bed, "particles", "clusters per size class", closed(0, 1e8)),
      vec2(CaseTable::dust_bed, "center_m", "m", any_finite()),
      choice(CaseTable::dust_bed, "weights", {"unit", "mass"}),
      number(CaseTable::dust_bed, "depth_m", "m", left_open(0, 100)),
      number(CaseTable::dust_bed, "packing", "", with_note(left_open(0, 0.74), "0.74 is the densest packing of spheres")),
      depends(CaseTable::dust_bed, "surface_height_m", "m", KeyType::number),
      // [dust.size_bin.N]
      number(CaseTable::dust_size_bin, "diameter_um", "um", closed(0.1, 1e4)),
      number(CaseTable::dust_size_bin, "mass_fraction", "", left_open(0, 1)),
      // [dust.cluster.N]
      vec3(CaseTable::dust_cluster, "position_m", "m", any_finite(), with_note(closed(0, kInf), "the ground is at z = 0")),
      vec3(CaseTable::dust_cluster, "velocity_mps", "m/s", closed(-1000, 1000), any_finite()),
      number(CaseTable::dust_cluster, "diameter_um", "um", closed(0.1, 1e4)),
      number(CaseTable::dust_cluster, "density_kg_m3", "kg/m^3", left_open(0, 2e4)),
      number(CaseTable::dust_cluster, "weight", "grains", closed(0, 1e30)),
      // [dust.flux_gates.N]
      number(CaseTable::dust_flux_gate, "x_m", "m", any_finite()),
      number(CaseTable::dust_flux_gate, "r_m", "m", left_open(0, 1e5)),
      // [visibility]
      flag(CaseTable::visibility, "enabled"),
      vec3(CaseTable::visibility, "eye_offset_m", "m", closed(-1000, 1000), any_finite()),
      vec3(CaseTable::visibility, "eye_m", "m", any_finite(), with_note(closed(0, kInf), "the ground is at z = 0")),
      number(CaseTable::visibility, "heading_deg", "deg", closed(-360, 360)),
      number(CaseTable::visibility, "pitch_deg", "deg", closed(-90, 90)),
      number(CaseTable::visibility, "fov_horizontal_deg", "deg", left_open(0, 360)),
      number(CaseTable::visibility, "fov_vertical_deg", "deg", left_open(0, 180)),
      integer(CaseTable::visibility, "columns", "pixels", closed(1, 4000)),
      integer(CaseTable::visibility, "rows", "pixels", closed(1, 4000)),
      number(CaseTable::visibility, "cell_m", "m", closed(0.01, 100)),
      number(CaseTable::visibility, "extinction_efficiency", "", closed(0, 10)),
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
    {CaseTable::root, ""},
};

/// A range as the docs table writes it: "in (0, 3600]", "any finite".
std::string allowed(const Range& r) {
  const bool unbounded = std::isinf(r.lo) && std::isinf(r.hi);
  return unbounded ? "any finite" + (r.note.empty() ? "" : " (" + r.note + ")") : r.describe();
}

std::string allowed(const CaseKey& k) {
  switch (k.type) {
    case KeyType::number: case KeyType::integer: case KeyType::vec2: case KeyType::vec3:
    case KeyType::list: case KeyType::vec2_list: {
      if (k.depends) return "set by another key (see case_keys.md)";
      std::string s = allowed(k.range);
      if (std::isfinite(k.z.lo) || std::isfinite(k.z.hi)) s += "; z " + allowed(k.z);
      return s;
    }
    case KeyType::choice: {
      std::string s;
      for (std::size_t i = 0; i < k.choices.size(); ++i)
        s += (i ? ", " : "") + std::string("\"") + k.choices[i] + "\"";
      return s;
    }
    case KeyType::table: case KeyType::table_array: {
      std::string path = case_table_path(k.child);
      if (k.type == KeyType::table_array) path = "[" + path.substr(0, path.size() - 2) + "]";
      return "`[" + path + "]`";  // an array's path ends in ".N"
    }
    default:
      return "";
  }
}

}  // namespace

const std::vector<CaseKey>& case_keys() { return all_keys(); }

const CaseKey* find_case_key(CaseTable t, std::string_view key) {
  for (const CaseKey& k : all_keys())
    if (k.table == t && key == k.key) return &k;
  return nullptr;
}

const char* case_table_path(CaseTable t) {
  for (const TablePath& p : kPaths)
    if (p.table == t) return p.path;
  return "";
}

const CaseKey& case_key(std::string_view dotted) {
  for (const CaseKey& k : all_keys()) {
    const std::string path = case_table_path(k.table);
    if (dotted == (path.empty() ? std::string() : path + ".") + k.key) return k;
  }
  throw std::logic_error("no case key '" + std::string(dotted) + "'");
}

const char* key_type_name(KeyType type) {
  switch (type) {
    case KeyType::number: return "number";
    case KeyType::integer: return "integer";
    case KeyType::boolean: return "boolean";
    case KeyType::text: return "string";
    case KeyType::choice: return "choice";
    case KeyType::vec2: return "[x, y]";
    case KeyType::vec3: return "[x, y, z]";
    case KeyType::list: return "array of numbers";
    case KeyType::vec2_list: return "array of [x, y]";
    case KeyType::table: return "table";
    case KeyType::table_array: return "array of tables";
  }
  return "";
}

std::string case_key_table_markdown() {
  std::ostringstream md;
  md << "# Case key table\n\n"
     << "Every key of a case file with its type and allowed values, generated from the keys'\n"
     << "one declaration, `src/case/case_keys.cpp` (the unknown-key check, its \"did you mean\",\n"
     << "the parser's range and type checks and the C API's setters come from it;\n"
     << "`tests/test_case_keys.cpp` fails when this page is stale and says how to regenerate\n"
     << "it). Unit R is the rotor radius; an empty unit is a count or a pure number. A\n"
     << "vector's range is each component's; a third component (z) with its own range says so.\n"
     << "Defaults and meanings are in [case_keys.md](case_keys.md) and\n"
     << "`include/dustwake/case.hpp`.\n\n"
     << "| Key | Type | Unit | Allowed |\n|---|---|---|---|\n";
  for (const CaseKey& k : all_keys()) {
    const std::string path = case_table_path(k.table);
    md << "| `" << (path.empty() ? "" : path + ".") << k.key << "` | " << key_type_name(k.type)
       << " | " << k.unit << " | " << allowed(k) << " |\n";
  }
  return md.str();
}

}  // namespace dustwake
