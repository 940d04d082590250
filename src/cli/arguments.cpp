// Command-line parsing for `dustwake` (see arguments.hpp and help_text() for the syntax).
#include "cli/arguments.hpp"

#include <algorithm>

#include "case/nearest_name.hpp"

namespace dustwake::cli {
namespace {

// A suggestion further than this many edits away is more confusing than helpful.
constexpr std::size_t kMaxSuggestionDistance = 3;

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string near = nearest_name(word, candidates);
  if (near.empty() || levenshtein(word, near) > kMaxSuggestionDistance) return "";
  return near;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Reads the value of option `name` given either as "--name=value" or as the next argument.
std::string option_value(const std::vector<std::string>& args, std::size_t& i,
                         const std::string& name) {
  const std::string& a = args[i];
  if (a.size() > name.size() && a.compare(0, name.size() + 1, name + "=") == 0)
    return a.substr(name.size() + 1);
  if (i + 1 >= args.size()) throw UsageError(name + " needs a value");
  return args[++i];
}

Verb parse_verb(const std::string& word) {
  if (word == "run") return Verb::run;
  if (word == "check") return Verb::check;
  if (word == "plot") return Verb::plot;
  if (word == "report") return Verb::report;
  if (word == "help" || word == "--help" || word == "-h") return Verb::help;
  if (word == "version" || word == "--version" || word == "-V") return Verb::version;
  if (ends_with(word, ".toml"))
    throw UsageError("unknown command '" + word + "'; did you mean 'dustwake run " + word + "'?");
  const std::string near =
      suggestion(word, {"run", "check", "plot", "report", "help", "version", "--help",
                        "--version"});
  throw UsageError("unknown command '" + word + "'" +
                   (near.empty() ? std::string("; the commands are run, check, plot and report")
                                 : "; did you mean '" + near + "'?") +
                   " (see 'dustwake --help')");
}

}  // namespace

Arguments parse_arguments(const std::vector<std::string>& args) {
  if (args.empty()) throw UsageError("no command given; see 'dustwake --help'");
  Arguments out;
  out.verb = parse_verb(args[0]);
  if (out.verb == Verb::help || out.verb == Verb::version) {
    if (args.size() > 1) throw UsageError("unexpected argument '" + args[1] + "'");
    return out;
  }
  const bool run = out.verb == Verb::run;
  const bool plotting = out.verb == Verb::plot || out.verb == Verb::report;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      out.verb = Verb::help;
      return out;
    }
    if (plotting) {
      if (a == "--out" || a == "-o" || a.rfind("--out=", 0) == 0) {
        out.plot_out = option_value(args, i, a == "-o" ? "-o" : "--out");
        if (out.plot_out->empty()) throw UsageError("--out needs a path");
      } else if (a.size() > 1 && a[0] == '-') {
        const std::string near = suggestion(a.substr(0, a.find('=')), {"--out", "--help"});
        throw UsageError("unknown option '" + a + "' for '" + args[0] + "'" +
                         (near.empty() ? std::string() : "; did you mean '" + near + "'?"));
      } else {
        out.run_dirs.push_back(a);
      }
      continue;
    }
    if (run && a == "--plot") {
      out.plot = true;
    } else if (run && (a == "--out" || a == "-o" || a.rfind("--out=", 0) == 0)) {
      out.out_dir = option_value(args, i, a == "-o" ? "-o" : "--out");
      if (out.out_dir.empty()) throw UsageError("--out needs a directory");
    } else if (a == "--set" || a.rfind("--set=", 0) == 0) {
      const std::string kv = option_value(args, i, "--set");
      if (kv.find('=') == std::string::npos || kv.front() == '=')
        throw UsageError("--set expects KEY=VALUE (e.g. rotor.0.rpm=400), got '" + kv + "'");
      out.overrides.push_back(kv);
    } else if (a.size() > 1 && a[0] == '-') {
      const std::vector<std::string> options =
          run ? std::vector<std::string>{"--out", "--set", "--plot", "--help"}
              : std::vector<std::string>{"--set", "--help"};
      const std::string near = suggestion(a.substr(0, a.find('=')), options);
      throw UsageError("unknown option '" + a + "' for '" + args[0] + "'" +
                       (near.empty() ? std::string() : "; did you mean '" + near + "'?"));
    } else if (out.case_path) {
      throw UsageError("more than one case file given ('" + *out.case_path + "' and '" + a + "')");
    } else {
      out.case_path = a;
    }
  }
  if (out.verb == Verb::plot && out.run_dirs.size() != 1)
    throw UsageError(out.run_dirs.empty()
                         ? "'plot' needs a run directory: dustwake plot RUN_DIR"
                         : "'plot' takes one run directory (got " +
                               std::to_string(out.run_dirs.size()) + "); 'report' takes several");
  if (out.verb == Verb::report && out.run_dirs.empty())
    throw UsageError("'report' needs a run directory: dustwake report RUN_DIR [RUN_DIR ...]");
  if (out.verb == Verb::check && !out.case_path)
    throw UsageError("'check' needs a case file: dustwake check CASE.toml");
  return out;
}

std::string help_text() {
  return R"(dustwake - helicopter brownout: free-vortex wake of rotors in ground effect

Usage:
  dustwake run [CASE.toml] [--out DIR] [--set KEY=VALUE ...] [--plot]
  dustwake check CASE.toml [--set KEY=VALUE ...]
  dustwake plot RUN_DIR [--out FIGURE_DIR]
  dustwake report RUN_DIR [RUN_DIR ...] [--out FILE.html]
  dustwake --help | --version

Commands:
  run     Trim out of ground effect, run the case with the collective held, average the
          groundwash, and (with [ground_effect]) sweep the hub height. Without CASE.toml
          the built-in Bo105 hover case at z/R = 1 is run. Writes summary.json,
          history.csv, groundwash.csv, radial_velocity.csv and wake.vtp into DIR.
  check   Validate a case file and describe it in one line.
  plot    Write PNG figures of a run directory into RUN_DIR/figures (wake, groundwash,
          radial profiles, dust cloud, histograms, histories, trajectories, pilot's
          views); figures whose input files are absent are skipped and listed.
  report  Write one self-contained HTML page (default RUN_DIR/report.html of the first
          run): the case, the summary numbers, the SPEC 8.2 statements for the paper's
          reference cases, and the figures.
  plot and report need python3 with matplotlib (apt-get install python3-matplotlib).

Options:
  -o, --out DIR       output directory (default: dustwake-out); for plot the figure
                      directory, for report the HTML file
  --plot              run: plot the outputs when the run has finished
  --set KEY=VALUE     override a case value before validation, VALUE in TOML syntax,
                      e.g. --set run.duration_s=1.5 --set rotor.0.hub_m=[0,0,9.8]
  -h, --help          show this help
  -V, --version       show the version

Ctrl-C stops a run at the next step and still writes what finished (exit status 130).
Exit status: 0 success, 1 run-time failure, 2 invalid case, command line or run
directory, 3 plotting tools missing (python3 with matplotlib).
)";
}

}  // namespace dustwake::cli
