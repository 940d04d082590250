// What `dustwake` prints: the one-line description of a case (`check`) and the result table
// at the end of `run`.
#pragma once

#include <ostream>
#include <string>

#include "dustwake/case.hpp"
#include "dustwake/run.hpp"

namespace dustwake::cli {

/// One line: rotors (blades, R, rpm, hub z/R, collective or trim), duration, wake, ground.
std::string describe_case(const Case& c);

/// Per-rotor loads, groundwash, the ground-effect table if any, output directory, wall time.
void print_run_report(std::ostream& os, const Case& c, const RunResult& r,
                      const std::string& out_dir);

}  // namespace dustwake::cli
