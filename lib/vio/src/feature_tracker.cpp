#include "es/vio/feature_tracker.hpp"

#include "es/core/so3.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace es::vio {

namespace {

// OpenCV's RANSAC draws from cv::theRNG(); resetting it before each call makes the outlier set a
// function of the input alone.
constexpr std::uint64_t kRansacSeed = 0x5eed'f00d'1234'5678ULL;
// VINS-Mono's feature tracker equalizes with cv::createCLAHE(3.0, cv::Size(8, 8)).
constexpr double kEqualizeClipLimit = 3.0;
constexpr int kEqualizeTiles = 8;

// VINS-Fusion's floor for tracking with a prediction: fewer tracks found than this around their
// guesses, and every track is searched again from its old place with the full pyramid.
constexpr std::size_t kMinPredictedFound = 10;

// A predicted point nearer than this (m; FeatureManager::kMinDepth) is no guess: the turn's is taken.
constexpr double kMinPredictedDepth = 0.1;

// KLT stops after `max_iterations` Gauss-Newton steps or at a step under 0.01 px (OpenCV's and
// VINS' criteria but for the cap); frame to frame, backwards and against the anchors alike.
cv::TermCriteria klt_criteria(int max_iterations) {
  return {cv::TermCriteria::COUNT | cv::TermCriteria::EPS, max_iterations, 0.01};
}

bool in_border(const cv::Point2f& p, const cv::Size& size, float border) {
  return p.x >= border && p.y >= border && p.x < size.width - border && p.y < size.height - border;
}

template <typename T>
void keep_where(std::vector<T>& values, const std::vector<unsigned char>& keep) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!keep[i]) continue;
    if (out != i) values[out] = std::move(values[i]);
    ++out;
  }
  values.resize(out);
}

}  // namespace

struct FeatureTracker::State {
  cv::Mat previous_image;  // after pre-processing
  // Its KLT pyramid with the Scharr derivatives: built once, when the image arrives, and used by
  // the backward check of that frame and the forward tracking of the next. Passed an image,
  // calcOpticalFlowPyrLK builds both pyramids and the first one's derivatives at every call.
  std::vector<cv::Mat> previous_pyramid;
  Nanoseconds previous_t = 0;
  bool has_previous = false;
  // Parallel arrays, one entry per live track.
  std::vector<cv::Point2f> pixels;
  std::vector<int> ids;
  std::vector<int> track_lengths;
  std::vector<Eigen::Vector2d> normalized;
  std::vector<Eigen::Vector2d> velocities;
  // Per track the frame (a count of calls) and the pixel of its first observation, and the
  // pyramids of the frames some live track started in (anchored refinement).
  std::vector<int> anchor_frames;
  std::vector<cv::Point2f> anchor_pixels;
  std::map<int, std::vector<cv::Mat>> anchor_pyramids;
  int frame_index = 0;
  // Per track its normalized points over the last frames, newest last (static-scene check).
  std::vector<std::deque<Eigen::Vector2d>> histories;
  // The camera's motion between consecutive frames, newest last, as far back as it is known
  // without a break: R_prev_cur and p_prev_cur of each step.
  struct Step {
    Eigen::Matrix3d R;
    Eigen::Vector3d p;
  };
  std::deque<Step> steps;
  double near_depth_m = 0;  // the window's near depth at the newest step
  int next_id = 0;
  std::vector<Eigen::Vector2d> epipolar_rejects;  // this call's, raw pixels
  std::vector<Eigen::Vector2d> static_rejects;
  std::vector<StaticCheck> static_checks;
  std::vector<KltRecord> klt_records;
  // Where the estimator rejected tracks (TrackerOptions::outlier_mask_px): closed to new corners
  // up to and including frame `until`.
  struct OutlierSpot {
    cv::Point2f pixel;
    int until = 0;
  };
  std::vector<OutlierSpot> outlier_spots;
  std::vector<Eigen::Vector2d> closed_spots;  // this call's spots that closed their place
  TrackLosses losses;  // every track that ends, by the check that ended it
  double total_ms = 0;
  std::size_t calls = 0;

  void keep(const std::vector<unsigned char>& mask) {
    keep_where(pixels, mask);
    keep_where(ids, mask);
    keep_where(track_lengths, mask);
    keep_where(normalized, mask);
    keep_where(velocities, mask);
    keep_where(histories, mask);
    keep_where(anchor_frames, mask);
    keep_where(anchor_pixels, mask);
  }
};

FeatureTracker::FeatureTracker(const PinholeRadtan& camera, const TrackerOptions& options)
    : camera_(camera), options_(options), state_(std::make_shared<State>()) {
  if (options_.max_cnt < 0 || options_.min_dist < 0 || options_.F_threshold <= 0 || options_.pyramid_levels < 0 ||
      options_.flow_back_pyramid_levels < 0 ||
      options_.window_px < 3 || options_.predicted_pyramid_levels < -1 || options_.max_iterations < 1 ||
      options_.flow_back_max_px <= 0 || options_.quality_level <= 0 ||
      options_.block_size < 1 || options_.blur_sigma_px < 0 || !(options_.anchor_refine_max_px >= 0) ||
      options_.static_check_frames < 0 ||
      options_.static_check_px <= 0)
    throw std::invalid_argument("FeatureTracker: invalid TrackerOptions");
  // Single-threaded numerics: results must not depend on how OpenCV splits its work.
  cv::setNumThreads(1);
}

cv::Mat remove_isolated_pixels(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC1)
    throw std::invalid_argument("remove_isolated_pixels: expected a non-empty CV_8UC1 image");
  // A lit pixel whose 3x3 neighbourhood (outside the image: unlit) holds no other lit pixel: lit
  // counts per column over three rows, summed over three columns. Branch-free byte loops the
  // compiler vectorizes (14 us a frame against OpenCV's five whole-image passes' 104-111 us, 5 %
  // and 20 % of the pixels lit); rows are rolled, so each is turned into 0/1 once.
  cv::Mat out = image.clone();
  const int rows = image.rows, cols = image.cols;
  // One unlit column either side; lit[r] is row y - 1 + r.
  std::vector<unsigned char> lit_rows[3], column_count(static_cast<std::size_t>(cols) + 2, 0);
  for (auto& r : lit_rows) r.assign(static_cast<std::size_t>(cols) + 2, 0);
  const auto load = [&](std::vector<unsigned char>& dst, int y) {
    if (y < 0 || y >= rows) {
      std::fill(dst.begin(), dst.end(), 0);
      return;
    }
    const unsigned char* src = image.ptr<unsigned char>(y);
    for (int x = 0; x < cols; ++x) dst[x + 1] = src[x] != 0;
  };
  load(lit_rows[1], 0);
  load(lit_rows[2], 1);
  for (int y = 0; y < rows; ++y) {
    const unsigned char *a = lit_rows[0].data(), *m = lit_rows[1].data(), *b = lit_rows[2].data();
    unsigned char* c = column_count.data();
    for (int x = 0; x < cols + 2; ++x) c[x] = static_cast<unsigned char>(a[x] + m[x] + b[x]);
    unsigned char* out_row = out.ptr<unsigned char>(y);
    for (int x = 0; x < cols; ++x) {
      const bool isolated = (m[x + 1] != 0) & (c[x] + c[x + 1] + c[x + 2] == 1);
      out_row[x] = isolated ? 0 : out_row[x];
    }
    std::swap(lit_rows[0], lit_rows[1]);
    std::swap(lit_rows[1], lit_rows[2]);
    load(lit_rows[2], y + 2);
  }
  return out;
}

cv::Mat FeatureTracker::preprocess(const cv::Mat& gray) const {
  cv::Mat equalized = gray;
  if (options_.equalize) {
    const cv::Ptr<cv::CLAHE> clahe = cv::createCLAHE(kEqualizeClipLimit, cv::Size(kEqualizeTiles, kEqualizeTiles));
    clahe->apply(gray, equalized);
  }
  const cv::Mat image = options_.remove_isolated_pixels ? remove_isolated_pixels(equalized) : equalized.clone();
  if (options_.blur_sigma_px <= 0) return image;
  cv::Mat blurred;
  cv::GaussianBlur(image, blurred, cv::Size(0, 0), options_.blur_sigma_px, options_.blur_sigma_px,
                   cv::BORDER_REPLICATE);
  return blurred;
}

FeatureFrame FeatureTracker::track(Nanoseconds t, const cv::Mat& gray, const Eigen::Matrix3d* R_prev_cur,
                                   const StaticScenePrior* prior, const std::vector<TrackPrediction>* predicted) {
  const auto start = std::chrono::steady_clock::now();
  if (gray.empty() || gray.type() != CV_8UC1)
    throw std::invalid_argument("FeatureTracker::track: expected a non-empty CV_8UC1 image");
  State& s = *state_;
  if (s.has_previous) {
    if (t <= s.previous_t)
      throw std::invalid_argument("FeatureTracker::track: frame times must increase, got " + std::to_string(t) +
                                  " after " + std::to_string(s.previous_t));
    if (gray.size() != s.previous_image.size())
      throw std::invalid_argument("FeatureTracker::track: image size changed between frames");
  }
  const cv::Mat image = preprocess(gray);
  const cv::Size window(options_.window_px, options_.window_px);
  const cv::TermCriteria criteria = klt_criteria(options_.max_iterations);

  // Pyramidal KLT of the points whose `status` is set, from `from` towards `to` (the initial guess
  // with OPTFLOW_USE_INITIAL_FLOW); clears the status of those lost. KLT treats every point on its
  // own, so the points already lost are left out: the others' results are the same.
  // `errors`, if given, receives each live point's KLT error.
  const auto track_points = [&](const std::vector<cv::Mat>& from_pyramid, const std::vector<cv::Mat>& to_pyramid,
                                const std::vector<cv::Point2f>& from, std::vector<cv::Point2f>& to,
                                std::vector<unsigned char>& status, int levels, int flags,
                                std::vector<float>* errors) {
    std::vector<std::size_t> live;
    for (std::size_t i = 0; i < status.size(); ++i)
      if (status[i]) live.push_back(i);
    if (live.empty()) return;
    std::vector<cv::Point2f> live_from(live.size()), live_to(live.size());
    for (std::size_t j = 0; j < live.size(); ++j) {
      live_from[j] = from[live[j]];
      live_to[j] = to[live[j]];
    }
    std::vector<unsigned char> live_status;
    std::vector<float> error;
    cv::calcOpticalFlowPyrLK(from_pyramid, to_pyramid, live_from, live_to, live_status, error, window, levels,
                             criteria, flags);
    for (std::size_t j = 0; j < live.size(); ++j) {
      to[live[j]] = live_to[j];
      status[live[j]] = live_status[j];
      if (errors) (*errors)[live[j]] = error[j];
    }
  };

  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(image, pyramid, window, options_.pyramid_levels, true);
  s.epipolar_rejects.clear();
  s.static_rejects.clear();
  s.static_checks.clear();
  s.klt_records.clear();
  if (s.has_previous && !s.pixels.empty()) {
    std::vector<cv::Point2f> tracked = s.pixels;
    std::vector<unsigned char> status;
    int flags = 0;
    // Features the turn takes out of the image are lost: searched for from their old place, KLT
    // would only find some other corner.
    std::vector<unsigned char> predicted_inside(s.pixels.size(), 1);
    // A repeated image (an event camera's frames without new events) shows no motion whatever the
    // IMU says: KLT must find that, so that the estimator sees a frozen view.
    const bool repeated = cv::norm(image, s.previous_image, cv::NORM_INF) == 0;
    // The static-scene check looks back only over frames whose motion is known (and not over a
    // repeated image, whose features must stay still for the estimator to see a frozen view).
    if (R_prev_cur && prior && !repeated && prior->near_depth_m > 0 && options_.static_check_frames > 0) {
      s.steps.push_back({*R_prev_cur, prior->p_prev_cur});
      s.near_depth_m = prior->near_depth_m;
      while (s.steps.size() > static_cast<std::size_t>(options_.static_check_frames)) s.steps.pop_front();
    } else {
      s.steps.clear();
    }
    if ((R_prev_cur || predicted) && !repeated) {
      // Where the back end expects a track with a depth (its point in this camera), else where the
      // turn alone moves its bearing; the full pyramid still searches around it. Both lists are in
      // id order (ids grow as tracks are added, and removals keep the order).
      std::size_t next_prediction = 0;
      for (std::size_t i = 0; i < s.pixels.size(); ++i) {
        const Eigen::Vector3d bearing(s.normalized[i].x(), s.normalized[i].y(), 1.0);
        Eigen::Vector3d b = R_prev_cur ? Eigen::Vector3d(R_prev_cur->transpose() * bearing) : bearing;
        if (predicted) {
          while (next_prediction < predicted->size() && (*predicted)[next_prediction].id < s.ids[i]) ++next_prediction;
          if (next_prediction < predicted->size() && (*predicted)[next_prediction].id == s.ids[i] &&
              (*predicted)[next_prediction].point.z() > kMinPredictedDepth)
            b = (*predicted)[next_prediction].point;
        }
        const Eigen::Vector2d p = b.z() > 0.1 ? camera_.project(b) : Eigen::Vector2d(-1, -1);
        const cv::Point2f guess(static_cast<float>(p.x()), static_cast<float>(p.y()));
        if (p.allFinite() && in_border(guess, image.size(), 0.0f)) {
          tracked[i] = guess;
        } else {
          predicted_inside[i] = 0;
        }
      }
      flags = cv::OPTFLOW_USE_INITIAL_FLOW;
    }
    // Those the turn takes out are not tracked; the backward check runs on those found forward.
    status = predicted_inside;
    const auto count_zero = [](const std::vector<unsigned char>& v) {
      return static_cast<std::size_t>(std::count(v.begin(), v.end(), 0));
    };
    std::size_t out_of_view = count_zero(status);
    std::vector<float> klt_errors(s.pixels.size(), std::numeric_limits<float>::quiet_NaN());
    if (flags == cv::OPTFLOW_USE_INITIAL_FLOW && options_.predicted_pyramid_levels >= 0 &&
        options_.predicted_pyramid_levels < options_.pyramid_levels) {
      track_points(s.previous_pyramid, pyramid, s.pixels, tracked, status, options_.predicted_pyramid_levels, flags,
                   &klt_errors);
      if (s.pixels.size() - count_zero(status) < kMinPredictedFound) {
        // The guesses failed (a turn the gyroscope got wrong): every track, those the guess took out
        // of view too, is searched for from its old place over the whole pyramid.
        tracked = s.pixels;
        status.assign(s.pixels.size(), 1);
        out_of_view = 0;
        track_points(s.previous_pyramid, pyramid, s.pixels, tracked, status, options_.pyramid_levels, 0, &klt_errors);
      }
    } else {
      track_points(s.previous_pyramid, pyramid, s.pixels, tracked, status, options_.pyramid_levels, flags, &klt_errors);
    }
    s.losses.out_of_view += out_of_view;
    s.losses.klt += count_zero(status) - out_of_view;
    for (std::size_t i = 0; i < status.size(); ++i) {
      s.klt_records.push_back({s.ids[i], Eigen::Vector2d(s.pixels[i].x, s.pixels[i].y),
                               Eigen::Vector2d(tracked[i].x, tracked[i].y), status[i] != 0, klt_errors[i],
                               std::numeric_limits<double>::quiet_NaN(), false});
    }
    if (options_.flow_back) {
      // The round trip must come home: a point that KLT would track back elsewhere is ambiguous.
      std::vector<cv::Point2f> back = s.pixels;
      const std::size_t lost_forward = count_zero(status);
      track_points(pyramid, s.previous_pyramid, tracked, back, status,
                   std::min(options_.flow_back_pyramid_levels, options_.pyramid_levels), cv::OPTFLOW_USE_INITIAL_FLOW,
                   nullptr);
      s.losses.backward += count_zero(status) - lost_forward;  // not found on the way back
      for (std::size_t i = 0; i < status.size(); ++i) {
        if (!status[i]) continue;
        s.klt_records[i].backward_px = cv::norm(back[i] - s.pixels[i]);
        if (s.klt_records[i].backward_px > options_.flow_back_max_px) {
          status[i] = 0;
          ++s.losses.backward;
        }
      }
    }
    for (std::size_t i = 0; i < status.size(); ++i) {
      if (status[i] && !in_border(tracked[i], image.size(), 1.0f)) {
        status[i] = 0;
        ++s.losses.border;
      }
    }
    if (options_.anchor_refine_max_px > 0 && !repeated) refine_against_anchors(pyramid, tracked, status);
    move_outlier_spots(tracked, status, R_prev_cur);
    s.pixels = tracked;
    std::vector<Eigen::Vector2d> previous_normalized = s.normalized;
    s.keep(status);
    keep_where(previous_normalized, status);
    for (std::size_t i = 0; i < s.pixels.size(); ++i) {
      s.normalized[i] = camera_.pixel_to_normalized(Eigen::Vector2d(s.pixels[i].x, s.pixels[i].y));
      s.histories[i].push_back(s.normalized[i]);
      while (s.histories[i].size() > static_cast<std::size_t>(options_.static_check_frames) + 1) s.histories[i].pop_front();
    }
    std::size_t before = s.ids.size();
    reject_moving_on_their_own(previous_normalized);
    s.losses.moving += before - s.ids.size();
    before = s.ids.size();
    reject_with_fundamental_matrix(previous_normalized);
    s.losses.epipolar += before - s.ids.size();
    const double dt = to_seconds(t - s.previous_t);
    for (std::size_t i = 0; i < s.ids.size(); ++i) {
      s.velocities[i] = (s.normalized[i] - previous_normalized[i]) / dt;
      ++s.track_lengths[i];
    }
  }

  const std::size_t before_spacing = s.ids.size();
  keep_longest_tracks_apart(image.size());
  s.losses.spacing += before_spacing - s.ids.size();
  add_new_corners(image);

  FeatureFrame frame;
  frame.t = t;
  frame.features.reserve(s.ids.size());
  for (std::size_t i = 0; i < s.ids.size(); ++i) {
    FeatureObservation obs;
    obs.id = s.ids[i];
    obs.point = Eigen::Vector3d(s.normalized[i].x(), s.normalized[i].y(), 1.0);
    obs.pixel = Eigen::Vector2d(s.pixels[i].x, s.pixels[i].y);
    obs.track_length = s.track_lengths[i];
    obs.velocity = s.velocities[i];
    frame.features.push_back(obs);
  }
  std::sort(frame.features.begin(), frame.features.end(),
            [](const FeatureObservation& a, const FeatureObservation& b) { return a.id < b.id; });
  if (!s.klt_records.empty()) {
    std::vector<int> kept_ids(s.ids);
    std::sort(kept_ids.begin(), kept_ids.end());
    for (KltRecord& record : s.klt_records)
      record.kept = std::binary_search(kept_ids.begin(), kept_ids.end(), record.id);
  }

  if (options_.anchor_refine_max_px > 0) {
    // Keep the pyramids that live tracks started in, and this frame's if a track starts here.
    for (auto it = s.anchor_pyramids.begin(); it != s.anchor_pyramids.end();)
      it = std::find(s.anchor_frames.begin(), s.anchor_frames.end(), it->first) == s.anchor_frames.end()
               ? s.anchor_pyramids.erase(it)
               : std::next(it);
    if (std::find(s.anchor_frames.begin(), s.anchor_frames.end(), s.frame_index) != s.anchor_frames.end())
      s.anchor_pyramids[s.frame_index] = pyramid;
  }
  ++s.frame_index;
  s.previous_image = image;
  s.previous_pyramid = std::move(pyramid);
  s.previous_t = t;
  s.has_previous = true;
  s.total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ++s.calls;
  return frame;
}

void FeatureTracker::reject_with_fundamental_matrix(std::vector<Eigen::Vector2d>& previous_normalized) {
  State& s = *state_;
  if (s.pixels.size() < 8) return;
  // RANSAC on undistorted points, expressed in pixels of an ideal camera so that F_threshold is px.
  std::vector<cv::Point2f> from, to;
  from.reserve(s.pixels.size());
  to.reserve(s.pixels.size());
  for (std::size_t i = 0; i < s.pixels.size(); ++i) {
    const Eigen::Vector2d a = camera_.normalized_to_ideal_pixel(previous_normalized[i]);
    const Eigen::Vector2d b = camera_.normalized_to_ideal_pixel(s.normalized[i]);
    from.emplace_back(static_cast<float>(a.x()), static_cast<float>(a.y()));
    to.emplace_back(static_cast<float>(b.x()), static_cast<float>(b.y()));
  }
  std::vector<unsigned char> inliers;
  cv::theRNG().state = kRansacSeed;
  const cv::Mat F = cv::findFundamentalMat(from, to, cv::FM_RANSAC, options_.F_threshold, 0.99, inliers);
  // A degenerate configuration (no motion, all points on a line) gives no F: keep everything.
  if (F.empty() || inliers.size() != s.pixels.size()) return;
  for (std::size_t i = 0; i < inliers.size(); ++i)
    if (!inliers[i]) s.epipolar_rejects.emplace_back(s.pixels[i].x, s.pixels[i].y);
  s.keep(inliers);
  keep_where(previous_normalized, inliers);
}

void FeatureTracker::reject_moving_on_their_own(std::vector<Eigen::Vector2d>& previous_normalized) {
  State& s = *state_;
  if (s.steps.empty()) return;
  // The motion from frame n-l to the newest frame n, for l = 1..steps: R_{n-l,n} and the newest
  // camera centre in frame n-l (composed newest first: T_{a,c} = T_{a,b} T_{b,c}).
  std::vector<State::Step> back(s.steps.size());
  back[0] = s.steps.back();
  for (std::size_t l = 1; l < s.steps.size(); ++l) {
    const State::Step& step = s.steps[s.steps.size() - 1 - l];
    back[l] = {step.R * back[l - 1].R, step.p + step.R * back[l - 1].p};
  }
  const double near_depth = s.near_depth_m;
  std::vector<unsigned char> keep(s.ids.size(), 1);
  bool any = false;
  for (std::size_t i = 0; i < s.ids.size(); ++i) {
    const std::deque<Eigen::Vector2d>& history = s.histories[i];
    const std::size_t l = std::min(history.size() - 1, back.size());
    if (l == 0) continue;
    const Eigen::Vector2d& x_ref = history[history.size() - 1 - l];
    // Where the turn alone takes the reference bearing (a point at infinity), and where a static
    // point at the near depth would be: a static point lies on the segment between the two, as far
    // along it as it is near. The window's velocity may be off by kStaticCheckSpeedMargin - 1 of
    // itself, which moves the point by that share of its parallax in any direction.
    const Eigen::Vector3d b_ref(x_ref.x(), x_ref.y(), 1.0);
    const Eigen::Matrix3d Rt = back[l - 1].R.transpose();
    const Eigen::Vector3d far = Rt * b_ref;
    const Eigen::Vector3d near = Rt * (b_ref - back[l - 1].p / near_depth);
    if (far.z() < 0.1 || near.z() < 0.1) continue;
    const Eigen::Vector2d x_far = far.head<2>() / far.z(), x_near = near.head<2>() / near.z();
    const Eigen::Vector2d segment = x_near - x_far;
    const double length_sq = segment.squaredNorm();
    const double u = length_sq > 0 ? std::clamp((history.back() - x_far).dot(segment) / length_sq, 0.0, 1.0) : 0.0;
    const double off_px = camera_.fx * (history.back() - (x_far + u * segment)).norm();
    // What the velocity's error can add: a share of the parallax the track shows, and no more than
    // that share of a static point's at the near depth.
    const double parallax = std::min(std::sqrt(length_sq), (history.back() - x_far).norm());
    const double allowed_px = options_.static_check_px + (kStaticCheckSpeedMargin - 1.0) * camera_.fx * parallax;
    s.static_checks.push_back({Eigen::Vector2d(s.pixels[i].x, s.pixels[i].y), off_px, allowed_px});
    if (off_px > allowed_px) {
      keep[i] = 0;
      any = true;
      s.static_rejects.emplace_back(s.pixels[i].x, s.pixels[i].y);
    }
  }
  if (!any) return;
  s.keep(keep);
  keep_where(previous_normalized, keep);
}

void FeatureTracker::keep_longest_tracks_apart(const cv::Size& size) {
  State& s = *state_;
  // Longest tracks claim their neighbourhood first; ties go to the older id so order is total.
  std::vector<std::size_t> order(s.ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (s.track_lengths[a] != s.track_lengths[b]) return s.track_lengths[a] > s.track_lengths[b];
    return s.ids[a] < s.ids[b];
  });
  // The distance test is exact; the raster mask only tells goodFeaturesToTrack where to look.
  mask_ = cv::Mat(size, CV_8UC1, cv::Scalar(255));
  std::vector<unsigned char> keep(s.ids.size(), 0);
  std::vector<cv::Point2f> kept;
  const int radius = static_cast<int>(std::ceil(options_.min_dist));
  for (const std::size_t i : order) {
    if (!far_from_all(s.pixels[i], kept)) continue;
    keep[i] = 1;
    kept.push_back(s.pixels[i]);
    const cv::Point centre(static_cast<int>(std::lround(s.pixels[i].x)), static_cast<int>(std::lround(s.pixels[i].y)));
    if (radius > 0) cv::circle(mask_, centre, radius, cv::Scalar(0), cv::FILLED);
  }
  s.keep(keep);
  const int spot_radius = static_cast<int>(std::ceil(options_.outlier_mask_px));
  const double cluster_sq = 4 * options_.outlier_mask_px * options_.outlier_mask_px;
  const auto clustered = [&](const State::OutlierSpot& spot) {
    int n = 0;
    for (const State::OutlierSpot& other : s.outlier_spots) {
      const cv::Point2f d = other.pixel - spot.pixel;
      n += other.until >= s.frame_index && static_cast<double>(d.dot(d)) <= cluster_sq;
    }
    return n >= options_.outlier_mask_cluster;
  };
  s.closed_spots.clear();
  for (const State::OutlierSpot& spot : s.outlier_spots) {
    if (spot.until < s.frame_index || spot_radius <= 0 || !clustered(spot)) continue;
    cv::circle(mask_, cv::Point(static_cast<int>(std::lround(spot.pixel.x)), static_cast<int>(std::lround(spot.pixel.y))),
               spot_radius, cv::Scalar(0), cv::FILLED);
    s.closed_spots.emplace_back(spot.pixel.x, spot.pixel.y);
  }
}

bool FeatureTracker::far_from_all(const cv::Point2f& p, const std::vector<cv::Point2f>& others) const {
  const double min_sq = options_.min_dist * options_.min_dist;
  for (const cv::Point2f& q : others) {
    const double dx = static_cast<double>(p.x) - q.x, dy = static_cast<double>(p.y) - q.y;
    if (dx * dx + dy * dy < min_sq) return false;
  }
  return true;
}

void FeatureTracker::add_new_corners(const cv::Mat& image) {
  State& s = *state_;
  const int wanted = options_.max_cnt - static_cast<int>(s.ids.size());
  if (wanted <= 0) return;
  // A few spare candidates make up for those the exact distance test drops at the mask's rim.
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(image, corners, wanted + 16, options_.quality_level, std::max(options_.min_dist, 1.0),
                          mask_, options_.block_size);
  std::vector<cv::Point2f> taken = s.pixels;
  int added = 0;
  for (const cv::Point2f& corner : corners) {
    if (added == wanted) break;
    if (!far_from_all(corner, taken)) continue;
    taken.push_back(corner);
    ++added;
    s.pixels.push_back(corner);
    s.ids.push_back(s.next_id++);
    s.track_lengths.push_back(1);
    s.normalized.push_back(camera_.pixel_to_normalized(Eigen::Vector2d(corner.x, corner.y)));
    s.velocities.push_back(Eigen::Vector2d::Zero());
    s.histories.push_back({s.normalized.back()});
    s.anchor_frames.push_back(s.frame_index);
    s.anchor_pixels.push_back(corner);
  }
}

void FeatureTracker::refine_against_anchors(const std::vector<cv::Mat>& pyramid, std::vector<cv::Point2f>& tracked,
                                            const std::vector<unsigned char>& status) const {
  const State& s = *state_;
  const cv::Size window(options_.window_px, options_.window_px);
  const cv::TermCriteria criteria = klt_criteria(options_.max_iterations);
  const double max_sq = options_.anchor_refine_max_px * options_.anchor_refine_max_px;
  // One KLT call per anchor frame, over the live tracks that started there (not in the previous
  // frame: frame to frame is already against their first patch), in map order (deterministic).
  for (const auto& [frame, anchor_pyramid] : s.anchor_pyramids) {
    if (frame == s.frame_index - 1) continue;
    std::vector<std::size_t> members;
    std::vector<cv::Point2f> from, to;
    for (std::size_t i = 0; i < s.anchor_frames.size(); ++i) {
      if (s.anchor_frames[i] != frame || !status[i]) continue;
      members.push_back(i);
      from.push_back(s.anchor_pixels[i]);
      to.push_back(tracked[i]);
    }
    if (members.empty()) continue;
    std::vector<unsigned char> found;
    std::vector<float> error;
    cv::calcOpticalFlowPyrLK(anchor_pyramid, pyramid, from, to, found, error, window, 0, criteria,
                             cv::OPTFLOW_USE_INITIAL_FLOW);
    for (std::size_t j = 0; j < members.size(); ++j) {
      const cv::Point2f d = to[j] - tracked[members[j]];
      if (found[j] && static_cast<double>(d.dot(d)) <= max_sq && in_border(to[j], pyramid[0].size(), 1.0f))
        tracked[members[j]] = to[j];
    }
  }
}

void FeatureTracker::remove_tracks(const std::vector<int>& ids) {
  State& s = *state_;
  std::vector<unsigned char> keep(s.ids.size(), 1);
  for (std::size_t i = 0; i < s.ids.size(); ++i) {
    keep[i] = std::find(ids.begin(), ids.end(), s.ids[i]) == ids.end();
    // frame_index already counts the frame these tracks were last seen in.
    if (!keep[i] && options_.outlier_mask_px > 0)
      s.outlier_spots.push_back({s.pixels[i], s.frame_index - 1 + options_.outlier_mask_frames});
  }
  s.keep(keep);
}

void FeatureTracker::move_outlier_spots(const std::vector<cv::Point2f>& tracked, const std::vector<unsigned char>& status,
                                        const Eigen::Matrix3d* R_prev_cur) {
  State& s = *state_;
  if (s.outlier_spots.empty()) return;
  // Spots of frames before this one (frame_index) that are still open move by the mean step of the
  // kSpotNeighbours live tracks nearest to them (those at equal distance by index), by the turn
  // alone when no track lives. The tracks nearest the rejected ones may be rejected too, so there
  // is no bound on how far the neighbours are.
  constexpr std::size_t kSpotNeighbours = 4;
  std::vector<State::OutlierSpot> moved;
  std::vector<std::pair<double, std::size_t>> by_distance;
  for (const State::OutlierSpot& spot : s.outlier_spots) {
    if (spot.until < s.frame_index) continue;
    by_distance.clear();
    for (std::size_t i = 0; i < status.size(); ++i) {
      if (!status[i]) continue;
      const cv::Point2f d = s.pixels[i] - spot.pixel;
      by_distance.emplace_back(static_cast<double>(d.dot(d)), i);
    }
    const std::size_t n = std::min(kSpotNeighbours, by_distance.size());
    std::partial_sort(by_distance.begin(), by_distance.begin() + static_cast<std::ptrdiff_t>(n), by_distance.end());
    cv::Point2f step(0, 0);
    for (std::size_t j = 0; j < n; ++j) step += tracked[by_distance[j].second] - s.pixels[by_distance[j].second];
    cv::Point2f to = spot.pixel;
    if (n > 0) {
      to += step * (1.0f / static_cast<float>(n));
    } else if (R_prev_cur) {
      const Eigen::Vector2d x = camera_.pixel_to_normalized(Eigen::Vector2d(spot.pixel.x, spot.pixel.y));
      const Eigen::Vector3d b = R_prev_cur->transpose() * Eigen::Vector3d(x.x(), x.y(), 1.0);
      if (b.z() <= 0.1) continue;
      const Eigen::Vector2d p = camera_.project(b);
      to = cv::Point2f(static_cast<float>(p.x()), static_cast<float>(p.y()));
    }
    if (!std::isfinite(to.x) || !std::isfinite(to.y)) continue;
    moved.push_back({to, spot.until});
  }
  s.outlier_spots = std::move(moved);
}

const TrackLosses& FeatureTracker::losses() const { return state_->losses; }

double FeatureTracker::lost_per_frame() const {
  return state_->calls == 0 ? 0.0 : static_cast<double>(state_->losses.total()) / static_cast<double>(state_->calls);
}

std::map<std::string, double> FeatureTracker::lost_per_frame_by_check() const {
  const TrackLosses& l = state_->losses;
  const double calls = state_->calls == 0 ? 1.0 : static_cast<double>(state_->calls);
  std::map<std::string, double> per_frame;
  for (const auto& [check, count] :
       {std::pair<const char*, std::size_t>{"out_of_view", l.out_of_view}, {"klt", l.klt}, {"backward_check", l.backward},
        {"border", l.border}, {"static_scene", l.moving}, {"epipolar", l.epipolar}, {"spacing", l.spacing}})
    per_frame[check] = static_cast<double>(count) / calls;
  return per_frame;
}

Eigen::Matrix3d gyro_camera_rotation(const ImuSamples& imu, Nanoseconds t0, Nanoseconds t1, const Eigen::Vector3d& bg,
                                     const Eigen::Matrix3d& R_body_cam) {
  if (imu.empty() || t1 <= t0 || imu.front().t > t0 || imu.back().t < t1) return Eigen::Matrix3d::Identity();
  // The last reading at or before t0, then each reading's rate over its share of [t0, t1].
  auto it = std::upper_bound(imu.begin(), imu.end(), t0, [](Nanoseconds t, const ImuSample& s) { return t < s.t; });
  std::size_t i = static_cast<std::size_t>(std::distance(imu.begin(), it)) - 1;
  Eigen::Matrix3d R_body = Eigen::Matrix3d::Identity();
  Nanoseconds t = t0;
  while (t < t1) {
    const Nanoseconds next = i + 1 < imu.size() ? std::min(imu[i + 1].t, t1) : t1;
    R_body = R_body * so3_exp((imu[i].gyr - bg) * to_seconds(next - t));
    t = next;
    ++i;
  }
  return R_body_cam.transpose() * R_body * R_body_cam;
}

const std::vector<Eigen::Vector2d>& FeatureTracker::last_epipolar_rejects() const { return state_->epipolar_rejects; }
const std::vector<Eigen::Vector2d>& FeatureTracker::last_static_rejects() const { return state_->static_rejects; }
const std::vector<FeatureTracker::StaticCheck>& FeatureTracker::last_static_checks() const {
  return state_->static_checks;
}
const std::vector<FeatureTracker::KltRecord>& FeatureTracker::last_klt_records() const { return state_->klt_records; }
const std::vector<Eigen::Vector2d>& FeatureTracker::last_outlier_mask() const { return state_->closed_spots; }

double FeatureTracker::mean_ms() const {
  return state_->calls == 0 ? 0.0 : state_->total_ms / static_cast<double>(state_->calls);
}

}  // namespace es::vio
