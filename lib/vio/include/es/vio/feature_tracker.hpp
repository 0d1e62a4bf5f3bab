#pragma once
// The VINS-Mono front end: Shi-Tomasi corners up to max_cnt with a min_dist mask, pyramidal KLT
// from frame to frame with a backward check (flow_back), outliers removed by fundamental-matrix
// RANSAC at F_threshold px on undistorted points, feature ids, track lengths and velocities.
// Given the gyroscope's rotation since the previous frame, KLT starts from where that rotation
// moves each feature (VINS-Fusion's predicted initial flow) and still searches the full pyramid,
// so that fast turns stay within its reach. Tracks the back end has a depth for may instead start
// where it predicts them (VINS-Fusion's predictPtsInNextFrame; Estimator::predict_tracks).
#include <map>
#include <string>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include <Eigen/Core>

#include "es/core/camera.hpp"
#include "es/core/types.hpp"
#include "es/vio/feature_frame.hpp"
#include "es/vio/tracker_options.hpp"

namespace es::vio {

/// What the back end knows of the camera's translation since the previous frame, for the
/// static-scene check: the current camera centre in the previous camera's frame (velocity x dt
/// from the window's newest state) and the near depth of the window's static points.
struct StaticScenePrior {
  Eigen::Vector3d p_prev_cur = Eigen::Vector3d::Zero();  ///< m
  double near_depth_m = 0;                               ///< > 0
};

/// The allowance for the predicted translation's error in the static-scene check: the window's
/// velocity may be off by half of itself (in size or direction) and static points still pass.
inline constexpr double kStaticCheckSpeedMargin = 1.5;

/// `image` (CV_8UC1) with every non-zero pixel that has no non-zero 8-neighbour set to 0.
cv::Mat remove_isolated_pixels(const cv::Mat& image);

/// Where the tracks of the previous frame ended, summed over the calls of track(): each track that
/// lost_per_frame counts, under the check that dropped it (in the order they run).
struct TrackLosses {
  std::size_t out_of_view = 0;  ///< the predicted place (the turn's, or the IMU's) is outside the image
  std::size_t klt = 0;          ///< forward KLT found no match
  std::size_t backward = 0;     ///< backward KLT lost it, or did not come home within flow_back_max_px
  std::size_t border = 0;       ///< tracked to within a pixel of the border
  std::size_t moving = 0;       ///< the static-scene check
  std::size_t epipolar = 0;     ///< the fundamental-matrix RANSAC
  std::size_t spacing = 0;      ///< within min_dist of a longer track
  std::size_t total() const { return out_of_view + klt + backward + border + moving + epipolar + spacing; }
};

class FeatureTracker {
 public:
  FeatureTracker(const PinholeRadtan& camera, const TrackerOptions& options);

  /// Tracks the previous frame's features into `gray` (CV_8UC1, raw pixels), removes outliers,
  /// tops up with new corners, and returns this frame's features sorted by id.
  /// `R_prev_cur`, if given, is the camera's rotation from the previous frame to this one
  /// (gyro_camera_rotation): KLT's initial guess for each feature. With it and `prior`, tracks
  /// that move on their own are dropped (TrackerOptions::static_check_frames). `predicted` (id
  /// order; Estimator::predict_tracks) overrides that guess for its tracks: KLT starts at the
  /// projection of the track's point in this frame's camera (one nearer than 0.1 m keeps the
  /// turn's guess). A repeated image takes neither guess.
  FeatureFrame track(Nanoseconds t, const cv::Mat& gray, const Eigen::Matrix3d* R_prev_cur = nullptr,
                     const StaticScenePrior* prior = nullptr, const std::vector<TrackPrediction>* predicted = nullptr);

  /// Ends the tracks with these ids (the back end's outliers, VINS-Fusion's removeOutliers): the
  /// next call does not track them, and its corners may fill their place.
  void remove_tracks(const std::vector<int>& ids);

  /// Mean milliseconds per call of track(), for run statistics.
  double mean_ms() const;
  /// Tracks of the previous frame lost per call: losses().total() over the calls.
  double lost_per_frame() const;
  /// The tracks lost, by the check that ended them, summed over the calls.
  const TrackLosses& losses() const;
  /// The same per call, by name: out_of_view, klt, backward_check, border, static_scene, epipolar,
  /// spacing (they sum to lost_per_frame).
  std::map<std::string, double> lost_per_frame_by_check() const;
  /// Where, in the last call's image (raw pixels), the tracks lie that the epipolar check dropped,
  /// and those the static-scene check dropped.
  const std::vector<Eigen::Vector2d>& last_epipolar_rejects() const;
  const std::vector<Eigen::Vector2d>& last_static_rejects() const;
  /// Every track the static-scene check looked at in the last call: where it is (raw pixel), how
  /// far it lies from where a static point could be, and the allowance (px); dropped if above.
  struct StaticCheck {
    Eigen::Vector2d pixel;
    double off_px, allowed_px;
  };
  const std::vector<StaticCheck>& last_static_checks() const;
  /// Every track the last call's KLT started from (the previous frame's features, in order): where
  /// it was and where forward KLT put it (raw pixels), whether KLT found it, its KLT error, the
  /// distance the backward pass came home at (px; NaN when not found either way), and whether it
  /// is in the returned frame. For the truth-free yardstick (es-probe-track).
  struct KltRecord {
    int id;
    Eigen::Vector2d from, to;
    bool found;
    double klt_error;
    double backward_px;
    bool kept;
  };
  const std::vector<KltRecord>& last_klt_records() const;
  /// The last call's outlier spots that closed their place to new corners (raw pixels, their
  /// centres; TrackerOptions::outlier_mask_px), in the order the rejections came.
  const std::vector<Eigen::Vector2d>& last_outlier_mask() const;

 private:
  cv::Mat preprocess(const cv::Mat& gray) const;
  /// Drops tracks whose motion disagrees with the frame's fundamental matrix (RANSAC, fixed seed).
  void reject_with_fundamental_matrix(std::vector<Eigen::Vector2d>& previous_normalized);
  /// Drops tracks that move on their own (TrackerOptions::static_check_frames) over the frames whose
  /// motion is known.
  void reject_moving_on_their_own(std::vector<Eigen::Vector2d>& previous_normalized);
  /// Keeps tracks at least min_dist apart, longest first, and leaves the free area in mask_.
  void keep_longest_tracks_apart(const cv::Size& size);
  bool far_from_all(const cv::Point2f& p, const std::vector<cv::Point2f>& others) const;
  /// Moves the open outlier spots (TrackerOptions::outlier_mask_px) from the previous frame to
  /// this one, with the live tracks' steps (`status`: found; `tracked`: their new places) or the
  /// turn; closes those past their last frame.
  void move_outlier_spots(const std::vector<cv::Point2f>& tracked, const std::vector<unsigned char>& status,
                          const Eigen::Matrix3d* R_prev_cur);
  /// Anchored refinement (TrackerOptions::anchor_refine_max_px) of the `tracked` places whose
  /// status is set, against their tracks' first patches, in this frame's `pyramid`.
  void refine_against_anchors(const std::vector<cv::Mat>& pyramid, std::vector<cv::Point2f>& tracked,
                              const std::vector<unsigned char>& status) const;
  /// Tops the tracks up to max_cnt with Shi-Tomasi corners inside mask_.
  void add_new_corners(const cv::Mat& image);

  PinholeRadtan camera_;
  TrackerOptions options_;
  cv::Mat mask_;
  // Implementation state (previous image, points, ids, track lengths, next id...) lives in the .cpp
  // via this opaque holder, so the header stays stable while the front end evolves.
  struct State;
  std::shared_ptr<State> state_;
};

/// The camera's rotation R_cam(t0)_cam(t1) from the gyroscope readings of `imu` (time order) over
/// [t0, t1], less the bias `bg`, each reading held until the next; R_body_cam is the extrinsic.
/// Identity if the readings do not cover the interval.
Eigen::Matrix3d gyro_camera_rotation(const ImuSamples& imu, Nanoseconds t0, Nanoseconds t1, const Eigen::Vector3d& bg,
                                     const Eigen::Matrix3d& R_body_cam);

}  // namespace es::vio
