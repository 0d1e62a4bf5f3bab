#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "es/accumulator/settings.hpp"
#include "es/core/error.hpp"
#include "es/core/paths.hpp"

namespace es::accumulator {
namespace {

// The InputError's message for `yaml` applied over the defaults ("" when it succeeds).
std::string error_of(const std::string& yaml) {
  try {
    settings_from_yaml(YAML::Load(yaml), "s.yaml", AccumulatorSettings{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AccumulatorSettings, AppliesEveryKeyOverTheBase) {
  const AccumulatorSettings s = settings_from_yaml(
      YAML::Load("{slice_method: number, frame_rate_hz: 50, event_window_size: 3000, no_motion_threshold: 200,"
                 " polarity: keep, decay_function: exponential, decay_param: 0.05, event_contribution: 0.33,"
                 " min_potential: -1, max_potential: 2, neutral_potential: 0.5}"),
      "s.yaml", AccumulatorSettings{});
  EXPECT_EQ(s.slice_method, SliceMethod::number);
  EXPECT_EQ(s.frame_rate_hz, 50);
  EXPECT_EQ(s.event_window_size, 3000);
  EXPECT_EQ(s.no_motion_threshold, 200);
  EXPECT_EQ(s.polarity, PolarityMode::keep);
  EXPECT_EQ(s.decay_function, DecayFunction::exponential);
  EXPECT_EQ(s.decay_param, 0.05);
  EXPECT_EQ(s.event_contribution, 0.33);
  EXPECT_EQ(s.min_potential, -1);
  EXPECT_EQ(s.max_potential, 2);
  EXPECT_EQ(s.neutral_potential, 0.5);
}

TEST(AccumulatorSettings, KeysNotGivenKeepTheBase) {
  AccumulatorSettings base;
  base.event_window_size = 42;
  const AccumulatorSettings s = settings_from_yaml(YAML::Load("{event_contribution: 0.5}"), "s.yaml", base);
  EXPECT_EQ(s.event_window_size, 42);
  EXPECT_EQ(s.event_contribution, 0.5);
}

TEST(AccumulatorSettings, ErrorsNameTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"{frame_rate: 30}", "frame_rate"},
      {"{frame_rate_hz: 0}", "frame_rate_hz"},
      {"{frame_rate_hz: -5}", "frame_rate_hz"},
      {"{frame_rate_hz: fast}", "frame_rate_hz"},
      {"{event_window_size: 0}", "event_window_size"},
      {"{event_window_size: 10.5}", "event_window_size"},
      {"{no_motion_threshold: -1}", "no_motion_threshold"},
      {"{event_contribution: 0}", "event_contribution"},
      {"{event_contribution: .nan}", "event_contribution"},
      {"{max_potential: 0}", "max_potential"},
      {"{min_potential: 1}", "min_potential"},
      {"{neutral_potential: 1.5}", "neutral_potential"},
      {"{decay_function: linear, decay_param: 0}", "decay_param"},
      {"{decay_function: exponential, decay_param: -1}", "decay_param"},
      {"{decay_function: quadratic}", "decay_function"},
      {"{slice_method: events}", "slice_method"},
      {"{polarity: both}", "polarity"},
  };
  for (const auto& [yaml, key] : cases) {
    const std::string message = error_of(yaml);
    EXPECT_NE(message.find(key), std::string::npos) << yaml << " -> " << message;
    EXPECT_NE(message.find("s.yaml"), std::string::npos) << message;
  }
}

TEST(AccumulatorSettings, DecayParamIsCheckedOnlyWhereUsed) {
  EXPECT_EQ(error_of("{decay_function: step, decay_param: 0}"), "");
}

TEST(AccumulatorSettings, YamlRoundTripIsExact) {
  AccumulatorSettings s;
  s.slice_method = SliceMethod::time;
  s.frame_rate_hz = 29.97;
  s.event_contribution = 0.33;
  s.polarity = PolarityMode::keep;
  s.neutral_potential = 0.5;
  s.decay_function = DecayFunction::linear;
  const YAML::Node n = YAML::Load(YAML::Dump(to_yaml(s)));
  const AccumulatorSettings back = settings_from_yaml(n, "dump", AccumulatorSettings{});
  EXPECT_EQ(YAML::Dump(to_yaml(back)), YAML::Dump(to_yaml(s)));
  EXPECT_EQ(back.frame_rate_hz, 29.97);
  EXPECT_EQ(back.event_contribution, 0.33);
  EXPECT_EQ(n.size(), settings_keys().size());
}

TEST(AccumulatorSettings, SequenceDefaultsComeFromTheCatalog) {
  const io::Catalog catalog = io::Catalog::load_default();
  const AccumulatorSettings boxes = settings_for_sequence(catalog, "boxes_6dof");
  EXPECT_EQ(boxes.event_window_size, 15000);
  EXPECT_EQ(boxes.event_contribution, 0.2);
  EXPECT_EQ(boxes.slice_method, SliceMethod::time_and_number);
  EXPECT_EQ(settings_for_sequence(catalog, "poster_translation").event_contribution, 0.33);
  EXPECT_EQ(settings_for_directory(catalog, "/data/shapes_6dof/").event_window_size, 3000);
  const AccumulatorSettings other = settings_for_directory(catalog, "/data/my_recording");
  EXPECT_EQ(other.event_window_size, 10000);
  EXPECT_EQ(other.event_contribution, 0.2);
  EXPECT_THROW(settings_for_sequence(catalog, "no_such_sequence"), InputError);
}

TEST(AccumulatorSettings, SettingsFileNeedsTheAccumulatorKey) {
  const auto dir = std::filesystem::temp_directory_path() / "es_test_accumulator_settings";
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.yaml", bad = dir / "bad.yaml";
  std::ofstream(good) << "accumulator:\n  event_window_size: 777\n";
  std::ofstream(bad) << "accumulater:\n  event_window_size: 777\n";
  EXPECT_EQ(load_settings_file(good, AccumulatorSettings{}).event_window_size, 777);
  try {
    load_settings_file(bad, AccumulatorSettings{});
    FAIL() << "a misspelt top-level key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("accumulater"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace es::accumulator
