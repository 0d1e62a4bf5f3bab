#pragma once
// The estimator's entry point for tools and sweeps. A run is resolved (run_settings.hpp), its
// sequence loaded (load_run), then run (run): frames (from the accumulator or the sequence's
// images) plus the IMU stream in, a trajectory and run statistics out. Offline and deterministic:
// a fixed number of solver iterations, single-threaded, no wall-clock limits. es-vio, es-bench-vio,
// es-probe-vio-init and the sweep pipeline all go through these three steps.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "es/core/types.hpp"
#include "es/io/dataset.hpp"
#include "es/io/sequence.hpp"
#include "es/vio/feature_tracker.hpp"
#include "es/vio/frame_sources.hpp"
#include "es/vio/run_settings.hpp"
#include "es/vio/vio_config.hpp"

namespace es::vio {

struct VioRunStats {
  std::size_t frames = 0;
  std::size_t keyframes = 0;
  double wall_s = 0;
  double cpu_s = 0;               ///< CPU time of run_vio (single-threaded); wall_s minus time others held the core
  double sequence_s = 0;
  double realtime_factor = 0;     ///< sequence_s / wall_s
  double initialized_at_s = -1;   ///< seconds after the first frame; -1 if never
  int reinitializations = 0;
  std::size_t events = 0;         ///< events read from the sequence (event frames; 0 for images)
  std::vector<std::string> failures;          ///< one line per detected failure (time and reason)
  struct Restart {
    double t_s = 0;  ///< frame stamp of the failure, s
    std::string reason;
  };
  std::vector<Restart> restarts;  ///< the same failures, structured
  double tracks_lost_per_frame = 0;  ///< the front end's tracks lost per frame
  /// The same, by the check that ended them (TrackLosses): out_of_view, klt, backward_check,
  /// border, static_scene, epipolar, spacing; they sum to tracks_lost_per_frame.
  std::map<std::string, double> tracks_lost_per_frame_by_check;
  /// Mean CPU ms per frame by stage: event_reading (event frames: the events pulled from the file
  /// as the frames need them), frame_generation (the accumulator), tracking, preintegration,
  /// initialization, triangulation, optimization, marginalization, and other (the rest of cpu_s);
  /// they sum to cpu_s.
  std::map<std::string, double> stage_ms;
};

/// The estimator's state at one frame after initialization (es-vio --states writes these as CSV).
struct VioFrameState {
  Nanoseconds t = 0;  ///< physical time of the frame (stamp + td)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< world frame, m/s
  Eigen::Vector3d acc_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyr_bias = Eigen::Vector3d::Zero();
  double td = 0;  ///< s
};

struct VioRunResult {
  Trajectory camera_trajectory;  ///< world_T_cam per frame after initialization (ECD convention)
  Trajectory body_trajectory;    ///< world_T_body, same stamps
  std::vector<VioFrameState> states;  ///< same stamps
  VioRunStats stats;
};

/// Writes `states` as CSV (t,vx,vy,vz,bax,bay,baz,bgx,bgy,bgz,td; t in seconds), atomically.
void write_states_csv(const std::string& file, const std::vector<VioFrameState>& states);

using ProgressCallback = std::function<void(double done_fraction)>;

class Estimator;
/// Called after each frame has been fed to the estimator; returning false ends the run there.
using FrameObserver = std::function<bool(const Estimator& estimator)>;

/// Called with each frame's features and the tracker that made them (offline analysis of tracks).
using TrackObserver = std::function<void(const FeatureFrame& features, const FeatureTracker& tracker)>;

/// Called after the track observer, before the estimator sees the frame: may drop features (an
/// offline probe's oracle, e.g. every feature on a twin's moving body). The tracker keeps them.
using FeatureFilter = std::function<void(FeatureFrame& features)>;

struct RunOptions {
  ProgressCallback progress;
  FrameObserver observer;
  TrackObserver track_observer;
  FeatureFilter feature_filter;
  double max_seconds = 0;       ///< only the frames of the first S seconds (0: all)
  /// A sweep's draw. Event frames: the frame clock starts this long after the first event (within
  /// one frame period). Images: the estimator starts at image `first_image` (rendered images have
  /// no frame clock of es's own to move).
  Nanoseconds frame_clock_offset = 0;
  std::size_t first_image = 0;
  bool decode_images_first = false;  ///< images: decode them all before the timed run (benchmarks)
};

VioRunResult run_vio(const VioConfig& config, const FrameSource& frames, const ImuSamples& imu,
                     const RunOptions& options = {});

/// A resolved run with its sequence read, except for the events: run() streams them from the
/// dataset as the frames need them, so that memory is bounded whatever the sequence's length.
struct VioInput {
  RunSettings settings;  ///< vio.camera is the sequence's calib.txt when it has one
  io::Sequence sequence;  ///< IMU, images, ground truth and calibration; no events
  std::shared_ptr<const io::Dataset> dataset;  ///< the sequence's events come from here
  std::filesystem::path event_cache_dir;       ///< the binary event cache (read_sequence's default)
};

/// Reads `dir` (a directory, .zip or .bag) for `settings`: at the sensor's size, the IMU, the image
/// stamps for image frames, and the ground truth if asked; the sequence's calib.txt over the
/// catalog camera. Event frames need the events stream, whose absence is an error here.
VioInput load_run(const RunSettings& settings, const std::filesystem::path& dir, bool require_groundtruth = false);

/// Runs the estimator on a loaded run: event frames from the accumulator with its settings, fed
/// from the dataset's event stream batch by batch, or the sequence's images. A sequence without
/// events is an InputError.
VioRunResult run(const VioInput& input, const RunOptions& options = {});

}  // namespace es::vio
