// dustwake::compute_pilot_view: the pilot's view through the dust cloud (SPEC 6a): Beer-Lambert transmittance along a fan
// of rays from the pilot's eye.
//
// The clusters' extinction is binned on a grid of cubic cells (cell edges on multiples of the
// cell size, so the grid is the same whatever part of space the cloud fills), and every ray
// is marched through the cells it crosses (Amanatides & Woo voxel traversal) with the exact
// length of each crossing, so that the optical depth of a ray is exact for the binned field.
// Only mobilised clusters (boundary layer or airborne) count: grains resting on the bed are
// the ground the pilot sees, not dust in the air. A ray ends at the ground z = 0 (SPEC 0).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/cluster_store.hpp"

namespace dustwake {

/// The camera: where the rays start and the directions they fan out over.
struct PilotCamera {
  std::array<double, 3> eye_m{0.0, 0.0, 0.0};  ///< eye position, m
  double heading_rad = 0.0;   ///< azimuth of the view axis from +x, counterclockwise from above
  double pitch_rad = 0.0;     ///< elevation of the view axis above the horizontal (negative: down)
  double fov_horizontal_rad = 0.0;  ///< full width of the field of view, rad
  double fov_vertical_rad = 0.0;    ///< full height of the field of view, rad
  int columns = 1;            ///< rays across (left to right)
  int rows = 1;               ///< rays down (top to bottom)

  /// The camera of `v` with its eye at `eye` (angles converted from degrees).
  static PilotCamera from_settings(const VisibilitySettings& v, const std::array<double, 3>& eye);

  /// Angles of ray (row, column) relative to the view axis, rad: azimuth positive to the left,
  /// elevation positive up; the centres of equal steps over the field of view.
  double ray_azimuth(int column) const;
  double ray_elevation(int row) const;
  /// Unit direction of ray (row, column) in world axes: the camera-frame direction
  /// (cos e cos a, cos e sin a, sin e) (x forward, y left, z up) pitched then headed.
  std::array<double, 3> ray_direction(int row, int column) const;
};

/// Extinction coefficient sigma (1/m) of a set of clusters, binned on cubic cells (SPEC 6a):
/// per cell, sum over its mobilised clusters of w Q_ext pi d^2 / 4, over the cell volume.
class ExtinctionGrid {
 public:
  /// Bins the mobilised clusters of `s` on cells of edge `cell_m` (m) with extinction
  /// efficiency `q_ext`. When the cloud's bounding box would need more than `max_cells`
  /// cells the edge is multiplied by the smallest whole factor that fits.
  ExtinctionGrid(const ClusterStore& s, double cell_m, double q_ext,
                 std::size_t max_cells = std::size_t(1) << 24);

  /// integral of sigma ds along origin + s dir, s from 0 to s_max (m); dir need not be unit
  /// length (s is then in units of |dir|, and the lengths are scaled accordingly).
  double optical_depth(const std::array<double, 3>& origin, const std::array<double, 3>& dir,
                       double s_max) const;

  double cell_m() const { return h_; }
  bool empty() const { return sigma_.empty(); }
  /// sigma of the cell with integer indices (i, j, k) (world cell floor(x / h), ...); 0 outside.
  double sigma_at_cell(long i, long j, long k) const;

 private:
  double h_;
  std::array<long, 3> lo_{0, 0, 0};  // world cell index of the grid's first cell
  std::array<long, 3> n_{0, 0, 0};   // cells per axis
  std::vector<double> sigma_;        // 1/m, x fastest
};

/// One pilot's view: the transmittance of every ray.
struct PilotView {
  double time_s = 0.0;
  PilotCamera camera;
  double cell_m = 0.0;                ///< cell edge actually used, m
  std::vector<double> transmittance;  ///< T = exp(-tau), rows x columns, row 0 at the top
  double obscured_fraction = 0.0;     ///< fraction of rays with T < kObscuredBelow
  double mean_transmittance = 1.0;
};

/// A ray counts as obscured when less than half its light gets through.
constexpr double kObscuredBelow = 0.5;

/// The view of `clusters` from `camera` (SPEC 6a: T = exp(-integral sigma ds), Beer-Lambert),
/// its rays traced on `threads` threads (0: OpenMP's default).
PilotView compute_pilot_view(const ClusterStore& clusters, const PilotCamera& camera,
                             double cell_m, double q_ext, double time_s, int threads = 0);

}  // namespace dustwake
