// The [dust] table of a case: the sediment bed, the grains and what is written about them.
//
// Physics per SPEC sections 2-4 (the paper's section 4). Every quantity is SI except where a
// key's name says otherwise (diameters are given in micrometres in case files, _um, and held
// in metres here). A case without [dust] has no dust.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace dustwake {

/// One size class of the bed: grains of one diameter, a share of the bed's mass.
struct SizeBin {
  double diameter_m = 100e-6;  ///< dust.size_bin.N.diameter_um (um in the file), [0.1, 1e4] um
  double mass_fraction = 1.0;  ///< dust.size_bin.N.mass_fraction, (0, 1]; the bins sum to 1
};

/// How a bed cluster's weight (the real grains it stands for) is set.
enum class BedWeights {
  unit,  ///< every cluster is one grain: the paper's particle model
  mass,  ///< from the bed's physical mass: areal density x area x mass fraction / clusters
};

/// dust.bed: clusters placed uniformly at random on a square centred under a point.
struct BedSettings {
  double size_m = 70.0;     ///< dust.bed.size_m: side L of the square, (0, 1e4]
  long particles = 20000;   ///< dust.bed.particles: clusters per size class, [0, 1e8]
  /// dust.bed.center_m: centre of the square [x, y], m; absent = under rotor 0's hub
  std::optional<std::array<double, 2>> center_m;
  BedWeights weights = BedWeights::unit;  ///< dust.bed.weights: "unit" | "mass"
  double depth_m = 0.24;    ///< dust.bed.depth_m: erodible depth below the surface, (0, 100]
  double packing = 0.6;     ///< dust.bed.packing: solid volume fraction of the bed, (0, 0.74]
  /// dust.bed.surface_height_m: height z_s of the soil surface above the image plane z = 0,
  /// where grains rest, impact and deposit, m, [0, delta). The paper's reference cases use
  /// 0.24 m, 1 cm below delta = 0.25 m (SPEC 0); 0 puts the surface at the image plane.
  double surface_height_m = 0.0;
};

/// dust.cluster.N: a cluster placed by hand (a seeded cloud, a test particle).
struct ExplicitCluster {
  std::array<double, 3> position_m{0.0, 0.0, 0.0};  ///< position_m, z >= 0
  std::array<double, 3> velocity_mps{0.0, 0.0, 0.0};  ///< velocity_mps, each |.| <= 1000
  /// diameter_um (um in the file), [0.1, 1e4] um; default dust.diameter_um, else 100 um
  double diameter_m = 100e-6;
  double density_kg_m3 = 2650.0;  ///< density_kg_m3, default dust.density_kg_m3
  double weight = 1.0;            ///< weight: real grains it stands for, [0, 1e30]
};

enum class DragLaw { schiller_naumann, stokes };

/// The near-ground turbulence a grain sees (dust.turbulence_model; SPEC 2).
enum class TurbulenceModel {
  langevin,  ///< Thomson's (1987) well-mixed Langevin model: the fluctuation carried from step
             ///< to step with a Lagrangian time scale, the surface layer below delta and the
             ///< wall jet above it (src/dust/langevin_turbulence.hpp)
  paper,     ///< the paper's Eq. 17 (SPEC 2): zeta T Vbar redrawn every step, below delta only
};

/// How an impact's ejecta are carried (SPEC 5, 6).
enum class BombardmentMode {
  particle,  ///< the paper's: integer ejecta (unbiased stochastic rounding of N_B), one
             ///< cluster each with the impacting cluster's weight, Box-Muller velocities
  cluster,   ///< fractional N_B: where N_B + 1 > K, K clusters carry all the grains that
             ///< leave (sigma points or draws, exact weight, momentum and covariance); where
             ///< N_B + 1 <= K, particle mode's outcome, each grain a cluster of weight w
};

/// How the K ejecta clusters of cluster mode get their velocities.
enum class EjectaSpawning {
  sigma_points,  ///< 4 points on a tetrahedron: mean and covariance reproduced exactly
  sampled,       ///< K normal draws, shifted and scaled so mean and variances are exact
};

/// How an impact's ejecta are counted and launched (dust.bombardment.splash).
enum class SplashModel {
  paper,   ///< the paper's: Lu-Shao crater (Eqs. 18-19), the N_B + 1 grains sharing V_R (25-30)
  energy,  ///< count bounded by the impact's energy and momentum (src/dust/splash_energy.hpp)
};

/// The impacting grain under splash = "paper" (dust.bombardment.impactor; SPEC 5 (a)).
enum class ImpactorRole {
  shares,    ///< one of the N_B + 1 grains sharing V_R (Eqs. 26, 30)
  rebounds,  ///< keeps Eq. 20's V_R; the N_B ejecta are drawn from Eqs. 26, 30 as before
};

/// An impacting grain that cannot rise (dust.bombardment.stopped_impactor; SPEC 5 (b)).
enum class StoppedImpactor {
  surface,  ///< rests on the surface, liftable again by SPEC 4
  bed,      ///< joins the bed's erodible store of its ground cell, as ejecta that cannot rise
            ///< do (outside the bed's cells, where there is no store, it rests on the surface)
};

/// How particle mode makes the count an integer (dust.bombardment.ejecta_rounding; SPEC 5 (c)).
enum class EjectaRounding {
  stochastic,  ///< floor(N) + 1 with probability frac(N): unbiased
  truncate,    ///< floor(N)
};

/// The energy splash's parameters (splash = "energy"; src/dust/splash_energy.hpp). Keys in
/// [dust.bombardment]; the defaults are dustwake's, of the order of splash experiments.
struct SplashEnergySettings {
  /// rebound_probability_max: B of P_r = B (1 - exp(-gamma |V0|)), [0, 1] (Anderson & Haff
  /// 1991: 0.94)
  double rebound_probability_max = 0.94;
  /// rebound_probability_rate_s_per_m: gamma of P_r, s/m, (0, 100] (Anderson & Haff 1991: 2)
  double rebound_probability_rate_s_per_m = 2.0;
  /// splash_energy_loss: fraction of the energy left to the bed (impact less rebound) that is
  /// lost before it ejects grains, [0, 1)
  double energy_loss = 0.8;
  /// splash_momentum_loss: fraction of the horizontal momentum left to the bed that is lost
  /// before it ejects grains, [0, 1)
  double momentum_loss = 0.6;
  /// ejection_speed_ratio: mean ejection speed over sqrt(g d), (0, 1000]
  double ejection_speed_ratio = 4.0;
  /// ejection_speed_log_sd: standard deviation of the log of the ejection speed, [0, 3]
  double ejection_speed_log_sd = 0.5;
  /// ejection_angle_deg: elevation of the ejecta's velocity above the impact's horizontal
  /// direction, deg, (0, 90]
  double ejection_angle_deg = 60.0;
};

/// The most ground cells a side of the bed that dust.bombardment.bed_cell_m may make: 1e8
/// cells, 0.8 GB for each size class (a 70 m bed in 7 mm cells).
inline constexpr long kMaxBedCellsPerSide = 10000;

/// dust.bombardment: impacts make craters, rebound and ejecta (SPEC 5; paper section 5).
/// The table's presence switches bombardment on; without it an impact deposits the cluster.
struct BombardmentSettings {
  BombardmentMode mode = BombardmentMode::cluster;  ///< mode: "particle" | "cluster"
  /// plastic_pressure_pa: P_s of the bed, Pa, (0, 1e8] (SPEC 5: 1000 Pa, the paper's value)
  double plastic_pressure_pa = 1000.0;
  double friction = 0.14;     ///< friction: Coulomb coefficient f of Eq. 20, [0, 10]
  double restitution = 0.6;   ///< restitution: e of Eq. 20, [0, 1]
  EjectaSpawning spawning = EjectaSpawning::sigma_points;  ///< spawning: "sigma_points" | "sampled"
  /// ejecta_clusters: K of "sampled", [2, 64] (sigma points: 4); an impact with N_B + 1 <= K
  /// draws particle mode's outcome instead
  int ejecta_clusters = 4;
  /// bed_cell_m: edge of the ground cells whose erodible mass ejection depletes, m, (0, 100],
  /// and at least dust.bed.size_m / kMaxBedCellsPerSide
  double bed_cell_m = 1.0;
  /// max_impacts_per_step: impacts one cluster may have within one step before it is put to
  /// rest (a grain bouncing ever lower in a single step), [1, 1000]
  int max_impacts_per_step = 20;
  /// repose_angle_deg: the angle of repose of the bed's surface, deg, (0, 89]; about 32 for dry
  /// sand. Where deposits make the surface between neighbouring ground cells steeper, mass
  /// slides downhill until it is not (src/dust/bed_slump.hpp). Absent = the bed never slumps.
  std::optional<double> repose_angle_deg;
  /// slump_interval_steps: dust steps between two slumping passes, [1, 1e6] (with
  /// repose_angle_deg; every step by default)
  long slump_interval_steps = 1;
  SplashModel splash = SplashModel::paper;  ///< splash: "paper" | "energy"
  ImpactorRole impactor = ImpactorRole::shares;  ///< impactor: "shares" | "rebounds" (paper)
  /// stopped_impactor: "surface" | "bed" (both splashes, both modes)
  StoppedImpactor stopped_impactor = StoppedImpactor::surface;
  /// ejecta_rounding: "stochastic" | "truncate" (particle mode, and cluster mode's impacts
  /// with few enough grains to draw particle mode's outcome)
  EjectaRounding ejecta_rounding = EjectaRounding::stochastic;
  SplashEnergySettings energy;  ///< the energy splash's keys (splash = "energy")
};

/// dust.merge: keeps the live-cluster count under a budget (SPEC 6, velocity-coincidence pair
/// merge). The table's presence switches merging on; bombardment in cluster mode always merges
/// (with these defaults when the table is absent), since every impact there spawns clusters.
struct MergeSettings {
  long budget = 1000000;          ///< budget: live clusters above which a pass merges, [10, 1e9]
  long per_cell_cap = 64;         ///< per_cell_cap: clusters per cell, class and state, [3, 1e9]
  double cell_size_m = 0.5;       ///< cell_size_m: spatial cell edge, m, (0, 1000]
  double velocity_bin_mps = 1.0;  ///< velocity_bin_mps: velocity cell edge, m/s, (0, 1000]
};

/// dust.flux_gates.N: a vertical surface across the bed through which the weighted mass of the
/// clusters crossing it is counted, with its sign, per unit width (flux.csv).
struct FluxGate {
  enum class Shape {
    plane_x,  ///< x_m: the plane x = position_m, flux positive in +x, per the bed's side
    ring,     ///< r_m: the cylinder r = position_m around the bed centre, positive outward,
              ///< per 2 pi r
  };
  Shape shape = Shape::plane_x;
  /// x_m (any finite, m) or r_m (m, (0, 1e5]): the plane's x or the ring's radius
  double position_m = 0.0;
};

/// The most nodes dust.velocity_grid may have: 2e7 nodes hold 480 MB of samples.
inline constexpr double kMaxVelocityGridNodes = 2e7;

/// Cells of a velocity-grid edge `length_m` long at `spacing_m`: enough to reach its end (a
/// millionth of a cell of slack, so that a length that is a whole number of cells does not
/// get one more from rounding), at least 1.
inline double velocity_grid_cells(double length_m, double spacing_m) {
  return std::max(1.0, std::ceil(length_m / spacing_m - 1e-6));
}

/// dust.velocity_grid: the carrier's velocity (wind, wakes, blades and images, as
/// Simulation::velocity gives it) sampled on a regular grid over the ground every
/// refresh_steps steps and interpolated trilinearly to the points the dust asks for; points
/// outside the grid get the direct evaluation. For the many-cluster case: a refresh costs one
/// direct evaluation per node, so the grid pays when the clusters outnumber the nodes over the
/// refresh_steps steps it is held. The table's presence switches it on (refresh_steps = 0
/// turns it off again); without it the dust gets the direct evaluation at every point.
struct VelocityGridSettings {
  /// refresh_steps: steps between samplings, [0, 1e6]; the samples of a step k n hold over
  /// steps k n .. k n + n - 1; 0 = off
  long refresh_steps = 1;
  double spacing_m = 0.5;           ///< spacing_m: horizontal node spacing, m, (0, 100]
  double vertical_spacing_m = 0.5;  ///< vertical_spacing_m: vertical node spacing, m, (0, 100]
  /// height_m: top of the grid, m, above the boundary-layer edge delta (its bottom layer, where
  /// the bed clusters ask), at most 1e4; the top layer is the first at or above height_m
  double height_m = 3.0;
  /// half_width_m: half side of the grid's square around the bed centre, m, (0, 1e5]; absent =
  /// half of dust.bed.size_m (required without a bed). The edge nodes are the first at or
  /// beyond it.
  std::optional<double> half_width_m;
};

/// Nodes along x, y and z of a velocity grid of `g` over a square of half side `half_m` from
/// the boundary-layer edge `delta_m` up: the first node lines at or beyond each edge. The
/// one count for the parser's size check and the grid's layout (sim::velocity_grid_layout).
inline std::array<double, 3> velocity_grid_nodes(const VelocityGridSettings& g, double half_m,
                                                 double delta_m) {
  const double side = velocity_grid_cells(2.0 * half_m, g.spacing_m) + 1.0;
  return {side, side, velocity_grid_cells(g.height_m - delta_m, g.vertical_spacing_m) + 1.0};
}

/// dust.lift_off: when a resting cluster leaves the ground.
enum class LiftOffModel {
  threshold,  ///< every resting cluster with u* > u*t leaves within the step (SPEC 4)
  rate,       ///< with probability 1 - exp(-r dt): r the aerodynamic entrainment rate per
              ///< grain, Anderson & Haff (1991) (src/dust/lift_off_rate.hpp)
};

/// [dust.coupling]: the grains slow the air near the ground (two-way coupling in the near-
/// ground layer; src/dust/grain_borne_stress.hpp). Per ground cell, the horizontal momentum
/// the air gives the moving grains below delta + saltation_height_m per unit time and area is
/// the grain-borne stress tau_p (Owen 1964; Anderson & Haff 1991); the bed then feels
/// tau - tau_p, bounded below by floor_fraction tau and relaxed over relaxation_s. The wake
/// stays one-way. The table's presence switches it on; it needs a dust.bed.
struct CouplingSettings {
  /// cell_m: edge of the ground cells over the bed's square, m, (0, 100], and at least
  /// dust.bed.size_m / kMaxBedCellsPerSide (the side is divided evenly, as for bombardment)
  double cell_m = 1.0;
  /// saltation_height_m: height above delta up to which moving grains count, m, [0, 100]
  double saltation_height_m = 0.1;
  /// relaxation_s: time over which the bed's stress follows tau - tau_p, s, (0, 100]
  double relaxation_s = 0.1;
  /// floor_fraction: the bed's stress is at least floor_fraction x tau, [0, 1]
  double floor_fraction = 0.0;
};

struct DustSettings {
  std::vector<SizeBin> bins{SizeBin{}};  ///< dust.diameter_um (one bin) or [[dust.size_bin]]
  double density_kg_m3 = 2650.0;  ///< dust.density_kg_m3: grain density rho_p, (0, 2e4]
  DragLaw drag = DragLaw::schiller_naumann;  ///< dust.drag: "schiller_naumann" | "stokes"
  bool turbulence = true;         ///< dust.turbulence: turbulent fluctuations on or off
  /// dust.turbulence_model: "langevin" (default) | "paper"
  TurbulenceModel turbulence_model = TurbulenceModel::langevin;
  double threshold_A = 0.1109;    ///< dust.threshold_A: Shao-Lu A (paper Eq. 5), (0, 10]
  double cohesion_beta = 3e-4;    ///< dust.cohesion_beta: Shao-Lu beta, kg/s^2, [0, 1]
  std::optional<BedSettings> bed;             ///< dust.bed (absent: no bed)
  /// The soil surface's height above the image plane, m: dust.bed.surface_height_m, or 0
  /// without a bed.
  double surface_height_m() const { return bed ? bed->surface_height_m : 0.0; }
  std::vector<ExplicitCluster> clusters;      ///< [[dust.cluster]]
  /// dust.domain_half_width_m: clusters farther than this from the bed centre in x or y
  /// leave the domain, (0, 1e5]; absent = the bed's half side + 0.5 x its side (or 1000 m).
  std::optional<double> domain_half_width_m;
  double domain_top_m = 200.0;    ///< dust.domain_top_m: clusters above leave, (0, 1e5]
  /// dust.output_times_s: times at which histograms and a cluster snapshot are written.
  std::vector<double> output_times_s;
  /// dust.track_points_m: [x, y] start points on the ground of tracked clusters (one per size
  /// class each, weight 0 so they do not change any statistic); their paths go to CSV.
  std::vector<std::array<double, 2>> track_points_m;
  std::optional<BombardmentSettings> bombardment;  ///< [dust.bombardment] (absent: none)
  std::optional<MergeSettings> merge;              ///< [dust.merge] (absent: no merging)
  /// [dust.velocity_grid] (absent: the air velocity of every point is evaluated directly)
  std::optional<VelocityGridSettings> velocity_grid;
  /// dust.events_window_s: [t0, t1], s: events inside it go to events.csv (absent: none)
  std::optional<std::array<double, 2>> events_window_s;
  long events_max_rows = 1000000;  ///< dust.events_max_rows: rows of events.csv, [1, 1e9]
  /// dust.step_interval: wake steps per dust step, [1, 1000]. With n > 1 the dust steps once
  /// every n wake steps (at steps 0, n, 2n, ...), by n dt, in the carrier's velocity at the
  /// start of that step, held over it, as for n = 1: the relaxation (SPEC 3, Eq. 15) is exact
  /// for a held flow at any dt, so what n changes is how often the flow is read. Between dust
  /// steps the dust's clock leads the wake's by up to (n - 1) dt.
  long step_interval = 1;
  /// [dust.coupling] (absent: the air does not feel the grains)
  std::optional<CouplingSettings> coupling;
  LiftOffModel lift_off = LiftOffModel::threshold;  ///< dust.lift_off: "threshold" | "rate"
  /// dust.lift_off_coefficient: zeta of "rate", N_a = zeta (tau - tau_t) grains per m^2 and s
  /// (Anderson & Haff 1991), grains per N s, (0, 1e15]; required with "rate" (no default:
  /// the published values span orders of magnitude, docs/case_keys.md)
  double lift_off_coefficient = 0.0;
  /// dust.flux_gates: where the horizontal mass flux of the clusters is counted (flux.csv),
  /// in the order given; empty = none.
  std::vector<FluxGate> flux_gates;
  /// dust.flux_interval_s: the interval over which flux.csv averages the gates' flux, s,
  /// (0, 3600]
  double flux_interval_s = 0.1;
};

}  // namespace dustwake
