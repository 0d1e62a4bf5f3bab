#pragma once
// The sliding window's track bookkeeping (VINS-Mono's FeatureManager): per feature id the
// observations in consecutive window frames and an inverse depth in the first observation's
// camera. It appends a frame's features, measures the parallax that decides keyframes, removes a
// window frame (moving depths off a leaving anchor), and triangulates tracks without a depth from
// the window's body poses. The estimator owns the poses; this class only reads them.
#include <cstddef>
#include <limits>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "es/vio/feature_frame.hpp"

namespace es::vio {

struct TrackObservation {
  int frame = 0;  ///< window index
  Eigen::Vector3d point = Eigen::Vector3d::UnitZ();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
};

struct Track {
  std::vector<TrackObservation> observations;  ///< consecutive window frames, oldest first
  double inv_depth = -1;                       ///< in the first observation's camera; <= 0: unknown
};

/// The window's body poses, world_T_body, by window index.
struct WindowPoses {
  std::vector<Eigen::Matrix3d> R;
  std::vector<Eigen::Vector3d> P;
};

/// Which tracks get a depth and enter the window solve. VINS-Fusion's rule (the default): seen in at
/// least 4 window frames. VINS-Mono's: seen in at least 2, the first of them at least 2 frames
/// before the window's last index (`used_num >= 2 && start_frame < WINDOW_SIZE - 2`), so that a
/// short track which ended inside the window still constrains it while a young one, whose
/// baseline is a frame or two, does not.
struct SolvableTrackRule {
  std::size_t min_observations = 4;
  /// The first observation's window index must be below this; the default admits every index.
  int first_frame_below = std::numeric_limits<int>::max();
};

class FeatureManager {
 public:
  /// Depths nearer than this (m) are implausible and dropped.
  static constexpr double kMinDepth = 0.1;

  FeatureManager(const Eigen::Matrix3d& R_bc, const Eigen::Vector3d& p_bc, SolvableTrackRule rule = {})
      : R_bc_(R_bc), p_bc_(p_bc), rule_(rule) {}

  /// Appends the features of window frame k. A track whose id vanished and came back would not be
  /// consecutive: it restarts (its older observations and depth are dropped).
  void add_frame(int k, const FeatureFrame& frame);
  /// How many of `frame`'s features continue a track.
  int continued(const FeatureFrame& frame) const;
  /// Mean distance on the normalized plane between frames a and b over the tracks seen in both;
  /// `count` is how many there were (0: the mean is 0). With `R_a_b` (camera b's orientation in
  /// camera a) each of b's bearings is turned into camera a first, so that a turn alone gives no
  /// parallax; a bearing that the turn takes behind camera a is left out.
  double mean_parallax(int a, int b, int& count, const Eigen::Matrix3d* R_a_b = nullptr) const;
  /// Tracks with an observation in frame k and at least one before it.
  int tracked_in(int k) const;

  /// Removes window frame `index` and renumbers the later frames. The oldest frame's tracks move
  /// their depth to their next observation through `poses` (the window before the removal);
  /// a track whose anchor is another removed frame loses its depth. Empty tracks are erased.
  void remove_frame(int index, const WindowPoses& poses);
  void clear() { tracks_.clear(); }
  void clear_depths();
  /// Linear (DLT) triangulation from every observation for the tracks without a depth that the
  /// rule admits; depths nearer than kMinDepth stay unknown.
  void triangulate(const WindowPoses& poses);
  /// Tracks behind the camera or nearer than kMinDepth lose their depth.
  void discard_implausible_depths();
  /// The track's point in the world: its anchor observation at its depth, seen from the anchor
  /// frame's body pose (R_wb, p_wb) through the camera extrinsic. The track must have a depth.
  Eigen::Vector3d world_point(const Track& track, const Eigen::Matrix3d& R_wb, const Eigen::Vector3d& p_wb) const {
    return R_wb * (R_bc_ * (track.observations.front().point / track.inv_depth) + p_bc_) + p_wb;
  }
  /// `world` in the camera of the body pose (R_wb, p_wb).
  Eigen::Vector3d in_camera(const Eigen::Vector3d& world, const Eigen::Matrix3d& R_wb, const Eigen::Vector3d& p_wb) const {
    return R_bc_.transpose() * (R_wb.transpose() * (world - p_wb) - p_bc_);
  }
  /// VINS-Fusion's `reprojectionError`, averaged: the mean over the track's non-anchor observations
  /// of the distance on the normalized plane between the observation and where its depth and
  /// `poses` put it. The track must have a depth and at least two observations.
  double mean_reprojection_error(const Track& track, const WindowPoses& poses) const;
  /// VINS-Fusion's `outliersRejection` and `removeOutlier`: erases the solvable tracks whose
  /// mean_reprojection_error exceeds `max_error` (normalized plane) and returns their ids, in order.
  std::vector<int> remove_outliers(const WindowPoses& poses, double max_error);
  /// Tracks with a depth that the rule admits to the window solve, in id order.
  std::vector<Track*> solvable();
  bool solvable(const Track& track) const { return track.inv_depth > 0 && admitted(track); }
  /// Whether the rule admits the track (its observations; the depth aside).
  bool admitted(const Track& track) const {
    return track.observations.size() >= rule_.min_observations &&
           track.observations.front().frame < rule_.first_frame_below;
  }

  /// The q-quantile (0..1) of the solvable tracks' depths in their first observation's camera, m;
  /// 0 with fewer than `min_tracks` of them.
  double depth_quantile(double q, std::size_t min_tracks) const;

  const std::map<int, Track>& tracks() const { return tracks_; }
  std::map<int, Track>& tracks() { return tracks_; }
  std::size_t size() const { return tracks_.size(); }

 private:
  Eigen::Matrix3d R_bc_;
  Eigen::Vector3d p_bc_;
  SolvableTrackRule rule_;
  std::map<int, Track> tracks_;
};

}  // namespace es::vio
