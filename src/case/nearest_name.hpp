// Spelling suggestions for unknown case keys: "did you mean ...?" by Levenshtein distance.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dustwake {

/// Edit distance (insertions, deletions, substitutions, each cost 1) between two strings.
std::size_t levenshtein(const std::string& a, const std::string& b);

/// The candidate closest to `word` by Levenshtein distance; the first such on ties.
/// Returns "" when there are no candidates.
std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace dustwake
