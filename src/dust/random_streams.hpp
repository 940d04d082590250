// The independent random streams of a run, all derived from run.seed, so that adding draws
// to one stream (a new turbulence model, more bombardment) never shifts another. The dust's
// streams are keyed (dust/keyed_random.hpp): each draw is Philox4x64-10 at key (run seed,
// stream) and a counter of cluster id, step and event, so the dust depends on run.seed only,
// not on the order in which clusters are visited. Only the bed's layout, drawn once at
// construction, takes a serial engine seeded by stream_seed().
#pragma once

#include <cstdint>

namespace dustwake::dust {

enum class RandomStream : std::uint64_t {
  bed = 1,          // the bed's layout (bed_layout.cpp): serial, once, before any step
  turbulence = 2,   // the paper's Eq. 17: keyed by (cluster id, step)
  bombardment = 3,  // an impact's draws: keyed by (impacting cluster id, step, impact count)
  merging = 4,      // a merge sweep's grid shifts by (step, sweep), a group's direction by
                    // (its smallest cluster id, step, sweep)
  langevin = 5,     // keyed by (cluster id, step)
  lift_off = 6,     // dust.lift_off = "rate": keyed by (cluster id, step)
};

/// SplitMix64 finaliser (Steele, Lea & Flood 2014) of the run seed and the stream: well-mixed,
/// distinct seeds for neighbouring run seeds and streams.
inline std::uint64_t stream_seed(std::uint64_t run_seed, RandomStream stream) {
  std::uint64_t z = run_seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(stream);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace dustwake::dust
