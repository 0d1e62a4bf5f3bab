#pragma once
// The CI regression gate. A suite directory (results/regression/) holds
//   suite.yaml       a grid: a few short es-sim sequences with fixed settings
//   tolerances.yaml  per metric: {absolute: A, relative: R}; a value regresses when it exceeds
//                    baseline + max(A, R * baseline), or when a run fails that the baseline had
//   baseline.json    per run label ("<sequence>" plus "key=value" for swept settings), the metrics
// The gate runs the suite through the cached sweep machinery and compares. Rewriting the baseline
// happens only when asked (update_baseline), never as a side effect of a check.
#include <filesystem>
#include <string>
#include <vector>

#include "es/io/catalog.hpp"
#include "es/sweep/executor.hpp"
#include "es/sweep/run.hpp"
#include "es/sweep/table.hpp"

namespace es::sweep {

struct RegressionOptions {
  std::filesystem::path suite_dir;
  std::filesystem::path work_dir;           ///< where the suite's runs are kept (a sweep directory)
  std::vector<std::string> overrides;       ///< "accumulator.event_contribution=0.01": over the suite's base
  bool update_baseline = false;
  ExecuteOptions execute;
};

struct RegressionReport {
  TextTable table;       ///< run, metric, baseline, value, limit, verdict
  bool regressed = false;
  bool baseline_written = false;
  std::size_t runs = 0;
};

/// "key=value" applied over a grid YAML root's base section (validated as the grid is parsed).
void apply_override(YAML::Node& grid_root, const std::string& assignment);

/// Runs the suite and compares it with the baseline (or writes the baseline).
RegressionReport run_regression(const RegressionOptions& options, const io::Catalog& catalog,
                                const Runner& runner);

}  // namespace es::sweep
