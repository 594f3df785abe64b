// The CPU time the process has used, all its threads together (ms). Stage timings report
// it beside the wall-clock time: on a shared machine a stage waiting for the CPU reads
// long on the wall clock and the same on this one.
#pragma once

#include <time.h>

namespace cellplan::detail {

inline double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

}  // namespace cellplan::detail
