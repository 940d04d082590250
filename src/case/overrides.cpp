// Applies "key=value" overrides (dotted keys, integer components index arrays) to a document.
#include "case/overrides.hpp"

#include <cctype>
#include <cstdio>

#include "dustwake/case.hpp"

namespace dustwake {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

bool is_index(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

/// The value as a one-entry table {v = value}: the holder keeps the parsed node alive.
toml::table parse_value(const std::string& value, const std::string& origin) {
  try {
    toml::table holder = toml::parse("v = " + value, origin);
    // Anything beyond a single value (e.g. an embedded newline and a second key) is not a
    // value: fall through to the bare string rather than silently dropping the rest.
    if (holder.size() == 1 && holder.contains("v")) return holder;
  } catch (const toml::parse_error&) {
    // Not TOML: a bare word such as full_sheet.
  }
  // Parsed as a quoted string, not inserted directly, so the node carries `origin` too.
  try {
    return toml::parse("v = " + toml_basic_string(value), origin);
  } catch (const toml::parse_error& e) {
    throw CaseError(origin + ": " + std::string(e.description()));  // e.g. invalid UTF-8
  }
}

class Override {
 public:
  explicit Override(const std::string& text) : text_(text) {
    const auto eq = text.find('=');
    if (eq == std::string::npos) fail("expected key=value");
    key_ = trim(text.substr(0, eq));
    value_ = trim(text.substr(eq + 1));
    std::size_t start = 0;
    while (true) {
      const auto dot = key_.find('.', start);
      parts_.push_back(key_.substr(start, dot == std::string::npos ? dot : dot - start));
      if (parts_.back().empty()) fail("empty component in key '" + key_ + "'");
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
  }

  void apply(toml::table& root) const {
    toml::table holder = parse_value(value_, "override '" + text_ + "'");
    toml::node& value = *holder.get("v");
    toml::node* node = &root;
    std::string path;  // the key components walked so far, dotted
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const std::string& part = parts_[i];
      const bool last = i + 1 == parts_.size();
      if (toml::table* tbl = node->as_table()) {
        if (last) {
          tbl->insert_or_assign(part, std::move(value));
          return;
        }
        toml::node* child = tbl->get(part);
        if (!child) {
          // An index into an array that is not there at all. More key components after the
          // index mean an array of tables ([[rotor]]), of which the case then has none.
          if (is_index(parts_[i + 1])) {
            if (i + 2 < parts_.size()) missing_element(join(path, part), parts_[i + 1], 0, true);
            fail("'" + join(path, part) + "' is not set, so it has no element " + parts_[i + 1]);
          }
          child = &tbl->insert_or_assign(part, toml::table{}).first->second;
        }
        node = child;
      } else if (toml::array* arr = node->as_array()) {
        if (!is_index(part))
          fail("'" + path + "' is an array: expected an index, not '" + part + "'");
        // More digits than any array could need would overflow std::stoul: out of range.
        const std::size_t index = part.size() > 9 ? arr->size() : std::stoul(part);
        if (index >= arr->size())
          missing_element(path, part, arr->size(), arr->empty() || arr->is_array_of_tables());
        if (last) {
          arr->replace(arr->cbegin() + static_cast<std::ptrdiff_t>(index), std::move(value));
          return;
        }
        node = arr->get(index);
      } else {
        fail("'" + path + "' is a value, not a table");
      }
      path = join(path, part);
    }
  }

 private:
  static std::string join(const std::string& path, const std::string& part) {
    return path.empty() ? part : path + "." + part;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw CaseError("override '" + text_ + "': " + what);
  }

  [[noreturn]] void missing_element(const std::string& array_key, const std::string& index,
                                    std::size_t count, bool of_tables) const {
    if (of_tables) {
      // "rotor 3 does not exist; the case has 1 rotor"
      fail(array_key + " " + index + " does not exist; the case has " + std::to_string(count) +
           " " + array_key + (count == 1 ? "" : "s"));
    }
    fail("index " + index + " is out of range: '" + array_key + "' has " + std::to_string(count) +
         (count == 1 ? " element" : " elements"));
  }

  std::string text_, key_, value_;
  std::vector<std::string> parts_;
};

}  // namespace

std::string toml_basic_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char buf[8];
      const auto code = static_cast<unsigned>(static_cast<unsigned char>(c));
      std::snprintf(buf, sizeof buf, "\\u%04X", code);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

void apply_overrides(toml::table& root, const std::vector<std::string>& overrides) {
  for (const std::string& text : overrides) Override(text).apply(root);
}

}  // namespace dustwake
