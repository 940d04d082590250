// Finding and running the plotting script (see plotting.hpp).
#include "cli/plotting.hpp"

#include <spawn.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <system_error>

extern char** environ;

namespace dustwake::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kExitUsage = 2;
constexpr const char* kScript = "dustwake_plot.py";

// Runs argv (argv[0] looked up on PATH) and returns its exit status; 127 when it cannot be
// started, 128 + n when killed by signal n. With `quiet` its output goes to /dev/null.
int spawn(const std::vector<std::string>& argv, bool quiet) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  }
  std::cout.flush();
  std::cerr.flush();
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

std::optional<std::string> find_python(std::vector<std::string>& tried) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("DUSTWAKE_PYTHON"); env && *env) candidates = {env};
  else candidates = {"python3", "/usr/bin/python3"};
  for (const std::string& p : candidates) {
    tried.push_back(p);
    if (spawn({p, "-c", "import matplotlib; import numpy"}, true) == 0) return p;
  }
  return std::nullopt;
}

std::optional<std::string> find_script(std::vector<std::string>& tried) {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("DUSTWAKE_PLOT_SCRIPT"); env && *env) {
    candidates = {env};
  } else {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "dustwake" /
                                  "tools" / kScript);
#ifdef DUSTWAKE_SOURCE_DIR
    candidates.push_back(fs::path(DUSTWAKE_SOURCE_DIR) / "tools" / kScript);
#endif
#ifdef DUSTWAKE_INSTALL_DATADIR
    candidates.push_back(fs::path(DUSTWAKE_INSTALL_DATADIR) / "dustwake" / "tools" / kScript);
#endif
  }
  for (const fs::path& p : candidates) {
    tried.push_back(p.string());
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return std::nullopt;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

int run_plot_script(const std::vector<std::string>& args, const std::vector<std::string>& run_dirs) {
  for (const std::string& d : run_dirs) {
    std::error_code ec;
    if (!fs::exists(d, ec)) {
      std::cerr << "dustwake: error: run directory '" << d << "' does not exist\n";
      return kExitUsage;
    }
    if (!fs::is_directory(d, ec)) {
      std::cerr << "dustwake: error: '" << d << "' is not a directory (expected a run directory)\n";
      return kExitUsage;
    }
  }
  std::vector<std::string> tried;
  const std::optional<std::string> python = find_python(tried);
  if (!python) {
    std::cerr << "dustwake: error: plotting needs python3 with matplotlib and numpy, and none "
                 "was found (tried "
              << joined(tried) << "); install it with: apt-get install python3-matplotlib\n";
    return kExitNoPlotTools;
  }
  tried.clear();
  const std::optional<std::string> script = find_script(tried);
  if (!script) {
    std::cerr << "dustwake: error: the plotting script " << kScript << " was not found (looked "
              << "at " << joined(tried) << "); set DUSTWAKE_PLOT_SCRIPT to its path\n";
    return kExitNoPlotTools;
  }
  std::vector<std::string> argv{*python, *script};
  argv.insert(argv.end(), args.begin(), args.end());
  const int status = spawn(argv, false);
  if (status == 127) {
    std::cerr << "dustwake: error: could not start " << *python << "\n";
    return kExitNoPlotTools;
  }
  return status;
}

}  // namespace dustwake::cli
