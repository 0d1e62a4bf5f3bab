#include <gtest/gtest.h>

#include "es/core/error.hpp"
#include "es/sweep/fake_run.hpp"
#include "es/sweep/regression.hpp"
#include "sweep_fixture.hpp"

namespace es::sweep {
namespace {

using namespace testing_support;

RegressionOptions suite(const std::string& name, const std::string& extra = "") {
  const std::filesystem::path dir = fresh_dir(name);
  write_text(dir / "suite" / "suite.yaml",
             "sequences: [poster_6dof, shapes_6dof]\nsource: data\ndata_root: /nonexistent\n"
             "base: {accumulator: {event_contribution: 0.2, event_window_size: 10000}}\n" + extra);
  write_text(dir / "suite" / "tolerances.yaml",
             "mean_position_error_pct: {absolute: 0.02, relative: 0.1}\nmean_yaw_error_deg_per_m: {absolute: 0.01}\n");
  RegressionOptions options;
  options.suite_dir = dir / "suite";
  options.work_dir = dir / "work";
  return options;
}

const Runner kFake{"fake", fake_run};

TEST(Regression, NoBaselineIsAnInputErrorAndUpdatingIsExplicit) {
  RegressionOptions options = suite("regress_update");
  EXPECT_THROW(run_regression(options, catalog(), kFake), InputError);
  EXPECT_FALSE(std::filesystem::exists(options.suite_dir / "baseline.json"));
  options.update_baseline = true;
  const RegressionReport written = run_regression(options, catalog(), kFake);
  EXPECT_TRUE(written.baseline_written);
  EXPECT_FALSE(written.regressed);
  options.update_baseline = false;
  const RegressionReport again = run_regression(options, catalog(), kFake);
  EXPECT_FALSE(again.baseline_written);
  EXPECT_FALSE(again.regressed);
  EXPECT_EQ(again.table.rows.size(), 4u);  // 2 runs x 2 metrics
}

TEST(Regression, AWrongEventContributionFailsTheGate) {
  RegressionOptions options = suite("regress_degrade");
  options.update_baseline = true;
  run_regression(options, catalog(), kFake);
  options.update_baseline = false;
  options.overrides = {"accumulator.event_contribution=0.01"};
  const RegressionReport report = run_regression(options, catalog(), kFake);
  EXPECT_TRUE(report.regressed);
  EXPECT_EQ(report.table.rows[0][5], "REGRESSION");
  // A failed run is a regression too.
  options.overrides = {"accumulator.event_contribution=0.95"};  // the fake cannot initialize with it
  const RegressionReport failed = run_regression(options, catalog(), kFake);
  EXPECT_TRUE(failed.regressed);
  EXPECT_NE(failed.table.rows[0][5].find("failed: no initialization"), std::string::npos) << failed.table.rows[0][5];
}

TEST(Regression, OverDrawsTheGateComparesMediansWithTheBaselinesInterval) {
  // Three noisy draws per twin: the baseline keeps each median and its interval.
  RegressionOptions options = suite("regress_draws", "draws: 3\nfake: {noise: 0.1}\n");
  options.update_baseline = true;
  run_regression(options, catalog(), kFake);
  const std::string baseline = read_text(options.suite_dir / "baseline.json");
  EXPECT_NE(baseline.find("\"median\""), std::string::npos) << baseline;
  EXPECT_NE(baseline.find("\"draws\": 3"), std::string::npos) << baseline;
  options.update_baseline = false;
  const RegressionReport same = run_regression(options, catalog(), kFake);
  EXPECT_FALSE(same.regressed);
  EXPECT_EQ(same.runs, 6u);
  EXPECT_EQ(same.table.rows.size(), 4u);  // per twin, not per draw
  // Within the interval plus the tolerance is no regression; a setting 3x worse is.
  options.overrides = {"accumulator.event_window_size=10500"};  // + 0.005: inside the tolerance
  EXPECT_FALSE(run_regression(options, catalog(), kFake).regressed);
  options.overrides = {"accumulator.event_contribution=0.05"};
  EXPECT_TRUE(run_regression(options, catalog(), kFake).regressed);
}

TEST(Regression, OverridesAreValidatedLikeGridKeys) {
  RegressionOptions options = suite("regress_override");
  options.overrides = {"accumulator.event_contributions=0.01"};
  EXPECT_THROW(run_regression(options, catalog(), kFake), InputError);
  options.overrides = {"event_contribution"};
  EXPECT_THROW(run_regression(options, catalog(), kFake), InputError);
  // A known key with a bad value is caught at plan time too, before any run.
  options.overrides = {"accumulator.event_contribution=-1"};
  EXPECT_THROW(run_regression(options, catalog(), kFake), InputError);
}

}  // namespace
}  // namespace es::sweep
