// Progress reporting for the command-line program.
//
// On a terminal: one line redrawn in place with '\r',
//   [#########...........] 42%  t=1.26/3.00 s  ETA 0:37
// Elsewhere (log file, batch job, pipe): plain lines, at most one per 10 % of progress or
// per 10 s of wall time, so logs stay short but a stalled run is still visible:
//   progress 40% t=1.20/3.00 s elapsed 12 s ETA 18 s
// The ETA extrapolates the wall time elapsed since construction linearly in the fraction
// done (simulated time / total simulated time).
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <ostream>
#include <string>

namespace dustwake::cli {

class Progress {
 public:
  using Clock = std::chrono::steady_clock;
  /// Source of the current time; replaceable so tests need not sleep.
  using Now = std::function<Clock::time_point()>;

  /// `total` is the simulated duration (s) that corresponds to 100 %; it must be finite and
  /// > 0 (std::invalid_argument otherwise). Nothing is printed until the first update().
  Progress(std::ostream& os, bool terminal, double total, Now now = {});
  /// On a terminal, ends a line left open by an unfinished run so that a following error
  /// message starts on a fresh line.
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Reports that `done` of `total` has been simulated (clamped to [0, total]). `note` is
  /// appended to the line (e.g. "dust 1.2 kg aloft"). Cheap to call every step: terminal
  /// redraws are limited to about 10 per second (or when the whole percent changes).
  void update(double done, const std::string& note = "");
  /// Prints the final 100 % state (terminal: and ends the line). Later calls do nothing.
  void finish();

 private:
  Clock::time_point now() const;
  void draw_terminal(double fraction, double done, double elapsed_s, const std::string& note);
  void print_plain(double fraction, double done, double elapsed_s, const std::string& note,
                   bool final_line);

  std::ostream& os_;
  bool terminal_;
  double total_;
  Now now_;
  Clock::time_point start_;
  Clock::time_point last_print_;
  double last_done_ = 0.0;
  double last_printed_fraction_ = 0.0;
  int last_percent_ = -1;
  std::size_t last_width_ = 0;  // of the terminal line, to blank out leftovers of a longer one
  bool drawn_ = false;
  bool finished_ = false;
};

/// True when standard output is an interactive terminal (isatty), i.e. when a redrawn
/// progress line is appropriate.
bool stdout_is_terminal();

}  // namespace dustwake::cli
