// The direct Biot-Savart kernel: the vectorised sum (field::direct_sum_vectorised) against
// the scalar reference (field::direct_sum_scalar), in segment-point interactions per second
// and as a fraction of the machine's FP64 ceiling, which FmaCeiling measures in the same run
// with a plain loop of independent fused multiply-adds.
//
// Counters (all measured in this process, so their ratios are of one run on one machine):
// Rates are per CPU second of the process times the thread count (cpu_clock.hpp); the
// wall-clock rate is reported beside them.
//   FmaCeiling/<threads>:   gflops (FP64, the widest vectors the processor has)
//   Kernel/<impl>/<wake>/<threads>:   interactions_per_s; gflops = interactions_per_s x
//     field::kKernelFlops (64 per interaction, counted by hand: direct_kernel.hpp);
//     of_ceiling = gflops / FmaCeiling's at the same thread count; vs_scalar = the scalar
//     reference's time over this one's (same wake, same threads).
//   wake 0: the Bo105 default case's wake as a Simulation seeds it (the prescribed hover
//     geometry, images: about 1.1e3 segments) at its markers; wake 1: the synthetic wake of tests/helical_wake.hpp, 2e4 segments, at 1e4
//     random points.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <utility>
#include <vector>

#include "bo105_wake.hpp"
#include "cpu_clock.hpp"
#include "field/direct_kernel.hpp"
#include "helical_wake.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

using dustwake::bench::cpu_seconds;

// ---- The FP64 ceiling: independent FMA chains, enough to cover the FMA latency (4 cycles)
// on two ports: 16 x 8 lanes with AVX-512 (16 of its 32 registers), 12 x 4 with AVX2 (12 of
// 16), 8 x 2 with SSE2 (no FMA there: a multiply and an add, still 2 flops). Each update
// acc = acc x + y is 2 flops per lane; x < 1 keeps acc bounded and normal.
typedef double v8d __attribute__((vector_size(64)));
typedef double v4d __attribute__((vector_size(32)));
typedef double v2d __attribute__((vector_size(16)));

template <class V, int Chains>
inline __attribute__((always_inline)) double fma_chains(long iterations, double seed) {
  V acc[Chains];
  for (int k = 0; k < Chains; ++k) acc[k] = V{} + seed * (k + 1);
  const V x = V{} + 0.999999, y = V{} + 1e-6 * seed;
  for (long i = 0; i < iterations; ++i) {
#pragma GCC unroll 16
    for (int k = 0; k < Chains; ++k) acc[k] = acc[k] * x + y;  // contracted: one FMA
  }
  V s = V{};
  for (int k = 0; k < Chains; ++k) s += acc[k];
  double r = 0.0;
  for (unsigned j = 0; j < sizeof(V) / sizeof(double); ++j) r += s[j];
  return r;
}

double fma128(long n, double s) { return fma_chains<v2d, 8>(n, s); }
#if defined(__x86_64__)
__attribute__((target("avx512f,fma"))) double fma512(long n, double s) {
  return fma_chains<v8d, 16>(n, s);
}
__attribute__((target("avx2,fma"))) double fma256(long n, double s) {
  return fma_chains<v4d, 12>(n, s);
}
#endif

// Flops of one call with `iterations` on the widest path this processor runs, and the call
// (elsewhere than x86-64: 2-lane vectors, which the compiler maps to what the target has).
std::pair<double, double (*)(long, double)> widest_fma(long iterations) {
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx512f")) return {double(iterations) * 16 * 8 * 2, fma512};
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
    return {double(iterations) * 12 * 4 * 2, fma256};
#endif
  return {double(iterations) * 8 * 2 * 2, fma128};
}

// GFLOP/s on `threads` threads (each its own chains, about 0.1 s), per CPU second times the
// thread count, best of 5.
double measure_ceiling(int threads) {
  constexpr long kIterations = 10'000'000;
  const auto [flops, f] = widest_fma(kIterations);
  double best = 0.0;
  for (int rep = 0; rep < 5; ++rep) {
    double sink = 0.0;
    const double start = cpu_seconds();
#pragma omp parallel num_threads(threads) reduction(+ : sink)
    sink += f(kIterations, 1.0 + omp_get_thread_num());
    const double t = cpu_seconds() - start;
    benchmark::DoNotOptimize(sink);
    best = std::max(best, threads * flops / (t / threads) * 1e-9);
  }
  return best;
}

double ceiling_gflops(int threads) {
  static std::map<int, double> cache;
  auto it = cache.find(threads);
  if (it == cache.end()) it = cache.emplace(threads, measure_ceiling(threads)).first;
  return it->second;
}

void FmaCeiling(benchmark::State& state) {
  const int threads = int(state.range(0));
  double g = 0.0;
  for (auto _ : state) g = measure_ceiling(threads);
  state.counters["gflops"] = g;
  state.counters["threads"] = threads;
}
BENCHMARK(FmaCeiling)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// ---- The kernel.
struct KernelCase {
  dustwake::field::VortexSegments segments;
  std::vector<double> points;
};

const KernelCase& kernel_case(int wake) {
  static std::map<int, KernelCase> cache;
  auto it = cache.find(wake);
  if (it != cache.end()) return it->second;
  KernelCase k;
  if (wake == 0) {
    const dustwake::Simulation sim(dustwake::testing::bo105_case());
    auto w = dustwake::testing::bo105_wake(sim);
    k.segments = std::move(w.segments);
    k.points = std::move(w.markers);
  } else {
    k.segments = dustwake::testing::helical_wake(20000, 1).segments;
    k.points = dustwake::testing::random_targets(10000, 2);
  }
  return cache.emplace(wake, std::move(k)).first->second;
}

// CPU seconds per evaluation of the scalar reference, best of up to 3 runs within ~1 s.
double scalar_seconds(int wake, int threads) {
  static std::map<std::pair<int, int>, double> cache;
  const auto key = std::make_pair(wake, threads);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const KernelCase& k = kernel_case(wake);
  std::vector<double> v(k.points.size());
  omp_set_num_threads(threads);
  double best = 1e300, total = 0.0;
  for (int rep = 0; rep < 3 && total < 1.0; ++rep) {
    const double start = cpu_seconds();
    dustwake::field::direct_sum_scalar(k.segments, k.points.data(), k.points.size() / 3,
                                       v.data());
    const double t = cpu_seconds() - start;
    best = std::min(best, t);
    total += t;
  }
  return cache.emplace(key, best).first->second;
}

// Arguments: implementation (0 scalar reference, 1 vectorised), wake (0 Bo105, 1 synthetic
// 2e4), threads.
void Kernel(benchmark::State& state) {
  const bool vectorised = state.range(0) == 1;
  const int wake = int(state.range(1)), threads = int(state.range(2));
  const KernelCase& k = kernel_case(wake);
  const double ceiling = ceiling_gflops(threads);
  const double scalar_s = scalar_seconds(wake, threads);
  const dustwake::field::PackedSegments packed(k.segments);
  const std::size_t n = k.points.size() / 3;
  std::vector<double> v(k.points.size());
  omp_set_num_threads(threads);
  double elapsed = 0.0, wall = 0.0;
  for (auto _ : state) {
    const auto start = Clock::now();
    const double cpu_start = cpu_seconds();
    if (vectorised)
      dustwake::field::direct_sum_vectorised(packed, k.points.data(), n, v.data());
    else
      dustwake::field::direct_sum_scalar(k.segments, k.points.data(), n, v.data());
    benchmark::DoNotOptimize(v.data());
    elapsed += cpu_seconds() - cpu_start;
    wall += seconds_since(start);
  }
  const double per_eval = elapsed / double(state.iterations());  // CPU s
  const double pairs = double(n) * double(k.segments.size());
  const double rate = pairs / (per_eval / threads);
  state.counters["segments"] = double(k.segments.size());
  state.counters["points"] = double(n);
  state.counters["interactions_per_s"] = rate;
  state.counters["gflops"] = rate * dustwake::field::kKernelFlops * 1e-9;
  state.counters["of_ceiling"] = rate * dustwake::field::kKernelFlops * 1e-9 / ceiling;
  state.counters["vs_scalar"] = scalar_s / per_eval;
  state.counters["wall_interactions_per_s"] = pairs * double(state.iterations()) / wall;
}
BENCHMARK(Kernel)
    ->ArgsProduct({{0, 1}, {0, 1}, {1, 2}})
    ->ArgNames({"vec", "wake", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
