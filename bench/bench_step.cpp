// Whole steps of the Bo105 default case (examples/bo105_hige.toml): one dust step in the
// carrier's velocity at t, then the wake's step, as run_case does (src/sim/case_runner.cpp).
// The collective is held at 8.1 deg (near the trimmed value; no trim runs) and the wake starts
// from the Simulation's prescribed hover seed (about 550 markers, 2.9 turns), so the first
// steps are those of a young wake, not of the 10-turn periodic state.
//
// Step/<clusters>/<threads>: dust.bed.particles = clusters (one size class, plus the 4
//   tracers). Counters: step_ms (CPU s of the process / threads, per step), dust_ms, wake_ms,
//   clusters (live, after the steps), markers, clusters_per_s (clusters advanced per second
//   of step), marker_updates_per_s (markers moved per second of step).
// StepVsTurns/<turns>: the wake alone (no dust) once it holds about `turns` turns (markers /
//   (8 filaments x 24 rows a turn)), wake.turns = 8: the cost of a step against the wake.
//   The wake is grown untimed from the seed, one Simulation shared by the arguments in order.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <memory>
#include <string>

#include "bo105_wake.hpp"
#include "cpu_clock.hpp"
#include "dustwake/dust_cloud.hpp"

namespace {

using dustwake::bench::cpu_seconds;

void Step(benchmark::State& state) {
  const long clusters = long(state.range(0));
  const int threads = int(state.range(1));
  const dustwake::Case c = dustwake::testing::bo105_case(
      {"dust.bed.particles=" + std::to_string(clusters), "run.threads=" + std::to_string(threads)});
  dustwake::Simulation sim(c);
  dustwake::DustCloud dust(c);
  const dustwake::AirVelocity air = [&sim](const double* p, std::size_t n, double* v) {
    sim.velocity(p, n, v);
  };
  omp_set_num_threads(threads);
  double dust_s = 0.0, wake_s = 0.0, advanced = 0.0, moved = 0.0;
  for (auto _ : state) {
    advanced += double(dust.clusters().size());
    moved += double(sim.markers());
    const double t0 = cpu_seconds();
    dust.step(sim.dt(), air);
    const double t1 = cpu_seconds();
    sim.step();
    const double t2 = cpu_seconds();
    dust_s += (t1 - t0) / threads;
    wake_s += (t2 - t1) / threads;
  }
  const double steps = double(state.iterations());
  state.counters["threads"] = threads;
  state.counters["clusters"] = double(dust.clusters().size());
  state.counters["markers"] = double(sim.markers());
  state.counters["step_ms"] = 1e3 * (dust_s + wake_s) / steps;
  state.counters["dust_ms"] = 1e3 * dust_s / steps;
  state.counters["wake_ms"] = 1e3 * wake_s / steps;
  state.counters["clusters_per_s"] = advanced / (dust_s + wake_s);
  state.counters["marker_updates_per_s"] = moved / (dust_s + wake_s);
}
BENCHMARK(Step)->Args({2000, 1})->Args({2000, 2})->Iterations(8)
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(Step)->Args({1000, 1})->Args({10000, 1})->Iterations(4)
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(Step)->Args({100000, 1})->Iterations(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(Step)->Args({1000000, 1})->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

constexpr double kMarkersPerTurn = 8 * 24;  // 4 blades x (tip, root), 360 / 15 deg rows

void StepVsTurns(benchmark::State& state) {
  static std::unique_ptr<dustwake::Simulation> sim;
  if (!sim)
    sim = std::make_unique<dustwake::Simulation>(
        dustwake::testing::bo105_case({"wake.turns=8", "run.threads=1"}));
  omp_set_num_threads(1);
  const double turns = double(state.range(0));
  for (int k = 0; k < 2000 && double(sim->markers()) < turns * kMarkersPerTurn; ++k) sim->step();
  double elapsed = 0.0, moved = 0.0;
  for (auto _ : state) {
    moved += double(sim->markers());
    const double t0 = cpu_seconds();
    sim->step();
    elapsed += cpu_seconds() - t0;
  }
  state.counters["wake_turns"] = double(sim->markers()) / kMarkersPerTurn;
  state.counters["markers"] = double(sim->markers());
  state.counters["step_ms"] = 1e3 * elapsed / double(state.iterations());
  state.counters["marker_updates_per_s"] = moved / elapsed;
}
BENCHMARK(StepVsTurns)->Arg(3)->Arg(4)->Arg(6)->Arg(8)->Iterations(3)
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
