// The components' options: each reads back what it writes (its own keys, and only those), their
// keys together are the estimator's setting names as sweeps and --vio files spell them, and a bad
// or unknown key is an error naming the file, the line and the key.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "es/core/error.hpp"
#include "es/io/catalog.hpp"
#include "es/vio/vio_config.hpp"

namespace es::vio {
namespace {

/// What `options` writes, as text: equal texts are equal keyed settings.
template <typename Options>
std::string written(const Options& options) {
  YAML::Node map(YAML::NodeType::Map);
  options.write(map);
  return YAML::Dump(map);
}

/// Writes `changed` (every keyed setting off its default), reads that into a default struct, and
/// expects the two to write the same: each key is read into the field it was written from.
template <typename Options>
void expect_round_trip(const Options& changed) {
  ASSERT_NE(written(changed), written(Options{})) << "the test's values are the defaults";
  YAML::Node map(YAML::NodeType::Map);
  changed.write(map);
  std::set<std::string> keys;
  for (const auto& entry : map) keys.insert(entry.first.as<std::string>());
  EXPECT_EQ(keys, Options::keys());
  Options back;
  back.read(YAML::Load(YAML::Dump(map)), "options.yaml");
  EXPECT_EQ(written(back), written(changed));
}

/// Every keyed field of each component changed from its default, so that a key read into the wrong
/// field, or not read, shows.
TrackerOptions changed_tracker() {
  TrackerOptions t;
  t.max_cnt = 150;
  t.min_dist = 12;
  t.F_threshold = 0.98;
  t.flow_back = false;
  t.pyramid_levels = 4;
  t.window_px = 15;
  t.predicted_pyramid_levels = 1;
  t.max_iterations = 20;
  t.flow_back_max_px = 0.25;
  t.quality_level = 0.02;
  t.block_size = 5;
  t.blur_sigma_px = 0.8;
  t.equalize = true;
  t.anchor_refine_max_px = 1;
  t.predict_with_depth = true;
  t.outlier_mask_px = 12;
  t.outlier_mask_frames = 45;
  t.outlier_mask_cluster = 3;
  return t;
}

WindowOptions changed_window() {
  WindowOptions w;
  w.window_size = 8;
  w.keyframe_parallax = 12;
  w.keyframe_parallax_derotated = true;
  w.pixel_sigma_px = 3;
  w.reprojection_loss = "cauchy";
  w.max_num_iterations = 8;
  w.function_tolerance = 1e-6;
  w.outlier_reprojection_px = 5;
  w.track_min_observations = 2;
  w.track_start_margin = 2;
  return w;
}

ImuOptions changed_imu() {
  ImuOptions i;
  i.noise = {0.04, 0.004, 0.0004, 2e-5};
  i.g_norm = 9.8;
  return i;
}

InitializationOptions changed_initialization() {
  InitializationOptions i;
  i.sfm.estimate_gyro_bias = false;
  return i;
}

TEST(VioOptions, TheTrackerReadsBackWhatItWrites) { expect_round_trip(changed_tracker()); }
TEST(VioOptions, TheWindowReadsBackWhatItWrites) { expect_round_trip(changed_window()); }
TEST(VioOptions, TheImuNoiseReadsBackWhatItWrites) { expect_round_trip(changed_imu()); }
TEST(VioOptions, TheInitializationReadsBackWhatItWrites) { expect_round_trip(changed_initialization()); }

// A component takes its own keys from a map that holds every component's, and leaves the others.
TEST(VioOptions, AComponentReadsOnlyItsOwnKeys) {
  YAML::Node all(YAML::NodeType::Map);
  changed_tracker().write(all);
  changed_window().write(all);
  changed_imu().write(all);
  changed_initialization().write(all);
  TrackerOptions tracker;
  tracker.read(all, "options.yaml");
  EXPECT_EQ(written(tracker), written(changed_tracker()));
  ImuOptions imu;
  imu.read(all, "options.yaml");
  EXPECT_EQ(written(imu), written(changed_imu()));
  WindowOptions window;
  window.read(YAML::Load("{max_cnt: 150, acc_n: 0.04}"), "options.yaml");
  EXPECT_EQ(written(window), written(WindowOptions{}));
}

// The names sweeps, the catalog and --vio files use, as they have always been spelled; each
// belongs to one component (or the rig), and to_yaml records every one of them.
TEST(VioOptions, TheComponentsKeysAreTheSettingNames) {
  const std::set<std::string> names = {
      "max_cnt", "min_dist", "F_threshold", "flow_back", "keyframe_parallax", "max_num_iterations", "window_size",
      "acc_n", "gyr_n", "acc_w", "gyr_w", "g_norm", "estimate_td", "td", "body_T_cam", "frame_rate_hz",
      "function_tolerance", "sfm_gyro_bias", "klt_window_px", "klt_pyramid_levels", "flow_back_max_px",
      "quality_level", "block_size", "blur_sigma_px", "anchor_refine_max_px", "outlier_reprojection_px",
      "predict_with_depth", "track_min_observations", "track_start_margin", "compensate_rotation",
      "pixel_sigma_px", "reprojection_loss", "equalize", "keyframe_parallax_derotated",
      "klt_predicted_levels", "klt_max_iterations", "outlier_mask_px", "outlier_mask_frames", "outlier_mask_cluster"};
  EXPECT_EQ(vio_setting_keys(), names);
  std::size_t component_keys = 0;
  for (const auto* keys :
       {&TrackerOptions::keys(), &WindowOptions::keys(), &ImuOptions::keys(), &InitializationOptions::keys()}) {
    component_keys += keys->size();
    for (const std::string& key : *keys) EXPECT_TRUE(names.count(key)) << key;
  }
  const std::set<std::string> rig = {"body_T_cam", "estimate_td", "td", "frame_rate_hz", "compensate_rotation"};
  EXPECT_EQ(component_keys + rig.size(), names.size()) << "a key belongs to two components";
  std::set<std::string> recorded;
  for (const auto& entry : to_yaml(VioConfig{})) recorded.insert(entry.first.as<std::string>());
  std::set<std::string> expected = names;
  expected.insert("camera");
  EXPECT_EQ(recorded, expected);
}

// A run's record, given back as overrides, resolves to the same settings.
TEST(VioOptions, ARunsRecordReadsBackAsOverrides) {
  const io::Catalog catalog = io::Catalog::load_default();
  VioConfig config = make_vio_config(catalog, "DAVIS240C", YAML::Node(), "", "images");
  config.tracker = changed_tracker();
  config.window = changed_window();
  config.imu = changed_imu();
  config.initialization = changed_initialization();
  config.td = 0.004;
  config.compensate_rotation = true;
  YAML::Node record = to_yaml(config);
  record.remove("camera");  // the sensor's calibration, not a key
  const VioConfig back = make_vio_config(catalog, "DAVIS240C", YAML::Load(YAML::Dump(record)), "record.yaml");
  EXPECT_EQ(YAML::Dump(to_yaml(back)), YAML::Dump(to_yaml(config)));
}

/// The InputError make_vio_config throws for overrides `text` read from over.yaml.
InputError error_for(const std::string& text) {
  const io::Catalog catalog = io::Catalog::load_default();
  try {
    make_vio_config(catalog, "DAVIS240C", YAML::Load(text), "over.yaml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << text;
  return InputError("", "");
}

// Unknown keys, and bad values of each component's keys, name the file, the line and the key.
TEST(VioOptions, BadKeysNameTheFileTheLineAndTheKey) {
  for (const auto& [text, key] : std::initializer_list<std::pair<const char*, const char*>>{
           {"window_size: 10\nmax_count: 150\n", "max_count"},       // unknown
           {"window_size: 10\nmax_cnt: 0\n", "max_cnt"},             // tracker
           {"window_size: 10\nklt_window_px: 2\n", "klt_window_px"},  // tracker
           {"max_cnt: 100\nwindow_size: 3\n", "window_size"},        // window
           {"max_cnt: 100\nreprojection_loss: tukey\n", "reprojection_loss"},
           {"max_cnt: 100\nacc_n: -1\n", "acc_n"},                   // IMU noise
           {"max_cnt: 100\nsfm_gyro_bias: perhaps\n", "sfm_gyro_bias"},  // initialization
           {"max_cnt: 100\nbody_T_cam: [1, 0, 0]\n", "body_T_cam"}}) {   // rig
    const InputError e = error_for(text);
    EXPECT_EQ(e.file(), "over.yaml") << text;
    EXPECT_EQ(e.line(), 2u) << text;
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace es::vio
