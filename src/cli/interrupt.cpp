// SIGINT handling: an atomic flag, set by a handler that does only async-signal-safe work.
#include "cli/interrupt.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>

namespace dustwake::cli {
namespace {

// Only a lock-free atomic may be touched from a signal handler.
static_assert(std::atomic<bool>::is_always_lock_free);
std::atomic<bool> g_interrupted{false};

extern "C" void on_sigint(int) {
  g_interrupted.store(true);
  static const char msg[] =
      "\ndustwake: interrupted; stopping at the next step and writing what finished "
      "(Ctrl-C again to abort)\n";
  if (write(STDERR_FILENO, msg, sizeof msg - 1) < 0) {
    // nothing can be done about a failed write inside a signal handler
  }
}

}  // namespace

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  // SA_RESETHAND: the second Ctrl-C gets the default action (terminate); SA_RESTART: file
  // writes in progress are not cut short by the first.
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
}

bool interrupt_requested() { return g_interrupted.load(); }

}  // namespace dustwake::cli
