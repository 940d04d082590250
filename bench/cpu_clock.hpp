// Timing for the benchmarks on a shared machine: CPU seconds of the whole process (all
// threads). The wall clock also counts the time other processes had our cores; a rate per
// CPU second (times the thread count) is what the code does on a core it has. Ratios of two
// such times measured in one run are what bench/README.md reports.
#pragma once

#include <time.h>

namespace dustwake::bench {

inline double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace dustwake::bench
