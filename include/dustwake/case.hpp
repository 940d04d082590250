// dustwake::Case: the validated, immutable description of one simulation.
//
// A Case is built only by parse_case() (src/case/), which checks every value against its
// allowed range and rejects unknown keys; code that receives a Case may rely on it being
// valid. All quantities are SI (metres, seconds, kilograms, radians unless a name says _deg).
// The TOML key that sets each field is given in its comment. Every key's range, default and
// meaning are declared once in src/case/case_keys.cpp (the parser checks the defaults below
// against it), and docs/case_key_table.md is generated from there.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dustwake/dust_settings.hpp"

namespace dustwake {

using Vec3Array = std::array<double, 3>;

/// Thrown by parse_case() with a message that names the key, the bad value and the allowed range.
class CaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunSettings {
  double duration_s = 3.0;  ///< run.duration_s: simulated time, s, (0, 3600]
  std::uint64_t seed = 1;   ///< run.seed: seed of every random stream, >= 0
  int threads = 0;          ///< run.threads: OpenMP threads, 0 = all cores, [0, 1024]
};

struct AirSettings {
  double density_kg_m3 = 1.225;   ///< air.density_kg_m3: rho, (0, 10]
  double viscosity_pa_s = 1.81e-5;  ///< air.viscosity_pa_s: dynamic viscosity mu, (0, 1e-3]
  double gravity_mps2 = 9.81;     ///< air.gravity_mps2: g, [0, 100]
  Vec3Array wind_mps{0.0, 0.0, 0.0};  ///< air.wind_mps: uniform wind, m/s, each |.| <= 100
  double kinematic_viscosity() const { return viscosity_pa_s / density_kg_m3; }
};

/// Two-dimensional section polar. Defaults: NACA 23012 (Abbott & von Doenhoff, Re ~ 6e6):
/// lift slope 0.104 /deg, zero-lift angle -1.2 deg, cl_max 1.6; drag polar of the hover
/// form cd = cd0 + cd1 alpha + cd2 alpha^2 (Leishman, Principles of Helicopter Aerodynamics).
struct AirfoilPolar {
  double lift_slope_per_rad = 5.96;  ///< rotor.N.airfoil.lift_slope_per_rad, (0, 10]
  double zero_lift_deg = -1.2;       ///< rotor.N.airfoil.zero_lift_deg, [-10, 10]
  double cl_max = 1.6;               ///< rotor.N.airfoil.cl_max (stall), (0, 3]
  double cl_min = -1.2;              ///< rotor.N.airfoil.cl_min, [-3, 0)
  double cd0 = 0.0087;               ///< rotor.N.airfoil.cd0, [0, 0.5]
  double cd1 = -0.0216;              ///< rotor.N.airfoil.cd1 per rad, [-1, 1]
  double cd2 = 0.400;                ///< rotor.N.airfoil.cd2 per rad^2, [0, 10]
};

enum class Rotation { ccw, cw };  ///< seen from above (from +z)

struct RotorSpec {
  std::string name;              ///< rotor.N.name, free text (default "rotorN")
  int blades = 4;                ///< rotor.N.blades, [1, 12]
  double radius_m = 4.912;       ///< rotor.N.radius_m, (0, 100]
  double chord_m = 0.27;         ///< rotor.N.chord_m, (0, radius_m)
  double root_cutout = 0.22;     ///< rotor.N.root_cutout, fraction of R, [0, 0.9]
  double twist_deg = -6.2;       ///< rotor.N.twist_deg, linear twist root to tip, [-45, 45]
  double rpm = 424.0;            ///< rotor.N.rpm, (0, 1e5]
  Rotation rotation = Rotation::ccw;  ///< rotor.N.rotation, "ccw" | "cw" seen from above
  /// rotor.N.hub_m: hub position, z >= 0 (ground at z = 0), z > 0 when ground.images is true
  Vec3Array hub_m{0.0, 0.0, 4.912};
  Vec3Array hub_velocity_mps{0.0, 0.0, 0.0};  ///< rotor.N.hub_velocity_mps, any finite
  double azimuth0_deg = 0.0;     ///< rotor.N.azimuth0_deg: blade 1 azimuth at t = 0, any finite
  /// Exactly one of these two is set. rotor.N.collective_deg [-20, 40] holds theta_0;
  /// rotor.N.trim_thrust_N (0, 1e7] trims theta_0 out of ground effect to that thrust.
  std::optional<double> collective_deg;
  std::optional<double> trim_thrust_N;
  double collective_ref = 0.75;  ///< rotor.N.collective_ref: r/R where theta_0 applies, [0, 1]
  /// rotor.N.cyclic_1c_deg, rotor.N.cyclic_1s_deg, [-20, 20]: the cyclic pitch of
  /// theta = theta_0 + theta_1c cos psi + theta_1s sin psi, psi the blade azimuth from over the
  /// tail (the hub frame's -x) in the sense of rotation; rigid blades (no flapping).
  double cyclic_1c_deg = 0.0;
  double cyclic_1s_deg = 0.0;
  int stations = 12;             ///< rotor.N.stations: lifting-line panels, [10, 100]
  AirfoilPolar airfoil;          ///< rotor.N.airfoil: the [rotor.airfoil] sub-table
};

enum class TrailedModel { tip_root, full_sheet };

/// How the wake starts at t = 0: from a prescribed hover wake (Landgrebe's tip-vortex
/// geometry, above the ground only), or impulsively from nothing.
enum class WakeStart { prescribed, impulsive };

/// How induced velocities are summed: every segment at every point, the Barnes-Hut treecode,
/// or whichever is faster for the sizes at hand (the tree for large wakes at many points).
enum class VelocitySum { direct, tree, automatic };

struct WakeSettings {
  double azimuth_step_deg = 15.0;  ///< wake.azimuth_step_deg: emission step, [1, 45]
  double turns = 21.0;             ///< wake.turns: wake age kept, rotor turns, (0, 200]
  TrailedModel trailed = TrailedModel::tip_root;  ///< wake.trailed: "tip_root" | "full_sheet"
  /// wake.near_wake_deg: age, deg of rotation, up to which the tip_root model keeps the full
  /// trailed sheet before rolling it up into the tip and root vortices, [0, 360].
  double near_wake_deg = 30.0;
  /// wake.far_wake_turns: rotor turns of prescribed far wake that continue each filament
  /// beyond the free wake's truncation age, [0, 200]; 0 leaves the wake open there. Each
  /// filament's last free turn is repeated, lowered each turn by the pitch of a vortex
  /// cylinder (it descends at v_h) and carried by the wind, down to one rotor radius above
  /// the ground (src/wake/far_wake.hpp).
  double far_wake_turns = 20.0;
  /// wake.ground_jet: in ground effect, continue each tip filament whose oldest free marker is
  /// on the ground as a prescribed wall jet (src/wake/ground_jet.hpp) out to 8 R; false leaves
  /// it open there. Off by default until the ground-effect sweep and the multi-rotor dust
  /// cases are re-measured with it (docs/validation.md, "Wall jet").
  bool ground_jet = false;
  double core_radius_chords = 0.1;   ///< wake.core_radius_chords: r_0 / chord, (0, 5]
  double squire_delta = 100.0;       ///< wake.squire_delta: turbulent-viscosity factor, [1, 1e4]
  double rtol = 1e-3;                ///< wake.rtol: ARKODE relative tolerance, [1e-10, 1e-1]
  double atol_m = 1e-2;              ///< wake.atol_m: ARKODE absolute tolerance, m, [1e-12, 1]
  /// wake.max_substeps: at most this many ARKODE steps per emission step, [1, 1e6]; a step
  /// that needs more fails (through the C API: DW_DISCARD, the call undone), which bounds
  /// the work of one frame of a coupled simulator.
  long max_substeps = 100000;
  WakeStart start = WakeStart::prescribed;  ///< wake.start: "prescribed" | "impulsive"
  /// wake.velocity: "direct" | "tree" | "auto". "auto" builds a tree from 2000 segments,
  /// 128 points and 2e6 segment-point pairs up, counts the work it would do and uses it
  /// where that predicts it at least 1.25 times faster than the direct sum.
  VelocitySum velocity = VelocitySum::automatic;
  /// wake.tree_theta: the tree's opening angle (cell radius over distance), (0, 1]. The RMS
  /// error relative to the direct sum grows about as theta^4: 4e-4 at 0.3 and 8e-4 at 0.35
  /// on the synthetic wake of the tests, 3e-5 to 2e-4 at 0.3 on Bo105 wakes.
  double tree_theta = 0.3;
};

struct GroundSettings {
  bool images = true;  ///< ground.images: method of images for the plane z = 0
  /// ground.bl_thickness_m: boundary-layer edge delta, m, (0, 10]; absent = 0.05 R of rotor 0.
  std::optional<double> bl_thickness_m;
};

struct OutputSettings {
  double average_turns = 3.0;  ///< output.average_turns: groundwash averaging, turns, (0, 200]
  double grid_extent_over_R = 3.0;  ///< output.grid_extent_over_R: grid half-width/R, (0, 100]
  int grid_points = 61;           ///< output.grid_points: ground grid points per side, [3, 1001]
  bool wake_snapshot = true;      ///< output.wake_snapshot: write wake.vtp at the end
  /// output.spec_table: write spec_8_2.md, the paper's direct-entrainment statements (SPEC
  /// 8.2) beside this run's numbers (for the Bo105 reference case with dust); the command
  /// `dustwake run` writes it, io::write_run does not
  bool spec_table = false;
};

/// [visibility]: the pilot's view through the dust (SPEC 6a), computed at every dust output time
/// and at the end of a run with [dust]. The eye is rotor 0's hub plus eye_offset_m (world axes),
/// or eye_m when given (needed when the case has no rotor; without either nothing is computed).
/// Rays fill a field of view of fov_horizontal_deg x fov_vertical_deg around the view axis in
/// equal steps of azimuth and elevation, columns x rows rays; the view axis points at heading_deg
/// (from +x, counterclockwise seen from above) and pitch_deg (above the horizontal; negative is
/// down).
struct VisibilitySettings {
  bool enabled = true;                         ///< visibility.enabled: compute pilot views
  Vec3Array eye_offset_m{1.5, 0.0, -1.0};      ///< visibility.eye_offset_m: eye - hub, m, each |.| <= 1000
  std::optional<Vec3Array> eye_m;              ///< visibility.eye_m: absolute eye, m, z >= 0
  double heading_deg = 0.0;                    ///< visibility.heading_deg: [-360, 360]
  double pitch_deg = -15.0;                    ///< visibility.pitch_deg: [-90, 90]
  double fov_horizontal_deg = 120.0;           ///< visibility.fov_horizontal_deg: (0, 360]
  double fov_vertical_deg = 60.0;              ///< visibility.fov_vertical_deg: (0, 180]
  int columns = 240;                           ///< visibility.columns: rays across, [1, 4000]
  int rows = 120;                              ///< visibility.rows: rays down, [1, 4000]
  /// visibility.cell_m: edge of the cubic cells the clusters' extinction is binned on, m,
  /// [0.01, 100] (coarsened by whole factors when the cloud would need more than 2^24 cells)
  double cell_m = 0.5;
  /// visibility.extinction_efficiency: Q_ext, [0, 10]; 2 for grains much larger than the
  /// wavelength (SPEC 6a)
  double extinction_efficiency = 2.0;
};

/// [ground_effect]: run the case at each hub height (and out of ground effect) and compare.
struct GroundEffectSweep {
  std::vector<double> z_over_R{0.75, 1.0, 1.5, 2.0};  ///< ground_effect.z_over_R, each in [0.3, 20]
  double revolutions = 10.0;  ///< ground_effect.revolutions: simulated turns per height, (0, 200]
};

struct Case {
  std::string source;  ///< where the case came from (file name or "<default>")
  /// preset: the named defaults the case was read with, "full" (none) or "realtime"
  std::string preset = "full";
  RunSettings run;
  AirSettings air;
  std::vector<RotorSpec> rotors;  ///< [[rotor]]: zero or more rotors
  WakeSettings wake;
  GroundSettings ground;
  OutputSettings output;
  std::optional<GroundEffectSweep> ground_effect;
  std::optional<DustSettings> dust;  ///< [dust]: absent = no dust
  VisibilitySettings visibility;     ///< [visibility]: used only with [dust]

  /// Boundary-layer edge height: ground.bl_thickness_m or 0.05 R of the first rotor (SPEC 2).
  double bl_thickness_m() const {
    if (ground.bl_thickness_m) return *ground.bl_thickness_m;
    return rotors.empty() ? 0.25 : 0.05 * rotors.front().radius_m;
  }
};

/// Parses and validates a TOML case. `overrides` are "key=value" strings (value in TOML
/// syntax, e.g. "rotor.0.hub_m=[0,0,9.8]") applied before validation. Throws CaseError.
Case parse_case(const std::string& toml_text, const std::vector<std::string>& overrides = {},
                const std::string& source_name = "<string>");

/// Reads a file and calls parse_case(). Throws CaseError (also for an unreadable file).
Case load_case_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// The embedded default case: the text of examples/bo105_hige.toml, compiled in.
const char* default_case_text();

}  // namespace dustwake
