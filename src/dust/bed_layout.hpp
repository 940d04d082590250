// The clusters of a case at t = 0: the bed, the clusters placed by hand, and the tracers.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/cluster_store.hpp"
#include "dustwake/dust_cloud.hpp"

namespace dustwake::dust {

struct InitialCloud {
  ClusterStore store;
  std::vector<SizeClass> classes;
  std::vector<std::array<double, 2>> sites;  ///< bed sites (x, y), m, shared by every class
  std::vector<std::uint64_t> tracer_ids;     ///< tracers occupy the first slots
  std::array<double, 2> centre{0.0, 0.0};    ///< of the bed (or rotor 0's hub, or the origin)
  double half_width_m = 0.0;                 ///< of the domain box around `centre`
};

/// The centre (x, y) of c.dust's bed, m: dust.bed.center_m, else rotor 0's hub, else the
/// origin. Shared by the layout and the velocity grid, which covers the same square.
std::array<double, 2> bed_centre(const Case& c);

/// Lays out c.dust: tracers first (track point by track point, one per size class, weight 0),
/// then the bed (the same uniformly random sites for every size class, paper 4.6), then the
/// placed clusters. Bed weights are 1 (unit) or from the bed's mass (SPEC 6): the class's
/// share of rho_p x packing x depth x L^2 divided over its clusters.
InitialCloud lay_out_cloud(const Case& c);

}  // namespace dustwake::dust
