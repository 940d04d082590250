// Implementation of JsonValue and json_escape().
#include "io/json_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace dustwake::io {
namespace {

const char* type_name(JsonValue::Type t) {
  switch (t) {
    case JsonValue::Type::Null: return "null";
    case JsonValue::Type::Bool: return "bool";
    case JsonValue::Type::Int: return "integer";
    case JsonValue::Type::UInt: return "unsigned integer";
    case JsonValue::Type::Double: return "double";
    case JsonValue::Type::String: return "string";
    case JsonValue::Type::Array: return "array";
    case JsonValue::Type::Object: return "object";
  }
  return "?";
}

[[noreturn]] void wrong_type(const char* wanted, JsonValue::Type got) {
  throw std::logic_error(std::string("JsonValue: expected ") + wanted + ", but value is " +
                         type_name(got));
}

/// Length of the valid UTF-8 sequence starting at s[i] (2 to 4), or 0 if it is not one.
/// Follows the well-formed byte table of Unicode 15, section 3.9 (no overlongs, no
/// surrogates, nothing above U+10FFFF).
std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  const std::size_t left = s.size() - i;
  const auto cont = [&](std::size_t k, unsigned char lo = 0x80, unsigned char hi = 0xBF) {
    return k < s.size() && byte(k) >= lo && byte(k) <= hi;
  };
  if (b0 >= 0xC2 && b0 <= 0xDF) return left >= 2 && cont(i + 1) ? 2 : 0;
  if (b0 >= 0xE0 && b0 <= 0xEF) {
    const unsigned char lo = b0 == 0xE0 ? 0xA0 : 0x80;
    const unsigned char hi = b0 == 0xED ? 0x9F : 0xBF;
    return left >= 3 && cont(i + 1, lo, hi) && cont(i + 2) ? 3 : 0;
  }
  if (b0 >= 0xF0 && b0 <= 0xF4) {
    const unsigned char lo = b0 == 0xF0 ? 0x90 : 0x80;
    const unsigned char hi = b0 == 0xF4 ? 0x8F : 0xBF;
    return left >= 4 && cont(i + 1, lo, hi) && cont(i + 2) && cont(i + 3) ? 4 : 0;
  }
  return 0;
}

void append_double(std::string& out, double d) {
  if (!std::isfinite(d)) {
    // JSON has no NaN or infinity; null is what JavaScript's JSON.stringify writes too.
    out += "null";
    return;
  }
  char buf[64];
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  // Shortest representation that round-trips, independent of the C locale.
  const auto res = std::to_chars(buf, buf + sizeof buf, d);
  const std::string_view text(buf, static_cast<std::size_t>(res.ptr - buf));
#else
  const int n = std::snprintf(buf, sizeof buf, "%.17g", d);
  const std::string_view text(buf, static_cast<std::size_t>(n));
#endif
  out += text;
  if (text.find_first_of(".eE") == std::string_view::npos) out += ".0";
}

template <class Int>
void append_integer(std::string& out, Int v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

void append_newline_indent(std::string& out, int indent, int depth) {
  out += '\n';
  out.append(static_cast<std::size_t>(indent) * static_cast<std::size_t>(depth), ' ');
}

bool is_scalar(const JsonValue& v) { return !v.is_array() && !v.is_object(); }

}  // namespace

std::string json_escape(std::string_view s) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(s.size() + 8);
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\b': out += "\\b"; break;
        case '\f': out += "\\f"; break;
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        default:
          if (c < 0x20) {
            out += "\\u00";
            out += hex[c >> 4];
            out += hex[c & 0x0F];
          } else {
            out += static_cast<char>(c);
          }
      }
      ++i;
      continue;
    }
    const std::size_t len = utf8_sequence_length(s, i);
    if (len == 0) {
      out += "\\ufffd";
      ++i;
    } else {
      out.append(s.substr(i, len));
      i += len;
    }
  }
  return out;
}

JsonValue JsonValue::object() {
  JsonValue v;
  v.type_ = Type::Object;
  return v;
}

JsonValue JsonValue::array() {
  JsonValue v;
  v.type_ = Type::Array;
  return v;
}

JsonValue JsonValue::array(std::initializer_list<JsonValue> items) {
  JsonValue v = array();
  v.array_.assign(items.begin(), items.end());
  return v;
}

JsonValue& JsonValue::operator[](std::string_view key) {
  if (type_ == Type::Null) type_ = Type::Object;
  if (type_ != Type::Object) wrong_type("object", type_);
  for (auto& m : object_) {
    if (m.first == key) return m.second;
  }
  object_.emplace_back(std::string(key), JsonValue());
  return object_.back().second;
}

const JsonValue& JsonValue::at(std::string_view key) const {
  if (type_ != Type::Object) wrong_type("object", type_);
  for (const auto& m : object_) {
    if (m.first == key) return m.second;
  }
  throw std::out_of_range("JsonValue: no member '" + std::string(key) + "'");
}

bool JsonValue::contains(std::string_view key) const noexcept {
  if (type_ != Type::Object) return false;
  for (const auto& m : object_) {
    if (m.first == key) return true;
  }
  return false;
}

JsonValue& JsonValue::push_back(JsonValue v) {
  if (type_ == Type::Null) type_ = Type::Array;
  if (type_ != Type::Array) wrong_type("array", type_);
  array_.push_back(std::move(v));
  return array_.back();
}

const JsonValue& JsonValue::at(std::size_t index) const {
  if (type_ != Type::Array) wrong_type("array", type_);
  if (index >= array_.size()) {
    throw std::out_of_range("JsonValue: index " + std::to_string(index) +
                            " out of range for array of size " + std::to_string(array_.size()));
  }
  return array_[index];
}

std::size_t JsonValue::size() const noexcept {
  if (type_ == Type::Array) return array_.size();
  if (type_ == Type::Object) return object_.size();
  return 0;
}

const std::vector<JsonValue>& JsonValue::items() const {
  if (type_ != Type::Array) wrong_type("array", type_);
  return array_;
}

const std::vector<JsonValue::Member>& JsonValue::members() const {
  if (type_ != Type::Object) wrong_type("object", type_);
  return object_;
}

bool JsonValue::as_bool() const {
  if (type_ != Type::Bool) wrong_type("bool", type_);
  return bool_;
}

double JsonValue::as_double() const {
  switch (type_) {
    case Type::Double: return double_;
    case Type::Int: return static_cast<double>(int_);
    case Type::UInt: return static_cast<double>(uint_);
    default: wrong_type("number", type_);
  }
}

std::int64_t JsonValue::as_int() const {
  if (type_ != Type::Int) wrong_type("integer", type_);
  return int_;
}

const std::string& JsonValue::as_string() const {
  if (type_ != Type::String) wrong_type("string", type_);
  return string_;
}

std::string JsonValue::dump(int indent) const {
  std::string out;
  dump_to(out, indent, 0);
  return out;
}

void JsonValue::dump_to(std::string& out, int indent, int depth) const {
  const bool pretty = indent > 0;
  switch (type_) {
    case Type::Null: out += "null"; return;
    case Type::Bool: out += bool_ ? "true" : "false"; return;
    case Type::Int: append_integer(out, int_); return;
    case Type::UInt: append_integer(out, uint_); return;
    case Type::Double: append_double(out, double_); return;
    case Type::String:
      out += '"';
      out += json_escape(string_);
      out += '"';
      return;
    case Type::Array: {
      if (array_.empty()) {
        out += "[]";
        return;
      }
      // A long series of numbers one per line is unreadable; keep scalar arrays on one line.
      bool one_line = !pretty;
      if (pretty) {
        one_line = true;
        for (const auto& e : array_) one_line = one_line && is_scalar(e);
      }
      out += '[';
      for (std::size_t i = 0; i < array_.size(); ++i) {
        if (i > 0) out += (pretty && one_line) ? ", " : ",";
        if (!one_line) append_newline_indent(out, indent, depth + 1);
        array_[i].dump_to(out, indent, depth + 1);
      }
      if (!one_line) append_newline_indent(out, indent, depth);
      out += ']';
      return;
    }
    case Type::Object: {
      if (object_.empty()) {
        out += "{}";
        return;
      }
      out += '{';
      for (std::size_t i = 0; i < object_.size(); ++i) {
        if (i > 0) out += ',';
        if (pretty) append_newline_indent(out, indent, depth + 1);
        out += '"';
        out += json_escape(object_[i].first);
        out += pretty ? "\": " : "\":";
        object_[i].second.dump_to(out, indent, depth + 1);
      }
      if (pretty) append_newline_indent(out, indent, depth);
      out += '}';
      return;
    }
  }
}

}  // namespace dustwake::io
