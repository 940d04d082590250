// The pilot's view (SPEC 6a): extinction binned on cubic cells, rays marched through them.
#include "sim/pilot_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "field/omp_threads.hpp"

namespace dustwake {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

long cell_of(double x, double h) { return static_cast<long>(std::floor(x / h)); }

}  // namespace

PilotCamera PilotCamera::from_settings(const VisibilitySettings& v,
                                       const std::array<double, 3>& eye) {
  PilotCamera c;
  c.eye_m = eye;
  c.heading_rad = v.heading_deg * kDeg;
  c.pitch_rad = v.pitch_deg * kDeg;
  c.fov_horizontal_rad = v.fov_horizontal_deg * kDeg;
  c.fov_vertical_rad = v.fov_vertical_deg * kDeg;
  c.columns = v.columns;
  c.rows = v.rows;
  return c;
}

double PilotCamera::ray_azimuth(int column) const {
  return 0.5 * fov_horizontal_rad - (column + 0.5) * fov_horizontal_rad / columns;
}

double PilotCamera::ray_elevation(int row) const {
  return 0.5 * fov_vertical_rad - (row + 0.5) * fov_vertical_rad / rows;
}

std::array<double, 3> PilotCamera::ray_direction(int row, int column) const {
  const double a = ray_azimuth(column), e = ray_elevation(row);
  // Camera frame: x along the view axis, y to the left, z up.
  const double x = std::cos(e) * std::cos(a), y = std::cos(e) * std::sin(a), z = std::sin(e);
  // Pitch: rotation about the camera's y axis, positive tilting the axis up.
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  const double x1 = x * cp - z * sp, z1 = x * sp + z * cp;
  // Heading: rotation about z, counterclockwise seen from above.
  const double ch = std::cos(heading_rad), sh = std::sin(heading_rad);
  return {x1 * ch - y * sh, x1 * sh + y * ch, z1};
}

ExtinctionGrid::ExtinctionGrid(const ClusterStore& s, double cell_m, double q_ext,
                               std::size_t max_cells)
    : h_(cell_m) {
  std::array<double, 3> lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  bool any = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!is_mobilised(s.state[i]) || !(s.weight[i] > 0.0)) continue;
    const double p[3] = {s.x[i], s.y[i], s.z[i]};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
    any = true;
  }
  if (!any) return;
  // Coarsen by whole factors until the bounding box fits in max_cells.
  for (double factor = 1.0;; factor += 1.0) {
    h_ = cell_m * factor;
    double cells = 1.0;
    for (int a = 0; a < 3; ++a) {
      lo_[a] = cell_of(lo[a], h_);
      n_[a] = cell_of(hi[a], h_) - lo_[a] + 1;
      cells *= double(n_[a]);
    }
    if (cells <= double(max_cells)) break;
  }
  sigma_.assign(std::size_t(n_[0] * n_[1] * n_[2]), 0.0);
  const double volume = h_ * h_ * h_;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!is_mobilised(s.state[i]) || !(s.weight[i] > 0.0)) continue;
    const long ci = std::clamp(cell_of(s.x[i], h_) - lo_[0], 0L, n_[0] - 1);
    const long cj = std::clamp(cell_of(s.y[i], h_) - lo_[1], 0L, n_[1] - 1);
    const long ck = std::clamp(cell_of(s.z[i], h_) - lo_[2], 0L, n_[2] - 1);
    // SPEC 6a: sigma = sum over clusters of w Q_ext pi d^2 / 4 per unit volume.
    const double d = s.diameter[i];
    sigma_[std::size_t((ck * n_[1] + cj) * n_[0] + ci)] +=
        s.weight[i] * q_ext * kPi * d * d / 4.0 / volume;
  }
}

double ExtinctionGrid::sigma_at_cell(long i, long j, long k) const {
  i -= lo_[0];
  j -= lo_[1];
  k -= lo_[2];
  if (sigma_.empty() || i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2])
    return 0.0;
  return sigma_[std::size_t((k * n_[1] + j) * n_[0] + i)];
}

double ExtinctionGrid::optical_depth(const std::array<double, 3>& o,
                                     const std::array<double, 3>& d, double s_max) const {
  if (sigma_.empty() || !(s_max > 0.0)) return 0.0;
  // The part of the ray inside the grid's box (slab method).
  double t0 = 0.0, t1 = s_max;
  for (int a = 0; a < 3; ++a) {
    const double b0 = double(lo_[a]) * h_, b1 = double(lo_[a] + n_[a]) * h_;
    if (d[a] == 0.0) {
      if (o[a] < b0 || o[a] > b1) return 0.0;
      continue;
    }
    double ta = (b0 - o[a]) / d[a], tb = (b1 - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t0 < t1)) return 0.0;
  // Voxel traversal (Amanatides & Woo 1987): from cell to cell, each crossing's exact length.
  // The first cell: the one the ray goes into from the entry point (a point on a cell face
  // belongs to the cell on the side the ray moves to).
  std::array<long, 3> cell{}, step{};
  for (int a = 0; a < 3; ++a) {
    const double p = (o[a] + d[a] * t0) / h_;
    step[a] = d[a] > 0.0 ? 1 : (d[a] < 0.0 ? -1 : 0);
    const long c = step[a] < 0 ? static_cast<long>(std::ceil(p)) - 1 : static_cast<long>(std::floor(p));
    cell[a] = std::clamp(c - lo_[a], 0L, n_[a] - 1);
  }
  const auto next_crossing = [&](int a) {
    if (step[a] == 0) return kInf;
    const double boundary = double(lo_[a] + cell[a] + (step[a] > 0 ? 1 : 0)) * h_;
    return (boundary - o[a]) / d[a];
  };
  std::array<double, 3> t_next{next_crossing(0), next_crossing(1), next_crossing(2)};
  double t = t0, tau = 0.0;
  while (t < t1) {
    const int a = t_next[0] <= t_next[1] ? (t_next[0] <= t_next[2] ? 0 : 2)
                                         : (t_next[1] <= t_next[2] ? 1 : 2);
    const double tn = std::min(std::max(t_next[a], t), t1);
    tau += sigma_[std::size_t((cell[2] * n_[1] + cell[1]) * n_[0] + cell[0])] * (tn - t);
    t = tn;
    if (t >= t1) break;
    cell[a] += step[a];
    if (cell[a] < 0 || cell[a] >= n_[a]) break;
    t_next[a] = next_crossing(a);
  }
  return tau;
}

PilotView compute_pilot_view(const ClusterStore& clusters, const PilotCamera& camera,
                             double cell_m, double q_ext, double time_s, int threads) {
  const ExtinctionGrid grid(clusters, cell_m, q_ext);
  PilotView v;
  v.time_s = time_s;
  v.camera = camera;
  v.cell_m = grid.cell_m();
  const int rows = camera.rows, cols = camera.columns;
  v.transmittance.assign(std::size_t(rows) * std::size_t(cols), 1.0);
  if (!grid.empty()) {
#pragma omp parallel for schedule(dynamic) num_threads(field::omp_threads(threads))
    for (int r = 0; r < rows; ++r)
      for (int col = 0; col < cols; ++col) {
        const std::array<double, 3> dir = camera.ray_direction(r, col);
        // A ray that points down ends at the ground z = 0 (SPEC 0); one from an eye at or
        // below the ground sees nothing of the air there.
        double s_max = kInf;
        if (dir[2] < 0.0) s_max = std::max(0.0, -camera.eye_m[2] / dir[2]);
        // SPEC 6a, Beer-Lambert: T = exp(-integral of sigma ds).
        v.transmittance[std::size_t(r) * std::size_t(cols) + std::size_t(col)] =
            std::exp(-grid.optical_depth(camera.eye_m, dir, s_max));
      }
  }
  std::size_t obscured = 0;
  double sum = 0.0;
  for (double t : v.transmittance) {
    obscured += t < kObscuredBelow ? 1 : 0;
    sum += t;
  }
  const double n = double(v.transmittance.size());
  v.obscured_fraction = double(obscured) / n;
  v.mean_transmittance = sum / n;
  return v;
}

namespace sim {

bool pilot_eye(const Case& c, double t, std::array<double, 3>& eye) {
  const VisibilitySettings& v = c.visibility;
  if (!v.enabled) return false;
  if (v.eye_m) {
    eye = *v.eye_m;
    return true;
  }
  if (c.rotors.empty()) return false;
  const RotorSpec& r = c.rotors.front();
  for (int a = 0; a < 3; ++a) eye[a] = r.hub_m[a] + r.hub_velocity_mps[a] * t + v.eye_offset_m[a];
  return true;
}

std::vector<PilotView> pilot_views(const Case& c, const std::vector<CloudSnapshot>& snapshots) {
  std::vector<PilotView> views;
  for (const CloudSnapshot& snap : snapshots) {
    std::array<double, 3> eye{};
    if (!pilot_eye(c, snap.time_s, eye)) break;
    views.push_back(compute_pilot_view(snap.clusters,
                                       PilotCamera::from_settings(c.visibility, eye),
                                       c.visibility.cell_m, c.visibility.extinction_efficiency,
                                       snap.time_s, c.run.threads));
  }
  return views;
}

}  // namespace sim
}  // namespace dustwake
