// es-probe-person: which of the front end's tracks lie on what moves on its own (the person of the
// dynamic twins), measured offline against the twin's truth: es-vio's run on SEQ_DIR, and for each
// frame a ray cast of the twin's scene (--config, the es-sim configuration that rendered SEQ_DIR,
// from its start) at the true camera pose tells which features, and which tracks the epipolar and
// the static-scene checks dropped, lie within 2 px of a moving body. The estimator never sees this truth. Nothing is asserted.
// It also measures the tracks' drift, the front end's yardstick: the 3-D point the ray cast gives at a
// track's first observation (a static surface, away from a depth edge), projected with the true poses
// into its later frames (where it is not occluded), against where the track is; by the frames since
// the first observation, and split along the true image's gradient (across the edge) and along the
// edge. A track "slides" when it is off by more than 1 px, on an edge (structure tensor's eigenvalues
// 10:1 or more), and at least twice as far along the edge as across it.
// The drift's signed step per frame, by time bin, says whether the tracks slip one way (a turn the
// gyroscope does not see); its part along the true flow, whether they fall short of the scene's
// motion (a short flow tells the estimator of a smaller translation), and the gains on the flow's
// translational and rotational parts (flow_gain.hpp; the translation's is what the scale is
// read from); --drift-shift-ms scores against the poses that much later (a timing probe).
//   es-probe-person SEQ_DIR --config configs/sim/dynamic_6dof.yaml [--frames events|images] [--duration S] [--bin S]
//                   [--vio FILE] [--drift-shift-ms MS] [--draw K --draws N] [--estimate OUT.txt] [--drop-on-body]
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>

#include "flow_gain.hpp"
#include "quantile.hpp"
#include "es/core/cli.hpp"
#include "es/core/tool.hpp"
#include "es/io/catalog.hpp"
#include "es/sim/config.hpp"
#include "es/sim/renderer.hpp"
#include "es/sim/simulate.hpp"
#include "es/io/tum.hpp"
#include "es/vio/draws.hpp"
#include "es/vio/estimator.hpp"
#include "es/vio/run.hpp"

namespace {

struct Bin {
  int frames = 0;
  double features = 0, on_body = 0;          // features handed to the estimator
  double tracked = 0, tracked_on_body = 0;   // of them, continued tracks
  double rejected = 0, rejected_on_body = 0;  // dropped by the epipolar check
  double moving = 0, moving_on_body = 0;      // dropped by the static-scene check
  double frames_body_majority = 0;            // frames with more than half their features on a body
  double speed = 0, turn = 0;                 // true camera speed m/s and rate rad/s
};

// Where the ray through the undistorted normalized point `x` (camera frame) first meets one of the
// frame's rectangles: depth (z) of the hit and the rectangle's index; false for the background.
bool ray_cast(const es::sim::Renderer::Frame& frame, const Eigen::Vector2d& x, double& depth, std::uint8_t& surface) {
  const Eigen::Vector3d ray(x.x(), x.y(), 1.0);
  double best = std::numeric_limits<double>::max();
  bool hit = false;
  // From the highest index down, as shade() tries them: of equal hits the lower index wins.
  for (std::size_t k = frame.rects.size(); k-- > 0;) {
    const auto& b = frame.bounds;
    if (!(x.x() >= b.min_x[k] && x.x() <= b.max_x[k] && x.y() >= b.min_y[k] && x.y() <= b.max_y[k])) continue;
    const auto& r = frame.rects[k];
    double t = 0, u = 0, v = 0, denom = 0;
    if (!es::sim::Renderer::hit(r, ray, best, t, u, v, denom)) continue;
    best = t;
    surface = r.id;
    hit = true;
  }
  depth = best;
  return hit;
}

// The track's truth: the world point of its first observation (none if that was on a body, the
// background or a depth edge) and its drift at its newest observation.
struct TrackTruth {
  bool usable = false;
  Eigen::Vector3d X = Eigen::Vector3d::Zero();
  int last_age = 0;
  bool last_scored = false, last_slides = false;
  double last_drift = 0;
  Eigen::Vector2d last_d = Eigen::Vector2d::Zero();  // signed drift at the newest scored observation
  Eigen::Vector2d last_expected = Eigen::Vector2d::Zero();  // where the truth put it then
  int last_scored_age = 0;
};

// The drift figures of one group of observations.
struct DriftBin {
  std::vector<double> drift, across, along;
  int sliding = 0, on_edge = 0, off_1px_on_edge = 0;
};

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-probe-person", [&] {
    CLI::App app{"Counts the tracks on the twin's moving bodies, and those the epipolar check drops"};
    std::string sequence_dir, config_file, vio_file, frames_kind = "events";
    double duration_s = 0, bin_s = 2, shift_ms = 0;
    std::string estimate_file;
    bool drop_on_body = false;
    std::size_t draw = 0, draws = 1;
    app.add_option("SEQ_DIR", sequence_dir, "a twin rendered by es-sim from --config, from its start")->required();
    app.add_option("--config", config_file, "the es-sim configuration of the twin")->required();
    app.add_option("--frames", frames_kind, "events (accumulated) or images")->check(CLI::IsMember({"events", "images"}));
    app.add_option("--vio", vio_file, "YAML with estimator settings (VINS-Mono names)");
    app.add_option("--duration", duration_s, "only the frames of the first S seconds (0: all)")->check(CLI::NonNegativeNumber);
    app.add_option("--bin", bin_s, "seconds per printed row");
    app.add_option("--estimate", estimate_file, "also write the run's camera trajectory (TUM) here");
    app.add_flag("--drop-on-body", drop_on_body,
                 "the oracle: features within 2 px of a moving body never reach the estimator (how much the body costs)");
    app.add_option("--draw", draw, "draw K of --draws, as es-vio's (frame-clock draws, seed 0)");
    app.add_option("--draws", draws, "number of draws that --draw counts in")->check(CLI::PositiveNumber);
    app.add_option("--drift-shift-ms", shift_ms,
                   "score the drift against the true poses this much after each frame's time (a timing probe)");
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    const es::io::Catalog catalog = es::io::Catalog::load_default();
    const es::vio::RunSettings settings =
        es::vio::resolve(catalog, es::vio::sequence_for_directory(catalog, sequence_dir),
                         es::vio::overrides_from_files(es::vio::parse_frame_kind(frames_kind, "--frames"), "", vio_file));

    const es::sim::SimConfig config = es::sim::load_sim_config(config_file);
    const auto built = es::sim::build_scene(config.scene, es::sim::stream_seed(config.seed, 1));
    const es::sim::Motion motion = es::sim::make_motion(config, built);
    const es::sim::Renderer renderer(config.camera, built.scene);
    const int w = config.camera.width, h = config.camera.height;

    std::vector<Bin> bins;
    // The static-scene check's distance from where a static point could be (px), and its excess
    // over the allowance, for tracks on a body and off it.
    std::vector<double> off[2], excess[2];
    std::map<int, TrackTruth> truths;
    const int kAgeBins = 5;
    const int age_edges[kAgeBins] = {1, 2, 4, 8, 16};  // frames since the first observation: 1, 2-3, 4-7, 8-15, 16+
    DriftBin drift_bins[kAgeBins];
    int occluded = 0, unusable_first = 0, usable_first = 0;
    // The drift's signed step from one frame to the next (px, raw x and y), by time bin: a front end
    // whose tracks all slip one way tells the estimator of a turn that is not there.
    std::vector<std::vector<double>> step_x, step_y;
    // Per bin, of steps whose true flow is at least kMinFlowPx: the step's part along the true
    // flow (negative: the track moved less than the scene) and that part over the flow's length.
    constexpr double kMinFlowPx = 1.0;
    std::vector<std::vector<double>> step_along_flow, step_flow_fraction, true_flow;
    // Per bin, the tracks' gains on the translational and the rotational part of the true flow
    // (flow_gain.hpp), of steps with at least kMinTranslationFlowPx of translational flow;
    // steps whose error exceeds kTranslationOutlierPx (hot pixels, a jump to another corner) are
    // counted apart. The previous frame's true pose splits each step's flow.
    constexpr double kMinTranslationFlowPx = 0.2, kTranslationOutlierPx = 3.0;
    struct TranslationBin {
      es::probe::FlowGainSums sums;
      int outliers = 0;
      std::vector<double> tf;
    };
    std::vector<TranslationBin> translation_bins;
    Eigen::Matrix3d prev_R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d prev_p = Eigen::Vector3d::Zero();
    // Whether a pixel lies within 2 px of a moving body in the frame's ray cast.
    auto near_body = [&](const es::sim::Renderer::Frame& frame, const Eigen::Vector2d& pixel) {
      const int cx = static_cast<int>(std::lround(pixel.x())), cy = static_cast<int>(std::lround(pixel.y()));
      for (int y = cy - 2; y <= cy + 2; ++y)
        for (int x = cx - 2; x <= cx + 2; ++x) {
          if (x < 0 || y < 0 || x >= w || y >= h) continue;
          std::uint8_t surface = es::sim::Renderer::kNoSurface;
          renderer.shade(frame, renderer.tile_mask(frame, renderer.tile_of(x, y)), x, y, surface);
          if (surface != es::sim::Renderer::kNoSurface && built.scene.rects[surface].body >= 0) return true;
        }
      return false;
    };
    es::vio::RunOptions options;
    options.max_seconds = duration_s;
    if (draw >= draws)
      throw es::InputError("--draw", "expected a draw below --draws (" + std::to_string(draws) + "), got " + std::to_string(draw));
    es::vio::set_draw(options, draw, draws, 0, settings.accumulator.frame_rate_hz);
    // The track observer's ray cast: the ids of this frame's features on a body (in id order, as
    // the features come), and every id ever seen on one.
    std::vector<int> on_body_now;
    std::set<int> ever_on_body;
    std::size_t dropped_on_body = 0;
    if (drop_on_body)
      options.feature_filter = [&](es::vio::FeatureFrame& features) {
        auto& f = features.features;
        const std::size_t before = f.size();
        f.erase(std::remove_if(f.begin(), f.end(),
                               [&](const auto& o) {
                                 return std::binary_search(on_body_now.begin(), on_body_now.end(), o.id);
                               }),
                f.end());
        dropped_on_body += before - f.size();
      };
    options.track_observer = [&](const es::vio::FeatureFrame& features, const es::vio::FeatureTracker& tracker) {
      const double t = es::to_seconds(features.t);
      const auto state = motion.state(t);
      es::sim::Renderer::Frame frame;
      renderer.prepare(state.R, state.p, frame, t + config.start_s);
      auto on_body = [&](const Eigen::Vector2d& pixel) { return near_body(frame, pixel); };
      const auto k = static_cast<std::size_t>(t / bin_s);
      if (bins.size() <= k) bins.resize(k + 1);
      Bin& b = bins[k];
      ++b.frames;
      int body = 0;
      on_body_now.clear();
      for (const auto& f : features.features) {
        const bool moving = on_body(f.pixel);
        if (moving) {
          on_body_now.push_back(f.id);
          ever_on_body.insert(f.id);
        }
        body += moving;
        b.features += 1;
        b.on_body += moving;
        if (f.track_length > 1) {
          b.tracked += 1;
          b.tracked_on_body += moving;
        }
      }
      if (2 * body > static_cast<int>(features.features.size())) b.frames_body_majority += 1;
      for (const Eigen::Vector2d& p : tracker.last_epipolar_rejects()) {
        b.rejected += 1;
        b.rejected_on_body += on_body(p);
      }
      for (const Eigen::Vector2d& p : tracker.last_static_rejects()) {
        b.moving += 1;
        b.moving_on_body += on_body(p);
      }
      for (const auto& check : tracker.last_static_checks()) {
        const int k_body = on_body(check.pixel) ? 1 : 0;
        off[k_body].push_back(check.off_px);
        excess[k_body].push_back(check.off_px - check.allowed_px);
      }
      // Drift against the truth.
      const es::PinholeRadtan& cam = config.camera;
      const double t_drift = t + 1e-3 * shift_ms;
      const std::size_t k_bin = k;
      const auto drift_state = shift_ms == 0 ? state : motion.state(t_drift);
      es::sim::Renderer::Frame drift_frame_storage;
      if (shift_ms != 0) renderer.prepare(drift_state.R, drift_state.p, drift_frame_storage, t_drift + config.start_s);
      const es::sim::Renderer::Frame& drift_frame = shift_ms == 0 ? frame : drift_frame_storage;
      for (const auto& f : features.features) {
        if (f.track_length == 1) {
          TrackTruth truth;
          const Eigen::Vector2d x = cam.pixel_to_normalized(f.pixel);
          double depth = 0;
          std::uint8_t surface = es::sim::Renderer::kNoSurface;
          bool ok = ray_cast(drift_frame, x, depth, surface) && built.scene.rects[surface].body < 0;
          // Away from a depth edge: the ray casts 1.5 px either side agree within 5 %.
          for (const Eigen::Vector2d& o : {Eigen::Vector2d(1.5, 0), Eigen::Vector2d(-1.5, 0), Eigen::Vector2d(0, 1.5),
                                           Eigen::Vector2d(0, -1.5)}) {
            double d2 = 0;
            std::uint8_t s2 = 0;
            if (!ok) break;
            ok = ray_cast(drift_frame, cam.pixel_to_normalized(f.pixel + o), d2, s2) && std::abs(d2 - depth) < 0.05 * depth;
          }
          if (ok) {
            truth.usable = true;
            truth.X = drift_state.R * (depth * Eigen::Vector3d(x.x(), x.y(), 1.0)) + drift_state.p;
            ++usable_first;
          } else {
            ++unusable_first;
          }
          truths[f.id] = truth;
          continue;
        }
        auto it = truths.find(f.id);
        if (it == truths.end() || !it->second.usable) continue;
        TrackTruth& truth = it->second;
        const int age = f.track_length - 1;
        truth.last_age = age;
        truth.last_scored = false;
        const Eigen::Vector3d Xc = drift_state.R.transpose() * (truth.X - drift_state.p);
        if (Xc.z() < 0.05) continue;
        const Eigen::Vector2d expected = cam.project(Xc);
        double depth = 0;
        std::uint8_t surface = 0;
        if (!ray_cast(drift_frame, Xc.head<2>() / Xc.z(), depth, surface) || std::abs(depth - Xc.z()) > 0.02 * Xc.z()) {
          ++occluded;
          continue;
        }
        const Eigen::Vector2d d = f.pixel - expected;
        // The true image's structure tensor over 5x5 pixels around the expected place (central
        // differences of the rendered log intensity).
        const int cx = static_cast<int>(std::lround(expected.x())), cy = static_cast<int>(std::lround(expected.y()));
        if (cx < 3 || cy < 3 || cx >= w - 3 || cy >= h - 3) continue;
        float L[7][7];
        for (int y = 0; y < 7; ++y)
          for (int x = 0; x < 7; ++x) {
            std::uint8_t s2 = 0;
            const int px = cx - 3 + x, py = cy - 3 + y;
            L[y][x] = renderer.shade(drift_frame, renderer.tile_mask(drift_frame, renderer.tile_of(px, py)), px, py, s2);
          }
        Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
        for (int y = 1; y < 6; ++y)
          for (int x = 1; x < 6; ++x) {
            const Eigen::Vector2d g(0.5 * (L[y][x + 1] - L[y][x - 1]), 0.5 * (L[y + 1][x] - L[y - 1][x]));
            J += g * g.transpose();
          }
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(J);
        const Eigen::Vector2d normal = eig.eigenvectors().col(1), tangent = eig.eigenvectors().col(0);
        const bool edge = eig.eigenvalues()(1) > 10.0 * std::max(eig.eigenvalues()(0), 0.0) && eig.eigenvalues()(1) > 0;
        int age_bin = kAgeBins - 1;
        while (age_bin > 0 && age < age_edges[age_bin]) --age_bin;
        DriftBin& db = drift_bins[age_bin];
        const double across = std::abs(d.dot(normal)), along = std::abs(d.dot(tangent));
        db.drift.push_back(d.norm());
        db.across.push_back(across);
        db.along.push_back(along);
        const bool slides = edge && d.norm() > 1.0 && along > 2.0 * across;
        db.on_edge += edge;
        db.off_1px_on_edge += edge && d.norm() > 1.0;
        db.sliding += slides;
        if (truth.last_scored_age == age - 1) {
          if (step_x.size() <= k_bin) step_x.resize(k_bin + 1), step_y.resize(k_bin + 1);
          step_x[k_bin].push_back(d.x() - truth.last_d.x());
          step_y[k_bin].push_back(d.y() - truth.last_d.y());
          const Eigen::Vector2d flow = expected - truth.last_expected;
          if (flow.norm() >= kMinFlowPx) {
            if (true_flow.size() <= k_bin)
              true_flow.resize(k_bin + 1), step_along_flow.resize(k_bin + 1), step_flow_fraction.resize(k_bin + 1);
            const double along_flow = (d - truth.last_d).dot(flow.normalized());
            true_flow[k_bin].push_back(flow.norm());
            step_along_flow[k_bin].push_back(along_flow);
            step_flow_fraction[k_bin].push_back(along_flow / flow.norm());
          }
          const Eigen::Vector3d Xc_prev = prev_R.transpose() * (truth.X - prev_p);
          const Eigen::Vector3d turned = drift_state.R.transpose() * prev_R * Xc_prev;
          if (turned.z() > 0.05) {
            const Eigen::Vector2d turned_px = cam.project(turned);  // where the turn alone puts it
            const Eigen::Vector2d tf = expected - turned_px;
            if (tf.norm() >= kMinTranslationFlowPx) {
              if (translation_bins.size() <= k_bin) translation_bins.resize(k_bin + 1);
              TranslationBin& tb = translation_bins[k_bin];
              const Eigen::Vector2d err = d - truth.last_d;
              if (err.norm() > kTranslationOutlierPx) {
                ++tb.outliers;
              } else {
                tb.sums.add(err, tf, turned_px - truth.last_expected);
                tb.tf.push_back(tf.norm());
              }
            }
          }
        }
        truth.last_scored = true;
        truth.last_slides = slides;
        truth.last_drift = d.norm();
        truth.last_d = d;
        truth.last_expected = expected;
        truth.last_scored_age = age;
      }
      b.speed += state.v.norm();
      b.turn += state.omega_cam().norm();
      prev_R = drift_state.R;
      prev_p = drift_state.p;
    };
    // After each solve: every solvable track's mean reprojection error (px at the virtual focal
    // length, as outlier_reprojection_px), for tracks ever seen on a body and the others.
    std::vector<double> solved_error[2], region_error[2], region_count[2];
    const double region_px = 70;
    options.observer = [&](const es::vio::Estimator& estimator) {
      if (!estimator.initialized()) return true;
      const es::vio::FeatureManager& manager = estimator.feature_manager();
      const es::vio::WindowPoses poses = estimator.window_poses();
      struct Solved { Eigen::Vector2d x; double error; int body; };
      std::vector<Solved> newest;
      const int last = static_cast<int>(poses.R.size()) - 1;
      for (const auto& [id, track] : manager.tracks())
        if (manager.solvable(track) && track.observations.size() >= 2) {
          const double e = es::vio::kVirtualFocalPx * manager.mean_reprojection_error(track, poses);
          const int body = ever_on_body.count(id) ? 1 : 0;
          solved_error[body].push_back(e);
          if (track.observations.back().frame == last)
            newest.push_back({es::vio::kVirtualFocalPx * track.observations.back().point.head<2>(), e, body});
        }
      // The median error of the tracks within region_px (virtual px) in the newest frame.
      for (const Solved& a : newest) {
        std::vector<double> near;
        for (const Solved& b : newest)
          if ((a.x - b.x).norm() <= region_px) near.push_back(b.error);
        std::nth_element(near.begin(), near.begin() + near.size() / 2, near.end());
        region_error[a.body].push_back(near[near.size() / 2]);
        region_count[a.body].push_back(static_cast<double>(near.size()));
      }
      return true;
    };
    const es::vio::VioRunResult result = es::vio::run(es::vio::load_run(settings, sequence_dir), options);
    if (!estimate_file.empty()) es::io::write_tum(estimate_file, result.camera_trajectory);
    using es::probe::quantile;
    for (int k = 0; k < 2; ++k) {
      for (const auto* v : {&region_error[k], &region_count[k]}) {
        if (v->empty()) continue;
        std::cout << (v == &region_error[k] ? "region median error" : "region count") << (k ? " body" : " static")
                  << ": 10 % " << quantile(*v, 0.1) << ", 25 % " << quantile(*v, 0.25) << ", median "
                  << quantile(*v, 0.5) << ", 75 % " << quantile(*v, 0.75) << ", 90 % " << quantile(*v, 0.9)
                  << ", 99 % " << quantile(*v, 0.99) << "\n";
      }
    }
    for (int k = 0; k < 2; ++k) {
      const auto& e = solved_error[k];
      if (e.empty()) continue;
      std::cout << "after each solve, tracks " << (k ? "ever on a body" : "never on a body") << ": " << e.size()
                << " track-solves, mean reprojection error px (virtual focal) median " << quantile(e, 0.5) << ", 75 % "
                << quantile(e, 0.75) << ", 90 % " << quantile(e, 0.9) << ", 99 % " << quantile(e, 0.99) << "\n";
    }
    if (drop_on_body) std::cout << "features dropped on a body (the oracle): " << dropped_on_body << "\n";

    std::cout << sequence_dir << " (" << frames_kind << "), per frame; 'body' = within 2 px of a moving body\n";
    std::cout << "   t (s)  features  body %  tracked  body %  epipolar  body %    static  body %  keep-body %  keep-static %  body-majority frames  speed m/s  turn rad/s\n";
    Bin all;
    auto row = [](const std::string& label, const Bin& b) {
      const double n = b.frames > 0 ? b.frames : 1;
      auto pct = [](double a, double c) { return c > 0 ? 100.0 * a / c : 0.0; };
      // Of the tracks the two checks saw (kept + dropped), the share kept, on a body and off it.
      const double body_in = b.tracked_on_body + b.rejected_on_body + b.moving_on_body;
      const double static_in = (b.tracked - b.tracked_on_body) + (b.rejected - b.rejected_on_body) +
                               (b.moving - b.moving_on_body);
      std::cout << std::fixed << std::setprecision(1) << std::setw(8) << label << std::setw(10) << b.features / n
                << std::setw(8) << pct(b.on_body, b.features) << std::setw(9) << b.tracked / n << std::setw(8)
                << pct(b.tracked_on_body, b.tracked) << std::setw(10) << std::setprecision(2) << b.rejected / n
                << std::setprecision(1) << std::setw(8) << pct(b.rejected_on_body, b.rejected) << std::setprecision(2)
                << std::setw(10) << b.moving / n << std::setprecision(1) << std::setw(8) << pct(b.moving_on_body, b.moving)
                << std::setw(13)
                << pct(b.tracked_on_body, body_in) << std::setw(15) << pct(b.tracked - b.tracked_on_body, static_in)
                << std::setw(22) << b.frames_body_majority << std::setprecision(3) << std::setw(11) << b.speed / n
                << std::setw(12) << b.turn / n << "\n";
    };
    for (std::size_t k = 0; k < bins.size(); ++k) {
      row(std::to_string(static_cast<int>(k * bin_s)), bins[k]);
      const Bin& b = bins[k];
      all.frames += b.frames;
      all.features += b.features, all.on_body += b.on_body, all.tracked += b.tracked;
      all.tracked_on_body += b.tracked_on_body, all.rejected += b.rejected, all.rejected_on_body += b.rejected_on_body;
      all.moving += b.moving, all.moving_on_body += b.moving_on_body;
      all.frames_body_majority += b.frames_body_majority, all.speed += b.speed, all.turn += b.turn;
    }
    row("all", all);
    for (int k_body = 0; k_body < 2; ++k_body) {
      std::cout << std::setprecision(2) << (k_body ? "static-scene check, on a body: " : "static-scene check, static:    ")
                << off[k_body].size() << " checks, off px median " << quantile(off[k_body], 0.5) << ", 90 % "
                << quantile(off[k_body], 0.9) << ", 99 % " << quantile(off[k_body], 0.99) << "; excess over allowance median "
                << quantile(excess[k_body], 0.5) << ", 90 % " << quantile(excess[k_body], 0.9) << "\n";
    }
    std::cout << "drift against the truth (px; tracks whose first observation lies on a static surface away from a depth edge: "
              << usable_first << " of " << usable_first + unusable_first << "; " << occluded
              << " observations occluded, not scored)\n";
    std::cout << "  frames since first   observations  median    90 %  across median  along median  on edge %  slides % (of those > 1 px on an edge)\n";
    const char* age_labels[kAgeBins] = {"1", "2-3", "4-7", "8-15", "16+"};
    DriftBin total;
    for (int k = 0; k < kAgeBins; ++k) {
      const DriftBin& db = drift_bins[k];
      total.drift.insert(total.drift.end(), db.drift.begin(), db.drift.end());
      total.across.insert(total.across.end(), db.across.begin(), db.across.end());
      total.along.insert(total.along.end(), db.along.begin(), db.along.end());
      total.on_edge += db.on_edge, total.off_1px_on_edge += db.off_1px_on_edge, total.sliding += db.sliding;
    }
    auto drift_row = [&](const std::string& label, const DriftBin& db) {
      const double n = std::max<double>(1, static_cast<double>(db.drift.size()));
      std::cout << std::setw(20) << label << std::setw(15) << db.drift.size() << std::setprecision(2) << std::setw(8)
                << quantile(db.drift, 0.5) << std::setw(8) << quantile(db.drift, 0.9) << std::setw(15)
                << quantile(db.across, 0.5) << std::setw(14) << quantile(db.along, 0.5) << std::setprecision(1)
                << std::setw(11) << 100.0 * db.on_edge / n << std::setw(10)
                << (db.off_1px_on_edge > 0 ? 100.0 * db.sliding / db.off_1px_on_edge : 0.0) << "\n";
    };
    for (int k = 0; k < kAgeBins; ++k) drift_row(age_labels[k], drift_bins[k]);
    drift_row("all", total);
    // Per track, at its newest scored observation.
    std::vector<double> final_drift;
    int tracks_sliding = 0;
    double length_sum = 0;
    for (const auto& [id, truth] : truths) {
      if (!truth.usable || !truth.last_scored) continue;
      final_drift.push_back(truth.last_drift);
      tracks_sliding += truth.last_slides;
      length_sum += truth.last_age + 1;
    }
    const double tracks = std::max<double>(1, static_cast<double>(final_drift.size()));
    std::cout << "  per track at its last observation: " << final_drift.size() << " tracks, mean length "
              << std::setprecision(2) << length_sum / tracks << ", drift median " << quantile(final_drift, 0.5)
              << ", 90 % " << quantile(final_drift, 0.9) << ", sliding along an edge " << std::setprecision(1)
              << 100.0 * tracks_sliding / tracks << " %\n";
    std::cout << "  the drift's step per frame (px, signed, tracks scored in consecutive frames), by bin: median x, y; mean x, y\n";
    for (std::size_t k = 0; k < step_x.size(); ++k) {
      const double n = std::max<double>(1, static_cast<double>(step_x[k].size()));
      double mx = 0, my = 0;
      for (std::size_t i = 0; i < step_x[k].size(); ++i) mx += step_x[k][i], my += step_y[k][i];
      std::cout << std::setprecision(3) << std::setw(8) << k * bin_s << std::setw(10) << quantile(step_x[k], 0.5)
                << std::setw(10) << quantile(step_y[k], 0.5) << std::setw(10) << mx / n << std::setw(10) << my / n << "\n";
    }
    std::cout << "  the step along the true flow (steps whose true flow is >= " << kMinFlowPx
              << " px), by bin: steps, true flow median px, along-flow step median and mean px, as a fraction of the flow:"
                 " median, mean, share below -0.5\n";
    for (std::size_t k = 0; k < true_flow.size(); ++k) {
      const double n = std::max<double>(1, static_cast<double>(true_flow[k].size()));
      double mean_along = 0, mean_fraction = 0, lagging = 0;
      for (std::size_t i = 0; i < true_flow[k].size(); ++i) {
        mean_along += step_along_flow[k][i] / n, mean_fraction += step_flow_fraction[k][i] / n;
        lagging += step_flow_fraction[k][i] < -0.5;
      }
      std::cout << std::setprecision(3) << std::setw(8) << k * bin_s << std::setw(8) << true_flow[k].size()
                << std::setw(10) << quantile(true_flow[k], 0.5) << std::setw(10) << quantile(step_along_flow[k], 0.5)
                << std::setw(10) << mean_along << std::setw(10) << quantile(step_flow_fraction[k], 0.5) << std::setw(10)
                << mean_fraction << std::setw(9) << std::setprecision(2) << 100.0 * lagging / n << " %\n";
    }
    std::cout << "  the tracks' gains on the true flow's translational part (the flow less the turn's) and"
                 " rotational part, fitted together (steps with >= "
              << kMinTranslationFlowPx << " px of translational flow, errors over " << kTranslationOutlierPx
              << " px apart), by bin: steps, translational flow median px, translational gain, rotational gain,"
                 " outliers %\n";
    for (std::size_t k = 0; k < translation_bins.size(); ++k) {
      const TranslationBin& tb = translation_bins[k];
      const Eigen::Vector2d gains = tb.sums.gains();
      std::cout << std::setprecision(3) << std::setw(8) << k * bin_s << std::setw(8) << tb.sums.steps() << std::setw(10)
                << quantile(tb.tf, 0.5) << std::setw(10) << gains(0) << std::setw(10) << gains(1) << std::setw(9)
                << std::setprecision(2) << 100.0 * tb.outliers / std::max(1, tb.sums.steps() + tb.outliers) << " %\n";
    }
    std::cout << "reinitializations " << result.stats.reinitializations << ", initialized at "
              << result.stats.initialized_at_s << " s\n";
    return 0;
  });
}
