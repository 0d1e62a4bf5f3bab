#pragma once
// Running a planned sweep to its end: without racing, every run; with racing (cells.hpp), round by
// round, each round the runs the finished records call for. Both are resumable and kill-safe: a
// round is an ordinary set of runs, and which runs it holds follows from the records alone.
#include <filesystem>

#include "es/sweep/cells.hpp"
#include "es/sweep/executor.hpp"

namespace es::sweep {

struct SweepProgress {
  std::size_t rounds = 0;  ///< rounds (or, without racing, the one pass) executed by this call
  std::size_t ran = 0;     ///< runs finished by this call
  std::size_t failed = 0;  ///< of all finished runs, status failed
  SweepAnalysis analysis;  ///< where the sweep stands at the end
};

/// The next round of a race (or every unfinished run of a sweep), shard by shard: what
/// `es-sweep run DIR --shard K/N` executes. Returns the round's summary.
ExecuteSummary execute_round(const std::filesystem::path& sweep_dir, const Plan& plan, const RunFunction& function,
                             const ExecuteOptions& options);

/// Rounds until nothing is pending (options.shard is ignored: this process runs every round whole).
SweepProgress execute_sweep(const std::filesystem::path& sweep_dir, const Plan& plan, const RunFunction& function,
                            ExecuteOptions options);

}  // namespace es::sweep
