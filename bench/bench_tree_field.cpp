// Tree field against the direct sum on the synthetic ground-effect wake of the tests
// (tests/helical_wake.hpp): 2e4 segments, images included, at 1e3 to 1e6 random points and
// at the ~1e4 filament points (the markers, where the wake is evaluated in a step). The
// direct sum is the vectorised one (field::make_vectorised_direct_field). Each tree
// benchmark reports, beside its time (build included), counters measured in the same run:
// `speedup` (the direct sum's time over the tree's) and `rms_error`
// (||u_tree - u_direct|| / ||u_direct|| over all points). Times are CPU seconds of the
// process (bench/cpu_clock.hpp: the machine may be shared).
//
// At 1e6 points the direct sum (2e10 interactions, about a minute) is evaluated at the first
// 1e4 of them only: its time there is scaled by 100 (the direct sum's cost is exactly
// proportional to the points) and the error is taken at those 1e4 points.
//
//   cmake -B build -DDUSTWAKE_BUILD_BENCH=ON && cmake --build build --target dustwake_bench
//   build/bench/dustwake_bench --benchmark_filter='Tree/'
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <vector>

#include "cpu_clock.hpp"
#include "dustwake/velocity_field.hpp"
#include "field/direct_kernel.hpp"
#include "helical_wake.hpp"

namespace {

using dustwake::bench::cpu_seconds;

const dustwake::testing::HelicalWake& wake(std::size_t segments) {
  static std::map<std::size_t, dustwake::testing::HelicalWake> cache;
  auto it = cache.find(segments);
  if (it == cache.end())
    it = cache.emplace(segments, dustwake::testing::helical_wake(segments, 1)).first;
  return it->second;
}

constexpr std::size_t kSegments = 20000;
constexpr std::size_t kMarkers = 0;  // "points" argument meaning: the filament points
constexpr std::size_t kSampled = 10000;  // direct-sum points above 1e5 points

/// Points and the direct sum at the first `checked` of them, computed once per point count
/// and timed (the best of up to three runs, while they take under a second in all).
struct Reference {
  std::vector<double> points, velocity;
  std::size_t checked = 0;  ///< points where `velocity` holds the direct sum
  double direct_s = 0.0;    ///< CPU s of the direct sum at all points (scaled if sampled)
};

const Reference& reference(std::size_t n) {
  static std::map<std::size_t, Reference> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Reference r;
  const auto& w = wake(kSegments);
  r.points = n == kMarkers ? w.nodes : dustwake::testing::random_targets(n, 2);
  const std::size_t all = r.points.size() / 3;
  r.checked = all > 100000 ? kSampled : all;
  r.velocity.resize(3 * r.checked);
  const auto field = dustwake::field::make_vectorised_direct_field(w.segments);
  double total = 0.0;
  r.direct_s = 1e300;
  for (int k = 0; k < 3 && total < 1.0; ++k) {
    const double start = cpu_seconds();
    field->induced_velocity(r.points.data(), r.checked, r.velocity.data());
    const double t = cpu_seconds() - start;
    r.direct_s = std::min(r.direct_s, t * double(all) / double(r.checked));
    total += t;
  }
  return cache.emplace(n, std::move(r)).first->second;
}

// Arguments: the point count (0: the filament points), theta x 100.
void Tree(benchmark::State& state) {
  const Reference& ref = reference(std::size_t(state.range(0)));
  const double theta = double(state.range(1)) / 100.0;
  const auto& segments = wake(kSegments).segments;
  std::vector<double> v(ref.points.size());
  double elapsed = 0.0;
  for (auto _ : state) {
    const double start = cpu_seconds();
    dustwake::make_tree_field(segments, theta)->induced_velocity(ref.points.data(),
                                                                  ref.points.size() / 3, v.data());
    benchmark::DoNotOptimize(v.data());
    elapsed += cpu_seconds() - start;
  }
  v.resize(ref.velocity.size());
  state.counters["points"] = double(ref.points.size() / 3);
  state.counters["direct_ms"] = 1e3 * ref.direct_s;
  state.counters["tree_ms"] = 1e3 * elapsed / double(state.iterations());
  state.counters["speedup"] = ref.direct_s / (elapsed / double(state.iterations()));
  state.counters["rms_error"] = dustwake::testing::rms_relative_error(v, ref.velocity);
}
BENCHMARK(Tree)
    ->ArgsProduct({{1000, 10000, 100000, kMarkers}, {20, 30, 40, 50}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// 1e6 points at the default theta only (a few seconds a run).
BENCHMARK(Tree)->Args({1000000, 30})->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The direct sum as make_direct_sum_field gives it.
void Direct(benchmark::State& state) {
  const Reference& ref = reference(std::size_t(state.range(0)));
  const auto field = dustwake::make_direct_sum_field(wake(kSegments).segments);
  std::vector<double> v(ref.points.size());
  for (auto _ : state) {
    field->induced_velocity(ref.points.data(), ref.points.size() / 3, v.data());
    benchmark::DoNotOptimize(v.data());
  }
  state.counters["points"] = double(ref.points.size() / 3);
}
BENCHMARK(Direct)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(kMarkers)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The tree build alone (making the field builds its tree): the Bo105 default wake has
// about 6e3 segments with images.
void TreeBuild(benchmark::State& state) {
  const auto& segments = wake(std::size_t(state.range(0))).segments;
  for (auto _ : state) benchmark::DoNotOptimize(dustwake::make_tree_field(segments, 0.3));
  state.counters["segments"] = double(segments.size());
}
BENCHMARK(TreeBuild)->Arg(6000)->Arg(20000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
