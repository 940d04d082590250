// Clusters in id order. Where a floating-point sum over clusters feeds the dynamics or the
// mass ledger it runs in id order, so that its rounding does not depend on the order of the
// slots. The store keeps its slots in id order (ids are appended in order and compaction
// keeps the order), so that is the usual case and costs one pass to check.
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

#include "dustwake/cluster_store.hpp"

namespace dustwake::dust {

/// Calls f(slot) for every slot of `s`, in increasing id.
template <class F>
void for_each_by_id(const ClusterStore& s, F&& f) {
  const std::size_t n = s.size();
  if (std::is_sorted(s.id.begin(), s.id.end())) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.id[a] < s.id[b]; });
  for (std::size_t i : order) f(i);
}

}  // namespace dustwake::dust
