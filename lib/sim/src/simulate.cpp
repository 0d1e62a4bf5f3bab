#include "es/sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "es/core/atomic_file.hpp"
#include "es/io/sequence.hpp"
#include "es/io/tum.hpp"
#include "es/sim/renderer.hpp"

namespace es::sim {
namespace {

// Independent random streams per concern, so that e.g. changing the IMU noise leaves the events alone.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(stream)};
  std::uint64_t out[1];
  std::uint32_t words[2];
  sequence.generate(words, words + 2);
  out[0] = (static_cast<std::uint64_t>(words[0]) << 32) | words[1];
  return out[0];
}

bool in_blackout(const std::vector<Interval>& blackouts, Nanoseconds t) {
  for (const Interval& b : blackouts)
    if (t >= b.start && t < b.end) return true;
  return false;
}

float median(std::vector<float> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

std::vector<std::uint8_t> log_to_8bit(const std::vector<float>& log_image, float reference_log) {
  std::vector<std::uint8_t> out(log_image.size());
  for (std::size_t i = 0; i < log_image.size(); ++i) {
    const double value = 128.0 * std::exp((log_image[i] - reference_log) / 2.2);
    out[i] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
  }
  return out;
}

SimResult simulate(const SimConfig& config) {
  SimResult result;
  const BuiltScene built = build_scene(config.scene, stream_seed(config.seed, 1));
  const Motion motion = make_motion(config, built);
  const Renderer renderer(config.camera, built.scene);
  const Nanoseconds duration = from_seconds(config.duration_s);

  std::mt19937_64 event_rng(stream_seed(config.seed, 2));
  EventSimulator pixels(config.camera.width, config.camera.height, config.events, event_rng);
  double on_sum = 0, off_sum = 0;
  for (std::size_t i = 0; i < pixels.thresholds_on().size(); ++i) {
    on_sum += pixels.thresholds_on()[i];
    off_sum += pixels.thresholds_off()[i];
  }
  result.threshold_on_mean = on_sum / static_cast<double>(pixels.thresholds_on().size());
  result.threshold_off_mean = off_sum / static_cast<double>(pixels.thresholds_off().size());

  // Events: every tile of the image has its own render samples, placed adaptively so that none of
  // its pixels' log intensity moves by more than max_log_change thresholds between two of them (a
  // step that would is retried shorter). Busy tiles (edges in motion) are sampled densely, flat ones
  // rarely. Tiles meet at chunk boundaries, where the chunk's events are sorted and appended.
  const auto state_at = [&](Nanoseconds t) { return motion.state(to_seconds(t)); };
  std::vector<float> full;
  renderer.render(state_at(0).R, state_at(0).p, full);
  pixels.reset(full, 0);
  const double bound = config.max_log_change * std::min(config.events.contrast_on, config.events.contrast_off);
  const int tiles = renderer.tile_count();
  const int width = config.camera.width;
  struct TileClock {
    Nanoseconds t = 0;
    double dt = 0;
    std::vector<float> previous;
    std::vector<std::uint8_t> surface;  ///< the rectangle each pixel saw at t
  };
  std::vector<TileClock> clocks(static_cast<std::size_t>(tiles));
  const CameraState s0 = state_at(0);
  for (int k = 0; k < tiles; ++k) {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    renderer.tile_rect(k, x0, y0, x1, y1);
    TileClock& clock = clocks[static_cast<std::size_t>(k)];
    clock.dt = config.min_dt_s;
    clock.previous.resize(static_cast<std::size_t>((x1 - x0) * (y1 - y0)));
    clock.surface.resize(clock.previous.size());
    renderer.render_tile(s0.R, s0.p, k, clock.previous.data(), clock.surface.data());
  }
  std::vector<float> next(static_cast<std::size_t>(Renderer::kTile * Renderer::kTile));
  std::vector<std::uint8_t> next_surface(next.size());
  const Nanoseconds chunk = std::max<Nanoseconds>(1000, from_seconds(config.max_dt_s));
  Events pending;
  result.events.reserve(static_cast<std::size_t>(config.duration_s * 1e6));
  std::size_t tile_renders = 0;
  for (Nanoseconds chunk_start = 0; chunk_start < duration; chunk_start += chunk) {
    const Nanoseconds chunk_end = std::min(duration, chunk_start + chunk);
    pending.clear();
    for (int k = 0; k < tiles; ++k) {
      TileClock& clock = clocks[static_cast<std::size_t>(k)];
      int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
      renderer.tile_rect(k, x0, y0, x1, y1);
      while (clock.t < chunk_end) {
        const Nanoseconds t_next = std::min(chunk_end, clock.t + std::max<Nanoseconds>(1000, from_seconds(clock.dt)));
        const CameraState s = state_at(t_next);
        renderer.render_tile(s.R, s.p, k, next.data(), next_surface.data());
        ++tile_renders;
        // A pixel whose visible surface changed (an occluding edge passed its centre) jumps however
        // short the step: it is left out of the bound, or the tile would be stuck at min_dt_s.
        double max_change = 0;
        for (std::size_t i = 0; i < clock.previous.size(); ++i) {
          if (next_surface[i] != clock.surface[i]) continue;
          max_change = std::max(max_change, static_cast<double>(std::abs(next[i] - clock.previous[i])));
        }
        if (max_change > bound && clock.dt > config.min_dt_s) {
          clock.dt = std::max(config.min_dt_s, clock.dt * 0.9 * bound / max_change);
          ++result.retried_renders;
          continue;
        }
        pixels.step_region(x0, y0, x1, y1, next.data(), clock.t, t_next, pending);
        std::copy(next.begin(), next.begin() + static_cast<std::ptrdiff_t>(clock.previous.size()), clock.previous.begin());
        std::copy(next_surface.begin(), next_surface.begin() + static_cast<std::ptrdiff_t>(clock.surface.size()), clock.surface.begin());
        clock.t = t_next;
        clock.dt = std::clamp(clock.dt * std::min(2.0, 0.8 * bound / std::max(max_change, 1e-9)), config.min_dt_s, config.max_dt_s);
      }
    }
    pixels.add_noise(chunk_end, pending);
    if (!config.blackouts.empty()) {
      pending.erase(std::remove_if(pending.begin(), pending.end(), [&](const Event& e) { return in_blackout(config.blackouts, e.t); }),
                    pending.end());
    }
    sort_events(pending.begin(), pending.end());
    result.events.insert(result.events.end(), pending.begin(), pending.end());
  }
  result.renders = tile_renders;

  // Intensity frames at the APS rate, exposed for the first frame's median.
  std::vector<float> image;
  float reference = 0;
  for (std::int64_t k = 0;; ++k) {
    const Nanoseconds ti = from_seconds(static_cast<double>(k) / config.image_rate_hz);
    if (ti > duration) break;
    const CameraState s = state_at(ti);
    renderer.render(s.R, s.p, image);
    if (k == 0) reference = median(image);
    result.image_times.push_back(ti);
    result.images.push_back(log_to_8bit(image, reference));
  }

  for (std::int64_t k = 0;; ++k) {
    const Nanoseconds tg = from_seconds(static_cast<double>(k) / config.groundtruth_rate_hz);
    if (tg > duration) break;
    result.groundtruth.push_back(motion.pose(tg));
  }

  std::mt19937_64 imu_rng(stream_seed(config.seed, 3));
  ImuSettings imu = config.imu;
  std::normal_distribution<double> normal(0.0, 1.0);
  auto draw = [&](double sigma) { return Eigen::Vector3d(sigma * normal(imu_rng), sigma * normal(imu_rng), sigma * normal(imu_rng)); };
  imu.acc_bias = config.acc_bias.value_or(draw(config.acc_bias_sigma));
  imu.gyr_bias = config.gyr_bias.value_or(draw(config.gyr_bias_sigma));
  result.acc_bias_start = imu.acc_bias;
  result.gyr_bias_start = imu.gyr_bias;
  result.imu = simulate_imu(motion, config.body_T_cam, imu, duration, imu_rng);
  return result;
}

void write_sequence(const SimConfig& config, const SimResult& result, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "images");
  io::write_events(dir / "events.txt", result.events);
  io::write_imu(dir / "imu.txt", result.imu);
  io::write_tum(dir / "groundtruth.txt", result.groundtruth);
  io::write_calib(dir / "calib.txt", config.camera);
  std::vector<io::ImageEntry> entries;
  const cv::Size size(config.camera.width, config.camera.height);
  for (std::size_t k = 0; k < result.images.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "images/frame_%08zu.png", k);
    const cv::Mat frame(size, CV_8UC1, const_cast<std::uint8_t*>(result.images[k].data()));
    if (!cv::imwrite((dir / name).string(), frame)) throw std::runtime_error("cannot write " + (dir / name).string());
    entries.push_back({result.image_times[k], dir / name});
  }
  io::write_images_txt(dir / "images.txt", entries, dir);

  nlohmann::ordered_json j;
  j["generator"] = "es-sim";
  j["config_file"] = config.file.string();
  j["name"] = config.name;
  j["seed"] = config.seed;
  j["duration_s"] = config.duration_s;
  j["sensor"] = config.sensor;
  j["scene"] = {{"type", config.scene.type},         {"hdr", config.scene.hdr},          {"distance_m", config.scene.distance_m},
                {"texel_m", config.scene.texel_m}, {"texture_contrast", config.scene.texture_contrast}};
  if (config.motion_type == "replay") {
    j["motion"] = {{"type", "replay"}, {"file", config.replay_file.string()}, {"knot_spacing_s", config.replay_knot_spacing_s},
                   {"smoothing", config.replay_smoothing}};
  } else {
    const auto& a = config.analytic;
    j["motion"] = {{"type", "analytic"}, {"profile", a.six_dof ? "6dof" : "translation"}, {"translation_amplitude_m", a.translation_amplitude_m},
                   {"rotation_amplitude_deg", a.rotation_amplitude_deg}, {"f_start_hz", a.f_start_hz}, {"f_end_hz", a.f_end_hz},
                   {"ramp_s", a.ramp_s}};
  }
  const auto& e = config.events;
  j["events"] = {{"contrast_on", e.contrast_on},   {"contrast_off", e.contrast_off}, {"contrast_sigma", e.contrast_sigma},
                 {"refractory_s", to_seconds(e.refractory)}, {"noise_rate_hz", e.noise_rate_hz}};
  j["sampling"] = {{"max_log_change", config.max_log_change}, {"min_dt_s", config.min_dt_s}, {"max_dt_s", config.max_dt_s}};
  j["blackout"] = nlohmann::json::array();
  for (const Interval& b : config.blackouts) j["blackout"].push_back({{"start_s", to_seconds(b.start)}, {"end_s", to_seconds(b.end)}});
  const auto& imu = config.imu;
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  j["imu"] = {{"rate_hz", imu.rate_hz}, {"acc_n", imu.acc_n}, {"gyr_n", imu.gyr_n},   {"acc_w", imu.acc_w},
              {"gyr_w", imu.gyr_w},     {"noise", imu.noise}, {"g_norm", imu.g_norm}, {"time_offset_s", imu.time_offset_s}};
  j["truth"] = {{"td_s", imu.time_offset_s},
                {"acc_bias_start", vec(result.acc_bias_start)},
                {"gyr_bias_start", vec(result.gyr_bias_start)},
                {"threshold_on_mean", result.threshold_on_mean},
                {"threshold_off_mean", result.threshold_off_mean},
                {"gravity", vec(Eigen::Vector3d(0, 0, -imu.g_norm))}};
  nlohmann::json body = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) body.push_back(config.body_T_cam(r, c));
  j["body_T_cam"] = body;
  j["counts"] = {{"events", result.events.size()}, {"renders", result.renders}, {"imu", result.imu.size()},
                 {"groundtruth", result.groundtruth.size()}, {"images", result.images.size()}};
  write_file_atomic(dir / "sim.json", j.dump(2) + "\n");
}

}  // namespace es::sim
