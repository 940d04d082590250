// The fixed ranges of the numeric case keys, declared once (key_ranges.cpp): the case parser
// checks each value against its key's entry, and the C API's setters check theirs against the
// same entry and quote the key's name and range in their messages.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "case/key_range.hpp"
#include "case/key_schema.hpp"

namespace dustwake {

struct KeyRange {
  CaseTable table;
  const char* key;
  key_range::Range range;  ///< of the value, or of each component of a vector or list
  key_range::Range z = key_range::any_finite();  ///< the third component's own range (3-vectors)
};

/// Every entry, in the order of the parser's sections.
const std::vector<KeyRange>& key_ranges();

/// The entry of `key` in `table`, or nullptr (a key that is not a number, or whose range
/// depends on another key's value: the parser states that range where it reads the key).
const KeyRange* find_key_range(CaseTable table, std::string_view key);

/// The entry of a key by its dotted name as the docs write it ("rotor.N.collective_deg");
/// throws std::logic_error when there is none (a programming error, not a user's).
const KeyRange& case_key_range(std::string_view dotted);

/// docs/case_key_ranges.md: every entry as a Markdown table.
std::string key_ranges_markdown();

/// A table's dotted path: "rotor.N", "dust.bombardment"; "" for the root.
const char* case_table_path(CaseTable table);

}  // namespace dustwake
