// es-probe-vio-init: the estimator's initialization by itself. Runs the tracker and the estimator
// on a sequence until initialize() succeeds and prints the window it produced against the ground
// truth, before any back-end solve: scale, gravity direction, rotation, gyroscope bias and
// velocity errors, plus when it succeeded and what the attempts cost. Nothing is asserted.
//   es-probe-vio-init SEQ_DIR [--frames events|images] [--vio V.yaml]
// The sequence needs groundtruth.txt (camera poses); sim.json's truth.gyr_bias_start, when
// present, gives the true gyroscope bias. It also aligns the true poses of the same frames with
// the sequence's IMU (the alignment the initialization runs, given perfect vision): the floor that
// the IMU's bias and noise put under the window's scale.
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <Eigen/SVD>
#include <nlohmann/json.hpp>

#include "es/core/cli.hpp"
#include "es/core/so3.hpp"
#include "es/core/tool.hpp"
#include "es/vio/estimator.hpp"
#include "es/vio/imu_preintegration.hpp"
#include "es/vio/initial_alignment.hpp"
#include "es/vio/run.hpp"

namespace {

constexpr double kDeg = 180.0 / M_PI;

/// The ground-truth body pose at t, linear in position and slerp in rotation between the
/// neighbouring camera poses (body = camera * inverse(body_T_cam)).
struct BodyTruth {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
};

BodyTruth body_truth_at(const es::Trajectory& groundtruth, es::Nanoseconds t, const Eigen::Matrix4d& body_T_cam) {
  std::size_t i = 1;
  while (i + 1 < groundtruth.size() && groundtruth[i].t < t) ++i;
  const es::StampedPose& a = groundtruth[i - 1];
  const es::StampedPose& b = groundtruth[i];
  const double s = std::clamp(static_cast<double>(t - a.t) / static_cast<double>(b.t - a.t), 0.0, 1.0);
  const Eigen::Matrix3d R_w_c = a.q.slerp(s, b.q).toRotationMatrix();
  const Eigen::Vector3d p_w_c = a.p + s * (b.p - a.p);
  const Eigen::Matrix3d R_b_c = body_T_cam.topLeftCorner<3, 3>();
  const Eigen::Vector3d p_b_c = body_T_cam.topRightCorner<3, 1>();
  BodyTruth truth;
  truth.R = R_w_c * R_b_c.transpose();
  truth.p = p_w_c - truth.R * p_b_c;
  return truth;
}

/// sim.json's truth.<key> (a bias at the sequence's start), when present.
Eigen::Vector3d true_bias(const std::filesystem::path& dir, const std::string& key, bool& known) {
  known = false;
  std::ifstream in(dir / "sim.json");
  if (!in) return Eigen::Vector3d::Zero();
  const nlohmann::json j = nlohmann::json::parse(in);
  if (!j.contains("truth") || !j["truth"].contains(key)) return Eigen::Vector3d::Zero();
  const auto& b = j["truth"][key];
  known = true;
  return {b[0].get<double>(), b[1].get<double>(), b[2].get<double>()};
}

/// The rotation taking estimated world vectors into the ground-truth world: the chordal mean of
/// R_gt_k R_est_k^T over the window (yaw is unobservable, so the two worlds differ by it).
Eigen::Matrix3d world_alignment(const std::vector<es::vio::InitialFrameState>& window,
                                const std::vector<BodyTruth>& truth) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < window.size(); ++k) sum += truth[k].R * window[k].R_world_body.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

void report(const std::vector<es::vio::InitialFrameState>& window, const es::Trajectory& groundtruth,
            const Eigen::Matrix4d& body_T_cam, const Eigen::Vector3d& bg_true, bool bg_known,
            double unrefined_scale_ratio) {
  std::vector<BodyTruth> truth;
  for (const auto& f : window) truth.push_back(body_truth_at(groundtruth, f.t, body_T_cam));
  const Eigen::Matrix3d A = world_alignment(window, truth);

  // Scale: least squares of the true displacements from the first frame onto the estimated ones.
  double num = 0, den = 0, path = 0;
  for (std::size_t k = 1; k < window.size(); ++k) {
    const Eigen::Vector3d est = A * (window[k].p_world_body - window[0].p_world_body);
    num += est.dot(truth[k].p - truth[0].p);
    den += est.squaredNorm();
    path += (truth[k].p - truth[k - 1].p).norm();
  }
  const double true_per_estimated = den > 0 ? num / den : 0;
  // What the best scale leaves: the error of the window's shape (the SfM's), not of its scale.
  double shape_sq = 0;
  for (std::size_t k = 1; k < window.size(); ++k) {
    const Eigen::Vector3d est = A * (window[k].p_world_body - window[0].p_world_body);
    shape_sq += (true_per_estimated * est - (truth[k].p - truth[0].p)).squaredNorm();
  }

  double gravity_deg = 0, rotation_deg = 0, velocity_sq = 0, speed_sq = 0;
  const es::Nanoseconds h = 5'000'000;  // central difference over +-5 ms of the 200 Hz truth
  for (std::size_t k = 0; k < window.size(); ++k) {
    const Eigen::Vector3d up_est = window[k].R_world_body.transpose() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d up_true = truth[k].R.transpose() * Eigen::Vector3d::UnitZ();
    gravity_deg += std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0)) * kDeg;
    rotation_deg += es::rotation_angle(truth[k].R.transpose() * A * window[k].R_world_body) * kDeg;
    const Eigen::Vector3d v_true = (body_truth_at(groundtruth, window[k].t + h, body_T_cam).p -
                                    body_truth_at(groundtruth, window[k].t - h, body_T_cam).p) /
                                   es::to_seconds(2 * h);
    velocity_sq += (A * window[k].v_world_body - v_true).squaredNorm();
    speed_sq += v_true.squaredNorm();
  }
  const double n = static_cast<double>(window.size());
  std::cout << "window: " << window.size() << " frames over " << es::to_seconds(window.back().t - window.front().t)
            << " s, true path " << path << " m\n";
  std::cout << "scale error: " << (true_per_estimated > 0 ? 100.0 * (1.0 / true_per_estimated - 1.0) : 0)
            << " % (estimated / true - 1; the unconstrained solve's: "
            << (true_per_estimated > 0 ? 100.0 * (unrefined_scale_ratio / true_per_estimated - 1.0) : 0) << " %)\n";
  std::cout << "shape error at the best scale: " << std::sqrt(shape_sq / (n - 1)) * 1000 << " mm RMS\n";
  std::cout << "gravity direction error: " << gravity_deg / n << " deg (mean over the window)\n";
  std::cout << "rotation error after yaw alignment: " << rotation_deg / n << " deg (mean)\n";
  if (bg_known) {
    std::cout << "gyroscope bias error: " << (window.back().gyr_bias - bg_true).norm() << " rad/s (estimate "
              << window.back().gyr_bias.transpose() << ", truth " << bg_true.transpose() << ")\n";
  }
  std::cout << "velocity error: " << std::sqrt(velocity_sq / n) << " m/s RMS (true speed " << std::sqrt(speed_sq / n)
            << " m/s RMS)\n";
}

/// The visual-inertial alignment of the window's frames at their true poses, with pre-integrations
/// of the sequence's readings between them (at the true gyroscope bias, a zero accelerometer bias,
/// as the initialization takes it): the scale it finds, which perfect vision would give.
void report_oracle(const std::vector<es::vio::InitialFrameState>& window, const es::vio::VioInput& input,
                   const Eigen::Vector3d& bg_true, const Eigen::Vector3d& ba, const std::string& label) {
  const es::vio::VioConfig& vio = input.settings.vio;
  const Eigen::Matrix3d R_b_c = vio.body_T_cam.topLeftCorner<3, 3>();
  const Eigen::Vector3d p_b_c = vio.body_T_cam.topRightCorner<3, 1>();
  const es::vio::ImuNoiseParams& noise = vio.imu.noise;
  std::vector<std::unique_ptr<es::vio::ImuPreintegration>> intervals;
  std::vector<es::vio::AlignmentFrame> frames(window.size());
  for (std::size_t k = 0; k < window.size(); ++k) {
    // window[k].t is the frame's time in the IMU's clock; the ground truth is in the camera's.
    const es::Nanoseconds t_camera = window[k].t - es::from_seconds(vio.td);
    const BodyTruth truth = body_truth_at(input.sequence.groundtruth, t_camera, vio.body_T_cam);
    frames[k].t = window[k].t;
    frames[k].R_c0_body = truth.R;
    frames[k].p_c0_cam = truth.p + truth.R * p_b_c;
    if (k == 0) continue;
    intervals.push_back(std::make_unique<es::vio::ImuPreintegration>(
        es::vio::preintegrate_between(input.sequence.imu, window[k - 1].t, window[k].t, ba, bg_true, noise)));
    frames[k].preintegration = intervals.back().get();
  }
  const es::vio::AlignmentResult oracle = es::vio::align_visual_inertial(frames, p_b_c, R_b_c, vio.imu.g_norm);
  if (!oracle.success) {
    std::cout << "alignment of the true poses with this IMU (" << label << "): " << oracle.failure << "\n";
    return;
  }
  std::cout << "alignment of the true poses with this IMU (" << label << "): scale error " << 100.0 * (oracle.scale - 1.0)
            << " % (unconstrained solve: " << 100.0 * (oracle.unrefined_scale - 1.0) << " %), scale relative std "
            << oracle.scale_relative_std << ", unconstrained |g| " << oracle.unrefined_gravity_norm << " m/s^2\n";
}

}  // namespace

int main(int argc, char** argv) {
  return es::run_tool("es-probe-vio-init", [&] {
    CLI::App app{"Measures the estimator's initialization against the ground truth"};
    std::string sequence_dir, vio_file, frames_kind = "events";
    app.add_option("SEQ_DIR", sequence_dir, "ECD-layout sequence with groundtruth.txt and imu.txt")->required();
    app.add_option("--frames", frames_kind, "events (accumulated, catalog settings) or images")
        ->check(CLI::IsMember({"events", "images"}));
    app.add_option("--vio", vio_file, "YAML with estimator settings (VINS-Mono names)");
    if (const auto code = es::parse_flags(app, argc, argv)) return *code;
    const es::io::Catalog catalog = es::io::Catalog::load_default();
    const std::filesystem::path dir(sequence_dir);
    const es::vio::RunSettings settings =
        es::vio::resolve(catalog, es::vio::sequence_for_directory(catalog, dir),
                         es::vio::overrides_from_files(es::vio::parse_frame_kind(frames_kind, "--frames"), "", vio_file));
    const es::vio::VioInput input = es::vio::load_run(settings, dir, true);

    // The run stops at the frame whose initialize() succeeded; until then every failed attempt is
    // counted by its reason's text up to its first digit, so that attempts failing alike count together.
    std::map<std::string, int> failures;
    int last_attempts = 0;
    bool initialized = false;
    std::string init_failure;
    es::vio::EstimatorTiming timing;
    es::vio::InitialWindow initial;
    es::vio::RunOptions options;
    options.observer = [&](const es::vio::Estimator& estimator) {
      initialized = estimator.initialized();
      init_failure = estimator.init_failure();
      timing = estimator.timing();
      if (timing.initialization_attempts > last_attempts && !initialized)
        ++failures[init_failure.substr(0, init_failure.find_first_of("0123456789"))];
      last_attempts = timing.initialization_attempts;
      if (initialized) initial = estimator.initial_window();
      return !initialized;
    };
    const es::vio::VioRunResult result = es::vio::run(input, options);
    std::cout << "attempts: " << timing.initialization_attempts << ", " << timing.initialization_ms << " ms in total\n";
    for (const auto& [why, count] : failures) std::cout << "  failed " << count << "x: " << why << "...\n";
    if (!initialized) {
      std::cout << "not initialized (" << init_failure << ")\n";
      return 1;
    }
    std::cout << "initialized at " << result.stats.initialized_at_s << " s\n";
    bool bg_known = false;
    const Eigen::Vector3d bg_true = true_bias(dir, "gyr_bias_start", bg_known);
    std::cout << "alignment: scale relative std " << initial.scale_relative_std << ", unconstrained |g| "
              << initial.unrefined_gravity_norm << " m/s^2\n";
    report(initial.frames, input.sequence.groundtruth, input.settings.vio.body_T_cam, bg_true, bg_known,
           initial.unrefined_scale_ratio);
    report_oracle(initial.frames, input, bg_true, Eigen::Vector3d::Zero(), "zero accelerometer bias");
    bool ba_known = false;
    const Eigen::Vector3d ba_true = true_bias(dir, "acc_bias_start", ba_known);
    if (ba_known) report_oracle(initial.frames, input, bg_true, ba_true, "the true accelerometer bias at the start");
    return 0;
  });
}
