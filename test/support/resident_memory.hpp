#pragma once
// This process's resident set size, for tests that a refused input's memory was given back.
#include <unistd.h>

#include <fstream>

namespace glassfuse::test {

inline double resident_mb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

}  // namespace glassfuse::test
