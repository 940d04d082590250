// Impacts inside a step (SPEC 5 and 7; the sequence is in dust_cloud.hpp, point 4): the
// crater, the rebound and the ejecta of one impact, in particle or cluster mode, and the
// flight of what leaves the ground to the step's end or its next impact.
#include <algorithm>
#include <cmath>
#include <optional>

#include "dust/dust_cloud_impl.hpp"
#include "dust/frozen_flow_path.hpp"
#include "dust/grain_physics.hpp"

namespace dustwake {

using dust::Vec3;

// One impact (SPEC 5): crater, rebound, ejecta, in the paper's particle mode or in cluster
// mode; the grains that leave the ground fly on to the step's end. A cluster born in this
// step that impacts again in it rebounds or comes to rest but ejects nothing until the next
// step (a numerical bound: without it one impact in a long step with a downdraft can start
// a cascade of ever shorter hops that never reaches the step's end).
void DustCloud::Impl::process_impact(const dust::PendingImpact& hit, double dt,
                                     dust::ImpactQueue& queue) {
  ClusterStore& s = cloud.store;
  const std::size_t j = hit.slot;
  const double time = t + hit.s;
  ++counters.impacts;
  impact_draws = dust::KeyedBits(c.run.seed, dust::RandomStream::bombardment, hit.id, step_index,
                                 std::uint64_t(hit.count));
  const DustSettings& ds = *c.dust;
  if (!ds.bombardment) {
    emit(EventKind::impact, time, j);
    put_to_rest(j, time, s.vx[j], s.vy[j]);
    return;
  }
  const BombardmentSettings& b = *ds.bombardment;
  if (b.splash == SplashModel::energy) return process_energy_impact(hit, dt, queue);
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
    put_to_rest(j, time, 0.0, 0.0);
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
    draw_particle_mode_ejecta(b, vr, nb, w, grain_kg, px, py, cls, lift_off_vz, born_v, born_w,
                              first_is_rebound);
  } else {
    // The w (N_B + 1) grains replace the impacting w. Of those that stay down, the impacting
    // grains' share comes to rest on the surface, as the impacting particle does in particle
    // mode, and can be lifted again (or joins the bed: stopped_impactor); the ejecta's share
    // never left the bed.
    double returned = 0.0, resting = 0.0;
    spawn_cluster_mode(b, vr, nb, w, grain_kg, px, py, cls, lift_off_vz, born_v, born_w,
                       returned, resting, first_is_rebound);
    settle_cluster_outcome(j, time, !born_v.empty() && first_is_rebound, resting, w, returned);
    give_to_bed(px, py, cls, returned * grain_kg);
  }
  launch_born(hit, dt, time, first_is_rebound, born_v, born_w, w, queue);
}

// The paper's model: an integer N by unbiased stochastic rounding or truncation
// (ejecta_rounding; as far as the cell's erodible mass allows: outside the bed an impact only
// rebounds), the N + 1 grains (the rebound one first) drawn from the normal of Eqs. 26 and 30
// by Box-Muller, or with impactor = "rebounds" the first keeping Eq. 20's V_R and the N
// ejecta drawn; an ejectum too slow to leave goes back into the bed. Cluster mode takes it
// too where the N_B + 1 grains are no more than the K clusters that would carry them: then
// each grain is a cluster of weight w (K clusters for every slow impact would multiply the
// count far faster than the grains, and the merge that undid it would bias the cascade).
void DustCloud::Impl::draw_particle_mode_ejecta(const BombardmentSettings& b, const Vec3& vr,
                                                double nb, double w, double grain_kg, double px,
                                                double py, int cls, double lift_off_vz,
                                                std::vector<Vec3>& born_v,
                                                std::vector<double>& born_w,
                                                bool& first_is_rebound) {
  long n = round_ejecta(b, nb);
  const double grain_kg_w = w * grain_kg;  // one ejectum of the impacting cluster's weight
  const double want_kg = double(n) * grain_kg_w;
  const double taken = n > 0 ? take_from_bed(px, py, cls, want_kg) : 0.0;
  if (taken < want_kg) {  // the cell is (nearly) exhausted: the whole ejecta it holds
    n = long(std::floor(taken / grain_kg_w));
    give_to_bed(px, py, cls, std::max(0.0, taken - double(n) * grain_kg_w));
  }
  const dust::EjectaMoments m = dust::ejecta_moments(vr, double(n));
  const Vec3 sd = {std::sqrt(m.variance[0]), std::sqrt(m.variance[1]), std::sqrt(m.variance[2])};
  const bool shares = b.impactor == ImpactorRole::shares;
  for (long k = 0; k <= n; ++k) {
    Vec3 v = vr;  // impactor = "rebounds": grain 0 keeps Eq. 20's V_R
    if (k > 0 || shares)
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
}

// The impacting cluster rebounds (if the first of `born_v` is its own) or comes to rest; the
// rest of `born_v` become ejecta clusters. Each flies on to the step's end.
void DustCloud::Impl::launch_born(const dust::PendingImpact& hit, double dt, double time,
                                  bool first_is_rebound, const std::vector<Vec3>& born_v,
                                  const std::vector<double>& born_w, double w,
                                  dust::ImpactQueue& queue) {
  ClusterStore& s = cloud.store;
  const std::size_t j = hit.slot;
  // Where and what the ejecta are, read before the rebound moves the impacting cluster.
  const double px = s.x[j], py = s.y[j], d = s.diameter[j], rho_p = s.density[j];
  const int cls = s.size_class[j];
  const Vec3 air_fluctuation = {s.tu[j], s.tv[j], s.tw[j]};  // the ejecta's air is the impact's
  if (born_v.empty() || !first_is_rebound) stop_impactor(j, time);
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
    const std::size_t q = s.add(px, py, surface, d, rho_p, born_w[k], ClusterState::boundary_layer,
                                ClusterOrigin::ejected, time, cls);
    s.vx[q] = born_v[k][0];
    s.vy[q] = born_v[k][1];
    s.vz[q] = born_v[k][2];
    s.tu[q] = air_fluctuation[0];
    s.tv[q] = air_fluctuation[1];
    s.tw[q] = air_fluctuation[2];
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
// the surface; `returned` is the ejecta's, w N_B (1 - p_up), which stays in the bed. With
// impactor = "rebounds" the impacting w keeps V_R (first of `born_v`, or `resting` where it
// cannot rise) and only the w N_B ejecta are spread over the K clusters.
void DustCloud::Impl::spawn_cluster_mode(const BombardmentSettings& b, const Vec3& vr, double nb,
                                          double w, double grain_kg, double px, double py,
                                          int cls, double lift_off_vz, std::vector<Vec3>& born_v,
                                          std::vector<double>& born_w, double& returned,
                                          double& resting, bool& first_is_rebound) {
  const double taken = take_from_bed(px, py, cls, w * nb * grain_kg);
  const double n = taken / (w * grain_kg);
  returned = resting = 0.0;  // grains that stay down: ejecta, and the impacting grains
  const bool shares = b.impactor == ImpactorRole::shares;
  if (!shares) {  // impactor = "rebounds": the impacting w keeps Eq. 20's V_R, or stays down
    first_is_rebound = vr[2] > lift_off_vz;
    if (first_is_rebound) {
      born_v.push_back(vr);
      born_w.push_back(w);
    } else {
      resting = w;
    }
  }
  const dust::EjectaMoments m = dust::ejecta_moments(vr, n);
  const double sz = std::sqrt(m.variance[2]);
  if (!(sz > 0.0) && m.mean[2] > lift_off_vz) {  // N_B = 0 (an exhausted cell): a rebound
    if (shares) {
      born_v.push_back(m.mean);
      born_w.push_back(w);
    }
    return;
  }
  // No vertical spread otherwise means V_Rz = 0 (e = 0): nothing rises.
  const dust::TruncatedNormal up =
      sz > 0.0 ? dust::truncated_above(m.mean[2], sz, lift_off_vz) : dust::TruncatedNormal{};
  if (shares) resting = w * (1.0 - up.share);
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
    born_w.push_back(w * (shares ? n + 1.0 : n) * up.share / double(spawned.size()));
  }
}

// K draws: x and y from the normal, z from the normal truncated at the lift-off speed (by
// inverting its distribution function); x and y are then shifted and scaled so that their
// mean and variance are exact, z shifted and scaled too where that keeps every draw above
// the lift-off speed.
std::vector<Vec3> DustCloud::Impl::sampled_with_exact_moments(int K, const Vec3& mu,
                                                              const Vec3& var,
                                                              double z_mean_untruncated,
                                                              double z_sd, double lift_off_vz) {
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

// Carries cluster j, which leaves the ground (or is born) at `s` into a step of length dt,
// on the exact frozen-flow path to the step's end, or to its next impact.
void DustCloud::Impl::fly_rest_of_step(std::size_t j, double s0, double dt, const Vec3& F,
                                        int count, bool born_this_step,
                                        dust::ImpactQueue& queue) {
  ClusterStore& s = cloud.store;
  const DustSettings& ds = *c.dust;
  dust::FrozenFlowPath path;
  path.x0 = {s.x[j], s.y[j], s.z[j]};
  path.v0 = {s.vx[j], s.vy[j], s.vz[j]};
  path.flow = F;
  path.g = c.air.gravity_mps2;
  path.ground = surface;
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
  s.flight_s[j] += s_end;
  s.flight_m[j] += std::sqrt((p[0] - path.x0[0]) * (p[0] - path.x0[0]) +
                             (p[1] - path.x0[1]) * (p[1] - path.x0[1]) +
                             (p[2] - path.x0[2]) * (p[2] - path.x0[2]));
  s.x[j] = p[0];
  s.y[j] = p[1];
  s.vx[j] = v[0];
  s.vy[j] = v[1];
  s.vz[j] = v[2];
  add_flight_gain(j, path.x0[0], path.x0[1], path.x0[2], path.v0);  // [dust.coupling]
  if (hit) {
    s.z[j] = surface;
    queue.push(dust::PendingImpact{s0 + *hit, s.id[j], j, count + 1, F, born_this_step});
  } else {
    s.z[j] = p[2];
    s.state[j] = p[2] < delta ? ClusterState::boundary_layer : ClusterState::airborne;
  }
}

// Cluster mode's grains that stay down: with the impacting cluster's own slot rebounding
// (`rebound_in_slot`) its `resting` share comes to rest as a new cluster (or joins the bed,
// stopped_impactor = "bed"); otherwise the slot keeps that share and launch_born stops it.
void DustCloud::Impl::settle_cluster_outcome(std::size_t j, double time, bool rebound_in_slot,
                                             double resting, double w, double& returned) {
  ClusterStore& s = cloud.store;
  if (!rebound_in_slot) {
    s.weight[j] = resting;  // all of w (the shares sum to 1), up to rounding
  } else if (!(resting > 1e-9 * w)) {
    returned += resting;  // under a billionth of the impacting weight: not worth a cluster
  } else if (joins_bed(s.x[j], s.y[j])) {
    returned += resting;
  } else {
    const std::size_t q = s.add(s.x[j], s.y[j], surface, s.diameter[j], s.density[j], resting,
                                ClusterState::deposited, s.origin[j], time, s.size_class[j]);
    put_to_rest(q, time, 0.0, 0.0);
  }
}

// Whether an impacting grain that cannot rise at (x, y) joins the bed's store (SPEC 5 (b)):
// stopped_impactor = "bed", and a ground cell there to hold it.
bool DustCloud::Impl::joins_bed(double x, double y) const {
  const DustSettings& ds = *c.dust;
  return ds.bombardment && ds.bombardment->stopped_impactor == StoppedImpactor::bed &&
         reservoir.cell_at(x, y) >= 0;
}

// An impacting cluster that cannot rise: it rests on the surface, or (stopped_impactor =
// "bed") its grains join the bed's store and the emptied cluster goes at the step's end.
void DustCloud::Impl::stop_impactor(std::size_t j, double time) {
  ClusterStore& s = cloud.store;
  put_to_rest(j, time, 0.0, 0.0);
  if (!(s.weight[j] > 0.0) || !joins_bed(s.x[j], s.y[j])) return;
  give_to_bed(s.x[j], s.y[j], s.size_class[j], s.mass(j));
  s.weight[j] = 0.0;
  absorbed.push_back(j);
  ++counters.returned_to_bed;
}

// N_B as an integer (ejecta_rounding): unbiased stochastic rounding or floor.
long DustCloud::Impl::round_ejecta(const BombardmentSettings& b, double nb) {
  if (b.ejecta_rounding == EjectaRounding::truncate) return long(std::floor(nb));
  return dust::stochastic_round(nb, uniform());
}

// Rest on the surface, remembering the horizontal velocity to keep if lifted in the next step.
void DustCloud::Impl::put_to_rest(std::size_t j, double time, double relift_vx, double relift_vy) {
  ClusterStore& s = cloud.store;
  s.relift_vx[j] = relift_vx;
  s.relift_vy[j] = relift_vy;
  s.z[j] = surface;
  s.vx[j] = s.vy[j] = s.vz[j] = 0.0;
  s.tu[j] = s.tv[j] = s.tw[j] = 0.0;
  s.history[j] = 0;
  s.state[j] = ClusterState::deposited;
  ++counters.depositions;
  emit(EventKind::deposition, time, j);
}

void DustCloud::Impl::emit(EventKind kind, double time, std::size_t slot, std::uint64_t other,
                           double ejected, double crater) {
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

}  // namespace dustwake
