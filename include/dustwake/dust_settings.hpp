// The [dust] table of a case: the sediment bed, the grains and what is written about them.
//
// Physics per SPEC sections 2-4 (the paper's section 4). Every quantity is SI except where a
// key's name says otherwise (diameters are given in micrometres in case files, _um, and held
// in metres here). A case without [dust] has no dust.
#pragma once

#include <array>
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
  double depth_m = 0.24;    ///< dust.bed.depth_m: erodible depth z_soil, (0, 100] (SPEC 0)
  double packing = 0.6;     ///< dust.bed.packing: solid volume fraction of the bed, (0, 0.74]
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

struct DustSettings {
  std::vector<SizeBin> bins{SizeBin{}};  ///< dust.diameter_um (one bin) or [[dust.size_bin]]
  double density_kg_m3 = 2650.0;  ///< dust.density_kg_m3: grain density rho_p, (0, 2e4]
  DragLaw drag = DragLaw::schiller_naumann;  ///< dust.drag: "schiller_naumann" | "stokes"
  bool turbulence = true;         ///< dust.turbulence: Teunissen fluctuations below delta
  double threshold_A = 0.1109;    ///< dust.threshold_A: Shao-Lu A (paper Eq. 5), (0, 10]
  double cohesion_beta = 3e-4;    ///< dust.cohesion_beta: Shao-Lu beta, kg/s^2, [0, 1]
  std::optional<BedSettings> bed;             ///< dust.bed (absent: no bed)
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
};

}  // namespace dustwake
