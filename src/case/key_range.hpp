// The allowed values of a numeric case key: an interval whose ends may be open or infinite,
// and the text that completes "must be ..." in an error message.
#pragma once

#include <limits>
#include <sstream>
#include <string>
#include <utility>

namespace dustwake::key_range {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// %g style: 1e5 -> 100000, 1e-10 -> 1e-10.
inline std::string format_number(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;
  std::string note;  ///< why the range is what it is, where that is not obvious

  bool contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }

  /// Completes "must be ...": "in (0, 100000]", ">= 0", "< 5".
  std::string describe() const {
    std::string s;
    if (hi == kInf) {
      s = (lo_open ? "> " : ">= ") + format_number(lo);
    } else if (lo == -kInf) {
      s = (hi_open ? "< " : "<= ") + format_number(hi);
    } else {
      s = std::string("in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " +
          format_number(hi) + (hi_open ? ")" : "]");
    }
    return note.empty() ? s : s + " (" + note + ")";
  }
};

inline Range closed(double lo, double hi) { return {lo, hi, false, false, {}}; }     // [lo, hi]
inline Range left_open(double lo, double hi) { return {lo, hi, true, false, {}}; }   // (lo, hi]
inline Range right_open(double lo, double hi) { return {lo, hi, false, true, {}}; }  // [lo, hi)
inline Range open_interval(double lo, double hi) { return {lo, hi, true, true, {}}; }  // (lo, hi)
inline Range any_finite() { return {}; }
inline Range with_note(Range r, std::string note) {
  r.note = std::move(note);
  return r;
}

}  // namespace dustwake::key_range
