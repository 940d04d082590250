// CSV tables of numbers (time histories: thrust, inflow, dust mass aloft, ...).
//
// One header line of column names, then one line per row, comma separated, '\n' line
// ends. Values use 9 significant digits (%.9g): enough for any physical output while
// keeping files small; summary.json carries full precision where it matters.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace dustwake::io {

class CsvTable {
 public:
  /// Column names; throws std::invalid_argument if there are none. Names containing a
  /// comma, quote or line break are quoted per RFC 4180.
  explicit CsvTable(std::vector<std::string> columns);

  /// Appends one row; throws std::invalid_argument naming the expected and the given number
  /// of values if it does not match the number of columns. Non-finite values are written
  /// as nan / inf / -inf (which numpy and pandas read back).
  void add_row(const std::vector<double>& values);

  const std::vector<std::string>& columns() const noexcept { return columns_; }
  std::size_t rows() const noexcept { return rows_; }

  /// The whole table: header line then rows, each ending in '\n'.
  std::string str() const;

 private:
  std::vector<std::string> columns_;
  std::string header_;
  std::string body_;  // rows are formatted on add_row so str() is cheap and memory is compact
  std::size_t rows_ = 0;
};

}  // namespace dustwake::io
