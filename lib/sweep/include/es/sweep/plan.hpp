#pragma once
// A plan is the list of runs a grid expands to, written as DIR/manifest.json so that shards on
// other processes or hosts (es-sweep run DIR --shard K/N) execute exactly the same runs.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "es/io/catalog.hpp"
#include "es/sweep/grid.hpp"
#include "es/core/types.hpp"
#include "es/vio/run_settings.hpp"

namespace es::sweep {

/// Where a run's sequence comes from.
struct SequenceRef {
  std::string name;
  SequenceSource source = SequenceSource::sim;
  std::filesystem::path path;  ///< data: the ECD-layout directory; sim: the es-sim configuration
  double sim_duration_s = 0;   ///< sim: 0 = the configuration's own duration
  std::string sensor;
};

struct RunSpec {
  std::size_t index = 0;  ///< position in the manifest; results keep this order
  std::string id;         ///< "<sequence>-<first 12 hex digits of key>", the run's directory name
  std::string key;        ///< SHA-256 of identity, settings and version (hex)
  SequenceRef sequence;
  std::vector<std::pair<std::string, std::string>> swept;  ///< axis key -> value as written
  std::size_t cell = 0;          ///< which combination of axis values (0-based, in combinations() order)
  std::size_t draw = 0;          ///< 0-based; grid.hpp says what a draw varies
  Nanoseconds draw_offset_ns = 0;  ///< the frame clock's offset after the first event (event frames)
  /// {"accumulator": {...}, "vio": {...}} as the grid sets them over the catalog (the catalog's
  /// accumulator settings included), "evaluation": {...}, and "resolved": every setting of the run as
  /// vio::resolve() typed it at plan time (vio::to_yaml of the RunSettings), "draw": {"index",
  /// "offset_ns"} and, for the fake runner's noise, "fake": {"noise", "common_noise"}.
  nlohmann::json settings;
};

struct Plan {
  std::string version;
  std::string runner = "pipeline";  ///< which RunFunction the runs need ("pipeline" or "fake"); part of the key
  std::vector<std::string> swept_keys;
  std::string metric;
  std::vector<std::string> heatmap;
  std::size_t draws = 1;
  std::uint64_t draw_seed = 0;
  RaceMode race = RaceMode::off;
  std::size_t cells = 1;  ///< combinations per sequence
  std::vector<RunSpec> runs;  ///< per sequence, draw by draw, each draw every cell
};

/// The es version a run key includes: PROJECT_VERSION and `git describe` at configure time (for
/// people), then "+exe." and code_identity(), the hash of the running binary (for the key: a rebuild
/// with changed code is another version, whatever git says).
std::string es_version();

/// A YAML scalar as JSON: integers and decimals become numbers, true/false booleans, else strings.
nlohmann::json yaml_scalar_to_json(const YAML::Node& scalar);
nlohmann::json yaml_to_json(const YAML::Node& node);
YAML::Node json_to_yaml(const nlohmann::json& value);

/// The identity of a sequence's inputs: for a directory its path and the content hashes of
/// events.txt, imu.txt, groundtruth.txt and calib.txt; for a sim twin the configuration's text, the
/// catalog's, the duration and the content hash of a replayed trajectory.
nlohmann::json sequence_identity(const SequenceRef& sequence);

/// The run key: SHA-256 over identity, settings and version, each canonically dumped.
std::string run_key(const SequenceRef& sequence, const nlohmann::json& settings, const std::string& version);

/// Expands a grid: for each sequence in order, every combination of axis values.
Plan make_plan(const Grid& grid, const io::Catalog& catalog, const std::string& runner = "pipeline",
               const std::string& version = es_version());

nlohmann::json to_json(const Plan& plan);
/// Reads a manifest back; `file` names errors.
Plan plan_from_json(const nlohmann::json& manifest, const std::string& file);

/// DIR/manifest.json, written atomically.
void write_plan(const std::filesystem::path& dir, const Plan& plan);
Plan read_plan(const std::filesystem::path& dir);

/// The run's settings, resolved again from its overrides; an InputError if they no longer match
/// what the plan recorded (the catalog changed under a planned sweep).
vio::RunSettings resolve_run(const io::Catalog& catalog, const RunSpec& run);

std::filesystem::path run_dir(const std::filesystem::path& sweep_dir, const RunSpec& run);

}  // namespace es::sweep
