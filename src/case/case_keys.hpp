// The case keys, declared once (case_keys.cpp): per key its table, name, type, default and
// meaning, for a number its unit and range, for a choice its allowed strings, for a sub-table
// its kind. The key schema (unknown keys, "did you mean") and the parser's checks come from it
// (the parser checks every default it takes against the declared one), the C API's setters
// check against and quote its ranges, and docs/case_key_table.md is generated from it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "case/key_range.hpp"
#include "case/key_schema.hpp"

namespace dustwake {

enum class KeyType {
  number,       ///< a real number
  integer,      ///< an integer
  boolean,      ///< true or false
  text,         ///< any string
  choice,       ///< one of `choices`
  vec2,         ///< [x, y]
  vec3,         ///< [x, y, z]
  list,         ///< an array of numbers
  vec2_list,    ///< an array of [x, y]
  table,        ///< a sub-table [name] of kind `child`
  table_array,  ///< an array of tables [[name]] of kind `child`
};

/// What an absent key means.
enum class DefaultKind {
  none,   ///< nothing: the key is optional (a feature off, a value required elsewhere)
  value,  ///< the TOML literal `text` ("3", "[0, 0, 0]", "\"ccw\"", "true")
  rule,   ///< a value that follows from other keys, as `text` says ("0.05 R of rotor 0")
};

struct KeyDefault {
  DefaultKind kind = DefaultKind::none;
  std::string text;  ///< value: the literal; rule: the rule; none: what absence means
};

struct CaseKey {
  CaseTable table = CaseTable::root;
  const char* key = "";
  KeyType type = KeyType::number;
  const char* unit = "";              ///< SI, as in the key's name ("m", "deg"); "" for none
  key_range::Range range;             ///< numbers: of the value, or of each component
  key_range::Range z;                 ///< 3-vectors: the third component's own range
  std::vector<std::string> choices;   ///< choice: the allowed strings
  CaseTable child = CaseTable::root;  ///< table, table_array: the sub-table's kind
  bool depends = false;  ///< a number whose range the parser sets from another key's value
  std::string range_rule;  ///< depends: that range in words, for the docs
  KeyDefault fallback;     ///< what an absent key means
  std::string meaning;     ///< one line: what the key sets

  CaseKey def(std::string literal) && { return with({DefaultKind::value, std::move(literal)}); }
  CaseKey rule(std::string text) && { return with({DefaultKind::rule, std::move(text)}); }
  CaseKey absent(std::string text) && { return with({DefaultKind::none, std::move(text)}); }
  CaseKey doc(std::string text) && {
    meaning = std::move(text);
    return std::move(*this);
  }

 private:
  CaseKey with(KeyDefault d) {
    fallback = std::move(d);
    return std::move(*this);
  }
};

/// Every key, table by table in the order the docs list them.
const std::vector<CaseKey>& case_keys();

/// The entry of `key` in `table`, or nullptr.
const CaseKey* find_case_key(CaseTable table, std::string_view key);

/// A key by its dotted name as the docs write it ("rotor.N.collective_deg"); throws
/// std::logic_error when there is none (a programming error, not a user's).
const CaseKey& case_key(std::string_view dotted);

/// A table's dotted path: "rotor.N", "dust.bombardment"; "" for the root.
const char* case_table_path(CaseTable table);

/// The name of a type as the docs write it: "number", "3-vector", "table" ...
const char* key_type_name(KeyType type);

/// docs/case_key_table.md: every key as a Markdown table.
std::string case_key_table_markdown();

}  // namespace dustwake
