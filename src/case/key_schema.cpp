// Valid key names per case table (from the key table, case_keys.cpp), and the walk that finds
// an unknown key with a suggestion.
#include "case/key_schema.hpp"

#include <algorithm>

#include "case/case_keys.hpp"
#include "case/nearest_name.hpp"

namespace dustwake {
namespace {

std::optional<UnknownKey> check_table(const toml::table& tbl, CaseTable kind,
                                      const std::string& prefix) {
  const std::vector<std::string>& keys = case_table_keys(kind);
  for (const auto& [k, node] : tbl) {
    const std::string name(k.str());
    if (std::find(keys.begin(), keys.end(), name) == keys.end())
      return UnknownKey{prefix + name, prefix + nearest_name(name, keys), &node};
  }
  for (const CaseKey& child : case_keys()) {
    if (child.table != kind) continue;
    const bool array = child.type == KeyType::table_array;
    if (!array && child.type != KeyType::table) continue;
    const toml::node* node = tbl.get(child.key);
    if (!node) continue;
    const std::string child_prefix = prefix + child.key + ".";
    if (const toml::table* sub = node->as_table(); sub && !array) {
      if (auto unknown = check_table(*sub, child.child, child_prefix)) return unknown;
    } else if (const toml::array* arr = node->as_array(); arr && array) {
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const toml::table* element = arr->get(i)->as_table();
        if (!element) continue;
        const std::string element_prefix = child_prefix + std::to_string(i) + ".";
        if (auto unknown = check_table(*element, child.child, element_prefix)) return unknown;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

const std::vector<std::string>& case_table_keys(CaseTable table) {
  // Built once from the key table, per kind (CaseTable's enumerators are 0 .. dust_flux_gate).
  static const std::vector<std::vector<std::string>> by_table = [] {
    std::vector<std::vector<std::string>> v(std::size_t(CaseTable::dust_flux_gate) + 1);
    for (const CaseKey& k : case_keys()) v[std::size_t(k.table)].push_back(k.key);
    return v;
  }();
  return by_table[std::size_t(table)];
}

std::optional<UnknownKey> find_unknown_key(const toml::table& root) {
  return check_table(root, CaseTable::root, "");
}

}  // namespace dustwake
