// The command line of `dustwake`: verbs, options and their errors (no side effects here, so
// that main() only dispatches).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dustwake::cli {

/// A malformed command line; main() prints it as "dustwake: error: ..." and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Verb { help, version, run, check, plot, report };

struct Arguments {
  Verb verb = Verb::help;
  std::optional<std::string> case_path;  ///< run: optional (default case), check: required
  std::string out_dir = "dustwake-out";  ///< run --out
  std::vector<std::string> overrides;    ///< --set key=value, in order
  bool plot = false;                     ///< run --plot: plot the run's outputs afterwards
  std::vector<std::string> run_dirs;     ///< plot: exactly one, report: one or more
  /// plot --out: the figure directory (default RUN_DIR/figures); report --out: the HTML file
  /// (default RUN_DIR/report.html of the first run directory)
  std::optional<std::string> plot_out;
};

/// Parses argv[1..] (without the program name). Throws UsageError.
Arguments parse_arguments(const std::vector<std::string>& args);

/// The text of `dustwake --help`.
std::string help_text();

}  // namespace dustwake::cli
