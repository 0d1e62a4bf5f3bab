#pragma once
// What the front end hands the estimator for each frame (VINS-Mono's feature message): for every
// tracked corner its id, undistorted normalized point, raw pixel, velocity on the normalized plane
// (for the time-offset model) and how many frames it has been tracked.
#include <vector>

#include <Eigen/Core>

#include "es/core/time.hpp"

namespace es::vio {

struct FeatureObservation {
  int id = -1;
  Eigen::Vector3d point = Eigen::Vector3d::UnitZ();    ///< undistorted normalized (x, y, 1)
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();     ///< raw (distorted) pixel
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  ///< d(x, y)/dt on the normalized plane, 1/s
  int track_length = 1;                                ///< frames this id has been seen, this one included
};

/// Where the back end expects a track in the next frame (VINS-Fusion's predictPtsInNextFrame): its
/// point in that frame's camera, m (Estimator::predict_tracks; FeatureTracker::track's guess).
struct TrackPrediction {
  int id = -1;
  Eigen::Vector3d point = Eigen::Vector3d::UnitZ();
};

struct FeatureFrame {
  Nanoseconds t = 0;
  std::vector<FeatureObservation> features;  ///< sorted by id
};

}  // namespace es::vio
