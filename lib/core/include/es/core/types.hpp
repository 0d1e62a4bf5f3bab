#pragma once
// The data every module shares: events, IMU samples and stamped poses, all stamped in int64 ns.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "es/core/time.hpp"

namespace es {

/// One DVS event. polarity is 1 for ON (brightness increase) and 0 for OFF, as in events.txt.
struct Event {
  Nanoseconds t;
  std::uint16_t x;
  std::uint16_t y;
  std::uint8_t polarity;
};

/// One IMU sample: accelerometer (specific force, m/s^2) and gyroscope (rad/s) in the IMU frame.
struct ImuSample {
  Nanoseconds t;
  Eigen::Vector3d acc;
  Eigen::Vector3d gyr;
};

/// A pose of a frame in the world: p is its position, q rotates frame vectors into the world.
struct StampedPose {
  Nanoseconds t;
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

using Events = std::vector<Event>;
using ImuSamples = std::vector<ImuSample>;
using Trajectory = std::vector<StampedPose>;

}  // namespace es
