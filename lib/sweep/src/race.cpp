#include "es/sweep/race.hpp"

#include <algorithm>

namespace es::sweep {

ExecuteSummary execute_round(const std::filesystem::path& sweep_dir, const Plan& plan, const RunFunction& function,
                             const ExecuteOptions& options) {
  if (plan.race == RaceMode::off) return execute(sweep_dir, plan, function, options);
  const SweepAnalysis analysis = analyze(collect(sweep_dir, plan), 0.05, false);
  ExecuteOptions round = options;
  round.only = &analysis.pending;
  return execute(sweep_dir, plan, function, round);
}

SweepProgress execute_sweep(const std::filesystem::path& sweep_dir, const Plan& plan, const RunFunction& function,
                            ExecuteOptions options) {
  options.shard = Shard{};
  SweepProgress progress;
  while (true) {
    progress.analysis = analyze(collect(sweep_dir, plan), 0.05, false);
    if (progress.analysis.pending.empty()) break;
    ExecuteOptions round = options;
    round.only = &progress.analysis.pending;
    const ExecuteSummary summary = execute(sweep_dir, plan, function, round);
    ++progress.rounds;
    progress.ran += summary.ran;
    // A round whose runs all stay unfinished (held by a crashed recorder) would loop: stop.
    if (summary.ran == 0 && summary.skipped == 0) break;
  }
  const Results results = collect(sweep_dir, plan);
  progress.failed = results.failed();
  return progress;
}

}  // namespace es::sweep
