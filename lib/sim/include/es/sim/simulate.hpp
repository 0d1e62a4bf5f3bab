#pragma once
// A whole simulated sequence in the ECD text layout: events.txt, imu.txt, groundtruth.txt (camera
// pose in the world, 200 Hz), images.txt with images/, calib.txt, and sim.json with the resolved
// configuration and the true values (thresholds, IMU biases at start, camera-IMU offset).
#include <cstdint>
#include <filesystem>
#include <vector>

#include "es/core/types.hpp"
#include "es/sim/config.hpp"

namespace es::sim {

struct SimResult {
  Events events;
  ImuSamples imu;
  Trajectory groundtruth;
  std::vector<Nanoseconds> image_times;
  std::vector<std::vector<std::uint8_t>> images;  ///< 8-bit frames, row-major
  std::size_t retried_renders = 0;  ///< of which thrown away because a pixel moved too far
  std::size_t renders = 0;  ///< pixel samples rendered for the event model
  Eigen::Vector3d acc_bias_start = Eigen::Vector3d::Zero(), gyr_bias_start = Eigen::Vector3d::Zero();
  double threshold_on_mean = 0, threshold_off_mean = 0;
};

/// Runs the simulation in memory.
SimResult simulate(const SimConfig& config);

/// Writes a result in the ECD layout into `dir` (created if needed).
void write_sequence(const SimConfig& config, const SimResult& result, const std::filesystem::path& dir);

/// An 8-bit frame from log intensity: gamma 1/2.2 around the reference log level (mid grey).
std::vector<std::uint8_t> log_to_8bit(const std::vector<float>& log_image, float reference_log);

}  // namespace es::sim
