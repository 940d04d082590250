// The set of valid keys in each table of a case file, and the check that rejects unknown ones.
//
// The schema is the single list of names the parser accepts; the parser's readers check
// against it too (see Section in case_parser.cpp), so a key cannot be read without being
// listed here, nor listed here without being read.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace dustwake {

/// The kinds of table a case contains. `root` is the document itself.
enum class CaseTable {
  root, run, air, rotor, airfoil, wake, ground, output, ground_effect,
  dust, dust_bed, dust_size_bin, dust_cluster, dust_bombardment, dust_merge, dust_velocity_grid,
  visibility, dust_coupling,
  dust_flux_gate  // last: case_table_keys() sizes its cache by it
};

/// The keys valid directly in a table of that kind (sub-table names included).
const std::vector<std::string>& case_table_keys(CaseTable table);

/// A key that is not in the schema, with its full dotted name and the nearest valid name.
struct UnknownKey {
  std::string key;         ///< e.g. "wake.azimuth_stp_deg" or "rotor.0.radus_m"
  std::string suggestion;  ///< e.g. "wake.azimuth_step_deg"
  const toml::node* node;  ///< the offending value, for its source position
};

/// Walks the whole document (every table, every [[rotor]] and its airfoil) and returns the
/// first unknown key, in key order, or nothing. Wrongly typed sub-tables are skipped here:
/// the value readers report those with a type error.
std::optional<UnknownKey> find_unknown_key(const toml::table& root);

}  // namespace dustwake
