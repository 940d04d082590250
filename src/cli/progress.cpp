// Implementation of Progress and stdout_is_terminal().
#include "cli/progress.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#ifdef _WIN32
#include <io.h>
#else
#include <unistd.h>
#endif

namespace dustwake::cli {
namespace {

constexpr int kBarWidth = 20;
constexpr double kPlainFractionStep = 0.1;   // plain mode: a line per 10 % ...
constexpr double kPlainIntervalS = 10.0;     // ... or per 10 s, whichever comes first
constexpr double kTerminalIntervalS = 0.1;   // terminal redraws at most ~10 per second

std::string fixed2(double v) {
  char buf[64];
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2);
  return std::string(buf, res.ptr);
#else
  const int n = std::snprintf(buf, sizeof buf, "%.2f", v);
  return std::string(buf, static_cast<std::size_t>(n));
#endif
}

/// m:ss, or h:mm:ss from one hour on.
std::string clock_format(double seconds) {
  const long long s = std::llround(std::max(0.0, seconds));
  const long long h = s / 3600, m = (s % 3600) / 60, sec = s % 60;
  char buf[48];
  if (h > 0) {
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", h, m, sec);
  } else {
    std::snprintf(buf, sizeof buf, "%lld:%02lld", m, sec);
  }
  return buf;
}

/// Remaining wall time, or a negative value while it cannot be estimated yet.
double eta_seconds(double fraction, double elapsed_s) {
  if (fraction <= 0.0 || elapsed_s <= 0.0) return -1.0;
  return elapsed_s * (1.0 - fraction) / fraction;
}

int whole_percent(double fraction) {
  // floor, so that 100 % is shown only when the run is really complete
  return static_cast<int>(std::floor(fraction * 100.0 + 1e-9));
}

}  // namespace

Progress::Progress(std::ostream& os, bool terminal, double total, Now now)
    : os_(os), terminal_(terminal), total_(total), now_(std::move(now)) {
  if (!std::isfinite(total) || total <= 0.0) {
    throw std::invalid_argument("Progress: total must be finite and > 0, got " + fixed2(total));
  }
  start_ = this->now();
  last_print_ = start_;
}

Progress::~Progress() {
  if (terminal_ && drawn_ && !finished_) {
    try {
      os_ << '\n' << std::flush;
    } catch (...) {
      // a destructor must not throw; losing a newline is harmless
    }
  }
}

Progress::Clock::time_point Progress::now() const { return now_ ? now_() : Clock::now(); }

void Progress::update(double done, const std::string& note) {
  if (finished_) return;
  const double d = std::isfinite(done) ? std::clamp(done, 0.0, total_) : last_done_;
  last_done_ = d;
  const double fraction = d / total_;
  const Clock::time_point t = now();
  const double since_print_s = std::chrono::duration<double>(t - last_print_).count();
  const double elapsed_s = std::chrono::duration<double>(t - start_).count();

  if (terminal_) {
    const int percent = whole_percent(fraction);
    if (drawn_ && percent == last_percent_ && since_print_s < kTerminalIntervalS) return;
    last_percent_ = percent;
    last_print_ = t;
    draw_terminal(fraction, d, elapsed_s, note);
  } else {
    // The small tolerance keeps steps like 0.1 + 0.2 from just missing the 10 % mark.
    if (fraction < last_printed_fraction_ + kPlainFractionStep - 1e-9 &&
        since_print_s < kPlainIntervalS) {
      return;
    }
    last_printed_fraction_ = fraction;
    last_print_ = t;
    print_plain(fraction, d, elapsed_s, note, false);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  const double elapsed_s = std::chrono::duration<double>(now() - start_).count();
  if (terminal_) {
    draw_terminal(1.0, total_, elapsed_s, "");
    os_ << '\n' << std::flush;
  } else {
    print_plain(1.0, total_, elapsed_s, "", true);
  }
}

void Progress::draw_terminal(double fraction, double done, double elapsed_s,
                             const std::string& note) {
  const int filled =
      std::clamp(static_cast<int>(std::floor(fraction * kBarWidth + 1e-9)), 0, kBarWidth);
  std::string line = "[";
  line.append(static_cast<std::size_t>(filled), '#');
  line.append(static_cast<std::size_t>(kBarWidth - filled), '.');
  line += "] " + std::to_string(whole_percent(fraction)) + "%  t=" + fixed2(done) + "/" +
          fixed2(total_) + " s  ";
  if (finished_) {
    line += "elapsed " + clock_format(elapsed_s);
  } else {
    const double eta = eta_seconds(fraction, elapsed_s);
    line += "ETA " + (eta >= 0.0 ? clock_format(eta) : std::string("--:--"));
  }
  if (!note.empty()) line += "  " + note;

  // '\r' returns to column 0; spaces then erase what a longer previous line left behind.
  const std::size_t width = line.size();
  if (width < last_width_) line.append(last_width_ - width, ' ');
  last_width_ = width;
  os_ << '\r' << line << std::flush;
  drawn_ = true;
}

void Progress::print_plain(double fraction, double done, double elapsed_s,
                           const std::string& note, bool final_line) {
  std::string line = "progress " + std::to_string(whole_percent(fraction)) + "% t=" +
                     fixed2(done) + "/" + fixed2(total_) + " s elapsed " +
                     std::to_string(std::llround(elapsed_s)) + " s";
  if (final_line) {
    line += " done";
  } else {
    const double eta = eta_seconds(fraction, elapsed_s);
    line += eta >= 0.0 ? " ETA " + std::to_string(std::llround(eta)) + " s" : " ETA unknown";
  }
  if (!note.empty()) line += " " + note;
  // Flushed so that a log tail shows the line now, not when the buffer fills.
  os_ << line << '\n' << std::flush;
}

bool stdout_is_terminal() {
#ifdef _WIN32
  return _isatty(_fileno(stdout)) != 0;
#else
  return isatty(fileno(stdout)) != 0;
#endif
}

}  // namespace dustwake::cli
