// The dustwake command: `run` a case, `check` a case file, `plot` and `report` a run
// directory, --help, --version.
//
// Exit status: 0 success, 1 run-time failure, 2 invalid case, command line or run directory,
// 3 plotting tools missing (python3 with matplotlib), 130 when a run was stopped by Ctrl-C
// (after writing the outputs of what finished, as shells expect 128 + SIGINT).
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/interrupt.hpp"
#include "cli/plotting.hpp"
#include "cli/progress.hpp"
#include "cli/report.hpp"
#include "cli/spec_table.hpp"
#include "dustwake/case.hpp"
#include "dustwake/run.hpp"
#include "dustwake/version.hpp"
#include "io/atomic_file.hpp"
#include "io/run_writer.hpp"

namespace {

using namespace dustwake;

constexpr int kExitFailure = 1, kExitUsage = 2, kExitInterrupted = 130;

Case load(const cli::Arguments& args) {
  if (args.case_path) return load_case_file(*args.case_path, args.overrides);
  return parse_case(default_case_text(), args.overrides, "<default>");
}

int check(const cli::Arguments& args) {
  const Case c = load(args);
  std::cout << c.source << ": ok\n" << cli::describe_case(c) << "\n";
  return 0;
}

// case.toml in the run directory: the case file's text (or the default case's), headed by
// where it came from and the --set overrides that were applied on top of it.
void write_case_copy(const cli::Arguments& args) {
  std::string text = default_case_text();
  if (args.case_path) {
    std::ifstream in(*args.case_path, std::ios::binary);
    std::ostringstream all;
    all << in.rdbuf();
    text = all.str();
  }
  std::string head = "# The case of this run: " +
                     (args.case_path ? *args.case_path : std::string("<default>")) + "\n";
  if (!args.overrides.empty()) {
    head += "# with these overrides applied on top (dustwake run --set):\n";
    for (const std::string& o : args.overrides) head += "#   " + o + "\n";
  }
  io::write_file_atomically(std::filesystem::path(args.out_dir) / "case.toml", head + "\n" + text);
}

int plot(const cli::Arguments& args) {
  std::vector<std::string> script_args{"plot", args.run_dirs.front()};
  if (args.plot_out) script_args.insert(script_args.end(), {"--out", *args.plot_out});
  return cli::run_plot_script(script_args, args.run_dirs);
}

int report(const cli::Arguments& args) {
  std::vector<std::string> script_args{"report"};
  script_args.insert(script_args.end(), args.run_dirs.begin(), args.run_dirs.end());
  if (args.plot_out) script_args.insert(script_args.end(), {"--out", *args.plot_out});
  return cli::run_plot_script(script_args, args.run_dirs);
}

int run(const cli::Arguments& args) {
  const Case c = load(args);
  std::cout << "dustwake " << DUSTWAKE_VERSION_STRING << ": " << c.source << " -> "
            << args.out_dir << "\n"
            << cli::describe_case(c) << "\n"
            << std::flush;
  cli::install_interrupt_handler();

  // The progress line is made at the first report, when the planned total is known. On a
  // terminal a phase becomes the line's note (a printed line would break the redrawn one);
  // elsewhere each phase also gets a line of its own, so logs show where the time went.
  const bool terminal = cli::stdout_is_terminal();
  std::unique_ptr<cli::Progress> progress;
  std::string phase;
  RunObserver observer;
  observer.on_phase = [&](const std::string& p) {
    phase = p;
    if (!terminal || !progress) std::cout << p << "\n" << std::flush;
  };
  observer.on_progress = [&](double done, double total) {
    if (!progress) progress = std::make_unique<cli::Progress>(std::cout, terminal, total);
    progress->update(done, phase);
  };
  observer.should_stop = [] { return cli::interrupt_requested(); };

  RunResult result = run_case(c, observer);
  if (progress && !result.interrupted) progress->finish();
  progress.reset();  // ends an open terminal line before the report
  // The SPEC 8.2 verdicts are the command's, not the library's; written before summary.json,
  // whose presence means the run's tables are complete.
  if (result.dust && c.output.spec_table)
    io::write_file_atomically(
        std::filesystem::path(args.out_dir) / "spec_8_2.md",
        cli::spec_table_markdown(c, cli::direct_entrainment_statements(c, *result.dust)));
  io::write_run(args.out_dir, c, result);
  write_case_copy(args);
  cli::print_run_report(std::cout, c, result, args.out_dir);
  if (result.interrupted) return kExitInterrupted;
  if (args.plot) {
    cli::Arguments p;
    p.run_dirs = {args.out_dir};
    return plot(p);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const cli::Arguments args =
        cli::parse_arguments(std::vector<std::string>(argv + 1, argv + argc));
    switch (args.verb) {
      case cli::Verb::help:
        std::cout << cli::help_text();
        return 0;
      case cli::Verb::version:
        std::cout << "dustwake " << DUSTWAKE_VERSION_STRING << "\n";
        return 0;
      case cli::Verb::check: return check(args);
      case cli::Verb::run: return run(args);
      case cli::Verb::plot: return plot(args);
      case cli::Verb::report: return report(args);
    }
  } catch (const cli::UsageError& e) {
    std::cerr << "dustwake: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const CaseError& e) {
    std::cerr << "dustwake: error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "dustwake: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitFailure;
}
