#pragma once
// Which es-sim configuration stands in for a catalog sequence. The twin of a sequence replays its
// recorded motion (sim_twin, needing the shared data's ground truth); when the shared data is
// absent the analytic twin (sim_twin_fallback, `<sequence>_analytic.yaml`) is taken instead, and
// every output that renders twins says which motion ran.
#include <filesystem>
#include <string>

#include "es/io/catalog.hpp"

namespace es::sweep {

struct TwinChoice {
  std::filesystem::path config;  ///< the es-sim configuration to render
  std::string motion;            ///< its motion: "replay" or "analytic"
  bool fallback = false;         ///< the analytic stand-in, for want of the shared data
};

/// The twin of `entry`: sim_twin when the shared data is there (es::shared_dir()) or the sequence
/// has no fallback, else sim_twin_fallback. An entry without sim_twin is an InputError.
TwinChoice choose_twin(const io::SequenceEntry& entry, const std::filesystem::path& catalog_file);

/// The motion an es-sim configuration uses (its motion.type; "analytic" when not given).
std::string twin_motion(const std::filesystem::path& config);

/// One line on how a sequence directory was made: "replay of FILE" / "analytic motion" for an es-sim
/// render (its sim.json), "recorded" for anything else.
std::string describe_sequence_motion(const std::filesystem::path& sequence_dir);

}  // namespace es::sweep
