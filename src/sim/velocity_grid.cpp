// VelocityGrid: sampling on the nodes and trilinear interpolation (velocity_grid.hpp).
#include "sim/velocity_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dust/bed_layout.hpp"
#include "field/omp_threads.hpp"

namespace dustwake::sim {

GridLayout velocity_grid_layout(const Case& c) {
  const DustSettings& d = *c.dust;
  const VelocityGridSettings& g = *d.velocity_grid;
  const std::array<double, 2> centre = dust::bed_centre(c);  // the bed's square
  // The parser requires half_width_m without a bed.
  const double half = g.half_width_m ? *g.half_width_m : 0.5 * d.bed->size_m;
  const double delta = c.bl_thickness_m();
  GridLayout l;
  // The cells are spacing_m wide and the square is centred: its edges are at +-cells/2 x
  // spacing, the first node lines at or beyond +-half (velocity_grid_cells).
  const double cells = velocity_grid_cells(2.0 * half, g.spacing_m);
  l.origin_m = {centre[0] - 0.5 * cells * g.spacing_m, centre[1] - 0.5 * cells * g.spacing_m,
                delta};
  l.spacing_m = {g.spacing_m, g.spacing_m, g.vertical_spacing_m};
  const std::array<double, 3> axes = velocity_grid_nodes(g, half, delta);
  l.nodes = {std::size_t(axes[0]), std::size_t(axes[1]), std::size_t(axes[2])};
  return l;
}

VelocityGrid::VelocityGrid(const GridLayout& layout) : layout_(layout) {
  for (int a = 0; a < 3; ++a) {
    if (layout.nodes[a] < 2)
      throw std::invalid_argument("VelocityGrid: at least 2 nodes on each axis");
    if (!(layout.spacing_m[a] > 0.0) || !std::isfinite(layout.spacing_m[a]))
      throw std::invalid_argument("VelocityGrid: the spacing must be positive and finite");
  }
}

std::size_t VelocityGrid::node_count() const {
  return layout_.nodes[0] * layout_.nodes[1] * layout_.nodes[2];
}

void VelocityGrid::sample(const AirVelocity& field) {
  const auto [nx, ny, nz] = layout_.nodes;
  std::vector<double> nodes;
  nodes.reserve(3 * node_count());
  // Node coordinates as origin + index x spacing, the form interpolate() inverts.
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i)
        nodes.insert(nodes.end(), {layout_.origin_m[0] + double(i) * layout_.spacing_m[0],
                                   layout_.origin_m[1] + double(j) * layout_.spacing_m[1],
                                   layout_.origin_m[2] + double(k) * layout_.spacing_m[2]});
  std::vector<double> s(nodes.size(), 0.0);
  field(nodes.data(), node_count(), s.data());
  samples_ = std::move(s);
}

void VelocityGrid::interpolate(const double* p, double* v) const {
  std::size_t cell[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - layout_.origin_m[a]) / layout_.spacing_m[a];  // in [0, n - 1]
    cell[a] = std::min(std::size_t(u), layout_.nodes[a] - 2);  // the top face: the last cell
    t[a] = u - double(cell[a]);
  }
  const std::size_t nx = layout_.nodes[0], ny = layout_.nodes[1];
  const std::size_t base = (cell[2] * ny + cell[1]) * nx + cell[0];
  const std::size_t step[3] = {1, nx, nx * ny};
  double out[3] = {0.0, 0.0, 0.0};
  // Trilinear: the 8 corners weighted by the products of (1 - t) and t along each axis.
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1.0;
    std::size_t node = base;
    for (int a = 0; a < 3; ++a) {
      const bool upper = (corner >> a) & 1;
      w *= upper ? t[a] : 1.0 - t[a];
      if (upper) node += step[a];
    }
    for (int c = 0; c < 3; ++c) out[c] += w * samples_[3 * node + c];
  }
  v[0] = out[0];
  v[1] = out[1];
  v[2] = out[2];
}

void VelocityGrid::velocity(const double* points, std::size_t n, double* velocity,
                            const AirVelocity& direct, int threads) {
  if (!sampled()) throw std::logic_error("VelocityGrid::velocity before sample()");
  inside_.assign(n, 0);
  const auto within = [this](const double* p) {
    for (int a = 0; a < 3; ++a) {
      const double u = (p[a] - layout_.origin_m[a]) / layout_.spacing_m[a];
      // Written so that a nan coordinate is outside (it then goes to the direct sum).
      if (!(u >= 0.0 && u <= double(layout_.nodes[a] - 1))) return false;
    }
    return true;
  };
  // Every point reads only the samples and writes only its own slots.
#pragma omp parallel for schedule(static) num_threads(field::omp_threads(threads))
  for (long i = 0; i < long(n); ++i) {
    const double* p = points + 3 * i;
    if (within(p)) {
      inside_[std::size_t(i)] = 1;
      interpolate(p, velocity + 3 * i);
    }
  }
  outside_points_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (!inside_[i])
      outside_points_.insert(outside_points_.end(), points + 3 * i, points + 3 * i + 3);
  last_outside_ = outside_points_.size() / 3;
  if (last_outside_ == 0) return;
  outside_velocity_.assign(outside_points_.size(), 0.0);
  direct(outside_points_.data(), last_outside_, outside_velocity_.data());
  for (std::size_t i = 0, k = 0; i < n; ++i)
    if (!inside_[i]) {
      std::copy_n(outside_velocity_.data() + 3 * k, 3, velocity + 3 * i);
      ++k;
    }
}

}  // namespace dustwake::sim
