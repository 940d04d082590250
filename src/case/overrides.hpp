// Command-line "key=value" overrides, applied to the parsed TOML document before validation.
#pragma once

#include <string>
#include <vector>

#include <toml++/toml.h>

namespace dustwake {

/// Applies each "key=value" in order. The key is a dotted path whose integer components index
/// arrays (rotor.0.hub_m); missing tables are created, missing array elements are an error.
/// The value is TOML (`[0,0,9.8]`, `1.5`, `"cw"`); text that is not TOML is taken as a bare
/// string (`wake.trailed=full_sheet`). Inserted values carry the source name
/// "override 'key=value'", so later validation errors can say where a value came from.
/// Throws CaseError for a malformed override or an index past the end of an array.
void apply_overrides(toml::table& root, const std::vector<std::string>& overrides);

/// `s` as a TOML basic string, "...", with quotes, backslashes and control characters escaped.
std::string toml_basic_string(const std::string& s);

}  // namespace dustwake
