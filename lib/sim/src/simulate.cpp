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

std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(stream)};
  std::uint64_t out[1];
  std::uint32_t words[2];
  sequence.generate(words, words + 2);
  out[0] = (static_cast<std::uint64_t>(words[0]) << 32) | words[1];
  return out[0];
}

namespace {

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

std::uint8_t round_to_8bit(double value) {
  if (value >= 255.5) return 255;
  if (!(value > 0)) return 0;  // NaN too
  // value - trunc(value) is exact below 2^52; halves round up (away from zero).
  const int whole = static_cast<int>(value);
  return static_cast<std::uint8_t>(whole + (value - whole >= 0.5 ? 1 : 0));
}

std::vector<std::uint8_t> log_to_8bit(const std::vector<float>& log_image, float reference_log) {
  std::vector<std::uint8_t> out(log_image.size());
  for (std::size_t i = 0; i < log_image.size(); ++i) out[i] = round_to_8bit(128.0 * std::exp((log_image[i] - reference_log) / 2.2));
  return out;
}

SimResult simulate(const SimConfig& config, const EventSink& sink) {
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

  // Events: every pixel has its own render samples, placed adaptively so that its log intensity
  // moves by at most max_log_change thresholds between two of them (a step that would is retried
  // shorter, its sample kept for later). Busy pixels (edges in motion) are sampled densely, flat
  // ones rarely. Samples fall on a grid of min_dt_s, so the poses (and the scene moved into the
  // camera frame) are shared by all pixels sampled at one grid time. Pixels meet at chunk
  // boundaries (max_dt_s), where the chunk's events are sorted and appended.
  const auto state_at = [&](Nanoseconds t) { return motion.state(to_seconds(t)); };
  // The scene's moving bodies run on the motion's time, so that a span rendered alone (--start)
  // shows them where the whole render does.
  const auto body_time = [&](Nanoseconds t) { return to_seconds(t) + config.start_s; };
  const int width = config.camera.width, height = config.camera.height;
  const Nanoseconds grid = std::max<Nanoseconds>(1000, from_seconds(config.min_dt_s));
  const Nanoseconds chunk = std::max<Nanoseconds>(1, from_seconds(config.max_dt_s) / grid) * grid;
  const double bound = config.max_log_change * std::min(config.events.contrast_on, config.events.contrast_off);
  struct PixelClock {
    double dt_ns;
    float previous;
    std::uint8_t surface;  ///< the rectangle the pixel saw at its last sample
  };
  std::vector<PixelClock> clocks(static_cast<std::size_t>(width * height));
  std::vector<float> full(clocks.size());
  {
    const CameraState s0 = state_at(0);
    Renderer::Frame frame;
    renderer.prepare(s0.R, s0.p, frame, body_time(0));
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        PixelClock& c = clocks[static_cast<std::size_t>(y * width + x)];
        c.dt_ns = static_cast<double>(grid);
        c.previous = renderer.shade(frame, renderer.tile_mask(frame, renderer.tile_of(x, y)), x, y, c.surface);
        full[static_cast<std::size_t>(y * width + x)] = c.previous;
      }
    }
  }
  pixels.reset(full, 0);
  const std::size_t slots = static_cast<std::size_t>(chunk / grid) + 1;
  std::vector<Renderer::Frame> frames(slots);
  std::vector<char> frame_ready(slots);
  Renderer::RectBounds chunk_bounds;  // every rectangle's bounds over the chunk's poses
  // With few rectangles a tile's mask costs little; preparing every slot of a chunk for the union
  // would cost more (poster_translation's pixels use ~160 of a chunk's 501 slots, and each costs
  // a pose of the motion), so frames are then prepared as pixels need them.
  const bool chunk_masks = built.scene.rects.size() > 8;
  std::vector<std::uint64_t> masks(slots);
  std::vector<std::int64_t> mask_owner(slots);  // which (chunk, tile) a cached mask belongs to
  std::int64_t owner = 0;
  Events pending;
  std::size_t samples = 0;
  for (Nanoseconds chunk_start = 0; chunk_start < duration; chunk_start += chunk) {
    const Nanoseconds chunk_end = std::min(duration, chunk_start + chunk);
    const std::int64_t last_slot = (chunk_end - chunk_start + grid - 1) / grid;
    auto slot_time = [&](std::int64_t j) { return std::min(chunk_end, chunk_start + j * grid); };
    auto prepare_slot = [&](std::int64_t j) {
      const CameraState s = state_at(slot_time(j));
      renderer.prepare(s.R, s.p, frames[static_cast<std::size_t>(j)], body_time(slot_time(j)));
      frame_ready[static_cast<std::size_t>(j)] = 1;
    };
    std::fill(frame_ready.begin(), frame_ready.end(), 0);
    if (chunk_masks) {
      // The scene at every slot a sample can fall on (1 ... last_slot; busy twins use nearly all),
      // and the union of the rectangles' bounds over them: a tile's mask from that union holds
      // the few rectangles its per-slot masks need to test.
      chunk_bounds.clear(built.scene.rects.size());
      for (std::int64_t j = 1; j <= last_slot; ++j) {
        prepare_slot(j);
        chunk_bounds.include(frames[static_cast<std::size_t>(j)].bounds);
      }
    }
    pending.clear();
    for (int tile = 0; tile < renderer.tile_count(); ++tile) {
      ++owner;
      const std::uint64_t tile_candidates = chunk_masks ? renderer.tile_mask(chunk_bounds, tile) : ~std::uint64_t{0};
      int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
      renderer.tile_rect(tile, x0, y0, x1, y1);
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          PixelClock& c = clocks[static_cast<std::size_t>(y * width + x)];
          std::int64_t slot = 0;
          // A rejected step's sample is kept: a later step that would pass it stops there and
          // takes it as rendered (a shorter step never breaks the bound), and the step after it
          // grows from the step taken, whose change it measured. ~40 % fewer steps retried,
          // and at max_log_change 0.6 as close to a 4x finer render as without it at 0.5
          // (DEVELOPERS.md, "The sampling controller").
          std::int64_t kept_slot = -1;
          float kept_value = 0;
          std::uint8_t kept_surface = 0;
          while (slot < last_slot) {
            const std::int64_t steps = std::max<std::int64_t>(1, static_cast<std::int64_t>(c.dt_ns / static_cast<double>(grid)));
            std::int64_t next = std::min(last_slot, slot + steps);
            std::uint8_t surface = 0;
            float value = 0;
            const bool reused = kept_slot > slot && next >= kept_slot;
            if (reused) {
              next = kept_slot;
              value = kept_value;
              surface = kept_surface;
            } else {
              const std::size_t n = static_cast<std::size_t>(next);
              if (!frame_ready[n]) prepare_slot(next);
              if (mask_owner[n] != owner) {
                masks[n] = renderer.tile_mask(frames[n], tile, tile_candidates);
                mask_owner[n] = owner;
              }
              value = renderer.shade(frames[n], masks[n], x, y, surface);
              ++samples;
            }
            const double change = std::abs(static_cast<double>(value - c.previous));
            const double taken = static_cast<double>((next - slot) * grid);
            // A pixel whose visible surface changed (an occluding edge passed its centre) jumps
            // however short the step: it is not held to the bound.
            if (change > bound && surface == c.surface && next - slot > 1) {
              c.dt_ns = std::max(static_cast<double>(grid), std::min(c.dt_ns, taken) * 0.9 * bound / change);
              kept_slot = next;
              kept_value = value;
              kept_surface = surface;
              ++result.retried_renders;
              continue;
            }
            pixels.step_pixel(x, y, value, slot_time(slot), slot_time(next), pending);
            c.previous = value;
            c.surface = surface;
            const double base = reused ? taken : c.dt_ns;
            slot = next;
            c.dt_ns = std::clamp(base * std::min(2.0, 0.8 * bound / std::max(change, 1e-9)), static_cast<double>(grid),
                                 static_cast<double>(chunk));
          }
        }
      }
    }
    pixels.add_noise(chunk_end, pending);
    sort_events(pending.begin(), pending.end());
    pixels.apply_refractory(pending, 0);
    // A blackout loses events after the pixels made them (their refractory state goes on).
    if (!config.blackouts.empty()) {
      pending.erase(std::remove_if(pending.begin(), pending.end(), [&](const Event& e) { return in_blackout(config.blackouts, e.t); }),
                    pending.end());
    }
    result.event_count += pending.size();
    for (const Event& e : pending) result.on_count += e.polarity;
    if (!pending.empty()) sink(pending.data(), pending.size());
  }
  result.renders = samples;

  // APS frames at the APS rate. Each integrates the linear intensity over its exposure, centred on
  // its stamp (motion blur), from renders spaced so that the image moves by about 2 pixels between
  // two of them (at most 8 renders: each costs as much as ~40k event-model samples): the flow is
  // bounded by the rotation (1.5 f |omega|, for the wide corners) plus the translation over half
  // the scene distance (the nearest surfaces). 8-bit around the first frame's median.
  const Nanoseconds exposure = from_seconds(config.image_exposure_s);
  const double focal = std::max(config.camera.fx, config.camera.fy);
  std::vector<float> image;
  std::vector<double> exposed;
  float reference = 0;
  for (std::int64_t k = 0;; ++k) {
    const Nanoseconds ti = from_seconds(static_cast<double>(k) / config.image_rate_hz);
    if (ti > duration) break;
    const CameraState centre = state_at(ti);
    const double flow_px =
        focal * (1.5 * centre.omega_cam().norm() + centre.v.norm() / (0.5 * config.scene.distance_m)) * config.image_exposure_s;
    const int exposure_samples = static_cast<int>(std::clamp(std::ceil(flow_px / 2), 1.0, 8.0));
    result.image_renders += static_cast<std::size_t>(exposure_samples);
    exposed.assign(static_cast<std::size_t>(width * height), 0.0);
    for (int j = 0; j < exposure_samples; ++j) {
      const double offset = (j + 0.5) / exposure_samples - 0.5;
      const Nanoseconds t = std::clamp<Nanoseconds>(ti + std::llround(offset * static_cast<double>(exposure)), 0, duration);
      const CameraState s = exposure_samples == 1 ? centre : state_at(t);
      renderer.render(s.R, s.p, image, body_time(exposure_samples == 1 ? ti : t));
      for (std::size_t i = 0; i < image.size(); ++i) exposed[i] += std::exp(static_cast<double>(image[i]));
    }
    for (std::size_t i = 0; i < image.size(); ++i) image[i] = static_cast<float>(std::log(exposed[i] / exposure_samples));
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

SimResult simulate(const SimConfig& config, Events& events) {
  return simulate(config, [&](const Event* chunk, std::size_t count) { events.insert(events.end(), chunk, chunk + count); });
}

namespace {

// Everything of the ECD layout but events.txt.
void write_sequence_files(const SimConfig& config, const SimResult& result, const std::filesystem::path& dir) {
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
    entries.push_back({result.image_times[k], name});  // relative to the sequence, whatever `dir` is
  }
  io::write_images_txt(dir / "images.txt", entries, dir);

  nlohmann::ordered_json j;
  j["generator"] = "es-sim";
  j["config_file"] = config.file.string();
  j["name"] = config.name;
  j["seed"] = config.seed;
  j["duration_s"] = config.duration_s;
  j["start_s"] = config.start_s;
  j["sensor"] = config.sensor;
  j["scene"] = {{"type", config.scene.type},         {"hdr", config.scene.hdr},          {"distance_m", config.scene.distance_m},
                {"texel_m", config.scene.texel_m}, {"texture_contrast", config.scene.texture_contrast}, {"person", config.scene.person}};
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
                 {"refractory_s", to_seconds(e.refractory)}, {"refractory_sigma_s", to_seconds(e.refractory_sigma)},
                 {"noise_rate_hz", e.noise_rate_hz},         {"hot_pixels", e.hot_pixels},     {"hot_pixel_rate_hz", e.hot_pixel_rate_hz}};
  j["images"] = {{"rate_hz", config.image_rate_hz}, {"exposure_s", config.image_exposure_s}};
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
  j["counts"] = {{"events", result.event_count}, {"on_events", result.on_count}, {"renders", result.renders}, {"image_renders", result.image_renders},
                 {"imu", result.imu.size()}, {"groundtruth", result.groundtruth.size()}, {"images", result.images.size()}};
  write_file_atomic(dir / "sim.json", j.dump(2) + "\n");
}

}  // namespace

SimResult render_sequence(const SimConfig& config, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "images");
  io::EventsWriter events(dir / "events.txt");
  const SimResult result = simulate(config, [&](const Event* chunk, std::size_t count) { events.append(chunk, count); });
  write_sequence_files(config, result, dir);
  events.commit();
  return result;
}

}  // namespace es::sim
