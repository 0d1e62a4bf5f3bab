#pragma once
// A whole simulated sequence in the ECD text layout: events.txt, imu.txt, groundtruth.txt (camera
// pose in the world, 200 Hz), images.txt with images/, calib.txt, and sim.json with the resolved
// configuration and the true values (thresholds, IMU biases at start, camera-IMU offset).
// Events are streamed: simulate() hands each sorted chunk (max_dt_s of events) to a sink and keeps
// only counts, so memory does not grow with the event count (a 60 s twin makes ~3e8 events).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

#include "es/core/types.hpp"
#include "es/sim/config.hpp"

namespace es::sim {

/// Independent random streams per concern (1: the scene, 2: the pixel model, 3: the IMU), so that
/// e.g. changing the IMU noise leaves the events alone.
std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream);

struct SimResult {
  std::size_t event_count = 0, on_count = 0;  ///< events handed to the sink, of which ON
  ImuSamples imu;
  Trajectory groundtruth;
  std::vector<Nanoseconds> image_times;
  std::vector<std::vector<std::uint8_t>> images;  ///< 8-bit frames, row-major
  std::size_t retried_renders = 0;  ///< steps retried shorter because a pixel moved too far (their samples kept for a later step)
  std::size_t renders = 0;  ///< pixel samples rendered for the event model
  std::size_t image_renders = 0;  ///< whole-frame renders for the APS frames (exposure samples)
  Eigen::Vector3d acc_bias_start = Eigen::Vector3d::Zero(), gyr_bias_start = Eigen::Vector3d::Zero();
  double threshold_on_mean = 0, threshold_off_mean = 0;
};

/// Receives the events chunk by chunk, in file order (sorted by time, then y, x, polarity).
using EventSink = std::function<void(const Event* events, std::size_t count)>;

/// Runs the simulation; events go to `sink`, everything else (IMU, poses, frames) into the result.
SimResult simulate(const SimConfig& config, const EventSink& sink);

/// The same, collecting the events in `events` (appended): for short renders and tests.
SimResult simulate(const SimConfig& config, Events& events);

/// Renders into `dir` (created if needed) in the ECD layout, streaming events.txt to a temporary
/// file that replaces the target once the render is complete.
SimResult render_sequence(const SimConfig& config, const std::filesystem::path& dir);

/// An 8-bit frame from log intensity: gamma 1/2.2 around the reference log level (mid grey).
std::vector<std::uint8_t> log_to_8bit(const std::vector<float>& log_image, float reference_log);
/// Nearest of 0 ... 255, halves up: std::clamp(std::lround(value), 0L, 255L), without the libm call.
std::uint8_t round_to_8bit(double value);

}  // namespace es::sim
