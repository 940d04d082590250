// Cluster merging: keeps the live cluster count under a budget (SPEC 6).
//
// Clusters of one size class and one state that share a spatial cell and a velocity cell are
// merged by the velocity-coincidence pair merge of particle-in-cell codes (Vranic et al. 2015,
// Comput. Phys. Commun. 191, 65; WarpX's VelocityCoincidenceThinning): a group of n >= 3
// becomes two clusters of half its weight each, at its weighted centre of mass, with
// velocities U +/- a e. Weight, centre of mass, momentum and kinetic energy of every
// (size class, state) are conserved exactly up to rounding; so is mass (clusters of different
// diameter or density bits are never grouped).
//
// Contract: serial, and a function of the store's clusters (not of their slot order) and the
// draws' key: every draw is keyed (random_streams.hpp, merging), groups are sorted by their
// members' keys and ids, and sums run over a group in id order; the same for any thread count. Tracers (weight 0) and clusters on the bed (state bed) are never
// touched; neither are clusters with a non-finite position or velocity. The store's other
// clusters keep their slot order; merged clusters are appended after them, with fresh ids.
#pragma once

#include "dustwake/cluster_store.hpp"
#include "dustwake/dust_settings.hpp"

namespace dustwake::dust {

/// The settings are the case's [dust.merge] table (dustwake/dust_settings.hpp).
using MergeSettings = dustwake::MergeSettings;

/// The key of one merge call's draws: the run seed and the step (random_streams.hpp).
struct MergeDraws {
  std::uint64_t run_seed = 0;
  std::uint64_t step = 0;
};

struct MergeStatistics {
  long passes = 0;           ///< sorting sweeps over the store (0: nothing could need merging)
  long groups = 0;           ///< velocity groups merged, each into two clusters
  long clusters_before = 0;  ///< eligible clusters before the call
  long clusters_after = 0;   ///< eligible clusters after the call
};

/// Number of clusters that may merge: weight > 0 and state boundary_layer, airborne or
/// deposited (finite position and velocity).
long count_mergeable(const ClusterStore& s);

/// One merge call over the store, meant for the dust step after impacts.
///
/// Trigger: when count_mergeable(s) > m.budget, velocity groups of >= 3 members merge, the
/// largest first, until the count is down to 0.9 m.budget; while groups run out before that,
/// the sweep is repeated with the cell and bin edges doubled, at most 12 sweeps in all (edges
/// x1 to x2048, by which every cluster of a class and state shares one cell). Otherwise one
/// sweep merges, in each (cell, class, state) whose population exceeds m.per_cell_cap, its
/// velocity groups (>= 3 members) largest first until the cell is down to the cap; such a cell
/// may stay above the cap when its velocities are spread out. In the boundary layer the
/// vertical cells are octaves of the height above the soil surface `surface_m` (SPEC 0) from
/// 0.1 mm (as many octaves a cell as the sweep's edge factor), since its grains hop within
/// millimetres to centimetres of the bed.
/// Each sweep draws fresh grid origins (six uniform fractions of a cell) keyed by (step,
/// sweep), and each merged group its direction keyed by (its smallest id, step, sweep).
/// @pre m.cell_size_m > 0, m.velocity_bin_mps > 0, m.per_cell_cap >= 2, m.budget >= 0.
/// @post merged clusters: origin merged, birth_time = time_s, history 0, site -1.
MergeStatistics merge_clusters(ClusterStore& s, const MergeSettings& m, double time_s,
                               const MergeDraws& draws, double surface_m = 0.0);

}  // namespace dustwake::dust
