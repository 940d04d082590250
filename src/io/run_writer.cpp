// write_run(): turns a RunResult into the files of the output directory (see the header).
#include "io/run_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dustwake/version.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "io/pilot_view_csv.hpp"
#include "io/vtp_writer.hpp"

namespace dustwake::io {
namespace {

using nlohmann::ordered_json;

// Profiles from this station outward show the developed wall jet whose height is reported.
constexpr double kWallJetFrom = 1.5;

ordered_json rotor_json(const RotorSpec& spec, const RotorResult& r, double trim_collective_deg) {
  return {{"name", spec.name},
          {"thrust_N", r.thrust_N},
          {"CT", r.CT},
          {"power_W", r.power_W},
          {"induced_power_W", r.induced_power_W},
          {"profile_power_W", r.profile_power_W},
          {"collective_deg", r.collective_deg},
          {"induced_power_factor", r.induced_power_factor},
          {"trim_collective_deg", trim_collective_deg}};
}

ordered_json groundwash_json(const GroundwashResult& g) {
  return {{"max_mean_speed_mps", g.max_mean_speed_mps},
          {"r_of_max_over_R", g.r_of_max_over_R},
          {"under_hub_max_mps", g.under_hub_max_mps},
          {"azimuthal_max_radial_mps", g.azimuthal_max_radial_mps},
          {"r_of_azimuthal_max_over_R", g.r_of_azimuthal_max_over_R},
          {"max_instant_speed_mps", g.max_instant_speed_mps},
          {"r_of_max_instant_over_R", g.r_of_max_instant_over_R},
          {"bl_thickness_m", g.bl_thickness_m},
          {"averaged_turns", g.averaged_turns}};
}

ordered_json ground_effect_json(const GroundEffectResult& ge) {
  ordered_json a = ordered_json::array();
  for (const GroundEffectPoint& p : ge.points)
    a.push_back({{"z_over_R", p.z_over_R},
                 {"thrust_ratio_constant_power", p.thrust_ratio_constant_power},
                 {"thrust_ratio_constant_power_standard_error",
                  p.thrust_ratio_constant_power_standard_error},
                 {"thrust_ratio_constant_collective", p.thrust_ratio_constant_collective},
                 {"cheeseman_bennett", p.cheeseman_bennett},
                 {"relative_difference_constant_power", p.relative_difference_constant_power}});
  return a;
}

std::string history_csv(const NumberTable& t) {
  CsvTable csv(t.columns);
  for (const auto& row : t.rows) csv.add_row(row);
  return csv.str();
}

std::string groundwash_csv(const GroundwashResult& g) {
  CsvTable csv({"x_m", "y_m", "r_over_R", "mean_u_mps", "mean_v_mps", "mean_vector_mps",
                "mean_speed_mps"});
  for (const GroundwashPoint& p : g.grid)
    csv.add_row({p.x_m, p.y_m, p.r_over_R, p.mean_u_mps, p.mean_v_mps, p.mean_vector_mps,
                 p.mean_speed_mps});
  return csv.str();
}

// Each wake segment is its own two-point line cell: gamma and the core radius vary along a
// filament (every segment keeps the circulation it was shed with), and VTK cell data holds one
// value per cell. The filament and rotor indices let ParaView select whole filaments again.
PolyData wake_polydata(const std::vector<FilamentSnapshot>& wake) {
  PolyData pd;
  DataArray gamma{"gamma", {}}, core{"core_radius", {}}, filament{"filament", {}},
      rotor{"rotor", {}};
  for (std::size_t f = 0; f < wake.size(); ++f) {
    const FilamentSnapshot& s = wake[f];
    const std::size_t segments = std::min(s.gamma.size(), s.core_radius.size());
    if (s.points.size() < 2 || segments == 0) continue;
    const auto first = static_cast<std::int64_t>(pd.points.size());
    pd.points.insert(pd.points.end(), s.points.begin(), s.points.end());
    for (std::size_t k = 0; k < segments && k + 1 < s.points.size(); ++k) {
      const std::int64_t a = first + static_cast<std::int64_t>(k);
      pd.lines.push_back({a, a + 1});
      gamma.values.push_back(s.gamma[k]);
      core.values.push_back(s.core_radius[k]);
      filament.values.push_back(double(f));
      rotor.values.push_back(double(s.rotor));
    }
  }
  pd.cell_data = {std::move(gamma), std::move(core), std::move(filament), std::move(rotor)};
  return pd;
}

constexpr double kMicro = 1e-6;

// The erosion map's extremes (bed_change.csv has every cell): the deepest lowering and the
// highest rise of the bed's surface, m, both >= 0, and the mass the losing cells lost and the
// gaining cells gained, kg.
ordered_json bed_change_json(const BedChangeMap& b) {
  double erosion = 0.0, deposit = 0.0, lost = 0.0, gained = 0.0;
  for (std::size_t k = 0; k < b.now_kg.size(); ++k) {
    const double dz = b.surface_change_m(k), dm = b.now_kg[k] - b.initial_kg[k];
    erosion = std::max(erosion, -dz);
    deposit = std::max(deposit, dz);
    (dm < 0.0 ? lost : gained) += std::abs(dm);
  }
  return {{"cells_per_side", b.cells_per_side}, {"cell_m", b.cell_m},
          {"max_erosion_m", erosion}, {"max_deposit_m", deposit},
          {"eroded_kg", lost}, {"gained_kg", gained}};
}

// bed_change.csv: every ground cell's centre, its mass per area at the start and the end, and
// the change of the surface height (BedChangeMap::surface_change_m).
std::string bed_change_csv(const BedChangeMap& b) {
  CsvTable csv({"x_m", "y_m", "initial_kg_per_m2", "kg_per_m2", "surface_change_m"});
  const double area = b.cell_m * b.cell_m;
  for (long iy = 0; iy < b.cells_per_side; ++iy)
    for (long ix = 0; ix < b.cells_per_side; ++ix) {
      const std::size_t k = std::size_t(iy * b.cells_per_side + ix);
      csv.add_row({b.x0_m + (double(ix) + 0.5) * b.cell_m, b.y0_m + (double(iy) + 0.5) * b.cell_m,
                   b.initial_kg[k] / area, b.now_kg[k] / area, b.surface_change_m(k)});
    }
  return csv.str();
}

// summary.json "dust.bombardment": the splash model and the paper's open points (SPEC 5
// (a)-(c)) the run used, so that its output says which.
ordered_json bombardment_json(const BombardmentSettings& b) {
  return {{"mode", b.mode == BombardmentMode::particle ? "particle" : "cluster"},
          {"splash", b.splash == SplashModel::paper ? "paper" : "energy"},
          {"impactor", b.impactor == ImpactorRole::shares ? "shares" : "rebounds"},
          {"stopped_impactor", b.stopped_impactor == StoppedImpactor::surface ? "surface" : "bed"},
          {"ejecta_rounding",
           b.ejecta_rounding == EjectaRounding::stochastic ? "stochastic" : "truncate"}};
}

ordered_json dust_json(const Case& c, const DustResult& d) {
  ordered_json j = {{"mobilised_fraction", d.mobilised_fraction},
                    {"first_mobilised_s", d.first_mobilised_s},
                    {"live_clusters", d.live_clusters},
                    {"max_speed_mps", d.max_speed_mps},
                    {"entrainments", d.counters.entrainments},
                    {"depositions", d.counters.depositions},
                    {"exits", d.counters.exits},
                    {"represented_grains", d.represented_grains},
                    {"mobilised_clusters", d.mobilised_clusters},
                    {"max_live_clusters", d.max_live_clusters},
                    {"returned_to_bed", d.counters.returned_to_bed},
                    {"merge", {{"groups", d.counters.merges},
                               {"clusters_removed", d.counters.merged_away}}}};
  if (d.velocity_grid_nodes > 0)
    j["velocity_grid"] = {{"nodes", d.velocity_grid_nodes},
                          {"refreshes", d.velocity_grid_refreshes}};
  if (d.bed_change.cells_per_side > 0) j["bed_change"] = bed_change_json(d.bed_change);
  if (d.surface_friction_velocity_mps)
    j["surface_friction_velocity_mps"] = *d.surface_friction_velocity_mps;
  if (d.outer_friction_velocity_mps)
    j["outer_friction_velocity_mps"] = *d.outer_friction_velocity_mps;
  if (!c.dust->flux_gates.empty()) j["flux_gates"] = d.flux_gates_last_second;
  if (c.dust->bombardment) j["bombardment"] = bombardment_json(*c.dust->bombardment);
  j["output_times_s"] = c.dust->output_times_s;
  ordered_json& classes = j["classes"] = ordered_json::array();
  for (const DustClassResult& k : d.classes)
    classes.push_back({{"diameter_um", k.size_class.diameter_m / kMicro},
                       {"density_kg_m3", k.size_class.density_kg_m3},
                       {"threshold_friction_velocity_mps",
                        k.size_class.threshold_friction_velocity_mps},
                       {"outer_speed_needed_mps", k.size_class.outer_speed_needed_mps},
                       {"initial_grains", k.size_class.initial_weight},
                       {"mobilised_fraction", k.final.mobilised_fraction},
                       {"ever_mobilised_fraction", k.final.ever_mobilised_fraction},
                       {"first_mobilised_s", k.final.first_mobilised_s},
                       {"closest_lift_off_m", k.final.closest_lift_off_m},
                       {"mean_height_m", k.final.mean_height_m},
                       {"mean_speed_mps", k.final.mean_speed_mps},
                       {"mean_flight_speed_mps", k.mean_flight_speed_mps},
                       {"max_speed_mps", k.final.max_speed_mps},
                       {"mobilised_fraction_at_output", k.mobilised_fraction_at_output}});
  ordered_json& hist = j["histograms"] = ordered_json::array();
  for (std::size_t h = 0; h < d.height_histograms.size(); ++h) {
    const DustHistogram& z = d.height_histograms[h];
    const DustHistogram& v = d.speed_histograms[h];
    ordered_json e = {
        {"time_s", z.time_s},
        {"size_class", z.size_class},
        {"diameter_um", d.classes[std::size_t(z.size_class)].size_class.diameter_m / kMicro},
        {"height_bin_m", z.bin_width},
        {"height_fraction", z.fraction},
        {"speed_bin_mps", v.bin_width},
        {"speed_fraction", v.fraction}};
    if (h < d.mean_speed_histograms.size()) {
      e["mean_speed_bin_mps"] = d.mean_speed_histograms[h].bin_width;
      e["mean_speed_fraction"] = d.mean_speed_histograms[h].fraction;
    }
    hist.push_back(std::move(e));
  }
  return j;
}

// summary.json "visibility": the camera, the view at the end and one entry per view (SPEC 6a).
ordered_json visibility_json(const Case& c, const std::vector<PilotView>& views) {
  const VisibilitySettings& v = c.visibility;
  ordered_json j = {{"obscured_fraction", views.back().obscured_fraction},
                    {"mean_transmittance", views.back().mean_transmittance},
                    {"obscured_below_transmittance", kObscuredBelow},
                    {"time_s", views.back().time_s},
                    {"heading_deg", v.heading_deg},
                    {"pitch_deg", v.pitch_deg},
                    {"fov_horizontal_deg", v.fov_horizontal_deg},
                    {"fov_vertical_deg", v.fov_vertical_deg},
                    {"columns", v.columns},
                    {"rows", v.rows},
                    {"extinction_efficiency", v.extinction_efficiency}};
  if (!c.rotors.empty()) {  // for the rotor-disk edge line of the plots
    const RotorSpec& r = c.rotors.front();
    j["disk_radius_m"] = r.radius_m;
    j["disk_center_m"] = r.hub_m;
    j["disk_velocity_mps"] = r.hub_velocity_mps;
  }
  ordered_json& list = j["views"] = ordered_json::array();
  for (const PilotView& p : views) {
    const double pitch = p.camera.pitch_rad, heading = p.camera.heading_rad;
    list.push_back({{"time_s", p.time_s},
                    {"file", pilot_view_file_name(p)},
                    {"eye_m", p.camera.eye_m},
                    {"view_axis", {std::cos(pitch) * std::cos(heading),
                                   std::cos(pitch) * std::sin(heading), std::sin(pitch)}},
                    {"cell_m", p.cell_m},
                    {"obscured_fraction", p.obscured_fraction},
                    {"mean_transmittance", p.mean_transmittance}});
  }
  return j;
}

ordered_json ledger_json(const DustResult& d) {
  return {{"initial_kg", d.ledger.initial_kg},
          {"resting_kg", d.ledger.resting_kg},
          {"bed_kg", d.ledger.bed_kg},
          {"deposited_kg", d.ledger.deposited_kg},
          {"mobilised_kg", d.ledger.mobilised_kg},
          {"exited_kg", d.ledger.exited_kg},
          {"relative_imbalance", d.ledger.relative_imbalance()},
          {"max_relative_imbalance", d.max_relative_imbalance}};
}

std::string histogram_csv(const DustResult& d, const std::vector<DustHistogram>& hs) {
  CsvTable csv({"time_s", "size_class", "diameter_um", "bin_low", "bin_high", "weight",
                "fraction"});
  for (const DustHistogram& h : hs)
    for (std::size_t b = 0; b < h.weight.size(); ++b)
      csv.add_row({h.time_s, double(h.size_class),
                   d.classes[std::size_t(h.size_class)].size_class.diameter_m / kMicro,
                   double(b) * h.bin_width, double(b + 1) * h.bin_width, h.weight[b],
                   h.fraction[b]});
  return csv.str();
}

// One vertex cell per cluster, with what ParaView colours a cloud by.
PolyData cloud_polydata(const ClusterStore& s) {
  PolyData pd;
  DataArray weight{"weight", {}}, diameter{"diameter_um", {}}, state{"state", {}},
      origin{"origin", {}}, speed{"speed_mps", {}}, size_class{"size_class", {}};
  for (std::size_t i = 0; i < s.size(); ++i) {
    pd.points.push_back({s.x[i], s.y[i], s.z[i]});
    pd.verts.push_back({std::int64_t(i)});
    weight.values.push_back(s.weight[i]);
    diameter.values.push_back(s.diameter[i] / kMicro);
    state.values.push_back(double(static_cast<int>(s.state[i])));
    origin.values.push_back(double(static_cast<int>(s.origin[i])));
    speed.values.push_back(std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]));
    size_class.values.push_back(double(s.size_class[i]));
  }
  pd.point_data = {std::move(weight), std::move(diameter), std::move(state), std::move(origin),
                   std::move(speed), std::move(size_class)};
  return pd;
}

// events.csv: one line per event of the window, the kind by name (SPEC 7).
std::string events_csv(const DustResult& d) {
  std::string out =
      "time_s,kind,cluster_id,other_id,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,weight,mass_kg,"
      "ejected_grains,crater_volume_m3\n";
  char line[512];
  for (const DustEvent& e : d.events) {
    std::snprintf(line, sizeof line,
                  "%.9g,%s,%llu,%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                  e.time_s, event_kind_name(e.kind), (unsigned long long)e.cluster_id,
                  (unsigned long long)e.other_id, e.position_m[0], e.position_m[1],
                  e.position_m[2], e.velocity_mps[0], e.velocity_mps[1], e.velocity_mps[2],
                  e.weight, e.mass_kg, e.ejected_grains, e.crater_volume_m3);
    out += line;
  }
  return out;
}

void write_dust(const std::filesystem::path& dir, const Case& c, const DustResult& d) {
  write_file_atomically(dir / "dust_history.csv", history_csv(d.history));
  write_file_atomically(dir / "dust_population.csv", history_csv(d.population));
  if (c.dust->events_window_s) write_file_atomically(dir / "events.csv", events_csv(d));
  write_file_atomically(dir / "dust_height_histogram.csv", histogram_csv(d, d.height_histograms));
  write_file_atomically(dir / "dust_speed_histogram.csv", histogram_csv(d, d.speed_histograms));
  write_file_atomically(dir / "dust_mean_speed_histogram.csv",
                        histogram_csv(d, d.mean_speed_histograms));
  write_file_atomically(dir / "trajectories.csv", history_csv(d.trajectories));
  if (d.bed_change.cells_per_side > 0)
    write_file_atomically(dir / "bed_change.csv", bed_change_csv(d.bed_change));
  if (!c.dust->flux_gates.empty()) write_file_atomically(dir / "flux.csv", history_csv(d.flux));
  for (const PilotView& v : d.pilot_views)
    write_file_atomically(dir / pilot_view_file_name(v), pilot_view_csv(v));
  for (std::size_t k = 0; k < d.snapshots.size(); ++k) {
    const CloudSnapshot& snap = d.snapshots[k];
    char name[64];
    if (k + 1 == d.snapshots.size()) std::snprintf(name, sizeof name, "dust.vtp");
    else std::snprintf(name, sizeof name, "dust_t%.3f.vtp", snap.time_s);
    write_file_atomically(dir / name, to_vtp(cloud_polydata(snap.clusters)));
  }
}

}  // namespace

ordered_json run_summary(const Case& c, const RunResult& result) {
  ordered_json s = ordered_json::object();
  ordered_json& rotors = s["rotors"] = ordered_json::array();
  for (std::size_t r = 0; r < result.rotors.size() && r < c.rotors.size(); ++r) {
    const double trim = r < result.trim_collective_deg.size() ? result.trim_collective_deg[r]
                                                              : result.rotors[r].collective_deg;
    rotors.push_back(rotor_json(c.rotors[r], result.rotors[r], trim));
  }
  s["groundwash"] = groundwash_json(result.groundwash);
  ordered_json& profiles = s["radial_profiles"] = ordered_json::array();
  for (const RadialProfile& p : result.groundwash.profiles) {
    if (p.r_over_R < kWallJetFrom) continue;
    profiles.push_back({{"r_over_R", p.r_over_R}, {"z_over_R_of_max", p.z_over_R_of_max}});
  }
  s["preset"] = c.preset;
  s["markers"] = result.markers;
  s["sim_time_s"] = result.sim_time_s;
  s["wall_time_s"] = result.wall_time_s;
  s["steps"] = result.steps;
  s["rhs_evaluations"] = result.rhs_evaluations;
  s["interrupted"] = result.interrupted;
  s["peak_memory_mib"] = result.peak_memory_mib;
  s["case"] = c.source;
  s["version"] = DUSTWAKE_VERSION_STRING;
  if (result.ground_effect) s["ground_effect"] = ground_effect_json(*result.ground_effect);
  if (result.dust) {
    s["dust"] = dust_json(c, *result.dust);
    s["ledger"] = ledger_json(*result.dust);
    ordered_json& events = s["events"] = ordered_json::object();
    for (int k = 0; k < kEventKinds; ++k)
      events[event_kind_name(EventKind(k))] = result.dust->counters.count(EventKind(k));
    s["dust"]["events_csv_truncated"] = result.dust->events_truncated;
    if (!result.dust->pilot_views.empty())
      s["visibility"] = visibility_json(c, result.dust->pilot_views);
  }
  return s;
}

std::string summary_text(const nlohmann::ordered_json& summary) {
  return summary.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string radial_velocity_csv(const RunResult& result) {
  const auto& profiles = result.groundwash.profiles;
  std::vector<std::string> columns{"z_over_R"};
  for (const RadialProfile& p : profiles) {
    char name[48];
    std::snprintf(name, sizeof name, "Vr_over_vh_r%.2f", p.r_over_R);
    columns.push_back(name);
  }
  CsvTable csv(columns);
  const std::size_t heights = profiles.empty() ? 0 : profiles.front().z_over_R.size();
  for (std::size_t h = 0; h < heights; ++h) {
    std::vector<double> row{profiles.front().z_over_R[h]};
    for (const RadialProfile& p : profiles) row.push_back(p.vr_over_vh[h]);
    csv.add_row(row);
  }
  return csv.str();
}

void write_run(const std::filesystem::path& dir, const Case& c, const RunResult& result) {
  // summary.json after the tables it describes: a complete summary means complete tables.
  write_file_atomically(dir / "history.csv", history_csv(result.history));
  write_file_atomically(dir / "groundwash.csv", groundwash_csv(result.groundwash));
  write_file_atomically(dir / "radial_velocity.csv", radial_velocity_csv(result));
  if (result.dust) write_dust(dir, c, *result.dust);
  write_file_atomically(dir / "summary.json", summary_text(run_summary(c, result)));
  if (c.output.wake_snapshot) {
    std::string vtp;
    try {
      vtp = to_vtp(wake_polydata(result.wake));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error((dir / "wake.vtp").string() + ": " + e.what());
    }
    write_file_atomically(dir / "wake.vtp", vtp);
  }
}

}  // namespace dustwake::io
