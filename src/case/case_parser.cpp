// parse_case() and load_case_file(): TOML text -> validated dustwake::Case.
//
// Order of work: parse (syntax errors with line:column), apply overrides, reject unknown keys
// (a misspelt key is the likeliest cause of any later error, so it is reported first), then
// read every section with its range checks, then the checks that span keys.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <toml++/toml.h>

#include "case/key_range.hpp"
#include "case/case_keys.hpp"
#include "case/key_schema.hpp"
#include "case/overrides.hpp"
#include "case/presets.hpp"
#include "dustwake/case.hpp"

namespace dustwake {
namespace {

using namespace key_range;

/// A value as the user wrote it, for messages: 1.5, "x", [ 0, 0, -1 ].
std::string show(const toml::node& n) {
  if (n.is_table()) return "{...}";
  // toml++ would print a string as 'x'; TOML basic strings are the common form.
  if (const toml::value<std::string>* s = n.as_string()) return toml_basic_string(s->get());
  if (const toml::array* arr = n.as_array()) {
    const bool has_tables =
        std::any_of(arr->begin(), arr->end(), [](const toml::node& e) { return e.is_table(); });
    if (has_tables) return "[...]";
  }
  std::ostringstream os;
  n.visit([&os](const auto& concrete) { os << concrete; });
  return os.str();
}

/// A default as the parser holds it, to compare with the key table's literal: the numbers of a
/// number, integer, boolean or vector, or the string of a text or choice.
struct Plain {
  std::vector<double> numbers;
  std::optional<std::string> text;
};

Plain plain(double x) { return {{x}, std::nullopt}; }
Plain plain(const std::string& s) { return {{}, s}; }
template <std::size_t N>
Plain plain(const std::array<double, N>& v) { return {{v.begin(), v.end()}, std::nullopt}; }
Plain plain(const std::vector<double>& v) { return {v, std::nullopt}; }

/// The key table's literal ("3", "[0.0, 0.0, 1.0]", "\"ccw\"", "true") as a Plain.
Plain plain_literal(const std::string& literal) {
  const toml::table t = toml::parse("v = " + literal);
  const toml::node& v = *t.get("v");
  if (const toml::value<std::string>* s = v.as_string()) return plain(s->get());
  if (const toml::value<bool>* b = v.as_boolean()) return plain(b->get() ? 1.0 : 0.0);
  Plain p;
  const auto add = [&p](const toml::node& e) { p.numbers.push_back(e.value<double>().value()); };
  if (const toml::array* arr = v.as_array())
    for (const toml::node& e : *arr) add(e);
  else
    add(v);
  return p;
}

bool same(const Plain& a, const Plain& b) {
  if (a.text != b.text || a.numbers.size() != b.numbers.size()) return false;
  for (std::size_t i = 0; i < a.numbers.size(); ++i)  // 1e-12: a unit conversion's rounding
    if (std::abs(a.numbers[i] - b.numbers[i]) > 1e-12 * std::abs(b.numbers[i])) return false;
  return true;
}

/// Throws CaseError prefixed with where the offending value came from: "file:line: " for the
/// case text, "override 'key=value': " for a value set by an override.
class Reporter {
 public:
  explicit Reporter(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const toml::node* at, const std::string& message) const {
    throw CaseError(where(at) + message);
  }

 private:
  std::string where(const toml::node* at) const {
    if (at) {
      const toml::source_region& src = at->source();
      if (src.path && *src.path != source_) return *src.path + ": ";
      if (src.begin.line > 0) return source_ + ":" + std::to_string(src.begin.line) + ": ";
    }
    return source_ + ": ";
  }

  std::string source_;
};

/// Reads the keys of one table (which may be absent: then every key takes its default).
/// Every key asked for must be in the key schema, and finish() checks every schema key was
/// asked for, so key_schema.cpp and the readers below cannot drift apart. A numeric key read
/// without a range takes its fixed range from the key table (case_keys.cpp), and each reader
/// checks that the table declares the key with the type it reads.
class Section {
 public:
  Section(const Reporter& reporter, const toml::table* table, std::string prefix,
          CaseTable kind)
      : reporter_(reporter),
        table_(table),
        prefix_(std::move(prefix)),
        kind_(kind),
        keys_(case_table_keys(kind)),
        read_(keys_.size(), false) {}

  const toml::table* table() const { return table_; }
  std::string full(const std::string& key) const { return prefix_ + key; }

  /// The raw node of a key, or nullptr when absent.
  const toml::node* raw(const std::string& key) {
    const auto it = std::find(keys_.begin(), keys_.end(), key);
    if (it == keys_.end())
      throw std::logic_error("case parser reads '" + full(key) + "', not in the key schema");
    read_[static_cast<std::size_t>(it - keys_.begin())] = true;
    return table_ ? table_->get(key) : nullptr;
  }

  double number(const std::string& key, double fallback) {
    return number(key, fallback, fixed(key).range);
  }
  std::optional<double> optional_number(const std::string& key) {
    return optional_number(key, fixed(key).range);
  }
  std::int64_t integer(const std::string& key, std::int64_t fallback) {
    return integer(key, fallback, fixed(key).range);
  }
  Vec3Array vec3(const std::string& key, const Vec3Array& fallback) {
    const CaseKey& r = fixed(key);
    return vec3(key, fallback, r.range, r.z);
  }
  std::vector<double> number_list(const std::string& key, const std::vector<double>& fallback,
                                  bool may_be_empty = false) {
    return number_list(key, fallback, fixed(key).range, may_be_empty);
  }
  std::array<double, 2> vec2(const std::string& key, const std::array<double, 2>& fallback) {
    return vec2(key, fallback, fixed(key).range);
  }
  std::vector<std::array<double, 2>> vec2_list(const std::string& key) {
    return vec2_list(key, fixed(key).range);
  }

  double number(const std::string& key, double fallback, const Range& range) {
    const toml::node* n = typed(key, KeyType::number);
    if (!n) {
      // Defaults are in range except where the range depends on another key (chord < radius).
      if (!range.contains(fallback))
        reporter_.fail(table_, full(key) + " = " + format_number(fallback) +
                                   " (the default): must be " + range.describe());
      return took_default(key, fallback);
    }
    return checked(key, *n, *n, to_number(key, *n), range, "must be ");
  }

  std::optional<double> optional_number(const std::string& key, const Range& range) {
    const toml::node* n = typed(key, KeyType::number);
    if (!n) {
      took_no_default(key);
      return std::nullopt;
    }
    return checked(key, *n, *n, to_number(key, *n), range, "must be ");
  }

  std::int64_t integer(const std::string& key, std::int64_t fallback, const Range& range) {
    const toml::node* n = typed(key, KeyType::integer);
    if (!n) return took_default(key, fallback);
    const toml::value<std::int64_t>* i = n->as_integer();
    if (!i) fail(key, *n, "expected an integer");
    if (!range.contains(static_cast<double>(i->get())))
      fail(key, *n, "must be " + range.describe());
    return i->get();
  }

  bool boolean(const std::string& key, bool fallback) {
    const toml::node* n = typed(key, KeyType::boolean);
    if (!n) return took_default(key, fallback);
    const toml::value<bool>* b = n->as_boolean();
    if (!b) fail(key, *n, "expected true or false");
    return b->get();
  }

  std::string text(const std::string& key, const std::string& fallback) {
    const toml::node* n = typed(key, KeyType::text);
    if (!n) return took_default(key, fallback);
    const toml::value<std::string>* s = n->as_string();
    if (!s) fail(key, *n, "expected a string");
    return s->get();
  }

  /// A string that must be one of `options` (name, value).
  template <typename E>
  E choice(const std::string& key, E fallback,
           const std::vector<std::pair<std::string, E>>& options) {
    const toml::node* n = typed(key, KeyType::choice);
    std::vector<std::string> names;
    for (const auto& option : options) names.push_back(option.first);
    if (names != declared(key).choices)
      throw std::logic_error("case parser's choices of '" + full(key) + "' differ from case_keys.cpp");
    if (!n) {
      for (const auto& [name, value] : options)
        if (value == fallback) took_default(key, name);
      return fallback;
    }
    std::string allowed;  // "\"ccw\" or \"cw\""
    for (std::size_t i = 0; i < options.size(); ++i) {
      if (i > 0) allowed += i + 1 == options.size() ? " or " : ", ";
      allowed += "\"" + options[i].first + "\"";
    }
    const toml::value<std::string>* s = n->as_string();
    if (!s) fail(key, *n, "expected a string, " + allowed);
    for (const auto& [name, value] : options)
      if (s->get() == name) return value;
    fail(key, *n, "must be " + allowed);
  }

  /// An array of exactly 3 numbers, each in `each`, the third (z) also in `z`.
  Vec3Array vec3(const std::string& key, const Vec3Array& fallback, const Range& each,
                 const Range& z) {
    const toml::node* n = typed(key, KeyType::vec3);
    if (!n) return took_default(key, fallback);
    const toml::array* arr = n->as_array();
    if (!arr || arr->size() != 3) fail(key, *n, "expected an array of 3 numbers");
    Vec3Array v{};
    for (std::size_t i = 0; i < 3; ++i) {
      const toml::node& e = *arr->get(i);
      if (!e.is_number()) fail(key, *n, "expected an array of 3 numbers");
      v[i] = checked(key, *n, e, to_number(key, e), each, "each component must be ");
    }
    if (!z.contains(v[2])) fail(key, *n, "z must be " + z.describe());
    return v;
  }

  /// An array of numbers, each in `each`; empty only where `may_be_empty`.
  std::vector<double> number_list(const std::string& key, const std::vector<double>& fallback,
                                  const Range& each, bool may_be_empty = false) {
    const toml::node* n = typed(key, KeyType::list);
    if (!n) return took_default(key, fallback);
    const toml::array* arr = n->as_array();
    if (!arr) fail(key, *n, "expected an array of numbers");
    if (arr->empty() && !may_be_empty) fail(key, *n, "must not be empty");
    std::vector<double> out;
    for (const toml::node& e : *arr) {
      if (!e.is_number()) fail(key, *n, "expected an array of numbers");
      out.push_back(checked(key, *n, e, to_number(key, e), each, "each element must be "));
    }
    return out;
  }

  /// An array of exactly 2 numbers (x, y), each in `each`.
  std::array<double, 2> vec2(const std::string& key, const std::array<double, 2>& fallback,
                             const Range& each) {
    const toml::node* n = typed(key, KeyType::vec2);
    return n ? pair_of(key, *n, *n, each) : took_default(key, fallback);
  }

  /// An array of [x, y] pairs (may be empty), each number in `each`.
  std::vector<std::array<double, 2>> vec2_list(const std::string& key, const Range& each) {
    const toml::node* n = typed(key, KeyType::vec2_list);
    if (!n) {
      took_no_default(key);
      return {};
    }
    const toml::array* arr = n->as_array();
    if (!arr) fail(key, *n, "expected an array of [x, y] pairs");
    std::vector<std::array<double, 2>> out;
    for (const toml::node& e : *arr) out.push_back(pair_of(key, *n, e, each));
    return out;
  }

  /// The tables of an array of tables ([[name]]), empty when absent.
  std::vector<const toml::table*> table_array(const std::string& key) {
    const toml::node* n = typed(key, KeyType::table_array);
    if (!n) return {};
    const toml::array* arr = n->as_array();
    const auto is_table = [](const toml::node& e) { return e.is_table(); };
    if (!arr || !std::all_of(arr->begin(), arr->end(), is_table))
      fail(key, *n, "expected an array of tables ([[" + full(key) + "]])");
    std::vector<const toml::table*> out;
    for (const toml::node& e : *arr) out.push_back(e.as_table());
    return out;
  }

  /// A sub-table, or nullptr when absent.
  const toml::table* subtable(const std::string& key) {
    const toml::node* n = typed(key, KeyType::table);
    if (!n) return nullptr;
    const toml::table* t = n->as_table();
    if (!t) fail(key, *n, "expected a table");
    return t;
  }

  /// "rotor.0.rpm = -5: must be in (0, 100000]", located at the value.
  [[noreturn]] void fail(const std::string& key, const toml::node& n,
                         const std::string& what) const {
    reporter_.fail(&n, full(key) + " = " + show(n) + ": " + what);
  }

  /// A message about the table as a whole (no single value is at fault).
  [[noreturn]] void fail_table(const std::string& what) const {
    reporter_.fail(table_, what);
  }

  void finish() const {
    for (std::size_t i = 0; i < keys_.size(); ++i)
      if (!read_[i])
        throw std::logic_error("case parser never reads '" + full(keys_[i]) + "'");
  }

 private:
  /// `key` is absent and the reader takes `fallback`: the key table must declare it as the
  /// default (or as a rule of other keys), so the docs' defaults are the parser's.
  template <typename T>
  const T& took_default(const std::string& key, const T& fallback) const {
    const KeyDefault& d = declared(key).fallback;
    const bool as_declared = d.kind == DefaultKind::rule ||
                             (d.kind == DefaultKind::value &&
                              same(plain_literal(d.text), plain(fallback)));
    if (!as_declared)
      throw std::logic_error("case parser's default of '" + full(key) +
                             "' differs from case_keys.cpp's");
    return fallback;
  }
  bool took_default(const std::string& key, bool fallback) const {
    took_default(key, fallback ? 1.0 : 0.0);
    return fallback;
  }
  std::int64_t took_default(const std::string& key, std::int64_t fallback) const {
    took_default(key, static_cast<double>(fallback));
    return fallback;
  }

  /// `key` is absent and the reader has no default: the key table must not declare one.
  void took_no_default(const std::string& key) const {
    if (declared(key).fallback.kind == DefaultKind::value)
      throw std::logic_error("case_keys.cpp declares a default of '" + full(key) +
                             "', the case parser takes none");
  }

  const CaseKey& declared(const std::string& key) const {
    if (const CaseKey* k = find_case_key(kind_, key)) return *k;
    throw std::logic_error("case parser reads '" + full(key) + "', not in case_keys.cpp");
  }

  const CaseKey& fixed(const std::string& key) const {
    const CaseKey& k = declared(key);
    if (k.depends)
      throw std::logic_error("case parser reads '" + full(key) + "' without the range it depends on");
    return k;
  }

  /// raw(), after checking that the key table declares `key` as a `type`.
  const toml::node* typed(const std::string& key, KeyType type) {
    if (declared(key).type != type)
      throw std::logic_error("case parser reads '" + full(key) + "' as a " + key_type_name(type) +
                             ", case_keys.cpp declares a " + key_type_name(declared(key).type));
    return raw(key);
  }

  double to_number(const std::string& key, const toml::node& n) const {
    if (const toml::value<double>* d = n.as_floating_point()) return d->get();
    if (const toml::value<std::int64_t>* i = n.as_integer()) return static_cast<double>(i->get());
    fail(key, n, "expected a number");
  }

  std::array<double, 2> pair_of(const std::string& key, const toml::node& whole,
                                const toml::node& e, const Range& each) const {
    const toml::array* arr = e.as_array();
    if (!arr || arr->size() != 2 || !arr->get(0)->is_number() || !arr->get(1)->is_number())
      fail(key, whole, "expected [x, y]: an array of 2 numbers");
    std::array<double, 2> v{};
    for (std::size_t i = 0; i < 2; ++i)
      v[i] = checked(key, whole, *arr->get(i), to_number(key, *arr->get(i)), each,
                     "each component must be ");
    return v;
  }

  /// `whole` is the key's value (shown in messages), `part` the number checked (the same node,
  /// or one element of an array).
  double checked(const std::string& key, const toml::node& whole, const toml::node& part,
                 double x, const Range& range, const std::string& must) const {
    if (!std::isfinite(x)) fail(key, whole, &whole == &part ? "must be finite" : must + "finite");
    if (!range.contains(x)) fail(key, whole, must + range.describe());
    return x;
  }

  const Reporter& reporter_;
  const toml::table* table_;
  std::string prefix_;
  CaseTable kind_;
  const std::vector<std::string>& keys_;
  std::vector<bool> read_;
};

RunSettings read_run(const Reporter& rep, const toml::table* table) {
  Section s(rep, table, "run.", CaseTable::run);
  RunSettings r;
  r.duration_s = s.number("duration_s", r.duration_s);
  r.seed = static_cast<std::uint64_t>(
      s.integer("seed", static_cast<std::int64_t>(r.seed)));
  r.threads = static_cast<int>(s.integer("threads", r.threads));
  s.finish();
  return r;
}

AirSettings read_air(const Reporter& rep, const toml::table* table) {
  Section s(rep, table, "air.", CaseTable::air);
  AirSettings a;
  a.density_kg_m3 = s.number("density_kg_m3", a.density_kg_m3);
  a.viscosity_pa_s = s.number("viscosity_pa_s", a.viscosity_pa_s);
  a.gravity_mps2 = s.number("gravity_mps2", a.gravity_mps2);
  a.wind_mps = s.vec3("wind_mps", a.wind_mps);
  s.finish();
  return a;
}

AirfoilPolar read_airfoil(const Reporter& rep, const toml::table* table,
                          const std::string& prefix) {
  Section s(rep, table, prefix, CaseTable::airfoil);
  AirfoilPolar p;
  p.lift_slope_per_rad = s.number("lift_slope_per_rad", p.lift_slope_per_rad);
  p.zero_lift_deg = s.number("zero_lift_deg", p.zero_lift_deg);
  p.cl_max = s.number("cl_max", p.cl_max);
  p.cl_min = s.number("cl_min", p.cl_min);
  p.cd0 = s.number("cd0", p.cd0);
  p.cd1 = s.number("cd1", p.cd1);
  p.cd2 = s.number("cd2", p.cd2);
  s.finish();
  return p;
}

RotorSpec read_rotor(const Reporter& rep, const toml::table& table, std::size_t index,
                     bool ground_images) {
  const std::string n = std::to_string(index);
  Section s(rep, &table, "rotor." + n + ".", CaseTable::rotor);
  RotorSpec r;
  r.name = s.text("name", "rotor" + n);
  r.blades = static_cast<int>(s.integer("blades", r.blades));
  r.radius_m = s.number("radius_m", r.radius_m);
  r.chord_m = s.number("chord_m", r.chord_m,
                       with_note(open_interval(0, r.radius_m), "less than " + s.full("radius_m")));
  r.root_cutout = s.number("root_cutout", r.root_cutout);
  r.twist_deg = s.number("twist_deg", r.twist_deg);
  r.rpm = s.number("rpm", r.rpm);
  r.rotation = s.choice<Rotation>("rotation", r.rotation,
                                  {{"ccw", Rotation::ccw}, {"cw", Rotation::cw}});
  // With images the ground is a mirror plane: a hub on it would sit on its own image.
  const Range hub_z = ground_images
                          ? with_note(left_open(0, kInf), "the hub must be above the ground "
                                                          "when ground.images = true")
                          : with_note(closed(0, kInf), "the ground is at z = 0");
  r.hub_m = s.vec3("hub_m", r.hub_m, any_finite(), hub_z);
  r.hub_velocity_mps = s.vec3("hub_velocity_mps", r.hub_velocity_mps);
  r.azimuth0_deg = s.number("azimuth0_deg", r.azimuth0_deg);
  r.collective_deg = s.optional_number("collective_deg");
  r.trim_thrust_N = s.optional_number("trim_thrust_N");
  if (r.collective_deg && r.trim_thrust_N)
    s.fail_table("rotor." + n + ": set only one of collective_deg and trim_thrust_N, not both");
  if (!r.collective_deg && !r.trim_thrust_N)
    s.fail_table("rotor." + n + ": set one of collective_deg (fixed collective) or "
                 "trim_thrust_N (collective trimmed to that thrust)");
  r.collective_ref = s.number("collective_ref", r.collective_ref);
  r.cyclic_1c_deg = s.number("cyclic_1c_deg", r.cyclic_1c_deg);
  r.cyclic_1s_deg = s.number("cyclic_1s_deg", r.cyclic_1s_deg);
  r.stations = static_cast<int>(s.integer("stations", r.stations));
  r.airfoil = read_airfoil(rep, s.subtable("airfoil"), s.full("airfoil."));
  s.finish();
  return r;
}

WakeSettings read_wake(const Reporter& rep, const toml::table* table) {
  Section s(rep, table, "wake.", CaseTable::wake);
  WakeSettings w;
  w.azimuth_step_deg = s.number("azimuth_step_deg", w.azimuth_step_deg);
  w.turns = s.number("turns", w.turns);
  w.trailed = s.choice<TrailedModel>(
      "trailed", w.trailed,
      {{"tip_root", TrailedModel::tip_root}, {"full_sheet", TrailedModel::full_sheet}});
  w.near_wake_deg = s.number("near_wake_deg", w.near_wake_deg);
  w.far_wake_turns = s.number("far_wake_turns", w.far_wake_turns);
  w.ground_jet = s.boolean("ground_jet", w.ground_jet);
  w.core_radius_chords = s.number("core_radius_chords", w.core_radius_chords);
  w.squire_delta = s.number("squire_delta", w.squire_delta);
  w.rtol = s.number("rtol", w.rtol);
  w.atol_m = s.number("atol_m", w.atol_m);
  w.max_substeps = long(s.integer("max_substeps", w.max_substeps));
  w.start = s.choice<WakeStart>(
      "start", w.start,
      {{"prescribed", WakeStart::prescribed}, {"impulsive", WakeStart::impulsive}});
  w.velocity = s.choice<VelocitySum>("velocity", w.velocity,
                                     {{"direct", VelocitySum::direct},
                                      {"tree", VelocitySum::tree},
                                      {"auto", VelocitySum::automatic}});
  w.tree_theta = s.number("tree_theta", w.tree_theta);
  s.finish();
  return w;
}

GroundSettings read_ground(const Reporter& rep, const toml::table* table) {
  Section s(rep, table, "ground.", CaseTable::ground);
  GroundSettings g;
  g.images = s.boolean("images", g.images);
  g.bl_thickness_m = s.optional_number("bl_thickness_m");
  s.finish();
  return g;
}

OutputSettings read_output(const Reporter& rep, const toml::table* table) {
  Section s(rep, table, "output.", CaseTable::output);
  OutputSettings o;
  o.average_turns = s.number("average_turns", o.average_turns);
  o.grid_extent_over_R = s.number("grid_extent_over_R", o.grid_extent_over_R);
  o.grid_points = static_cast<int>(s.integer("grid_points", o.grid_points));
  o.wake_snapshot = s.boolean("wake_snapshot", o.wake_snapshot);
  o.spec_table = s.boolean("spec_table", o.spec_table);
  s.finish();
  return o;
}

GroundEffectSweep read_ground_effect(const Reporter& rep, const toml::table* table) {
  Section s(rep, table, "ground_effect.", CaseTable::ground_effect);
  GroundEffectSweep g;
  g.z_over_R = s.number_list("z_over_R", g.z_over_R);
  g.revolutions = s.number("revolutions", g.revolutions);
  s.finish();
  return g;
}

constexpr double kMicro = 1e-6;

BedSettings read_dust_bed(const Reporter& rep, const toml::table* table, double delta) {
  Section s(rep, table, "dust.bed.", CaseTable::dust_bed);
  BedSettings b;
  b.size_m = s.number("size_m", b.size_m);
  b.particles = long(s.integer("particles", b.particles));
  if (s.raw("center_m")) b.center_m = s.vec2("center_m", {0.0, 0.0});
  b.weights = s.choice<BedWeights>("weights", b.weights,
                                   {{"unit", BedWeights::unit}, {"mass", BedWeights::mass}});
  b.depth_m = s.number("depth_m", b.depth_m);
  b.packing = s.number("packing", b.packing);
  b.surface_height_m = s.number(
      "surface_height_m", b.surface_height_m,
      with_note(right_open(0, delta), "below the boundary-layer edge delta = " + format_number(delta) + " m"));
  s.finish();
  return b;
}

ExplicitCluster read_dust_cluster(const Reporter& rep, const toml::table& table,
                                  std::size_t index, double diameter, double density) {
  Section s(rep, &table, "dust.cluster." + std::to_string(index) + ".", CaseTable::dust_cluster);
  ExplicitCluster e;
  const auto p = s.vec3("position_m", {0.0, 0.0, 0.0});
  const auto v = s.vec3("velocity_mps", {0.0, 0.0, 0.0});
  e.position_m = {p[0], p[1], p[2]};
  e.velocity_mps = {v[0], v[1], v[2]};
  e.diameter_m = kMicro * s.number("diameter_um", diameter / kMicro);
  e.density_kg_m3 = s.number("density_kg_m3", density);
  e.weight = s.number("weight", e.weight);
  s.finish();
  return e;
}

// The splash model, the paper's open points (SPEC 5 (a)-(c)) and the energy splash's keys.
void read_splash_keys(Section& s, BombardmentSettings& b) {
  b.splash = s.choice<SplashModel>(
      "splash", b.splash, {{"paper", SplashModel::paper}, {"energy", SplashModel::energy}});
  b.impactor = s.choice<ImpactorRole>(
      "impactor", b.impactor,
      {{"shares", ImpactorRole::shares}, {"rebounds", ImpactorRole::rebounds}});
  b.stopped_impactor = s.choice<StoppedImpactor>(
      "stopped_impactor", b.stopped_impactor,
      {{"surface", StoppedImpactor::surface}, {"bed", StoppedImpactor::bed}});
  b.ejecta_rounding = s.choice<EjectaRounding>(
      "ejecta_rounding", b.ejecta_rounding,
      {{"stochastic", EjectaRounding::stochastic}, {"truncate", EjectaRounding::truncate}});
  SplashEnergySettings& e = b.energy;
  e.rebound_probability_max =
      s.number("rebound_probability_max", e.rebound_probability_max);
  e.rebound_probability_rate_s_per_m = s.number("rebound_probability_rate_s_per_m", e.rebound_probability_rate_s_per_m);
  e.energy_loss = s.number("splash_energy_loss", e.energy_loss);
  e.momentum_loss = s.number("splash_momentum_loss", e.momentum_loss);
  e.ejection_speed_ratio =
      s.number("ejection_speed_ratio", e.ejection_speed_ratio);
  e.ejection_speed_log_sd =
      s.number("ejection_speed_log_sd", e.ejection_speed_log_sd);
  e.ejection_angle_deg = s.number("ejection_angle_deg", e.ejection_angle_deg);
  // The energy splash's cluster mode spawns sigma points of its lognormal speeds only.
  if (b.splash == SplashModel::energy && b.spawning == EjectaSpawning::sampled)
    s.fail_table("dust.bombardment.spawning = \"sampled\" needs splash = \"paper\" "
                 "(splash = \"energy\" spawns \"sigma_points\")");
}

BombardmentSettings read_dust_bombardment(const Reporter& rep, const toml::table* table) {
  Section s(rep, table, "dust.bombardment.", CaseTable::dust_bombardment);
  BombardmentSettings b;
  b.mode = s.choice<BombardmentMode>(
      "mode", b.mode, {{"particle", BombardmentMode::particle}, {"cluster", BombardmentMode::cluster}});
  b.plastic_pressure_pa = s.number("plastic_pressure_pa", b.plastic_pressure_pa);
  b.friction = s.number("friction", b.friction);
  b.restitution = s.number("restitution", b.restitution);
  b.spawning = s.choice<EjectaSpawning>("spawning", b.spawning,
                                        {{"sigma_points", EjectaSpawning::sigma_points},
                                         {"sampled", EjectaSpawning::sampled}});
  b.ejecta_clusters = int(s.integer("ejecta_clusters", b.ejecta_clusters));
  b.bed_cell_m = s.number("bed_cell_m", b.bed_cell_m);
  b.max_impacts_per_step =
      int(s.integer("max_impacts_per_step", b.max_impacts_per_step));
  b.repose_angle_deg = s.optional_number("repose_angle_deg");
  b.slump_interval_steps =
      long(s.integer("slump_interval_steps", b.slump_interval_steps));
  read_splash_keys(s, b);
  s.finish();
  return b;
}

MergeSettings read_dust_merge(const Reporter& rep, const toml::table* table) {
  Section s(rep, table, "dust.merge.", CaseTable::dust_merge);
  MergeSettings m;
  m.budget = long(s.integer("budget", m.budget));
  m.per_cell_cap = long(s.integer("per_cell_cap", m.per_cell_cap));
  m.cell_size_m = s.number("cell_size_m", m.cell_size_m);
  m.velocity_bin_mps = s.number("velocity_bin_mps", m.velocity_bin_mps);
  s.finish();
  return m;
}

CouplingSettings read_dust_coupling(const Reporter& rep, const toml::table* table) {
  Section s(rep, table, "dust.coupling.", CaseTable::dust_coupling);
  CouplingSettings g;
  g.cell_m = s.number("cell_m", g.cell_m);
  g.saltation_height_m = s.number("saltation_height_m", g.saltation_height_m);
  g.relaxation_s = s.number("relaxation_s", g.relaxation_s);
  g.floor_fraction = s.number("floor_fraction", g.floor_fraction);
  s.finish();
  return g;
}

// [dust.coupling] tiles the bed's square: it needs a bed, and at most kMaxBedCellsPerSide cells
// a side of it.
void check_dust_coupling(const Reporter& rep, const toml::table* table, const DustSettings& d) {
  if (!d.bed)
    rep.fail(table, "dust.coupling: needs a dust.bed (its cells tile the bed's square)");
  const double per_side = d.bed->size_m / d.coupling->cell_m;
  if (per_side - 1e-9 > double(kMaxBedCellsPerSide))
    rep.fail(table->get("cell_m"),
             "dust.coupling.cell_m = " + format_number(d.coupling->cell_m) + ": must be >= " +
                 format_number(d.bed->size_m / double(kMaxBedCellsPerSide)) +
                 " (dust.bed.size_m / " + std::to_string(kMaxBedCellsPerSide) + ")");
}

// One entry of dust.flux_gates: exactly one of x_m (a plane) and r_m (a ring).
FluxGate read_dust_flux_gate(const Reporter& rep, const toml::table& table, std::size_t index) {
  Section s(rep, &table, "dust.flux_gates." + std::to_string(index) + ".", CaseTable::dust_flux_gate);
  const std::optional<double> x = s.optional_number("x_m");
  const std::optional<double> r = s.optional_number("r_m");
  if (x.has_value() == r.has_value())
    s.fail_table("dust.flux_gates." + std::to_string(index) +
                 ": set exactly one of x_m (the plane x = x_m, any finite m) or r_m (the ring "
                 "r = r_m around the bed centre, m, in (0, 100000])");
  s.finish();
  return x ? FluxGate{FluxGate::Shape::plane_x, *x} : FluxGate{FluxGate::Shape::ring, *r};
}

// `delta`: the boundary-layer edge, the grid's bottom layer.
VelocityGridSettings read_dust_velocity_grid(const Reporter& rep, const toml::table* table,
                                             const std::optional<BedSettings>& bed,
                                             double delta) {
  Section s(rep, table, "dust.velocity_grid.", CaseTable::dust_velocity_grid);
  VelocityGridSettings g;
  g.refresh_steps = long(s.integer("refresh_steps", g.refresh_steps));
  g.spacing_m = s.number("spacing_m", g.spacing_m);
  g.vertical_spacing_m = s.number("vertical_spacing_m", g.vertical_spacing_m);
  g.height_m = s.number(
      "height_m", g.height_m,
      with_note(left_open(delta, 1e4), "above the boundary-layer edge, the grid's bottom"));
  g.half_width_m = s.optional_number("half_width_m");
  if (!g.half_width_m && !bed)
    s.fail_table("dust.velocity_grid: set half_width_m (there is no dust.bed whose square it "
                 "would cover)");
  const double half = g.half_width_m ? *g.half_width_m : 0.5 * bed->size_m;
  const std::array<double, 3> axes = velocity_grid_nodes(g, half, delta);
  const double nodes = axes[0] * axes[1] * axes[2];
  if (nodes > kMaxVelocityGridNodes)
    s.fail_table("dust.velocity_grid: spacing_m = " + format_number(g.spacing_m) +
                 ", vertical_spacing_m = " + format_number(g.vertical_spacing_m) +
                 " and height_m = " + format_number(g.height_m) + " over a half width of " +
                 format_number(half) + " m make " + format_number(nodes) +
                 " nodes; at most " + format_number(kMaxVelocityGridNodes) +
                 " (a coarser spacing, a lower top or a smaller half_width_m)");
  s.finish();
  return g;
}

// [[dust.size_bin]]: the classes and their mass fractions, which must sum to 1.
std::vector<SizeBin> read_size_bins(const Reporter& rep, Section& s,
                                    const std::vector<const toml::table*>& bins) {
  std::vector<SizeBin> out;
  double total = 0.0;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    Section b(rep, bins[i], "dust.size_bin." + std::to_string(i) + ".", CaseTable::dust_size_bin);
    SizeBin bin;
    bin.diameter_m = kMicro * b.number("diameter_um", bin.diameter_m / kMicro);
    bin.mass_fraction = b.number("mass_fraction", bin.mass_fraction);
    b.finish();
    total += bin.mass_fraction;
    out.push_back(bin);
  }
  if (std::abs(total - 1.0) > 1e-9)
    s.fail_table("dust.size_bin: the mass fractions sum to " + format_number(total) +
                 ", they must sum to 1");
  return out;
}

// The bed's erodible mass is held per ground cell (dust::GroundReservoir): a fine cell on a
// large bed would ask for more cells than any memory holds (1e-3 m on 1e4 m: 1e14).
void check_bed_cells(const Reporter& rep, const toml::table* bombardment, const DustSettings& d) {
  const double per_side = d.bed->size_m / d.bombardment->bed_cell_m;
  if (per_side - 1e-9 > double(kMaxBedCellsPerSide)) {
    const toml::node* at = bombardment->get("bed_cell_m");  // the default 1 m always fits
    rep.fail(at, "dust.bombardment.bed_cell_m = " + format_number(d.bombardment->bed_cell_m) +
                     ": must be >= " + format_number(d.bed->size_m / double(kMaxBedCellsPerSide)) +
                     " (dust.bed.size_m / " + std::to_string(kMaxBedCellsPerSide) + ": at most " +
                     std::to_string(kMaxBedCellsPerSide) + " ground cells a side of the bed)");
  }
}

// Issue 22's keys of [dust]: the two-way coupling, how lift-off happens, the flux gates.
void read_saltation_keys(const Reporter& rep, Section& s, DustSettings& d) {
  if (const toml::table* g = s.subtable("coupling")) {
    d.coupling = read_dust_coupling(rep, g);
    check_dust_coupling(rep, g, d);
  }
  d.lift_off = s.choice<LiftOffModel>(
      "lift_off", d.lift_off, {{"threshold", LiftOffModel::threshold}, {"rate", LiftOffModel::rate}});
  const std::optional<double> zeta = s.optional_number("lift_off_coefficient");
  if (d.lift_off == LiftOffModel::rate && !zeta)
    s.fail_table("dust.lift_off = \"rate\" needs dust.lift_off_coefficient (zeta of "
                 "N_a = zeta (tau - tau_t), grains per N s, in (0, 1e15])");
  if (zeta) d.lift_off_coefficient = *zeta;
  const std::vector<const toml::table*> gates = s.table_array("flux_gates");
  for (std::size_t i = 0; i < gates.size(); ++i)
    d.flux_gates.push_back(read_dust_flux_gate(rep, *gates[i], i));
  d.flux_interval_s = s.number("flux_interval_s", d.flux_interval_s);
}

DustSettings read_dust(const Reporter& rep, const toml::table* table, double delta) {
  Section s(rep, table, "dust.", CaseTable::dust);
  DustSettings d;
  const std::optional<double> diameter = s.optional_number("diameter_um");
  const std::vector<const toml::table*> bins = s.table_array("size_bin");
  if (diameter && !bins.empty())
    s.fail_table("dust: set either diameter_um (one size) or [[dust.size_bin]] tables, not both");
  if (diameter) d.bins = {SizeBin{*diameter * kMicro, 1.0}};
  if (!bins.empty()) d.bins = read_size_bins(rep, s, bins);
  d.density_kg_m3 = s.number("density_kg_m3", d.density_kg_m3);
  d.drag = s.choice<DragLaw>("drag", d.drag,
                             {{"schiller_naumann", DragLaw::schiller_naumann},
                              {"stokes", DragLaw::stokes}});
  d.turbulence = s.boolean("turbulence", d.turbulence);
  d.turbulence_model = s.choice<TurbulenceModel>(
      "turbulence_model", d.turbulence_model,
      {{"langevin", TurbulenceModel::langevin}, {"paper", TurbulenceModel::paper}});
  d.threshold_A = s.number("threshold_A", d.threshold_A);
  d.cohesion_beta = s.number("cohesion_beta", d.cohesion_beta);
  if (const toml::table* bed = s.subtable("bed")) d.bed = read_dust_bed(rep, bed, delta);
  const std::vector<const toml::table*> placed = s.table_array("cluster");
  for (std::size_t i = 0; i < placed.size(); ++i)
    d.clusters.push_back(read_dust_cluster(rep, *placed[i], i,
                                           diameter ? *diameter * kMicro : SizeBin{}.diameter_m,
                                           d.density_kg_m3));
  d.domain_half_width_m = s.optional_number("domain_half_width_m");
  d.domain_top_m = s.number("domain_top_m", d.domain_top_m);
  // Empty is the same as absent (no snapshots), so that `--set dust.output_times_s=[]` can
  // switch off a case's snapshots.
  d.output_times_s = s.number_list("output_times_s", {}, true);
  std::sort(d.output_times_s.begin(), d.output_times_s.end());
  d.track_points_m = s.vec2_list("track_points_m");
  const toml::table* bombardment = s.subtable("bombardment");
  if (bombardment) d.bombardment = read_dust_bombardment(rep, bombardment);
  if (d.bed && d.bombardment) check_bed_cells(rep, bombardment, d);
  if (const toml::table* m = s.subtable("merge")) d.merge = read_dust_merge(rep, m);
  if (const toml::table* g = s.subtable("velocity_grid"))
    d.velocity_grid = read_dust_velocity_grid(rep, g, d.bed, delta);
  if (s.raw("events_window_s")) {
    const auto w = s.vec2("events_window_s", {0.0, 0.0});
    if (w[1] < w[0]) s.fail_table("dust.events_window_s: the end must not be before the start");
    d.events_window_s = std::array<double, 2>{w[0], w[1]};
  }
  d.events_max_rows = long(s.integer("events_max_rows", d.events_max_rows));
  d.step_interval = long(s.integer("step_interval", d.step_interval));
  read_saltation_keys(rep, s, d);
  // Without a size given, the 100 um default class exists only where something uses it.
  if (!diameter && bins.empty() && !d.bed && d.track_points_m.empty()) d.bins.clear();
  s.finish();
  return d;
}

VisibilitySettings read_visibility(const Reporter& rep, const toml::table* table) {
  Section s(rep, table, "visibility.", CaseTable::visibility);
  VisibilitySettings v;
  v.enabled = s.boolean("enabled", v.enabled);
  v.eye_offset_m = s.vec3("eye_offset_m", v.eye_offset_m);
  if (s.raw("eye_m"))
    v.eye_m = s.vec3("eye_m", {0.0, 0.0, 0.0});
  v.heading_deg = s.number("heading_deg", v.heading_deg);
  v.pitch_deg = s.number("pitch_deg", v.pitch_deg);
  v.fov_horizontal_deg = s.number("fov_horizontal_deg", v.fov_horizontal_deg);
  v.fov_vertical_deg = s.number("fov_vertical_deg", v.fov_vertical_deg);
  v.columns = static_cast<int>(s.integer("columns", v.columns));
  v.rows = static_cast<int>(s.integer("rows", v.rows));
  v.cell_m = s.number("cell_m", v.cell_m);
  v.extinction_efficiency =
      s.number("extinction_efficiency", v.extinction_efficiency);
  s.finish();
  return v;
}

}  // namespace

Case parse_case(const std::string& toml_text, const std::vector<std::string>& overrides,
                const std::string& source_name) {
  toml::table doc;
  try {
    doc = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    const toml::source_position& at = e.source().begin;
    throw CaseError(source_name + ":" + std::to_string(at.line) + ":" +
                    std::to_string(at.column) + ": TOML syntax error: " +
                    std::string(e.description()));
  }
  apply_overrides(doc, overrides);

  const Reporter rep(source_name);
  if (const auto unknown = find_unknown_key(doc))
    rep.fail(unknown->node, "unknown key '" + unknown->key + "'; did you mean '" +
                                unknown->suggestion + "'?");

  Case c;
  c.source = source_name;
  Section root(rep, &doc, "", CaseTable::root);
  // The preset fills in the keys it covers before any section is read, so its values go
  // through the same range checks as written ones; a key the case or an override sets wins.
  std::vector<std::pair<std::string, std::string>> presets;
  for (const std::string& name : preset_names()) presets.emplace_back(name, name);
  const std::string preset = root.choice<std::string>("preset", "full", presets);
  apply_preset(doc, preset);
  c.preset = preset;
  c.run = read_run(rep, root.subtable("run"));
  c.air = read_air(rep, root.subtable("air"));
  c.ground = read_ground(rep, root.subtable("ground"));  // first: hub height depends on images
  const std::vector<const toml::table*> rotors = root.table_array("rotor");
  for (std::size_t i = 0; i < rotors.size(); ++i)
    c.rotors.push_back(read_rotor(rep, *rotors[i], i, c.ground.images));
  c.wake = read_wake(rep, root.subtable("wake"));
  c.output = read_output(rep, root.subtable("output"));
  if (const toml::table* sweep = root.subtable("ground_effect"))
    c.ground_effect = read_ground_effect(rep, sweep);
  if (const toml::table* dust = root.subtable("dust"))
    c.dust = read_dust(rep, dust, c.bl_thickness_m());
  c.visibility = read_visibility(rep, root.subtable("visibility"));
  root.finish();
  return c;
}

Case load_case_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw CaseError("cannot read case file '" + path + "': it is a directory");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw CaseError("cannot read case file '" + path + "'" +
                    (err != 0 ? std::string(": ") + std::strerror(err) : std::string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw CaseError("cannot read case file '" + path + "': read error");
  return parse_case(text.str(), overrides, path);
}

}  // namespace dustwake
