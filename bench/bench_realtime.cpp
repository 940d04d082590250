// The real-time factor (simulated seconds per wall second) of the presets (issue 6, item 4):
// the Bo105 hover at z/R = 1 (the default case, examples/bo105_hige.toml, hub at z = R) with
// `clusters` airborne clusters, stepped as run_case steps it (src/sim/case_runner.cpp): one
// dust step in the carrier's velocity at t (gridded or direct, as sim::DustAir chooses), then
// the wake's step.
//
// RealTime/<preset: 0 full, 1 realtime>/<threads>/<clusters>/<timed steps>/<warm: 0, 1>
//   warm = 1: the rotor is trimmed out of ground effect first, as `dustwake run` does (its
//   time is the trim_wall_s and trim_cpu_s counters, not part of the factor), and the wake is
//   then grown untimed for wake.turns revolutions from the prescribed seed, so that the
//   timed steps see the wake at its full length. warm = 0 (the CTest smoke path): collective
//   held at 8.1 deg, no trim, the seed's wake.
//   The clusters are then placed in the air (deterministically, below) at the wake's time,
//   beside the case's 2000 bed clusters and 4 tracers, and `timed steps` steps are timed.
// Counters: rtf_wall, rtf_cpu (simulated seconds per wall second, and per CPU second of the
//   process divided by the thread count: what the steps would take on cores of their own),
//   step_ms (wall), and the profile of a step in CPU ms (process CPU / threads): wake_ms
//   (Simulation::step: lifting line, emission, ARKODE right-hand sides, ageing), refresh_ms
//   (the grid's sampling, averaged over the steps), dust_velocity_ms (the clusters' air
//   velocity: interpolation, and direct evaluation outside the grid or without one),
//   dust_physics_ms (the rest of DustCloud::step: drag, lift-off, turbulence, impacts);
//   airborne_start and airborne_end (clusters above the ground), markers.
//
// The dust step below is sim::DustAir::step written out, so that its parts can be timed:
// same rule for the dust step (every dust.step_interval-th wake step, by that many steps) and
// for the refresh (at a dust step, refresh_steps or more steps after the last sampling), and
// the same calls, so the same arithmetic.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "bo105_wake.hpp"
#include "cpu_clock.hpp"
#include "dustwake/case.hpp"
#include "dustwake/dust_cloud.hpp"
#include "dustwake/simulation.hpp"
#include "sim/velocity_grid.hpp"

namespace {

using dustwake::bench::cpu_seconds;

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The fractional part of k alpha: an additive recurrence (Weyl sequence) with the inverse
// powers of the plastic-number generalisation of the golden ratio (Roberts' R_3 sequence),
// well spread in 3-D and the same on every platform, unlike std:: distributions.
void spread_point(long k, double& u1, double& u2, double& u3) {
  constexpr double g = 1.2207440846057596;  // root of x^4 = x + 1
  const double kk = double(k) + 0.5;
  u1 = std::fmod(kk / g, 1.0);
  u2 = std::fmod(kk / (g * g), 1.0);
  u3 = std::fmod(kk / (g * g * g), 1.0);
}

// `n` clusters at rest in the air above the ground under and around the rotor: uniform in
// area over 0.5 R <= r <= 3 R (where the groundwash runs, out to the radius the 10-turn
// wake spreads to on the ground) and uniform in height from delta + 0.05 m to 2.5 m.
void place_airborne(dustwake::Case& c, long n) {
  const double R = c.rotors.front().radius_m;
  const double r0 = 0.5 * R, r1 = 3.0 * R;
  const double z0 = c.bl_thickness_m() + 0.05, z1 = 2.5;
  for (long k = 0; k < n; ++k) {
    double u1, u2, u3;
    spread_point(k, u1, u2, u3);
    const double r = std::sqrt(r0 * r0 + u1 * (r1 * r1 - r0 * r0));
    const double phi = 2.0 * M_PI * u2;
    dustwake::ExplicitCluster e;
    e.position_m = {r * std::cos(phi), r * std::sin(phi), z0 + u3 * (z1 - z0)};
    e.diameter_m = c.dust->bins.front().diameter_m;
    e.density_kg_m3 = c.dust->density_kg_m3;
    c.dust->clusters.push_back(e);
  }
}

long airborne(const dustwake::DustCloud& dust) {
  const dustwake::ClusterStore& s = dust.clusters();
  long n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) n += s.z[i] > 0.0 ? 1 : 0;
  return n;
}

void RealTime(benchmark::State& state) {
  const bool realtime = state.range(0) == 1;
  const int threads = int(state.range(1));
  const long clusters = long(state.range(2));
  const long timed_steps = long(state.range(3));
  const bool warm = state.range(4) == 1;
  // The default case, with the keys the realtime preset covers left to it (bo105_wake.hpp).
  dustwake::Case c = dustwake::parse_case(
      dustwake::testing::bo105_preset_text(realtime ? "realtime" : "full"),
      {"run.threads=" + std::to_string(threads)}, "bo105");
  omp_set_num_threads(threads);
  double trim_wall = 0.0, trim_cpu = 0.0;
  std::vector<double> collective(c.rotors.size(), 8.1);
  if (warm) {
    const double w0 = wall_seconds(), c0 = cpu_seconds();
    collective = dustwake::trim_collectives_out_of_ground_effect(c);
    trim_wall = wall_seconds() - w0;
    trim_cpu = (cpu_seconds() - c0) / threads;
  }
  for (std::size_t r = 0; r < c.rotors.size(); ++r) {
    c.rotors[r].collective_deg = collective[r];
    c.rotors[r].trim_thrust_N.reset();
  }
  dustwake::Simulation sim(c);
  if (warm)
    while (sim.time() < c.wake.turns * sim.revolution_period()) sim.step();
  place_airborne(c, clusters);
  dustwake::DustCloud dust(c);
  std::optional<dustwake::sim::VelocityGrid> grid;
  const long interval = c.dust->step_interval;
  const long refresh_steps = c.dust->velocity_grid ? c.dust->velocity_grid->refresh_steps : 0;
  if (refresh_steps > 0) grid.emplace(dustwake::sim::velocity_grid_layout(c));
  const dustwake::AirVelocity direct = [&sim](const double* p, std::size_t n, double* v) {
    sim.velocity(p, n, v);
  };
  const long airborne_start = airborne(dust);
  double wake_s = 0.0, refresh_s = 0.0, velocity_s = 0.0, dust_s = 0.0, wall = 0.0;
  double simulated = 0.0, outside = 0.0, rhs = 0.0;
  long sampled_at = -1;
  for (auto _ : state) {
    const double w0 = wall_seconds();
    for (long k = 0; k < timed_steps; ++k) {
      const double t0 = cpu_seconds();
      const bool dust_steps = sim.steps() % interval == 0;
      if (dust_steps && grid && (sampled_at < 0 || sim.steps() - sampled_at >= refresh_steps)) {
        grid->sample(direct);
        sampled_at = sim.steps();
      }
      const double t1 = cpu_seconds();
      double in_velocity = 0.0;
      const long rhs0 = sim.rhs_evaluations();
      if (dust_steps)
        dust.step(double(interval) * sim.dt(), [&](const double* p, std::size_t n, double* v) {
          const double a = cpu_seconds();
          if (grid) {
            grid->velocity(p, n, v, direct);
            outside += double(grid->last_outside());
          } else {
            direct(p, n, v);
          }
          in_velocity += cpu_seconds() - a;
        });
      const double t2 = cpu_seconds();
      sim.step();
      const double t3 = cpu_seconds();
      refresh_s += t1 - t0;
      velocity_s += in_velocity;
      dust_s += t2 - t1 - in_velocity;
      wake_s += t3 - t2;
      rhs += double(sim.rhs_evaluations() - rhs0);
      simulated += sim.dt();
    }
    wall += wall_seconds() - w0;
  }
  const double steps = double(state.iterations() * timed_steps);
  const double cpu = (wake_s + refresh_s + velocity_s + dust_s) / threads;
  const auto per_step_ms = [&](double s) { return 1e3 * s / threads / steps; };
  state.counters["preset_realtime"] = realtime ? 1 : 0;
  state.counters["threads"] = threads;
  state.counters["dt_ms"] = 1e3 * sim.dt();
  state.counters["rtf_wall"] = simulated / wall;
  state.counters["rtf_cpu"] = simulated / cpu;
  state.counters["step_ms"] = 1e3 * wall / steps;
  state.counters["wake_ms"] = per_step_ms(wake_s);
  state.counters["refresh_ms"] = per_step_ms(refresh_s);
  state.counters["dust_velocity_ms"] = per_step_ms(velocity_s);
  state.counters["dust_physics_ms"] = per_step_ms(dust_s);
  state.counters["trim_wall_s"] = trim_wall;
  state.counters["trim_cpu_s"] = trim_cpu;
  state.counters["markers"] = double(sim.markers());
  state.counters["rhs_per_step"] = rhs / steps;
  state.counters["outside_per_step"] = outside / steps;
  state.counters["grid_nodes"] = grid ? double(grid->node_count()) : 0.0;
  state.counters["airborne_start"] = double(airborne_start);
  state.counters["airborne_end"] = double(airborne(dust));
}
// The measured case: 1e5 airborne clusters, trimmed and warmed; the realtime preset over
// 1 s simulated (57 steps of 45 deg), the full one (about 1 s a step) over a few steps.
BENCHMARK(RealTime)
    ->Args({1, 1, 100000, 57, 1})->Args({1, 2, 100000, 57, 1})
    ->Args({0, 1, 100000, 4, 1})->Args({0, 2, 100000, 4, 1})
    ->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
// The CTest smoke path: both presets, 1000 clusters, no trim, two steps.
BENCHMARK(RealTime)->Args({1, 1, 1000, 2, 0})->Args({0, 1, 1000, 2, 0})
    ->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
