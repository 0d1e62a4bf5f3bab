// make_vio_config: defaults from sequences.yaml, overrides by VINS names, errors that name the file
// and the key.
#include <gtest/gtest.h>

#include <string>

#include <yaml-cpp/yaml.h>

#include "es/core/error.hpp"
#include "es/io/catalog.hpp"
#include "es/vio/run.hpp"
#include "es/vio/run_settings.hpp"

namespace es::vio {
namespace {

const io::Catalog& catalog() {
  static const io::Catalog c = io::Catalog::load_default();
  return c;
}

TEST(VioConfig, DefaultsComeFromTheCatalog) {
  const VioConfig c = make_vio_config(catalog(), "DAVIS240C", YAML::Node(), "");
  const YAML::Node& estimator = catalog().estimator();
  EXPECT_EQ(c.tracker.max_cnt, estimator["max_cnt"].as<int>());
  EXPECT_EQ(c.window.max_num_iterations, estimator["max_num_iterations"].as<int>());
  EXPECT_DOUBLE_EQ(c.window.function_tolerance, estimator["function_tolerance"].as<double>());
  EXPECT_DOUBLE_EQ(c.window.keyframe_parallax, estimator["keyframe_parallax"].as<double>());
  EXPECT_EQ(c.camera.width, 240);
  EXPECT_EQ(c.camera.height, 180);
}

// The block's `events:` / `images:` maps go over its own keys for that frame kind only, and the
// caller's overrides over both.
TEST(VioConfig, TheFrameKindsMapGoesOverTheBlock) {
  const YAML::Node& estimator = catalog().estimator();
  ASSERT_TRUE(estimator["events"]) << "sequences.yaml's estimator block has no events: map";
  const bool common = estimator["sfm_gyro_bias"].as<bool>();
  const bool for_events = estimator["events"]["sfm_gyro_bias"].as<bool>();
  ASSERT_NE(common, for_events) << "the test needs the events: map to change sfm_gyro_bias";
  auto sfm_gyro_bias = [](const VioConfig& c) { return c.initialization.sfm.estimate_gyro_bias; };
  EXPECT_EQ(sfm_gyro_bias(make_vio_config(catalog(), "DAVIS240C", YAML::Node(), "", "events")), for_events);
  EXPECT_EQ(sfm_gyro_bias(make_vio_config(catalog(), "DAVIS240C", YAML::Node(), "", "images")), common);
  const YAML::Node overrides = YAML::Load(common ? "{sfm_gyro_bias: true}" : "{sfm_gyro_bias: false}");
  EXPECT_EQ(sfm_gyro_bias(make_vio_config(catalog(), "DAVIS240C", overrides, "vio.yaml", "events")), common);
  RunOverrides image_frames;
  image_frames.frames = FrameKind::images;
  const RunSettings images = resolve(catalog(), "shapes_translation", image_frames);
  EXPECT_EQ(sfm_gyro_bias(images.vio), common);
  EXPECT_EQ(sfm_gyro_bias(resolve(catalog(), "shapes_translation", RunOverrides{}).vio), for_events);
}

// The catalog takes VINS-Mono's paper's keyframe rule for images only (session 16's screens).
TEST(VioConfig, TheKeyframeParallaxIsDerotatedOnImagesOnly) {
  EXPECT_FALSE(VioConfig{}.window.keyframe_parallax_derotated);
  EXPECT_TRUE(make_vio_config(catalog(), "DAVIS240C", YAML::Node(), "", "images").window.keyframe_parallax_derotated);
  EXPECT_FALSE(make_vio_config(catalog(), "DAVIS240C", YAML::Node(), "", "events").window.keyframe_parallax_derotated);
  const YAML::Node off = YAML::Load("{keyframe_parallax_derotated: false}");
  EXPECT_FALSE(make_vio_config(catalog(), "DAVIS240C", off, "vio.yaml", "images").window.keyframe_parallax_derotated);
}

TEST(VioConfig, OverridesReplaceTheDefaults) {
  const YAML::Node overrides =
      YAML::Load("{max_cnt: 150, function_tolerance: 1.0e-6, flow_back: false, td: 0.01, sfm_gyro_bias: false}");
  const VioConfig c = make_vio_config(catalog(), "DAVIS240C", overrides, "vio.yaml");
  EXPECT_FALSE(c.initialization.sfm.estimate_gyro_bias);
  EXPECT_EQ(c.tracker.max_cnt, 150);
  EXPECT_DOUBLE_EQ(c.window.function_tolerance, 1e-6);
  EXPECT_FALSE(c.tracker.flow_back);
  EXPECT_DOUBLE_EQ(c.td, 0.01);
}

// The front end's keys reach the tracker as they are given; unset, the tracker keeps its own defaults.
TEST(VioConfig, TrackerKeysReachTheTracker) {
  const TrackerOptions defaults;
  const TrackerOptions unset = make_vio_config(catalog(), "DAVIS240C", YAML::Node(), "", "images").tracker;
  EXPECT_EQ(unset.window_px, defaults.window_px);
  EXPECT_EQ(unset.pyramid_levels, defaults.pyramid_levels);
  EXPECT_EQ(unset.block_size, defaults.block_size);
  EXPECT_DOUBLE_EQ(unset.flow_back_max_px, defaults.flow_back_max_px);
  EXPECT_DOUBLE_EQ(unset.quality_level, defaults.quality_level);
  EXPECT_DOUBLE_EQ(unset.blur_sigma_px, defaults.blur_sigma_px);
  EXPECT_EQ(unset.equalize, defaults.equalize);
  const YAML::Node overrides = YAML::Load(
      "{klt_window_px: 15, klt_pyramid_levels: 4, flow_back_max_px: 0.3, quality_level: 0.02, block_size: 5, "
      "blur_sigma_px: 0.8, equalize: true}");
  const TrackerOptions t = make_vio_config(catalog(), "DAVIS240C", overrides, "vio.yaml").tracker;
  EXPECT_EQ(t.window_px, 15);
  EXPECT_EQ(t.pyramid_levels, 4);
  EXPECT_EQ(t.block_size, 5);
  EXPECT_DOUBLE_EQ(t.flow_back_max_px, 0.3);
  EXPECT_DOUBLE_EQ(t.quality_level, 0.02);
  EXPECT_DOUBLE_EQ(t.blur_sigma_px, 0.8);
  EXPECT_TRUE(t.equalize);
}

// The catalog's events: map sets the backward check's bound for event frames only.
TEST(VioConfig, EventFramesHoldTheirOwnBackwardCheck) {
  const YAML::Node& estimator = catalog().estimator();
  ASSERT_TRUE(estimator["events"]["flow_back_max_px"]) << "the events: map has no flow_back_max_px";
  const double for_events = estimator["events"]["flow_back_max_px"].as<double>();
  EXPECT_DOUBLE_EQ(make_vio_config(catalog(), "DAVIS240C", YAML::Node(), "", "events").tracker.flow_back_max_px,
                   for_events);
  EXPECT_DOUBLE_EQ(make_vio_config(catalog(), "DAVIS240C", YAML::Node(), "", "images").tracker.flow_back_max_px,
                   TrackerOptions{}.flow_back_max_px);
}

/// The InputError that make_vio_config throws for `overrides_yaml` from vio.yaml, as text and file.
struct CaughtError {
  bool thrown = false;
  std::string file, message;
};
CaughtError error_for(const char* overrides_yaml) {
  try {
    make_vio_config(catalog(), "DAVIS240C", YAML::Load(overrides_yaml), "vio.yaml");
  } catch (const InputError& e) {
    return {true, e.file(), e.what()};
  }
  return {};
}

TEST(VioConfig, UnknownKeyIsAnErrorNamingFileAndKey) {
  const CaughtError e = error_for("{max_count: 150}");
  ASSERT_TRUE(e.thrown) << "no error";
  EXPECT_EQ(e.file, "vio.yaml");
  EXPECT_NE(e.message.find("max_count"), std::string::npos) << e.message;
}

TEST(VioConfig, NonPositiveToleranceIsAnError) {
  const CaughtError e = error_for("{function_tolerance: 0}");
  ASSERT_TRUE(e.thrown) << "no error";
  EXPECT_NE(e.message.find("function_tolerance"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("positive"), std::string::npos) << e.message;
}

// The reprojection weight is 460 / pixel_sigma_px; VINS-Mono's 1.5 unless set, and positive.
TEST(VioConfig, ThePixelSigmaIsVinsMonosUnlessSetAndPositive) {
  EXPECT_DOUBLE_EQ(make_vio_config(catalog(), "DAVIS240C", YAML::Node(), "", "events").window.pixel_sigma_px, 1.5);
  const YAML::Node three = YAML::Load("{pixel_sigma_px: 3}");
  EXPECT_DOUBLE_EQ(make_vio_config(catalog(), "DAVIS240C", three, "vio.yaml").window.pixel_sigma_px, 3.0);
  const CaughtError e = error_for("{pixel_sigma_px: 0}");
  ASSERT_TRUE(e.thrown) << "no error";
  EXPECT_NE(e.message.find("pixel_sigma_px"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("positive"), std::string::npos) << e.message;
}

// Huber unless set; VINS-Mono's Cauchy by name; anything else an error naming the key and the choices.
TEST(VioConfig, TheReprojectionLossIsHuberOrCauchy) {
  EXPECT_EQ(make_vio_config(catalog(), "DAVIS240C", YAML::Node(), "", "events").window.reprojection_loss, "huber");
  const YAML::Node cauchy = YAML::Load("{reprojection_loss: cauchy}");
  EXPECT_EQ(make_vio_config(catalog(), "DAVIS240C", cauchy, "vio.yaml").window.reprojection_loss, "cauchy");
  const CaughtError e = error_for("{reprojection_loss: tukey}");
  ASSERT_TRUE(e.thrown) << "no error";
  EXPECT_NE(e.message.find("reprojection_loss"), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("huber or cauchy"), std::string::npos) << e.message;
}

TEST(VioConfig, BadTrackerKeysAreErrors) {
  for (const char* bad : {"{klt_window_px: 2}", "{klt_pyramid_levels: -1}", "{flow_back_max_px: 0}",
                          "{klt_predicted_levels: -2}", "{klt_max_iterations: 0}",
                          "{quality_level: -0.1}", "{block_size: 0}", "{blur_sigma_px: -1}"}) {
    const CaughtError e = error_for(bad);
    ASSERT_TRUE(e.thrown) << bad;
    const std::string key = std::string(bad).substr(1, std::string(bad).find(':') - 1);
    EXPECT_NE(e.message.find(key), std::string::npos) << e.message;
  }
}

TEST(VioConfig, TheSolvableTrackRuleKeysAreCheckedAgainstTheWindow) {
  const VioConfig c = make_vio_config(catalog(), "DAVIS240C", YAML::Load("{track_min_observations: 2, track_start_margin: 2}"),
                                      "vio.yaml");
  EXPECT_EQ(c.window.track_min_observations, 2);
  EXPECT_EQ(c.window.track_start_margin, 2);
  EXPECT_EQ(to_yaml(c)["track_min_observations"].as<int>(), 2);
  for (const char* bad : {"{track_min_observations: 1}", "{track_start_margin: -1}",
                          "{window_size: 6, track_start_margin: 5}"}) {
    const CaughtError e = error_for(bad);
    ASSERT_TRUE(e.thrown) << bad;
    EXPECT_EQ(e.file, "vio.yaml") << bad;
    const std::string key = std::string(bad).find("min_obs") != std::string::npos ? "track_min_observations"
                                                                                    : "track_start_margin";
    EXPECT_NE(e.message.find(key), std::string::npos) << e.message;
  }
}

TEST(VioConfig, RotationCompensationNeedsStepDecay) {
  RunOverrides overrides;
  overrides.vio = YAML::Load("{compensate_rotation: true}");
  overrides.vio_file = "vio.yaml";
  EXPECT_TRUE(resolve(catalog(), "poster_6dof", overrides).vio.compensate_rotation);
  overrides.accumulator = YAML::Load("{decay_function: exponential, decay_param: 0.05}");
  overrides.accumulator_file = "settings.yaml";
  try {
    resolve(catalog(), "poster_6dof", overrides);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "settings.yaml");
    EXPECT_NE(std::string(e.what()).find("compensate_rotation"), std::string::npos) << e.what();
  }
  overrides.frames = FrameKind::images;  // images are not drawn from events: nothing to compensate
  EXPECT_NO_THROW(resolve(catalog(), "poster_6dof", overrides));
}

// The catalog's events: map turns the compensation on for the Table 2 frames (step decay); a sweep
// over the decay functions then runs the others without it, and says so, instead of failing.
TEST(VioConfig, TheCatalogsCompensationStandsAsideForOtherDecays) {
  RunOverrides overrides;
  const RunSettings table2 = resolve(catalog(), "poster_6dof", overrides);
  EXPECT_TRUE(table2.vio.compensate_rotation);
  EXPECT_TRUE(table2.notes.empty());
  overrides.accumulator = YAML::Load("{decay_function: linear, decay_param: 0.05}");
  overrides.accumulator_file = "grid.yaml";
  const RunSettings linear = resolve(catalog(), "poster_6dof", overrides);
  EXPECT_FALSE(linear.vio.compensate_rotation);
  ASSERT_EQ(linear.notes.size(), 1u);
  EXPECT_NE(linear.notes[0].find("linear"), std::string::npos) << linear.notes[0];
  EXPECT_FALSE(to_yaml(linear)["vio"]["compensate_rotation"].as<bool>());
  overrides.frames = FrameKind::images;  // the images: map does not turn it on
  EXPECT_FALSE(resolve(catalog(), "poster_6dof", overrides).vio.compensate_rotation);
}

}  // namespace
}  // namespace es::vio
