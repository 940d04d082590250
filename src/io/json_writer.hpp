// A small JSON value builder, used to write summary.json.
//
// Only what the output layer needs: build a tree of values, then dump() it as valid
// RFC 8259 JSON. Objects keep insertion order so that summary.json reads in the order the
// code wrote it (and diffs between runs stay small). There is no parser: nothing in
// dustwake reads JSON back.
//
//   JsonValue s = JsonValue::object();
//   s["case"] = "bo105_hige";
//   s["thrust_N"] = 21400.5;
//   s["steps"] = 1200;
//   JsonValue& t = s["times_s"] = JsonValue::array();
//   t.push_back(0.0);
//   write_file_atomically("out/summary.json", s.dump() + "\n");
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace dustwake::io {

class JsonValue {
 public:
  enum class Type { Null, Bool, Int, UInt, Double, String, Array, Object };
  using Member = std::pair<std::string, JsonValue>;

  JsonValue() noexcept = default;  ///< null
  JsonValue(std::nullptr_t) noexcept {}
  JsonValue(bool b) noexcept : type_(Type::Bool), bool_(b) {}
  JsonValue(double d) noexcept : type_(Type::Double), double_(d) {}
  JsonValue(float f) noexcept : type_(Type::Double), double_(static_cast<double>(f)) {}
  /// Any integer type except bool and char (a char is far more likely a mistake than a
  /// number). Unsigned values above INT64_MAX (e.g. a 64-bit seed) are kept exactly.
  template <class T,
            std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool> &&
                                 !std::is_same_v<T, char>,
                             int> = 0>
  JsonValue(T v) noexcept {
    if constexpr (std::is_signed_v<T>) {
      type_ = Type::Int;
      int_ = static_cast<std::int64_t>(v);
    } else if (static_cast<std::uint64_t>(v) <= static_cast<std::uint64_t>(INT64_MAX)) {
      type_ = Type::Int;
      int_ = static_cast<std::int64_t>(v);
    } else {
      type_ = Type::UInt;
      uint_ = static_cast<std::uint64_t>(v);
    }
  }
  // const char* needs its own overload: otherwise a string literal would convert to bool.
  JsonValue(const char* s) : type_(Type::String), string_(s) {}
  JsonValue(std::string s) noexcept : type_(Type::String), string_(std::move(s)) {}
  JsonValue(std::string_view s) : type_(Type::String), string_(s) {}

  static JsonValue object();
  static JsonValue array();
  static JsonValue array(std::initializer_list<JsonValue> items);
  /// An array from any container of values convertible to JsonValue (e.g. std::vector<double>).
  template <class Container>
  static JsonValue array_from(const Container& c) {
    JsonValue a = array();
    for (const auto& x : c) a.push_back(JsonValue(x));
    return a;
  }

  Type type() const noexcept { return type_; }
  bool is_null() const noexcept { return type_ == Type::Null; }
  bool is_bool() const noexcept { return type_ == Type::Bool; }
  bool is_number() const noexcept {
    return type_ == Type::Int || type_ == Type::UInt || type_ == Type::Double;
  }
  bool is_string() const noexcept { return type_ == Type::String; }
  bool is_array() const noexcept { return type_ == Type::Array; }
  bool is_object() const noexcept { return type_ == Type::Object; }

  /// Object member access: returns the existing member or appends a null one. A null value
  /// becomes an empty object first (so `JsonValue v; v["a"] = 1;` works). Throws
  /// std::logic_error on any other type.
  JsonValue& operator[](std::string_view key);
  /// Existing member; throws std::out_of_range naming the key if absent, std::logic_error if
  /// this is not an object.
  const JsonValue& at(std::string_view key) const;
  bool contains(std::string_view key) const noexcept;

  /// Appends to an array (a null value becomes an empty array first) and returns the new
  /// element. Throws std::logic_error on any other type.
  JsonValue& push_back(JsonValue v);
  /// Array element; throws std::out_of_range / std::logic_error.
  const JsonValue& at(std::size_t index) const;

  /// Number of elements of an array or members of an object; 0 for scalars.
  std::size_t size() const noexcept;
  const std::vector<JsonValue>& items() const;  ///< array elements (std::logic_error otherwise)
  const std::vector<Member>& members() const;   ///< object members in insertion order

  bool as_bool() const;
  double as_double() const;  ///< any number type
  std::int64_t as_int() const;  ///< Int only (UInt values do not fit)
  const std::string& as_string() const;

  /// Serialises the value. indent > 0: pretty-printed with that many spaces per level
  /// (arrays holding only scalars stay on one line); indent <= 0: compact, no whitespace.
  /// No trailing newline. Non-finite doubles are written as null; finite doubles in the
  /// shortest form that reads back to the same double, with ".0" added to integral values
  /// so that readers keep them as floating point.
  std::string dump(int indent = 2) const;

 private:
  void dump_to(std::string& out, int indent, int depth) const;

  Type type_ = Type::Null;
  bool bool_ = false;
  std::int64_t int_ = 0;
  std::uint64_t uint_ = 0;
  double double_ = 0.0;
  std::string string_;
  std::vector<JsonValue> array_;
  std::vector<Member> object_;
};

/// Escapes `s` for use inside a JSON string literal (the surrounding quotes are NOT added):
/// `"` and `\` are backslash-escaped, \b \f \n \r \t use their short forms, other control
/// characters become \u00XX. Valid UTF-8 passes through unchanged; bytes that are not valid
/// UTF-8 are replaced by \ufffd so the output is always valid JSON.
std::string json_escape(std::string_view s);

}  // namespace dustwake::io
