// Implementation of CsvTable.
#include "io/csv_writer.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace dustwake::io {
namespace {

std::string csv_field(const std::string& name) {
  if (name.find_first_of(",\"\r\n") == std::string::npos) return name;
  std::string out = "\"";
  for (char c : name) {
    if (c == '"') out += '"';  // RFC 4180: a quote inside a quoted field is doubled
    out += c;
  }
  out += '"';
  return out;
}

void append_value(std::string& out, double v) {
  // Spelled out rather than left to the formatter so the output does not depend on the
  // platform's spelling ("-nan", "1.#INF", ...).
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[48];
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  // Same digits as printf("%.9g"), but immune to a non-"C" LC_NUMERIC (decimal comma).
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
  out.append(buf, res.ptr);
#else
  const int n = std::snprintf(buf, sizeof buf, "%.9g", v);
  out.append(buf, static_cast<std::size_t>(n));
#endif
}

}  // namespace

CsvTable::CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("CsvTable: at least one column is required");
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i > 0) header_ += ',';
    header_ += csv_field(columns_[i]);
  }
  header_ += '\n';
}

void CsvTable::add_row(const std::vector<double>& values) {
  if (values.size() != columns_.size()) {
    throw std::invalid_argument("CsvTable::add_row: expected " + std::to_string(columns_.size()) +
                                " values (one per column), got " +
                                std::to_string(values.size()));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) body_ += ',';
    append_value(body_, values[i]);
  }
  body_ += '\n';
  ++rows_;
}

std::string CsvTable::str() const { return header_ + body_; }

}  // namespace dustwake::io
