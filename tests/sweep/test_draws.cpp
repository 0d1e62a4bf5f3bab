// Draws, the best set and racing against the fake runner's known truth (fake_run.hpp): its closed
// form is each cell's true median, its seeded log-normal noise per (sequence, cell, draw) has a
// known size, and another draw_seed is another set of draws. Runs are computed in this process
// (no sweep directory), so 200 sweeps take well under a second.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <sstream>

#include "es/accumulator/frame_generator.hpp"
#include "es/core/error.hpp"
#include "es/sweep/cells.hpp"
#include "es/sweep/fake_run.hpp"
#include "es/sweep/grid.hpp"
#include "es/sweep/paper.hpp"
#include "es/sweep/plan.hpp"
#include "es/sweep/results.hpp"
#include "sweep_fixture.hpp"

namespace es::sweep {
namespace {

using namespace testing_support;

RunRecord fake_record(const RunSpec& run) {
  std::ostringstream log;
  RunContext context{"/nonexistent", log};
  const RunOutcome outcome = fake_run(run, context);
  return RunRecord{run.key, run.id, outcome.ok ? "ok" : "failed", outcome.reason, outcome.metrics, 0};
}

Plan fake_plan(const std::string& grid_text) {
  return make_plan(parse_grid(YAML::Load(grid_text), "grid.yaml", catalog()), catalog(), "fake", "v1");
}

/// make_plan of the grid with `seed` for draw_seed, cheaply: planning resolves every cell's
/// settings, so the plan of seed 0 is made once and only the draws' offsets (all the fake's noise
/// depends on) are taken from the other seed. Checked against make_plan below.
Plan fake_plan_with_seed(const std::string& grid_text, std::uint64_t seed) {
  static std::map<std::string, Plan> planned;
  auto it = planned.find(grid_text);
  if (it == planned.end()) it = planned.emplace(grid_text, fake_plan(grid_text)).first;
  Plan plan = it->second;
  const std::vector<double> fractions = draw_fractions(plan.draws, seed);
  for (RunSpec& run : plan.runs) run.draw_offset_ns = vio::draw_offset_ns(fractions[run.draw], 30);
  plan.draw_seed = seed;
  return plan;
}

Results unrun(const Plan& plan) {
  Results results;
  results.plan = plan;
  for (const RunSpec& run : plan.runs) results.records.push_back(RunRecord{run.key, run.id, "missing", "", {}, 0});
  return results;
}

/// Every run of the grid, then its analysis.
SweepAnalysis full_sweep(const std::string& grid_text, std::uint64_t seed) {
  Results results = unrun(fake_plan_with_seed(grid_text, seed));
  for (const RunSpec& run : results.plan.runs) results.records[run.index] = fake_record(run);
  return analyze(results, 0.05, false);
}

/// A race as es-sweep runs it: the pending round, then the next, until none is left.
SweepAnalysis race(const std::string& grid_text, std::uint64_t seed) {
  Results results = unrun(fake_plan_with_seed(grid_text, seed));
  for (int round = 0; round < 100; ++round) {
    const SweepAnalysis analysis = analyze(results, 0.05, false);
    if (analysis.pending.empty()) return analysis;
    for (const std::size_t r : analysis.pending) results.records[r] = fake_record(results.plan.runs[r]);
  }
  ADD_FAILURE() << "the race did not end";
  return analyze(results);
}

std::string one_sequence_grid(const std::string& windows, double noise, std::size_t draws, const std::string& extra = "",
                              double common_noise = 0.2) {
  return "sequences: [poster_6dof]\nsource: data\ndata_root: /nonexistent\n"
         "axes: {accumulator.event_window_size: " + windows + "}\n"
         "draws: " + std::to_string(draws) + "\n"
         "fake: {noise: " + std::to_string(noise) + ", common_noise: " + std::to_string(common_noise) + "}\n" + extra;
}

const CellSummary& cell_with(const SweepAnalysis& analysis, const std::string& window) {
  for (const auto& cell : analysis.cells) {
    if (cell.swept.at(0).second == window) return cell;
  }
  throw std::runtime_error("no cell " + window);
}

TEST(Draws, SeedZeroTakesEvenOffsetsAndDrawZeroIsTheRunWithoutDraws) {
  EXPECT_EQ(draw_fractions(4, 0), (std::vector<double>{0, 0.25, 0.5, 0.75}));
  const std::vector<double> seeded = draw_fractions(5, 9);
  EXPECT_EQ(seeded, draw_fractions(5, 9));
  EXPECT_NE(seeded, draw_fractions(5, 10));
  for (const double u : seeded) {
    EXPECT_GE(u, 0);
    EXPECT_LT(u, 1);
  }
  const Plan plan = fake_plan(one_sequence_grid("[5000, 10000]", 0.1, 3));
  ASSERT_EQ(plan.runs.size(), 6u);
  // Draw by draw, each draw every cell; the offsets are fractions of the 30 Hz period.
  EXPECT_EQ(plan.runs[0].draw, 0u);
  EXPECT_EQ(plan.runs[0].draw_offset_ns, 0);
  EXPECT_EQ(plan.runs[1].cell, 1u);
  EXPECT_EQ(plan.runs[2].draw, 1u);
  EXPECT_EQ(plan.runs[2].draw_offset_ns, 11111111);  // floor(1e9 / 30 / 3)
  EXPECT_EQ(plan.runs[3].draw_offset_ns, plan.runs[2].draw_offset_ns);  // common draws
  EXPECT_EQ(plan.runs[4].draw_offset_ns, 22222222);
  EXPECT_EQ(plan.runs[2].settings["draw"]["offset_ns"], 11111111);
  EXPECT_NE(plan.runs[0].key, plan.runs[2].key);  // the draw is in the key
  // The tests' shortcut plans what make_plan plans.
  const std::string grid = one_sequence_grid("[5000, 10000]", 0.1, 3);
  const Plan seeded_plan = fake_plan(grid + "draw_seed: 7\n");
  const Plan shortcut = fake_plan_with_seed(grid, 7);
  for (std::size_t r = 0; r < seeded_plan.runs.size(); ++r) EXPECT_EQ(seeded_plan.runs[r].draw_offset_ns, shortcut.runs[r].draw_offset_ns);
}

/// One event per millisecond for a second, at 1 + 1 ms steps from t = 5 ms.
Events millisecond_events() {
  Events events;
  for (int i = 0; i < 1000; ++i) events.push_back({5'000'000 + i * 1'000'000LL, static_cast<std::uint16_t>(i % 20), 3, 1});
  return events;
}

std::vector<accumulator::Frame> frames_of(const accumulator::AccumulatorSettings& settings, Nanoseconds offset) {
  const Events events = millisecond_events();
  accumulator::FrameGenerator generator(settings, events, 20, 8, offset);
  std::vector<accumulator::Frame> frames;
  for (accumulator::Frame frame; generator.next(frame);) frames.push_back(frame);
  return frames;
}

TEST(Draws, TheFrameClockMovesByTheOffsetAndSoDoesTheFirstWindow) {
  accumulator::AccumulatorSettings settings;
  settings.slice_method = accumulator::SliceMethod::time;
  // Offset 0 is the generator without an offset, frame for frame.
  const Events events = millisecond_events();
  accumulator::FrameGenerator plain(settings, events, 20, 8);
  const auto zero = frames_of(settings, 0);
  for (const auto& frame : zero) {
    accumulator::Frame other;
    ASSERT_TRUE(plain.next(other));
    EXPECT_EQ(other.t, frame.t);
    EXPECT_EQ(other.events_in_slice, frame.events_in_slice);
    EXPECT_EQ(cv::norm(other.image, frame.image, cv::NORM_INF), 0);
  }
  // Time slices: t_k = first event + offset + k/30 s, the first slice from first event + offset.
  const auto moved = frames_of(settings, 10'000'000);
  ASSERT_FALSE(moved.empty());
  EXPECT_EQ(moved[0].t, 5'000'000 + 10'000'000 + 33'333'333);
  EXPECT_EQ(moved[1].t, 5'000'000 + 10'000'000 + 66'666'667);
  EXPECT_EQ(moved[0].events_in_slice, 34u);  // events at 15 .. 48 ms
  // Slicing by number: the first window starts at the first event at or after t_0.
  settings.slice_method = accumulator::SliceMethod::number;
  settings.event_window_size = 100;
  EXPECT_EQ(frames_of(settings, 0)[0].t, 5'000'000 + 99'000'000);
  EXPECT_EQ(frames_of(settings, 10'500'000)[0].t, 5'000'000 + 11'000'000 + 99'000'000);
  EXPECT_THROW(frames_of(settings, -1), std::invalid_argument);
}

TEST(Draws, GridKeysAreValidated) {
  EXPECT_THROW(fake_plan(one_sequence_grid("[5000]", 0, 0)), InputError);
  EXPECT_THROW(fake_plan(one_sequence_grid("[5000]", 0, 2, "race: true\n")), InputError);  // fewer than 3
  EXPECT_THROW(fake_plan(one_sequence_grid("[5000]", 0, 5, "race: sometimes\n")), InputError);
  EXPECT_THROW(fake_plan(one_sequence_grid("[5000]", 0, 5, "draw_seed: -1\n")), InputError);
  EXPECT_EQ(fake_plan(one_sequence_grid("[5000]", 0, 5, "race: pooled\n")).race, RaceMode::pooled);
  EXPECT_EQ(fake_plan(one_sequence_grid("[5000]", 0, 5, "race: true\n")).race, RaceMode::per_sequence);
}

// True medians: 0.2 + o + |w - 10000| / 1e5 (o: the sequence's offset). 10000 is the unique best,
// 12000 is 10 % worse, 15000 25 %, 20000 50 %.
const std::string kUniqueBest = "[10000, 12000, 15000, 20000]";
// 9000 and 11000 are tied best.
const std::string kTiedBest = "[9000, 11000, 15000, 20000]";

TEST(BestSet, HoldsTheTrulyBestCellAtLeast95PercentOfTheTime) {
  int held = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    held += cell_with(full_sweep(one_sequence_grid(kUniqueBest, 0.15, 5), seed), "10000").in_best_set;
  }
  EXPECT_GE(held, 190) << held << " of 200";
  std::cout << "the truly best cell was in the best set in " << held << " of 200 sweeps\n";
}

TEST(BestSet, DeclaresACellTiedWithTheBestWorseAtMost5PercentOfTheTime) {
  int worse = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const SweepAnalysis analysis = full_sweep(one_sequence_grid(kTiedBest, 0.15, 5), seed);
    worse += !cell_with(analysis, "9000").in_best_set || !cell_with(analysis, "11000").in_best_set;
  }
  EXPECT_LE(worse, 10) << worse << " of 200";
  std::cout << "a cell tied with the best was declared worse in " << worse << " of 200 sweeps\n";
}

TEST(BestSet, WithoutNoiseIsExactlyTheWinner) {
  for (const std::uint64_t seed : {0u, 1u, 2u}) {
    const SweepAnalysis analysis = full_sweep(one_sequence_grid(kUniqueBest, 0, 5, "", 0), seed);
    for (const auto& cell : analysis.cells) EXPECT_EQ(cell.in_best_set, cell.swept[0].second == "10000") << cell_label(cell);
    ASSERT_EQ(analysis.best.size(), 1u);
    EXPECT_EQ(analysis.cells[analysis.best[0]].swept[0].second, "10000");
  }
}

TEST(BestSet, CellsCsvHasTheMediansIntervalsAndTheSet) {
  Results results = unrun(fake_plan_with_seed(one_sequence_grid(kUniqueBest, 0.15, 5), 3));
  for (const RunSpec& run : results.plan.runs) results.records[run.index] = fake_record(run);
  const SweepAnalysis analysis = analyze(results);
  const TextTable table = cells_table(results, analysis);
  EXPECT_EQ(table.header, (std::vector<std::string>{"sequence", "accumulator.event_window_size", "draws", "metric_median",
                                                    "metric_ci_low", "metric_ci_high", "yaw_median", "yaw_ci_low",
                                                    "yaw_ci_high", "in_best_set", "best", "eliminated_after"}));
  ASSERT_EQ(table.rows.size(), 4u);
  for (const auto& cell : analysis.cells) {
    EXPECT_EQ(cell.draws, 5u);
    EXPECT_LE(cell.metric_ci.low, cell.metric_median);
    EXPECT_GE(cell.metric_ci.high, cell.metric_median);
    EXPECT_NEAR(cell.yaw_median, cell.metric_median / 4, 1e-12);  // the fake's yaw is position / 4
  }
}

// Twelve cells, one clearly best: most are dropped after the first three draws.
std::string race_grid(const std::string& race_mode) {
  return "sequences: [poster_6dof, boxes_6dof]\nsource: data\ndata_root: /nonexistent\n"
         "axes: {accumulator.event_window_size: [5000, 10000, 20000, 40000], accumulator.event_contribution: [0.1, 0.2, 0.4]}\n"
         "draws: 10\nfake: {noise: 0.1, common_noise: 0.2}\n" +
         (race_mode.empty() ? "" : "race: " + race_mode + "\n");
}

TEST(Race, FindsTheFullGridsBestWithAtMostHalfItsRuns) {
  for (const std::string mode : {"true", "pooled"}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const SweepAnalysis full = full_sweep(race_grid(""), seed);
      const SweepAnalysis raced = race(race_grid(mode), seed);
      EXPECT_TRUE(raced.race_finished);
      EXPECT_LE(raced.runs_finished * 2, full.runs_planned) << mode << " seed " << seed << ": " << raced.runs_finished;
      std::cout << "race " << mode << " seed " << seed << ": " << raced.runs_finished << " of " << full.runs_planned << " runs\n";
      for (const std::size_t b : full.best) {
        const CellSummary& best = full.cells[b];
        const auto it = std::find_if(raced.cells.begin(), raced.cells.end(), [&](const CellSummary& c) {
          return c.sequence == best.sequence && c.cell == best.cell;
        });
        ASSERT_NE(it, raced.cells.end());
        EXPECT_TRUE(it->in_best_set) << mode << " seed " << seed << " " << best.sequence << " " << cell_label(best);
      }
      // Dropped cells say when; every dropped cell ran at least the first three draws.
      for (const auto& cell : raced.cells) {
        if (cell.eliminated_after) {
          EXPECT_GE(*cell.eliminated_after, 3u);
          EXPECT_EQ(cell.draws, *cell.eliminated_after);
          EXPECT_FALSE(cell.in_best_set);
        }
      }
    }
  }
}

TEST(Race, IsAPureFunctionOfTheFinishedRuns) {
  // A race stopped after its first round and picked up again reaches the same end.
  const std::string grid = race_grid("true");
  Results results = unrun(fake_plan_with_seed(grid, 4));
  const SweepAnalysis first = analyze(results);
  EXPECT_EQ(first.pending.size(), 2u * 12u * 3u);  // round 1: draws 0-2 of every cell
  // Half of the first round finished (killed), then the rest.
  for (std::size_t i = 0; i < first.pending.size() / 2; ++i) results.records[first.pending[i]] = fake_record(results.plan.runs[first.pending[i]]);
  const SweepAnalysis resumed = analyze(results);
  EXPECT_EQ(resumed.pending.size(), first.pending.size() - first.pending.size() / 2);
  const SweepAnalysis whole = race(grid, 4);
  for (int round = 0; round < 100; ++round) {
    const SweepAnalysis a = analyze(results);
    if (a.pending.empty()) break;
    for (const std::size_t r : a.pending) results.records[r] = fake_record(results.plan.runs[r]);
  }
  const SweepAnalysis end = analyze(results);
  EXPECT_EQ(end.runs_finished, whole.runs_finished);
  for (std::size_t c = 0; c < end.cells.size(); ++c) EXPECT_EQ(end.cells[c].in_best_set, whole.cells[c].in_best_set);
}

TEST(PaperVerdict, SaysWhetherEachSequencesTable2CellIsInItsBestSet) {
  // Without noise 10000 is the one best window of every sequence (see kUniqueBest). The catalog's
  // Table 2 has 10000 for poster_6dof, 15000 for boxes_6dof; hdr_boxes's 20000 is not a cell here.
  const std::string grid =
      "sequences: [poster_6dof, boxes_6dof, hdr_boxes]\nsource: data\ndata_root: /nonexistent\n"
      "axes: {accumulator.event_window_size: [10000, 12000, 15000]}\ndraws: 5\nfake: {noise: 0, common_noise: 0}\n";
  Results results = unrun(fake_plan(grid));
  for (const RunSpec& run : results.plan.runs) results.records[run.index] = fake_record(run);
  ASSERT_TRUE(gives_paper_verdict(results.plan));
  const std::filesystem::path dir = fresh_dir("verdict");
  write_results(dir, results, catalog());
  EXPECT_EQ(read_text(dir / "paper_verdict.csv"),
            "sequence,Table 2 setting,in the best set,best cell,best set size,draws\n"
            "poster_6dof,event_window_size=10000,yes,accumulator.event_window_size=10000,1,5\n"
            "boxes_6dof,event_window_size=15000,no,accumulator.event_window_size=10000,1,5\n"
            "hdr_boxes,(not a cell of this grid),-,accumulator.event_window_size=10000,1,-\n");
  const std::string markdown = read_text(dir / "paper_verdict.md");
  EXPECT_EQ(markdown.rfind("| sequence ", 0), 0u) << markdown;
  EXPECT_NE(markdown.find("| (not a cell of this grid) |"), std::string::npos) << markdown;
  // One draw has no best set to speak of, and a grid of estimator settings no Table 2 cell.
  EXPECT_FALSE(gives_paper_verdict(fake_plan(one_sequence_grid(kUniqueBest, 0, 1))));
  EXPECT_FALSE(gives_paper_verdict(fake_plan(
      "sequences: [poster_6dof]\nsource: data\ndata_root: /nonexistent\naxes: {vio.F_threshold: [1.0, 1.01]}\ndraws: 3\n")));
}

}  // namespace
}  // namespace es::sweep
