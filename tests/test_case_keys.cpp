// The case keys' one declaration (src/case/case_keys.cpp): the schema, the parser's ranges and
// types, the C API's setters and the docs come from it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "case/case_keys.hpp"
#include "case/key_schema.hpp"
#include "dustwake.h"
#include "dustwake/case.hpp"

using namespace dustwake;

namespace {

const std::string kRotorCase =
    "[run]\nthreads = 1\n"
    "[[rotor]]\nhub_m = [0.0, 0.0, 4.912]\ncollective_deg = 7.0\nstations = 10\n"
    "[wake]\nazimuth_step_deg = 30.0\nturns = 1.0\n[ground]\nimages = true\n";

const CaseTable kAllTables[] = {
    CaseTable::root,          CaseTable::run,           CaseTable::air,
    CaseTable::rotor,         CaseTable::airfoil,       CaseTable::wake,
    CaseTable::ground,        CaseTable::output,        CaseTable::ground_effect,
    CaseTable::dust,          CaseTable::dust_bed,      CaseTable::dust_size_bin,
    CaseTable::dust_cluster,  CaseTable::dust_bombardment, CaseTable::dust_merge,
    CaseTable::dust_velocity_grid, CaseTable::visibility, CaseTable::dust_coupling,
    CaseTable::dust_flux_gate};

std::string case_error(const std::vector<std::string>& overrides) {
  try {
    parse_case(kRotorCase, overrides);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

/// A value outside a range: past its upper end where it has one, else below its lower end.
double outside(const key_range::Range& r) {
  if (std::isfinite(r.hi)) return r.hi + std::max(1.0, std::abs(r.hi));
  return r.lo - std::max(1.0, std::abs(r.lo));
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("case keys: no key twice in a table, every table reachable from the top, every "
          "choice with options, every fixed range non-empty") {
  std::set<std::pair<int, std::string>> seen;
  std::set<int> reachable{int(CaseTable::root)};
  for (const CaseKey& k : case_keys()) {
    const std::string name = std::string(case_table_path(k.table)) + "." + k.key;
    INFO(name);
    CHECK(seen.insert({int(k.table), k.key}).second);
    if (k.type == KeyType::table || k.type == KeyType::table_array) {
      CHECK(reachable.count(int(k.table)) == 1);  // a parent is listed before its children
      reachable.insert(int(k.child));
      CHECK_FALSE(case_table_keys(k.child).empty());
    }
    if (k.type == KeyType::choice) CHECK(k.choices.size() >= 2);
    CHECK(k.range.lo <= k.range.hi);
    CHECK(k.z.lo <= k.z.hi);
  }
  CHECK(reachable.size() == std::size(kAllTables));
  CHECK(seen.size() > 140);
}

// Every table present and empty (with the keys some require), so that the parser reads every key
// of every table without a value and takes its default.
const std::string kEveryTableEmpty =
    "[run]\n[air]\n[[rotor]]\ncollective_deg = 8.0\n[rotor.airfoil]\n[wake]\n[ground]\n"
    "[output]\n[ground_effect]\n[visibility]\n"
    "[dust]\n[[dust.size_bin]]\n[dust.bed]\n[[dust.cluster]]\n[dust.bombardment]\n[dust.merge]\n"
    "[dust.coupling]\n[dust.velocity_grid]\n[[dust.flux_gates]]\nx_m = 0.0\n";

TEST_CASE("case keys: every default the parser takes is the one the table declares, and every "
          "key has a meaning") {
  // The parser throws std::logic_error where a default it takes differs from case_keys.cpp's
  // (or where it takes none and the table declares one).
  CHECK_NOTHROW(parse_case(kEveryTableEmpty));
  CHECK_NOTHROW(parse_case(""));
  const Case c = parse_case(kEveryTableEmpty);
  CHECK(c.run.duration_s == doctest::Approx(std::stod(case_key("run.duration_s").fallback.text)));
  for (const CaseKey& k : case_keys()) {
    INFO(case_table_path(k.table), ".", k.key);
    CHECK_FALSE(k.meaning.empty());
    CHECK_FALSE(k.fallback.text.empty());
    if (k.depends) CHECK_FALSE(k.range_rule.empty());
  }
}

TEST_CASE("case keys: a number's unit agrees with the unit its name states") {
  const std::pair<const char*, const char*> suffixes[] = {
      {"_mps2", "m/s^2"}, {"_mps", "m/s"}, {"_deg", "deg"}, {"_kg_m3", "kg/m^3"},
      {"_pa_s", "Pa s"}, {"_s_per_m", "s/m"}, {"_pa", "Pa"}, {"_um", "um"}, {"_N", "N"}, {"_over_R", "R"},
      {"_m", "m"}, {"_s", "s"}};
  int named = 0;
  for (const CaseKey& k : case_keys()) {
    const std::string key = k.key;
    for (const auto& [suffix, unit] : suffixes) {
      const std::string s = suffix;
      if (key.size() <= s.size() || key.compare(key.size() - s.size(), s.size(), s) != 0) continue;
      INFO(key);
      CHECK(std::string(k.unit) == unit);
      ++named;
      break;
    }
  }
  CHECK(named > 50);
}

TEST_CASE("case keys: the parser refuses a value outside each run, air, rotor and wake number's "
          "range, quoting the table's range") {
  int checked = 0;
  for (const CaseKey& r : case_keys()) {
    const char* prefix = r.table == CaseTable::run     ? "run."
                         : r.table == CaseTable::air   ? "air."
                         : r.table == CaseTable::rotor ? "rotor.0."
                         : r.table == CaseTable::wake  ? "wake."
                                                       : nullptr;
    if (!prefix || (!std::isfinite(r.range.lo) && !std::isfinite(r.range.hi))) continue;
    const bool vector = r.type == KeyType::vec3;
    std::ostringstream value;
    value.precision(17);
    const double x = outside(r.range);
    if (vector) value << "[" << x << ", 0.0, 0.0]";
    else if (std::floor(x) == x && std::abs(x) < 1e15) value << static_cast<long long>(x);
    else value << x;
    const std::string key = std::string(prefix) + r.key;
    const std::string message = case_error({key + "=" + value.str()});
    INFO(key << " = " << value.str() << ": " << message);
    CHECK(message.find(key) != std::string::npos);
    CHECK(message.find(r.range.describe()) != std::string::npos);
    ++checked;
  }
  CHECK(checked >= 25);
}

TEST_CASE("case keys: a C API setter refuses what the case refuses, naming the key and its range") {
  dw_sim* sim = nullptr;
  REQUIRE(dw_sim_create_from_string(kRotorCase.c_str(), &sim) == DW_OK);
  const double v[3] = {1001.0, 0.0, 0.0};
  const double wind[3] = {0.0, 101.0, 0.0};
  const double here[3] = {0.0, 0.0, 4.912};
  struct Probe {
    const char* key;
    double value;
    dw_status (*call)(dw_sim*, const double*, const double*);
  };
  const Probe probes[] = {
      {"rotor.N.collective_deg", 41.0,
       [](dw_sim* s, const double*, const double*) { return dw_sim_set_collective(s, 0, 41.0); }},
      {"rotor.N.rpm", 0.0,
       [](dw_sim* s, const double*, const double*) { return dw_sim_set_rpm(s, 0, 0.0); }},
      {"rotor.N.cyclic_1c_deg", 21.0,
       [](dw_sim* s, const double*, const double*) { return dw_sim_set_cyclic(s, 0, 21.0, 0.0); }},
      {"rotor.N.hub_velocity_mps", 1001.0,
       [](dw_sim* s, const double* at, const double* u) { return dw_sim_set_hub_motion(s, 0, at, u); }},
      {"air.wind_mps", 101.0,
       [](dw_sim* s, const double*, const double* u) { return dw_sim_set_wind(s, u); }},
  };
  for (const Probe& p : probes) {
    const bool is_wind = std::string(p.key) == "air.wind_mps";
    CHECK(p.call(sim, here, is_wind ? wind : v) == DW_ERR_ARGUMENT);
    const std::string api = dw_last_error(sim);
    const std::string range = case_key(p.key).range.describe();
    INFO(p.key << ": C API says '" << api << "'");
    CHECK(api.find(p.key) != std::string::npos);
    CHECK(api.find(range) != std::string::npos);
    // The case file refuses the same value with the same range.
    std::string key = p.key;
    if (const auto n = key.find(".N."); n != std::string::npos) key.replace(n, 3, ".0.");
    const bool vector = key.find("_mps") != std::string::npos;
    const std::string value = vector ? "[" + std::to_string(p.value) + ", 0.0, 0.0]"
                                     : std::to_string(p.value);
    const std::string from_case = case_error({key + "=" + value});
    INFO("the case says '" << from_case << "'");
    CHECK(from_case.find(range) != std::string::npos);
  }
  dw_sim_destroy(sim);
}

TEST_CASE("case keys: docs/case_key_table.md is the table's own text") {
  const std::string path = std::string(DUSTWAKE_SOURCE_DIR) + "/docs/case_key_table.md";
  const std::string expected = case_key_table_markdown();
  if (std::getenv("DUSTWAKE_REGENERATE_DOCS")) std::ofstream(path) << expected;
  INFO("stale: regenerate with DUSTWAKE_REGENERATE_DOCS=1 build/tests/dustwake_tests "
       "-tc='case keys: docs*'");
  CHECK(read_file(path) == expected);
}

TEST_CASE("case keys: docs/case_keys.md names every table (its keys are in the generated page)") {
  const std::string doc = read_file(std::string(DUSTWAKE_SOURCE_DIR) + "/docs/case_keys.md");
  for (CaseTable t : kAllTables) {
    std::string path = case_table_path(t);
    if (path.empty()) continue;
    // rotor.N.airfoil -> rotor.airfoil, dust.cluster.N -> dust.cluster: as a case writes them
    for (std::size_t at; (at = path.find(".N")) != std::string::npos;) path.erase(at, 2);
    INFO(path);
    // a table as [path] or [[path]]; the flux gates, an array of inline tables, as `path`
    CHECK((doc.find("[" + path + "]") != std::string::npos ||
           doc.find("`" + path + "`") != std::string::npos));
  }
}
