#pragma once
// One run of a sweep: the per-run work ("accumulate, estimate, evaluate") sits behind RunFunction,
// so the sweep machinery is tested with a fake and the real pipeline is plugged in by the tool.
// A run's directory holds settings.yaml, trajectory.txt (TUM), eval.json, log.txt and, written
// last and atomically, result.json: a directory without result.json is not a finished run.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "es/core/types.hpp"
#include "es/sweep/plan.hpp"

namespace es::sweep {

struct RunOutcome {
  bool ok = false;
  std::string reason;                     ///< why it failed (no initialization, divergence, missing data)
  std::map<std::string, double> metrics;  ///< e.g. mean_position_error_pct, mean_yaw_error_deg_per_m
  Trajectory trajectory;                  ///< written as trajectory.txt when not empty
  nlohmann::json evaluation;              ///< written as eval.json when not null
};

struct RunContext {
  std::filesystem::path run_dir;
  std::ostream& log;  ///< the run's log.txt
};

using RunFunction = std::function<RunOutcome(const RunSpec&, RunContext&)>;

/// A run function and the name plans record it by, so results of one runner are never taken for
/// another's (the name is part of every run key).
struct Runner {
  std::string name;
  RunFunction function;
};

/// What result.json holds.
struct RunRecord {
  std::string key;
  std::string id;
  std::string status;  ///< "ok", "failed", or (not from a file) "missing"
  std::string reason;
  std::map<std::string, double> metrics;
  double wall_s = 0;
};

nlohmann::json to_json(const RunRecord& record);
/// result.json of `dir` if it exists and belongs to `key` (a stale record of other inputs does not count).
std::optional<RunRecord> read_record(const std::filesystem::path& dir, const std::string& key);
void write_record(const std::filesystem::path& dir, const RunRecord& record);

/// Runs `run` in this process into `dir`: settings.yaml first, then the function's outputs, then
/// result.json. Exceptions from the function become failed records with their message.
RunRecord run_one(const RunSpec& run, const std::filesystem::path& dir, const RunFunction& function);

}  // namespace es::sweep
