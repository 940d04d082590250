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
  CaseKey k;
  k.table = t;
  k.key = key;
  k.type = type;
  k.unit = unit;
  k.range = std::move(range);
  k.z = std::move(z);
  return k;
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
CaseKey depends(CaseTable t, const char* key, const char* unit, KeyType type,
                const char* range_rule) {
  CaseKey k = numeric(t, key, type, unit, any_finite());
  k.depends = true;
  k.range_rule = range_rule;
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

// A data table, one key per entry (hence its length).
// clang-format off
const std::vector<CaseKey>& all_keys() {
  static const std::vector<CaseKey> t{
      // [top level]
      choice(CaseTable::root, "preset", {"full", "realtime"}).def("\"full\"")
          .doc("named defaults for other keys (case_keys.md, Presets)"),
      table(CaseTable::root, "run", CaseTable::run).absent("every key at its default").doc("the run"),
      table(CaseTable::root, "air", CaseTable::air).absent("every key at its default").doc("the air"),
      table_array(CaseTable::root, "rotor", CaseTable::rotor).absent("no rotor").doc("one table per rotor"),
      table(CaseTable::root, "wake", CaseTable::wake).absent("every key at its default").doc("the free vortex wake"),
      table(CaseTable::root, "ground", CaseTable::ground).absent("every key at its default").doc("the ground plane"),
      table(CaseTable::root, "output", CaseTable::output).absent("every key at its default").doc("what the run writes"),
      table(CaseTable::root, "ground_effect", CaseTable::ground_effect).absent("no sweep").doc("a hub-height sweep against out of ground effect"),
      table(CaseTable::root, "dust", CaseTable::dust).absent("no dust").doc("the grains, the bed and what is written about them"),
      table(CaseTable::root, "visibility", CaseTable::visibility).absent("every key at its default").doc("the pilot's view through the dust (SPEC 6a)"),
      // [run]
      number(CaseTable::run, "duration_s", "s", left_open(0, 3600)).def("3.0").doc("simulated time"),
      integer(CaseTable::run, "seed", "", closed(0, kInf)).def("1").doc("seed of every random stream"),
      integer(CaseTable::run, "threads", "", closed(0, 1024)).def("0").doc("OpenMP threads; 0 = all cores"),
      // [air]
      number(CaseTable::air, "density_kg_m3", "kg/m^3", left_open(0, 10)).def("1.225").doc("air density rho"),
      number(CaseTable::air, "viscosity_pa_s", "Pa s", left_open(0, 1e-3)).def("1.81e-5").doc("dynamic viscosity mu"),
      number(CaseTable::air, "gravity_mps2", "m/s^2", closed(0, 100)).def("9.81").doc("gravity g"),
      vec3(CaseTable::air, "wind_mps", "m/s", closed(-100, 100), any_finite()).def("[0.0, 0.0, 0.0]").doc("uniform wind"),
      // [rotor.N]
      text(CaseTable::rotor, "name").rule("\"rotorN\", N the rotor's index").doc("the rotor's name in outputs"),
      integer(CaseTable::rotor, "blades", "", closed(1, 12)).def("4").doc("number of blades"),
      number(CaseTable::rotor, "radius_m", "m", left_open(0, 100)).def("4.912").doc("rotor radius R"),
      depends(CaseTable::rotor, "chord_m", "m", KeyType::number, "in (0, radius_m)").def("0.27").doc("blade chord"),
      number(CaseTable::rotor, "root_cutout", "R", closed(0, 0.9)).def("0.22").doc("inner end of the lifting line"),
      number(CaseTable::rotor, "twist_deg", "deg", closed(-45, 45)).def("-6.2").doc("linear twist, root to tip"),
      number(CaseTable::rotor, "rpm", "rev/min", left_open(0, 1e5)).def("424.0").doc("rotor speed"),
      choice(CaseTable::rotor, "rotation", {"ccw", "cw"}).def("\"ccw\"").doc("sense of rotation seen from above"),
      depends(CaseTable::rotor, "hub_m", "m", KeyType::vec3, "z > 0 with ground.images = true, else z >= 0 (the ground is at z = 0)")
          .def("[0.0, 0.0, 4.912]").doc("hub position"),
      vec3(CaseTable::rotor, "hub_velocity_mps", "m/s", closed(-1000, 1000), any_finite()).def("[0.0, 0.0, 0.0]")
          .doc("hub velocity (the hub moves in a straight line)"),
      number(CaseTable::rotor, "azimuth0_deg", "deg", any_finite()).def("0.0").doc("blade 1's azimuth at t = 0"),
      number(CaseTable::rotor, "collective_deg", "deg", closed(-20, 40))
          .absent("one of collective_deg and trim_thrust_N is required").doc("collective pitch theta_0, held"),
      number(CaseTable::rotor, "trim_thrust_N", "N", left_open(0, 1e7))
          .absent("one of collective_deg and trim_thrust_N is required")
          .doc("the thrust theta_0 is trimmed to, out of ground effect"),
      number(CaseTable::rotor, "collective_ref", "R", closed(0, 1)).def("0.75").doc("r/R where theta_0 applies"),
      number(CaseTable::rotor, "cyclic_1c_deg", "deg", closed(-20, 20)).def("0.0")
          .doc("theta_1c of theta = theta_0 + theta_1c cos psi + theta_1s sin psi, psi from over the tail in the sense of rotation; rigid blades"),
      number(CaseTable::rotor, "cyclic_1s_deg", "deg", closed(-20, 20)).def("0.0").doc("theta_1s (see cyclic_1c_deg)"),
      integer(CaseTable::rotor, "stations", "", closed(10, 100)).def("12").doc("lifting-line panels per blade"),
      table(CaseTable::rotor, "airfoil", CaseTable::airfoil).absent("NACA 23012").doc("the section polar"),
      // [rotor.N.airfoil]
      number(CaseTable::airfoil, "lift_slope_per_rad", "1/rad", left_open(0, 10)).def("5.96").doc("lift-curve slope"),
      number(CaseTable::airfoil, "zero_lift_deg", "deg", closed(-10, 10)).def("-1.2").doc("zero-lift angle"),
      number(CaseTable::airfoil, "cl_max", "", left_open(0, 3)).def("1.6").doc("stall lift coefficient"),
      number(CaseTable::airfoil, "cl_min", "", right_open(-3, 0)).def("-1.2").doc("negative stall lift coefficient"),
      number(CaseTable::airfoil, "cd0", "", closed(0, 0.5)).def("0.0087").doc("drag polar cd = cd0 + cd1 alpha + cd2 alpha^2"),
      number(CaseTable::airfoil, "cd1", "1/rad", closed(-1, 1)).def("-0.0216").doc("drag polar's linear term"),
      number(CaseTable::airfoil, "cd2", "1/rad^2", closed(0, 10)).def("0.4").doc("drag polar's quadratic term"),
      // [wake]
      number(CaseTable::wake, "azimuth_step_deg", "deg", closed(1, 45)).def("15.0").doc("emission step (one wake step)"),
      number(CaseTable::wake, "turns", "rotor turns", left_open(0, 200)).def("21.0").doc("free-wake age kept"),
      choice(CaseTable::wake, "trailed", {"tip_root", "full_sheet"}).def("\"tip_root\"")
          .doc("trailed vorticity: tip and root vortices, or the whole sheet"),
      number(CaseTable::wake, "core_radius_chords", "chords", left_open(0, 5)).def("0.1").doc("initial vortex core radius r_0"),
      number(CaseTable::wake, "squire_delta", "", closed(1, 1e4)).def("100.0").doc("Squire's turbulent-viscosity factor of core growth"),
      number(CaseTable::wake, "rtol", "", closed(1e-10, 1e-1)).def("1e-3").doc("ARKODE relative tolerance"),
      number(CaseTable::wake, "atol_m", "m", closed(1e-12, 1)).def("1e-2").doc("ARKODE absolute tolerance"),
      integer(CaseTable::wake, "max_substeps", "", closed(1, 1e6)).def("100000")
          .doc("ARKODE steps per emission step; a step that needs more fails"),
      choice(CaseTable::wake, "start", {"prescribed", "impulsive"}).def("\"prescribed\"")
          .doc("the wake at t = 0: Landgrebe's prescribed hover wake, or none"),
      number(CaseTable::wake, "near_wake_deg", "deg", closed(0, 360)).def("30.0")
          .doc("age up to which tip_root keeps the full trailed sheet before rolling it up"),
      choice(CaseTable::wake, "velocity", {"direct", "tree", "auto"}).def("\"auto\"")
          .doc("induced-velocity sum: direct, treecode, or the tree where predicted 1.25 times faster"),
      number(CaseTable::wake, "tree_theta", "", left_open(0, 1)).def("0.3").doc("the treecode's opening angle"),
      number(CaseTable::wake, "far_wake_turns", "rotor turns", closed(0, 200)).def("20.0")
          .doc("prescribed far wake beyond the free one; 0 ends the wake open"),
      flag(CaseTable::wake, "ground_jet").def("false")
          .doc("in ground effect, continue each tip vortex on the ground as a prescribed radial wall jet to 8 R"),
      // [ground]
      flag(CaseTable::ground, "images").def("true").doc("the ground z = 0 by the method of images"),
      number(CaseTable::ground, "bl_thickness_m", "m", left_open(0, 10)).rule("0.05 R of rotor 0 (0.25 m without a rotor)")
          .doc("boundary-layer edge delta (SPEC 2)"),
      // [output]
      number(CaseTable::output, "average_turns", "rotor turns", left_open(0, 200)).def("3.0").doc("groundwash averaging time, the last turns"),
      number(CaseTable::output, "grid_extent_over_R", "R", left_open(0, 100)).def("3.0").doc("half side of the ground velocity grid"),
      integer(CaseTable::output, "grid_points", "", closed(3, 1001)).def("61").doc("ground grid points per side"),
      flag(CaseTable::output, "wake_snapshot").def("true").doc("write wake.vtp at the end"),
      flag(CaseTable::output, "spec_table").def("false")
          .doc("write spec_8_2.md, the paper's direct-entrainment statements beside this run's numbers"),
      // [ground_effect]
      list(CaseTable::ground_effect, "z_over_R", "R", closed(0.3, 20)).def("[0.75, 1.0, 1.5, 2.0]").doc("hub heights of the sweep"),
      number(CaseTable::ground_effect, "revolutions", "rotor turns", left_open(0, 200)).def("10.0").doc("simulated turns per height"),
      // [dust]
      number(CaseTable::dust, "diameter_um", "um", closed(0.1, 1e4))
          .rule("100, where a bed or track points need a class").doc("grain diameter (one size class)"),
      table_array(CaseTable::dust, "size_bin", CaseTable::dust_size_bin).absent("one class, diameter_um")
          .doc("size classes instead of diameter_um"),
      number(CaseTable::dust, "density_kg_m3", "kg/m^3", left_open(0, 2e4)).def("2650.0").doc("grain density rho_p"),
      choice(CaseTable::dust, "drag", {"schiller_naumann", "stokes"}).def("\"schiller_naumann\"").doc("drag law"),
      flag(CaseTable::dust, "turbulence").def("true").doc("near-ground turbulent fluctuations"),
      choice(CaseTable::dust, "turbulence_model", {"langevin", "paper"}).def("\"langevin\"")
          .doc("Thomson's well-mixed Langevin model below delta and in the wall jet, or Eq. 17's white noise below delta"),
      number(CaseTable::dust, "threshold_A", "", left_open(0, 10)).def("0.1109").doc("Shao-Lu A (Eq. 5)"),
      number(CaseTable::dust, "cohesion_beta", "kg/s^2", closed(0, 1)).def("3e-4").doc("Shao-Lu cohesion beta (Eq. 5)"),
      table(CaseTable::dust, "bed", CaseTable::dust_bed).absent("no bed").doc("the sediment bed"),
      table_array(CaseTable::dust, "cluster", CaseTable::dust_cluster).absent("none").doc("clusters placed by hand"),
      number(CaseTable::dust, "domain_top_m", "m", left_open(0, 1e5)).def("200.0").doc("clusters above it leave"),
      number(CaseTable::dust, "domain_half_width_m", "m", left_open(0, 1e5))
          .rule("the bed's half side + half its side (1000 m without a bed)")
          .doc("clusters farther than this from the bed centre in x or y leave"),
      list(CaseTable::dust, "output_times_s", "s", closed(0, 3600)).def("[]")
          .doc("times of histograms, snapshots and pilot views; empty = none"),
      vec2_list(CaseTable::dust, "track_points_m", "m", any_finite()).absent("none")
          .doc("ground points whose weightless tracer clusters' paths are written"),
      table(CaseTable::dust, "bombardment", CaseTable::dust_bombardment).absent("an impact deposits its cluster")
          .doc("impacts eject grains (SPEC 5)"),
      table(CaseTable::dust, "merge", CaseTable::dust_merge)
          .absent("no merging (cluster-mode bombardment merges with this table's defaults)")
          .doc("merging to a cluster budget (SPEC 6)"),
      vec2(CaseTable::dust, "events_window_s", "s", closed(0, 1e6)).absent("no events.csv")
          .doc("[t0, t1]: the events inside it go to events.csv"),
      integer(CaseTable::dust, "events_max_rows", "rows", closed(1, 1e9)).def("1000000").doc("most rows of events.csv"),
      table(CaseTable::dust, "velocity_grid", CaseTable::dust_velocity_grid).absent("the direct sum at every cluster")
          .doc("the dust's air velocity interpolated from a grid over the ground"),
      integer(CaseTable::dust, "step_interval", "wake steps", closed(1, 1000)).def("1")
          .doc("wake steps per dust step; the dust steps every n-th wake step by n dt"),
      table(CaseTable::dust, "coupling", CaseTable::dust_coupling).absent("the air does not feel the grains")
          .doc("two-way coupling in the near-ground layer (Owen 1964)"),
      choice(CaseTable::dust, "lift_off", {"threshold", "rate"}).def("\"threshold\"")
          .doc("every resting cluster above threshold leaves within the step (SPEC 4), or at Anderson & Haff's rate"),
      number(CaseTable::dust, "lift_off_coefficient", "grains/(N s)", left_open(0, 1e15))
          .absent("required with lift_off = \"rate\"").doc("zeta of N_a = zeta (tau - tau_t)"),
      table_array(CaseTable::dust, "flux_gates", CaseTable::dust_flux_gate).absent("none")
          .doc("planes or rings where flux.csv counts the horizontal mass flux"),
      number(CaseTable::dust, "flux_interval_s", "s", left_open(0, 3600)).def("0.1").doc("flux.csv's averaging interval"),
      // [dust.bombardment]
      choice(CaseTable::dust_bombardment, "mode", {"particle", "cluster"}).def("\"cluster\"")
          .doc("integer ejecta, one cluster each (the paper's), or weighted ejecta clusters"),
      number(CaseTable::dust_bombardment, "plastic_pressure_pa", "Pa", left_open(0, 1e8)).def("1000.0").doc("the bed's plastic pressure P_s"),
      number(CaseTable::dust_bombardment, "friction", "", closed(0, 10)).def("0.14").doc("Coulomb friction f of Eq. 20"),
      number(CaseTable::dust_bombardment, "restitution", "", closed(0, 1)).def("0.6").doc("restitution e of Eq. 20"),
      choice(CaseTable::dust_bombardment, "spawning", {"sigma_points", "sampled"}).def("\"sigma_points\"")
          .doc("cluster mode's ejecta velocities: sigma points or normal draws"),
      integer(CaseTable::dust_bombardment, "ejecta_clusters", "clusters", closed(2, 64)).def("4")
          .doc("K of \"sampled\"; an impact with N_B + 1 <= K draws particle mode's outcome"),
      number(CaseTable::dust_bombardment, "bed_cell_m", "m", left_open(0, 100)).def("1.0")
          .doc("ground cells of the erodible mass; at least dust.bed.size_m / 10000"),
      integer(CaseTable::dust_bombardment, "max_impacts_per_step", "", closed(1, 1000)).def("20")
          .doc("impacts of one cluster in one step before it is put to rest"),
      number(CaseTable::dust_bombardment, "repose_angle_deg", "deg", left_open(0, 89)).absent("the bed never slumps")
          .doc("angle of repose (about 32 for dry sand): steeper ground slumps"),
      integer(CaseTable::dust_bombardment, "slump_interval_steps", "dust steps", closed(1, 1e6)).def("1")
          .doc("dust steps between slumping passes"),
      choice(CaseTable::dust_bombardment, "splash", {"paper", "energy"}).def("\"paper\"")
          .doc("Lu-Shao crater (Eqs. 18-30), or a count bounded by the impact's energy and momentum"),
      choice(CaseTable::dust_bombardment, "impactor", {"shares", "rebounds"}).def("\"shares\"")
          .doc("SPEC 5 (a): the impacting grain is one of the N_B + 1 sharing V_R, or keeps Eq. 20's V_R"),
      choice(CaseTable::dust_bombardment, "stopped_impactor", {"surface", "bed"}).def("\"surface\"")
          .doc("SPEC 5 (b): an impacting grain that cannot rise rests liftable, or joins its cell's erodible store"),
      choice(CaseTable::dust_bombardment, "ejecta_rounding", {"stochastic", "truncate"}).def("\"stochastic\"")
          .doc("SPEC 5 (c): integer N_B by unbiased stochastic rounding or floor"),
      number(CaseTable::dust_bombardment, "rebound_probability_max", "", closed(0, 1)).def("0.94")
          .doc("energy splash: B of P_r = B (1 - exp(-gamma V0)) (Anderson & Haff 1991)"),
      number(CaseTable::dust_bombardment, "rebound_probability_rate_s_per_m", "s/m", left_open(0, 100)).def("2.0")
          .doc("energy splash: gamma of P_r"),
      number(CaseTable::dust_bombardment, "splash_energy_loss", "", right_open(0, 1)).def("0.8")
          .doc("energy splash: fraction of the energy left to the bed that ejects nothing"),
      number(CaseTable::dust_bombardment, "splash_momentum_loss", "", right_open(0, 1)).def("0.6")
          .doc("energy splash: the same for the horizontal momentum"),
      number(CaseTable::dust_bombardment, "ejection_speed_ratio", "sqrt(g d)", left_open(0, 1000)).def("4.0")
          .doc("energy splash: mean ejection speed"),
      number(CaseTable::dust_bombardment, "ejection_speed_log_sd", "", closed(0, 3)).def("0.5")
          .doc("energy splash: sd of the log of the lognormal ejection speed"),
      number(CaseTable::dust_bombardment, "ejection_angle_deg", "deg", left_open(0, 90)).def("60.0")
          .doc("energy splash: elevation of the ejecta above the impact's horizontal direction"),
      // [dust.merge]
      integer(CaseTable::dust_merge, "budget", "clusters", closed(10, 1e9)).def("1000000").doc("live clusters above which a pass merges"),
      integer(CaseTable::dust_merge, "per_cell_cap", "clusters", closed(3, 1e9)).def("64").doc("clusters per cell, class and state"),
      number(CaseTable::dust_merge, "cell_size_m", "m", left_open(0, 1000)).def("0.5").doc("spatial cell edge"),
      number(CaseTable::dust_merge, "velocity_bin_mps", "m/s", left_open(0, 1000)).def("1.0").doc("velocity cell edge"),
      // [dust.coupling]
      number(CaseTable::dust_coupling, "cell_m", "m", left_open(0, 100)).def("1.0")
          .doc("ground cell edge over the bed's square; at least dust.bed.size_m / 10000"),
      number(CaseTable::dust_coupling, "saltation_height_m", "m", closed(0, 100)).def("0.1")
          .doc("height above delta up to which moving grains take the air's stress"),
      number(CaseTable::dust_coupling, "relaxation_s", "s", left_open(0, 100)).def("0.1")
          .doc("time over which the bed's stress follows tau - tau_p"),
      number(CaseTable::dust_coupling, "floor_fraction", "", closed(0, 1)).def("0.0").doc("the bed's stress is at least this times tau"),
      // [dust.velocity_grid]
      integer(CaseTable::dust_velocity_grid, "refresh_steps", "wake steps", closed(0, 1e6)).def("1")
          .doc("steps the samples are held; 0 = off"),
      number(CaseTable::dust_velocity_grid, "spacing_m", "m", left_open(0, 100)).def("0.5").doc("horizontal node spacing"),
      number(CaseTable::dust_velocity_grid, "vertical_spacing_m", "m", left_open(0, 100)).def("0.5").doc("vertical node spacing"),
      depends(CaseTable::dust_velocity_grid, "height_m", "m", KeyType::number, "in (delta, 10000]").def("3.0")
          .doc("top of the grid; its bottom is the boundary-layer edge delta"),
      number(CaseTable::dust_velocity_grid, "half_width_m", "m", left_open(0, 1e5))
          .rule("half of dust.bed.size_m (required without a bed)").doc("half side of the square around the bed centre"),
      // [dust.bed]
      number(CaseTable::dust_bed, "size_m", "m", left_open(0, 1e4)).def("70.0").doc("side of the square bed"),
      integer(CaseTable::dust_bed, "particles", "clusters per size class", closed(0, 1e8)).def("20000").doc("bed clusters, placed at random"),
      vec2(CaseTable::dust_bed, "center_m", "m", any_finite()).rule("under rotor 0's hub (the origin without a rotor)")
          .doc("centre of the square"),
      choice(CaseTable::dust_bed, "weights", {"unit", "mass"}).def("\"unit\"")
          .doc("a cluster is one grain (the paper's), or carries the bed's mass"),
      number(CaseTable::dust_bed, "depth_m", "m", left_open(0, 100)).def("0.24").doc("erodible depth of the bed below its surface"),
      number(CaseTable::dust_bed, "packing", "", with_note(left_open(0, 0.74), "0.74 is the densest packing of spheres")).def("0.6")
          .doc("solid volume fraction of the bed"),
      depends(CaseTable::dust_bed, "surface_height_m", "m", KeyType::number, "in [0, delta)").def("0.0")
          .doc("height of the soil surface above the image plane (the paper's: 0.24 m, SPEC 0)"),
      // [dust.size_bin.N]
      number(CaseTable::dust_size_bin, "diameter_um", "um", closed(0.1, 1e4)).def("100.0").doc("the class's grain diameter"),
      number(CaseTable::dust_size_bin, "mass_fraction", "", left_open(0, 1)).def("1.0").doc("its share of the bed's mass; the bins sum to 1"),
      // [dust.cluster.N]
      vec3(CaseTable::dust_cluster, "position_m", "m", any_finite(), with_note(closed(0, kInf), "the ground is at z = 0"))
          .def("[0.0, 0.0, 0.0]").doc("position"),
      vec3(CaseTable::dust_cluster, "velocity_mps", "m/s", closed(-1000, 1000), any_finite()).def("[0.0, 0.0, 0.0]").doc("velocity"),
      number(CaseTable::dust_cluster, "diameter_um", "um", closed(0.1, 1e4)).rule("dust.diameter_um, else 100").doc("grain diameter"),
      number(CaseTable::dust_cluster, "density_kg_m3", "kg/m^3", left_open(0, 2e4)).rule("dust.density_kg_m3").doc("grain density"),
      number(CaseTable::dust_cluster, "weight", "grains", closed(0, 1e30)).def("1.0").doc("real grains it stands for"),
      // [dust.flux_gates.N]
      number(CaseTable::dust_flux_gate, "x_m", "m", any_finite()).absent("one of x_m and r_m is required")
          .doc("the plane x = x_m across the bed; flux positive in +x, per the bed's side"),
      number(CaseTable::dust_flux_gate, "r_m", "m", left_open(0, 1e5)).absent("one of x_m and r_m is required")
          .doc("the ring r = r_m around the bed centre; flux positive outward, per 2 pi r"),
      // [visibility]
      flag(CaseTable::visibility, "enabled").def("true").doc("compute the pilot's views (with [dust])"),
      vec3(CaseTable::visibility, "eye_offset_m", "m", closed(-1000, 1000), any_finite()).def("[1.5, 0.0, -1.0]")
          .doc("eye minus rotor 0's hub, world axes"),
      vec3(CaseTable::visibility, "eye_m", "m", any_finite(), with_note(closed(0, kInf), "the ground is at z = 0"))
          .absent("the hub plus eye_offset_m").doc("an absolute eye position (needed without a rotor)"),
      number(CaseTable::visibility, "heading_deg", "deg", closed(-360, 360)).def("0.0")
          .doc("azimuth of the view axis from +x, counterclockwise seen from above"),
      number(CaseTable::visibility, "pitch_deg", "deg", closed(-90, 90)).def("-15.0").doc("elevation of the view axis, negative down"),
      number(CaseTable::visibility, "fov_horizontal_deg", "deg", left_open(0, 360)).def("120.0").doc("horizontal field of view"),
      number(CaseTable::visibility, "fov_vertical_deg", "deg", left_open(0, 180)).def("60.0").doc("vertical field of view"),
      integer(CaseTable::visibility, "columns", "pixels", closed(1, 4000)).def("240").doc("rays across"),
      integer(CaseTable::visibility, "rows", "pixels", closed(1, 4000)).def("120").doc("rays down"),
      number(CaseTable::visibility, "cell_m", "m", closed(0.01, 100)).def("0.5")
          .doc("edge of the cubic cells the extinction is binned on (coarsened above 2^24 cells)"),
      number(CaseTable::visibility, "extinction_efficiency", "", closed(0, 10)).def("2.0").doc("Q_ext (SPEC 6a)"),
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
      if (k.depends) return k.range_rule;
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

/// The Default column: a literal as written, a rule or what absence means in words.
static std::string default_cell(const KeyDefault& d) {
  if (d.kind == DefaultKind::value) return "`" + d.text + "`";
  return d.kind == DefaultKind::none ? "absent: " + d.text : d.text;
}

std::string case_key_table_markdown() {
  std::ostringstream md;
  md << "# Case key table\n\n"
     << "Every key of a case file with its type, unit, allowed values, default and meaning,\n"
     << "generated from the keys' one declaration, `src/case/case_keys.cpp` (the unknown-key\n"
     << "check, its \"did you mean\", the parser's range, type and default checks and the C\n"
     << "API's setters come from it; `tests/test_case_keys.cpp` fails when this page is stale\n"
     << "and says how to regenerate it). Unit R is the rotor radius; an empty unit is a count or\n"
     << "a pure number. A vector's range is each component's; a third component (z) with its\n"
     << "own range says so. A default in code font is the value an absent key takes; other\n"
     << "defaults say how it follows from other keys, or what leaving the key out means. The\n"
     << "tables, presets and physics are in [case_keys.md](case_keys.md).\n\n"
     << "| Key | Type | Unit | Allowed | Default | Meaning |\n|---|---|---|---|---|---|\n";
  for (const CaseKey& k : all_keys()) {
    const std::string path = case_table_path(k.table);
    md << "| `" << (path.empty() ? "" : path + ".") << k.key << "` | " << key_type_name(k.type)
       << " | " << k.unit << " | " << allowed(k) << " | " << default_cell(k.fallback) << " | "
       << k.meaning << " |\n";
  }
  return md.str();
}

}  // namespace dustwake
