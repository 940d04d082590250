// The dustwake command: `run` a case, `check` a case file, --help, --version.
//
// Exit status: 0 success, 1 run-time failure, 2 invalid case or command line, 130 when a
// run was stopped by Ctrl-C (after writing the outputs of what finished, as shells expect
// 128 + SIGINT).
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/arguments.hpp"
#include "cli/interrupt.hpp"
#include "cli/report.hpp"
#include "dustwake/case.hpp"
#include "dustwake/run.hpp"
#include "dustwake/version.hpp"
#include "io/progress.hpp"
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
  const bool terminal = io::stdout_is_terminal();
  std::unique_ptr<io::Progress> progress;
  std::string phase;
  RunObserver observer;
  observer.on_phase = [&](const std::string& p) {
    phase = p;
    if (!terminal || !progress) std::cout << p << "\n" << std::flush;
  };
  observer.on_progress = [&](double done, double total) {
    if (!progress) progress = std::make_unique<io::Progress>(std::cout, terminal, total);
    progress->update(done, phase);
  };
  observer.should_stop = [] { return cli::interrupt_requested(); };

  RunResult result = run_case(c, observer);
  if (progress && !result.interrupted) progress->finish();
  progress.reset();  // ends an open terminal line before the report
  io::write_run(args.out_dir, c, result);
  cli::print_run_report(std::cout, c, result, args.out_dir);
  return result.interrupted ? kExitInterrupted : 0;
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
