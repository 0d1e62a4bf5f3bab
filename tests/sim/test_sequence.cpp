#include <gtest/gtest.h>

#include "es/core/paths.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "es/core/error.hpp"
#include "es/io/catalog.hpp"
#include "es/io/events_text.hpp"
#include "es/io/sequence.hpp"
#include "es/io/tum.hpp"
#include "es/sim/renderer.hpp"
#include "es/sim/simulate.hpp"

#include <opencv2/core.hpp>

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
  es::Events events;
  const auto result = es::sim::simulate(config, events);
  const auto written = es::sim::render_sequence(config, dir / "seq");
  EXPECT_EQ(written.event_count, events.size());
  EXPECT_EQ(result.event_count, events.size());
  for (const char* name : {"events.txt", "imu.txt", "groundtruth.txt", "images.txt", "calib.txt", "sim.json"}) {
    EXPECT_TRUE(fs::exists(dir / "seq" / name)) << name;
  }
  es::io::ReadOptions options;
  options.use_cache = false;
  options.require_events = options.require_imu = options.require_groundtruth = options.require_images = options.require_calib = true;
  const es::io::Sequence seq = es::io::read_sequence(dir / "seq", options);
  ASSERT_EQ(seq.events.size(), events.size());
  EXPECT_GT(seq.events.size(), 1000u);
  for (std::size_t i = 1; i < seq.events.size(); ++i) ASSERT_LE(seq.events[i - 1].t, seq.events[i].t);
  EXPECT_EQ(seq.events[100].t, events[100].t);
  EXPECT_EQ(seq.events.back().x, events.back().x);
  for (const auto& entry : fs::directory_iterator(dir / "seq")) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();  // no temporary left
  }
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

TEST(SimSequence, ImagePathsAreRelativeToTheSequenceWhenItsDirectoryIsRelative) {
  // es-sim --out d/twin once wrote "d/twin/images/..." into images.txt, which no reader resolves.
  const fs::path dir = temp_dir("relative");
  const auto config = es::sim::load_sim_config(write_config(dir, ""), std::nullopt, 0.05);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  es::sim::render_sequence(config, fs::path("out") / "seq");
  fs::current_path(cwd);
  const std::string listing = slurp(dir / "out" / "seq" / "images.txt");
  EXPECT_EQ(listing.substr(0, listing.find('\n')), "0.000000000 images/frame_00000000.png");
  es::io::ReadOptions options;
  options.use_cache = false;
  options.require_images = true;
  cv::Mat gray;
  es::io::load_image_gray(es::io::read_sequence(dir / "out" / "seq", options).images.front(), gray);
  EXPECT_EQ(gray.cols, config.camera.width);
  fs::remove_all(dir);
}

TEST(SimSequence, SameConfigAndSeedGiveIdenticalBytes) {
  const fs::path dir = temp_dir("determinism");
  const auto config = es::sim::load_sim_config(write_config(dir, ""), std::nullopt, 0.08);
  es::sim::render_sequence(config, dir / "a");
  es::sim::render_sequence(config, dir / "b");
  for (const char* name : {"events.txt", "imu.txt", "groundtruth.txt", "images.txt", "calib.txt", "sim.json", "images/frame_00000001.png"}) {
    EXPECT_EQ(slurp(dir / "a" / name), slurp(dir / "b" / name)) << name;
  }
  EXPECT_GT(slurp(dir / "a" / "events.txt").size(), 10000u);
  // The streamed events.txt holds the same bytes as the events collected in memory.
  es::Events events;
  es::sim::simulate(config, events);
  std::string text;
  es::io::append_events_text(text, events.data(), events.size());
  EXPECT_EQ(text, slurp(dir / "a" / "events.txt"));
  const auto other = es::sim::load_sim_config(write_config(dir, ""), 6, 0.08);
  es::sim::render_sequence(other, dir / "c");
  EXPECT_NE(slurp(dir / "c" / "events.txt"), slurp(dir / "a" / "events.txt"));
  fs::remove_all(dir);
}

TEST(SimSequence, BlackoutSilencesEventsOnly) {
  const fs::path dir = temp_dir("blackout");
  const auto config = es::sim::load_sim_config(write_config(dir, "blackout: [{start_s: 0.05, end_s: 0.1}]\n"));
  es::Events events;
  const auto result = es::sim::simulate(config, events);
  std::size_t before = 0, after = 0;
  for (const auto& e : events) {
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
  EXPECT_THROW(es::sim::render_sequence(replay, dir / "replay"), es::InputError);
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

namespace {

// A twin of the dot scene (few events, quick) moving briskly, with the DAVIS240C's defaults.
es::sim::SimConfig brisk_config(const fs::path& dir, const std::string& extra, double duration_s) {
  const fs::path file = dir / "brisk.yaml";
  std::ofstream(file) << "name: brisk\nseed: 9\nscene: {type: dot}\n"
                         "motion: {type: analytic, profile: 6dof, rotation_amplitude_deg: 15, f_start_hz: 1.5, f_end_hz: 2.5, ramp_s: 3}\n"
                      << extra;
  return es::sim::load_sim_config(file, std::nullopt, duration_s);
}

}  // namespace

TEST(SimSequence, TheImuDrawsTheDevicesFiguresNotTheEstimators) {
  const fs::path dir = temp_dir("imu_sensor");
  const auto config = brisk_config(dir, "", 1.0);
  const es::io::Catalog catalog = es::io::Catalog::load_default();  // outlives the reference below
  const auto& sensor = catalog.sensor("DAVIS240C");
  EXPECT_EQ(config.imu.acc_n, sensor.imu_sensor.acc_n);
  EXPECT_EQ(config.imu.gyr_n, sensor.imu_sensor.gyr_n);
  EXPECT_EQ(config.imu.acc_w, sensor.imu_sensor.acc_w);
  EXPECT_EQ(config.imu.gyr_w, sensor.imu_sensor.gyr_w);
  EXPECT_NE(config.imu.gyr_n, sensor.imu.gyr_n);
  // The IMU 2.5 ms behind the events is the sensor's default, a field apart from the estimator's
  // td (which holds the same Kalibr calibration: es-sim never reads it).
  EXPECT_DOUBLE_EQ(config.imu.time_offset_s, 0.0025);
  EXPECT_DOUBLE_EQ(sensor.td_s, 0.0025);
  EXPECT_DOUBLE_EQ(brisk_config(dir, "imu: {time_offset_s: 0}\n", 1.0).imu.time_offset_s, 0.0);
  fs::remove_all(dir);
}

TEST(SimSequence, TheImuDelayIsRecoveredByCrossCorrelatingTheGyroscopeWithTheGroundTruth) {
  // The ground truth's angular rate by finite differences of its 200 Hz rotations, in the body
  // frame, at the midpoints; the gyroscope (1 kHz, noisy, biased) against it shifted by each lag
  // from -10 to +10 ms in 0.1 ms steps, after removing both means: the lag of the largest
  // correlation is the IMU's delay.
  const fs::path dir = temp_dir("imu_delay");
  const auto config = brisk_config(dir, "sampling: {max_dt_s: 0.05}\nimages: {exposure_s: 0}\n", 2.5);
  const auto result = es::sim::simulate(config, [](const es::Event*, std::size_t) {});
  const Eigen::Matrix3d R_bc = config.body_T_cam.topLeftCorner<3, 3>();
  std::vector<double> mid_t;
  std::vector<Eigen::Vector3d> rate;
  for (std::size_t k = 0; k + 1 < result.groundtruth.size(); ++k) {
    const auto& a = result.groundtruth[k];
    const auto& b = result.groundtruth[k + 1];
    const double dt = es::to_seconds(b.t - a.t);
    const Eigen::AngleAxisd delta(a.q.conjugate() * b.q);  // camera frame
    mid_t.push_back(0.5 * es::to_seconds(a.t + b.t));
    rate.push_back(R_bc * (delta.angle() / dt * delta.axis()));
  }
  auto truth_at = [&](double t) {  // linear between the midpoints
    const auto it = std::upper_bound(mid_t.begin(), mid_t.end(), t);
    const std::size_t j = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - mid_t.begin(), 1, static_cast<std::ptrdiff_t>(mid_t.size()) - 1));
    const double w = (t - mid_t[j - 1]) / (mid_t[j] - mid_t[j - 1]);
    return Eigen::Vector3d((1 - w) * rate[j - 1] + w * rate[j]);
  };
  double best_lag = 0, best = -2;
  for (int step = -100; step <= 100; ++step) {
    const double lag = step * 1e-4;
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;
    Eigen::Vector3d mean_g = Eigen::Vector3d::Zero(), mean_t = Eigen::Vector3d::Zero();
    for (const auto& s : result.imu) {
      const double t = es::to_seconds(s.t) - lag;
      if (t < 0.1 || t > 2.4) continue;
      pairs.emplace_back(s.gyr, truth_at(t));
      mean_g += s.gyr;
      mean_t += pairs.back().second;
    }
    mean_g /= static_cast<double>(pairs.size());
    mean_t /= static_cast<double>(pairs.size());
    double gt = 0, gg = 0, tt = 0;
    for (const auto& [g, t] : pairs) {
      gt += (g - mean_g).dot(t - mean_t);
      gg += (g - mean_g).squaredNorm();
      tt += (t - mean_t).squaredNorm();
    }
    const double correlation = gt / std::sqrt(gg * tt);
    if (correlation > best) best = correlation, best_lag = lag;
  }
  EXPECT_NEAR(best_lag, 0.0025, 0.0005) << "correlation " << best;
  EXPECT_GT(best, 0.99);
  fs::remove_all(dir);
}

TEST(SimSequence, ImagePixelsRoundToTheNearestLevelHalvesUp) {
  // Against the libm rounding it replaces: every half and its neighbours, the ends, out of range.
  std::vector<double> values{0.0, -0.0, -0.3, -0.5, -0.7, -1e300, 255.0, 255.49999999999997, 255.5, 256.0, 1e300,
                             std::numeric_limits<double>::infinity()};
  for (int k = 0; k <= 512; ++k) {
    const double x = 0.5 * k;
    values.insert(values.end(), {x, std::nextafter(x, -1.0), std::nextafter(x, 1e9), x + 0.25});
  }
  for (const double x : values) {
    const long expected = std::clamp(std::lround(std::min(x, 1e9)), 0L, 255L);
    EXPECT_EQ(es::sim::round_to_8bit(x), expected) << x;
  }
}

TEST(SimSequence, ApsFramesIntegrateTheirExposure) {
  // Under brisk motion a 20 ms exposure blurs: less gradient energy (sum of squared differences
  // of neighbours; the sum of absolute ones is kept by a blur across a monotone edge).
  const fs::path dir = temp_dir("aps");
  auto gradient = [](const std::vector<std::uint8_t>& f, int w, int h) {
    double sum = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 1; x < w; ++x) sum += std::pow(f[static_cast<std::size_t>(y * w + x)] - f[static_cast<std::size_t>(y * w + x - 1)], 2);
    return sum;
  };
  const std::string sampling = "sampling: {max_dt_s: 0.05}\n";
  const auto sharp = es::sim::simulate(brisk_config(dir, sampling + "images: {exposure_s: 0}\n", 0.5), [](const es::Event*, std::size_t) {});
  const auto blurred =
      es::sim::simulate(brisk_config(dir, sampling + "images: {exposure_s: 0.02}\n", 0.5), [](const es::Event*, std::size_t) {});
  ASSERT_EQ(sharp.images.size(), 13u);  // 24 Hz over 0.5 s, both ends
  ASSERT_EQ(blurred.images.size(), 13u);
  const auto& camera = brisk_config(dir, "", 0.5).camera;
  double sharp_sum = 0, blurred_sum = 0;
  for (std::size_t k = 3; k < 13; ++k) {
    sharp_sum += gradient(sharp.images[k], camera.width, camera.height);
    blurred_sum += gradient(blurred.images[k], camera.width, camera.height);
  }
  EXPECT_GT(sharp_sum, 0);
  EXPECT_LT(blurred_sum, 0.9 * sharp_sum);
  EXPECT_THROW(brisk_config(dir, "images: {rate_hz: 24, exposure_s: 0.05}\n", 0.5), es::InputError);  // longer than a frame
  fs::remove_all(dir);
}

namespace {

// The dynamic scene (a desk with a person walking behind it), seen from the base pose, with the
// camera moving (`still`: false) or still, over 0.1 s from the time the person is nearest the view's centre.
es::sim::SimConfig desk_config(const fs::path& dir, bool person, bool still) {
  const fs::path file = dir / (std::string(person ? "person" : "empty") + (still ? "_still" : "") + ".yaml");
  std::ofstream(file) << "name: desk\nseed: 11\nduration_s: 0.1\n"
                      << "scene: {type: desk, distance_m: 1.2, texel_m: 0.004, person: " << (person ? "true" : "false") << "}\n"
                      << "motion: {type: analytic, profile: 6dof"
                      << (still ? ", translation_amplitude_m: 0, rotation_amplitude_deg: 0" : "") << "}\n"
                      << "events: {contrast_on: 0.2, contrast_off: 0.2, noise_rate_hz: 0.05}\n";
  return es::sim::load_sim_config(file);
}

// When the person's path is nearest x = 0 in the first 30 s.
double person_centred_time(const es::sim::MovingBody& body) {
  double best_t = 0, best_x = 1e9;
  for (double t = 0; t < 30; t += 0.05) {
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
    body.pose(t, R, p);
    if (std::abs(p.x()) < best_x) best_x = std::abs(p.x()), best_t = t;
  }
  return best_t;
}

// Pixels whose ray meets one of the person's rectangles at some time of [start, start + 0.1 s]
// (every 0.5 ms), grown by 2 px.
std::vector<char> person_pixels(const es::sim::SimConfig& config) {
  const auto built = es::sim::build_scene(config.scene, es::sim::stream_seed(config.seed, 1));
  const es::sim::Motion motion = es::sim::make_motion(config, built);
  const es::sim::Renderer renderer(config.camera, built.scene);
  const int w = config.camera.width, h = config.camera.height;
  std::vector<char> hit(static_cast<std::size_t>(w * h), 0);
  for (double t = 0; t <= config.duration_s + 1e-9; t += 5e-4) {
    const auto s = motion.state(t);
    es::sim::Renderer::Frame frame;
    renderer.prepare(s.R, s.p, frame, t + config.start_s);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        std::uint8_t surface = 0;
        renderer.shade(frame, renderer.tile_mask(frame, renderer.tile_of(x, y)), x, y, surface);
        if (surface != es::sim::Renderer::kNoSurface && built.scene.rects[surface].body >= 0) hit[static_cast<std::size_t>(y * w + x)] = 1;
      }
    }
  }
  std::vector<char> grown(hit.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int u = x + dx, v = y + dy;
          if (u >= 0 && v >= 0 && u < w && v < h && hit[static_cast<std::size_t>(v * w + u)]) grown[static_cast<std::size_t>(y * w + x)] = 1;
        }
  return grown;
}

es::Events events_where(const es::Events& events, const std::vector<char>& mask, bool inside, int width) {
  es::Events out;
  for (const auto& e : events)
    if ((mask[static_cast<std::size_t>(e.y * width + e.x)] != 0) == inside) out.push_back(e);
  return out;
}

}  // namespace

TEST(SimSequence, ThePersonMakesEventsWhereItIsAndLeavesTheRestOfTheSceneAlone) {
  const fs::path dir = temp_dir("person");
  for (const bool still : {true, false}) {
    es::sim::SimConfig with = desk_config(dir, true, still), without = desk_config(dir, false, still);
    const auto built = es::sim::build_scene(with.scene, es::sim::stream_seed(with.seed, 1));
    ASSERT_EQ(built.scene.bodies.size(), 1u);
    with.start_s = without.start_s = person_centred_time(built.scene.bodies[0]);
    const std::vector<char> person = person_pixels(with);
    const auto area = std::count(person.begin(), person.end(), 1);
    EXPECT_GT(area, 240 * 180 / 50) << "the person is in view";
    EXPECT_LT(area, 240 * 180 / 2);
    es::Events a, b;
    es::sim::simulate(with, a);
    es::sim::simulate(without, b);
    // Elsewhere, the same events to the bit: the person leaves the static scene, the pixel model
    // and the noise as they were.
    const es::Events a_out = events_where(a, person, false, 240), b_out = events_where(b, person, false, 240);
    ASSERT_EQ(a_out.size(), b_out.size()) << (still ? "still" : "moving") << " camera";
    for (std::size_t i = 0; i < a_out.size(); ++i) {
      ASSERT_TRUE(a_out[i].t == b_out[i].t && a_out[i].x == b_out[i].x && a_out[i].y == b_out[i].y &&
                  a_out[i].polarity == b_out[i].polarity) << i;
    }
    const es::Events a_in = events_where(a, person, true, 240), b_in = events_where(b, person, true, 240);
    if (still) {
      // A still camera: the static scene makes only noise (0.05 Hz on each of 43,200 pixels and 4
      // hot pixels at 100 Hz: ~256 events in 0.1 s), and the moving person its own events, far
      // above the noise of the same pixels without it.
      EXPECT_LT(b.size(), 400u);
      EXPECT_GT(a_in.size(), 500u);
      EXPECT_GT(a_in.size(), 10 * b_in.size());
    } else {
      EXPECT_NE(a_in.size(), b_in.size());
      EXPECT_GT(a_in.size(), 500u);
    }
  }
}
