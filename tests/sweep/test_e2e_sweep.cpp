// The real pipeline through the sweep machinery: two short synthetic twins, two settings each.
#include <gtest/gtest.h>

#include "es/sweep/executor.hpp"
#include "es/sweep/pipeline.hpp"
#include "es/sweep/regression.hpp"
#include "es/sweep/results.hpp"
#include "sweep_fixture.hpp"

namespace es::sweep {
namespace {

using namespace testing_support;

TEST(SweepEndToEnd, RealPipelineOnShortTwinsFinishesAndResumes) {
  const io::Catalog catalog = io::Catalog::load_default();
  const std::filesystem::path dir = fresh_dir("e2e");
  const Grid grid = parse_grid(YAML::Load("sequences: [poster_6dof]\nsource: sim\nsim: {duration_s: 8}\n"
                                          "axes: {accumulator.event_contribution: [0.2, 0.33]}\n"),
                               "e2e.yaml", catalog);
  const Plan plan = make_plan(grid, catalog);
  write_plan(dir, plan);
  ExecuteOptions options;
  options.jobs = 2;
  // The user cache: the twin is rendered once for every e2e run and the regression suite.
  const RunFunction pipeline = make_pipeline_run(catalog, default_sim_cache_dir());
  const ExecuteSummary first = execute(dir, plan, pipeline, options);
  EXPECT_EQ(first.ran, 2u);
  const Results results = collect(dir, plan);
  // The paper's setting (0.2) initializes on this twin; the other may fail, but with a reason.
  EXPECT_EQ(results.records[0].status, "ok") << results.records[0].reason;
  for (const auto& record : results.records) {
    EXPECT_NE(record.status, "missing");
    if (record.status == "ok") {
      EXPECT_TRUE(std::isfinite(record.metrics.at(kPositionMetric)));
      EXPECT_GT(record.metrics.at("trajectory_length_m"), 0.0);
    } else {
      EXPECT_FALSE(record.reason.empty());
    }
  }
  EXPECT_EQ(execute(dir, plan, pipeline, options).ran, 0u);
}

TEST(SweepEndToEnd, RegressionGateFailsOnTooSmallAnEventWindow) {
  const io::Catalog catalog = io::Catalog::load_default();
  const std::filesystem::path dir = fresh_dir("e2e_gate");
  write_text(dir / "suite" / "suite.yaml", "sequences: [poster_6dof]\nsource: sim\nsim: {duration_s: 8}\n");
  write_text(dir / "suite" / "tolerances.yaml", "mean_position_error_pct: {absolute: 0.05, relative: 0.15}\n");
  RegressionOptions options;
  options.suite_dir = dir / "suite";
  options.work_dir = dir / "work";
  options.update_baseline = true;
  const Runner pipeline{"pipeline", make_pipeline_run(catalog, default_sim_cache_dir())};
  ASSERT_FALSE(run_regression(options, catalog, pipeline).regressed);
  options.update_baseline = false;
  EXPECT_FALSE(run_regression(options, catalog, pipeline).regressed);
  // 500 events per frame are too few to track (an event contribution of 0.01, the first choice
  // here, stopped degrading the estimate once frames were timed by their events).
  options.overrides = {"accumulator.event_window_size=500"};
  EXPECT_TRUE(run_regression(options, catalog, pipeline).regressed);
}

}  // namespace
}  // namespace es::sweep
