// Ctrl-C for `dustwake run`: the first SIGINT asks the run to stop at the next step (so the
// outputs of what finished are still written); a second one terminates at once, for a run
// stuck in a phase that does not poll (the trim).
#pragma once

namespace dustwake::cli {

/// Installs the SIGINT handler. Call once, before the run starts.
void install_interrupt_handler();

/// True once SIGINT has arrived.
bool interrupt_requested();

}  // namespace dustwake::cli
