// DustCloud: the dust of a case, stepped in the carrier's velocity (SPEC 2-4; paper 4.5).
//
// One step t -> t + dt, with the air velocity of the carrier at t held over the step:
//  1. resting clusters (bed, deposited) compare the friction velocity u* from the outer speed
//     u(delta) above them with the Shao-Lu threshold u*t; above it they lift off with the
//     vertical speed 2.8 u*t (Owen) and no horizontal speed;
//  2. moving clusters get the flow velocity: above delta the wake's; inside the boundary layer
//     the log law scaled from u(delta) with Teunissen's fluctuations and, vertically, the
//     fluctuation only (the paper's point 3b);
//  3. velocities relax exactly toward the flow (Eq. 15) and positions advance by third-order
//     Adams-Bashforth (Eq. 16), started at first and second order;
//  4. a path that reaches z = 0 inside the step has an impact at the crossing time (found on
//     the exact frozen-flow path, SPEC 7). Without [dust.bombardment] the cluster comes to rest
//     there (deposited). With it the impact makes a crater (Eqs. 18-19), the cluster rebounds
//     (Eq. 20) and ejecta are spawned (Eqs. 21-30; particle or cluster mode); the clusters
//     leaving the ground are carried on the exact path to the step's end and may impact again.
//     Impacts are processed in time order (then by id); ejecta mass is taken from the bed's
//     erodible mass of the ground cell (GroundReservoir);
//  5. clusters that left the domain box are removed and their mass counted as exited;
//  6. with dust.bombardment.repose_angle_deg, the bed's surface slumps where it is steeper than
//     the angle of repose (every slump_interval_steps steps; src/dust/bed_slump.hpp);
//  7. with [dust.merge], clusters are merged to the budget (SPEC 6).
// Every step's events go, in time order, to the registered callbacks.
// Results depend on run.seed only, neither on the thread count nor on the order of the slots:
// every random number is keyed by the seed, its stream, a cluster id and the step
// (src/dust/keyed_random.hpp), impacts are processed in (time, id) order, the sums that feed
// back run in id order, and every cluster's parallel update reads only its own data.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dustwake/case.hpp"
#include "dustwake/cluster_store.hpp"
#include "dustwake/dust_events.hpp"
#include "dustwake/state.hpp"

namespace dustwake {

/// Air velocity at n points (3 n doubles in, 3 n out, m/s): wind plus everything induced.
using AirVelocity = std::function<void(const double* points, std::size_t n, double* velocity)>;

/// One size class: grains of one diameter and density.
struct SizeClass {
  double diameter_m = 0.0;
  double density_kg_m3 = 0.0;
  double threshold_friction_velocity_mps = 0.0;  ///< u*t, paper Eq. 5
  double outer_speed_needed_mps = 0.0;           ///< u(delta) at which u* = u*t
  double initial_weight = 0.0;                   ///< grains at t = 0
};

/// Weighted statistics of one size class now.
struct ClassStatistics {
  double mobilised_weight = 0.0;    ///< grains in the boundary layer or airborne
  double mobilised_fraction = 0.0;  ///< mobilised / initial grains of the class
  /// Grains that have lifted off at least once (moving now, back at rest, or gone from the
  /// domain) / initial grains of the class.
  double ever_mobilised_fraction = 0.0;
  double mean_height_m = 0.0;       ///< weighted mean z of the mobilised (0 if none)
  double mean_speed_mps = 0.0;      ///< weighted mean |V| of the mobilised (0 if none)
  double max_speed_mps = 0.0;
  double first_mobilised_s = -1.0;  ///< time of the first lift-off, -1 if none yet
  /// Smallest horizontal distance from the bed centre (by default under rotor 0's hub) at
  /// which a cluster of the class has lifted off, m; -1 if none has.
  double closest_lift_off_m = -1.0;
};

/// Where the mass is (kg), SPEC 6: what rests on the ground, what moves, what left.
struct MassLedger {
  double initial_kg = 0.0;    ///< clusters and the bed's erodible cells at t = 0
  /// The bed: clusters in state bed and the erodible mass of the ground cells (with
  /// bombardment; GroundReservoir)
  double bed_kg = 0.0;
  double deposited_kg = 0.0;  ///< clusters back at rest on the ground after a flight
  double resting_kg = 0.0;    ///< bed_kg + deposited_kg
  double mobilised_kg = 0.0;  ///< boundary layer and airborne
  double exited_kg = 0.0;
  /// |resting + mobilised + exited - initial| / initial (0 for a massless cloud)
  double relative_imbalance() const;
};

/// The ground's mass per cell, where bombardment can move it (dust.bombardment with a
/// dust.bed): the cells of dust.bombardment.bed_cell_m that tile the bed's square, each holding
/// its erodible column and the clusters resting on it (bed or deposited), all size classes
/// together. The change from t = 0 is the erosion (and deposition) map of the run.
struct BedChangeMap {
  double x0_m = 0.0, y0_m = 0.0;  ///< corner of least x and y of the bed's square, m
  double cell_m = 0.0;            ///< cell edge, m
  long cells_per_side = 0;        ///< 0: no map (no bombardment, or no bed)
  /// The bed's bulk density, dust.density_kg_m3 x dust.bed.packing, kg/m^3.
  double bulk_density_kg_m3 = 0.0;
  /// kg per cell at t = 0 and now; cell index iy * cells_per_side + ix.
  std::vector<double> initial_kg, now_kg;
  /// Change of the bed's surface height in a cell, m: (now - initial) / (bulk density x cell
  /// area); negative where the bed was eroded, positive where grains came to rest.
  double surface_change_m(std::size_t cell) const {
    return (now_kg[cell] - initial_kg[cell]) / (bulk_density_kg_m3 * cell_m * cell_m);
  }
};

/// The ground cells of [dust.coupling] (src/dust/grain_borne_stress.hpp) over the bed's square.
struct GrainStressMap {
  double x0_m = 0.0, y0_m = 0.0;  ///< corner of least x and y, m
  double cell_m = 0.0;            ///< cell edge, m
  long cells_per_side = 0;        ///< 0: no coupling
  /// Per cell (iy * cells_per_side + ix), Pa: the last step's grain-borne stress tau_p (the
  /// grains' horizontal momentum gain by drag / (cell area x dt)), and its relaxed value,
  /// which the next step subtracts from the bed's stress.
  std::vector<double> tau_p_x, tau_p_y, relaxed_x, relaxed_y;
};

/// Counts of what happened, over the whole run (SPEC 7 kinds).
struct DustCounters {
  long entrainments = 0;  ///< lift-offs from rest
  long depositions = 0;   ///< clusters that came to rest on the ground
  long exits = 0;         ///< clusters that left the domain
  long impacts = 0;       ///< paths that reached the ground
  long rebounds = 0;      ///< impacting clusters that left the ground again
  long ejections = 0;     ///< ejecta clusters spawned
  /// Ejecta (particles, or clusters in cluster mode) too slow to rise one grain diameter
  /// (v_z^2 <= 2 g d; SPEC 5 says v_z <= 0): they stay in the bed, no cluster is made
  long returned_to_bed = 0;
  long merges = 0;        ///< groups merged into two (SPEC 6)
  long merged_away = 0;   ///< clusters removed by merging (net)
  long count(EventKind k) const;
};

/// The mobilised clusters by origin (the paper's Fig. 27), index = ClusterOrigin.
struct PopulationStatistics {
  std::array<double, 6> grains{};       ///< real grains represented, by origin
  std::array<std::size_t, 6> clusters{};  ///< clusters, by origin
  double represented_grains = 0.0;      ///< sum of grains
  std::size_t mobilised_clusters = 0;   ///< sum of clusters
};

class DustCloud {
 public:
  /// Builds the clusters of c.dust (which must be set): the bed, the placed clusters and the
  /// tracers at dust.track_points_m, at time 0. Throws CaseError for an impossible layout.
  explicit DustCloud(const Case& c);
  ~DustCloud();
  DustCloud(const DustCloud&) = delete;
  DustCloud& operator=(const DustCloud&) = delete;

  /// Advances every cluster by dt (s, > 0) in the air velocity `air` of the carrier at time().
  void step(double dt, const AirVelocity& air);
  double time() const;

  /// The whole dynamic state (dustwake/state.hpp): clusters, bed, counters (the random
  /// draws are keyed by the seed, the ids and the step, and hold no state).
  std::string save_state() const;
  /// Restores a state from save_state() of a DustCloud of the same case. Throws StateError
  /// (and changes nothing) for bytes that are not one. Registered callbacks stay.
  void load_state(const std::string& bytes);

  const ClusterStore& clusters() const;
  /// A testing aid: moves the clusters to an order of slots drawn from `seed` (tracers too,
  /// so slots 0 .. tracers()-1 hold them no longer). It must change no result, as every random
  /// draw is keyed by ids and every sum that feeds back runs in id order
  /// (tests/test_keyed_order.cpp checks it). Call between steps.
  void permute_slots(std::uint64_t seed);
  const std::vector<SizeClass>& size_classes() const;
  std::vector<ClassStatistics> statistics() const;
  PopulationStatistics population() const;
  /// Registers a callback for the kinds in `mask`; it is called after every step with that
  /// step's events, in time order. A callback must not throw. Returns its number, for
  /// set_event_callback_mask().
  std::size_t add_event_callback(EventMask mask, EventCallback callback);
  /// Changes the kinds the callback numbered `callback` is given, from the next step on
  /// (0: none). Events of a kind no callback asks for are not made, so a callback set to 0
  /// costs nothing; what the cloud does never depends on the masks.
  void set_event_callback_mask(std::size_t callback, EventMask mask);
  MassLedger ledger() const;
  /// The bed's mass per ground cell at t = 0 and now (empty without bombardment or bed).
  BedChangeMap bed_change() const;
  const DustCounters& counters() const;
  double bl_thickness_m() const;
  /// Slots 0 .. tracers()-1 of clusters() that are still present are the tracers, in the order
  /// of track point then size class; tracer_ids() lists the ids of all that were placed.
  const std::vector<std::uint64_t>& tracer_ids() const;
  /// The mean friction velocity u* the bed feels under the clusters below delta (resting and
  /// in the boundary layer) in the last step, m/s: with [dust.coupling] the reduced u*_eff.
  /// NaN before the first step, with no cluster below delta, or in a case with a rotor and
  /// no coupling (not tracked there).
  double surface_friction_velocity_mps() const;
  /// [dust.coupling]'s cells (cells_per_side 0 without it).
  GrainStressMap grain_borne_stress() const;
  /// Per dust.flux_gates entry, the weighted mass of the clusters that crossed it in the last
  /// step, kg, net of its sign (+x for a plane, outward for a ring; src/dust/flux_gates.hpp);
  /// zeros before the first step.
  const std::vector<double>& flux_gate_step_kg() const;
  /// Per gate, the width its flux is per, m: dust.bed.size_m for a plane (without a bed, the
  /// domain box's side), 2 pi r for a ring.
  const std::vector<double>& flux_gate_widths_m() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dustwake
