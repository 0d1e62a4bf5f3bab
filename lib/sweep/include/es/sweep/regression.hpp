#pragma once
// The CI regression gate. A suite directory (results/regression/) holds
//   suite.yaml       a grid: a few short es-sim sequences with fixed settings
//   tolerances.yaml  per metric: {absolute: A, relative: R}; a cell regresses when its median over
//                    the suite's draws exceeds the top of the baseline's interval of the median,
//                    high + max(A, R * high), or when a draw fails
//   baseline.json    per cell label ("<sequence>" plus "key=value" for swept settings), per metric
//                    {median, low, high, draws}: the median over the draws and its 95 % interval
//                    (statistics.hpp); a plain number (a baseline of one draw) is all three
// The gate runs the suite (its grid says draws: 3: one run is one draw of a chaotic process, and a
// gate on one draw either flaps or needs a tolerance that hides real regressions) through the
// cached sweep machinery and compares. Rewriting the baseline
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
  TextTable table;       ///< run, metric, baseline "median [low, high]", value (median), limit, verdict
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
