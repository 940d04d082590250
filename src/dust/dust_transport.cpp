// The transport stages of DustCloud::step (dust_cloud.hpp, points 1-4): where the carrier's
// velocity is needed, the turbulence draws, and the per-cluster kernel (lift-off, the flow a
// cluster sees, Adams-Bashforth positions, exact velocities, the ground crossing).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "dust/dust_cloud_impl.hpp"
#include "dust/frozen_flow_path.hpp"
#include "dust/grain_physics.hpp"
#include "dust/keyed_random.hpp"
#include "dust/langevin_turbulence.hpp"
#include "dust/lift_off_rate.hpp"
#include "field/omp_threads.hpp"

namespace dustwake {

using dust::Vec3;

// Where the carrier's velocity is needed: above a resting or boundary-layer cluster at the
// boundary-layer edge (only u(delta) enters there), at an airborne one where it is. Clusters
// that still rest on a bed site share that site's point.
void DustCloud::Impl::sample_air(const AirVelocity& air) {
  const ClusterStore& s = cloud.store;
  const std::size_t n = s.size();
  points.clear();
  point_of.resize(n);
  std::vector<long> site_point(cloud.sites.size(), -1);
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.state[i] == ClusterState::bed && s.site[i] >= 0) {
      long& sp = site_point[std::size_t(s.site[i])];
      if (sp < 0) {
        sp = long(count++);
        const auto& xy = cloud.sites[std::size_t(s.site[i])];
        points.insert(points.end(), {xy[0], xy[1], delta});
      }
      point_of[i] = std::size_t(sp);
    } else {
      point_of[i] = count++;
      points.insert(points.end(), {s.x[i], s.y[i], std::max(s.z[i], delta)});
    }
  }
  flow.assign(points.size(), 0.0);
  if (count > 0) air(points.data(), count, flow.data());
}

// Turbulent fluctuations for the clusters inside the boundary layer, each cluster's three
// keyed by (its id, the step), so that no slot order enters.
void DustCloud::Impl::draw_turbulence() {
  const ClusterStore& s = cloud.store;
  const std::size_t n = s.size();
  draw_of.assign(n, -1);
  zeta.clear();
  if (!c.dust->turbulence || uses_langevin()) return;
  for (std::size_t i = 0; i < n; ++i)
    if (s.state[i] == ClusterState::boundary_layer) {
      draw_of[i] = long(zeta.size());
      dust::KeyedNormals normal(c.run.seed, dust::RandomStream::turbulence, s.id[i], step_index);
      for (int k = 0; k < 3; ++k) zeta.push_back(truncated_normal(normal));
    }
}

// Every cluster's update reads and writes only its own data, so the loop runs in parallel.
void DustCloud::Impl::transport(double dt) {
  const std::size_t n = cloud.store.size();
  outcome.assign(n, dust::unchanged);
  impact_s.resize(n);
  impact_flow.resize(n);
  if (stress) {
    gain_x.assign(n, 0.0);
    gain_y.assign(n, 0.0);
    gain_cell.assign(n, -1);
  }
  if (track_surface_ustar) ustar_seen.assign(n, std::numeric_limits<double>::quiet_NaN());
#pragma omp parallel for schedule(static) num_threads(field::omp_threads(c.run.threads))
  for (long long ii = 0; ii < static_cast<long long>(n); ++ii) transport_cluster(std::size_t(ii), dt);
}

// Paper 4.5 point 3c: a resting cluster lifts off when u* > u*t (with dust.lift_off = "rate"
// at the rate of lift_off_rate.hpp), with w = 2.8 u*t (Owen). Its horizontal velocity is
// zero, or (SPEC 4) the one it came to rest with in the step before; that memory lasts one
// step.
bool DustCloud::Impl::lift_off_if_above_threshold(std::size_t i, double u_delta, double dt) {
  ClusterStore& s = cloud.store;
  const SizeClass& k = cloud.classes[std::size_t(s.size_class[i])];
  const double keep_vx = s.relift_vx[i], keep_vy = s.relift_vy[i];
  s.relift_vx[i] = s.relift_vy[i] = 0.0;
  const double u_star = dust::friction_velocity(u_delta, delta, s.diameter[i]);
  if (!(u_star > k.threshold_friction_velocity_mps)) return false;
  if (c.dust->lift_off == LiftOffModel::rate &&
      !lifts_at_rate(i, u_star, k.threshold_friction_velocity_mps, dt))
    return false;
  s.vx[i] = keep_vx;
  s.vy[i] = keep_vy;
  s.vz[i] = dust::kOwenFactor * k.threshold_friction_velocity_mps;
  s.history[i] = 0;
  s.state[i] = ClusterState::boundary_layer;
  s.site[i] = -1;
  outcome[i] = dust::lifted;
  return true;
}

// Anderson & Haff's (1991) N_a = zeta rho (u*^2 - u*t^2) over the grains n_held the cluster's
// share holds, drawn keyed by (seed, cluster id, step) so no order or thread count enters.
bool DustCloud::Impl::lifts_at_rate(std::size_t i, double u_star, double u_star_t,
                                    double dt) const {
  const ClusterStore& s = cloud.store;
  const double rho = c.air.density_kg_m3;
  const double flux = dust::aerodynamic_entrainment_flux(
      c.dust->lift_off_coefficient, rho * u_star * u_star, rho * u_star_t * u_star_t);
  const double p = dust::lift_off_probability(flux, lift_off_held[std::size_t(s.size_class[i])], dt);
  return dust::keyed_uniform(c.run.seed, dust::RandomStream::lift_off, s.id[i], step_index) <= p;
}

// The flow the cluster relaxes toward: above delta the carrier's; inside the boundary layer
// (paper 4.5 point 3b) the log-law speed scaled from u(delta), Teunissen's fluctuation
// V' = zeta T Vbar (SPEC 2), and vertically the fluctuation only.
Vec3 DustCloud::Impl::flow_seen(std::size_t i, const double* U, double u_delta) const {
  const ClusterStore& s = cloud.store;
  const double z0 = s.z[i];
  if (z0 >= delta) return {U[0], U[1], U[2]};
  const double d = s.diameter[i];
  const double fraction = dust::log_law_fraction(z0, delta, d);
  const double mean_speed = u_delta * fraction;
  const double T = dust::turbulence_intensity(z0, d);
  const long z_at = draw_of[i];
  const double zx = z_at >= 0 ? zeta[std::size_t(z_at)] : 0.0;
  const double zy = z_at >= 0 ? zeta[std::size_t(z_at) + 1] : 0.0;
  const double zz = z_at >= 0 ? zeta[std::size_t(z_at) + 2] : 0.0;
  return {U[0] * fraction + zx * T * mean_speed, U[1] * fraction + zy * T * mean_speed,
          zz * 0.5 * T * mean_speed};
}

// The flow a cluster relaxes toward with the Langevin model: the mean flow (below delta the
// log law scaled from u(delta) with no vertical part, SPEC 2 and 4; above it the carrier's)
// plus the air's fluctuation, advanced over the step along the cluster's path and held over
// it (langevin_turbulence.hpp); it is kept between steps in units of the local rms. A cluster
// just lifted starts from the stationary fluctuation; one above the wall-jet layer has none
// (and forgets it).
Vec3 DustCloud::Impl::langevin_flow(std::size_t i, const double* U, double u_delta, double dt) {
  ClusterStore& s = cloud.store;
  const double z0 = s.z[i], d = s.diameter[i];
  const double fraction = z0 >= delta ? 1.0 : dust::log_law_fraction(z0, delta, d);
  const Vec3 mean = {U[0] * fraction, U[1] * fraction, z0 >= delta ? U[2] : 0.0};
  if (z0 > delta + langevin.jet_layer_height_m) {
    s.tu[i] = s.tv[i] = s.tw[i] = 0.0;
    return mean;
  }
  const dust::NearGroundFlow near{dust::friction_velocity(u_delta, delta, d),
                                  dust::roughness_length(d), delta, u_delta};
  if (!(near.u_star > 0.0) && z0 <= delta) {  // no stress (a still air, or the coupling's
    s.tu[i] = s.tv[i] = s.tw[i] = 0.0;        // floor 0): no surface-layer turbulence
    return mean;
  }
  dust::KeyedNormals draw(c.run.seed, dust::RandomStream::langevin, s.id[i], step_index);
  const dust::TurbulenceScales here = dust::near_ground_scales(z0, near, langevin);
  dust::Fluctuation f = dust::denormalised({s.tu[i], s.tv[i], s.tw[i]}, here);
  if (outcome[i] & dust::lifted) {
    const double xi[3] = {draw(), draw(), draw()};
    f = dust::stationary_fluctuation(here, xi);
  }
  f = dust::advance_along_path(f, z0, s.vz[i], dt, near, langevin, draw);
  const double z_end = z0 + s.vz[i] * dt;  // where advance_along_path's path ends
  const dust::Fluctuation kept =
      dust::normalised(f, dust::near_ground_scales(z_end, near, langevin));
  s.tu[i] = kept.u;
  s.tv[i] = kept.v;
  s.tw[i] = kept.w;
  return {mean[0] + f.u, mean[1] + f.v, mean[2] + f.w};
}

// The flight record: `duration` more seconds in the air, along the chord from (x0, y0, z0) to
// where the cluster is now.
void DustCloud::Impl::record_flight(std::size_t i, double x0, double y0, double z0,
                                    double duration) {
  ClusterStore& s = cloud.store;
  s.flight_s[i] += duration;
  s.flight_m[i] += std::sqrt((s.x[i] - x0) * (s.x[i] - x0) + (s.y[i] - y0) * (s.y[i] - y0) +
                             (s.z[i] - z0) * (s.z[i] - z0));
}

// Position, paper Eq. 16: third-order Adams-Bashforth on the velocities at the steps'
// starts, first and second order while fewer earlier velocities exist.
Vec3 DustCloud::Impl::adams_bashforth_step(std::size_t i, const Vec3& V, double dt) const {
  const ClusterStore& s = cloud.store;
  if (s.history[i] == 0) return {V[0] * dt, V[1] * dt, V[2] * dt};
  if (s.history[i] == 1)
    return {(3.0 * V[0] - s.vx1[i]) * 0.5 * dt, (3.0 * V[1] - s.vy1[i]) * 0.5 * dt,
            (3.0 * V[2] - s.vz1[i]) * 0.5 * dt};
  return {(23.0 * V[0] - 16.0 * s.vx1[i] + 5.0 * s.vx2[i]) * dt / 12.0,
          (23.0 * V[1] - 16.0 * s.vy1[i] + 5.0 * s.vy2[i]) * dt / 12.0,
          (23.0 * V[2] - 16.0 * s.vz1[i] + 5.0 * s.vz2[i]) * dt / 12.0};
}

// Does the path reach the soil surface inside the step? The Adams-Bashforth chord says so when
// it ends below it; the exact frozen-flow path (SPEC 3) finds the crossing time to rounding
// (SPEC 7), and also catches an arc that dips below the ground and back. On a crossing the
// cluster is put there, with the impact recorded for the serial stage.
bool DustCloud::Impl::stop_at_ground(std::size_t i, const Vec3& V, const Vec3& F, double tau,
                                     double step_z, double dt) {
  ClusterStore& s = cloud.store;
  const double g = c.air.gravity_mps2;
  const double z0 = s.z[i];
  const double reach = std::max(std::abs(V[2]), std::abs(F[2] - g * tau)) * dt;
  if (!(z0 + step_z <= surface || z0 - surface <= reach)) return false;
  dust::FrozenFlowPath path;
  path.x0 = {s.x[i], s.y[i], z0};
  path.v0 = V;
  path.flow = F;
  path.tau = tau;
  path.g = g;
  path.ground = surface;
  std::optional<double> hit = path.ground_crossing(dt);
  if (!hit && z0 + step_z <= surface) hit = step_z < 0.0 ? (z0 - surface) / -step_z * dt : 0.0;
  if (!hit) return false;
  const Vec3 p = path.position(*hit), v = path.velocity(*hit);
  s.x[i] = p[0];
  s.y[i] = p[1];
  s.z[i] = surface;
  s.vx[i] = v[0];
  s.vy[i] = v[1];
  s.vz[i] = std::min(v[2], 0.0);
  s.history[i] = 0;
  record_flight(i, path.x0[0], path.x0[1], z0, *hit);
  impact_s[i] = *hit;
  impact_flow[i] = F;
  outcome[i] = char(outcome[i] | dust::impacted);
  return true;
}

void DustCloud::Impl::transport_cluster(std::size_t i, double dt) {
  ClusterStore& s = cloud.store;
  const double* U = flow.data() + 3 * point_of[i];
  double uh = std::hypot(U[0], U[1]);
  const double x0 = s.x[i], y0 = s.y[i], z0 = s.z[i];
  double reduced[3];
  if (stress && z0 < delta) {  // [dust.coupling]: the log law of the reduced u* below delta
    const double k = coupling_scale(i, U, uh);
    reduced[0] = U[0] * k;
    reduced[1] = U[1] * k;
    reduced[2] = U[2];
    U = reduced;
    uh *= k;
  }
  if (track_surface_ustar && z0 < delta)
    ustar_seen[i] = dust::friction_velocity(uh, delta, s.diameter[i]);
  if (is_resting(s.state[i]) && !lift_off_if_above_threshold(i, uh, dt)) return;
  const Vec3 F = uses_langevin() ? langevin_flow(i, U, uh, dt) : flow_seen(i, U, uh);
  const Vec3 V = {s.vx[i], s.vy[i], s.vz[i]};
  const double rel = std::sqrt((V[0] - F[0]) * (V[0] - F[0]) + (V[1] - F[1]) * (V[1] - F[1]) +
                               (V[2] - F[2]) * (V[2] - F[2]));
  const double tau = dust::response_time(s.diameter[i], s.density[i], c.air.viscosity_pa_s,
                                         c.air.density_kg_m3, rel, c.dust->drag);
  const double decay = std::exp(-dt / tau);
  const Vec3 step = adams_bashforth_step(i, V, dt);
  if (stop_at_ground(i, V, F, tau, step[2], dt)) {
    record_drag_gain(i, V, x0, y0, z0);
    return;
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
  s.vz[i] = dust::relaxed_velocity(V[2], F[2], decay) - c.air.gravity_mps2 * tau * (1.0 - decay);
  const double z1 = s.z[i] + step[2];
  s.x[i] += step[0];
  s.y[i] += step[1];
  s.z[i] = z1;
  s.flight_s[i] += dt;
  s.flight_m[i] += std::sqrt(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
  s.state[i] = z1 < delta ? ClusterState::boundary_layer : ClusterState::airborne;
  record_drag_gain(i, V, x0, y0, z0);
}

}  // namespace dustwake
