#include "es/vio/run.hpp"

#include <chrono>
#include <optional>
#include <sstream>

#include "es/core/atomic_file.hpp"
#include "es/core/error.hpp"
#include "es/core/time.hpp"
#include "es/accumulator/frame_generator.hpp"
#include "es/vio/estimator.hpp"
#include "es/vio/feature_tracker.hpp"
#include "es/vio/motion_compensation.hpp"
#include "es/vio/stage_clock.hpp"

namespace es::vio {

VioInput load_run(const RunSettings& settings, const std::filesystem::path& dir, bool require_groundtruth) {
  io::ReadOptions options;
  options.width = settings.sensor.width;
  options.height = settings.sensor.height;
  options.topics = settings.sensor.topics;
  options.load_events = false;  // run() streams them
  options.require_events = settings.frames == FrameKind::events;
  options.require_images = settings.frames == FrameKind::images;
  options.require_imu = true;
  options.require_groundtruth = require_groundtruth;
  VioInput out{settings, {}, io::open_dataset(dir, options.topics), io::event_cache_dir(options)};
  out.sequence = io::read_sequence(*out.dataset, options);
  if (out.sequence.calib) out.settings.vio.camera = *out.sequence.calib;
  return out;
}

namespace {

/// The events of `source`, with the thread CPU time spent pulling them added to `cpu_ms`.
class TimedEventStream : public io::EventStream {
 public:
  TimedEventStream(std::unique_ptr<io::EventStream> source, double& cpu_ms) : source_(std::move(source)), cpu_ms_(cpu_ms) {}
  bool next(Events& batch) override {
    StageClock clock(cpu_ms_);
    return source_->next(batch);
  }
  std::size_t size_hint() const override { return source_->size_hint(); }

 private:
  std::unique_ptr<io::EventStream> source_;
  double& cpu_ms_;
};

}  // namespace

VioRunResult run(const VioInput& input, const RunOptions& options) {
  const io::Sequence& sequence = input.sequence;
  if (input.settings.frames == FrameKind::events) {
    const io::Dataset& dataset = *input.dataset;
    double reading_ms = 0;
    auto stream = std::make_unique<TimedEventStream>(
        dataset.events(sequence.width, sequence.height, input.event_cache_dir), reading_ms);
    accumulator::FrameGenerator generator(input.settings.accumulator, std::move(stream), sequence.width, sequence.height,
                                          options.frame_clock_offset);
    if (generator.events_read() == 0) throw InputError(dataset.where(dataset.events_name()), "no events");
    const VioConfig& config = input.settings.vio;
    std::optional<RotationCompensation> compensation;
    if (config.compensate_rotation) {  // resolve() has checked the decay
      compensation.emplace(config.camera, config.body_T_cam.topLeftCorner<3, 3>(), sequence.imu, config.td);
      generator.set_slice_warp([&compensation](const Event* begin, const Event* end, Nanoseconds t_ref, Events& out) {
        compensation->warp(begin, end, t_ref, out);
      });
    }
    reading_ms = 0;  // the first batch was read before run_vio's clock starts: keep the stages summing to cpu_s
    VioRunResult result = run_vio(input.settings.vio, first_seconds(event_frame_source(generator), options.max_seconds),
                                  sequence.imu, options);
    result.stats.events = generator.events_read();
    // Reading is inside frame generation (the generator pulls the events it needs): its own stage.
    const double n = result.stats.frames > 0 ? static_cast<double>(result.stats.frames) : 1.0;
    result.stats.stage_ms["event_reading"] = reading_ms / n;
    result.stats.stage_ms["frame_generation"] -= reading_ms / n;
    return result;
  }
  const FrameSource decode =
      first_seconds(image_frame_source(sequence.images, options.first_image), options.max_seconds);
  if (!options.decode_images_first) return run_vio(input.settings.vio, decode, sequence.imu, options);
  std::vector<FrameInput> images;
  for (FrameInput image; decode(image);) images.push_back(image);
  return run_vio(input.settings.vio, memory_frame_source(images), sequence.imu, options);
}

void write_states_csv(const std::string& file, const std::vector<VioFrameState>& states) {
  std::ostringstream out;
  out.precision(9);
  out << "t,vx,vy,vz,bax,bay,baz,bgx,bgy,bgz,td\n";
  for (const VioFrameState& s : states) {
    out << format_seconds(s.t);
    for (const Eigen::Vector3d* v : {&s.velocity, &s.acc_bias, &s.gyr_bias})
      for (int i = 0; i < 3; ++i) out << ',' << (*v)(i);
    out << ',' << s.td << '\n';
  }
  write_file_atomic(file, out.str());
}

namespace {
// Fewer solvable tracks than this give no near depth for the static-scene check.
constexpr std::size_t kMinNearDepthTracks = 10;
}  // namespace

VioRunResult run_vio(const VioConfig& config, const FrameSource& frames, const ImuSamples& imu,
                     const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start_ms = thread_cpu_ms();
  FeatureTracker tracker(config.camera, config.tracker);
  const Eigen::Matrix3d R_bc = config.body_T_cam.topLeftCorner<3, 3>();
  Estimator estimator(config);

  VioRunResult result;
  double frame_generation_ms = 0, tracking_ms = 0;
  std::size_t next_imu = 0;
  Nanoseconds first_t = 0, last_t = 0;
  const Nanoseconds imu_end = imu.empty() ? 0 : imu.back().t;
  FrameInput frame;
  for (;;) {
    {
      StageClock clock(frame_generation_ms);
      if (!frames(frame)) break;
    }
    if (result.stats.frames == 0) first_t = last_t = frame.t;
    ++result.stats.frames;
    FeatureFrame features;
    {
      StageClock clock(tracking_ms);
      // KLT's initial guess: the gyroscope's turn since the previous frame.
      const Nanoseconds td = from_seconds(estimator.td());
      const Eigen::Matrix3d turn = gyro_camera_rotation(imu, last_t + td, frame.t + td, estimator.gyr_bias(), R_bc);
      // The static-scene check's prior: the window's newest velocity over the frame interval, in
      // the previous camera's frame, and the near depth of the window's tracks (their tenth
      // percentile, from at least kMinNearDepthTracks).
      StaticScenePrior prior;
      const double near_depth =
          estimator.initialized() ? estimator.feature_manager().depth_quantile(0.1, kMinNearDepthTracks) : 0.0;
      if (near_depth > 0) {
        prior.p_prev_cur = estimator.camera_pose().q.toRotationMatrix().transpose() * estimator.velocity() *
                           to_seconds(frame.t - last_t);
        prior.near_depth_m = near_depth;
      }
      // VINS-Fusion's predictPtsInNextFrame: the tracks with a depth where the IMU puts them.
      std::vector<TrackPrediction> predicted;
      if (config.tracker.predict_with_depth && result.stats.frames > 1)
        predicted = estimator.predict_tracks(imu, frame.t + td);
      features = tracker.track(frame.t, frame.gray, result.stats.frames > 1 ? &turn : nullptr,
                               near_depth > 0 ? &prior : nullptr, predicted.empty() ? nullptr : &predicted);
    }
    last_t = frame.t;
    if (options.track_observer) options.track_observer(features, tracker);
    if (options.feature_filter) options.feature_filter(features);
    feed_frame(estimator, features, imu, next_imu);
    tracker.remove_tracks(estimator.removed_outliers());
    const bool go_on = !options.observer || options.observer(estimator);
    if (estimator.initialized()) {
      if (result.stats.initialized_at_s < 0) result.stats.initialized_at_s = to_seconds(frame.t - first_t);
      result.camera_trajectory.push_back(estimator.camera_pose());
      result.body_trajectory.push_back(estimator.body_pose());
      result.states.push_back({result.body_trajectory.back().t, estimator.velocity(), estimator.acc_bias(),
                               estimator.gyr_bias(), estimator.td()});
    }
    if (options.progress && imu_end > first_t)
      options.progress(std::min(1.0, to_seconds(frame.t - first_t) / to_seconds(imu_end - first_t)));
    if (!go_on) break;
  }
  result.stats.keyframes = static_cast<std::size_t>(estimator.keyframes());
  result.stats.reinitializations = estimator.reinitializations();
  result.stats.failures = estimator.failures();
  for (const Estimator::Restart& r : estimator.restarts()) result.stats.restarts.push_back({to_seconds(r.t), r.reason});
  result.stats.tracks_lost_per_frame = tracker.lost_per_frame();
  result.stats.tracks_lost_per_frame_by_check = tracker.lost_per_frame_by_check();
  result.stats.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.stats.cpu_s = (thread_cpu_ms() - cpu_start_ms) * 1e-3;
  result.stats.sequence_s = result.stats.frames > 1 ? to_seconds(last_t - first_t) + 1.0 / config.frame_rate_hz : 0;
  result.stats.realtime_factor = result.stats.wall_s > 0 ? result.stats.sequence_s / result.stats.wall_s : 0;
  const double n = result.stats.frames > 0 ? static_cast<double>(result.stats.frames) : 1.0;
  const EstimatorTiming& timing = estimator.timing();
  std::map<std::string, double>& stage = result.stats.stage_ms;
  stage["frame_generation"] = frame_generation_ms / n;
  stage["tracking"] = tracking_ms / n;
  stage["preintegration"] = timing.preintegration_ms / n;
  stage["initialization"] = timing.initialization_ms / n;
  stage["triangulation"] = timing.triangulation_ms / n;
  stage["optimization"] = timing.optimization_ms / n;
  stage["marginalization"] = timing.marginalization_ms / n;
  double measured_ms = 0;
  for (const auto& [name, ms] : stage) measured_ms += ms;
  // Bookkeeping between the stages: the tracks container, keyframe and failure tests, the run loop.
  stage["other"] = result.stats.cpu_s * 1e3 / n - measured_ms;
  return result;
}

}  // namespace es::vio
