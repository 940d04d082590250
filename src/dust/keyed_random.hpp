// Keyed random draws: every draw is a function of (run seed, stream, cluster id, step index,
// event, draw index), made by the counter-based Philox4x64-10 generator (Salmon et al. 2011,
// Random123), so a result depends on the seed only: not on the order in which code visits
// clusters, nor on the thread count. Debian's librandom123-dev is header-only.
#pragma once

#include <cstdint>
#include <limits>

#include <Random123/boxmuller.hpp>
#include <Random123/philox.h>
#include <Random123/uniform.hpp>

#include "dust/random_streams.hpp"

namespace dustwake::dust {

/// The 64-bit words of one (cluster id, step, event) of one stream, in a fixed sequence:
/// Philox4x64-10 at key (run seed, stream) and counter (cluster id, step, block, event), four
/// words a block. A UniformRandomBitGenerator, so Boost.Random's distributions run on it.
class KeyedBits {
 public:
  using result_type = std::uint64_t;
  KeyedBits() = default;
  KeyedBits(std::uint64_t run_seed, RandomStream stream, std::uint64_t cluster_id,
            std::uint64_t step, std::uint64_t event = 0)
      : key_{{run_seed, static_cast<std::uint64_t>(stream)}},
        ctr_{{cluster_id, step, 0, event}} {}

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()() {
    if (next_ == 4) refill();
    return word_[next_++];
  }
  /// The next block's four words at once (and the rest of the current block skipped).
  r123::Philox4x64::ctr_type block() {
    next_ = 4;
    const r123::Philox4x64::ctr_type r = r123::Philox4x64()(ctr_, key_);
    ++ctr_[2];
    return r;
  }

 private:
  void refill() {
    word_ = block();
    next_ = 0;
  }

  r123::Philox4x64::key_type key_{{0, 0}};
  r123::Philox4x64::ctr_type ctr_{{0, 0, 0, 0}};
  r123::Philox4x64::ctr_type word_{{0, 0, 0, 0}};
  int next_ = 4;
};

/// Standard normal draws of one cluster in one step of one stream, in a fixed sequence.
class KeyedNormals {
 public:
  KeyedNormals(std::uint64_t run_seed, RandomStream stream, std::uint64_t cluster_id,
               std::uint64_t step)
      : bits_(run_seed, stream, cluster_id, step) {}

  /// The next standard normal: Box-Muller (r123::boxmuller) of the generator's 64-bit words,
  /// four normals a block.
  double operator()() {
    if (next_ == 4) refill();
    return normal_[next_++];
  }

 private:
  void refill() {
    const r123::Philox4x64::ctr_type r = bits_.block();
    const r123::double2 a = r123::boxmuller(r[0], r[1]), b = r123::boxmuller(r[2], r[3]);
    normal_[0] = a.x;
    normal_[1] = a.y;
    normal_[2] = b.x;
    normal_[3] = b.y;
    next_ = 0;
  }

  KeyedBits bits_;
  double normal_[4] = {0.0, 0.0, 0.0, 0.0};
  int next_ = 4;
};

/// One uniform draw in (0, 1] of one cluster in one step of one stream: r123::u01 of the first
/// 64-bit word of Philox4x64-10 at counter (cluster id, step, 0, 0).
inline double keyed_uniform(std::uint64_t run_seed, RandomStream stream,
                            std::uint64_t cluster_id, std::uint64_t step) {
  return r123::u01<double>(KeyedBits(run_seed, stream, cluster_id, step)());
}

}  // namespace dustwake::dust
