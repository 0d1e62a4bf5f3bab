#include "es/eval/association.hpp"

#include <algorithm>
#include <tuple>

namespace es::eval {

std::vector<MatchedPair> associate(const Trajectory& groundtruth, const Trajectory& estimate, Nanoseconds max_dt) {
  struct Candidate {
    Nanoseconds dt;
    std::size_t estimate_index;
    std::size_t groundtruth_index;
  };
  std::vector<Candidate> candidates;
  const auto by_time = [](const StampedPose& pose, Nanoseconds t) { return pose.t < t; };
  for (std::size_t e = 0; e < estimate.size(); ++e) {
    const Nanoseconds t = estimate[e].t;
    // First ground-truth pose with t_gt > t - max_dt, then all up to t_gt < t + max_dt.
    auto it = std::lower_bound(groundtruth.begin(), groundtruth.end(), t - max_dt + 1, by_time);
    for (; it != groundtruth.end() && it->t < t + max_dt; ++it) {
      const Nanoseconds dt = it->t > t ? it->t - t : t - it->t;
      candidates.push_back({dt, e, static_cast<std::size_t>(it - groundtruth.begin())});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.dt, a.estimate_index, a.groundtruth_index) <
           std::tie(b.dt, b.estimate_index, b.groundtruth_index);
  });

  std::vector<bool> estimate_used(estimate.size(), false), groundtruth_used(groundtruth.size(), false);
  std::vector<MatchedPair> pairs;
  for (const Candidate& c : candidates) {
    if (estimate_used[c.estimate_index] || groundtruth_used[c.groundtruth_index]) continue;
    estimate_used[c.estimate_index] = true;
    groundtruth_used[c.groundtruth_index] = true;
    pairs.push_back({c.groundtruth_index, c.estimate_index});
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const MatchedPair& a, const MatchedPair& b) { return a.estimate_index < b.estimate_index; });
  return pairs;
}

}  // namespace es::eval
