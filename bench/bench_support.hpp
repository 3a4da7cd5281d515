// What the benchmarks share: the process's resident memory, for their bytes-per-element figures.
#pragma once
#include <fstream>
#include <string>

namespace tamale::bench {

/// Resident set size of this process [bytes] (/proc/self/status VmRSS; 0 where there is none).
inline double resident_bytes() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kb = 0;
      in >> kb;
      return 1024.0 * kb;
    }
    in.ignore(1 << 16, '\n');
  }
  return 0.0;
}

}  // namespace tamale::bench
