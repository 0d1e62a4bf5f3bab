#pragma once
// Pairing estimate poses with ground-truth poses by time, as rpg_trajectory_evaluation does (after
// TUM's associate.py): every candidate pair within the tolerance, closest first, each pose used once.
#include <cstddef>
#include <vector>

#include "es/core/types.hpp"

namespace es::eval {

struct MatchedPair {
  std::size_t groundtruth_index;
  std::size_t estimate_index;
};

/// One-to-one association: candidates are the pairs with |t_gt - t_est| < max_dt (strict, as
/// associate.py), taken in order of increasing |dt|; ties go to the earlier estimate, then the
/// earlier ground-truth pose, so the result is deterministic. Returned in estimate order.
/// Both trajectories must be sorted by time (read_tum guarantees it).
std::vector<MatchedPair> associate(const Trajectory& groundtruth, const Trajectory& estimate, Nanoseconds max_dt);

}  // namespace es::eval
