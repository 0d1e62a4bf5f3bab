#include <csignal>
#include <cstdlib>

#include <gtest/gtest.h>

#include "es/core/error.hpp"
#include "es/sweep/executor.hpp"
#include "es/sweep/fake_run.hpp"
#include "es/sweep/results.hpp"
#include "sweep_fixture.hpp"

namespace es::sweep {
namespace {

using namespace testing_support;

Plan fake_plan() {
  return make_plan(parse_grid(YAML::Load(two_sequence_grid("/nonexistent")), "grid.yaml", catalog()), catalog(), "fake",
                   "test");
}

/// results.csv without its last column (wall_s), which is the one thing allowed to differ.
std::string rows_without_wall_time(const std::filesystem::path& dir) {
  std::string text = read_text(dir / "results.csv"), out;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    const std::string line = text.substr(begin, end - begin);
    out += line.substr(0, line.rfind(',')) + "\n";
    begin = end + 1;
  }
  return out;
}

Results run_all(const std::filesystem::path& dir, const Plan& plan, int jobs, const RunFunction& function = fake_run) {
  write_plan(dir, plan);
  ExecuteOptions options;
  options.jobs = jobs;
  execute(dir, plan, function, options);
  Results results = collect(dir);
  write_results(dir, results, catalog());
  return results;
}

TEST(Executor, RunsEveryRunAndResumesWithoutRunningAgain) {
  const std::filesystem::path dir = fresh_dir("resume");
  const Plan plan = fake_plan();
  ExecuteOptions options;
  options.jobs = 2;
  const ExecuteSummary first = execute(dir, plan, fake_run, options);
  EXPECT_EQ(first.total, 12u);
  EXPECT_EQ(first.ran, 12u);
  EXPECT_EQ(first.failed, 0u);
  for (const auto& run : plan.runs) {
    const auto out = run_dir(dir, run);
    EXPECT_TRUE(std::filesystem::exists(out / "result.json"));
    EXPECT_TRUE(std::filesystem::exists(out / "settings.yaml"));
    EXPECT_TRUE(std::filesystem::exists(out / "trajectory.txt"));
    EXPECT_TRUE(std::filesystem::exists(out / "eval.json"));
    EXPECT_TRUE(std::filesystem::exists(out / "log.txt"));
  }
  const ExecuteSummary second = execute(dir, plan, [](const RunSpec&, RunContext&) -> RunOutcome { std::abort(); }, options);
  EXPECT_EQ(second.ran, 0u);
  EXPECT_EQ(second.skipped, 12u);
}

TEST(Executor, AnUnfinishedOrStaleRunIsRunAgain) {
  const std::filesystem::path dir = fresh_dir("unfinished");
  const Plan plan = fake_plan();
  execute(dir, plan, fake_run);
  // As after a kill -9 mid-run: a directory with a log but no result.json; and a record of other inputs.
  std::filesystem::remove(run_dir(dir, plan.runs[3]) / "result.json");
  RunRecord stale = *read_record(run_dir(dir, plan.runs[4]), plan.runs[4].key);
  stale.key = "0000";
  write_record(run_dir(dir, plan.runs[4]), stale);
  const ExecuteSummary again = execute(dir, plan, fake_run);
  EXPECT_EQ(again.ran, 2u);
  EXPECT_EQ(collect(dir, plan).missing(), 0u);
}

TEST(Executor, FailuresAndCrashesAreRecordedWithTheirReasonAndTheSweepGoesOn) {
  const std::filesystem::path dir = fresh_dir("failures");
  const Plan plan = fake_plan();
  const RunFunction flaky = [](const RunSpec& run, RunContext& context) -> RunOutcome {
    if (run.index == 1) throw std::runtime_error("divergence at 4.2 s");
    if (run.index == 2) std::abort();
    if (run.index == 3) std::_Exit(7);
    if (run.index == 4) return RunOutcome{false, "no initialization", {}, {}, nullptr};
    return fake_run(run, context);
  };
  ExecuteOptions options;
  options.jobs = 2;
  const ExecuteSummary summary = execute(dir, plan, flaky, options);
  EXPECT_EQ(summary.ran, 12u);
  EXPECT_EQ(summary.failed, 4u);
  const Results results = collect(dir, plan);
  EXPECT_EQ(results.records[0].status, "ok");
  EXPECT_EQ(results.records[1].reason, "divergence at 4.2 s");
  EXPECT_NE(results.records[2].reason.find("signal " + std::to_string(SIGABRT)), std::string::npos);
  EXPECT_NE(results.records[3].reason.find("code 7"), std::string::npos);
  EXPECT_EQ(results.records[4].reason, "no initialization");
  EXPECT_EQ(results.failed(), 4u);
}

TEST(Executor, ShardsPartitionThePlanAndGiveTheSameResultsAsOneProcess) {
  const Plan plan = fake_plan();
  const std::filesystem::path one = fresh_dir("serial"), two = fresh_dir("parallel"), sharded = fresh_dir("sharded");
  run_all(one, plan, 1);
  run_all(two, plan, 2);
  write_plan(sharded, plan);
  std::size_t total = 0;
  for (const char* shard : {"0/3", "1/3", "2/3"}) {
    ExecuteOptions options;
    options.shard = parse_shard(shard);
    const ExecuteSummary summary = execute(sharded, plan, fake_run, options);
    EXPECT_EQ(summary.ran, summary.total);
    total += summary.total;
  }
  EXPECT_EQ(total, plan.runs.size());
  write_results(sharded, collect(sharded), catalog());
  EXPECT_EQ(rows_without_wall_time(one), rows_without_wall_time(two));
  EXPECT_EQ(rows_without_wall_time(one), rows_without_wall_time(sharded));
  EXPECT_THROW(parse_shard("3/3"), InputError);
  EXPECT_THROW(parse_shard("1"), InputError);
  EXPECT_THROW(parse_shard("a/2"), InputError);
}

TEST(Results, CsvRowsFollowTheManifestWithEverySweptKeyAndMetric) {
  const std::filesystem::path dir = fresh_dir("csv");
  run_all(dir, fake_plan(), 2);
  const std::string csv = read_text(dir / "results.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header,
            "sequence,accumulator.event_window_size,accumulator.event_contribution,draw,status,mean_position_error_pct,"
            "mean_yaw_error_deg_per_m,reason,run_id,wall_s");
  const std::string second_line = csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
  EXPECT_EQ(second_line.rfind("poster_6dof,5000,0.2,0,ok,", 0), 0u) << second_line;
}

TEST(Results, BestRunPerSequenceIsTheLowestMetricAndFillsBothTables) {
  const std::filesystem::path dir = fresh_dir("best");
  const Results results = run_all(dir, fake_plan(), 1);
  const auto best = best_runs(results, kPositionMetric);
  ASSERT_EQ(best.size(), 2u);
  EXPECT_EQ(best[0].sequence, "poster_6dof");
  EXPECT_EQ(best[1].sequence, "boxes_6dof");
  // Brute force over the records: the fake's bowl has its minimum at 10000 / 0.2.
  for (const auto& b : best) {
    for (std::size_t i = 0; i < results.records.size(); ++i) {
      if (results.plan.runs[i].sequence.name != b.sequence) continue;
      EXPECT_LE(results.records[b.index].metrics.at(kPositionMetric), results.records[i].metrics.at(kPositionMetric));
    }
    EXPECT_EQ(results.plan.runs[b.index].swept[0].second, "10000");
    EXPECT_EQ(results.plan.runs[b.index].swept[1].second, "0.2");
  }
  const std::string table1 = read_text(dir / "best_table1.csv");
  EXPECT_NE(table1.find("poster_6dof,"), std::string::npos);
  // The paper's poster_6dof columns, proposed then state of the art, for position and for yaw.
  EXPECT_NE(table1.find(",0.21,0.40,"), std::string::npos) << table1;
  EXPECT_NE(table1.find(",0.02,0.16,"), std::string::npos) << table1;
  const std::string table2 = read_text(dir / "best_table2.md");
  EXPECT_NE(table2.find("event_window_size"), std::string::npos);
  EXPECT_NE(table2.find("10000"), std::string::npos);
}

TEST(Results, TablesEscapeCells) {
  TextTable table{{"a", "b"}, {{"x,y", "say \"hi\""}, {"p|q", "1"}}};
  EXPECT_EQ(table.csv(), "a,b\n\"x,y\",\"say \"\"hi\"\"\"\np|q,1\n");
  EXPECT_NE(table.markdown().find("p\\|q"), std::string::npos);
}

}  // namespace
}  // namespace es::sweep
