#include <gtest/gtest.h>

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
// What load_yaml_file says of a file holding `text`: its InputError (file checked), or a failure.
es::InputError yaml_error_for(const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / "es_test_yaml_error.yaml";
  std::ofstream(path) << text;
  try {
    es::io::load_yaml_file(path);
  } catch (const es::InputError& e) {
    EXPECT_EQ(e.file(), path.string());
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return es::InputError("", "none");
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
