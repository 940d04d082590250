// ClusterStore: every dust cluster of a simulation, structure of arrays (SPEC 6).
//
// A cluster stands for `weight` real grains of one diameter and density that move together;
// with every weight 1 the model is the paper's particle model. Arrays are indexed by slot;
// slots are compacted when clusters leave, so a cluster is found again by its `id`, which
// never changes and is never reused.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dustwake {

/// Where a cluster is (SPEC 4): resting on the bed (never moved), inside the boundary layer
/// (0 < z < delta), airborne above it, or back at rest on the ground after a flight.
enum class ClusterState : std::uint8_t { bed = 0, boundary_layer = 1, airborne = 2, deposited = 3 };

/// How a cluster came to be (SPEC 6).
enum class ClusterOrigin : std::uint8_t { bed = 0, entrained = 1, rebound = 2, ejected = 3, merged = 4, placed = 5 };

inline bool is_mobilised(ClusterState s) {
  return s == ClusterState::boundary_layer || s == ClusterState::airborne;
}
inline bool is_resting(ClusterState s) {
  return s == ClusterState::bed || s == ClusterState::deposited;
}

struct ClusterStore {
  std::vector<double> x, y, z;     ///< position, m
  std::vector<double> vx, vy, vz;  ///< velocity now, m/s
  /// Velocities one and two steps back, for the Adams-Bashforth position update (Eq. 16).
  std::vector<double> vx1, vy1, vz1, vx2, vy2, vz2;
  std::vector<std::uint8_t> history;  ///< earlier velocities held: 0, 1 or 2
  /// The turbulent fluctuation of the air the cluster sees, carried from step to step by the
  /// Langevin model (dust.turbulence_model = "langevin") in units of the local rms:
  /// (u'/sigma_h, v'/sigma_h, w'/sigma_w) at the end of the last step's path; 0 at rest.
  std::vector<double> tu, tv, tw;
  /// Time in flight (s) and distance flown (m) since the cluster was made, summed over its
  /// flights: flight_m / flight_s is its time-averaged speed (the paper's Fig. 19 measure).
  std::vector<double> flight_s, flight_m;
  /// The horizontal velocity a cluster that has just come to rest takes if it is lifted again
  /// in the next step (SPEC 4 as dustwake reads it: the landing velocity without bombardment;
  /// with it, 0, as the impact's momentum is shared by the ejecta, SPEC 5), m/s; 0 otherwise.
  std::vector<double> relift_vx, relift_vy;
  std::vector<double> diameter;    ///< m
  std::vector<double> density;     ///< kg/m^3
  std::vector<double> weight;      ///< real grains represented (>= 0; 0 for a tracer)
  std::vector<ClusterState> state;
  std::vector<ClusterOrigin> origin;
  std::vector<double> birth_time;  ///< s
  std::vector<std::uint64_t> id;
  std::vector<int> size_class;     ///< index into DustCloud::size_classes()
  /// The bed site a cluster rests on while it has never moved (clusters of every size class
  /// share the bed's sites, so the outer speed is evaluated once per site); -1 otherwise.
  std::vector<std::int32_t> site;

  std::size_t size() const { return x.size(); }
  /// Appends a cluster at rest in state `s`; returns its slot. The id is the next unused one.
  std::size_t add(double px, double py, double pz, double diameter_m, double density_kg_m3,
                  double w, ClusterState s, ClusterOrigin o, double t, int cls,
                  std::int32_t bed_site = -1);
  /// Removes the slots whose `keep` is false, keeping the order of the rest.
  void compact(const std::vector<char>& keep);
  /// Moves the cluster in slot from[k] to slot k, for every k; `from` is a permutation of the
  /// slots. Ids and the next id are unchanged.
  void reorder(const std::vector<std::size_t>& from);
  /// Mass of slot i, kg: weight x rho_p pi d^3 / 6.
  double mass(std::size_t i) const;
  /// Time-averaged speed of slot i over its flights, m/s: flight_m / flight_s (0 before any).
  double mean_flight_speed(std::size_t i) const {
    return flight_s[i] > 0.0 ? flight_m[i] / flight_s[i] : 0.0;
  }

  /// Every array and the next id, for a saved state (dustwake/state.hpp; the archive is
  /// internal). Loading checks that the arrays have one length.
  template <class Archive>
  void transfer_state(Archive& a) {
    a(x, y, z, vx, vy, vz, vx1, vy1, vz1, vx2, vy2, vz2, history, tu, tv, tw, flight_s,
      flight_m, relift_vx, relift_vy, diameter, density, weight, state, origin, birth_time, id, size_class, site,
      next_id_);
    if constexpr (!Archive::saving) check_lengths();
  }

 private:
  void check_lengths() const;  // throws StateError
  template <class F>
  void for_each_array(F&& f);  // f(v) for every per-slot array v
  std::uint64_t next_id_ = 0;
};

}  // namespace dustwake
