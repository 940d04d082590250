// DustCloud::step() and the cloud's statistics (the sequence is in dust_cloud.hpp).
#include "dustwake/dust_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>
#include <string>
#include <unordered_map>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_01.hpp>

#include "dust/bed_layout.hpp"
#include "dust/bombardment.hpp"
#include "dust/cluster_merge.hpp"
#include "dust/compensated_sum.hpp"
#include "dust/frozen_flow_path.hpp"
#include "dust/grain_physics.hpp"
#include "dust/ground_reservoir.hpp"
#include "dust/random_streams.hpp"
#include "io/state_archive.hpp"

namespace dustwake {
namespace {

using dust::CompensatedSum;
using dust::kOwenFactor;
using dust::Vec3;

// What happened to one cluster in a step, gathered after the parallel update.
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

}  // namespace

struct DustCloud::Impl {
  Case c;
  dust::InitialCloud cloud;
  double t = 0.0;
  double delta = 0.0;
  DustCounters counters;
  CompensatedSum exited_kg;
  std::vector<double> exited_weight;  // per class: grains that left the domain
  double initial_kg = 0.0;
  std::vector<double> initial_cell_kg;  // the bed's mass per ground cell at t = 0 (BedChangeMap)
  std::vector<double> first_mobilised;  // per class, -1 until the first lift-off
  std::vector<double> closest_lift_off;  // per class, m, -1 until the first lift-off
  boost::random::mt19937_64 turbulence_rng;
  boost::random::mt19937_64 bombardment_rng;
  boost::random::mt19937_64 merging_rng;
  boost::random::normal_distribution<double> normal{0.0, 1.0};
  dust::GroundReservoir reservoir;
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
  std::vector<Vec3> impact_flow;
  // Resting clusters by (ground cell, class), built at the first need in a step (mass bed).
  std::unordered_map<long, std::vector<std::size_t>> resting_by_cell;
  bool resting_index_built = false;

  explicit Impl(const Case& cs)
      : c(cs), cloud(dust::lay_out_cloud(cs)), delta(cs.bl_thickness_m()),
        turbulence_rng(dust::stream_seed(cs.run.seed, dust::RandomStream::turbulence)),
        bombardment_rng(dust::stream_seed(cs.run.seed, dust::RandomStream::bombardment)),
        merging_rng(dust::stream_seed(cs.run.seed, dust::RandomStream::merging)) {
    first_mobilised.assign(cloud.classes.size(), -1.0);
    closest_lift_off.assign(cloud.classes.size(), -1.0);
    exited_weight.assign(cloud.classes.size(), 0.0);
    const DustSettings& d = *cs.dust;
    merge = d.merge;
    if (!merge && d.bombardment && d.bombardment->mode == BombardmentMode::cluster)
      merge = MergeSettings{};
    if (d.bombardment && d.bed) {
      // The erodible column below the bed's surface sample (unit weights); with mass weights
      // the bed clusters carry it already (ground_reservoir.hpp).
      std::vector<double> kg_per_m2(cloud.classes.size(), 0.0);
      if (d.bed->weights == BedWeights::unit)
        for (std::size_t k = 0; k < d.bins.size(); ++k)
          kg_per_m2[k] = d.bins[k].mass_fraction * d.density_kg_m3 * d.bed->packing * d.bed->depth_m;
      reservoir = dust::GroundReservoir(cloud.centre[0], cloud.centre[1], d.bed->size_m,
                                        d.bombardment->bed_cell_m, kg_per_m2);
    }
    CompensatedSum initial;
    for (std::size_t i = 0; i < cloud.store.size(); ++i) initial.add(cloud.store.mass(i));
    initial.add(reservoir.total_kg());
    initial_kg = initial.value();
    initial_cell_kg = cell_masses();
  }

  // Per ground cell: its erodible mass and the clusters resting on it, kg (empty without cells).
  std::vector<double> cell_masses() const {
    const long n = reservoir.cells_per_side();
    std::vector<CompensatedSum> sum(std::size_t(n * n));
    for (long cell = 0; cell < n * n; ++cell) sum[std::size_t(cell)].add(reservoir.cell_kg(cell));
    const ClusterStore& s = cloud.store;
    for (std::size_t i = 0; i < s.size() && n > 0; ++i) {
      if (!is_resting(s.state[i])) continue;
      const long cell = reservoir.cell_at(s.x[i], s.y[i]);
      if (cell >= 0) sum[std::size_t(cell)].add(s.mass(i));
    }
    std::vector<double> kg(sum.size());
    for (std::size_t k = 0; k < sum.size(); ++k) kg[k] = sum[k].value();
    return kg;
  }

  // Everything a step changes (dustwake/state.hpp); the layout, classes and settings come
  // from the case. The random engines go as Boost.Random's own text form of their state.
  template <class Archive>
  void transfer_state(Archive& a) {
    a.tag("DUST");
    std::uint64_t classes = cloud.classes.size();
    a(classes);
    if (classes != cloud.classes.size())
      throw StateError("dust state: it has " + std::to_string(classes) + " size classes, this case " +
                       std::to_string(cloud.classes.size()));
    a(t, counters.entrainments, counters.depositions, counters.exits, counters.impacts,
      counters.rebounds, counters.ejections, counters.returned_to_bed, counters.merges,
      counters.merged_away, exited_kg, exited_weight, first_mobilised, closest_lift_off);
    transfer_text(a, turbulence_rng);
    transfer_text(a, bombardment_rng);
    transfer_text(a, merging_rng);
    transfer_text(a, normal);
    const std::size_t cells = reservoir.cells_times_classes();
    a.tag("BED_");
    a(reservoir);
    a.tag("CLUS");
    a(cloud.store);
    if constexpr (!Archive::saving) {
      for (const auto* v : {&exited_weight, &first_mobilised, &closest_lift_off})
        if (v->size() != cloud.classes.size())
          throw StateError("dust state: a per-class list does not match the case's size classes");
      if (reservoir.cells_times_classes() != cells)
        throw StateError("dust state: the bed's cells do not match the case's bed");
      const ClusterStore& s = cloud.store;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s.size_class[i] < 0 || std::size_t(s.size_class[i]) >= cloud.classes.size() ||
            s.site[i] >= std::int32_t(cloud.sites.size()))
          throw StateError("dust state: cluster slot " + std::to_string(i) + " is damaged");
      events.clear();
      resting_by_cell.clear();
      resting_index_built = false;
    }
  }
  template <class Archive, class Engine>
  static void transfer_text(Archive& a, Engine& engine) {
    std::string text;
    if constexpr (Archive::saving) {
      std::ostringstream out;
      out << engine;
      text = out.str();
    }
    a(text);
    if constexpr (!Archive::saving) {
      // Boost's reader sets failbit at the end of the text even when it read it all, so the
      // check is that the engine writes back the text it was read from.
      std::istringstream in(text);
      in >> engine;
      std::ostringstream back;
      back << engine;
      if (back.str() != text) throw StateError("dust state: a random stream's state is damaged");
    }
  }

  // zeta of paper Eq. 17: a standard normal variate truncated to [-1, 1] (SPEC 2), by
  // rejection (accepts 68% of draws).
  double truncated_normal() {
    for (;;) {
      const double z = normal(turbulence_rng);
      if (z >= -1.0 && z <= 1.0) return z;
    }
  }
  // K: the clusters that carry one impact's ejecta in cluster mode.
  static int clusters_per_impact(const BombardmentSettings& b) {
    return b.spawning == EjectaSpawning::sigma_points ? 4 : b.ejecta_clusters;
  }
  double uniform() { return boost::random::uniform_01<double>()(bombardment_rng); }
  // SPEC 5: the ejecta's velocities by Box-Muller from Boost.Random uniforms.
  double standard_normal() { return dust::box_muller(1.0 - uniform(), uniform()); }

  bool outside(double x, double y, double z) const {
    const double hw = cloud.half_width_m;
    return std::abs(x - cloud.centre[0]) > hw || std::abs(y - cloud.centre[1]) > hw ||
           z > c.dust->domain_top_m;
  }

  void emit(EventKind kind, double time, std::size_t slot, std::uint64_t other = 0,
            double ejected = 0.0, double crater = 0.0) {
    if (!(wanted & event_bit(kind))) return;
    const ClusterStore& s = cloud.store;
    DustEvent e;
    e.kind = kind;
    e.time_s = time;
    e.cluster_id = s.id[slot];
    e.other_id = other;
    e.position_m = {s.x[slot], s.y[slot], s.z[slot]};
    e.velocity_mps = {s.vx[slot], s.vy[slot], s.vz[slot]};
    e.weight = s.weight[slot];
    e.mass_kg = s.mass(slot);
    e.ejected_grains = ejected;
    e.crater_volume_m3 = crater;
    events.push_back(e);
  }

  void put_to_rest(std::size_t j, double time) {
    ClusterStore& s = cloud.store;
    s.z[j] = 0.0;
    s.vx[j] = s.vy[j] = s.vz[j] = 0.0;
    s.history[j] = 0;
    s.state[j] = ClusterState::deposited;
    ++counters.depositions;
    emit(EventKind::deposition, time, j);
  }

  // Takes up to `kg` of class `cls` from the bed under (x, y): the cell's erodible mass, then,
  // with mass weights, the resting clusters of that cell (their weights shrink in proportion).
  // Returns what was taken, kg.
  double take_from_bed(double x, double y, int cls, double kg) {
    const long cell = reservoir.cell_at(x, y);
    if (cell < 0) return 0.0;
    double taken = reservoir.take(cell, cls, kg);
    const DustSettings& d = *c.dust;
    if (taken >= kg || !d.bed || d.bed->weights != BedWeights::mass) return taken;
    ClusterStore& s = cloud.store;
    if (!resting_index_built) {
      resting_by_cell.clear();
      for (std::size_t i = 0; i < s.size(); ++i)
        if (is_resting(s.state[i]) && s.weight[i] > 0.0) {
          const long ci = reservoir.cell_at(s.x[i], s.y[i]);
          if (ci >= 0) resting_by_cell[ci * long(cloud.classes.size()) + s.size_class[i]].push_back(i);
        }
      resting_index_built = true;
    }
    auto it = resting_by_cell.find(cell * long(cloud.classes.size()) + cls);
    if (it == resting_by_cell.end()) return taken;
    CompensatedSum have;
    for (std::size_t i : it->second)
      if (is_resting(s.state[i])) have.add(s.mass(i));
    if (!(have.value() > 0.0)) return taken;
    const double fraction = std::min(1.0, (kg - taken) / have.value());
    CompensatedSum removed;
    for (std::size_t i : it->second)
      if (is_resting(s.state[i])) {
        const double before = s.mass(i);
        s.weight[i] *= 1.0 - fraction;
        removed.add(before - s.mass(i));
      }
    return taken + removed.value();
  }

  void give_to_bed(double x, double y, int cls, double kg) {
    reservoir.give(reservoir.cell_at(x, y), cls, kg);
  }

  // Carries cluster j, which leaves the ground (or is born) at `s` into a step of length dt,
  // on the exact frozen-flow path to the step's end, or to its next impact.
  void fly_rest_of_step(std::size_t j, double s0, double dt, const Vec3& F, int count,
                        bool born_this_step,
                        std::priority_queue<PendingImpact, std::vector<PendingImpact>,
                                            std::greater<PendingImpact>>& queue) {
    ClusterStore& s = cloud.store;
    const DustSettings& ds = *c.dust;
    dust::FrozenFlowPath path;
    path.x0 = {s.x[j], s.y[j], s.z[j]};
    path.v0 = {s.vx[j], s.vy[j], s.vz[j]};
    path.flow = F;
    path.g = c.air.gravity_mps2;
    const double rel = std::sqrt((path.v0[0] - F[0]) * (path.v0[0] - F[0]) +
                                 (path.v0[1] - F[1]) * (path.v0[1] - F[1]) +
                                 (path.v0[2] - F[2]) * (path.v0[2] - F[2]));
    path.tau = dust::response_time(s.diameter[j], s.density[j], c.air.viscosity_pa_s,
                                   c.air.density_kg_m3, rel, ds.drag);
    const double rest = dt - s0;
    s.history[j] = 0;  // Adams-Bashforth restarts at the next step
    const std::optional<double> hit = rest > 0.0 ? path.ground_crossing(rest) : std::nullopt;
    const double s_end = hit ? *hit : rest;
    const Vec3 p = path.position(s_end), v = path.velocity(s_end);
    s.x[j] = p[0];
    s.y[j] = p[1];
    s.vx[j] = v[0];
    s.vy[j] = v[1];
    s.vz[j] = v[2];
    if (hit) {
      s.z[j] = 0.0;
      queue.push(PendingImpact{s0 + *hit, s.id[j], j, count + 1, F, born_this_step});
    } else {
      s.z[j] = p[2];
      s.state[j] = p[2] < delta ? ClusterState::boundary_layer : ClusterState::airborne;
    }
  }

  // One impact (SPEC 5): crater, rebound, ejecta, in the paper's particle mode or in cluster
  // mode; the grains that leave the ground fly on to the step's end. A cluster born in this
  // step that impacts again in it rebounds or comes to rest but ejects nothing until the next
  // step (a numerical bound: without it one impact in a long step with a downdraft can start
  // a cascade of ever shorter hops that never reaches the step's end).
  void process_impact(const PendingImpact& hit, double dt,
                      std::priority_queue<PendingImpact, std::vector<PendingImpact>,
                                          std::greater<PendingImpact>>& queue) {
    ClusterStore& s = cloud.store;
    const std::size_t j = hit.slot;
    const double time = t + hit.s;
    ++counters.impacts;
    const DustSettings& ds = *c.dust;
    if (!ds.bombardment) {
      emit(EventKind::impact, time, j);
      put_to_rest(j, time);
      return;
    }
    const BombardmentSettings& b = *ds.bombardment;
    const Vec3 v0 = {s.vx[j], s.vy[j], s.vz[j]};
    const double d = s.diameter[j], rho_p = s.density[j];
    const double grain_kg = rho_p * dust::kPi * d * d * d / 6.0;
    const double speed = std::sqrt(v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2]);
    const double crater =  // Eq. 18
        dust::crater_volume(speed, dust::impact_angle(v0), d, rho_p, b.plastic_pressure_pa);
    const double w = s.weight[j];
    const bool may_eject = w > 0.0 && !hit.born_this_step;
    const double nb = may_eject ? dust::ejected_grains(crater, d) : 0.0;  // Eq. 19
    emit(EventKind::impact, time, j, 0, nb, crater);
    const Vec3 vr = dust::rebound_velocity(v0, b.friction, b.restitution);  // Eq. 20
    const int cls = s.size_class[j];
    const double px = s.x[j], py = s.y[j];
    // A grain leaves the ground only if it can rise one diameter, v_z^2 > 2 g d (dustwake's
    // addition, as saltation models trap a rebound below the surface roughness, e.g. Kok &
    // Renno 2009): without it a grain would bounce ever lower and more often (a Zeno sequence),
    // each shallow micro-impact ejecting grains by Eq. 18.
    const double lift_off_vz = std::sqrt(2.0 * c.air.gravity_mps2 * d);
    if (hit.count >= b.max_impacts_per_step) {
      put_to_rest(j, time);
      return;
    }
    // What leaves the ground: velocities and weights. With `first_is_rebound` the first is
    // the impacting cluster's own (its slot and id go on); otherwise that cluster comes to rest.
    std::vector<Vec3> born_v;
    std::vector<double> born_w;
    bool first_is_rebound = true;
    if (!(nb > 0.0)) {
      // No crater (or a tracer, or ejecta in their birth step): Eq. 20 alone.
      if (vr[2] > lift_off_vz) {
        born_v.push_back(vr);
        born_w.push_back(w);
      }
    } else if (b.mode == BombardmentMode::particle || nb + 1.0 <= double(clusters_per_impact(b))) {
      // The paper's model: an integer N by unbiased stochastic rounding (as far as the cell's
      // erodible mass allows: outside the bed an impact only rebounds), the N + 1 grains (the
      // rebound one first) drawn from the normal of Eqs. 26 and 30 by Box-Muller; an ejectum
      // too slow to leave goes back into the bed. Cluster mode takes it too where the N_B + 1
      // grains are no more than the K clusters that would carry them: then each grain is a
      // cluster of weight w. K clusters for every slow impact (N_B
      // of 0.1 to 3 is most of them on the 100 um Bo105 case) made the cluster count grow by a
      // factor of about 5 a hop, against particle mode's 1 + N_B / 2, and the merge that had to
      // undo it biased the cascade (represented grains 0.6-1.2 of particle mode's, heights'
      // octave L1 0.2-0.8, before merging was needed for the grains themselves).
      long n = dust::stochastic_round(nb, uniform());
      const double grain_kg_w = w * grain_kg;  // one ejectum of the impacting cluster's weight
      const double want_kg = double(n) * grain_kg_w;
      const double taken = n > 0 ? take_from_bed(px, py, cls, want_kg) : 0.0;
      if (taken < want_kg) {  // the cell is (nearly) exhausted: the whole ejecta it holds
        n = long(std::floor(taken / grain_kg_w));
        give_to_bed(px, py, cls, std::max(0.0, taken - double(n) * grain_kg_w));
      }
      const dust::EjectaMoments m = dust::ejecta_moments(vr, double(n));
      const Vec3 sd = {std::sqrt(m.variance[0]), std::sqrt(m.variance[1]), std::sqrt(m.variance[2])};
      for (long k = 0; k <= n; ++k) {
        Vec3 v;
        for (std::size_t i = 0; i < 3; ++i) v[i] = m.mean[i] + sd[i] * standard_normal();
        const bool up = v[2] > lift_off_vz;
        if (k == 0) first_is_rebound = up;
        if (!up) {
          if (k > 0) {
            give_to_bed(px, py, cls, grain_kg_w);
            ++counters.returned_to_bed;
          }
          continue;
        }
        born_v.push_back(v);
        born_w.push_back(w);
      }
    } else {
      // The w (N_B + 1) grains replace the impacting w. Of those that stay down, the impacting
      // grains' share comes to rest on the surface, as the impacting particle does in particle
      // mode, and can be lifted again; the ejecta's share never left the bed.
      double returned = 0.0, resting = 0.0;
      spawn_cluster_mode(b, vr, nb, w, grain_kg, px, py, cls, lift_off_vz, born_v, born_w,
                         returned, resting);
      if (born_v.empty()) {
        s.weight[j] = resting;  // all of w (the shares sum to 1), up to rounding
      } else if (!(resting > 1e-9 * w)) {
        returned += resting;  // under a billionth of the impacting weight: not worth a cluster
      } else {
        const std::size_t q = s.add(px, py, 0.0, d, rho_p, resting, ClusterState::deposited,
                                    s.origin[j], time, cls);
        put_to_rest(q, time);
      }
      give_to_bed(px, py, cls, returned * grain_kg);
    }

    if (born_v.empty() || !first_is_rebound) put_to_rest(j, time);
    if (born_v.empty()) return;
    std::size_t first_new = 0;
    if (first_is_rebound) {
      s.vx[j] = born_v[0][0];
      s.vy[j] = born_v[0][1];
      s.vz[j] = born_v[0][2];
      s.weight[j] = born_w[0];
      if (s.origin[j] != ClusterOrigin::placed || w > 0.0) s.origin[j] = ClusterOrigin::rebound;
      ++counters.rebounds;
      emit(EventKind::rebound, time, j);
      fly_rest_of_step(j, hit.s, dt, hit.flow, hit.count, hit.born_this_step, queue);
      first_new = 1;
    }
    const std::uint64_t parent = s.id[j];
    for (std::size_t k = first_new; k < born_v.size(); ++k) {
      const std::size_t q = s.add(px, py, 0.0, d, rho_p, born_w[k], ClusterState::boundary_layer,
                                  ClusterOrigin::ejected, time, cls);
      s.vx[q] = born_v[k][0];
      s.vy[q] = born_v[k][1];
      s.vz[q] = born_v[k][2];
      ++counters.ejections;
      emit(EventKind::ejection, time, q, parent);
      fly_rest_of_step(q, hit.s, dt, hit.flow, hit.count, true, queue);
    }
  }

  // Cluster mode where N_B + 1 exceeds K: the fractional N_B of SPEC 5 in Eqs. 26 and 30, the
  // w (N_B + 1) grains (N_B as far as the cell's erodible mass allows) normal with mean
  // V_R / (N_B + 1) and variances V_Ri^2 N_B / (N_B + 1)^2, so that they carry w V_R and
  // w |V_R|^2 / 2 exactly. Only the grains that leave the ground are spawned: the vertical
  // normal truncated at the lift-off speed, whose share p_up, mean and variance are closed
  // forms (Johnson, Kotz & Balakrishnan, ch. 13). The K spawned clusters (sigma points, or K
  // draws) reproduce that share, mean and covariance. Of the grains that stay down, `resting`
  // is the impacting grains' part, w (1 - p_up) as for particle mode's grain 0, which stays on
  // the surface; `returned` is the ejecta's, w N_B (1 - p_up), which stays in the bed.
  void spawn_cluster_mode(const BombardmentSettings& b, const Vec3& vr, double nb, double w,
                          double grain_kg, double px, double py, int cls, double lift_off_vz,
                          std::vector<Vec3>& born_v, std::vector<double>& born_w,
                          double& returned, double& resting) {
    const double taken = take_from_bed(px, py, cls, w * nb * grain_kg);
    const double n = taken / (w * grain_kg);
    returned = resting = 0.0;  // grains that stay down: ejecta, and the impacting grains
    const dust::EjectaMoments m = dust::ejecta_moments(vr, n);
    const double sz = std::sqrt(m.variance[2]);
    if (!(sz > 0.0) && m.mean[2] > lift_off_vz) {  // N_B = 0 (an exhausted cell): a rebound
      born_v.push_back(m.mean);
      born_w.push_back(w);
      return;
    }
    // No vertical spread otherwise means V_Rz = 0 (e = 0): nothing rises.
    const dust::TruncatedNormal up =
        sz > 0.0 ? dust::truncated_above(m.mean[2], sz, lift_off_vz) : dust::TruncatedNormal{};
    resting = w * (1.0 - up.share);
    returned = w * n * (1.0 - up.share);
    if (returned > 0.0) ++counters.returned_to_bed;
    if (!(up.share > 0.0)) return;
    const Vec3 mean{m.mean[0], m.mean[1], up.mean};
    const Vec3 var{m.variance[0], m.variance[1], up.variance};
    std::vector<Vec3> spawned;
    if (b.spawning == EjectaSpawning::sigma_points) {
      for (const Vec3& v : dust::tetrahedral_sigma_points(mean, var)) spawned.push_back(v);
    } else {
      spawned = sampled_with_exact_moments(b.ejecta_clusters, mean, var, m.mean[2], sz, lift_off_vz);
    }
    for (const Vec3& v : spawned) {
      born_v.push_back(v);
      born_w.push_back(w * (n + 1.0) * up.share / double(spawned.size()));
    }
  }

  // K draws: x and y from the normal, z from the normal truncated at the lift-off speed (by
  // inverting its distribution function); x and y are then shifted and scaled so that their
  // mean and variance are exact, z shifted and scaled too where that keeps every draw above
  // the lift-off speed.
  std::vector<Vec3> sampled_with_exact_moments(int K, const Vec3& mu, const Vec3& var,
                                               double z_mean_untruncated, double z_sd,
                                               double lift_off_vz) {
    std::vector<Vec3> v;
    v.resize(std::size_t(K));
    const double alpha = (lift_off_vz - z_mean_untruncated) / z_sd;
    for (auto& x : v) {
      x[0] = standard_normal();
      x[1] = standard_normal();
      x[2] = z_mean_untruncated + z_sd * dust::normal_quantile_above(alpha, uniform());
    }
    for (std::size_t i = 0; i < 3; ++i) {
      double mean = 0.0, sq = 0.0;
      for (const auto& x : v) mean += x[i];
      mean /= double(K);
      for (const auto& x : v) sq += (x[i] - mean) * (x[i] - mean);
      const double sd = std::sqrt(sq / double(K));
      const double scale = sd > 0.0 ? std::sqrt(var[i]) / sd : 0.0;
      if (i == 2) {
        bool stays_up = true;
        for (const auto& x : v) stays_up = stays_up && mu[i] + (x[i] - mean) * scale > lift_off_vz;
        if (!stays_up) continue;
      }
      for (auto& x : v) x[i] = mu[i] + (x[i] - mean) * scale;
    }
    return v;
  }
};

const char* event_kind_name(EventKind k) {
  switch (k) {
    case EventKind::entrainment: return "entrainment";
    case EventKind::impact: return "impact";
    case EventKind::rebound: return "rebound";
    case EventKind::ejection: return "ejection";
    case EventKind::deposition: return "deposition";
    case EventKind::merge: return "merge";
    case EventKind::exit: return "exit";
  }
  return "unknown";
}

long DustCounters::count(EventKind k) const {
  switch (k) {
    case EventKind::entrainment: return entrainments;
    case EventKind::impact: return impacts;
    case EventKind::rebound: return rebounds;
    case EventKind::ejection: return ejections;
    case EventKind::deposition: return depositions;
    case EventKind::merge: return merges;
    case EventKind::exit: return exits;
  }
  return 0;
}

double MassLedger::relative_imbalance() const {
  if (initial_kg <= 0.0) return 0.0;
  return std::abs(resting_kg + mobilised_kg + exited_kg - initial_kg) / initial_kg;
}

DustCloud::DustCloud(const Case& c) {
  if (!c.dust) throw CaseError("DustCloud needs a case with a [dust] table");
  impl_ = std::make_unique<Impl>(c);
}

DustCloud::~DustCloud() = default;

double DustCloud::time() const { return impl_->t; }

std::string DustCloud::save_state() const {
  io::StateWriter w;
  impl_->transfer_state(w);
  return w.take();
}

void DustCloud::load_state(const std::string& bytes) {
  io::load_all_or_nothing(*impl_, bytes, save_state(), "dust state");
}
const ClusterStore& DustCloud::clusters() const { return impl_->cloud.store; }
const std::vector<SizeClass>& DustCloud::size_classes() const { return impl_->cloud.classes; }
const DustCounters& DustCloud::counters() const { return impl_->counters; }
double DustCloud::bl_thickness_m() const { return impl_->delta; }
const std::vector<std::uint64_t>& DustCloud::tracer_ids() const { return impl_->cloud.tracer_ids; }

void DustCloud::add_event_callback(EventMask mask, EventCallback callback) {
  impl_->callbacks.emplace_back(mask, std::move(callback));
  impl_->wanted |= mask;
}

void DustCloud::step(double dt, const AirVelocity& air) {
  Impl& m = *impl_;
  ClusterStore& s = m.cloud.store;
  const std::size_t n = s.size();
  const double delta = m.delta;
  const double rho = m.c.air.density_kg_m3, mu = m.c.air.viscosity_pa_s;
  const double g = m.c.air.gravity_mps2;
  const DustSettings& ds = *m.c.dust;
  m.events.clear();
  m.resting_index_built = false;

  // Where the carrier's velocity is needed: above a resting or boundary-layer cluster at the
  // boundary-layer edge (only u(delta) enters there), at an airborne one where it is. Clusters
  // that still rest on a bed site share that site's point.
  std::vector<double>& points = m.points;
  std::vector<std::size_t>& point_of = m.point_of;
  points.clear();
  point_of.resize(n);
  std::vector<long> site_point(m.cloud.sites.size(), -1);
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.state[i] == ClusterState::bed && s.site[i] >= 0) {
      long& sp = site_point[std::size_t(s.site[i])];
      if (sp < 0) {
        sp = long(count++);
        const auto& xy = m.cloud.sites[std::size_t(s.site[i])];
        points.insert(points.end(), {xy[0], xy[1], delta});
      }
      point_of[i] = std::size_t(sp);
    } else {
      point_of[i] = count++;
      points.insert(points.end(), {s.x[i], s.y[i], std::max(s.z[i], delta)});
    }
  }
  std::vector<double>& flow = m.flow;
  flow.assign(points.size(), 0.0);
  if (count > 0) air(points.data(), count, flow.data());

  // Turbulent fluctuations for the clusters inside the boundary layer, drawn in slot order.
  std::vector<long>& draw_of = m.draw_of;
  std::vector<double>& zeta = m.zeta;
  draw_of.assign(n, -1);
  zeta.clear();
  if (ds.turbulence)
    for (std::size_t i = 0; i < n; ++i)
      if (s.state[i] == ClusterState::boundary_layer) {
        draw_of[i] = long(zeta.size());
        for (int k = 0; k < 3; ++k) zeta.push_back(m.truncated_normal());
      }

  std::vector<char>& outcome = m.outcome;
  outcome.assign(n, unchanged);
  m.impact_s.resize(n);
  m.impact_flow.resize(n);
  const auto& classes = m.cloud.classes;
#pragma omp parallel for schedule(static)
  for (long long ii = 0; ii < static_cast<long long>(n); ++ii) {
    const std::size_t i = std::size_t(ii);
    const double* U = flow.data() + 3 * point_of[i];
    const double d = s.diameter[i];
    const double uh = std::hypot(U[0], U[1]);
    if (is_resting(s.state[i])) {
      // Paper 4.5 point 3c: lift off when u* > u*t, with w = 2.8 u*t (Owen).
      const SizeClass& k = classes[std::size_t(s.size_class[i])];
      if (!(dust::friction_velocity(uh, delta, d) > k.threshold_friction_velocity_mps)) continue;
      s.vx[i] = s.vy[i] = 0.0;
      s.vz[i] = kOwenFactor * k.threshold_friction_velocity_mps;
      s.history[i] = 0;
      s.state[i] = ClusterState::boundary_layer;
      s.site[i] = -1;
      outcome[i] = lifted;
    }
    // The flow the cluster relaxes toward.
    double F[3];
    const double z0 = s.z[i];
    if (z0 >= delta) {
      F[0] = U[0];
      F[1] = U[1];
      F[2] = U[2];
    } else {
      // Inside the boundary layer (paper 4.5 point 3b): the log-law speed scaled from u(delta),
      // Teunissen's fluctuation V' = zeta T Vbar (SPEC 2), and vertically the fluctuation only.
      const double fraction = dust::log_law_fraction(z0, delta, d);
      const double mean_speed = uh * fraction;
      const double T = dust::turbulence_intensity(z0, d);
      const long z_at = draw_of[i];
      const double zx = z_at >= 0 ? zeta[std::size_t(z_at)] : 0.0;
      const double zy = z_at >= 0 ? zeta[std::size_t(z_at) + 1] : 0.0;
      const double zz = z_at >= 0 ? zeta[std::size_t(z_at) + 2] : 0.0;
      F[0] = U[0] * fraction + zx * T * mean_speed;
      F[1] = U[1] * fraction + zy * T * mean_speed;
      F[2] = zz * 0.5 * T * mean_speed;
    }
    double V[3] = {s.vx[i], s.vy[i], s.vz[i]};
    const double rel = std::sqrt((V[0] - F[0]) * (V[0] - F[0]) + (V[1] - F[1]) * (V[1] - F[1]) +
                                 (V[2] - F[2]) * (V[2] - F[2]));
    const double tau = dust::response_time(d, s.density[i], mu, rho, rel, ds.drag);
    const double decay = std::exp(-dt / tau);

    // Position, paper Eq. 16: third-order Adams-Bashforth on the velocities at the steps'
    // starts, first and second order while fewer earlier velocities exist.
    double step_x, step_y, step_z;
    if (s.history[i] == 0) {
      step_x = V[0] * dt;
      step_y = V[1] * dt;
      step_z = V[2] * dt;
    } else if (s.history[i] == 1) {
      step_x = (3.0 * V[0] - s.vx1[i]) * 0.5 * dt;
      step_y = (3.0 * V[1] - s.vy1[i]) * 0.5 * dt;
      step_z = (3.0 * V[2] - s.vz1[i]) * 0.5 * dt;
    } else {
      step_x = (23.0 * V[0] - 16.0 * s.vx1[i] + 5.0 * s.vx2[i]) * dt / 12.0;
      step_y = (23.0 * V[1] - 16.0 * s.vy1[i] + 5.0 * s.vy2[i]) * dt / 12.0;
      step_z = (23.0 * V[2] - 16.0 * s.vz1[i] + 5.0 * s.vz2[i]) * dt / 12.0;
    }

    // Does the path reach the ground inside the step? The Adams-Bashforth chord says so when
    // it ends below z = 0; the exact frozen-flow path (SPEC 3) finds the crossing time to
    // rounding (SPEC 7), and also catches an arc that dips below the ground and back.
    std::optional<double> hit;
    const double reach = std::max(std::abs(V[2]), std::abs(F[2] - g * tau)) * dt;
    if (z0 + step_z <= 0.0 || z0 <= reach) {
      dust::FrozenFlowPath path;
      path.x0 = {s.x[i], s.y[i], z0};
      path.v0 = {V[0], V[1], V[2]};
      path.flow = {F[0], F[1], F[2]};
      path.tau = tau;
      path.g = g;
      hit = path.ground_crossing(dt);
      if (!hit && z0 + step_z <= 0.0) hit = step_z < 0.0 ? z0 / -step_z * dt : 0.0;
      if (hit) {
        const Vec3 p = path.position(*hit), v = path.velocity(*hit);
        s.x[i] = p[0];
        s.y[i] = p[1];
        s.z[i] = 0.0;
        s.vx[i] = v[0];
        s.vy[i] = v[1];
        s.vz[i] = std::min(v[2], 0.0);
        s.history[i] = 0;
        m.impact_s[i] = *hit;
        m.impact_flow[i] = {F[0], F[1], F[2]};
        outcome[i] = char(outcome[i] | impacted);
        continue;
      }
    }

    s.vx2[i] = s.vx1[i];
    s.vy2[i] = s.vy1[i];
    s.vz2[i] = s.vz1[i];
    s.vx1[i] = V[0];
    s.vy1[i] = V[1];
    s.vz1[i] = V[2];
    s.history[i] = std::uint8_t(std::min(2, s.history[i] + 1));
    // Velocity, paper Eq. 15 (exact for the flow held over the step; SPEC 3).
    s.vx[i] = dust::relaxed_velocity(V[0], F[0], decay);
    s.vy[i] = dust::relaxed_velocity(V[1], F[1], decay);
    s.vz[i] = dust::relaxed_velocity(V[2], F[2], decay) - g * tau * (1.0 - decay);
    const double z1 = z0 + step_z;
    s.x[i] += step_x;
    s.y[i] += step_y;
    s.z[i] = z1;
    s.state[i] = z1 < delta ? ClusterState::boundary_layer : ClusterState::airborne;
  }

  // Serial bookkeeping, in slot order: lift-offs, then the impacts in time order.
  std::priority_queue<PendingImpact, std::vector<PendingImpact>, std::greater<PendingImpact>> queue;
  for (std::size_t i = 0; i < n; ++i) {
    if (outcome[i] == unchanged) continue;
    if (outcome[i] & lifted) {
      ++m.counters.entrainments;
      if (s.origin[i] == ClusterOrigin::bed) s.origin[i] = ClusterOrigin::entrained;
      double& first = m.first_mobilised[std::size_t(s.size_class[i])];
      if (first < 0.0) first = m.t;
      // Lift-off leaves x and y unchanged in its step (no horizontal speed yet).
      const double r = std::hypot(s.x[i] - m.cloud.centre[0], s.y[i] - m.cloud.centre[1]);
      double& closest = m.closest_lift_off[std::size_t(s.size_class[i])];
      if (closest < 0.0 || r < closest) closest = r;
      m.emit(EventKind::entrainment, m.t, i);
    }
    if (outcome[i] & impacted) queue.push(PendingImpact{m.impact_s[i], s.id[i], i, 0, m.impact_flow[i], false});
  }
  while (!queue.empty()) {
    const PendingImpact hit = queue.top();
    queue.pop();
    m.process_impact(hit, dt, queue);
  }

  // Exits, at the step's end, over every cluster (those born this step included).
  std::vector<char> keep(s.size(), 1);
  bool any_exit = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!m.outside(s.x[i], s.y[i], s.z[i])) continue;
    ++m.counters.exits;
    m.emit(EventKind::exit, m.t + dt, i);
    m.exited_kg.add(s.mass(i));
    m.exited_weight[std::size_t(s.size_class[i])] += s.weight[i];
    keep[i] = 0;
    any_exit = true;
  }
  if (any_exit) s.compact(keep);
  m.t += dt;

  // Merging to the budget (SPEC 6), one event per call that merged anything: other_id is the
  // number of groups merged, weight the clusters removed.
  if (m.merge) {
    const dust::MergeStatistics ms = dust::merge_clusters(s, *m.merge, m.t, m.merging_rng);
    if (ms.groups > 0) {
      m.counters.merges += ms.groups;
      m.counters.merged_away += ms.clusters_before - ms.clusters_after;
      if (m.wanted & event_bit(EventKind::merge)) {
        DustEvent e;
        e.kind = EventKind::merge;
        e.time_s = m.t;
        e.other_id = std::uint64_t(ms.groups);
        e.weight = double(ms.clusters_before - ms.clusters_after);
        m.events.push_back(e);
      }
    }
  }

  if (!m.events.empty()) {
    std::stable_sort(m.events.begin(), m.events.end(),
                     [](const DustEvent& a, const DustEvent& b) { return a.time_s < b.time_s; });
    for (const auto& [mask, callback] : m.callbacks)
      for (const DustEvent& e : m.events)
        if (mask & event_bit(e.kind)) callback(e);
  }
}

std::vector<ClassStatistics> DustCloud::statistics() const {
  const Impl& m = *impl_;
  const ClusterStore& s = m.cloud.store;
  std::vector<ClassStatistics> out(m.cloud.classes.size());
  std::vector<double> ever(out.size(), 0.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    // Bed grains that never lifted keep the origin bed; a placed cluster counts once it moves.
    const bool moved = s.origin[i] != ClusterOrigin::bed &&
                       (s.origin[i] != ClusterOrigin::placed || s.state[i] != ClusterState::bed);
    if (moved) ever[std::size_t(s.size_class[i])] += s.weight[i];
    if (!is_mobilised(s.state[i])) continue;
    ClassStatistics& k = out[std::size_t(s.size_class[i])];
    const double speed = std::sqrt(s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i] + s.vz[i] * s.vz[i]);
    k.mobilised_weight += s.weight[i];
    k.mean_height_m += s.weight[i] * s.z[i];
    k.mean_speed_mps += s.weight[i] * speed;
    k.max_speed_mps = std::max(k.max_speed_mps, speed);
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    ClassStatistics& st = out[k];
    if (st.mobilised_weight > 0.0) {
      st.mean_height_m /= st.mobilised_weight;
      st.mean_speed_mps /= st.mobilised_weight;
    }
    const double initial = m.cloud.classes[k].initial_weight;
    st.mobilised_fraction = initial > 0.0 ? st.mobilised_weight / initial : 0.0;
    st.ever_mobilised_fraction = initial > 0.0 ? (ever[k] + m.exited_weight[k]) / initial : 0.0;
    st.first_mobilised_s = m.first_mobilised[k];
    st.closest_lift_off_m = m.closest_lift_off[k];
  }
  return out;
}

PopulationStatistics DustCloud::population() const {
  const ClusterStore& s = impl_->cloud.store;
  PopulationStatistics p;
  std::array<CompensatedSum, 6> grains;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!is_mobilised(s.state[i])) continue;
    const std::size_t o = std::size_t(s.origin[i]);
    if (o >= grains.size()) continue;
    grains[o].add(s.weight[i]);
    ++p.clusters[o];
    ++p.mobilised_clusters;
  }
  for (std::size_t o = 0; o < grains.size(); ++o) {
    p.grains[o] = grains[o].value();
    p.represented_grains += p.grains[o];
  }
  return p;
}

MassLedger DustCloud::ledger() const {
  const Impl& m = *impl_;
  const ClusterStore& s = m.cloud.store;
  MassLedger l;
  l.initial_kg = m.initial_kg;
  l.exited_kg = m.exited_kg.value();
  CompensatedSum mobilised, bed, deposited, resting;
  bed.add(m.reservoir.total_kg());
  resting.add(m.reservoir.total_kg());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double kg = s.mass(i);
    if (is_mobilised(s.state[i])) {
      mobilised.add(kg);
      continue;
    }
    (s.state[i] == ClusterState::bed ? bed : deposited).add(kg);
    resting.add(kg);
  }
  l.mobilised_kg = mobilised.value();
  l.bed_kg = bed.value();
  l.deposited_kg = deposited.value();
  l.resting_kg = resting.value();
  return l;
}

BedChangeMap DustCloud::bed_change() const {
  const Impl& m = *impl_;
  BedChangeMap b;
  b.cells_per_side = m.reservoir.cells_per_side();
  if (b.cells_per_side == 0) return b;
  b.x0_m = m.reservoir.x0_m();
  b.y0_m = m.reservoir.y0_m();
  b.cell_m = m.reservoir.cell_m();
  b.bulk_density_kg_m3 = m.c.dust->density_kg_m3 * m.c.dust->bed->packing;
  b.initial_kg = m.initial_cell_kg;
  b.now_kg = m.cell_masses();
  return b;
}

}  // namespace dustwake
