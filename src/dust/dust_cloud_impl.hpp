// DustCloud's inside: the state a step changes, and the stages of one step. dust_cloud.cpp
// runs the stages in order (DustCloud::step) and holds the state's transfer; the transport
// kernel is in dust_transport.cpp, the impacts (crater, rebound, ejecta) in dust_impacts.cpp,
// the bed's exchange of mass in dust_bed_exchange.cpp, the statistics in dust_statistics.cpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

#include <boost/random/uniform_01.hpp>

#include "dust/bed_layout.hpp"
#include "dust/bombardment.hpp"
#include "dust/compensated_sum.hpp"
#include "dust/grain_borne_stress.hpp"
#include "dust/flux_gates.hpp"
#include "dust/ground_reservoir.hpp"
#include "dust/keyed_random.hpp"
#include "dust/langevin_turbulence.hpp"
#include "dust/splash_energy.hpp"
#include "dustwake/dust_cloud.hpp"

namespace dustwake {
namespace dust {

// What happened to one cluster in a step's transport, gathered after the parallel update.
enum Outcome : char { unchanged = 0, lifted = 1, impacted = 2 };

// An impact waiting to be processed: at `s` into the step, of the cluster in `slot`, which
// relaxes toward `flow` over the step; `count` impacts of this cluster in this step so far.
struct PendingImpact {
  double s;
  std::uint64_t id;
  std::size_t slot;
  int count;
  Vec3 flow;
  bool born_this_step;  // a cluster of ejecta born at an impact of this step
  bool operator>(const PendingImpact& o) const { return s != o.s ? s > o.s : id > o.id; }
};

// This step's impacts, earliest first (then by id).
using ImpactQueue =
    std::priority_queue<PendingImpact, std::vector<PendingImpact>, std::greater<PendingImpact>>;

}  // namespace dust

struct DustCloud::Impl {
  Case c;
  dust::InitialCloud cloud;
  double t = 0.0;
  std::uint64_t step_index = 0;  // steps taken: with the cluster id, the key of its draws
  double delta = 0.0;
  double surface = 0.0;  // the soil surface's height z_s above the image plane (SPEC 0)
  DustCounters counters;
  dust::CompensatedSum exited_kg;
  std::vector<double> exited_weight;  // per class: grains that left the domain
  double initial_kg = 0.0;
  std::vector<double> initial_cell_kg;  // the bed's mass per ground cell at t = 0 (BedChangeMap)
  std::vector<double> first_mobilised;  // per class, -1 until the first lift-off
  std::vector<double> closest_lift_off;  // per class, m, -1 until the first lift-off
  // The draws of the impact being processed, keyed by (impacting cluster id, step, its
  // impact count in the step): set by process_impact, so no order of impacts enters.
  dust::KeyedBits impact_draws;
  dust::GroundReservoir reservoir;
  dust::LangevinParameters langevin;
  // [dust.merge], or its defaults in cluster mode: each impact there spawns several clusters,
  // so their number multiplies every hop and only merging holds it.
  std::optional<MergeSettings> merge;
  std::vector<std::pair<EventMask, EventCallback>> callbacks;
  EventMask wanted = 0;               // union of the callbacks' masks
  std::vector<DustEvent> events;      // this step's, delivered at its end
  // This step's work arrays (kept to avoid reallocating a million-entry array every step).
  std::vector<double> points, flow, zeta;
  std::vector<std::size_t> point_of;
  std::vector<long> draw_of;
  std::vector<char> outcome;
  std::vector<double> impact_s;
  std::vector<dust::Vec3> impact_flow;
  // Resting clusters by (ground cell, class), built at the first need in a step (mass bed).
  std::unordered_map<long, std::vector<std::size_t>> resting_by_cell;
  bool resting_index_built = false;
  // [dust.coupling] (dust_coupling.cpp): the cells' stress, and this step's per-slot drag
  // momentum gains (kg m/s) and cells, summed in id order after the parallel transport.
  std::optional<dust::GrainBorneStress> stress;
  std::vector<double> gain_x, gain_y;
  std::vector<long> gain_cell;
  // The u* the bed feels under each cluster below delta (NaN elsewhere), and its mean over
  // the last step; kept with the coupling or without a rotor (summary.json).
  bool track_surface_ustar = false;
  std::vector<double> ustar_seen;
  double surface_ustar = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> lift_off_held;  // per class: n_held of dust.lift_off = "rate", 1/m^2
  dust::FluxGateCounter gates;  // dust.flux_gates: this step's mass through each gate
  // Clusters whose grains joined the bed's store this step (stopped_impactor = "bed"), removed
  // with the exits at its end.
  std::vector<std::size_t> absorbed;

  explicit Impl(const Case& cs);

  // Everything a step changes (dustwake/state.hpp), saved or loaded (dust_cloud.cpp).
  template <class Archive>
  void transfer_state(Archive& a);

  // The stages of one step, in the order DustCloud::step runs them.
  void sample_air(const AirVelocity& air);     // the carrier's velocity where it is needed
  void draw_turbulence();                      // zeta of Eq. 17 for boundary-layer clusters
  void transport(double dt);                   // every cluster, in parallel
  void sum_grain_stress();                     // [dust.coupling]: per cell, in id order
  dust::ImpactQueue record_lift_offs();        // events of the transport, in slot order
  void process_impacts(dust::ImpactQueue& queue, double dt);  // in time order
  void remove_exits(double dt);
  void close_grain_stress(double dt);          // [dust.coupling]: tau_p and its relaxation
  void slump_bed();  // the bed's slopes relax to the angle of repose (dust_bed_slump.cpp)
  void merge_to_budget();
  void deliver_events();

  // The transport kernel of one cluster (dust_transport.cpp).
  void transport_cluster(std::size_t i, double dt);
  bool lift_off_if_above_threshold(std::size_t i, double u_delta, double dt);
  bool lifts_at_rate(std::size_t i, double u_star, double u_star_t, double dt) const;
  // [dust.coupling] (dust_coupling.cpp): u*_eff / u* under cluster i, and the drag gains.
  double coupling_scale(std::size_t i, const double* U, double u_delta) const;
  void record_drag_gain(std::size_t i, const dust::Vec3& V, double x0, double y0, double z0);
  void add_flight_gain(std::size_t j, double x0, double y0, double z0, const dust::Vec3& v0);
  void set_up_coupling();  // at construction: the cells, the tracking and lift-off's n_held
  dust::Vec3 flow_seen(std::size_t i, const double* U, double u_delta) const;
  dust::Vec3 langevin_flow(std::size_t i, const double* U, double u_delta, double dt);
  void record_flight(std::size_t i, double x0, double y0, double z0, double duration);
  bool uses_langevin() const {
    return c.dust->turbulence && c.dust->turbulence_model == TurbulenceModel::langevin;
  }
  dust::Vec3 adams_bashforth_step(std::size_t i, const dust::Vec3& V, double dt) const;
  bool stop_at_ground(std::size_t i, const dust::Vec3& V, const dust::Vec3& F, double tau,
                      double step_z, double dt);

  // Impacts (dust_impacts.cpp).
  void process_impact(const dust::PendingImpact& hit, double dt, dust::ImpactQueue& queue);
  void draw_particle_mode_ejecta(const BombardmentSettings& b, const dust::Vec3& vr, double nb,
                                 double w, double grain_kg, double px, double py, int cls,
                                 double lift_off_vz, std::vector<dust::Vec3>& born_v,
                                 std::vector<double>& born_w, bool& first_is_rebound);
  void spawn_cluster_mode(const BombardmentSettings& b, const dust::Vec3& vr, double nb,
                          double w, double grain_kg, double px, double py, int cls,
                          double lift_off_vz, std::vector<dust::Vec3>& born_v,
                          std::vector<double>& born_w, double& returned, double& resting,
                          bool& first_is_rebound);
  void settle_cluster_outcome(std::size_t j, double time, bool rebound_in_slot, double resting,
                              double w, double& returned);
  bool joins_bed(double x, double y) const;
  void stop_impactor(std::size_t j, double time);
  long round_ejecta(const BombardmentSettings& b, double nb);
  std::vector<dust::Vec3> sampled_with_exact_moments(int K, const dust::Vec3& mu,
                                                     const dust::Vec3& var,
                                                     double z_mean_untruncated, double z_sd,
                                                     double lift_off_vz);
  void launch_born(const dust::PendingImpact& hit, double dt, double time, bool first_is_rebound,
                   const std::vector<dust::Vec3>& born_v, const std::vector<double>& born_w,
                   double w, dust::ImpactQueue& queue);
  // The energy splash (dust_splash_energy.cpp; splash = "energy").
  void process_energy_impact(const dust::PendingImpact& hit, double dt, dust::ImpactQueue& queue);
  dust::SplashEnergyParameters splash_parameters(const BombardmentSettings& b, double d) const;
  void energy_particle_outcome(const BombardmentSettings& b, const dust::Vec3& v0,
                               const dust::Vec3& vr, bool may_eject, std::size_t j,
                               std::vector<dust::Vec3>& born_v, std::vector<double>& born_w,
                               bool& first_is_rebound);
  void energy_cluster_outcome(const BombardmentSettings& b, const dust::Vec3& v0,
                              const dust::Vec3& vr, std::size_t j, std::vector<dust::Vec3>& born_v,
                              std::vector<double>& born_w, bool& first_is_rebound,
                              double& returned, double& resting);
  void fly_rest_of_step(std::size_t j, double s0, double dt, const dust::Vec3& F, int count,
                        bool born_this_step, dust::ImpactQueue& queue);
  void put_to_rest(std::size_t j, double time, double relift_vx, double relift_vy);
  void emit(EventKind kind, double time, std::size_t slot, std::uint64_t other = 0,
            double ejected = 0.0, double crater = 0.0);

  // The bed's mass exchange with impacts (dust_bed_exchange.cpp).
  double take_from_bed(double x, double y, int cls, double kg);
  void give_to_bed(double x, double y, int cls, double kg);
  std::vector<double> cell_masses() const;

  // Slumping (dust_bed_slump.cpp).
  std::vector<double> erodible_by_class() const;
  void apply_slump(const std::vector<double>& before, const std::vector<double>& after);
  void move_class(int cls, const std::vector<double>& change, double gained);

  // zeta of paper Eq. 17: a standard normal variate truncated to [-1, 1] (SPEC 2), by
  // rejection (accepts 68% of draws).
  static double truncated_normal(dust::KeyedNormals& normal) {
    for (;;) {
      const double z = normal();
      if (z >= -1.0 && z <= 1.0) return z;
    }
  }
  // K: the clusters that carry one impact's ejecta in cluster mode.
  static int clusters_per_impact(const BombardmentSettings& b) {
    return b.spawning == EjectaSpawning::sigma_points ? 4 : b.ejecta_clusters;
  }
  // The impact's next uniform in [0, 1) (Boost.Random's uniform_01 on its keyed words).
  double uniform() { return boost::random::uniform_01<double>()(impact_draws); }
  // SPEC 5: the ejecta's velocities by Box-Muller from the impact's uniforms, drawn in a
  // stated order (a function's arguments are evaluated in an order the compiler chooses).
  double standard_normal() {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return dust::box_muller(u1, u2);
  }

  bool outside(double x, double y, double z) const {
    const double hw = cloud.half_width_m;
    return std::abs(x - cloud.centre[0]) > hw || std::abs(y - cloud.centre[1]) > hw ||
           z > c.dust->domain_top_m;
  }
};

}  // namespace dustwake
