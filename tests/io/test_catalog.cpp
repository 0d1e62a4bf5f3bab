#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "es/core/error.hpp"
#include "es/io/catalog.hpp"
#include "es/io/yaml.hpp"

TEST(Catalog, HoldsThePapersTenSequencesWithTable1And2) {
  const auto catalog = es::io::Catalog::load_default();
  ASSERT_EQ(catalog.sequences().size(), 10u);
  const auto* boxes = catalog.find("boxes_6dof");
  ASSERT_NE(boxes, nullptr);
  EXPECT_DOUBLE_EQ(boxes->proposed.position_pct, 0.29);
  EXPECT_DOUBLE_EQ(boxes->state_of_the_art.yaw_deg_per_m, 0.11);
  EXPECT_EQ(boxes->accumulator["event_window_size"].as<int>(), 15000);
  EXPECT_EQ(boxes->accumulator["slice_method"].as<std::string>(), "time_and_number");
  EXPECT_DOUBLE_EQ(catalog.find("poster_translation")->accumulator["event_contribution"].as<double>(), 0.33);
  const auto& sensor = catalog.sensor("DAVIS240C");
  EXPECT_EQ(sensor.width, 240);
  ASSERT_TRUE(sensor.camera.has_value());
  EXPECT_DOUBLE_EQ(sensor.camera->fx, 200.9354865692783);
  EXPECT_DOUBLE_EQ(sensor.body_T_cam(2, 3), 0.02987307);
  EXPECT_DOUBLE_EQ(sensor.imu.g_norm, 9.81007);
  // The estimator's tuning is inflated over what the device does (which es-sim draws).
  EXPECT_DOUBLE_EQ(sensor.imu.acc_n, 0.02);
  EXPECT_DOUBLE_EQ(sensor.imu_sensor.acc_n, 0.0039);
  EXPECT_GT(sensor.imu.gyr_n, 10 * sensor.imu_sensor.gyr_n);
  EXPECT_EQ(catalog.estimator()["max_cnt"].as<int>(), 100);
}

TEST(Catalog, SyntaxErrorNamesFileAndLine) {
  const auto path = std::filesystem::temp_directory_path() / "es_test_bad_catalog.yaml";
  std::ofstream(path) << "sensors:\n  a: [1, 2\n";
  try {
    es::io::Catalog::load(path);
    FAIL();
  } catch (const es::InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_GT(e.line(), 0u);
  }
}

namespace {
// The InputError `load` throws on a file holding `text` (its file checked), or a failure.
template <typename Load>
es::InputError error_of(const std::string& text, Load load) {
  const auto path = std::filesystem::temp_directory_path() / "es_test_yaml_error.yaml";
  std::ofstream(path) << text;
  try {
    load(path);
  } catch (const es::InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return es::InputError("", "none");
}

es::InputError yaml_error_for(const std::string& text) {
  return error_of(text, [](const std::filesystem::path& p) { es::io::load_yaml_file(p); });
}
}  // namespace

// yaml-cpp reads "{}" and the keys after it as two documents; the keys must not vanish unread.
TEST(Yaml, ASecondDocumentIsAnErrorAtItsLineNotDroppedKeys) {
  const es::InputError e = yaml_error_for("# settings\n{}\nF_threshold: 0.5\n");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_NE(std::string(e.what()).find("one document"), std::string::npos) << e.what();
  const auto path = std::filesystem::temp_directory_path() / "es_test_one_document.yaml";
  std::ofstream(path) << "---\nF_threshold: 0.5\n";
  EXPECT_DOUBLE_EQ(es::io::load_yaml_file(path)["F_threshold"].as<double>(), 0.5);
  std::ofstream(path) << "# only a comment\n";
  EXPECT_TRUE(es::io::load_yaml_file(path).IsNull());
}

// On a line starting with ',' yaml-cpp reads empty documents without end (YAML::Load returned an
// empty node for it; YAML::LoadAll ran out of memory on a fuzzed settings file).
TEST(Yaml, AStrayCommaIsAnErrorNotAnEmptyFileNorAHang) {
  const es::InputError e = yaml_error_for(",accumulator:\n  slice_method: time\n");
  EXPECT_NE(std::string(e.what()).find("valid YAML"), std::string::npos) << e.what();
}

TEST(Catalog, DeviceImuNoiseDefaultsToTheEstimatorsWhenAbsent) {
  const auto path = std::filesystem::temp_directory_path() / "es_test_imu_sensor_catalog.yaml";
  std::ofstream(path) << "sensors:\n  S:\n    width: 10\n    height: 10\n    imu: {acc_n: 0.3, gyr_n: 0.02}\n"
                         "sequences: {}\n";
  const auto catalog = es::io::Catalog::load(path);
  EXPECT_DOUBLE_EQ(catalog.sensor("S").imu_sensor.acc_n, 0.3);
  EXPECT_DOUBLE_EQ(catalog.sensor("S").imu_sensor.gyr_n, 0.02);
}

// The paper's estimator on the twins: the event frames' position is the median of its three
// draws, worked out here from the draws themselves.
TEST(Catalog, VinsFusionEventPositionIsTheMedianOfItsThreeDraws) {
  const std::vector<std::pair<std::string, std::vector<double>>> draws = {
      {"poster_6dof", {60.9, 60.8, 64.2}},         {"boxes_6dof", {804, 804, 1364}},
      {"shapes_6dof", {6.06, 5.64, 7.36}},         {"dynamic_6dof", {38.4, 1.82, 1.13}},
      {"poster_translation", {5.84, 5.81, 5.88}},  {"boxes_translation", {0.567, 0.560, 0.489}},
      {"dynamic_translation", {5150, 3.20, 2.48}}, {"shapes_translation", {2.64, 2.64, 2.64}},
      {"hdr_poster", {10.9, 10.9, 10.9}},          {"hdr_boxes", {0.797, 0.737, 0.814}}};
  const auto catalog = es::io::Catalog::load_default();
  for (auto [name, d] : draws) {
    std::sort(d.begin(), d.end());
    const auto* s = catalog.find(name);
    ASSERT_NE(s, nullptr) << name;
    ASSERT_TRUE(s->vins_fusion.has_value()) << name;
    EXPECT_DOUBLE_EQ(s->vins_fusion->events.position_pct, d[1]) << name;
  }
  // Yaw: a median where it is known, else only the draws' range.
  const auto& poster = *catalog.find("poster_6dof")->vins_fusion;
  EXPECT_FALSE(poster.events.yaw_deg_per_m.has_value());
  ASSERT_TRUE(poster.events.yaw_deg_per_m_range.has_value());
  EXPECT_DOUBLE_EQ(poster.events.yaw_deg_per_m_range->first, 1.2);
  EXPECT_DOUBLE_EQ(poster.events.yaw_deg_per_m_range->second, 1.3);
  EXPECT_DOUBLE_EQ(poster.images.position_pct, 0.595);
  EXPECT_DOUBLE_EQ(*poster.images.yaw_deg_per_m, 0.115);
  const auto& dynamic = *catalog.find("dynamic_6dof")->vins_fusion;
  EXPECT_DOUBLE_EQ(*dynamic.events.yaw_deg_per_m, 0.21);
  EXPECT_DOUBLE_EQ(*dynamic.images.yaw_deg_per_m, 0.025);
  EXPECT_DOUBLE_EQ(*catalog.find("boxes_translation")->vins_fusion->events.yaw_deg_per_m, 0.020);
  EXPECT_DOUBLE_EQ(*catalog.find("dynamic_translation")->vins_fusion->images.yaw_deg_per_m, 0.046);
}

namespace {
// The InputError of a one-sequence catalog whose vins_fusion block (from line 9) is `block`.
es::InputError peer_error_for(const std::string& block) {
  return error_of("sensors:\n  S: {width: 10, height: 10}\n"
                  "sequences:\n  a:\n    sensor: S\n"
                  "    table1: {proposed: {position_pct: 0.2, yaw_deg_per_m: 0.02},\n"
                  "             state_of_the_art: {position_pct: 0.4, yaw_deg_per_m: 0.1}}\n"
                  "    vins_fusion:\n" + block,
                  [](const std::filesystem::path& p) { es::io::Catalog::load(p); });
}
}  // namespace

TEST(Catalog, VinsFusionFiguresAreCheckedAtTheirLine) {
  const std::string images = "      images: {position_pct: 0.5, yaw_deg_per_m: 0.1}\n";
  struct Case {
    std::string events;
    std::size_t line;
    std::string says;
  };
  for (const Case& c : std::vector<Case>{
           {"      events: {position_pct: -1, yaw_deg_per_m: 0.1}\n", 9, "at least 0"},
           {"      events: {position_pct: .nan, yaw_deg_per_m: 0.1}\n", 9, "finite"},
           {"      events: {position_pct: 1}\n", 9, "a yaw"},
           {"      events: {position_pct: 1, yaw_deg_per_m_range: [0.3, 0.2]}\n", 9, "lowest <= highest"},
           {"      events: {position_pct: 1, yaw_deg_per_m_range: [0.2]}\n", 9, "[lowest, highest]"},
           {"      events: {position_pct: 1, yaw_deg_per_m: 0.5, yaw_deg_per_m_range: [0.2, 0.3]}\n", 9, "within"},
           {"      events: {position_pct: 1, yaw: 0.5}\n", 9, "known key"},
           {"      events: {position_pct: one, yaw_deg_per_m: 0.1}\n", 9, "right type"}}) {
    const es::InputError e = peer_error_for(c.events + images);
    EXPECT_EQ(e.line(), c.line) << c.events;
    EXPECT_NE(std::string(e.what()).find(c.says), std::string::npos) << e.what();
  }
  EXPECT_NE(std::string(peer_error_for(images).what()).find("events"), std::string::npos);
  EXPECT_NE(std::string(peer_error_for("      events: {position_pct: 1, yaw_deg_per_m: 0.1}\n" + images +
                                       "      rosbag: {position_pct: 1, yaw_deg_per_m: 0.1}\n").what())
                .find("known key of 'vins_fusion'"),
            std::string::npos);
}
