// DustCloud::step() and the cloud's statistics (the sequence is in dust_cloud.hpp).
#include "dustwake/dust_cloud.hpp"

#include <algorithm>
#include <cmath>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include "dust/bed_layout.hpp"
#include "dust/grain_physics.hpp"
#include "dust/random_streams.hpp"

namespace dustwake {
namespace {

using dust::kOwenFactor;

// Neumaier's compensated sum (Neumaier 1974): the ledger adds millions of cluster masses of
// very different size, and a plain sum drifts by ~N eps relative, above SPEC 6's 1e-12.
struct CompensatedSum {
  double sum = 0.0, carry = 0.0;
  void add(double x) {
    const double t = sum + x;
    carry += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + carry; }
};

// What happened to one cluster in a step, gathered after the parallel update.
enum Outcome : char { unchanged = 0, lifted = 1, deposited = 2, exited = 4 };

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
  std::vector<double> first_mobilised;  // per class, -1 until the first lift-off
  std::vector<double> closest_lift_off;  // per class, m, -1 until the first lift-off
  boost::random::mt19937_64 turbulence_rng;
  boost::random::normal_distribution<double> normal{0.0, 1.0};

  explicit Impl(const Case& cs)
      : c(cs), cloud(dust::lay_out_cloud(cs)), delta(cs.bl_thickness_m()),
        turbulence_rng(dust::stream_seed(cs.run.seed, dust::RandomStream::turbulence)) {
    first_mobilised.assign(cloud.classes.size(), -1.0);
    closest_lift_off.assign(cloud.classes.size(), -1.0);
    exited_weight.assign(cloud.classes.size(), 0.0);
    CompensatedSum initial;
    for (std::size_t i = 0; i < cloud.store.size(); ++i) initial.add(cloud.store.mass(i));
    initial_kg = initial.value();
  }

  // zeta of paper Eq. 17: a standard normal variate truncated to [-1, 1] (SPEC 2), by
  // rejection (accepts 68% of draws).
  double truncated_normal() {
    for (;;) {
      const double z = normal(turbulence_rng);
      if (z >= -1.0 && z <= 1.0) return z;
    }
  }

  bool outside(double x, double y, double z) const {
    const double hw = cloud.half_width_m;
    return std::abs(x - cloud.centre[0]) > hw || std::abs(y - cloud.centre[1]) > hw ||
           z > c.dust->domain_top_m;
  }
};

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
const ClusterStore& DustCloud::clusters() const { return impl_->cloud.store; }
const std::vector<SizeClass>& DustCloud::size_classes() const { return impl_->cloud.classes; }
const DustCounters& DustCloud::counters() const { return impl_->counters; }
double DustCloud::bl_thickness_m() const { return impl_->delta; }
const std::vector<std::uint64_t>& DustCloud::tracer_ids() const { return impl_->cloud.tracer_ids; }

void DustCloud::step(double dt, const AirVelocity& air) {
  Impl& m = *impl_;
  ClusterStore& s = m.cloud.store;
  const std::size_t n = s.size();
  const double delta = m.delta;
  const double rho = m.c.air.density_kg_m3, mu = m.c.air.viscosity_pa_s;
  const double g = m.c.air.gravity_mps2;
  const DustSettings& ds = *m.c.dust;

  // Where the carrier's velocity is needed: above a resting or boundary-layer cluster at the
  // boundary-layer edge (only u(delta) enters there), at an airborne one where it is. Clusters
  // that still rest on a bed site share that site's point.
  std::vector<double> points;
  std::vector<std::size_t> point_of(n);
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
  std::vector<double> flow(points.size(), 0.0);
  if (count > 0) air(points.data(), count, flow.data());

  // Turbulent fluctuations for the clusters inside the boundary layer, drawn in slot order.
  std::vector<long> draw_of(n, -1);
  std::vector<double> zeta;
  if (ds.turbulence)
    for (std::size_t i = 0; i < n; ++i)
      if (s.state[i] == ClusterState::boundary_layer) {
        draw_of[i] = long(zeta.size());
        for (int k = 0; k < 3; ++k) zeta.push_back(m.truncated_normal());
      }

  std::vector<char> outcome(n, unchanged);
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
    if (z1 <= 0.0) {
      // The path reaches the ground inside the step: rest where it crosses z = 0 (SPEC 4).
      const double f = step_z < 0.0 ? z0 / -step_z : 0.0;
      s.x[i] += f * step_x;
      s.y[i] += f * step_y;
      s.z[i] = 0.0;
      s.vx[i] = s.vy[i] = s.vz[i] = 0.0;
      s.history[i] = 0;
      s.state[i] = ClusterState::deposited;
      outcome[i] = char(outcome[i] | deposited);
    } else {
      s.x[i] += step_x;
      s.y[i] += step_y;
      s.z[i] = z1;
      s.state[i] = z1 < delta ? ClusterState::boundary_layer : ClusterState::airborne;
    }
    if (m.outside(s.x[i], s.y[i], s.z[i])) outcome[i] = char(outcome[i] | exited);
  }

  // Serial bookkeeping, in slot order.
  std::vector<char> keep(n, 1);
  bool any_exit = false;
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
    }
    if (outcome[i] & deposited) ++m.counters.depositions;
    if (outcome[i] & exited) {
      ++m.counters.exits;
      m.exited_kg.add(s.mass(i));
      m.exited_weight[std::size_t(s.size_class[i])] += s.weight[i];
      keep[i] = 0;
      any_exit = true;
    }
  }
  if (any_exit) s.compact(keep);
  m.t += dt;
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

MassLedger DustCloud::ledger() const {
  const Impl& m = *impl_;
  const ClusterStore& s = m.cloud.store;
  MassLedger l;
  l.initial_kg = m.initial_kg;
  l.exited_kg = m.exited_kg.value();
  CompensatedSum mobilised, resting;
  for (std::size_t i = 0; i < s.size(); ++i)
    (is_mobilised(s.state[i]) ? mobilised : resting).add(s.mass(i));
  l.mobilised_kg = mobilised.value();
  l.resting_kg = resting.value();
  return l;
}

}  // namespace dustwake
