#pragma once
// Runs the runs of a plan on N workers, each run in a forked child process so that a crash of one
// run (a signal, an abort) is recorded as a failure with its reason and the sweep goes on.
// Resumable: runs whose result.json exists for their key are skipped. A run being executed is
// held by an flock on its directory's `lock` file, so two sweeps never run the same run at once.
// Killing the sweep at any moment loses no finished run: every record is written atomically.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <ostream>
#include <vector>

#include "es/sweep/plan.hpp"
#include "es/sweep/run.hpp"

namespace es::sweep {

struct Shard {
  std::size_t index = 0;  ///< 0-based, < count
  std::size_t count = 1;
  bool contains(const RunSpec& run) const { return run.index % count == index; }
};

/// Parses "K/N" (0 <= K < N); throws InputError naming the flag.
Shard parse_shard(const std::string& text);

struct ExecuteOptions {
  int jobs = 1;
  Shard shard;
  /// Where progress goes; nullptr for none.
  std::ostream* progress = nullptr;
  /// true: one self-overwriting status line (a terminal); false: one plain line per finished run.
  bool progress_is_terminal = false;
  /// When set, only these runs (plan indices, ascending: a race's round), and the shard takes every
  /// N-th of them (by position in this list), so a round's shards stay balanced.
  const std::vector<std::size_t>* only = nullptr;
};

struct ExecuteSummary {
  std::size_t total = 0;    ///< runs in this shard
  std::size_t skipped = 0;  ///< already finished before this call
  std::size_t ran = 0;      ///< finished by this call
  std::size_t failed = 0;   ///< of all runs in the shard, finished with status "failed"
};

ExecuteSummary execute(const std::filesystem::path& sweep_dir, const Plan& plan, const RunFunction& function,
                       const ExecuteOptions& options = {});

}  // namespace es::sweep
