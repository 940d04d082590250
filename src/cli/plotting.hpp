// `dustwake plot` and `dustwake report`: they run the plotting script (tools/dustwake_plot.py)
// with a Python 3 that has matplotlib. The engine library does not depend on either.
//
// The script is looked for at $DUSTWAKE_PLOT_SCRIPT, then next to the program's install
// prefix (../share/dustwake/tools/dustwake_plot.py from the executable), then in the source
// tree the program was built from, then in the configured install prefix. The interpreter is
// $DUSTWAKE_PYTHON when set, else the first of `python3` (on PATH) and /usr/bin/python3 that
// can import matplotlib.
#pragma once

#include <string>
#include <vector>

namespace dustwake::cli {

/// Exit status when python3 with matplotlib or the script cannot be found.
constexpr int kExitNoPlotTools = 3;

/// Runs the plotting script with `args` (e.g. {"plot", RUN_DIR}) and returns its exit status
/// (0 success, 2 bad input, 3 matplotlib missing). When no interpreter with matplotlib or no
/// script is found, prints what to install or where it looked on stderr and returns
/// kExitNoPlotTools. Checks first that each run directory in `run_dirs` exists (exit 2 with
/// its name otherwise).
int run_plot_script(const std::vector<std::string>& args, const std::vector<std::string>& run_dirs);

}  // namespace dustwake::cli
