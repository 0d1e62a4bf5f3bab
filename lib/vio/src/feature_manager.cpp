#include "es/vio/feature_manager.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

namespace es::vio {
namespace {

// A bearing turned to z at or below this (about 90 degrees off the optical axis) has no place on
// the normalized plane.
constexpr double kMinTurnedBearingZ = 1e-6;

}  // namespace

void FeatureManager::add_frame(int k, const FeatureFrame& frame) {
  for (const FeatureObservation& f : frame.features) {
    Track& track = tracks_[f.id];
    track.observations.push_back({k, f.point, f.velocity});
    // A corner has no velocity in the frame it was detected in. Its first observation anchors the
    // track's depth and moves with td like every other, so it takes the velocity over its first
    // interval instead of standing still while its neighbours move.
    if (track.observations.size() == 2 && track.observations[0].velocity.isZero())
      track.observations[0].velocity = f.velocity;
  }
  for (auto& [id, track] : tracks_) {
    auto& obs = track.observations;
    for (std::size_t i = 1; i < obs.size(); ++i) {
      if (obs[i].frame != obs[i - 1].frame + 1) {
        obs.erase(obs.begin(), obs.begin() + static_cast<long>(i));
        track.inv_depth = -1;
        break;
      }
    }
  }
}

double FeatureManager::depth_quantile(double q, std::size_t min_tracks) const {
  std::vector<double> depths;
  for (const auto& [id, track] : tracks_)
    if (solvable(track)) depths.push_back(1.0 / track.inv_depth);
  if (depths.empty() || depths.size() < min_tracks) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(depths.size() - 1));
  std::nth_element(depths.begin(), depths.begin() + static_cast<long>(k), depths.end());
  return depths[k];
}

int FeatureManager::continued(const FeatureFrame& frame) const {
  int n = 0;
  for (const FeatureObservation& f : frame.features) n += tracks_.count(f.id) ? 1 : 0;
  return n;
}

double FeatureManager::mean_parallax(int a, int b, int& count, const Eigen::Matrix3d* R_a_b) const {
  double sum = 0;
  count = 0;
  for (const auto& [id, track] : tracks_) {
    const TrackObservation* oa = nullptr;
    const TrackObservation* ob = nullptr;
    for (const TrackObservation& o : track.observations) {
      if (o.frame == a) oa = &o;
      if (o.frame == b) ob = &o;
    }
    if (!oa || !ob) continue;
    if (R_a_b) {
      const Eigen::Vector3d turned = *R_a_b * ob->point;
      if (turned.z() <= kMinTurnedBearingZ) continue;
      sum += (oa->point.head<2>() - turned.head<2>() / turned.z()).norm();
    } else {
      sum += (oa->point.head<2>() - ob->point.head<2>()).norm();
    }
    ++count;
  }
  return count == 0 ? 0.0 : sum / count;
}

int FeatureManager::tracked_in(int k) const {
  int n = 0;
  for (const auto& [id, track] : tracks_) {
    const auto& obs = track.observations;
    if (obs.size() >= 2 && obs.back().frame == k) ++n;
  }
  return n;
}

void FeatureManager::remove_frame(int index, const WindowPoses& poses) {
  if (index == 0) {
    // Tracks anchored on the oldest frame move their depth to the next observation.
    for (auto& [id, track] : tracks_) {
      auto& obs = track.observations;
      if (obs.empty() || obs.front().frame != 0) continue;
      if (obs.size() >= 2 && track.inv_depth > 0) {
        const Eigen::Vector3d world = world_point(track, poses.R[0], poses.P[0]);
        const int f1 = obs[1].frame;
        const Eigen::Vector3d cam1 = in_camera(world, poses.R[f1], poses.P[f1]);
        track.inv_depth = cam1.z() > kMinDepth ? 1.0 / cam1.z() : -1;
      } else {
        track.inv_depth = -1;
      }
      obs.erase(obs.begin());
    }
  } else {
    for (auto& [id, track] : tracks_) {
      auto& obs = track.observations;
      for (std::size_t i = 0; i < obs.size(); ++i) {
        if (obs[i].frame != index) continue;
        if (i == 0) track.inv_depth = -1;  // its anchor leaves; re-triangulate from the rest
        obs.erase(obs.begin() + static_cast<long>(i));
        break;
      }
    }
  }
  for (auto& [id, track] : tracks_)
    for (TrackObservation& o : track.observations)
      if (o.frame > index) --o.frame;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    if (it->second.observations.empty()) {
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
}

void FeatureManager::clear_depths() {
  for (auto& [id, track] : tracks_) track.inv_depth = -1;
}

void FeatureManager::triangulate(const WindowPoses& poses) {
  for (auto& [id, track] : tracks_) {
    if (track.inv_depth > 0 || !admitted(track)) continue;
    Eigen::MatrixXd A(2 * track.observations.size(), 4);
    const int anchor = track.observations.front().frame;
    const Eigen::Matrix3d R_w_c0 = poses.R[anchor] * R_bc_;
    const Eigen::Vector3d p_w_c0 = poses.P[anchor] + poses.R[anchor] * p_bc_;
    for (std::size_t i = 0; i < track.observations.size(); ++i) {
      const TrackObservation& o = track.observations[i];
      const Eigen::Matrix3d R_w_c = poses.R[o.frame] * R_bc_;
      const Eigen::Vector3d p_w_c = poses.P[o.frame] + poses.R[o.frame] * p_bc_;
      // Camera i from anchor camera: x_i = R^T (R0 x0 + p0 - p).
      const Eigen::Matrix3d Rc = R_w_c.transpose() * R_w_c0;
      const Eigen::Vector3d tc = R_w_c.transpose() * (p_w_c0 - p_w_c);
      Eigen::Matrix<double, 3, 4> Pm;
      Pm << Rc, tc;
      const Eigen::Vector2d x = o.point.head<2>() / o.point.z();
      A.row(2 * i) = x.x() * Pm.row(2) - Pm.row(0);
      A.row(2 * i + 1) = x.y() * Pm.row(2) - Pm.row(1);
    }
    const Eigen::Vector4d X = Eigen::JacobiSVD<Eigen::MatrixXd>(A, Eigen::ComputeFullV).matrixV().col(3);
    if (std::abs(X(3)) < 1e-12) continue;
    const double depth = X(2) / X(3);
    track.inv_depth = depth > kMinDepth ? 1.0 / depth : -1;
  }
}

void FeatureManager::discard_implausible_depths() {
  for (auto& [id, track] : tracks_)
    if (track.inv_depth <= 0 || track.inv_depth > 1.0 / kMinDepth) track.inv_depth = -1;
}

double FeatureManager::mean_reprojection_error(const Track& track, const WindowPoses& poses) const {
  const int a = track.observations.front().frame;
  const Eigen::Vector3d world = world_point(track, poses.R[a], poses.P[a]);
  double sum = 0;
  for (std::size_t i = 1; i < track.observations.size(); ++i) {
    const TrackObservation& o = track.observations[i];
    const Eigen::Vector3d cam = in_camera(world, poses.R[o.frame], poses.P[o.frame]);
    sum += (cam.head<2>() / cam.z() - o.point.head<2>() / o.point.z()).norm();
  }
  return sum / static_cast<double>(track.observations.size() - 1);
}

std::vector<int> FeatureManager::remove_outliers(const WindowPoses& poses, double max_error) {
  std::vector<int> removed;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    // Not `>` alone: a point behind a camera gives a finite error, one at its centre a NaN.
    const double error = solvable(it->second) ? mean_reprojection_error(it->second, poses) : 0.0;
    if (error > max_error || std::isnan(error)) {
      removed.push_back(it->first);
      it = tracks_.erase(it);
    } else {
      ++it;
    }
  }
  return removed;
}

std::vector<Track*> FeatureManager::solvable() {
  std::vector<Track*> out;
  for (auto& [id, track] : tracks_)
    if (solvable(track)) out.push_back(&track);
  return out;
}

}  // namespace es::vio
