#pragma once
// Timing for the benchmark programs: the best of N runs by wall clock and by CPU time. The CPU
// time of these single-threaded programs is what one core costs, even on a machine shared with
// other jobs, so every benchmark prints both.
#include <time.h>

#include <algorithm>
#include <chrono>

namespace es::bench {

struct Timing {
  double wall_s = 1e300;
  double cpu_s = 1e300;
};

inline double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// CPU time of the process, user and system, in seconds.
inline double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Runs `body` `repeats` times; the fastest wall and the fastest CPU time, each on its own.
template <typename Body>
Timing best_of(int repeats, Body&& body) {
  Timing best;
  for (int r = 0; r < repeats; ++r) {
    const double cpu_begin = cpu_seconds();
    const double wall_begin = wall_seconds();
    body();
    best.wall_s = std::min(best.wall_s, wall_seconds() - wall_begin);
    best.cpu_s = std::min(best.cpu_s, cpu_seconds() - cpu_begin);
  }
  return best;
}

}  // namespace es::bench
