#include <gtest/gtest.h>

#include "es/core/paths.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "es/core/error.hpp"
#include "es/io/sequence.hpp"
#include "es/io/tum.hpp"
#include "es/sim/simulate.hpp"

namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("es_test_sim_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path write_config(const fs::path& dir, const std::string& extra) {
  const fs::path file = dir / "tiny.yaml";
  std::ofstream(file) << "name: tiny\nseed: 5\nduration_s: 0.15\nscene: {type: poster, distance_m: 1.5, texel_m: 0.004}\n"
                         "motion: {type: analytic, profile: 6dof}\n"
                         "events: {contrast_on: 0.25, contrast_off: 0.25, noise_rate_hz: 1.0}\n"
                      << extra;
  return file;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(SimSequence, WritesTheEcdLayoutThatReadsBack) {
  const fs::path dir = temp_dir("layout");
  const auto config = es::sim::load_sim_config(write_config(dir, ""));
  const auto result = es::sim::simulate(config);
  es::sim::write_sequence(config, result, dir / "seq");
  for (const char* name : {"events.txt", "imu.txt", "groundtruth.txt", "images.txt", "calib.txt", "sim.json"}) {
    EXPECT_TRUE(fs::exists(dir / "seq" / name)) << name;
  }
  es::io::ReadOptions options;
  options.use_cache = false;
  options.require_events = options.require_imu = options.require_groundtruth = options.require_images = options.require_calib = true;
  const es::io::Sequence seq = es::io::read_sequence(dir / "seq", options);
  ASSERT_EQ(seq.events.size(), result.events.size());
  EXPECT_GT(seq.events.size(), 1000u);
  for (std::size_t i = 1; i < seq.events.size(); ++i) ASSERT_LE(seq.events[i - 1].t, seq.events[i].t);
  EXPECT_EQ(seq.events[100].t, result.events[100].t);
  EXPECT_EQ(seq.events.back().x, result.events.back().x);
  EXPECT_EQ(seq.imu.size(), 151u);                 // 1 kHz over 0.15 s, both ends
  EXPECT_EQ(seq.groundtruth.size(), 31u);          // 200 Hz
  EXPECT_EQ(seq.images.size(), 4u);                // 24 Hz: 0, 41.7, 83.3, 125 ms
  EXPECT_EQ(seq.groundtruth[0].t, 0);
  EXPECT_NEAR(seq.calib->fx, config.camera.fx, 1e-9);
  EXPECT_NEAR(seq.calib->k1, config.camera.k1, 1e-12);
  // Ground truth is the camera pose of the motion.
  const es::Trajectory gt = es::io::read_tum(dir / "seq" / "groundtruth.txt");
  EXPECT_LT((gt[20].p - result.groundtruth[20].p).norm(), 1e-8);

  // es-info, when built beside this test, accepts the directory.
  const char* bin = std::getenv("ES_BIN_DIR");
  if (bin != nullptr && fs::exists(fs::path(bin) / "es-info")) {
    const std::string command = (fs::path(bin) / "es-info").string() + " " + (dir / "seq").string() + " > " + (dir / "info.txt").string() + " 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << slurp(dir / "info.txt");
  }
  fs::remove_all(dir);
}

TEST(SimSequence, SameConfigAndSeedGiveIdenticalBytes) {
  const fs::path dir = temp_dir("determinism");
  const auto config = es::sim::load_sim_config(write_config(dir, ""), std::nullopt, 0.08);
  es::sim::write_sequence(config, es::sim::simulate(config), dir / "a");
  es::sim::write_sequence(config, es::sim::simulate(config), dir / "b");
  for (const char* name : {"events.txt", "imu.txt", "groundtruth.txt", "images.txt", "calib.txt", "images/frame_00000001.png"}) {
    EXPECT_EQ(slurp(dir / "a" / name), slurp(dir / "b" / name)) << name;
  }
  const auto other = es::sim::load_sim_config(write_config(dir, ""), 6, 0.08);
  EXPECT_NE(es::sim::simulate(other).events.size(), es::sim::simulate(config).events.size());
  fs::remove_all(dir);
}

TEST(SimSequence, BlackoutSilencesEventsOnly) {
  const fs::path dir = temp_dir("blackout");
  const auto config = es::sim::load_sim_config(write_config(dir, "blackout: [{start_s: 0.05, end_s: 0.1}]\n"));
  const auto result = es::sim::simulate(config);
  std::size_t before = 0, after = 0;
  for (const auto& e : result.events) {
    ASSERT_FALSE(e.t >= 50'000'000 && e.t < 100'000'000) << e.t;
    (e.t < 50'000'000 ? before : after) += 1;
  }
  EXPECT_GT(before, 100u);
  EXPECT_GT(after, 100u);
  EXPECT_EQ(result.imu.size(), 151u);
  EXPECT_EQ(result.groundtruth.size(), 31u);
  fs::remove_all(dir);
}

TEST(SimSequence, BadConfigurationsAreInputErrors) {
  const fs::path dir = temp_dir("errors");
  EXPECT_THROW(es::sim::load_sim_config(write_config(dir, "colour: red\n")), es::InputError);
  EXPECT_THROW(es::sim::load_sim_config(write_config(dir, "blackout: [{start_s: 2, end_s: 1}]\n")), es::InputError);
  EXPECT_THROW(es::sim::load_sim_config(dir / "absent.yaml"), es::InputError);
  std::ofstream(dir / "replay.yaml") << "scene: {type: boxes}\nmotion: {type: replay, file: missing_gt.txt}\n";
  const auto replay = es::sim::load_sim_config(dir / "replay.yaml");
  EXPECT_EQ(replay.replay_file, dir / "missing_gt.txt");
  EXPECT_THROW(es::sim::simulate(replay), es::InputError);
  fs::remove_all(dir);
}

TEST(SimSequence, EveryCatalogTwinConfigurationLoads) {
  // Each paper sequence: its replay twin (the recording's whole ground truth, needs ../shared)
  // under its own name, and the analytic fallback under <name>_analytic.
  for (const char* name : {"dynamic_6dof", "dynamic_translation", "shapes_6dof", "shapes_translation", "boxes_6dof", "boxes_translation",
                           "poster_6dof", "poster_translation", "hdr_poster", "hdr_boxes"}) {
    const fs::path dir = fs::path(ES_TEST_SOURCE_DIR) / "configs" / "sim";
    const auto analytic = es::sim::load_sim_config(dir / (std::string(name) + "_analytic.yaml"));
    EXPECT_EQ(analytic.name, std::string(name) + "_analytic");
    EXPECT_EQ(analytic.motion_type, "analytic");
    EXPECT_DOUBLE_EQ(analytic.duration_s, 60);
    if (!es::shared_dir()) continue;
    const auto replay = es::sim::load_sim_config(dir / (std::string(name) + ".yaml"));
    EXPECT_EQ(replay.name, name);
    EXPECT_EQ(replay.motion_type, "replay");
    EXPECT_GT(replay.duration_s, 59.5) << name;
    EXPECT_LT(replay.duration_s, 60.0) << name;  // not past the recorded motion's end
  }
}

TEST(SimSequence, EveryConfigurationInConfigsSimLoads) {
  // Beyond the catalog twins: the hdr translation scenes and anything added later must stay valid.
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(ES_TEST_SOURCE_DIR) / "configs" / "sim")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string text = entry.path().string();
    std::ifstream in(entry.path());
    const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (content.find("type: replay") != std::string::npos && !es::shared_dir()) continue;  // needs ../shared
    EXPECT_NO_THROW(es::sim::load_sim_config(entry.path())) << text;
    ++loaded;
  }
  EXPECT_GE(loaded, 12);
}
