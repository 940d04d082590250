// Levenshtein distance and nearest-name lookup for "did you mean" suggestions.
#include "case/nearest_name.hpp"

#include <algorithm>

namespace dustwake {

std::size_t levenshtein(const std::string& a, const std::string& b) {
  // Two-row dynamic programme: row[j] is the distance between a[0, i) and b[0, j).
  std::vector<std::size_t> prev(b.size() + 1), row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({prev[j] + 1, row[j - 1] + 1, substitute});
    }
    std::swap(prev, row);
  }
  return prev[b.size()];
}

std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = 0;
  bool found = false;
  for (const std::string& candidate : candidates) {
    const std::size_t d = levenshtein(word, candidate);
    if (!found || d < best_distance) {
      best = candidate;
      best_distance = d;
      found = true;
    }
  }
  return best;
}

}  // namespace dustwake
