// The process's peak resident memory, for the run summary (bombardment runs are judged by it).
#pragma once

#include <fstream>
#include <string>

namespace dustwake::sim {

/// VmHWM of /proc/self/status in MiB (Linux); 0 where it cannot be read.
inline double peak_resident_memory_mib() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kib = 0.0;
      status >> kib;
      return kib / 1024.0;
    }
    std::getline(status, key);
  }
  return 0.0;
}

}  // namespace dustwake::sim
