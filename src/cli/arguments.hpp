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

enum class Verb { help, version, run, check };

struct Arguments {
  Verb verb = Verb::help;
  std::optional<std::string> case_path;  ///< run: optional (default case), check: required
  std::string out_dir = "dustwake-out";  ///< run --out
  std::vector<std::string> overrides;    ///< --set key=value, in order
};

/// Parses argv[1..] (without the program name). Throws UsageError.
Arguments parse_arguments(const std::vector<std::string>& args);

/// The text of `dustwake --help`.
std::string help_text();

}  // namespace dustwake::cli
