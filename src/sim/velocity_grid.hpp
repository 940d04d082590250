// VelocityGrid: a velocity field sampled on a regular 3-D grid and interpolated trilinearly,
// for the dust's air velocity when the clusters far outnumber the grid's nodes (many-cluster
// runs). One sampling costs one direct evaluation per node; the samples are then held, and
// every query inside the grid costs 8 lookups instead of a sum over all vortex segments.
//
// Trilinear interpolation reproduces every field that is linear in each coordinate (linear
// fields among them) exactly, and its error is second order in the spacing for a smooth
// field: |e| <= h^2/8 max|d2u/dx2| per axis (the linear-interpolation bound, e.g. Press et
// al., Numerical Recipes 3rd ed., 3.6; Burden & Faires, Numerical Analysis, 3.1). Near a
// vortex core the field is not smooth on the spacing and the error is of the order of the
// core's swirl speed; docs/architecture.md gives the measured accuracy on the Bo105 wake.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "dustwake/dust_cloud.hpp"
#include "dustwake/state.hpp"

namespace dustwake::sim {

/// Where the nodes are: node (i, j, k) at origin + (i dx, j dy, k dz), i < nodes[0], ...
struct GridLayout {
  std::array<double, 3> origin_m{0.0, 0.0, 0.0};
  std::array<double, 3> spacing_m{1.0, 1.0, 1.0};
  std::array<std::size_t, 3> nodes{2, 2, 2};  ///< each >= 2
};

/// The grid of c.dust->velocity_grid (which must be set): a square of half side half_width_m
/// (or half the bed's side) around the bed centre (dust.bed.center_m, else rotor 0's hub, else
/// the origin), from the boundary-layer edge delta up to height_m; the edge nodes are the
/// first at or beyond the edges.
GridLayout velocity_grid_layout(const Case& c);

class VelocityGrid {
 public:
  /// Throws std::invalid_argument for fewer than 2 nodes on an axis or a spacing <= 0.
  explicit VelocityGrid(const GridLayout& layout);

  /// Samples `field` at every node, in one call (node order: x fastest, then y, then z).
  void sample(const AirVelocity& field);
  bool sampled() const { return !samples_.empty(); }
  /// Drops the samples (sampled() is false until the next sample()).
  void clear() { samples_.clear(); }

  /// The velocity at n points (3 n doubles each way): interpolated from the samples inside the
  /// grid (its faces included), and from `direct`, in one call for all of them, outside it.
  /// Needs sampled(). Each point's value depends on that point alone, so the result does not
  /// depend on the thread count.
  void velocity(const double* points, std::size_t n, double* velocity, const AirVelocity& direct,
                int threads = 0);

  const GridLayout& layout() const { return layout_; }
  std::size_t node_count() const;
  /// Points of the last velocity() call that fell outside the grid.
  std::size_t last_outside() const { return last_outside_; }

  /// The samples (empty before the first sample()); a loaded state must have 3 per node.
  template <class Archive>
  void transfer_state(Archive& a) {
    a(samples_);
    if constexpr (!Archive::saving)
      if (!samples_.empty() && samples_.size() != 3 * node_count())
        throw StateError("velocity grid state: " + std::to_string(samples_.size()) +
                         " samples for a grid of " + std::to_string(node_count()) +
                         " nodes (another case?)");
  }

 private:
  // Interpolates at p, which must be inside the grid.
  void interpolate(const double* p, double* v) const;

  GridLayout layout_;
  std::vector<double> samples_;  // 3 per node: [(k ny + j) nx + i] u, v, w
  std::size_t last_outside_ = 0;
  // Scratch of velocity(), kept to avoid reallocating every step.
  std::vector<char> inside_;
  std::vector<double> outside_points_, outside_velocity_;
};

}  // namespace dustwake::sim
