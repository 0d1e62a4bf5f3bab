#pragma once
// The front end's options (FeatureTracker) and their YAML keys, VINS-Mono's names where it has
// them (a key named here after its field's `key:`). The catalog's estimator block sets them for
// each frame kind, so that event frames can hold their own; unset, these defaults (VINS-Fusion's)
// hold. Fields without a key are set in code only.
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

namespace es::vio {

struct TrackerOptions {
  int max_cnt = 100;         ///< key max_cnt: corners tracked at most
  double min_dist = 10;      ///< key min_dist: px between corners
  double F_threshold = 1.0;  ///< key F_threshold: px, RANSAC on undistorted points projected with fx, fy
  bool flow_back = true;     ///< key flow_back: KLT's backward check
  int pyramid_levels = 3;    ///< key klt_pyramid_levels: pyramid levels above the base
  int window_px = 21;        ///< key klt_window_px: KLT's window side
  /// Key klt_predicted_levels, VINS-Fusion's tracking with a prediction (-1 = off: every KLT uses
  /// klt_pyramid_levels): once the tracks start at a guess (the gyroscope's turn, or the IMU pose
  /// and the track's depth), forward KLT searches only this many levels above the base around it,
  /// as VINS-Fusion's one; when fewer than kMinPredictedFound come through, every track is searched
  /// again from its old place with the full pyramid. A good guess leaves the coarse levels nothing
  /// to find, and each level costs a KLT solve per track.
  int predicted_pyramid_levels = -1;
  /// Key klt_max_iterations: KLT's Gauss-Newton steps per level at most (OpenCV's and VINS' 30;
  /// it also stops at a step under 0.01 px).
  int max_iterations = 30;
  double flow_back_max_px = 0.5;  ///< key flow_back_max_px: how near home the backward pass must come
  /// Pyramid levels above the base for the backward check (no key). It starts from the original
  /// corners, so a good track needs no coarse levels to come home; one, as VINS-Fusion uses, makes
  /// the check about a third of the tracking time instead of half.
  int flow_back_pyramid_levels = 1;
  double quality_level = 0.01;  ///< key quality_level: Shi-Tomasi's minimum corner response relative to the strongest
  int block_size = 3;           ///< key block_size: Shi-Tomasi's neighbourhood of the structure tensor, px
  /// Key blur_sigma_px: Gaussian blur before corners and KLT (0 = off); widens the thin edges of
  /// event frames so that KLT has a gradient to follow over more than a pixel.
  double blur_sigma_px = 0;
  /// Key equalize, VINS-Mono's EQUALIZE: contrast-limited adaptive histogram equalization
  /// (OpenCV's CLAHE, clip 3, 8 x 8 tiles, as its feature tracker) of the image before anything
  /// else, so that corners and KLT find texture in its dark and bright parts alike.
  bool equalize = false;
  /// Clears lit pixels none of whose 8 neighbours is lit before anything else (no key; an event
  /// frame's background activity and hot pixels; a no-op on an APS image, whose pixels are all
  /// lit). Real DAVIS240C frames of 10,000 events (../shared/ecd_event_samples) have 2-7 % of their
  /// active pixels so isolated; as corners they are features that do not move with the scene.
  bool remove_isolated_pixels = true;
  /// The static-scene check (given a StaticScenePrior; no key): over its last `static_check_frames`
  /// frames (0 = off), once the gyroscope's turn is taken out, a track must have moved as the
  /// camera's translation moves a static point no nearer than the window's near depth: along the
  /// segment from where the turn alone puts it (infinitely far) to where it would be at the near
  /// depth, within `static_check_px` + (kStaticCheckSpeedMargin - 1) x its parallax. A track that
  /// moves otherwise moves on its own (a person in the view) and is dropped. The epipolar check
  /// cannot see this when the moving body is the majority, or when the camera barely translates
  /// (every track then fits any translation).
  int static_check_frames = 10;
  /// Key anchor_refine_max_px, anchored refinement (0 = off): after the frame-to-frame KLT, each
  /// track older than one frame is tracked again, on the base level only, from its first frame's
  /// patch to this frame starting at the frame-to-frame result, and takes that place when the two
  /// agree within this many px. Frame-to-frame tracking adds each frame's error to the last (a
  /// random walk: event tracks drift about linearly with their age); against the first patch the
  /// error stays one frame's.
  double anchor_refine_max_px = 0;
  /// ~ F_threshold x sqrt(static_check_frames) (no key): the epipolar check's 1 px per frame pair,
  /// as a random walk over the horizon.
  double static_check_px = 3.0;
  /// Key predict_with_depth, VINS-Fusion's predictPtsInNextFrame from the IMU: once the window is
  /// initialized, KLT starts each track that has a depth (seen at least twice, the last time in
  /// the newest frame) at the projection of its world point into the camera at the pose the IMU
  /// carries the newest state to at the new frame; the other tracks keep the gyroscope's turn
  /// (false: every track does). The run loop asks the estimator for the predictions and hands them
  /// to track().
  bool predict_with_depth = false;

  /// Key outlier_mask_px (0 = off): where the estimator's solve rejected a track (removed_outliers),
  /// no new corner is taken within this many px for `outlier_mask_frames` frames. What moves on its
  /// own (a person in the view) is rejected again and again, and without the mask its strong
  /// corners refill it at once; a rejection that is only noise lies alone and closes little. The
  /// place follows the scene: each frame it moves by the mean step of the four live tracks nearest
  /// to it (the gyroscope's turn when no track lives). Existing tracks are not touched.
  double outlier_mask_px = 0;
  int outlier_mask_frames = 30;  ///< key outlier_mask_frames
  /// Key outlier_mask_cluster: a spot closes its place only while at least this many open spots
  /// (itself among them) lie within twice outlier_mask_px: what moves on its own is rejected in
  /// clusters, noise one track at a time.
  int outlier_mask_cluster = 1;
  /// The keys read() takes and write() writes.
  static const std::set<std::string>& keys();
  /// Applies those of this struct's keys that `map` holds, checking their ranges (an InputError
  /// naming `file` and the key); other keys are left to the other components.
  void read(const YAML::Node& map, const std::string& file);
  /// Every key of this struct into `map`.
  void write(YAML::Node& map) const;
};

}  // namespace es::vio
