// The real pipeline through the sweep machinery: two short synthetic twins, two settings each.
#include <gtest/gtest.h>

#include "es/sweep/executor.hpp"
#include "es/sweep/pipeline.hpp"
#include "es/sweep/results.hpp"
#include "sweep_fixture.hpp"

namespace es::sweep {
namespace {

using namespace testing_support;

TEST(SweepEndToEnd, RealPipelineOnShortTwinsFinishesAndResumes) {
  if (!pipeline_available() || !sim_available()) GTEST_SKIP() << pipeline_unavailable_reason() << " (or es_sim missing)";
  const io::Catalog catalog = io::Catalog::load_default();
  const std::filesystem::path dir = fresh_dir("e2e");
  const Grid grid = parse_grid(YAML::Load("sequences: [poster_6dof]\nsource: sim\nsim: {duration_s: 7}\n"
                                          "axes: {accumulator.event_contribution: [0.2, 0.33]}\n"),
                               "e2e.yaml", catalog);
  const Plan plan = make_plan(grid, catalog);
  write_plan(dir, plan);
  ExecuteOptions options;
  options.jobs = 2;
  const RunFunction pipeline = make_pipeline_run(catalog, dir / "sim-cache");
  const ExecuteSummary first = execute(dir, plan, pipeline, options);
  EXPECT_EQ(first.ran, 2u);
  const Results results = collect(dir, plan);
  for (const auto& record : results.records) {
    EXPECT_EQ(record.status, "ok") << record.reason;
    if (record.status == "ok") {
      EXPECT_TRUE(std::isfinite(record.metrics.at(kPositionMetric)));
      EXPECT_GT(record.metrics.at("trajectory_length_m"), 0.0);
    }
  }
  EXPECT_EQ(execute(dir, plan, pipeline, options).ran, 0u);
}

}  // namespace
}  // namespace es::sweep
