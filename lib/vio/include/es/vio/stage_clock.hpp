#pragma once
// Per-stage timing of the estimator. Stages are measured in the CPU time of the calling thread,
// not wall time: the numerics are single-threaded, and on a shared machine wall time also counts
// the time other processes held the core, which would smear the per-stage table.
#include <time.h>

namespace es::vio {

/// CPU time consumed by the calling thread, in milliseconds.
inline double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

/// Adds the thread CPU time of its scope to `total_ms`.
class StageClock {
 public:
  explicit StageClock(double& total_ms) : total_(total_ms), start_(thread_cpu_ms()) {}
  ~StageClock() { total_ += thread_cpu_ms() - start_; }
  StageClock(const StageClock&) = delete;
  StageClock& operator=(const StageClock&) = delete;

 private:
  double& total_;
  double start_;
};

}  // namespace es::vio
