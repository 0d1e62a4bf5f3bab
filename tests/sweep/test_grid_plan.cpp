#include <gtest/gtest.h>

#include "es/core/error.hpp"
#include "es/sweep/grid.hpp"
#include "es/sweep/plan.hpp"
#include "sweep_fixture.hpp"

namespace es::sweep {
namespace {

using namespace testing_support;

Grid grid_from(const std::string& text) { return parse_grid(YAML::Load(text), "grid.yaml", catalog()); }

TEST(Grid, ProductVariesTheLastAxisFastest) {
  const Grid grid = grid_from(two_sequence_grid("/data"));
  ASSERT_EQ(grid.axes.size(), 2u);
  const auto all = combinations(grid);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_EQ(all[0][0].second.Scalar(), "5000");
  EXPECT_EQ(all[0][1].second.Scalar(), "0.2");
  EXPECT_EQ(all[1][0].second.Scalar(), "5000");
  EXPECT_EQ(all[1][1].second.Scalar(), "0.33");
  EXPECT_EQ(all[5][0].second.Scalar(), "15000");
  EXPECT_EQ(grid.data_root, "/data");
}

TEST(Grid, ZipPairsValuesAndNeedsEqualLengths) {
  const Grid grid = grid_from(
      "sequences: [poster_6dof]\naxes: {accumulator.event_window_size: [1, 2], vio.max_cnt: [50, 150]}\ncombine: zip\n");
  const auto all = combinations(grid);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[1][0].second.Scalar(), "2");
  EXPECT_EQ(all[1][1].second.Scalar(), "150");
  EXPECT_THROW(grid_from("sequences: [poster_6dof]\naxes: {accumulator.event_window_size: [1, 2], vio.max_cnt: [5]}\n"
                         "combine: zip\n"),
               InputError);
}

TEST(Grid, NoAxesIsOneRunPerSequence) {
  EXPECT_EQ(combinations(grid_from("sequences: [all]\n")).size(), 1u);
  EXPECT_EQ(grid_from("sequences: [all]\n").sequences.size(), catalog().sequences().size());
}

TEST(Grid, UnknownKeysAreInputErrorsNamingTheKey) {
  auto message_of = [](const std::string& text) {
    try {
      grid_from(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message_of("sequences: [poster_6dof]\naxis: {}\n").find("axis"), std::string::npos);
  EXPECT_NE(message_of("sequences: [poster_6dof]\naxes: {accumulator.event_windowsize: [1]}\n").find("event_windowsize"),
            std::string::npos);
  EXPECT_NE(message_of("sequences: [poster_6dof]\naxes: {vio.max_count: [1]}\n").find("max_count"), std::string::npos);
  EXPECT_NE(message_of("sequences: [poster_6dof]\naxes: {frontend.x: [1]}\n").find("frontend.x"), std::string::npos);
  EXPECT_NE(message_of("sequences: [poster_7dof]\n").find("poster_7dof"), std::string::npos);
  EXPECT_NE(message_of("sequences: [poster_6dof]\nbase: {accumulator: {colour: 1}}\n").find("colour"), std::string::npos);
  EXPECT_NE(message_of("sequences: [poster_6dof]\nheatmap: [vio.max_cnt, vio.td]\n").find("vio.max_cnt"), std::string::npos);
  EXPECT_NE(message_of("sequences: [poster_6dof]\nsource: data\n").find("data_root"), std::string::npos);
  EXPECT_NE(message_of("sequences: [poster_6dof]\ncombine: cross\n").find("cross"), std::string::npos);
}

TEST(Plan, ResolvesSettingsOverTheCatalogAndKeysEveryRun) {
  const Grid grid = grid_from(two_sequence_grid("/data") + "base: {vio: {max_cnt: 120}}\n");
  const Plan plan = make_plan(grid, catalog(), "fake", "v1");
  ASSERT_EQ(plan.runs.size(), 12u);
  const RunSpec& first = plan.runs[0];
  EXPECT_EQ(first.sequence.name, "poster_6dof");
  EXPECT_EQ(first.sequence.path, std::filesystem::path("/data/poster_6dof"));
  EXPECT_EQ(first.settings["accumulator"]["event_window_size"], 5000);
  EXPECT_DOUBLE_EQ(first.settings["accumulator"]["event_contribution"].get<double>(), 0.2);
  EXPECT_EQ(first.settings["accumulator"]["slice_method"], "time_and_number");  // from accumulator_defaults
  EXPECT_EQ(first.settings["vio"]["max_cnt"], 120);
  EXPECT_EQ(plan.runs[6].sequence.name, "boxes_6dof");
  std::set<std::string> keys;
  for (const auto& run : plan.runs) keys.insert(run.key);
  EXPECT_EQ(keys.size(), plan.runs.size());
  EXPECT_EQ(first.id, "poster_6dof-" + first.key.substr(0, 12));
}

TEST(Plan, KeyDependsOnSettingsVersionRunnerAndData) {
  const std::filesystem::path root = fresh_dir("plan_key");
  const Grid grid = grid_from(two_sequence_grid(root));
  const std::string key = make_plan(grid, catalog(), "fake", "v1").runs[0].key;
  EXPECT_EQ(key, make_plan(grid, catalog(), "fake", "v1").runs[0].key);
  EXPECT_NE(key, make_plan(grid, catalog(), "fake", "v2").runs[0].key);
  EXPECT_NE(key, make_plan(grid, catalog(), "pipeline", "v1").runs[0].key);
  write_text(root / "poster_6dof" / "imu.txt", "0 0 0 9.81 0 0 0\n");
  EXPECT_NE(key, make_plan(grid, catalog(), "fake", "v1").runs[0].key);
  EXPECT_EQ(make_plan(grid, catalog(), "fake", "v1").runs[6].key, make_plan(grid, catalog(), "fake", "v1").runs[6].key);
}

TEST(Plan, ManifestRoundTrips) {
  const std::filesystem::path dir = fresh_dir("manifest");
  const Plan plan = make_plan(grid_from(two_sequence_grid("/data")), catalog(), "fake", "v1");
  write_plan(dir, plan);
  const Plan back = read_plan(dir);
  EXPECT_EQ(to_json(back), to_json(plan));
  EXPECT_EQ(back.heatmap, plan.heatmap);
  // A manifest from before draws reads as one draw per cell, its runs the cells in order.
  nlohmann::json old = to_json(plan);
  for (const char* key : {"draws", "draw_seed", "race", "cells"}) old.erase(key);
  for (auto& run : old["runs"]) {
    for (const char* key : {"cell", "draw", "draw_offset_ns"}) run.erase(key);
  }
  const Plan before_draws = plan_from_json(old, "old.json");
  EXPECT_EQ(before_draws.draws, 1u);
  EXPECT_EQ(before_draws.race, RaceMode::off);
  EXPECT_EQ(before_draws.cells, 6u);
  EXPECT_EQ(before_draws.runs[7].cell, 1u);  // boxes_6dof's second run
  write_text(dir / "manifest.json", "{\"version\": 1");
  EXPECT_THROW(read_plan(dir), InputError);
}

TEST(Plan, YamlScalarsBecomeTypedJson) {
  EXPECT_EQ(yaml_scalar_to_json(YAML::Load("10000")), 10000);
  EXPECT_TRUE(yaml_scalar_to_json(YAML::Load("0.33")).is_number_float());
  EXPECT_EQ(yaml_scalar_to_json(YAML::Load("true")), true);
  EXPECT_EQ(yaml_scalar_to_json(YAML::Load("rectify")), "rectify");
  const nlohmann::json settings = {{"a", 1}, {"b", {{"c", "x"}, {"d", 0.5}}}};
  EXPECT_EQ(yaml_to_json(json_to_yaml(settings)), settings);
}

}  // namespace
}  // namespace es::sweep
